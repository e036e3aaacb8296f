#include "wayword/hal/sim/sim_source.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace wayword::hal::sim {

namespace {

/* Sensor time 0 is this far into the walk, so derivatives never read before its start. */
constexpr double kLeadIn = 0.1;
constexpr double kDepthOffset = 0.01; /* s: depth frames are not synchronised with colour */

Timestamp stampAt(Timestamp start, double t)
{
	return start + static_cast<Timestamp>(std::llround(t * 1e9));
}

} /* namespace */

Calibration simCalibration(const SensorSpec &sensors)
{
	Calibration calibration;
	calibration.rgb = {sensors.rgb.width, sensors.rgb.height, sensors.rgb.fx, sensors.rgb.fy,
			   sensors.rgb.cx, sensors.rgb.cy, sensors.rgb.distortion};
	calibration.depth = {sensors.depth.width, sensors.depth.height, sensors.depth.fx, sensors.depth.fy,
			     sensors.depth.cx, sensors.depth.cy, {}};
	calibration.depth_scale = sensors.depth.scale;
	calibration.T_rgb_depth = identityTransform();
	calibration.T_rgb_depth[3] = sensors.depth.offset_from_rgb[0];
	calibration.T_rgb_depth[7] = sensors.depth.offset_from_rgb[1];
	calibration.T_rgb_depth[11] = sensors.depth.offset_from_rgb[2];
	/* The IMU sits a few millimetres from the camera, axes along the walker's body. */
	const Eigen::Matrix3d R_camera_imu = bodyToCameraRotation().transpose();
	const Eigen::Vector3d t_camera_imu(0.01, 0.002, -0.005);
	for (int r = 0; r < 3; ++r) {
		for (int c = 0; c < 3; ++c)
			calibration.T_camera_imu[static_cast<std::size_t>(r * 4 + c)] = R_camera_imu(r, c);
		calibration.T_camera_imu[static_cast<std::size_t>(r * 4 + 3)] = t_camera_imu[r];
	}
	return calibration;
}

Expected<std::unique_ptr<SimSource>> SimSource::open(SimOptions options)
{
	WAYWORD_RETURN_IF_ERROR(validateScene(options.scene));
	if (options.duration < 0.0)
		return makeError(StatusCode::kInvalidArgument, "sim: duration ", options.duration, " s is negative");
	if (options.pool_frames < 1)
		return makeError(StatusCode::kInvalidArgument, "sim: needs at least 1 frame buffer");

	std::unique_ptr<SimSource> source(new SimSource());
	source->options_ = options;
	const SensorSpec &sensors = options.scene.sensors;

	Expected<World> world = World::build(options.scene, options.seed);
	if (!world)
		return world.status();
	source->world_ = std::make_unique<World>(std::move(*world));
	Expected<WalkTrajectory> trajectory = WalkTrajectory::build(
		*source->world_, options.seed, options.duration > 0.0 ? options.duration + 2 * kLeadIn : 0.0);
	if (!trajectory)
		return trajectory.status();
	source->trajectory_ = std::make_unique<WalkTrajectory>(std::move(*trajectory));
	if (source->trajectory_->duration() < 3 * kLeadIn)
		return makeError(StatusCode::kInvalidArgument, "sim: duration too short");

	const Calibration calibration = simCalibration(sensors);
	source->info_.uri = "sim:seed=" + std::to_string(options.seed);
	source->info_.calibration = calibration;
	source->info_.lexicon = sceneLexicon(options.scene);
	source->info_.has_imu = true;
	source->info_.has_odometry = true;
	for (int r = 0; r < 4; ++r)
		for (int c = 0; c < 4; ++c) {
			source->T_camera_imu_.matrix()(r, c) = calibration.T_camera_imu[static_cast<std::size_t>(r * 4 + c)];
			source->T_rgb_depth_.matrix()(r, c) = calibration.T_rgb_depth[static_cast<std::size_t>(r * 4 + c)];
		}

	source->renderer_ = std::make_unique<Renderer>(*source->world_);
	source->camera_ = std::make_unique<DistortedCamera>(sensors.rgb);
	source->imu_ = std::make_unique<ImuSimulator>(*source->trajectory_, sensors.imu, source->T_camera_imu_,
						      options.seed, options.ideal);
	source->vio_ = std::make_unique<VioSimulator>(sensors.vio, options.seed, options.ideal);
	source->depthCamera_ = {sensors.depth.width, sensors.depth.height, sensors.depth.fx, sensors.depth.fy,
				sensors.depth.cx, sensors.depth.cy};

	const std::size_t rgbBytes = static_cast<std::size_t>(sensors.rgb.width) * static_cast<std::size_t>(sensors.rgb.height) * 3;
	const std::size_t depthBytes = static_cast<std::size_t>(sensors.depth.width) * static_cast<std::size_t>(sensors.depth.height) * 2;
	Expected<std::unique_ptr<FramePool>> rgbPool = FramePool::create(options.pool_frames, rgbBytes);
	Expected<std::unique_ptr<FramePool>> depthPool = FramePool::create(options.pool_frames, depthBytes);
	if (!rgbPool)
		return rgbPool.status();
	if (!depthPool)
		return depthPool.status();
	source->rgbPool_ = std::move(*rgbPool);
	source->depthPool_ = std::move(*depthPool);

	source->canvasTarget_ = RenderTarget::allocate(source->camera_->canvas(), true);
	source->depthTarget_ = RenderTarget::allocate(source->depthCamera_, false);
	source->distorted_.create(sensors.rgb.height, sensors.rgb.width, CV_8UC3);
	source->random_.seed(options.seed * 2862933555777941757ull + 3037000493ull);
	std::uniform_real_distribution<double> phase(0.0, 2 * std::numbers::pi);
	source->gainPhase1_ = phase(source->random_);
	source->gainPhase2_ = phase(source->random_);

	/* Vignetting: cos^4-like fall-off to about 75% in the corners. */
	source->vignette_.create(sensors.rgb.height, sensors.rgb.width, CV_32FC1);
	const double rMax = std::hypot(sensors.rgb.width / 2.0, sensors.rgb.height / 2.0);
	for (int v = 0; v < sensors.rgb.height; ++v)
		for (int u = 0; u < sensors.rgb.width; ++u) {
			const double r = std::hypot(u - sensors.rgb.cx, v - sensors.rgb.cy) / rMax;
			source->vignette_.at<float>(v, u) = static_cast<float>(1.0 - 0.25 * r * r);
		}
	source->noise_.create(sensors.rgb.height + 64, sensors.rgb.width * 3 + 192, CV_16SC1);
	cv::RNG rng(options.seed + 99);
	rng.fill(source->noise_, cv::RNG::NORMAL, 0.0, sensors.rgb.noise);
	return source;
}

