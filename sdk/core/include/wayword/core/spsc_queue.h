#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>

#include "wayword/core/clock.h"
#include "wayword/core/status.h"

namespace wayword {

/* What a full queue does with a new element. */
enum class OverflowPolicy : std::uint8_t {
	kDropOldest,   /* make room by discarding the oldest element (cameras) */
	kRejectNewest, /* keep the queue, refuse the new element */
};

enum class PushResult : std::uint8_t {
	kPushed,
	kPushedDroppedOldest, /* stored, and the oldest element was discarded */
	kRejected,            /* not stored (kRejectNewest on a full queue) */
};

enum class PopResult : std::uint8_t {
	kPopped,
	kTimeout, /* nothing arrived before the deadline */
	kClosed,  /* the producer closed the queue and it is empty */
};

/*
 * SpscQueue<T>: a lock-free, fixed-capacity queue between one producer thread and
 * one consumer thread, whose producer can discard the oldest element when full.
 *
 * Why not a plain ring: with drop-oldest, the producer would overwrite a slot the
 * consumer may be reading. Here elements live in capacity + 2 storage slots and the
 * ring carries slot indices. A slot is owned by exactly one side at a time: the
 * producer's free list, the ring, or the consumer; the consumer hands emptied slots
 * back through a second index ring. Both sides claim the ring's head with a CAS, so
 * a slot is read by the consumer only after it has won it; neither side ever waits
 * for the other, and no element is copied under contention.
 *
 * Every drop and rejection is counted (dropped(), rejected()) so that stats.json can
 * report it. All memory is allocated in create(); push and pop never allocate.
 *
 * Thread contract: push() and close() from the producer thread only, tryPop() and
 * popWait() from the consumer thread only; the counters may be read from any thread.
 * T must be default-constructible and move-assignable; a dropped element is reset to
 * T{} at once, so a pooled buffer it refers to goes back to its pool immediately.
 */
template<typename T>
class SpscQueue
{
public:
	static Expected<std::unique_ptr<SpscQueue>> create(std::size_t capacity,
							   OverflowPolicy policy)
	{
		if (capacity == 0 || capacity > (1u << 30))
			return makeError(StatusCode::kInvalidArgument, "queue capacity ",
					 capacity, " is outside 1..", (1u << 30));
		return std::unique_ptr<SpscQueue>(new SpscQueue(capacity, policy));
	}

	SpscQueue(const SpscQueue &) = delete;
	SpscQueue &operator=(const SpscQueue &) = delete;

	/* Producer. */
	PushResult push(T value)
	{
		const std::uint32_t slot = takeFreeSlot();
		storage_[slot] = std::move(value);

		const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
		PushResult result = PushResult::kPushed;
		/* The cached head is never ahead of the real one, so "not full" is safe. */
		if (tail - producerHeadCache_ >= capacity_) {
			for (;;) {
				std::uint64_t head = head_.load(std::memory_order_acquire);
				producerHeadCache_ = head;
				if (tail - head < capacity_)
					break;
				if (policy_ == OverflowPolicy::kRejectNewest) {
					resetSlot(slot);
					producerFree_[producerFreeCount_++] = slot;
					bump(rejected_);
					return PushResult::kRejected;
				}
				/* Only the producer writes ring cells, so this read is stable. */
				const std::uint32_t oldest =
					ring_[head % capacity_].load(std::memory_order_relaxed);
				if (head_.compare_exchange_strong(head, head + 1,
								  std::memory_order_acq_rel)) {
					producerHeadCache_ = head + 1;
					resetSlot(oldest);
					producerFree_[producerFreeCount_++] = oldest;
					bump(dropped_);
					result = PushResult::kPushedDroppedOldest;
					break;
				}
				/* The consumer took it first: look again. */
			}
		}
		ring_[tail % capacity_].store(slot, std::memory_order_relaxed);
		tail_.store(tail + 1, std::memory_order_release);
		bump(pushed_);
		return result;
	}

	/* Producer: no more elements will come; the consumer drains, then sees kClosed. */
	void close() { closed_.store(true, std::memory_order_release); }

	/* Consumer: false when empty. */
	bool tryPop(T &out)
	{
		for (;;) {
			std::uint64_t head = head_.load(std::memory_order_acquire);
			if (head >= consumerTailCache_) {
				consumerTailCache_ = tail_.load(std::memory_order_acquire);
				if (head >= consumerTailCache_)
					return false;
			}
			const std::uint32_t slot =
				ring_[head % capacity_].load(std::memory_order_relaxed);
			/* The claim: after it the slot is the consumer's alone. */
			if (!head_.compare_exchange_strong(head, head + 1,
							   std::memory_order_acq_rel))
				continue; /* the producer dropped it meanwhile */
			out = std::move(storage_[slot]);
			resetSlot(slot);
			returnSlot(slot);
			bump(popped_);
			return true;
		}
	}

