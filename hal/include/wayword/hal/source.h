#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/hal/calibration.h"
#include "wayword/hal/samples.h"

namespace wayword::hal {

/* What a source knows before its first sample. */
struct SourceInfo {
	std::string uri;            /* e.g. "replay:/data/session1" */
	Calibration calibration;
	std::vector<std::string> lexicon; /* empty when the session has none */
	bool has_odometry = false;
	bool has_imu = false;
};

/* Counters a source keeps; every sample it could not deliver is in one of them. */
struct SourceStats {
	std::uint64_t delivered = 0;
	std::uint64_t frames_dropped_pool_empty = 0; /* no free frame buffer */
};

/*
 * Source: a device (or a recording of one) delivering one merged stream of samples
 * in non-decreasing timestamp order.
 *
 * Backends (replay, simulated device, V4L2, libcamera) implement this interface and
 * own the frame pools their frames refer to. next() returns kEndOfStream when a
 * finite source is exhausted; any other error names the file or device at fault.
 *
 * Thread contract: thread-bound. One thread calls next(); info() and stats() may be
 * called from the same thread.
 * Ownership: frames handed out share buffers with the source's pools; the source
 * must outlive them.
 */
class Source
{
public:
	virtual ~Source() = default;

	virtual const SourceInfo &info() const = 0;
	virtual Status next(Sample &out) = 0;
	virtual SourceStats stats() const = 0;
};

} /* namespace wayword::hal */
