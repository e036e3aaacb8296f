#pragma once

// Sixteen bytes at once, for the junction path's pixel loops: GCC's vector extensions
// give SSE2 on x86-64 and NEON on the arm64 handheld from the same code. Private to
// the textspot library; every user keeps a scalar path for other compilers.

#include <cstdint>
#include <cstring>

#if defined(__GNUC__)
namespace wayword::textspot::simd {

using Bytes16 = std::uint8_t __attribute__((vector_size(16)));

/* 16 bytes from any address (no alignment assumed). */
inline Bytes16 load16(const std::uint8_t *p)
{
	Bytes16 v;
	std::memcpy(&v, p, sizeof v);
	return v;
}

/* The same value in every lane. */
inline Bytes16 splat(std::uint8_t value)
{
	return static_cast<Bytes16>(value - Bytes16{});
}

} /* namespace wayword::textspot::simd */
#endif
