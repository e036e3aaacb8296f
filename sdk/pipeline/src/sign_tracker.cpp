#include "wayword/pipeline/sign_tracker.h"

#include <algorithm>
#include <cmath>

#include "wayword/textspot/placement_check.h"

namespace wayword::pipeline {

namespace {

/* A mark this much over a predicted quad holds the word there already. */
constexpr float kSamePlace = 0.3f;

} /* namespace */

SignTracker::SignTracker(const geometry::PinholeCamera &rgb, const geometry::PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth, std::size_t words,
			 int max_width, int max_height, const TrackerConfig &config)
	: camera_(rgb), depthCamera_(depth), T_rgb_depth_(T_rgb_depth), T_depth_rgb_(T_rgb_depth.inverse()), config_(config), reader_(words, config.reader), ring_(static_cast<std::size_t>(std::max(0, config.frames)) + 1),
	  walls_(static_cast<std::size_t>(std::max(1, config.max_walls))), tracks_(static_cast<std::size_t>(std::max(1, config.max_tracks))), readings_(static_cast<std::size_t>(std::max(1, config.max_readings)))
{
	for (Slot &s : ring_) {
		s.gray.create(std::max(1, max_height), std::max(1, max_width), CV_8UC1);
		s.marks.resize(kMarksPerFrame);
		s.depth.resize(static_cast<std::size_t>(std::max(0, depth.width)) * static_cast<std::size_t>(std::max(0, depth.height)));
	}
}

Status SignTracker::setModels(const textspot::PlacementVerifier &readers)
{
	return reader_.setModels(readers);
}

void SignTracker::beginFrame(const cv::Mat &gray, Timestamp timestamp, const Eigen::Isometry3d &T_world_camera, const geometry::DepthImageView &depth)
{
	readingCount_ = 0;
	++sequence_;
	head_ = (head_ + 1) % ring_.size();
	filled_ = std::min(filled_ + 1, ring_.size());
	Slot &s = ring_[head_];
	s.valid = !gray.empty() && gray.type() == CV_8UC1 && gray.cols <= s.gray.cols && gray.rows <= s.gray.rows;
	s.size = s.valid ? gray.size() : cv::Size();
	s.timestamp = timestamp;
	s.T_world_camera = T_world_camera;
	s.markCount = 0;
	if (s.valid)
		gray.copyTo(s.gray(cv::Rect(0, 0, gray.cols, gray.rows)));
	/* The depth frame only at the depth camera's calibrated size (the registration holds for that alone). */
	s.hasDepth = depth.pixels && depth.width == depthCamera_.width && depth.height == depthCamera_.height && !s.depth.empty();
	if (s.hasDepth) {
		std::copy_n(depth.pixels, s.depth.size(), s.depth.begin());
		s.depthScale = depth.scale > 0.0 ? depth.scale : 1000.0;
	}
	s.valid = s.valid && active();
	for (std::size_t t = 0; t < trackCount_; ++t)
		tracks_[t].fresh = false;
}

void SignTracker::mark(Slot &s, int word, const std::array<float, 8> &quad)
{
	if (s.markCount < s.marks.size())
		s.marks[s.markCount++] = Mark{word, quad};
}

bool SignTracker::marked(const Slot &s, int word, const std::array<float, 8> &quad) const
{
	for (std::size_t i = 0; i < s.markCount; ++i)
		if (s.marks[i].word == word && textspot::boxOverlap(s.marks[i].quad, quad) > kSamePlace)
			return true;
	return false;
}

bool SignTracker::cornersOn(const std::array<float, 8> &quad, const Eigen::Vector3d &point, const Eigen::Vector3d &normal, const Eigen::Isometry3d &T_world_camera,
			    std::array<Eigen::Vector3d, 4> &corners) const
{
	const double offset = normal.dot(point);
	for (int k = 0; k < 4; ++k) {
		const Eigen::Vector2d x = camera_.undistortPixel({quad[static_cast<std::size_t>(2 * k)], quad[static_cast<std::size_t>(2 * k + 1)]});
		const Eigen::Vector3d ray = Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
		const double along = normal.dot(ray);
		if (std::abs(along) < config_.min_ray_cosine || offset / along <= 0.0)
			return false;
		corners[static_cast<std::size_t>(k)] = T_world_camera * (ray * (offset / along));
	}
	return true;
}

void SignTracker::rememberWall(int word, const Eigen::Vector3d &centre_world, const Eigen::Vector3d &normal_world)
{
	std::size_t at = wallCount_;
	for (std::size_t w = 0; w < wallCount_; ++w)
		if (walls_[w].word == word && (walls_[w].centre_world - centre_world).norm() < config_.renew_radius) {
			at = w;
			break;
		}
	if (at == wallCount_) {
		if (wallCount_ < walls_.size())
			++wallCount_;
		else
			at = static_cast<std::size_t>(std::min_element(walls_.begin(), walls_.end(), [](const Wall &a, const Wall &b) { return a.seen < b.seen; }) -
						      walls_.begin());
	}
	walls_[at] = Wall{word, centre_world, normal_world, sequence_};
}

const SignTracker::Wall *SignTracker::wallUnder(int word, const std::array<float, 8> &quad, const Slot &s) const
{
	const float height = textspot::quadHeight(quad);
	const float x0 = std::min({quad[0], quad[2], quad[4], quad[6]}) - height, x1 = std::max({quad[0], quad[2], quad[4], quad[6]}) + height;
	const float y0 = std::min({quad[1], quad[3], quad[5], quad[7]}) - height, y1 = std::max({quad[1], quad[3], quad[5], quad[7]}) + height;
	const Eigen::Isometry3d T_camera_world = s.T_world_camera.inverse();
	const Wall *best = nullptr;
	for (std::size_t w = 0; w < wallCount_; ++w) {
		if (walls_[w].word != word)
			continue;
		const Eigen::Vector3d X = T_camera_world * walls_[w].centre_world;
		if (X.z() < 0.1)
			continue;
		const Eigen::Vector2f u = camera_.project(X).cast<float>();
		if (u.x() >= x0 && u.x() <= x1 && u.y() >= y0 && u.y() <= y1 && (!best || walls_[w].seen > best->seen))
			best = &walls_[w];
	}
	return best;
}

void SignTracker::startTrack(Track &seed)
{
	const Eigen::Vector3d centre = 0.25 * (seed.corners_world[0] + seed.corners_world[1] + seed.corners_world[2] + seed.corners_world[3]);
	seed.last_read = sequence_;
	seed.fresh = true;
	/* The track of this sign, if one is followed; else a new one, in the stalest's place when all are taken. */
	std::size_t at = trackCount_;
	for (std::size_t t = 0; t < trackCount_; ++t) {
		const Track &k = tracks_[t];
		const Eigen::Vector3d c = 0.25 * (k.corners_world[0] + k.corners_world[1] + k.corners_world[2] + k.corners_world[3]);
		if (k.word == seed.word && (c - centre).norm() < config_.renew_radius) {
			at = t;
			break;
		}
	}
	if (at < trackCount_) {
		++stats_.tracks_renewed;
	} else if (trackCount_ < tracks_.size()) {
		at = trackCount_++;
		++stats_.tracks_started;
	} else {
		at = static_cast<std::size_t>(std::min_element(tracks_.begin(), tracks_.end(), [](const Track &a, const Track &b) { return a.last_read < b.last_read; }) -
					      tracks_.begin());
		++stats_.tracks_let_go;
		++stats_.tracks_started;
	}
	tracks_[at] = seed;
}

void SignTracker::accepted(int word, const std::array<float, 8> &quad, const Eigen::Vector3d *point, const Eigen::Vector3d *normal)
{
	Slot &s = ring_[head_];
	mark(s, word, quad);
	if (!s.valid || word < 0 || !reader_.hasModel(word))
		return;
	/*
	 * The word's reader must agree with the spotter where it read the word: a sign the
	 * spotter misread (a plate outside the lexicon read as YEARS) would else be read
	 * back and on as that word, frame after frame.
	 */
	++stats_.reads;
	if (!reader_.read(s.frame(), quad, word).read) {
		++stats_.seeds_refused;
		return;
	}
	Track seed;
	seed.word = word;
	if (point && normal && normal->squaredNorm() > 0.5) {
		/* The quad's corners on the wall depth fitted under the word; that wall remembered for the sign's views without depth. */
		if (!cornersOn(quad, *point, *normal, s.T_world_camera, seed.corners_world)) {
			++stats_.seeds_without_plane;
			return;
		}
		rememberWall(word, s.T_world_camera * *point, s.T_world_camera.linear() * *normal);
		startTrack(seed);
		return;
	}
	/* No plane of its own (a grazing view past the depth camera's reach): the track its sign is followed on, renewed. */
	for (std::size_t t = 0; t < trackCount_; ++t) {
		Track &k = tracks_[t];
		std::array<float, 8> predicted{};
		if (k.word == word && predict(k, s, predicted) && textspot::boxOverlap(predicted, quad) > kSamePlace) {
			k.fresh = true;
			k.last_read = sequence_;
			k.misses = 0;
			++stats_.tracks_renewed;
			return;
		}
	}
	/* Else the wall depth showed under this sign before. */
	if (const Wall *wall = wallUnder(word, quad, s)) {
		const Eigen::Isometry3d T_camera_world = s.T_world_camera.inverse();
		if (cornersOn(quad, T_camera_world * wall->centre_world, T_camera_world.linear() * wall->normal_world, s.T_world_camera, seed.corners_world)) {
			++stats_.seeds_on_remembered;
			startTrack(seed);
			return;
		}
	}
	++stats_.seeds_without_plane;
}

bool SignTracker::predict(const Track &track, const Slot &s, std::array<float, 8> &quad) const
{
	const Eigen::Isometry3d T_camera_world = s.T_world_camera.inverse();
	for (int k = 0; k < 4; ++k) {
		const Eigen::Vector3d X = T_camera_world * track.corners_world[static_cast<std::size_t>(k)];
		if (X.z() < 0.1)
			return false;
		const Eigen::Vector2d u = camera_.project(X);
		quad[static_cast<std::size_t>(2 * k)] = static_cast<float>(u.x());
		quad[static_cast<std::size_t>(2 * k + 1)] = static_cast<float>(u.y());
	}
	return true;
}

bool SignTracker::occluded(const Track &track, const Slot &s, const std::array<float, 8> &quad) const
{
	if (!s.hasDepth)
		return false;
	/* The sign's wall in this frame's RGB camera, and its quad's corners in the depth camera. */
	const Eigen::Isometry3d T_camera_world = s.T_world_camera.inverse();
	std::array<Eigen::Vector3d, 4> corners;
	for (int k = 0; k < 4; ++k)
		corners[static_cast<std::size_t>(k)] = T_camera_world * track.corners_world[static_cast<std::size_t>(k)];
	const Eigen::Vector3d normal = (corners[1] - corners[0]).cross(corners[3] - corners[0]).normalized();
	const double offset = normal.dot(corners[0]);
	double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
	for (const Eigen::Vector3d &c : corners) {
		const Eigen::Vector3d d = T_depth_rgb_ * c;
		if (d.z() < 0.05)
			return false;
		const Eigen::Vector2d p = depthCamera_.project(d);
		u0 = std::min(u0, p.x()), v0 = std::min(v0, p.y()), u1 = std::max(u1, p.x()), v1 = std::max(v1, p.y());
	}
	/* A nearer surface shifts by its parallax between the cameras: a reading or two of slack. */
	const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - 2), x1 = std::min(depthCamera_.width - 1, static_cast<int>(std::ceil(u1)) + 2);
	const int y0 = std::max(0, static_cast<int>(std::floor(v0)) - 2), y1 = std::min(depthCamera_.height - 1, static_cast<int>(std::ceil(v1)) + 2);
	/* Inside the RGB quad: on the inner side of each of its four edges (a convex quad, either winding). */
	const auto inside = [&quad](double u, double v) {
		int sign = 0;
		for (int k = 0; k < 4; ++k) {
			const std::size_t a = static_cast<std::size_t>(2 * k), b = static_cast<std::size_t>(2 * ((k + 1) % 4));
			const double ax = quad[a], ay = quad[a + 1], bx = quad[b], by = quad[b + 1];
			const double cross = (bx - ax) * (v - ay) - (by - ay) * (u - ax);
			const int side = cross > 0.0 ? 1 : cross < 0.0 ? -1 : 0;
			if (side != 0 && sign != 0 && side != sign)
				return false;
			sign = side != 0 ? side : sign;
		}
		return true;
	};
	int nearer = 0;
	for (int y = y0; y <= y1; ++y)
		for (int x = x0; x <= x1; ++x) {
			const std::uint16_t raw = s.depth[static_cast<std::size_t>(y * depthCamera_.width + x)];
			if (raw == 0)
				continue;
			const double z = raw / s.depthScale;
			const Eigen::Vector2d n = depthCamera_.undistortPixel({x, y});
			const Eigen::Vector3d X = T_rgb_depth_ * Eigen::Vector3d(n.x() * z, n.y() * z, z);
			if (X.z() < 0.05)
				continue;
			const Eigen::Vector2d pixel = camera_.project(X);
			if (!inside(pixel.x(), pixel.y()))
				continue;
			const double range = X.norm(), along = normal.dot(X / range);
			if (std::abs(along) < 1e-3)
				continue;
			const double wall = offset / along; /* the range of the sign's wall along this reading's ray */
			if (wall > 0.0 && range < wall - std::max(config_.occluder_gap, 0.1 * wall) && ++nearer >= config_.min_occluder_readings)
				return true;
		}
	return false;
}

