#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace wayword::textspot {

/*
 * A line of text across a crop: its centre row at the crop's middle column, height and
 * slope (rows per column), and the columns of its first and last ink transition.
 */
struct TextLine {
	float centre = 0.0f;
	float height = 0.0f;
	float slope = 0.0f;
	float left = 0.0f, right = 0.0f;
};

struct TextLineConfig {
	float max_slope_deg = 10.0f; /* the steepest line looked for (a rolled phone, a leaning wall fit) */
	float slope_step_deg = 2.0f;
	/* Rows whose transitions rise above this share of the way from the profile's floor to its peak are text. */
	float band_level = 0.4f;
	int min_height = 6; /* px: thinner bands are strokes or borders, not text */
	/* No band stands out where the quietest row has this share of the busiest one's transitions (texture, or text filling the crop). */
	float max_floor = 0.5f;
};

/*
 * TextLineFinder: where the text lies across a frontal crop (a rectified word
 * window). Word windows frame their word only roughly: a sign's border, the wall
 * above and below or a neighbouring line take up rows the decoder would read as
 * part of the letters, and a phone held at a slight roll leaves the line sloping.
 * Text is where ink changes often along a row: the crop is binarised (Otsu), the
 * horizontal transitions are counted along lines of each candidate slope, and the
 * slope with the sharpest profile wins; the text band is the run of rows around its
 * peak. Borders (long runs) and empty wall (none) hardly change along a row.
 *
 * Memory: buffers for crops of up to max_width x max_height, allocated in the
 * constructor; find() allocates nothing. Thread contract: thread-bound.
 * Ownership: owns its buffers; borrows the crop for the call.
 */
class TextLineFinder
{
public:
	TextLineFinder(int max_width, int max_height, const TextLineConfig &config = {});

	/* False when no band of text stands out (or the crop exceeds the configured size). */
	bool find(const cv::Mat &crop, TextLine &line);

private:
	TextLineConfig config_;
	int maxWidth_, maxHeight_;
	cv::Mat binary_;
	std::vector<std::int16_t> xs_, ys_; /* the transitions of the current crop */
	std::vector<float> profile_, smooth_;
};

} /* namespace wayword::textspot */
