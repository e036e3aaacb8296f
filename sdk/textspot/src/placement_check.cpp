#include "wayword/textspot/placement_check.h"

#include <algorithm>
#include <utility>

namespace wayword::textspot {

namespace {

/* The quad's extent along one axis (0: u, 1: v). */
template <typename T>
std::pair<T, T> extent(const std::array<T, 8> &quad, std::size_t axis)
{
	return {std::min({quad[axis], quad[2 + axis], quad[4 + axis], quad[6 + axis]}),
		std::max({quad[axis], quad[2 + axis], quad[4 + axis], quad[6 + axis]})};
}

/* The boxes' intersection over union, in the quads' own precision. */
template <typename T>
T overlapOfBoxes(const std::array<T, 8> &a, const std::array<T, 8> &b)
{
	const auto [au0, au1] = extent(a, 0);
	const auto [av0, av1] = extent(a, 1);
	const auto [bu0, bu1] = extent(b, 0);
	const auto [bv0, bv1] = extent(b, 1);
	const T across = std::min(au1, bu1) - std::max(au0, bu0), up = std::min(av1, bv1) - std::max(av0, bv0);
	if (across <= T(0) || up <= T(0))
		return T(0);
	const T inter = across * up;
	return inter / ((au1 - au0) * (av1 - av0) + (bu1 - bu0) * (bv1 - bv0) - inter);
}

} /* namespace */

double boxOverlap(const std::array<double, 8> &a, const std::array<double, 8> &b)
{
	return overlapOfBoxes(a, b);
}

float boxOverlap(const std::array<float, 8> &a, const std::array<float, 8> &b)
{
	return overlapOfBoxes(a, b);
}

bool placementCoversWord(const std::array<double, 8> &placed, const std::array<double, 8> &truth)
{
	const auto [pu0, pu1] = extent(placed, 0);
	const auto [tu0, tu1] = extent(truth, 0);
	const double across = std::min(pu1, tu1) - std::max(pu0, tu0);
	const double columns = std::max(pu1, tu1) - std::min(pu0, tu0);
	return boxOverlap(placed, truth) >= 0.5 && across >= 0.8 * columns;
}

} /* namespace wayword::textspot */