bool SignTracker::readIn(Slot &s, const Track &track, bool back)
{
	std::array<float, 8> predicted{};
	if (!predict(track, s, predicted) || textspot::quadHeight(predicted) < config_.reader.min_height_px) {
		++stats_.off_frame;
		return false;
	}
	if (occluded(track, s, predicted)) {
		++stats_.occluded;
		return false;
	}
	++stats_.reads;
	const textspot::SignReading r = reader_.read(s.frame(), predicted, track.word);
	if (!r.read)
		return false;
	if (marked(s, track.word, r.quad))
		return true; /* read where it was already: nothing new to hand on */
	mark(s, track.word, r.quad);
	if (readingCount_ == readings_.size()) {
		++stats_.readings_dropped;
		return true;
	}
	readings_[readingCount_++] = TrackedReading{s.timestamp, track.word, r.logit, r.quad};
	++(back ? stats_.read_back : stats_.read_forward);
	return true;
}

void SignTracker::finishFrame()
{
	Slot &now = ring_[head_];
	if (!now.valid)
		return;
	/* Forward: each track not read in this frame is looked for where the VIO puts it. */
	for (std::size_t t = 0; t < trackCount_;) {
		Track &track = tracks_[t];
		bool seen = track.fresh;
		if (!seen) {
			std::array<float, 8> predicted{};
			seen = predict(track, now, predicted) && marked(now, track.word, predicted);
			seen = seen || readIn(now, track, false);
		}
		if (seen) {
			track.last_read = sequence_;
			track.misses = 0;
		} else if (++track.misses > config_.max_misses) {
			tracks_[t] = tracks_[--trackCount_];
			continue;
		}
		++t;
	}
	/* Back: a sign accepted now is read in the kept frames before, newest first, until one misses or holds it. */
	for (std::size_t t = 0; t < trackCount_; ++t) {
		const Track &track = tracks_[t];
		if (!track.fresh)
			continue;
		for (std::size_t back = 1; back < filled_; ++back) {
			Slot &s = slot(back);
			if (!s.valid)
				break;
			std::array<float, 8> predicted{};
			if (predict(track, s, predicted) && marked(s, track.word, predicted))
				break;
			if (!readIn(s, track, true))
				break;
		}
	}
}

} /* namespace wayword::pipeline */
