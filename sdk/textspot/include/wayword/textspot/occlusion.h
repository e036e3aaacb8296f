#pragma once

#include <array>

#include "wayword/geometry/surface_priors.h"

namespace wayword::textspot {

/* Which end of a word's quad is looked at. */
enum class WordEnd : bool { kLeft, kRight };

/*
 * Whether a nearer surface begins at one end of a word in the image: walking the
 * scene priors' cells (the depth frame's nearest reading in each) from `reach` pixels
 * inside that end to 2.5 x `reach` pixels beyond it, at three heights of the word's middle
 * half, a cell's reading is nearer than the one before by more than `gap` metres (and
 * a tenth of its depth), or follows a cell with none (the word's wall beyond the depth
 * camera's range, a near wall's edge in front of it). Such a word may be the visible
 * part of a longer one: OUR where a wall hides FOUR's F.
 *
 * quad: u0 v0 .. u3 v3, top-left, top-right, bottom-right, bottom-left (RGB pixels).
 * Reads the priors only; allocates nothing.
 */
bool nearerSurfaceBeyond(const geometry::SurfacePriors &priors, const std::array<float, 8> &quad, WordEnd end, float reach, float gap = 0.3f);

} /* namespace wayword::textspot */
