#pragma once

#include <cstdint>
#include <vector>

namespace wayword::textspot {

/* One 8-bit grey image without ownership: what the detectors read. */
struct GrayView {
	const std::uint8_t *data = nullptr;
	int width = 0, height = 0, stride = 0;
	std::uint8_t at(int x, int y) const { return data[y * stride + x]; }
};

/*
 * ImagePyramid: a Gaussian pyramid of 8-bit images, each level half the size of the
 * one below (a separable [1 4 6 4 1]/16 filter, then every other pixel), in buffers
 * sized once for the largest image. Written here rather than with cv::pyrDown, whose
 * row buffers come from the heap on every call.
 *
 * Thread contract: thread-bound. Ownership: owns its buffers; levels() views stay
 * valid until the next build().
 */
class ImagePyramid
{
public:
	ImagePyramid(int max_width, int max_height, int levels);

	/* Level 0 is `image` itself (not copied); false when it exceeds the capacity. */
	bool build(const GrayView &image);

	int levels() const { return levels_; }
	const GrayView &level(int i) const { return views_[static_cast<std::size_t>(i)]; }

private:
	int maxWidth_, maxHeight_, levels_;
	std::vector<std::vector<std::uint8_t>> storage_;
	std::vector<GrayView> views_;
	std::vector<std::uint16_t> columns_; /* the vertical pass of one output row, two replicated columns either side */
};

} /* namespace wayword::textspot */
