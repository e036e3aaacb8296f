#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "centred_camera.h"
#include "wayword/textspot/junction_decoder.h"
#include "wayword/textspot/wall_rectifier.h"

using namespace wayword;
using namespace wayword::textspot;

namespace {

const std::vector<std::string> kLexicon = {"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO", "OUR", "FATHERS"};

/* The word in capitals with `margin` px of plate around it. */
cv::Mat render(const std::string &text, int margin = 6)
{
	int base = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, 1.5, 3, &base);
	cv::Mat canvas(size.height + 2 * margin, size.width + 2 * margin, CV_8UC1, cv::Scalar(215));
	cv::putText(canvas, text, cv::Point(margin, size.height + margin), cv::FONT_HERSHEY_DUPLEX, 1.5, cv::Scalar(35), 3, cv::LINE_AA);
	return canvas;
}

/*
 * A sign on a wall turned by `angle` about the vertical, seen by a 1280x720 camera,
 * with the registered depth frame of that wall (same optical centre, 320x180).
 */
struct SlantedSign {
	geometry::PinholeCamera rgb = test::centredCamera(1280, 720, 1000.0), depth = test::centredCamera(320, 180, 250.0);
	cv::Mat image;
	std::vector<std::uint16_t> depthPixels;
	cv::Rect bounds; /* the sign's word in the image */
	Eigen::Vector3d gravity{0.0, 1.0, 0.0}; /* down, camera frame */

	/*
	 * `right`: the direction the text runs along the wall, (cos angle, 0, sin angle);
	 * `centre`: where the sign's centre is, camera frame (m); `roll`: the camera rolled
	 * about its optical axis by this much (radians), gravity's down then (sin roll, cos
	 * roll, 0) in its frame, as the sign's own down is.
	 */
	SlantedSign(const std::string &text, double angle, int plate = 1, const Eigen::Vector3d &centre = {0.0, 0.0, 2.0}, double roll = 0.0)
	{
		const cv::Mat sign = render(text, plate); /* 1: bounds frame the letters, as word windows do */
		const Eigen::AngleAxisd rolled(-roll, Eigen::Vector3d::UnitZ());
		const Eigen::Vector3d right = rolled * Eigen::Vector3d(std::cos(angle), 0.0, std::sin(angle)), down = rolled * Eigen::Vector3d(0.0, 1.0, 0.0);
		gravity = down;
		const double metresPerPixel = 0.5 / sign.cols;
		/* Sign pixel -> wall point -> image pixel. */
		Eigen::Matrix3d M;
		M.col(0) = right * metresPerPixel;
		M.col(1) = down * metresPerPixel;
		M.col(2) = centre - right * (0.5 * sign.cols * metresPerPixel) - down * (0.5 * sign.rows * metresPerPixel);
		Eigen::Matrix3d K;
		K << rgb.fx, 0, rgb.cx, 0, rgb.fy, rgb.cy, 0, 0, 1;
		const Eigen::Matrix3d H = K * M;
		cv::Matx33d map;
		for (int r = 0; r < 3; ++r)
			for (int c = 0; c < 3; ++c)
				map(r, c) = H(r, c);
		image = cv::Mat(720, 1280, CV_8UC1, cv::Scalar(215));
		cv::warpPerspective(sign, image, map, image.size(), cv::INTER_AREA, cv::BORDER_TRANSPARENT);
		std::vector<cv::Point2f> corners = {{0, 0}, {static_cast<float>(sign.cols), 0}, {static_cast<float>(sign.cols), static_cast<float>(sign.rows)},
						    {0, static_cast<float>(sign.rows)}};
		cv::perspectiveTransform(corners, corners, map);
		bounds = cv::boundingRect(corners);
		/* The wall n.p = d, n towards the camera. */
		const Eigen::Vector3d normal = right.cross(down).normalized() * (right.cross(down).z() > 0 ? -1.0 : 1.0);
		const double d = normal.dot(centre);
		depthPixels.assign(static_cast<std::size_t>(depth.width * depth.height), 0);
		for (int v = 0; v < depth.height; ++v)
			for (int u = 0; u < depth.width; ++u) {
				const Eigen::Vector3d ray((u - depth.cx) / depth.fx, (v - depth.cy) / depth.fy, 1.0);
				const double z = d / normal.dot(ray);
				if (z > 0.3 && z < 8.0)
					depthPixels[static_cast<std::size_t>(v * depth.width + u)] = static_cast<std::uint16_t>(std::lround(z * 1000.0));
			}
	}

