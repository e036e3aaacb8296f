#pragma once

#include <array>

namespace wayword::textspot {

/*
 * Whether a place the decoder found for a word, mapped back into the image, covers
 * the word as the ground truth has it: their bounding boxes overlap by at least
 * half their union, and their column ranges by at least 0.8 of theirs. A trainer
 * learns a model only there (JunctionDecoder::learn's `keep`): a place over part of
 * the word (FOU of FOUR, its R cut by the window) would teach the decoder to read
 * parts of words as wholes, and the columns are held tighter than the box because
 * a letter short is what such a place is.
 *
 * Both quads: u0 v0 .. u3 v3 (pixels), any corner order. Pure; allocates nothing.
 */
bool placementCoversWord(const std::array<double, 8> &placed, const std::array<double, 8> &truth);

/* The overlap (intersection over union, 0 to 1) of two quads' bounding boxes. */
double boxOverlap(const std::array<double, 8> &a, const std::array<double, 8> &b);
/* The same of quads in float (detections' and the tracker's). */
float boxOverlap(const std::array<float, 8> &a, const std::array<float, 8> &b);

} /* namespace wayword::textspot */
