#include "wayword/textspot/occlusion.h"

#include <algorithm>
#include <cmath>

namespace wayword::textspot {

bool nearerSurfaceBeyond(const geometry::SurfacePriors &priors, const std::array<float, 8> &quad, WordEnd end, float reach, float gap)
{
	/* The end's top and bottom corners: top-left and bottom-left, or top-right and bottom-right. */
	const bool left = end == WordEnd::kLeft;
	const float ut = left ? quad[0] : quad[2], vt = left ? quad[1] : quad[3];
	const float ub = left ? quad[6] : quad[4], vb = left ? quad[7] : quad[5];
	const geometry::PinholeCamera &rgb = priors.rgb();
	const float cell = static_cast<float>(std::max(1, priors.cell()));
	const float outward = left ? -cell : cell;
	/*
	 * From a letter inside the end to two and a half beyond it: the longer word's next
	 * letter, the space before it, and the slack of a quad found on an assumed wall (on
	 * the walk, 1.5 letters missed one hidden F and 2.5 or 3.5 lost no right word).
	 */
	const float inside = std::ceil(reach / cell);
	const int steps = static_cast<int>(inside + std::ceil(2.5f * reach / cell));
	/* Three heights of the word's middle half: one row of cells could miss a thin occluder's readings. */
	for (const float at : {0.25f, 0.5f, 0.75f}) {
		const float v = vt + at * (vb - vt);
		float u = ut + at * (ub - ut) - outward * inside;
		float previous = -1.0f; /* -1: no cell yet; 0: a cell without a reading */
		for (int k = 0; k <= steps; ++k, u += outward) {
			/* Off the image: the cells there would be the edge's, clamped, not what lies beyond. */
			if (u < 0.0f || v < 0.0f || u >= static_cast<float>(rgb.width) || v >= static_cast<float>(rgb.height))
				break;
			const float depth = priors.at(u, v).depth;
			/* A surface begins where there was none (the word's wall beyond the depth camera's range), or nearer than the last. */
			if (depth > 0.0f && previous >= 0.0f && (previous == 0.0f || depth < previous - std::max(gap, 0.1f * previous)))
				return true;
			previous = depth;
		}
	}
	return false;
}

} /* namespace wayword::textspot */
