#include "wayword/textspot/placement_check.h"

#include <algorithm>
#include <utility>

namespace wayword::textspot {

namespace {

/* The quad's extent along one axis (0: u, 1: v). */
std::pair<double, double> extent(const std::array<double, 8> &quad, std::size_t axis)
{
	return {std::min({quad[axis], quad[2 + axis], quad[4 + axis], quad[6 + axis]}),
		std::max({quad[axis], quad[2 + axis], quad[4 + axis], quad[6 + axis]})};
}

} /* namespace */

bool placementCoversWord(const std::array<double, 8> &placed, const std::array<double, 8> &truth)
{
	const auto [pu0, pu1] = extent(placed, 0);
	const auto [pv0, pv1] = extent(placed, 1);
	const auto [tu0, tu1] = extent(truth, 0);
	const auto [tv0, tv1] = extent(truth, 1);
	const double across = std::min(pu1, tu1) - std::max(pu0, tu0), up = std::min(pv1, tv1) - std::max(pv0, tv0);
	if (across <= 0.0 || up <= 0.0)
		return false;
	const double inter = across * up;
	const double both = (pu1 - pu0) * (pv1 - pv0) + (tu1 - tu0) * (tv1 - tv0) - inter;
	const double columns = std::max(pu1, tu1) - std::min(pu0, tu0);
	return inter >= 0.5 * both && across >= 0.8 * columns;
}

} /* namespace wayword::textspot */
