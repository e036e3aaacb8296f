#pragma once

// Rounding to the nearest integer, halves away from zero: std::lround's result for a
// float, computed inline. The call to libm's lroundf was 2 % of the spotter's
// instructions (the text-line finder rounds every transition for every slope it
// tries, the decoder every letter cell's edges for every placement).

#include <cmath>

namespace wayword::textspot {

/* std::lround(v) for finite |v| < 2^31 (exact: a float's fraction below 2^23 subtracts exactly). */
inline int roundHalfAway(float v)
{
	const float a = std::fabs(v);
	const int whole = static_cast<int>(a);
	const int rounded = whole + (a - static_cast<float>(whole) >= 0.5f ? 1 : 0);
	return v < 0.0f ? -rounded : rounded;
}

} /* namespace wayword::textspot */
