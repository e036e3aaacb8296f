#pragma once

// Counts heap allocations made by the calling thread while a scope is active, by
// replacing the global allocation functions for the whole test binary. Used to prove
// that hot paths allocate nothing after start-up.

#include <cstdint>

namespace wayword::test {

/* Allocations by this thread since construction. */
class AllocationScope
{
public:
	AllocationScope();
	~AllocationScope();
	AllocationScope(const AllocationScope &) = delete;
	AllocationScope &operator=(const AllocationScope &) = delete;

	std::uint64_t allocations() const;

private:
	std::uint64_t start_;
	bool wasCounting_;
};

} /* namespace wayword::test */
