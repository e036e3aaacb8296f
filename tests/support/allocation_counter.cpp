#include "allocation_counter.h"

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

thread_local bool tCounting = false;
thread_local std::uint64_t tAllocations = 0;

void *allocate(std::size_t size, std::size_t alignment)
{
	if (tCounting) {
		++tAllocations;
		/* Debugging aid: WAYWORD_ALLOCATION_TRAP=1 stops at the first counted allocation (run under gdb). */
		static const bool trap = std::getenv("WAYWORD_ALLOCATION_TRAP") != nullptr;
		if (trap)
			__builtin_trap();
	}
	if (size == 0)
		size = 1;
	void *p = alignment > alignof(std::max_align_t)
			  ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
			  : std::malloc(size);
	if (!p)
		throw std::bad_alloc();
	return p;
}

} /* namespace */

void *operator new(std::size_t size) { return allocate(size, 0); }
void *operator new[](std::size_t size) { return allocate(size, 0); }
void *operator new(std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void *operator new[](std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }
void operator delete(void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace wayword::test {

AllocationScope::AllocationScope() : start_(tAllocations), wasCounting_(tCounting)
{
	tCounting = true;
}

AllocationScope::~AllocationScope()
{
	tCounting = wasCounting_;
}

std::uint64_t AllocationScope::allocations() const
{
	return tAllocations - start_;
}

} /* namespace wayword::test */
