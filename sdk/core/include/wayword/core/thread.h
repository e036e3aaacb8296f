#pragma once

#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "wayword/core/status.h"

namespace wayword {

/* How a pipeline stage thread is started. */
struct ThreadOptions {
	std::string name; /* shown by top/htop; cut to 15 characters */
	int core = -1;    /* CPU to pin to; -1 lets the scheduler choose */
};

/* The CPUs this process may run on (its affinity mask), ascending. */
std::vector<int> availableCores();

/* "0-3,6" */
std::string formatCoreList(const std::vector<int> &cores);

/* Pins the calling thread; a core outside availableCores() is kUnavailable. */
Status pinCurrentThread(int core);

/*
 * PinnedThread: a std::thread that runs on one configured core from its first
 * instruction.
 *
 * start() checks the core against the process's affinity mask and returns
 * kUnavailable with the list of usable cores when it is not there, so a
 * configuration written for an 8-core phone fails clearly on a 2-core test machine.
 * The body starts only after the pinning succeeded.
 *
 * Thread contract: start(), join() and the destructor from the owning thread.
 * Ownership: owns the thread; the destructor joins it.
 */
class PinnedThread
{
public:
	PinnedThread() = default;
	PinnedThread(PinnedThread &&) noexcept = default;
	PinnedThread &operator=(PinnedThread &&other) noexcept;
	~PinnedThread();

	static Expected<PinnedThread> start(ThreadOptions options, std::function<void()> body);

	bool joinable() const { return thread_.joinable(); }
	void join();
	int core() const { return core_; }
	const std::string &name() const { return name_; }

private:
	std::thread thread_;
	std::string name_;
	int core_ = -1;
};

} /* namespace wayword */
