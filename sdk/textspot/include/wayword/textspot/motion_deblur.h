#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace wayword::textspot {

struct MotionDeblurConfig {
	/*
	 * The Wiener filter's noise-to-signal power: how far the inverse may lift the
	 * frequencies the blur nearly removed. On a simulated walk (seed 3, the whole frame
	 * deconvolved by DFT) 0.001, 0.003, 0.01 and 0.03 read 0.734, 0.764, 0.775 and 0.748
	 * of the words >= 24 px (0.700 as blurred); with this filter 0.02 read 0.736 against
	 * 0.750: below it the sensor noise is lifted with the letters, above it too little
	 * of them comes back.
	 */
	float wiener = 0.01f;
	/* Streaks shorter than this (px) are left as they are: a pixel of blur costs the letters little. */
	float min_streak_px = 1.5f;
	/*
	 * Taps either side of the centre at most. A streak of L px gets 2L + 8 either side
	 * (its inverse rings over a few blur lengths); a longer one is undone only in part
	 * and counted.
	 */
	int max_radius = 64;
	/*
	 * Whether the word proposals (FAST, junctions, windows) see the deconvolved frame
	 * too, or only the decoder, which then deconvolves just where the windows lie
	 * (TextSpotter). Sharper walls show more corners: on the default simulated session
	 * the whole frame first cost 5 ms a frame more, mostly in the stages after it, for
	 * the same reading with the map (0.777 against 0.775 of the words >= 24 px).
	 */
	bool for_proposals = false;
};

/*
 * MotionDeblur: undoes the motion blur of a frame whose image moved (dx, dy) px during
 * the exposure, as the VIO or the gyro tells (the pipeline's motionStreak). The blur
 * is taken as a box along the streak; the frame is deconvolved along its rows with the
 * streak's horizontal part by a Wiener filter's taps, built once a frame. A walker
 * turning the head smears a frame along its rows (on the simulated walks the streaks
 * of 3 px or more lie a median 5.5 degrees off the horizontal), the same axis along
 * which a sign on a side wall is foreshortened: letters a few pixels wide lose their
 * strokes to a blur of a few pixels. The rows alone read as a full 2-D deconvolution
 * did (by DFT over the whole frame: 0.770 against 0.775 on seed 3) at a fraction of
 * its cost.
 *
 * Memory: the taps, the cosine table and one padded row, sized at construction from
 * the largest frame and config.max_radius; setStreak() and apply() allocate nothing.
 * Thread contract: thread-bound (the spotter's thread). Ownership: owns its buffers;
 * apply() writes into the caller's image.
 */
class MotionDeblur
{
public:
	MotionDeblur(int maxWidth, const MotionDeblurConfig &config = {});

	/* The frame's streak, px; builds the taps. A streak under min_streak_px (or not finite) leaves frames as they are. */
	void setStreak(float dx, float dy);
	/* Whether apply() changes a frame: the streak set is long enough. */
	bool active() const { return radius_ > 0; }
	/*
	 * Deconvolves the 8-bit grey `in` into `out`, which must not be `in` (`out` is
	 * made `in`'s size and type first when it is not: the one allocation, for a
	 * caller without a buffer of its own). False, leaving `out` alone, when not
	 * active, or `in` is not 8-bit grey or is wider than the construction's width.
	 */
	bool apply(const cv::Mat &in, cv::Mat &out);
	/*
	 * The same over `regions` of the frame only (clipped to it; each still reads its
	 * taps' reach of `in` beyond its sides), leaving `out` as it was elsewhere: `out`
	 * must already be the frame's size. A frame whose words lie in a few windows is
	 * deconvolved there alone.
	 */
	bool apply(const cv::Mat &in, cv::Mat &out, std::span<const cv::Rect> regions);

	/* The filter's taps either side of the centre (0: not active), and the centre's first: w[0], w[1], ... */
	int radius() const { return radius_; }
	const float *taps() const { return taps_.data(); }
	std::uint64_t framesDeblurred() const { return framesDeblurred_; }
	/* Streaks longer than the filter can undo (2L + 8 over max_radius): deconvolved in part. */
	std::uint64_t streaksClipped() const { return streaksClipped_; }

private:
	/* Deconvolves columns [from, to) of one row of `width` pixels into dst (the same columns). */
	void deblurRow(const std::uint8_t *src, int width, int from, int to, std::uint8_t *dst);
	/* Whether apply() can take `in` into `out`: active, `in` 8-bit grey and no wider than built for, `out` not `in`. */
	bool accepts(const cv::Mat &in, const cv::Mat &out) const;
	/* Deconvolves `region` (clipped to the frame) of an accepted `in` into `out`, already `in`'s size. */
	void deblurRegion(const cv::Mat &in, cv::Mat &out, const cv::Rect &region);

	static constexpr int kTransformSize = 1024; /* the filter's response sampled this finely: four times the widest filter */

	MotionDeblurConfig config_;
	int maxWidth_ = 0;
	int radius_ = 0;
	std::vector<double> cosines_; /* cos(2 pi j / kTransformSize) */
	std::vector<double> response_; /* the filter's response at each frequency up to half the sampling */
	std::vector<float> taps_;     /* w[0] .. w[max_radius] */
	std::vector<float> row_;      /* a row with max_radius mirrored pixels either side */
	std::vector<float> sum_;      /* the row's filtered values */
	std::uint64_t framesDeblurred_ = 0, streaksClipped_ = 0;
};

} /* namespace wayword::textspot */
