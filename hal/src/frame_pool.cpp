#include "wayword/hal/frame_pool.h"

#include <cstdio>
#include <cstring>

namespace wayword::hal {

FrameRef::FrameRef(const FrameRef &other) : pool_(other.pool_), index_(other.index_)
{
	if (pool_)
		pool_->addRef(index_);
}

FrameRef::FrameRef(FrameRef &&other) noexcept : pool_(other.pool_), index_(other.index_)
{
	other.pool_ = nullptr;
}

FrameRef &FrameRef::operator=(const FrameRef &other)
{
	if (this != &other) {
		if (other.pool_)
			other.pool_->addRef(other.index_);
		reset();
		pool_ = other.pool_;
		index_ = other.index_;
	}
	return *this;
}

FrameRef &FrameRef::operator=(FrameRef &&other) noexcept
{
	if (this != &other) {
		reset();
		pool_ = other.pool_;
		index_ = other.index_;
		other.pool_ = nullptr;
	}
	return *this;
}

void FrameRef::reset()
{
	if (pool_) {
		pool_->release(index_);
		pool_ = nullptr;
	}
}

std::uint8_t *FrameRef::data() const
{
	return pool_ ? pool_->memory_.get() + static_cast<std::size_t>(index_) * pool_->bytesPerFrame_
		     : nullptr;
}

std::size_t FrameRef::size() const
{
	return pool_ ? pool_->bytesPerFrame_ : 0;
}

Expected<std::unique_ptr<FramePool>> FramePool::create(std::size_t count,
							std::size_t bytes_per_frame)
{
	if (count == 0 || count > 65536)
		return makeError(StatusCode::kInvalidArgument, "frame pool: ", count,
				 " buffers requested, allowed 1..65536");
	if (bytes_per_frame == 0 || bytes_per_frame > (std::size_t{1} << 30))
		return makeError(StatusCode::kInvalidArgument, "frame pool: frame size of ",
				 bytes_per_frame, " bytes is outside 1 byte..1 GiB");
	return std::unique_ptr<FramePool>(new FramePool(count, bytes_per_frame));
}

FramePool::FramePool(std::size_t count, std::size_t bytes_per_frame)
	: count_(count), bytesPerFrame_(bytes_per_frame),
	  memory_(new std::uint8_t[count * bytes_per_frame]),
	  refs_(new std::atomic<std::uint32_t>[count]),
	  next_(new std::atomic<std::uint32_t>[count])
{
	/* Fault the pages in now, not on the first frames. */
	std::memset(memory_.get(), 0, count * bytes_per_frame);
	for (std::size_t i = count; i-- > 0;) {
		refs_[i].store(0, std::memory_order_relaxed);
		next_[i].store(0, std::memory_order_relaxed);
		pushFree(static_cast<std::uint32_t>(i));
	}
}

FramePool::~FramePool()
{
	const std::size_t free = available();
	if (free != count_)
		std::fprintf(stderr, "wayword: frame pool destroyed with %zu of %zu buffers in use\n",
			     count_ - free, count_);
}

void FramePool::pushFree(std::uint32_t index)
{
	std::uint64_t head = freeHead_.load(std::memory_order_relaxed);
	std::uint64_t desired;
	do {
		next_[index].store(static_cast<std::uint32_t>(head), std::memory_order_relaxed);
		desired = (((head >> 32) + 1) << 32) | (index + 1u);
	} while (!freeHead_.compare_exchange_weak(head, desired, std::memory_order_release,
						  std::memory_order_relaxed));
	available_.fetch_add(1, std::memory_order_relaxed);
}

FrameRef FramePool::acquire()
{
	std::uint64_t head = freeHead_.load(std::memory_order_acquire);
	for (;;) {
		const std::uint32_t top = static_cast<std::uint32_t>(head);
		if (top == 0) {
			exhausted_.fetch_add(1, std::memory_order_relaxed);
			return FrameRef();
		}
		const std::uint32_t index = top - 1;
		const std::uint32_t next = next_[index].load(std::memory_order_relaxed);
		/* The tag changes on every push, so a recycled index cannot fool the CAS. */
		const std::uint64_t desired = (((head >> 32) + 1) << 32) | next;
		if (freeHead_.compare_exchange_weak(head, desired, std::memory_order_acquire,
						    std::memory_order_acquire)) {
			available_.fetch_sub(1, std::memory_order_relaxed);
			refs_[index].store(1, std::memory_order_relaxed);
			return FrameRef(this, index);
		}
	}
}

void FramePool::addRef(std::uint32_t index)
{
	refs_[index].fetch_add(1, std::memory_order_relaxed);
}

void FramePool::release(std::uint32_t index)
{
	if (refs_[index].fetch_sub(1, std::memory_order_acq_rel) == 1)
		pushFree(index);
}

} /* namespace wayword::hal */
