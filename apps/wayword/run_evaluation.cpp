#include "run_evaluation.h"

#include "wayword/hal/replay_text.h"
#include "wayword/pipeline/pipeline.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace wayword::app {

namespace {

/* Squared size of a relative-pose difference: metres squared plus radians squared. */
double squaredDifference(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b)
{
	const Eigen::Isometry3d d = b.inverse() * a;
	const double angle = Eigen::AngleAxisd(d.rotation()).angle();
	return d.translation().squaredNorm() + angle * angle;
}

} /* namespace */

bool truePose(const GroundTruth &truth, Timestamp t, Eigen::Isometry3d &out)
{
	const auto &poses = truth.poses;
	if (poses.empty() || t < poses.front().timestamp || t > poses.back().timestamp)
		return false;
	const auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const hal::VioPose &p, Timestamp x) { return p.timestamp < x; });
	if (it->timestamp == t || it == poses.begin()) {
		out = pipeline::toIsometry(it->T_world_camera);
		return true;
	}
	const hal::VioPose &b = *it, &a = *(it - 1);
	out = pipeline::interpolatePose(a.timestamp, pipeline::toIsometry(a.T_world_camera), b.timestamp, pipeline::toIsometry(b.T_world_camera), t);
	return true;
}

double trueIncidence(const GroundTruth &truth, const hal::CameraIntrinsics &rgb, const hal::WordTruth &word)
{
	Eigen::Isometry3d T_true;
	if (!truePose(truth, word.timestamp, T_true))
		return -1.0;
	/* words.txt and landmarks_gt.txt write a phrase's spaces as '_': compared as text. */
	const std::string text = hal::replay_text::textOfToken(word.text);
	const Eigen::Vector2d centre(0.25 * (word.quad[0] + word.quad[2] + word.quad[4] + word.quad[6]), 0.25 * (word.quad[1] + word.quad[3] + word.quad[5] + word.quad[7]));
	const Eigen::Isometry3d T_camera_world = T_true.inverse();
	double nearest = std::numeric_limits<double>::infinity(), incidence = -1.0;
	for (const hal::LandmarkTruth &sign : truth.landmarks) {
		const Eigen::Vector3d at(sign.position[0], sign.position[1], sign.position[2]), normal(sign.normal[0], sign.normal[1], sign.normal[2]);
		const Eigen::Vector3d inCamera = T_camera_world * at;
		if (hal::replay_text::textOfToken(sign.text) != text || inCamera.z() <= 0.0 || normal.norm() <= 0.0)
			continue;
		const Eigen::Vector2d projected(rgb.fx * inCamera.x() / inCamera.z() + rgb.cx, rgb.fy * inCamera.y() / inCamera.z() + rgb.cy);
		if ((projected - centre).norm() >= nearest)
			continue;
		nearest = (projected - centre).norm();
		const Eigen::Vector3d ray = (at - T_true.translation()).normalized();
		incidence = std::acos(std::min(1.0, std::abs(ray.dot(normal.normalized())))) * 180.0 / M_PI;
	}
	return incidence;
}

TrajectoryEvaluation evaluateTrajectory(const mapping::TextMapper &mapper, const GroundTruth &truth)
{
	TrajectoryEvaluation e;
	const auto frames = mapper.frames();
	if (frames.empty() || truth.empty())
		return e;
	double sumSlam = 0, sumVio = 0;
	bool havePrevious = false;
	Eigen::Isometry3d prevSlam, prevVio, prevTrue;
	for (std::size_t i = 0; i < frames.size(); ++i) {
		Eigen::Isometry3d T_true;
		if (!truePose(truth, frames[i].timestamp, T_true))
			continue;
		const Eigen::Isometry3d T_slam = mapper.framePose(static_cast<int>(i));
		const Eigen::Isometry3d &T_vio = frames[i].vio;
		FrameError f;
		f.t = toSeconds(frames[i].timestamp - frames.front().timestamp);
		f.slam = (T_slam.translation() - T_true.translation()).norm();
		f.vio = (T_vio.translation() - T_true.translation()).norm();
		e.frames.push_back(f);
		sumSlam += f.slam * f.slam, sumVio += f.vio * f.vio;
		e.max_slam = std::max(e.max_slam, f.slam), e.max_vio = std::max(e.max_vio, f.vio);
		if (havePrevious) {
			const Eigen::Isometry3d truthStep = prevTrue.inverse() * T_true;
			e.relative_slam += squaredDifference(prevSlam.inverse() * T_slam, truthStep);
			e.relative_vio += squaredDifference(prevVio.inverse() * T_vio, truthStep);
		}
		prevSlam = T_slam, prevVio = T_vio, prevTrue = T_true, havePrevious = true;
	}
	if (e.frames.empty())
		return e;
	const double n = static_cast<double>(e.frames.size());
	e.ate_slam = std::sqrt(sumSlam / n), e.ate_vio = std::sqrt(sumVio / n);
	double lateSlam = 0, lateVio = 0;
	const std::size_t from = e.frames.size() * 2 / 3;
	for (std::size_t i = from; i < e.frames.size(); ++i)
		lateSlam += e.frames[i].slam * e.frames[i].slam, lateVio += e.frames[i].vio * e.frames[i].vio;
	const double m = static_cast<double>(e.frames.size() - from);
	e.late_slam = std::sqrt(lateSlam / m), e.late_vio = std::sqrt(lateVio / m);
	return e;
}

