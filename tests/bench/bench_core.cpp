// Core benchmarks: the SPSC queue against the obvious peer, a mutex-protected
// std::deque with the same drop-oldest policy, on one thread and across two.
//
//   build/bin/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "wayword/core/spsc_queue.h"

namespace {

using wayword::OverflowPolicy;
using wayword::PopResult;
using wayword::SpscQueue;

/* The peer: what a stage would use without a lock-free queue. */
template<typename T>
class MutexDequeQueue
{
public:
	explicit MutexDequeQueue(std::size_t capacity) : capacity_(capacity) {}
	void push(T value)
	{
		std::lock_guard<std::mutex> lock(mutex_);
		if (items_.size() == capacity_) {
			items_.pop_front();
			++dropped_;
		}
		items_.push_back(std::move(value));
	}
	bool tryPop(T &out)
	{
		std::lock_guard<std::mutex> lock(mutex_);
		if (items_.empty())
			return false;
		out = std::move(items_.front());
		items_.pop_front();
		return true;
	}

private:
	std::mutex mutex_;
	std::deque<T> items_;
	std::size_t capacity_;
	std::uint64_t dropped_ = 0;
};

/* A sample-sized element: an IMU reading is 56 bytes. */
struct Element {
	std::int64_t t = 0;
	double values[6] = {};
};

void BM_SpscPushPop_OneThread(benchmark::State &state)
{
	auto queue = std::move(*SpscQueue<Element>::create(64, OverflowPolicy::kDropOldest));
	Element in, out;
	for (auto _ : state) {
		in.t++;
		queue->push(in);
		queue->tryPop(out);
		benchmark::DoNotOptimize(out);
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SpscPushPop_OneThread);

void BM_MutexDequePushPop_OneThread(benchmark::State &state)
{
	MutexDequeQueue<Element> queue(64);
	Element in, out;
	for (auto _ : state) {
		in.t++;
		queue.push(in);
		queue.tryPop(out);
		benchmark::DoNotOptimize(out);
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MutexDequePushPop_OneThread);

void BM_SpscPushDropOldest(benchmark::State &state)
{
	auto queue = std::move(*SpscQueue<Element>::create(8, OverflowPolicy::kDropOldest));
	Element in;
	for (int i = 0; i < 8; ++i)
		queue->push(in);
	for (auto _ : state) {
		in.t++;
		benchmark::DoNotOptimize(queue->push(in));
	}
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SpscPushDropOldest);

/*
 * Producer and consumer on two threads, the consumer polling as a pipeline stage
 * does. Reported: items handed over per second, the fraction delivered (the rest
 * were dropped, oldest first, while the consumer lagged), and the producer's push
 * latency at p99.9 and max: a camera thread must never wait for its consumer.
 */
template<typename Queue>
void transferAcrossThreads(benchmark::State &state, Queue &queue)
{
	constexpr std::size_t kBatch = 100000;
	std::vector<std::int64_t> pushTimes(kBatch);
	std::vector<std::int64_t> worst;
	std::int64_t delivered = 0;
	for (auto _ : state) {
		std::atomic<bool> done{false};
		std::int64_t received = 0;
		std::thread consumer([&] {
			Element out;
			for (;;) {
				if (queue.tryPop(out))
					++received;
				else if (done.load(std::memory_order_acquire) && !queue.tryPop(out))
					break;
			}
		});
		Element in;
		for (std::size_t i = 0; i < kBatch; ++i) {
			in.t = static_cast<std::int64_t>(i);
			const auto start = std::chrono::steady_clock::now();
			queue.push(in);
			pushTimes[i] = std::chrono::duration_cast<std::chrono::nanoseconds>(
					       std::chrono::steady_clock::now() - start).count();
		}
		done.store(true, std::memory_order_release);
		consumer.join();
		delivered += received;
		std::sort(pushTimes.begin(), pushTimes.end());
		worst.push_back(pushTimes[kBatch * 999 / 1000]);
		worst.push_back(pushTimes.back());
	}
	const auto items = static_cast<double>(state.iterations()) * static_cast<double>(kBatch);
	state.SetItemsProcessed(static_cast<std::int64_t>(items));
	state.counters["delivered_fraction"] = static_cast<double>(delivered) / items;
	std::int64_t p999 = 0, max = 0;
	for (std::size_t i = 0; i < worst.size(); i += 2) {
		p999 = std::max(p999, worst[i]);
		max = std::max(max, worst[i + 1]);
	}
	state.counters["push_p999_ns"] = static_cast<double>(p999);
	state.counters["push_max_ns"] = static_cast<double>(max);
}

void BM_SpscTwoThreads(benchmark::State &state)
{
	auto queue = std::move(*SpscQueue<Element>::create(256, OverflowPolicy::kDropOldest));
	transferAcrossThreads(state, *queue);
}
BENCHMARK(BM_SpscTwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_MutexDequeTwoThreads(benchmark::State &state)
{
	MutexDequeQueue<Element> queue(256);
	transferAcrossThreads(state, queue);
}
BENCHMARK(BM_MutexDequeTwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

} /* namespace */

BENCHMARK_MAIN();
