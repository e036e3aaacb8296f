#pragma once

#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "wayword/hal/frame_pool.h"
#include "wayword/hal/replay_dataset.h"
#include "wayword/hal/sim/camera_model.h"
#include "wayword/hal/sim/renderer.h"
#include "wayword/hal/sim/scene.h"
#include "wayword/hal/sim/sensors.h"
#include "wayword/hal/sim/trajectory.h"
#include "wayword/hal/sim/world.h"
#include "wayword/hal/source.h"

namespace wayword::hal::sim {

struct SimOptions {
	Scene scene = defaultScene();
	std::uint64_t seed = 1;
	double duration = 0.0;  /* s; 0 walks all the scene's laps */
	/*
	 * No sensor noise, blur, vignetting, exposure changes, depth dropouts, IMU
	 * noise or VIO drift: geometry tests compare against exact values.
	 */
	bool ideal = false;
	Timestamp start_time = 1'000 * kNanosecondsPerSecond; /* device clock at the first sample */
	std::size_t pool_frames = 8;
};

/*
 * SimSource: a simulated Tango-like phone carried around the scene's building,
 * delivering the same merged stream a replay does (RGB and depth at 5 Hz, IMU at
 * 200 Hz, drifting VIO at 30 Hz by default), rendered on the fly. It also keeps the
 * evaluation data a recording needs: ground-truth poses, the quads of the lexicon
 * words visible in each RGB frame, and the true landmarks.
 *
 * Deterministic: the same options give the same samples, bit for bit.
 *
 * Thread contract: thread-bound (see Source).
 */
class SimSource final : public Source
{
public:
	static Expected<std::unique_ptr<SimSource>> open(SimOptions options);

	const SourceInfo &info() const override { return info_; }
	Status next(Sample &out) override;
	SourceStats stats() const override;

	/* Evaluation data gathered so far (complete once next() returned kEndOfStream). */
	const std::vector<VioPose> &groundTruth() const { return groundTruth_; }
	const std::vector<WordTruth> &words() const { return words_; }
	std::vector<LandmarkTruth> landmarks() const;

	const World &world() const { return *world_; }
	const WalkTrajectory &trajectory() const { return *trajectory_; }
	const DistortedCamera &camera() const { return *camera_; }
	double duration() const { return trajectory_->duration(); }

	/* T_camera_imu and T_rgb_depth as isometries. */
	const Eigen::Isometry3d &cameraFromImu() const { return T_camera_imu_; }
	const Eigen::Isometry3d &rgbFromDepth() const { return T_rgb_depth_; }

	/* The last rendered RGB frame's surface ids in the distorted image (tests). */
	const cv::Mat &lastSurfaceIds() const { return lastIds_; }

private:
	SimSource() = default;

	Status renderRgb(double t, Timestamp stamp, std::uint64_t sequence, Sample &out);
	Status renderDepth(double t, Timestamp stamp, std::uint64_t sequence, Sample &out);
	void recordVisibleWords(Timestamp stamp, const Eigen::Isometry3d &T_world_camera, const cv::Mat &canvasIds);
	double exposureGain(double t) const;

	SimOptions options_;
	SourceInfo info_;
	std::unique_ptr<World> world_;
	std::unique_ptr<WalkTrajectory> trajectory_;
	std::unique_ptr<Renderer> renderer_;
	std::unique_ptr<DistortedCamera> camera_;
	std::unique_ptr<ImuSimulator> imu_;
	std::unique_ptr<VioSimulator> vio_;
	std::unique_ptr<FramePool> rgbPool_;
	std::unique_ptr<FramePool> depthPool_;
	Eigen::Isometry3d T_camera_imu_ = Eigen::Isometry3d::Identity();
	Eigen::Isometry3d T_rgb_depth_ = Eigen::Isometry3d::Identity();
	PinholeCamera depthCamera_;

	/* Start-up buffers, reused every frame. */
	RenderTarget canvasTarget_;
	RenderTarget depthTarget_;
	cv::Mat distorted_;
	cv::Mat blurred_;
	cv::Mat lastIds_;
	cv::Mat vignette_;  /* CV_32FC1 gain per pixel */
	cv::Mat noise_;     /* CV_16SC1 pattern, larger than the image, cropped at random per frame */
	std::mt19937_64 random_;
	double gainPhase1_ = 0.0, gainPhase2_ = 0.0;

	std::uint64_t imuNext_ = 0, vioNext_ = 0, rgbNext_ = 0, depthNext_ = 0;
	std::uint64_t imuCount_ = 0, vioCount_ = 0, rgbCount_ = 0, depthCount_ = 0;

	std::vector<VioPose> groundTruth_;
	std::vector<WordTruth> words_;
	SourceStats stats_;
};

/* Calibration of the simulated device, as it would be written to calibration.yaml. */
Calibration simCalibration(const SensorSpec &sensors);

} /* namespace wayword::hal::sim */
