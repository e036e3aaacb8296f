#include "wayword/core/thread.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>
#include <future>

namespace wayword {

std::vector<int> availableCores()
{
	std::vector<int> cores;
	cpu_set_t set;
	CPU_ZERO(&set);
	if (sched_getaffinity(0, sizeof(set), &set) != 0)
		return cores;
	for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
		if (CPU_ISSET(static_cast<std::size_t>(cpu), &set))
			cores.push_back(cpu);
	}
	return cores;
}

std::string formatCoreList(const std::vector<int> &cores)
{
	std::string text;
	for (std::size_t i = 0; i < cores.size();) {
		std::size_t j = i;
		while (j + 1 < cores.size() && cores[j + 1] == cores[j] + 1)
			++j;
		if (!text.empty())
			text += ',';
		text += std::to_string(cores[i]);
		if (j > i)
			text += '-' + std::to_string(cores[j]);
		i = j + 1;
	}
	return text.empty() ? "none" : text;
}

namespace {

Status checkCore(int core)
{
	const std::vector<int> cores = availableCores();
	if (std::find(cores.begin(), cores.end(), core) == cores.end())
		return makeError(StatusCode::kUnavailable, "core ", core,
				 " is not available to this process (available: ",
				 formatCoreList(cores), ")");
	return Status::ok();
}

Status pinThread(pthread_t thread, int core)
{
	WAYWORD_RETURN_IF_ERROR(checkCore(core));
	cpu_set_t set;
	CPU_ZERO(&set);
	CPU_SET(static_cast<std::size_t>(core), &set);
	const int err = pthread_setaffinity_np(thread, sizeof(set), &set);
	if (err != 0)
		return makeError(StatusCode::kUnavailable, "pinning to core ", core,
				 " failed: ", std::strerror(err));
	return Status::ok();
}

} /* namespace */

Status pinCurrentThread(int core)
{
	return pinThread(pthread_self(), core);
}

PinnedThread &PinnedThread::operator=(PinnedThread &&other) noexcept
{
	if (this != &other) {
		join();
		thread_ = std::move(other.thread_);
		name_ = std::move(other.name_);
		core_ = other.core_;
	}
	return *this;
}

PinnedThread::~PinnedThread()
{
	join();
}

void PinnedThread::join()
{
	if (thread_.joinable())
		thread_.join();
}

Expected<PinnedThread> PinnedThread::start(ThreadOptions options, std::function<void()> body)
{
	if (options.core < -1)
		return makeError(StatusCode::kInvalidArgument, "thread '", options.name,
				 "': core ", options.core, " is negative (use -1 for no pinning)");
	if (options.core >= 0)
		WAYWORD_RETURN_IF_ERROR(checkCore(options.core).prepend("thread '" + options.name + "'"));

	/* The body waits for the verdict on pinning, so it never runs unpinned. */
	std::promise<bool> go;
	std::future<bool> goFuture = go.get_future();
	PinnedThread result;
	result.name_ = options.name;
	result.core_ = options.core;
	result.thread_ = std::thread([body = std::move(body), goFuture = std::move(goFuture)]() mutable {
		if (goFuture.get())
			body();
	});

	std::string shortName = options.name.substr(0, 15);
	if (!shortName.empty())
		pthread_setname_np(result.thread_.native_handle(), shortName.c_str());

	if (options.core >= 0) {
		Status pinned = pinThread(result.thread_.native_handle(), options.core);
		if (!pinned) {
			go.set_value(false);
			result.thread_.join();
			return pinned.prepend("thread '" + options.name + "'");
		}
	}
	go.set_value(true);
	return result;
}

} /* namespace wayword */