MapEvaluation evaluateMap(const mapping::TextMapper &mapper, const GroundTruth &truth, const std::vector<std::string> &lexicon)
{
	MapEvaluation e;
	constexpr double kSameSign = 1.0; /* m: a landmark this close to a sign of its text is on it */
	std::vector<int> perSign(truth.landmarks.size(), 0);
	for (std::size_t s = 0; s < truth.landmarks.size(); ++s)
		if (std::find(lexicon.begin(), lexicon.end(), truth.landmarks[s].text) != lexicon.end())
			++e.signs;
	auto nearestSign = [&](const std::string_view text, const Eigen::Vector3d &p, double &distance) {
		int best = -1;
		distance = std::numeric_limits<double>::infinity();
		for (std::size_t s = 0; s < truth.landmarks.size(); ++s) {
			const hal::LandmarkTruth &sign = truth.landmarks[s];
			if (sign.text != text)
				continue;
			const double d = (Eigen::Vector3d(sign.position[0], sign.position[1], sign.position[2]) - p).norm();
			if (d < distance)
				distance = d, best = static_cast<int>(s);
		}
		return distance <= kSameSign ? best : -1;
	};
	std::vector<double> errors;
	for (const mapping::TextLandmark &l : mapper.landmarks()) {
		LandmarkMatch match;
		match.landmark = l.id;
		double distance = 0;
		match.truth = nearestSign(l.text.view(), mapper.landmarkPosition(l.id), distance);
		match.error = distance;
		if (match.truth < 0) {
			++e.spurious;
		} else {
			if (perSign[static_cast<std::size_t>(match.truth)]++ > 0)
				++e.duplicates;
			errors.push_back(distance);
		}
		e.matches.push_back(match);
	}
	for (const int count : perSign)
		e.mapped_signs += count > 0;
	if (!errors.empty()) {
		std::sort(errors.begin(), errors.end());
		e.median_error = errors[errors.size() / 2];
		e.max_error = errors.back();
	}
	/* A closure is wrong when the reading, placed with the true pose, lies on another sign than its landmark. */
	for (const mapping::AssociationRecord &r : mapper.associations()) {
		if (r.outcome != mapping::AssociationOutcome::kLoopClosure)
			continue;
		++e.loop_closures;
		Eigen::Isometry3d T_true;
		if (!truePose(truth, r.timestamp, T_true))
			continue;
		const mapping::TextLandmark &l = mapper.landmarks()[static_cast<std::size_t>(r.landmark)];
		double distance = 0;
		const int seen = nearestSign(l.text.view(), T_true * r.point_camera.cast<double>(), distance);
		const int mapped = e.matches[static_cast<std::size_t>(r.landmark)].truth;
		if (seen != mapped)
			++e.wrong_loop_closures;
	}
	/* Each measurement of a landmark against the true centre of the sign it is on, by incidence (a reading gated out measured no landmark). */
	constexpr double kEdges[] = {0.0, 45.0, 60.0, 70.0, 90.0};
	std::vector<std::vector<double>> binned(std::size(kEdges) - 1), whitened(std::size(kEdges) - 1);
	for (const mapping::AssociationRecord &r : mapper.associations()) {
		Eigen::Isometry3d T_true;
		const bool measured = r.outcome != mapping::AssociationOutcome::kRejected &&
				      (r.outcome != mapping::AssociationOutcome::kVerified || mapper.config().near_miss_measurements != 0);
		if (!measured || r.landmark < 0 || static_cast<std::size_t>(r.landmark) >= e.matches.size() ||
		    !truePose(truth, r.timestamp, T_true))
			continue;
		const int sign = e.matches[static_cast<std::size_t>(r.landmark)].truth;
		if (sign < 0)
			continue;
		const hal::LandmarkTruth &t = truth.landmarks[static_cast<std::size_t>(sign)];
		const Eigen::Vector3d centre(t.position[0], t.position[1], t.position[2]), normal(t.normal[0], t.normal[1], t.normal[2]);
		const Eigen::Vector3d point = T_true * r.point_camera.cast<double>();
		const Eigen::Vector3d ray = point - T_true.translation();
		if (ray.norm() <= 0.0 || normal.norm() <= 0.0)
			continue;
		const double incidence = std::acos(std::min(1.0, std::abs(ray.normalized().dot(normal.normalized())))) * 180.0 / M_PI;
		for (std::size_t b = 0; b + 1 < std::size(kEdges); ++b)
			if (incidence < kEdges[b + 1] || b + 2 == std::size(kEdges)) {
				binned[b].push_back((point - centre).norm());
				const Eigen::Vector3d error = T_true.rotation().transpose() * (point - centre); /* in the camera frame, as the covariance is */
				const Eigen::LDLT<Eigen::Matrix3d> covariance(r.covariance_camera.cast<double>());
				if (covariance.info() == Eigen::Success && covariance.isPositive())
					whitened[b].push_back(std::sqrt(std::max(0.0, error.dot(covariance.solve(error)))));
				break;
			}
	}
	for (std::size_t b = 0; b < binned.size(); ++b) {
		IncidenceBin bin;
		bin.from_deg = kEdges[b], bin.to_deg = kEdges[b + 1];
		std::vector<double> &off = binned[b];
		bin.readings = static_cast<int>(off.size());
		if (!off.empty()) {
			std::sort(off.begin(), off.end());
			bin.median_error = off[off.size() / 2];
			bin.p90_error = off[std::min(off.size() - 1, off.size() * 9 / 10)];
		}
		std::vector<double> &distances = whitened[b];
		if (!distances.empty()) {
			std::sort(distances.begin(), distances.end());
			bin.median_mahalanobis = distances[distances.size() / 2];
			bin.p90_mahalanobis = distances[std::min(distances.size() - 1, distances.size() * 9 / 10)];
		}
		e.readings_by_incidence.push_back(bin);
	}
	return e;
}

} /* namespace wayword::app */