	geometry::DepthImageView depthView() const { return {depthPixels.data(), depth.width, depth.height, 1000.0}; }
};

/* Rows holding ink (darker than the plate) within columns [x0, x1) of a crop. */
int inkRows(const cv::Mat &crop, int x0, int x1)
{
	int rows = 0;
	for (int y = 0; y < crop.rows; ++y) {
		double darkest = 255.0;
		cv::minMaxLoc(crop(cv::Rect(x0, y, x1 - x0, 1)), &darkest);
		rows += darkest < 110.0;
	}
	return rows;
}

/* Ink height at the crop's right end over that at its left end (1: no perspective taper left). */
double taper(const cv::Mat &crop)
{
	int first = 0, last = crop.cols - 1;
	while (first < last && inkRows(crop, first, first + 1) == 0)
		++first;
	while (last > first && inkRows(crop, last, last + 1) == 0)
		--last;
	const int quarter = std::max(1, (last - first) / 4);
	return static_cast<double>(inkRows(crop, last - quarter, last + 1)) / std::max(1, inkRows(crop, first, first + quarter));
}

JunctionDecoder frontalDecoder()
{
	JunctionDecoder decoder(kLexicon);
	decoder.clearModels();
	for (std::size_t w = 0; w < kLexicon.size(); ++w)
		EXPECT_TRUE(decoder.learn(render(kLexicon[w]), static_cast<int>(w)));
	return decoder;
}

} /* namespace */

/*
 * A sign at 60 degrees, and a word window that frames only its left part (as word
 * windows often do): rectified onto the wall and searched, the word is read; the
 * window as it is reads worse. Rectifying and reading allocate nothing.
 */
TEST(WallRectifier, ReadsASlantedSignFromAPartialWindow)
{
	const SlantedSign scene("FATHERS", 60.0 * M_PI / 180.0);
	ASSERT_GT(scene.bounds.width, 40);
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	rectifier.setDepth(scene.depthView());
	JunctionDecoder decoder = frontalDecoder();
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = 0.85f * static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	cv::Mat frontal;
	ASSERT_TRUE(rectifier.rectify(scene.image, window, frontal));
	EXPECT_GT(frontal.cols, frontal.rows * 2) << "a frontal crop is as wide as the word is";
	const Decoded searched = decoder.decode(frontal, true);

	EXPECT_EQ(searched.best, 7) << "best " << searched.best << " score " << searched.score;
	const cv::Rect box(static_cast<int>(window.x), static_cast<int>(window.y), static_cast<int>(window.width), static_cast<int>(window.height));
	const Decoded plain = decoder.decode(scene.image(box));
	EXPECT_GT(searched.score, plain.best == 7 ? plain.score : 0.0f);
	/* Where the search placed the word, back in the image: inside the sign's bounds, not just the window. */
	float u0 = 0, v0 = 0, u1 = 0, v1 = 0;
	rectifier.toImage(searched.from * static_cast<float>(frontal.cols), 0.5f * static_cast<float>(frontal.rows), u0, v0);
	rectifier.toImage(searched.to * static_cast<float>(frontal.cols), 0.5f * static_cast<float>(frontal.rows), u1, v1);
	EXPECT_NEAR(u0, scene.bounds.x, 0.15 * scene.bounds.width);
	EXPECT_NEAR(u1, scene.bounds.x + scene.bounds.width, 0.15 * scene.bounds.width);

	cv::Mat again;
	{
		wayword::test::AllocationScope scope;
		for (int i = 0; i < 3; ++i)
			ASSERT_TRUE(rectifier.rectify(scene.image, window, again));
		EXPECT_EQ(scope.allocations(), 0u) << "rectify";
	}
	wayword::test::AllocationScope scope;
	for (int i = 0; i < 3; ++i)
		(void)decoder.decode(again, true);
	EXPECT_EQ(scope.allocations(), 0u) << "decode";
}

/*
 * A sign on a corridor's right-hand wall, which runs nearly along the optical axis:
 * the text runs towards the camera, (-0.05, 0, -1), seen about 70 degrees off its
 * normal. The direction along the wall then has next to no x component, and which way
 * is image-right must come from how a point moving along it projects: taken from the
 * sign of that x component, the crop came out mirrored (its left end on the image's
 * right). From depth and on an assumed wall, the crop runs as the image does, and reads.
 */
