#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "wayword/core/status.h"

namespace wayword::hal {

class FramePool;

/*
 * FrameRef: a counted reference to one buffer of a FramePool.
 *
 * Copying shares the buffer (an atomic increment, no allocation); the buffer goes
 * back to its pool when the last reference is destroyed or reset. An empty FrameRef
 * (default-constructed or moved-from) refers to nothing.
 *
 * Thread contract: distinct FrameRef objects may be used and destroyed on any
 * threads, also when they share a buffer; one object is thread-bound.
 * Ownership: shares the buffer; the pool must outlive every FrameRef taken from it.
 */
class FrameRef
{
public:
	FrameRef() = default;
	FrameRef(const FrameRef &other);
	FrameRef(FrameRef &&other) noexcept;
	FrameRef &operator=(const FrameRef &other);
	FrameRef &operator=(FrameRef &&other) noexcept;
	~FrameRef() { reset(); }

	void reset();
	explicit operator bool() const { return pool_ != nullptr; }

	std::uint8_t *data() const;
	std::size_t size() const;
	std::uint32_t index() const { return index_; }

private:
	friend class FramePool;
	FrameRef(FramePool *pool, std::uint32_t index) : pool_(pool), index_(index) {}

	FramePool *pool_ = nullptr;
	std::uint32_t index_ = 0;
};

/*
 * FramePool: a fixed set of equally sized frame buffers, allocated at start-up.
 *
 * A source sizes its pool from the calibration (image size) and the depth of the
 * queues behind it, then takes a buffer per frame with acquire(). When every buffer
 * is in use, acquire() returns an empty FrameRef and counts the miss: the camera
 * drops that frame instead of allocating.
 *
 * Thread contract: thread-safe. acquire() and the release of references are
 * lock-free (a tagged Treiber stack of buffer indices).
 * Ownership: owns the buffers.
 */
class FramePool
{
public:
	static Expected<std::unique_ptr<FramePool>> create(std::size_t count,
							   std::size_t bytes_per_frame);
	FramePool(const FramePool &) = delete;
	FramePool &operator=(const FramePool &) = delete;
	~FramePool();

	/* An unused buffer, or an empty FrameRef (counted in exhausted()) if none. */
	FrameRef acquire();

	std::size_t count() const { return count_; }
	std::size_t bytesPerFrame() const { return bytesPerFrame_; }
	std::size_t available() const { return available_.load(std::memory_order_relaxed); }
	std::uint64_t exhausted() const { return exhausted_.load(std::memory_order_relaxed); }

private:
	friend class FrameRef;
	FramePool(std::size_t count, std::size_t bytes_per_frame);

	void addRef(std::uint32_t index);
	void release(std::uint32_t index);
	void pushFree(std::uint32_t index);

	const std::size_t count_;
	const std::size_t bytesPerFrame_;
	std::unique_ptr<std::uint8_t[]> memory_;
	std::unique_ptr<std::atomic<std::uint32_t>[]> refs_;
	std::unique_ptr<std::atomic<std::uint32_t>[]> next_;
	/* (tag << 32) | (index + 1); 0 in the low half means empty. */
	std::atomic<std::uint64_t> freeHead_{0};
	std::atomic<std::size_t> available_{0};
	std::atomic<std::uint64_t> exhausted_{0};
};

} /* namespace wayword::hal */