	/*
	 * Consumer: waits up to `timeout` for an element. Spins briefly, then sleeps in
	 * growing steps (up to 1 ms), so an idle stage costs almost no CPU.
	 */
	PopResult popWait(T &out, Duration timeout)
	{
		const Timestamp deadline = MonotonicClock::now() + timeout;
		Duration nap = 2'000;
		for (int spins = 0;; ++spins) {
			if (tryPop(out))
				return PopResult::kPopped;
			if (closed_.load(std::memory_order_acquire)) {
				/* close() happens after the last push: look once more. */
				if (tryPop(out))
					return PopResult::kPopped;
				return PopResult::kClosed;
			}
			const Timestamp now = MonotonicClock::now();
			if (now >= deadline)
				return PopResult::kTimeout;
			if (spins < 64) {
				std::this_thread::yield();
				continue;
			}
			sleepUntil(std::min(deadline, now + nap));
			nap = std::min<Duration>(nap * 2, 1'000'000);
		}
	}

	std::size_t capacity() const { return capacity_; }
	/* A snapshot; exact only when neither side is running. */
	std::size_t sizeApprox() const
	{
		const std::uint64_t head = head_.load(std::memory_order_acquire);
		const std::uint64_t tail = tail_.load(std::memory_order_acquire);
		return tail >= head ? static_cast<std::size_t>(tail - head) : 0;
	}
	bool closed() const { return closed_.load(std::memory_order_acquire); }

	std::uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }
	std::uint64_t popped() const { return popped_.load(std::memory_order_relaxed); }
	std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
	std::uint64_t rejected() const { return rejected_.load(std::memory_order_relaxed); }

private:
	SpscQueue(std::size_t capacity, OverflowPolicy policy)
		: capacity_(capacity), slots_(capacity + 2), policy_(policy),
		  storage_(new T[slots_]),
		  ring_(new std::atomic<std::uint32_t>[capacity]),
		  returned_(new std::atomic<std::uint32_t>[slots_]),
		  producerFree_(new std::uint32_t[slots_])
	{
		for (std::size_t i = 0; i < capacity_; ++i)
			ring_[i].store(0, std::memory_order_relaxed);
		for (std::size_t i = 0; i < slots_; ++i) {
			returned_[i].store(0, std::memory_order_relaxed);
			producerFree_[i] = static_cast<std::uint32_t>(i);
		}
		producerFreeCount_ = slots_;
	}

	/*
	 * Slots: at most `capacity` in the ring and one held by the consumer, so of the
	 * capacity + 2 at least one is free whenever the producer starts a push.
	 */
	/* Drops what a moved-from element may still hold (a pooled frame reference). */
	void resetSlot(std::uint32_t slot)
	{
		if constexpr (!std::is_trivially_copyable_v<T>)
			storage_[slot] = T{};
	}

	/* A counter with one writer: a plain load and store, no locked instruction. */
	static void bump(std::atomic<std::uint64_t> &counter)
	{
		counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
	}

	std::uint32_t takeFreeSlot()
	{
		if (producerFreeCount_ == 0) {
			const std::uint64_t end = returnedTail_.load(std::memory_order_acquire);
			while (returnedHead_ != end) {
				producerFree_[producerFreeCount_++] =
					returned_[returnedHead_ % slots_].load(std::memory_order_relaxed);
				++returnedHead_;
			}
		}
		return producerFree_[--producerFreeCount_];
	}

	void returnSlot(std::uint32_t slot)
	{
		const std::uint64_t tail = returnedTail_.load(std::memory_order_relaxed);
		returned_[tail % slots_].store(slot, std::memory_order_relaxed);
		returnedTail_.store(tail + 1, std::memory_order_release);
	}

	const std::size_t capacity_;
	const std::size_t slots_;
	const OverflowPolicy policy_;
	std::unique_ptr<T[]> storage_;
	std::unique_ptr<std::atomic<std::uint32_t>[]> ring_;
	std::unique_ptr<std::atomic<std::uint32_t>[]> returned_;
	std::unique_ptr<std::uint32_t[]> producerFree_;

	/* Shared, each on its own cache line. */
	alignas(64) std::atomic<std::uint64_t> head_{0};
	alignas(64) std::atomic<std::uint64_t> tail_{0};
	alignas(64) std::atomic<std::uint64_t> returnedTail_{0}; /* consumer writes */
	alignas(64) std::atomic<bool> closed_{false};

	/* Producer-only. */
	alignas(64) std::size_t producerFreeCount_ = 0;
	std::uint64_t producerHeadCache_ = 0;
	std::uint64_t returnedHead_ = 0;
	std::atomic<std::uint64_t> pushed_{0};
	std::atomic<std::uint64_t> dropped_{0};
	std::atomic<std::uint64_t> rejected_{0};

	/* Consumer-only. */
	alignas(64) std::uint64_t consumerTailCache_ = 0;
	std::atomic<std::uint64_t> popped_{0};
};

} /* namespace wayword */