TEST(WallRectifier, KeepsTheTextLeftToRightOnAGrazingSideWall)
{
	const SlantedSign scene("FATHERS", std::atan2(-1.0, -0.05), 1, {0.6, 0.0, 1.5});
	ASSERT_GT(scene.bounds.width, 40);
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	JunctionDecoder decoder = frontalDecoder();
	const auto runsLeftToRight = [](const WallRectifier &r, const cv::Mat &crop) {
		float uLeft = 0, vLeft = 0, uRight = 0, vRight = 0;
		r.toImage(0.0f, 0.5f * static_cast<float>(crop.rows), uLeft, vLeft);
		r.toImage(static_cast<float>(crop.cols - 1), 0.5f * static_cast<float>(crop.rows), uRight, vRight);
		return uLeft < uRight;
	};
	WallRectifier fromDepth(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	fromDepth.setDepth(scene.depthView());
	cv::Mat crop;
	ASSERT_TRUE(fromDepth.rectify(scene.image, window, crop));
	EXPECT_TRUE(runsLeftToRight(fromDepth, crop)) << "from depth";
	EXPECT_EQ(decoder.decode(crop, true).best, 7) << "from depth";

	RectifierConfig config;
	ASSERT_TRUE(parseAssumedWalls("-70", config.assumed_walls));
	WallRectifier assumed(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	assumed.setDepth({nullptr, 0, 0, 1000.0});
	ASSERT_TRUE(assumed.rectifyAssumed(scene.image, window, 0, crop));
	EXPECT_TRUE(runsLeftToRight(assumed, crop)) << "on the assumed wall";
	EXPECT_EQ(decoder.decode(crop, true).best, 7) << "on the assumed wall";
}

/*
 * A phone rolled 20 degrees before a sign seen head-on: the crop's vertical is
 * gravity's (setDown), so the sign's letters stand upright in it, where the image's
 * own up would leave them leaning 20 degrees (the text line's framing, off here, would
 * only shear them level).
 */
TEST(WallRectifier, StandsTheCropUprightWithGravityWhenThePhoneIsRolled)
{
	const double roll = 20.0 * M_PI / 180.0;
	const SlantedSign scene("FATHERS", 0.0, 1, {0.0, 0.0, 2.0}, roll);
	EXPECT_NEAR(scene.gravity.x(), std::sin(roll), 1e-9);
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	RectifierConfig config;
	config.frame_text_line = false;
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	rectifier.setDepth(scene.depthView());
	rectifier.setDown(scene.gravity);
	cv::Mat crop;
	ASSERT_TRUE(rectifier.rectify(scene.image, window, crop));
	/* The crop's column from bottom to top, in the image: gravity's up there, (-sin roll, -cos roll). */
	float ub = 0, vb = 0, ut = 0, vt = 0;
	const float x = 0.5f * static_cast<float>(crop.cols);
	rectifier.toImage(x, static_cast<float>(crop.rows - 1), ub, vb);
	rectifier.toImage(x, 0.0f, ut, vt);
	const double length = std::hypot(ut - ub, vt - vb);
	ASSERT_GT(length, 1.0);
	EXPECT_NEAR(static_cast<double>(ut - ub) / length, -std::sin(roll), 0.02);
	EXPECT_NEAR(static_cast<double>(vt - vb) / length, -std::cos(roll), 0.02);
	/* And framed on its text line, as the spotter crops it, it reads. */
	WallRectifier framing(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	framing.setDepth(scene.depthView());
	framing.setDown(scene.gravity);
	ASSERT_TRUE(framing.rectify(scene.image, window, crop));
	JunctionDecoder decoder = frontalDecoder();
	EXPECT_EQ(decoder.decode(crop, true).best, 7);
}

/*
 * A window framing a whole plate, the word small inside it, at 45 degrees: the
 * frontal crop is brought to the word's line, its letters three quarters of the
 * crop's height as the decoder's models have them.
 */
TEST(WallRectifier, FramesTheTextLineOfALooseWindow)
{
	const SlantedSign scene("SEVEN", 45.0 * M_PI / 180.0, 18);
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	rectifier.setDepth(scene.depthView());
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	cv::Mat frontal;
	ASSERT_TRUE(rectifier.rectify(scene.image, window, frontal));
	EXPECT_EQ(rectifier.framed(), 1u);
	const RectifierConfig config;
	EXPECT_EQ(frontal.rows, config.framed_height) << "framed at the decoder's height, the line found at the first crop's";
	TextLineFinder lines(480, 64);
	TextLine line;
	ASSERT_TRUE(lines.find(frontal, line));
	EXPECT_NEAR(line.height, config.text_fraction * static_cast<float>(frontal.rows), 0.2f * static_cast<float>(frontal.rows));
	EXPECT_NEAR(line.centre, 0.5f * static_cast<float>(frontal.rows - 1), 2.5f);
	EXPECT_NEAR(line.slope, 0.0f, 0.03f);
	/* Framed on the line, only a margin of the wall beside its ink is kept: the whole widened window is wider. */
	EXPECT_LT(line.left, 1.6f * line.height) << "a margin of 1.5 line heights, give or take the letters' side bearings";
	EXPECT_GT(line.left, 1.2f * line.height);
	RectifierConfig whole;
	whole.text_margin = -1.0f;
	WallRectifier wide(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, whole);
	wide.setDepth(scene.depthView());
	cv::Mat wider;
	ASSERT_TRUE(wide.rectify(scene.image, window, wider));
	EXPECT_GT(wider.cols, frontal.cols + 20);

	/* Without framing the same window's crop holds the whole plate: the letters take far less of it. */
	RectifierConfig loose;
	loose.frame_text_line = false;
	WallRectifier plain(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, loose);
	plain.setDepth(scene.depthView());
	ASSERT_TRUE(plain.rectify(scene.image, window, frontal));
	EXPECT_EQ(frontal.rows, loose.height);
	ASSERT_TRUE(lines.find(frontal, line));
	EXPECT_LT(line.height, 0.5f * static_cast<float>(frontal.rows));
	EXPECT_EQ(plain.framed(), 0u);

	/* framed_height 0: framed at the first crop's height, the line still text_fraction of it. */
	RectifierConfig tall;
	tall.framed_height = 0;
	WallRectifier same(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, tall);
	same.setDepth(scene.depthView());
	ASSERT_TRUE(same.rectify(scene.image, window, frontal));
	EXPECT_EQ(frontal.rows, tall.height);
	ASSERT_TRUE(lines.find(frontal, line));
	EXPECT_NEAR(line.height, tall.text_fraction * static_cast<float>(frontal.rows), 0.2f * static_cast<float>(frontal.rows));
}

/*
 * Each crop pixel is the image bilinearly sampled where toImage() puts the pixel's
 * centre, edges replicated: the sampler projects four positions at a time in single
 * precision and skips the clamping where all four lie inside the image, which must
 * change no pixel by more than a level. A window in the middle, and one at the image's left
 * edge whose widened footprint reaches outside it.
 */
TEST(WallRectifier, SamplesThroughTheHomographyPixelByPixel)
{
	SlantedSign scene("SCORE", 50.0 * M_PI / 180.0, 4);
	/* Texture everywhere, as sharp as a camera's (every sample is tested): noise blurred over a pixel or two. */
	cv::randu(scene.image, 0, 256);
	cv::GaussianBlur(scene.image, scene.image, cv::Size(0, 0), 1.5);
	cv::normalize(scene.image, scene.image, 0, 255, cv::NORM_MINMAX);
	RectifierConfig config;
	config.frame_text_line = false; /* one pass, whose homography toImage() holds */
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	rectifier.setDepth(scene.depthView());
	const auto bilinear = [&scene](float u, float v) {
		const float cu = std::clamp(u, 0.0f, 1279.0f), cv = std::clamp(v, 0.0f, 719.0f);
		const int u0 = static_cast<int>(cu), v0 = static_cast<int>(cv), u1 = std::min(u0 + 1, 1279), v1 = std::min(v0 + 1, 719);
		const float fu = cu - static_cast<float>(u0), fv = cv - static_cast<float>(v0);
		const auto at = [&scene](int x, int y) { return static_cast<float>(scene.image.at<std::uint8_t>(y, x)); };
		const float top = at(u0, v0) + fu * (at(u1, v0) - at(u0, v0)), bottom = at(u0, v1) + fu * (at(u1, v1) - at(u0, v1));
		return top + fv * (bottom - top);
	};
	/* The word's window; the same size at the image's left edge; and in its top-left corner, where the footprint's rectangle on the wall reaches outside the image. */
	const cv::Point2f places[3] = {{static_cast<float>(scene.bounds.x), static_cast<float>(scene.bounds.y)}, {2.0f, static_cast<float>(scene.bounds.y)}, {2.0f, 2.0f}};
	for (const cv::Point2f &place : places) {
		Proposal window;
		window.x = place.x, window.y = place.y;
		window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
		cv::Mat crop;
		ASSERT_TRUE(rectifier.rectify(scene.image, window, crop)) << "window at " << place;
		int worst = 0, outside = 0;
		for (int y = 0; y < crop.rows; ++y)
			for (int x = 0; x < crop.cols; ++x) {
				float u = 0.0f, v = 0.0f;
				rectifier.toImage(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, u, v);
				outside += u < 0.0f || v < 0.0f;
				const int expected = static_cast<int>(std::lround(bilinear(u, v)));
				worst = std::max(worst, std::abs(expected - static_cast<int>(crop.at<std::uint8_t>(y, x))));
			}
		EXPECT_LE(worst, 1) << "window at " << place << ": " << crop.cols << " x " << crop.rows;
		if (place.y < 10.0f) {
			EXPECT_GT(outside, 0) << "the footprint reaches past the image's corner";
		}
	}
}

TEST(WallRectifier, LeavesWindowsWithoutAWallAlone)
{
	const SlantedSign scene("FOUR", 0.3);
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	cv::Mat frontal;
	rectifier.setDepth({nullptr, 0, 0, 1000.0});
	EXPECT_FALSE(rectifier.rectify(scene.image, window, frontal)) << "no depth frame";
	EXPECT_EQ(rectifier.lastMiss(), RectifyMiss::kNoDepthFrame);
	const std::vector<std::uint16_t> none(scene.depthPixels.size(), 0);
	rectifier.setDepth({none.data(), scene.depth.width, scene.depth.height, 1000.0});
	EXPECT_FALSE(rectifier.rectify(scene.image, window, frontal)) << "no readings";
	EXPECT_EQ(rectifier.lastMiss(), RectifyMiss::kNoDepth);
	/* One distance everywhere but a strip: readings on a line span no plane. */
	std::vector<std::uint16_t> strip(scene.depthPixels.size(), 0);
	for (int u = 0; u < scene.depth.width; ++u)
		strip[static_cast<std::size_t>(scene.depth.height / 2 * scene.depth.width + u)] = 1500;
	rectifier.setDepth({strip.data(), scene.depth.width, scene.depth.height, 1000.0});
	const bool onStrip = rectifier.rectify(scene.image, window, frontal);
	rectifier.setDepth(scene.depthView());
	EXPECT_TRUE(rectifier.rectify(scene.image, window, frontal));
	EXPECT_EQ(rectifier.rectified(), 1u);
	EXPECT_EQ(rectifier.unrectified(), 3u);
	EXPECT_FALSE(onStrip);
	/* Every window without a wall is counted under its reason. */
	std::uint64_t byReason = 0;
	for (int m = 0; m < kRectifyMisses; ++m)
		byReason += rectifier.unrectified(static_cast<RectifyMiss>(m));
	EXPECT_EQ(byReason, rectifier.unrectified());
	EXPECT_EQ(rectifier.unrectified(RectifyMiss::kNoDepthFrame), 1u);
	EXPECT_EQ(rectifier.unrectified(RectifyMiss::kNoDepth) + rectifier.unrectified(RectifyMiss::kNoPlane), 2u) << "the strip: too few readings or no plane";
	EXPECT_STREQ(rectifyMissName(RectifyMiss::kNoPlane), "no plane");
}

/*
 * The same sign at 60 degrees where the depth frame shows nothing (beyond its range):
 * on a wall assumed at the sign's turn the window is rectified as from depth (a crop
 * as wide as the depth-rectified one, its far letters as tall as its near ones) and
 * read; on the wall turned the other way the perspective taper is doubled.
 * Rectifying on an assumed wall allocates nothing.
 */
TEST(WallRectifier, RectifiesOntoAnAssumedWallWhereDepthShowsNone)
{
	const SlantedSign scene("FATHERS", 60.0 * M_PI / 180.0);
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	WallRectifier fromDepth(scene.rgb, scene.depth, Eigen::Isometry3d::Identity());
	fromDepth.setDepth(scene.depthView());
	cv::Mat reference;
	ASSERT_TRUE(fromDepth.rectify(scene.image, window, reference));
	const int referenceWidth = reference.cols;

	RectifierConfig config;
	ASSERT_TRUE(parseAssumedWalls("60,-60", config.assumed_walls));
	WallRectifier assumed(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	assumed.setDepth({nullptr, 0, 0, 1000.0});
	ASSERT_EQ(assumed.assumedWalls(), 2);
	cv::Mat frontal, turnedAway;
	EXPECT_FALSE(assumed.rectify(scene.image, window, frontal)) << "no depth frame";
	ASSERT_TRUE(assumed.rectifyAssumed(scene.image, window, 1, turnedAway));
	const double wrongTaper = taper(turnedAway);
	ASSERT_TRUE(assumed.rectifyAssumed(scene.image, window, 0, frontal));
	EXPECT_NEAR(frontal.cols, referenceWidth, 0.15 * referenceWidth) << "as wide as rectified from depth";
	EXPECT_NEAR(taper(frontal), 1.0, 0.06) << "far letters as tall as near ones";
	EXPECT_NEAR(taper(reference), 1.0, 0.06) << "as from depth";
	EXPECT_LT(wrongTaper, 0.9) << "the wall turned the wrong way leaves the far end smaller";
	JunctionDecoder decoder = frontalDecoder();
	const Decoded read = decoder.decode(frontal, true);
	EXPECT_EQ(read.best, 7) << "score " << read.score;
	EXPECT_FALSE(assumed.rectifyAssumed(scene.image, window, 2, frontal)) << "no third wall";
	EXPECT_EQ(assumed.assumed(), 2u);
	wayword::test::AllocationScope scope;
	for (int i = 0; i < 3; ++i)
		ASSERT_TRUE(assumed.rectifyAssumed(scene.image, window, 0, frontal));
	EXPECT_EQ(scope.allocations(), 0u);
}

TEST(WallRectifier, AssumedWallListsNameTheBadItem)
{
	std::vector<float> turns = {1.0f};
	ASSERT_TRUE(parseAssumedWalls("", turns));
	EXPECT_TRUE(turns.empty());
	ASSERT_TRUE(parseAssumedWalls("0", turns));
	ASSERT_TRUE(parseAssumedWalls(" none ", turns));
	EXPECT_TRUE(turns.empty());
	ASSERT_TRUE(parseAssumedWalls("0, 60,-60", turns));
	EXPECT_EQ(turns, (std::vector<float>{0.0f, 60.0f, -60.0f}));
	const std::pair<const char *, const char *> bad[] = {
		{"0,x", "'x' is not a number"}, {"0,,60", "'' is not a number"}, {"0,", "ends with a comma"},
		{"90", "outside -80..80"}, {"nan", "not a number"}, {"60deg", "'60deg'"},
	};
	for (const auto &[text, expected] : bad) {
		std::vector<float> kept = {5.0f};
		const Status parsed = parseAssumedWalls(text, kept);
		ASSERT_FALSE(parsed) << text;
		EXPECT_NE(parsed.message().find(expected), std::string::npos) << parsed.message();
		EXPECT_EQ(kept, std::vector<float>{5.0f}) << "left as it was";
	}
}

/*
 * Where the depth shows nothing, the text's own taper tells which way its wall is
 * turned: the rows of a sign seen at an angle meet at the vanishing point of the
 * wall's horizontal direction. Signs turned either way from 20 to 75 degrees,
 * framed by their bounds: the side is right and the turn within 15 degrees (its
 * size is coarse: the ends of a word differ by a pixel or two between 65 and 80
 * degrees). Near head-on it tells no side. Reading it allocates nothing.
 */
TEST(WallRectifier, ReadsWhichWayTheWallTurnsFromTheTextsTaper)
{
	RectifierConfig config;
	ASSERT_TRUE(parseAssumedWalls("0,70,-70", config.assumed_walls));
	for (const double degrees : {-75.0, -60.0, -35.0, -20.0, 0.0, 20.0, 50.0, 70.0, 75.0}) {
		const SlantedSign scene("FATHERS", degrees * M_PI / 180.0, 8);
		Proposal window;
		window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
		window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
		WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
		double turn = 0.0;
		ASSERT_TRUE(rectifier.turnFromText(scene.image, window, turn)) << degrees;
		const bool clear = std::abs(degrees) >= 35.0; /* nearer head-on the ends of a word differ by less than a pixel */
		if (clear) {
			EXPECT_NEAR(turn * 180.0 / M_PI, degrees, 15.0);
		}
		const WallSide side = rectifier.textSide(scene.image, window);
		const WallSide expected = degrees > 0.0 ? WallSide::kPositive : degrees < 0.0 ? WallSide::kNegative : WallSide::kHeadOn;
		if (clear) {
			EXPECT_EQ(side, expected) << degrees << " read as " << turn * 180.0 / M_PI;
		} else {
			EXPECT_TRUE(side == WallSide::kHeadOn || side == expected) << degrees << " read as " << turn * 180.0 / M_PI << ": never the wrong side";
		}
		EXPECT_TRUE(rectifier.assumedWallOnSide(0, side)) << "head-on is on every side";
		EXPECT_EQ(rectifier.assumedWallOnSide(1, side), side == WallSide::kPositive);
		EXPECT_EQ(rectifier.assumedWallOnSide(2, side), side == WallSide::kNegative);
		EXPECT_EQ(rectifier.offSide(), side == WallSide::kHeadOn ? 2u : 1u);
		wayword::test::AllocationScope scope;
		ASSERT_TRUE(rectifier.turnFromText(scene.image, window, turn));
		EXPECT_EQ(scope.allocations(), 0u) << degrees;
	}
}

/* Every wall is tried where there is nothing to choose: the walls assumed all turn one way, or the choice is off. */
TEST(WallRectifier, ReadsNoSideWhereThereIsNothingToChoose)
{
	const SlantedSign scene("FATHERS", 60.0 * M_PI / 180.0, 8);
	Proposal window;
	window.x = static_cast<float>(scene.bounds.x), window.y = static_cast<float>(scene.bounds.y);
	window.width = static_cast<float>(scene.bounds.width), window.height = static_cast<float>(scene.bounds.height);
	RectifierConfig config;
	ASSERT_TRUE(parseAssumedWalls("0,60", config.assumed_walls));
	WallRectifier oneWay(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	EXPECT_EQ(oneWay.textSide(scene.image, window), WallSide::kAny);
	EXPECT_TRUE(oneWay.assumedWallOnSide(1, WallSide::kAny));
	ASSERT_TRUE(parseAssumedWalls("60,-60", config.assumed_walls));
	config.assumed_walls_on_text_side = false;
	WallRectifier off(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	EXPECT_EQ(off.textSide(scene.image, window), WallSide::kAny);
	config.assumed_walls_on_text_side = true;
	WallRectifier on(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	EXPECT_EQ(on.textSide(scene.image, window), WallSide::kPositive);
	EXPECT_EQ(on.sided(), 1u);
}

/*
 * A plain wall shows no text to read a turn from, nor does a window reaching beyond
 * the frame over nothing: only head-on walls are tried there.
 */
TEST(WallRectifier, ReadsNoTurnWhereTheWindowHoldsNoText)
{
	const SlantedSign scene("FATHERS", 0.0);
	RectifierConfig config;
	ASSERT_TRUE(parseAssumedWalls("0,77,-77", config.assumed_walls));
	WallRectifier rectifier(scene.rgb, scene.depth, Eigen::Isometry3d::Identity(), {}, config);
	Proposal window;
	window.x = 100.0f, window.y = 100.0f, window.width = 200.0f, window.height = 40.0f; /* away from the sign */
	double turn = 0.0;
	EXPECT_FALSE(rectifier.turnFromText(scene.image, window, turn));
	EXPECT_EQ(rectifier.textSide(scene.image, window), WallSide::kHeadOn);
	EXPECT_TRUE(rectifier.assumedWallOnSide(0, WallSide::kHeadOn));
	EXPECT_FALSE(rectifier.assumedWallOnSide(1, WallSide::kHeadOn));
	EXPECT_FALSE(rectifier.assumedWallOnSide(2, WallSide::kHeadOn));
	EXPECT_FALSE(rectifier.assumedWallOnSide(3, WallSide::kAny)) << "no fourth wall";
	window.x = 1270.0f;
	EXPECT_FALSE(rectifier.turnFromText(scene.image, window, turn));
}