SourceStats SimSource::stats() const
{
	SourceStats stats = stats_;
	stats.frames_dropped_pool_empty = rgbPool_->exhausted() + depthPool_->exhausted();
	return stats;
}

std::vector<LandmarkTruth> SimSource::landmarks() const
{
	std::vector<LandmarkTruth> landmarks;
	for (const WordBox &box : world_->words()) {
		const SignKind kind = world_->scene().signs[static_cast<std::size_t>(box.sign)].kind;
		if (kind == SignKind::kDistractor)
			continue;
		LandmarkTruth truth;
		truth.text = box.text;
		truth.position = {box.centre.x(), box.centre.y(), box.centre.z()};
		truth.normal = {box.normal.x(), box.normal.y(), box.normal.z()};
		truth.width = box.width;
		truth.height = box.height;
		landmarks.push_back(truth);
	}
	return landmarks;
}

double SimSource::exposureGain(double t) const
{
	if (options_.ideal)
		return 1.0;
	return 1.0 + 0.12 * std::sin(2 * std::numbers::pi * t / 23.0 + gainPhase1_) + 0.06 * std::sin(2 * std::numbers::pi * t / 7.7 + gainPhase2_);
}

Status SimSource::next(Sample &out)
{
	const SensorSpec &sensors = options_.scene.sensors;
	const double end = trajectory_->duration() - 2 * kLeadIn;
	for (;;) {
		const double tImu = static_cast<double>(imuNext_) / sensors.imu.rate;
		const double tVio = static_cast<double>(vioNext_) / sensors.vio.rate;
		const double tDepth = static_cast<double>(depthNext_) / sensors.depth.rate + kDepthOffset;
		const double tRgb = static_cast<double>(rgbNext_) / sensors.rgb.rate;
		const double t = std::min(std::min(tImu, tVio), std::min(tDepth, tRgb));
		if (t > end)
			return Status(StatusCode::kEndOfStream, "");
		const Timestamp stamp = stampAt(options_.start_time, t);
		const double tau = t + kLeadIn;
		if (t == tImu) {
			out = imu_->sample(tau, stamp);
			++imuNext_;
		} else if (t == tVio) {
			const Eigen::Isometry3d truth = trajectory_->cameraPose(tau);
			VioPose pose;
			pose.timestamp = stamp;
			pose.T_world_camera = toPose(vio_->next(truth));
			out = pose;
			groundTruth_.push_back({stamp, toPose(truth)});
			++vioNext_;
		} else if (t == tDepth) {
			const std::uint64_t sequence = depthNext_++;
			Status status = renderDepth(tau, stamp, sequence, out);
			if (status.code() == StatusCode::kResourceExhausted)
				continue;
			WAYWORD_RETURN_IF_ERROR(status);
		} else {
			const std::uint64_t sequence = rgbNext_++;
			Status status = renderRgb(tau, stamp, sequence, out);
			if (status.code() == StatusCode::kResourceExhausted)
				continue;
			WAYWORD_RETURN_IF_ERROR(status);
		}
		++stats_.delivered;
		return Status::ok();
	}
}

