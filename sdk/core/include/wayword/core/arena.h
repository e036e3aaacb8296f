#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

#include "wayword/core/status.h"

namespace wayword {

/*
 * Arena: one block of memory reserved at start-up, handed out by bumping a pointer.
 *
 * Components size their buffers from the configuration, carve them from an arena
 * while starting, and never allocate again. Nothing is freed individually; the block
 * goes away with the arena. After start-up, seal() turns any further allocation into
 * an error so that a hot path that still allocates is caught in tests.
 *
 * Thread contract: thread-bound. Allocate from one thread (normally during start-up);
 * the memory handed out may then be used by any thread.
 * Ownership: owns the block; objects constructed in it must be trivially
 * destructible (the arena runs no destructors).
 */
class Arena
{
public:
	explicit Arena(std::size_t capacity_bytes);
	Arena(const Arena &) = delete;
	Arena &operator=(const Arena &) = delete;

	/* Raw bytes aligned to `alignment` (a power of two). */
	Expected<void *> allocateBytes(std::size_t bytes, std::size_t alignment);

	/* A value-initialised array of `count` T. */
	template<typename T>
	Expected<std::span<T>> allocateArray(std::size_t count)
	{
		static_assert(std::is_trivially_destructible_v<T>,
			      "Arena runs no destructors");
		if (count > SIZE_MAX / sizeof(T))
			return makeError(StatusCode::kResourceExhausted,
					 "arena: array of ", count, " elements overflows");
		Expected<void *> bytes = allocateBytes(count * sizeof(T), alignof(T));
		if (!bytes)
			return bytes.status();
		T *first = static_cast<T *>(*bytes);
		for (std::size_t i = 0; i < count; ++i)
			new (first + i) T();
		return std::span<T>(first, count);
	}

	/* After seal(), every allocation fails: start-up is over. */
	void seal() { sealed_ = true; }
	bool sealed() const { return sealed_; }

	std::size_t capacity() const { return capacity_; }
	std::size_t used() const { return used_; }
	std::size_t remaining() const { return capacity_ - used_; }

	/* Forgets every allocation (the caller guarantees nothing refers to them). */
	void reset();

private:
	std::unique_ptr<std::byte[]> block_;
	std::size_t capacity_;
	std::size_t used_ = 0;
	bool sealed_ = false;
};

} /* namespace wayword */
