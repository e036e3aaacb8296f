#include "wayword/textspot/wall_rectifier.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>


namespace wayword::textspot {

namespace {

/*
 * The wall is fitted over more than the word: a window of 30 px is about 8 depth pixels
 * tall, and at 3 m the depth noise (a few cm) is as large as its extent, so its
 * readings alone rarely span a plane. Over the support region the depth of a wall
 * seen at a grazing angle varies widely, which is no depth edge.
 */
geometry::WordPointConfig planeConfig(geometry::WordPointConfig points, const RectifierConfig &config)
{
	points.max_relative_spread = std::max(points.max_relative_spread, static_cast<double>(config.plane_max_relative_spread));
	points.max_visits = config.plane_max_visits;
	return points;
}

/*
 * The tallest region read for a text's taper: the tallest word window (120 px) with a
 * quarter of its height above and below. Taller windows (near signs, which the depth
 * camera sees) are tried on head-on walls only.
 */
constexpr int kTaperMaxHeight = 180;
/* Walls searched for a text's taper: every kTaperStepDeg up to kTaperSteps steps either way (80 degrees). */
constexpr double kTaperStepDeg = 10.0;
constexpr std::size_t kTaperSteps = 8;
static_assert(2 * kTaperSteps + 1 <= TextVanishingFinder::kMaxCandidates, "the taper finder reads every wall searched");

/* A gravity-vertical wall facing the camera, turned about the vertical: down x facing points to the camera's left, so a positive turn sends the wall's right end away. */
Eigen::Vector3d turnedWall(const Eigen::Vector3d &facing, const Eigen::Vector3d &down, double turn)
{
	return std::cos(turn) * facing - std::sin(turn) * down.cross(facing);
}

} /* namespace */

Status parseAssumedWalls(const std::string &list, std::vector<float> &turns)
{
	std::vector<float> parsed;
	std::size_t at = 0;
	/* "none" says it outright: no wall is assumed. */
	const std::size_t first = list.find_first_not_of(" \t"), last = list.find_last_not_of(" \t");
	if (first != std::string::npos && list.compare(first, last - first + 1, "none") == 0)
		at = list.size();
	while (at < list.size()) {
		const std::size_t comma = std::min(list.find(',', at), list.size());
		const std::string item = list.substr(at, comma - at);
		char *end = nullptr;
		errno = 0;
		const double degrees = std::strtod(item.c_str(), &end);
		while (end && (*end == ' ' || *end == '\t'))
			++end;
		if (item.empty() || end == item.c_str() || *end != '\0' || errno != 0 || !std::isfinite(degrees))
			return makeError(StatusCode::kParseError, "assumed walls '", list, "': '", item, "' is not a number of degrees");
		if (degrees < -80.0 || degrees > 80.0)
			return makeError(StatusCode::kOutOfRange, "assumed walls '", list, "': ", degrees, " is outside -80..80 degrees");
		parsed.push_back(static_cast<float>(degrees));
		at = comma + 1;
		if (comma + 1 == list.size())
			return makeError(StatusCode::kParseError, "assumed walls '", list, "': ends with a comma");
	}
	turns = std::move(parsed);
	return Status::ok();
}

WallRectifier::WallRectifier(const geometry::PinholeCamera &rgb, const geometry::PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
			     const geometry::WordPointConfig &points, const RectifierConfig &config)
	: rgb_(rgb), points_(rgb, depth, T_rgb_depth, planeConfig(points, config)), config_(config), lines_(config.max_width, config.height),
	  surfaces_(rgb, depth, T_rgb_depth, config.priors), vanishing_(std::max(1, rgb.width), kTaperMaxHeight)
{
	buffer_.create(config_.height, config_.max_width, CV_8UC1);
	candidates_.resize(2 * kTaperSteps + 1);
	const auto turned = [&](bool positive) {
		return std::any_of(config_.assumed_walls.begin(), config_.assumed_walls.end(), [&](float t) { return positive ? t > 0.0f : t < 0.0f; });
	};
	turnedBothWays_ = turned(true) && turned(false);
}

const geometry::SurfacePriors &WallRectifier::surfaces()
{
	if (surfacesStale_) {
		surfaces_.update(depth_, down_);
		surfacesStale_ = false;
	}
	return surfaces_;
}

float WallRectifier::roll() const
{
	/* Gravity's image direction is (down.x, down.y); with no roll it points straight down the image. */
	return static_cast<float>(std::atan2(-down_.x(), down_.y()));
}

bool WallRectifier::rectify(const cv::Mat &gray, const Proposal &window, cv::Mat &out)
{
	const float sx0 = std::max(0.0f, window.x - config_.grow * window.height), sx1 = std::min(static_cast<float>(gray.cols - 1), window.x + window.width + config_.grow * window.height);
	const float sy0 = std::max(0.0f, window.y - config_.plane_support * window.height), sy1 = std::min(static_cast<float>(gray.rows - 1), window.y + window.height + config_.plane_support * window.height);
	const float quad[8] = {sx0, sy0, sx1, sy0, sx1, sy1, sx0, sy1};
	if (!depth_.pixels)
		return miss(RectifyMiss::kNoDepthFrame);
	geometry::WordPoint point;
	switch (points_.estimate(quad, depth_, point)) {
	case geometry::WordPointOutcome::kOk: break;
	case geometry::WordPointOutcome::kNoDepth: return miss(RectifyMiss::kNoDepth);
	case geometry::WordPointOutcome::kDepthEdge: return miss(RectifyMiss::kDepthEdge);
	case geometry::WordPointOutcome::kBadQuad: return miss(RectifyMiss::kBadQuad);
	}
	if (point.normal_camera.isZero())
		return miss(RectifyMiss::kNoPlane);
	if (!warpOnto(gray, window, point.normal_camera.normalized(), point.point_camera, out))
		return miss(RectifyMiss::kNoFit);
	++rectified_;
	return true;
}

bool WallRectifier::miss(RectifyMiss why)
{
	++misses_[static_cast<std::size_t>(why)];
	lastMiss_ = why;
	return false;
}

const char *rectifyMissName(RectifyMiss miss)
{
	switch (miss) {
	case RectifyMiss::kNoDepthFrame: return "no depth frame";
	case RectifyMiss::kNoDepth: return "no depth";
	case RectifyMiss::kDepthEdge: return "depth edge";
	case RectifyMiss::kBadQuad: return "ray misses the surface";
	case RectifyMiss::kNoPlane: return "no plane";
	case RectifyMiss::kNoFit: return "footprint does not fit";
	case RectifyMiss::kCount: break;
	}
	return "?";
}

bool WallRectifier::facingOf(const Proposal &window, Eigen::Vector3d &ray, Eigen::Vector3d &facing) const
{
	if (down_.squaredNorm() < 1e-12)
		return false;
	const Eigen::Vector2d c = rgb_.undistortPixel({window.x + 0.5f * window.width, window.y + 0.5f * window.height});
	ray = Eigen::Vector3d(c.x(), c.y(), 1.0).normalized();
	const Eigen::Vector3d down = down_.normalized();
	facing = -(ray - ray.dot(down) * down);
	if (facing.norm() < 0.3) /* looking straight up or down: no wall to assume */
		return false;
	facing.normalize();
	return true;
}

bool WallRectifier::rectifyAssumed(const cv::Mat &gray, const Proposal &window, int k, cv::Mat &out)
{
	/* The wall through the window's centre, one metre out (the crop's scale does not depend on it). */
	Eigen::Vector3d ray, facing;
	if (k < 0 || k >= assumedWalls() || !facingOf(window, ray, facing))
		return false;
	const double turn = static_cast<double>(config_.assumed_walls[static_cast<std::size_t>(k)]) * M_PI / 180.0;
	if (!warpOnto(gray, window, turnedWall(facing, down_.normalized(), turn), ray, out))
		return false;
	++assumed_;
	return true;
}

bool WallRectifier::turnFromText(const cv::Mat &gray, const Proposal &window, double &turn)
{
	Eigen::Vector3d ray, facing;
	if (!facingOf(window, ray, facing))
		return false;
	const Eigen::Vector3d down = down_.normalized();
	/* Each wall's horizontal direction (down x its normal) through the pinhole: where the text's rows would meet. */
	const double step = kTaperStepDeg * M_PI / 180.0;
	const int half = static_cast<int>(kTaperSteps);
	for (int i = 0; i < static_cast<int>(candidates_.size()); ++i) {
		const Eigen::Vector3d h = down.cross(turnedWall(facing, down, (i - half) * step));
		candidates_[static_cast<std::size_t>(i)] = {rgb_.fx * h.x() + rgb_.cx * h.z(), rgb_.fy * h.y() + rgb_.cy * h.z(), h.z()};
	}
	/* The window and a quarter of its height above and below: its text's rows, and where a taller near end of them reaches. */
	const float grow = 0.25f * window.height;
	const cv::Rect region = cv::Rect(static_cast<int>(window.x), static_cast<int>(window.y - grow), static_cast<int>(window.width), static_cast<int>(window.height + 2.0f * grow)) &
				cv::Rect(0, 0, gray.cols, gray.rows);
	float position = 0.0f;
	if (vanishing_.find(gray, region, candidates_, position) < 0)
		return false;
	turn = static_cast<double>(position - static_cast<float>(half)) * step;
	return true;
}

WallSide WallRectifier::textSide(const cv::Mat &gray, const Proposal &window)
{
	if (!config_.assumed_walls_on_text_side || !turnedBothWays_)
		return WallSide::kAny;
	double turn = 0.0;
	if (!turnFromText(gray, window, turn) || std::abs(turn) < static_cast<double>(config_.text_side_min_deg) * M_PI / 180.0)
		return WallSide::kHeadOn;
	++sided_;
	return turn > 0.0 ? WallSide::kPositive : WallSide::kNegative;
}

bool WallRectifier::assumedWallOnSide(int k, WallSide side)
{
	if (k < 0 || k >= assumedWalls())
		return false;
	const float turn = config_.assumed_walls[static_cast<std::size_t>(k)];
	const bool headOn = std::abs(turn) < config_.text_side_min_deg;
	bool on = true;
	switch (side) {
	case WallSide::kAny: break;
	case WallSide::kHeadOn: on = headOn; break;
	case WallSide::kPositive: on = headOn || turn > 0.0f; break;
	case WallSide::kNegative: on = headOn || turn < 0.0f; break;
	}
	offSide_ += on ? 0 : 1;
	return on;
}

bool WallRectifier::warpOnto(const cv::Mat &gray, const Proposal &window, const Eigen::Vector3d &n, const Eigen::Vector3d &centre, cv::Mat &out)
{
	const double offset = n.dot(centre);
	/*
	 * The wall's axes: vertical is gravity's up laid onto the wall (signs stand
	 * upright whatever the phone's roll and pitch; the image's up where no gravity
	 * was set), horizontal points image-right.
	 */
	const Eigen::Vector3d upright = down_.squaredNorm() > 1e-12 ? Eigen::Vector3d(-down_.normalized()) : Eigen::Vector3d(0.0, -1.0, 0.0);
	Eigen::Vector3d up = upright - n * n.dot(upright);
	if (up.norm() < 0.3) /* a floor or ceiling seen from above or below: no upright text there */
		return false;
	up.normalize();
	/*
	 * Image-right where the crop is centred: a point moved along it from the centre
	 * moves right in the image (du ~ right.x * z - x * right.z). Not the sign of
	 * right.x(): along a wall seen at grazing incidence (a corridor's side wall, nearly
	 * parallel to the optical axis) that is about zero and flips with noise, and a
	 * crop taken the other way round is mirrored (MEN still read as MEN, its quad
	 * reversed; most words not read).
	 */
	Eigen::Vector3d right = up.cross(n).normalized();
	if (right.x() * centre.z() - centre.x() * right.z() < 0.0)
		right = -right;
	/* The widened window's corners on the wall, in the wall's axes around the word's centre. */
	const float gx = config_.grow * window.height, gy = config_.grow_vertical * window.height;
	const float x0 = std::max(0.0f, window.x - gx), x1 = std::min(static_cast<float>(gray.cols - 1), window.x + window.width + gx);
	const float y0 = std::max(0.0f, window.y - gy), y1 = std::min(static_cast<float>(gray.rows - 1), window.y + window.height + gy);
	const float grown[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
	double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9;
	for (int i = 0; i < 4; ++i) {
		const Eigen::Vector2d u = rgb_.undistortPixel({grown[2 * i], grown[2 * i + 1]});
		const Eigen::Vector3d ray(u.x(), u.y(), 1.0);
		const double along = n.dot(ray);
		if (std::abs(along) < 1e-6 || offset / along <= 0.0)
			return false;
		const Eigen::Vector3d p = ray * (offset / along) - centre;
		a0 = std::min(a0, p.dot(right)), a1 = std::max(a1, p.dot(right));
		b0 = std::min(b0, p.dot(up)), b1 = std::max(b1, p.dot(up));
	}
	const double metres = b1 - b0;
	const double aspect = (a1 - a0) / std::max(metres, 1e-6);
	if (!(metres > 0.0) || aspect > static_cast<double>(config_.max_aspect))
		return false;
	const int width = std::clamp(static_cast<int>(std::lround(aspect * config_.height)), 8, config_.max_width);
	/* Output pixel (x, y) -> wall point -> image pixel: one homography (the lens distortion is small at word scale). */
	const double sx = (a1 - a0) / width, sy = metres / config_.height;
	const Eigen::Vector3d origin = centre + right * a0 + up * b1;
	Eigen::Matrix3d M;
	M.col(0) = right * sx;
	M.col(1) = -up * sy;
	M.col(2) = origin + 0.5 * M.col(0) + 0.5 * M.col(1); /* pixel centres */
	Eigen::Matrix3d K;
	K << rgb_.fx, 0.0, rgb_.cx, 0.0, rgb_.fy, rgb_.cy, 0.0, 0.0, 1.0;
	const Eigen::Matrix3d H = K * M;
	cv::Matx33d map;
	for (int r = 0; r < 3; ++r)
		for (int c = 0; c < 3; ++c)
			map(r, c) = H(r, c);
	out = buffer_(cv::Rect(0, 0, width, config_.height));
	sample(gray, map, out);
	toImage_ = map;
	lastWithoutLine_ = config_.frame_text_line;
	/* The text line framed: its band brought to text_fraction of the height, level, in a second pass from the image. */
	TextLine line;
	if (config_.frame_text_line && lines_.find(out, line)) {
		const int height = config_.framed_height > 0 ? std::min(config_.framed_height, config_.height) : config_.height;
		const double k = static_cast<double>(line.height) / (static_cast<double>(config_.text_fraction) * height); /* old pixels per new */
		/* The columns kept: the line's ink and a margin either side, within the first crop. */
		double from = 0.0, to = width - 1;
		if (config_.text_margin >= 0.0f) {
			const double margin = static_cast<double>(config_.text_margin) * static_cast<double>(line.height);
			from = std::max(0.0, static_cast<double>(line.left) - margin);
			to = std::min(static_cast<double>(width - 1), static_cast<double>(line.right) + margin);
		}
		const int framed = std::clamp(static_cast<int>(std::lround((to - from + 1.0) / k)), 8, config_.max_width);
		const double xc = 0.5 * (width - 1), s = static_cast<double>(line.slope);
		/* New pixel -> pixel of the first crop: columns scaled from from, rows along the line. */
		const cv::Matx33d A(k, 0.0, from, s * k, k, static_cast<double>(line.centre) + s * (from - xc) - 0.5 * (height - 1) * k, 0.0, 0.0, 1.0);
		map = map * A;
		out = buffer_(cv::Rect(0, 0, framed, height));
		sample(gray, map, out);
		toImage_ = map;
		++framed_;
		lastWithoutLine_ = false;
	}
	return true;
}

namespace {

/* Four lanes in one vector register (GCC and Clang vectors: SSE2 on x86-64, NEON on aarch64). */
typedef float Floats4 __attribute__((vector_size(16)));
typedef std::int32_t Ints4 __attribute__((vector_size(16)));
typedef std::uint8_t Bytes4 __attribute__((vector_size(4)));
static_assert(std::endian::native == std::endian::little, "sample() reads two pixels as one little-endian word");

/* The four pixels around a position, top-left and top-right above bottom-left and bottom-right, at fractions fu, fv, rounded. */
template <typename T>
T bilinear(T a0, T a1, T b0, T b1, T fu, T fv)
{
	const T top = a0 + fu * (a1 - a0), bottom = b0 + fu * (b1 - b0);
	return top + fv * (bottom - top) + 0.5f;
}

} /* namespace */

void WallRectifier::sample(const cv::Mat &gray, const cv::Matx33d &map, cv::Mat &out) const
{
	/*
	 * Bilinear sampling through the homography, edges replicated; cv::warpPerspective
	 * allocates per call. Every position is projected exactly, four output pixels at a
	 * time: one vector division gives four, and the four blends run in vector lanes;
	 * only the eight reads of pixel pairs are one by one. Where a lane's position lies
	 * within one pixel of the image's right or bottom edge (or outside it), the four are
	 * read clamped one by one. The projection is single precision from each row's start
	 * in double: a position is off by the order of 1e-4 px at the image's far side.
	 */
	const float lastX = static_cast<float>(gray.cols - 1), lastY = static_cast<float>(gray.rows - 1);
	const int lastU = gray.cols - 1, lastV = gray.rows - 1;
	const std::uint8_t *pixels = gray.data;
	const std::size_t step = gray.step;
	const std::int32_t step32 = static_cast<std::int32_t>(step);
	const float du = static_cast<float>(map(0, 0)), dv = static_cast<float>(map(1, 0)), dw = static_cast<float>(map(2, 0));
	const Floats4 lanes = {0.0f, 1.0f, 2.0f, 3.0f};
	/* One pixel by its position, clamped into the image (a position that is not a number reads the corner). */
	const auto clamped = [&](float u, float v) {
		const float cu = std::min(u > 0.0f ? u : 0.0f, lastX), cv = std::min(v > 0.0f ? v : 0.0f, lastY);
		const int u0 = static_cast<int>(cu), v0 = static_cast<int>(cv);
		const int u1 = std::min(u0 + 1, lastU), v1 = std::min(v0 + 1, lastV);
		const std::uint8_t *a = pixels + static_cast<std::size_t>(v0) * step, *b = pixels + static_cast<std::size_t>(v1) * step;
		return static_cast<std::uint8_t>(bilinear<float>(a[u0], a[u1], b[u0], b[u1], cu - static_cast<float>(u0), cv - static_cast<float>(v0)));
	};
	for (int y = 0; y < out.rows; ++y) {
		std::uint8_t *row = out.ptr<std::uint8_t>(y);
		const float nu0 = static_cast<float>(map(0, 1) * y + map(0, 2)), nv0 = static_cast<float>(map(1, 1) * y + map(1, 2)),
			    w0 = static_cast<float>(map(2, 1) * y + map(2, 2));
		int x = 0;
		for (; x + 4 <= out.cols; x += 4) {
			const Floats4 at = lanes + static_cast<float>(x);
			const Floats4 inverse = 1.0f / (w0 + dw * at);
			const Floats4 u = (nu0 + du * at) * inverse, v = (nv0 + dv * at) * inverse;
			/* Inside by a pixel in every lane: no clamping, and the next column and row are there too. */
			const Ints4 inside = (u >= 0.0f) & (u < lastX) & (v >= 0.0f) & (v < lastY);
			if (!(inside[0] & inside[1] & inside[2] & inside[3])) {
				for (int k = 0; k < 4; ++k)
					row[x + k] = clamped(u[k], v[k]);
				continue;
			}
			const Ints4 u0 = __builtin_convertvector(u, Ints4), v0 = __builtin_convertvector(v, Ints4);
			const Floats4 fu = u - __builtin_convertvector(u0, Floats4), fv = v - __builtin_convertvector(v0, Floats4);
			const Ints4 offset = v0 * step32 + u0;
			/* Each pixel pair read as one 16-bit word (little-endian: the left pixel in its low byte), split in the lanes. */
			const auto twoAt = [pixels](std::int32_t place) {
				std::uint16_t two;
				std::memcpy(&two, pixels + place, sizeof two);
				return static_cast<std::int32_t>(two);
			};
			/* Built from the scalars at once, not lane by lane through memory (which stalls on the store forwarding). */
			const Ints4 above = {twoAt(offset[0]), twoAt(offset[1]), twoAt(offset[2]), twoAt(offset[3])};
			const Ints4 below = {twoAt(offset[0] + step32), twoAt(offset[1] + step32), twoAt(offset[2] + step32), twoAt(offset[3] + step32)};
			const auto left = [](Ints4 pairs) { return __builtin_convertvector(pairs & 0xff, Floats4); };
			const auto right = [](Ints4 pairs) { return __builtin_convertvector(pairs >> 8, Floats4); };
			const Ints4 value = __builtin_convertvector(bilinear(left(above), right(above), left(below), right(below), fu, fv), Ints4);
			const Bytes4 bytes = __builtin_convertvector(value, Bytes4);
			std::memcpy(row + x, &bytes, sizeof bytes);
		}
		for (; x < out.cols; ++x) {
			const float fx = static_cast<float>(x), inverse = 1.0f / (w0 + dw * fx);
			row[x] = clamped((nu0 + du * fx) * inverse, (nv0 + dv * fx) * inverse);
		}
	}
}

void WallRectifier::toImage(float x, float y, float &u, float &v) const
{
	const cv::Vec3d p = toImage_ * cv::Vec3d(static_cast<double>(x) - 0.5, static_cast<double>(y) - 0.5, 1.0); /* M maps pixel centres */
	u = static_cast<float>(p[0] / p[2]);
	v = static_cast<float>(p[1] / p[2]);
}

std::array<float, 8> WallRectifier::textQuadInImage(const cv::Mat &crop, float from, float to) const
{
	const float x0 = from * static_cast<float>(crop.cols), x1 = to * static_cast<float>(crop.cols);
	const float y0 = 0.125f * static_cast<float>(crop.rows), y1 = 0.875f * static_cast<float>(crop.rows);
	const float corners[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
	std::array<float, 8> quad{};
	for (std::size_t c = 0; c < 4; ++c)
		toImage(corners[2 * c], corners[2 * c + 1], quad[2 * c], quad[2 * c + 1]);
	return quad;
}

} /* namespace wayword::textspot */