void SimSource::recordVisibleWords(Timestamp stamp, const Eigen::Isometry3d &T_world_camera, const cv::Mat &canvasIds)
{
	const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
	const PinholeCamera &canvas = camera_->canvas();
	const double maxU = camera_->width() - 1, maxV = camera_->height() - 1;
	for (const WordBox &box : world_->words()) {
		if (world_->scene().signs[static_cast<std::size_t>(box.sign)].kind != SignKind::kLexicon)
			continue;
		if (box.normal.dot(T_world_camera.translation() - box.centre) <= 0.0)
			continue;
		WordTruth truth;
		truth.timestamp = stamp;
		truth.text = box.text;
		bool inside = true;
		for (std::size_t i = 0; i < 4 && inside; ++i) {
			const Eigen::Vector3d X = T_camera_world * box.corners[i];
			Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
			inside = X.z() > 0.1 && camera_->project(X, pixel) && pixel.x() >= 0 && pixel.y() >= 0 &&
				 pixel.x() <= maxU && pixel.y() <= maxV;
			truth.quad[2 * i] = pixel.x();
			truth.quad[2 * i + 1] = pixel.y();
		}
		if (!inside)
			continue;
		/* Unoccluded: a grid of points across the word must all show its plate. */
		bool visible = true;
		for (int gy = 0; gy < 3 && visible; ++gy)
			for (int gx = 0; gx < 5 && visible; ++gx) {
				const double a = 0.05 + 0.9 * gx / 4.0, b = 0.1 + 0.8 * gy / 2.0;
				const Eigen::Vector3d W = box.corners[0] + a * (box.corners[1] - box.corners[0]) +
							  b * (box.corners[3] - box.corners[0]);
				const Eigen::Vector3d X = T_camera_world * W;
				const int u = static_cast<int>(std::lround(canvas.fx * X.x() / X.z() + canvas.cx));
				const int v = static_cast<int>(std::lround(canvas.fy * X.y() / X.z() + canvas.cy));
				visible = u >= 0 && v >= 0 && u < canvas.width && v < canvas.height &&
					  canvasIds.at<std::uint16_t>(v, u) == box.surface;
			}
		if (visible)
			words_.push_back(truth);
	}
}

