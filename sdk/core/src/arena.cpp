#include "wayword/core/arena.h"

#include <cstring>

namespace wayword {

Arena::Arena(std::size_t capacity_bytes)
	: block_(new std::byte[capacity_bytes]), capacity_(capacity_bytes)
{
	/*
	 * Touch every page now so that the first frame does not pay for page faults
	 * and resident memory reflects the budget from the start.
	 */
	std::memset(block_.get(), 0, capacity_);
}

Expected<void *> Arena::allocateBytes(std::size_t bytes, std::size_t alignment)
{
	if (sealed_)
		return makeError(StatusCode::kFailedPrecondition,
				 "arena: allocation of ", bytes, " bytes after start-up (arena sealed)");
	if (alignment == 0 || (alignment & (alignment - 1)) != 0)
		return makeError(StatusCode::kInvalidArgument,
				 "arena: alignment ", alignment, " is not a power of two");

	const auto base = reinterpret_cast<std::uintptr_t>(block_.get());
	const std::uintptr_t start = (base + used_ + alignment - 1) & ~(alignment - 1);
	const std::size_t offset = start - base;
	if (offset > capacity_ || bytes > capacity_ - offset)
		return makeError(StatusCode::kResourceExhausted,
				 "arena: ", bytes, " bytes requested, ", remaining(),
				 " of ", capacity_, " left; raise the memory budget in the configuration");
	used_ = offset + bytes;
	return static_cast<void *>(block_.get() + offset);
}

void Arena::reset()
{
	used_ = 0;
	sealed_ = false;
}

} /* namespace wayword */