Status SimSource::renderRgb(double t, Timestamp stamp, std::uint64_t sequence, Sample &out)
{
	FrameRef buffer = rgbPool_->acquire();
	if (!buffer)
		return Status(StatusCode::kResourceExhausted, "rgb pool empty");
	const RgbSpec &spec = options_.scene.sensors.rgb;
	const Eigen::Isometry3d T_world_camera = trajectory_->cameraPose(t);
	renderer_->render(T_world_camera, camera_->canvas(), canvasTarget_);
	recordVisibleWords(stamp, T_world_camera, canvasTarget_.surface_id);
	camera_->warp(canvasTarget_.colour, distorted_, cv::INTER_LINEAR);

	cv::Mat output(spec.height, spec.width, CV_8UC3, buffer.data());
	if (options_.ideal) {
		camera_->warp(canvasTarget_.surface_id, lastIds_, cv::INTER_NEAREST);
		distorted_.copyTo(output);
	} else {
		const double gain = exposureGain(t);
		/* Motion blur: how far the image centre moves during the exposure. */
		const double exposure = spec.exposure_ms * 1e-3 * gain;
		const PinholeCamera &canvas = camera_->canvas();
		const float invZ = canvasTarget_.inverse_depth.at<float>(static_cast<int>(canvas.cy), static_cast<int>(canvas.cx));
		const double depth = invZ > 0.0f ? 1.0 / static_cast<double>(invZ) : 3.0;
		const Eigen::Vector3d centreRay(0, 0, depth);
		const Eigen::Vector3d P = T_world_camera * centreRay;
		Eigen::Vector2d start = Eigen::Vector2d::Zero(), finish = Eigen::Vector2d::Zero();
		const bool ok = camera_->project(trajectory_->cameraPose(t - exposure / 2).inverse() * P, start) &&
				camera_->project(trajectory_->cameraPose(t + exposure / 2).inverse() * P, finish);
		const Eigen::Vector2d streak = finish - start;
		const cv::Mat *source = &distorted_;
		if (ok && streak.norm() >= 1.0) {
			const int length = std::min(31, static_cast<int>(std::ceil(streak.norm())) | 1);
			cv::Mat kernel = cv::Mat::zeros(length, length, CV_32F);
			const Eigen::Vector2d dir = streak.normalized();
			const double half = streak.norm() / 2;
			const int steps = 4 * length;
			for (int i = 0; i <= steps; ++i) {
				const double s = -half + 2 * half * i / steps;
				const int kx = std::clamp(static_cast<int>(std::lround(length / 2 + s * dir.x())), 0, length - 1);
				const int ky = std::clamp(static_cast<int>(std::lround(length / 2 + s * dir.y())), 0, length - 1);
				kernel.at<float>(ky, kx) += 1.0f;
			}
			kernel /= cv::sum(kernel)[0];
			cv::filter2D(distorted_, blurred_, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
			source = &blurred_;
		}
		/* Exposure gain, vignetting and sensor noise in one pass. */
		std::uniform_int_distribution<int> offX(0, 63), offY(0, 63);
		const int ox = offX(random_) * 3, oy = offY(random_);
		for (int v = 0; v < spec.height; ++v) {
			const std::uint8_t *in = source->ptr<std::uint8_t>(v);
			const float *vig = vignette_.ptr<float>(v);
			const std::int16_t *noise = noise_.ptr<std::int16_t>(v + oy) + ox;
			std::uint8_t *dst = output.ptr<std::uint8_t>(v);
			for (int u = 0; u < spec.width; ++u) {
				const float g = static_cast<float>(gain) * vig[u];
				for (int c = 0; c < 3; ++c) {
					const int i = 3 * u + c;
					const float value = static_cast<float>(in[i]) * g + static_cast<float>(noise[i]);
					dst[i] = static_cast<std::uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
				}
			}
		}
	}

	RgbFrame frame;
	frame.timestamp = stamp;
	frame.sequence = sequence;
	frame.width = spec.width;
	frame.height = spec.height;
	frame.format = PixelFormat::kBgr8;
	frame.buffer = std::move(buffer);
	out = std::move(frame);
	return Status::ok();
}

Status SimSource::renderDepth(double t, Timestamp stamp, std::uint64_t sequence, Sample &out)
{
	FrameRef buffer = depthPool_->acquire();
	if (!buffer)
		return Status(StatusCode::kResourceExhausted, "depth pool empty");
	const DepthSpec &spec = options_.scene.sensors.depth;
	const Eigen::Isometry3d T_world_depth = trajectory_->cameraPose(t) * T_rgb_depth_;
	renderer_->render(T_world_depth, depthCamera_, depthTarget_);

	const Eigen::Matrix3d R_depth_world = T_world_depth.rotation().transpose();
	const double cosLimit = std::cos(spec.grazing_limit_deg * std::numbers::pi / 180.0);
	std::uniform_real_distribution<double> unit(0.0, 1.0);
	std::normal_distribution<double> gaussian(0.0, 1.0);
	auto *pixels = reinterpret_cast<std::uint16_t *>(buffer.data());
	for (int v = 0; v < spec.height; ++v) {
		const float *invZ = depthTarget_.inverse_depth.ptr<float>(v);
		const std::uint16_t *ids = depthTarget_.surface_id.ptr<std::uint16_t>(v);
		for (int u = 0; u < spec.width; ++u) {
			std::uint16_t &raw = pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(spec.width) + static_cast<std::size_t>(u)];
			raw = 0;
			if (invZ[u] <= 0.0f || ids[u] == 0)
				continue;
			double z = 1.0 / static_cast<double>(invZ[u]);
			const Eigen::Vector3d ray((u - spec.cx) / spec.fx, (v - spec.cy) / spec.fy, 1.0);
			const double range = z * ray.norm();
			if (range < spec.min_range || range > spec.max_range)
				continue;
			const Eigen::Vector3d normal = R_depth_world * world_->surface(ids[u]).normal();
			if (std::abs(normal.dot(ray.normalized())) < cosLimit)
				continue; /* grazing: the projector's pattern is lost */
			if (!options_.ideal) {
				if (unit(random_) < spec.dropout)
					continue;
				z += spec.noise_at_1m * z * z * gaussian(random_);
			}
			const double value = std::round(z * spec.scale);
			raw = static_cast<std::uint16_t>(std::clamp(value, 0.0, 65535.0));
		}
	}
	DepthFrame frame;
	frame.timestamp = stamp;
	frame.sequence = sequence;
	frame.width = spec.width;
	frame.height = spec.height;
	frame.scale = spec.scale;
	frame.buffer = std::move(buffer);
	out = std::move(frame);
	return Status::ok();
}

} /* namespace wayword::hal::sim */
