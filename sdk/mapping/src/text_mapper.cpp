#include "wayword/mapping/text_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "wayword/mapping/text_match.h"
#include "wayword/smoother/factors.h"
#include "wayword/smoother/variables.h"

namespace wayword::mapping {

namespace {

smoother::Value poseValue(const Eigen::Isometry3d &T)
{
	return smoother::pose3Value(T.translation(), Eigen::Quaterniond(T.rotation()).normalized());
}

Eigen::Isometry3d poseOf(const smoother::Value &value)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = smoother::rotationOf(value).normalized().toRotationMatrix();
	T.translation() = smoother::translationOf(value);
	return T;
}

smoother::SmootherCapacities capacitiesFor(const MapperConfig &config)
{
	smoother::SmootherCapacities capacities;
	capacities.variables = (config.vio.modelsDriftRate() ? 2 : 1) * config.max_keyframes + config.max_landmarks;
	capacities.factors = config.max_factors;
	capacities.nonzeros = config.smoother_nonzeros;
	return capacities;
}

double seconds(Duration d) { return toSeconds(d); }

} /* namespace */

TextMapper::TextMapper(const MapperConfig &config)
	: config_(config), smoother_(std::make_unique<smoother::IncrementalSmoother>(capacitiesFor(config), config.smoother)),
	  frames_(static_cast<std::size_t>(config.max_frames)), keyframes_(static_cast<std::size_t>(config.max_keyframes)),
	  landmarks_(static_cast<std::size_t>(config.max_landmarks)), landmarkLastFrame_(static_cast<std::size_t>(config.max_landmarks)),
	  candidates_(static_cast<std::size_t>(config.max_candidates)), log_(static_cast<std::size_t>(config.max_association_log)),
	  changed_(static_cast<std::size_t>(config.max_landmarks)), changedOut_(static_cast<std::size_t>(config.max_landmarks)),
	  changedFlag_(static_cast<std::size_t>(config.max_landmarks))
{
	for (int i = 0; i < config.max_candidates; ++i)
		(void)candidates_.push_back(Candidate{});
	for (int i = 0; i < config.max_landmarks; ++i) {
		(void)changedFlag_.push_back(0);
		(void)landmarkLastFrame_.push_back(-1);
	}
}

TextMapper::~TextMapper() = default;

Status TextMapper::addFrame(Timestamp timestamp, const Eigen::Isometry3d &vio, bool vio_gap)
{
	if (!frames_.empty() && timestamp <= frames_.back().timestamp)
		return makeError(StatusCode::kInvalidArgument, "frame at ", seconds(timestamp), " s is not after the previous one");
	if (frames_.full()) {
		++stats_.frames_over_capacity;
		return makeError(StatusCode::kResourceExhausted, "mapper.max_frames (", config_.max_frames, ") is full");
	}
	++stats_.frames;
	bool newKeyframe = keyframes_.empty();
	bool jump = false;
	if (!newKeyframe) {
		const KeyframeRecord &last = keyframes_.back();
		const Eigen::Isometry3d step = last.vio.inverse() * vio;
		const double distance = step.translation().norm();
		const double angle = Eigen::AngleAxisd(step.rotation()).angle();
		const double gap = seconds(timestamp - frames_.back().timestamp);
		const Eigen::Isometry3d &previous = frames_.back().vio;
		jump = vio_gap || (previous.inverse() * vio).translation().norm() > config_.vio.max_step || gap > config_.vio.max_gap;
		newKeyframe = jump || distance >= config_.keyframe_distance || angle >= config_.keyframe_angle ||
			      seconds(timestamp - last.timestamp) >= config_.keyframe_interval;
	}
	if (newKeyframe && keyframes_.full()) {
		++stats_.frames_over_capacity;
		return makeError(StatusCode::kResourceExhausted, "mapper.max_keyframes (", config_.max_keyframes, ") is full");
	}
	if (newKeyframe) {
		KeyframeRecord record;
		record.timestamp = timestamp;
		record.frame = static_cast<int>(frames_.size());
		record.vio = vio;
		if (keyframes_.empty()) {
			Expected<int> variable = smoother_->addVariable(smoother::VariableType::kPose3, poseValue(vio));
			if (!variable)
				return variable.status();
			record.variable = *variable;
			/* The VIO's world frame is the map's: its first pose is the gauge. */
			const Expected<int> prior = smoother_->addFactor(smoother::priorFactor(
				record.variable, smoother::VariableType::kPose3, poseValue(vio),
				smoother::sqrtInformationFromSigmas({1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-4})));
			if (!prior)
				return prior.status();
			if (config_.vio.modelsDriftRate())
				WAYWORD_RETURN_IF_ERROR(addDriftRate(nullptr, 0.0, record));
		} else {
			const KeyframeRecord &last = keyframes_.back();
			const Eigen::Isometry3d relative = last.vio.inverse() * vio;
			if (jump)
				++stats_.vio_jumps;
			const double walked = relative.translation().norm();
			/* A jump is trusted to jump_sigma whatever the drift: it is not a step walked. */
			const bool drifting = last.drift_variable >= 0 && !jump;
			/* Start from the corrected previous keyframe, less the drift estimated meanwhile, so corrections carry forward. */
			Eigen::Isometry3d initial = poseOf(smoother_->value(last.variable)) * relative;
			if (drifting)
				initial.translation() -= walked * smoother_->value(last.drift_variable).head<3>();
			Expected<int> variable = smoother_->addVariable(smoother::VariableType::kPose3, poseValue(initial));
			if (!variable)
				return variable.status();
			record.variable = *variable;
			Expected<Eigen::Matrix<double, 6, 6>> information =
				smoother::sqrtInformationFromCovariance(vioRelativeCovariance(last.vio, vio, config_.vio, jump));
			if (!information)
				return information.status();
			const smoother::Factor step =
				drifting ? smoother::driftingBetweenFactor(last.variable, record.variable, last.drift_variable, poseValue(relative), walked, *information)
					: smoother::betweenFactor(smoother::FactorKind::kBetweenPose3, last.variable, record.variable, poseValue(relative), *information);
			const Expected<int> between = smoother_->addFactor(step);
			if (!between)
				return between.status();
			if (last.drift_variable >= 0)
				WAYWORD_RETURN_IF_ERROR(addDriftRate(&last, walked, record));
		}
		(void)keyframes_.push_back(record);
		++stats_.keyframes;
		dirty_ = true;
	}
	FrameRecord frame;
	frame.timestamp = timestamp;
	frame.keyframe = static_cast<int>(keyframes_.size()) - 1;
	frame.vio = vio;
	frame.T_keyframe_frame = keyframes_.back().vio.inverse() * vio;
	(void)frames_.push_back(frame);
	return Status::ok();
}

int TextMapper::findFrame(Timestamp timestamp) const
{
	const FrameRecord *begin = frames_.begin(), *end = frames_.end();
	const FrameRecord *it = std::lower_bound(begin, end, timestamp,
						 [](const FrameRecord &f, Timestamp t) { return f.timestamp < t; });
	if (it == end || it->timestamp != timestamp)
		return -1;
	return static_cast<int>(it - begin);
}

bool TextMapper::sameText(int word_a, std::string_view text_a, int word_b, std::string_view text_b) const
{
	if (word_a >= 0 || word_b >= 0)
		return word_a == word_b;
	return textsMatch(text_a, text_b, config_.text_match_coverage);
}

Status TextMapper::addObservations(std::span<const WordObservation> observations, std::span<ObservationFate> fates)
{
	/* Keyframes announced since the last update must be in the estimate to gate against. */
	Status first = observations.empty() ? Status::ok() : update();
	for (std::size_t i = 0; i < observations.size(); ++i) {
		ObservationFate fate = ObservationFate::kNoPoint;
		Status status = observe(observations[i], fate);
		if (i < fates.size())
			fates[i] = fate;
		if (!status && first)
			first = std::move(status);
	}
	Status promoted = promoteConfirmed();
	if (!promoted && first)
		first = std::move(promoted);
	return first;
}

Status TextMapper::promoteConfirmed()
{
	/*
	 * After a whole frame's readings: two texts read on one sign (OUR inside FOUR, often
	 * in the same frames) race to the confirmation. Neither is mapped while another
	 * text has been read at least as often at the same place; the one that pulls ahead
	 * is, and the other is then a misreading of a mapped sign (promote() excludes it).
	 */
	for (Candidate &candidate : candidates_)
		candidate.deferred = false;
	for (;;) {
		Candidate *next = nullptr;
		for (Candidate &candidate : candidates_)
			if (candidate.live && !candidate.deferred && candidate.count >= config_.confirm_observations && (!next || candidate.count > next->count))
				next = &candidate;
		if (!next)
			return Status::ok();
		const Eigen::Vector3d at = next->sum_world / next->count;
		bool tied = false;
		for (const Candidate &other : candidates_)
			tied = tied || (&other != next && other.live && other.count >= next->count &&
					!sameText(other.word, other.text.view(), next->word, next->text.view()) &&
					(other.sum_world / other.count - at).norm() < config_.exclusion_radius);
		if (tied) {
			next->deferred = true; /* until the next frame's readings */
			++stats_.promotions_deferred;
			continue;
		}
		WAYWORD_RETURN_IF_ERROR(promote(*next));
	}
}

Status TextMapper::observe(const WordObservation &observation, ObservationFate &fate)
{
	fate = ObservationFate::kNoPoint;
	++stats_.observations;
	if (!observation.has_point) {
		++stats_.observations_without_point;
		if (observation.near_miss && observation.ray_radius > 0.0)
			return verifyAlongRay(observation, fate);
		return Status::ok();
	}
	const int frameIndex = findFrame(observation.timestamp);
	if (frameIndex < 0) {
		++stats_.observations_unknown_frame;
		return Status::ok();
	}
	const FrameRecord &frame = frames_[static_cast<std::size_t>(frameIndex)];
	Measurement measurement;
	measurement.keyframe = frame.keyframe;
	measurement.timestamp = observation.timestamp;
	measurement.point_camera = observation.point_camera.cast<float>();
	measurement.covariance_camera = observation.covariance.cast<float>();
	const Eigen::Matrix3d R = frame.T_keyframe_frame.rotation();
	measurement.point_keyframe = frame.T_keyframe_frame * observation.point_camera;
	measurement.covariance = R * observation.covariance * R.transpose() +
				 Eigen::Matrix3d::Identity() * (config_.frame_offset_sigma * config_.frame_offset_sigma);
	const KeyframeRecord &keyframe = keyframes_[static_cast<std::size_t>(frame.keyframe)];
	const Eigen::Vector3d world = poseOf(smoother_->value(keyframe.variable)) * measurement.point_keyframe;
	if (observation.near_miss)
		++stats_.near_misses;

	/* Mapped landmarks of the same text: the smallest Mahalanobis distance inside the gate wins. */
	int best = -1;
	double bestDistance = std::numeric_limits<double>::infinity();
	int rejected = -1;
	double rejectedDistance = std::numeric_limits<double>::infinity();
	for (const TextLandmark &landmark : landmarks_) {
		if (!sameText(observation.word, observation.text.view(), landmark.word, landmark.text.view()))
			continue;
		if ((landmarkPosition(landmark.id) - world).norm() > config_.max_association_distance)
			continue;
		double distance = 0.0;
		if (gate(landmark.id, measurement, distance)) {
			if (distance < bestDistance)
				best = landmark.id, bestDistance = distance;
		} else if (rejected < 0 || distance < rejectedDistance) {
			rejected = landmark.id, rejectedDistance = distance;
		}
	}
	if (best >= 0) {
		if (landmarkLastFrame_[static_cast<std::size_t>(best)] == observation.timestamp) {
			++stats_.duplicate_in_frame;
			fate = ObservationFate::kDuplicate;
			return Status::ok();
		}
		TextLandmark &landmark = landmarks_[static_cast<std::size_t>(best)];
		const bool closure = seconds(observation.timestamp - landmark.last_seen) >= config_.loop_closure_gap;
		if (observation.near_miss)
			return verifyNearMiss(best, measurement, closure, bestDistance, fate);
		WAYWORD_RETURN_IF_ERROR(addMeasurement(best, measurement));
		fate = ObservationFate::kMeasured;
		if (closure) {
			++stats_.loop_closures;
			++landmark.loop_closures;
		}
		log(measurement, best, closure ? AssociationOutcome::kLoopClosure : AssociationOutcome::kMapped, bestDistance);
		return Status::ok();
	}
	/* A near miss is verified by a landmark or not kept: it never starts a landmark of its own. */
	if (observation.near_miss) {
		fate = ObservationFate::kUnverified;
		return Status::ok();
	}
	if (rejected >= 0) {
		++stats_.rejected_associations;
		log(measurement, rejected, AssociationOutcome::kRejected, rejectedDistance);
	}

	/* Not mapped yet: join a recent candidate of the same text nearby, or start one. */
	Candidate *join = nullptr, *free = nullptr, *oldest = nullptr;
	for (Candidate &candidate : candidates_) {
		if (candidate.live && seconds(observation.timestamp - candidate.last_seen) > config_.candidate_timeout) {
			candidate.live = false;
			++stats_.candidates_expired;
		}
		if (!candidate.live) {
			if (!free)
				free = &candidate;
			continue;
		}
		if (!oldest || candidate.last_seen < oldest->last_seen)
			oldest = &candidate;
		if (candidate.last_frame == observation.timestamp ||
		    !sameText(observation.word, observation.text.view(), candidate.word, candidate.text.view()))
			continue;
		if ((candidate.sum_world / candidate.count - world).norm() <= config_.candidate_radius)
			join = &candidate;
	}
	if (!join) {
		join = free;
		if (!join) {
			join = oldest;
			++stats_.candidates_evicted;
		}
		*join = Candidate{};
		join->live = true;
		join->word = observation.word;
		join->text = observation.text;
		++stats_.candidates_created;
	}
	if (join->count < kMaxPending)
		join->pending[join->count] = measurement;
	join->sum_world += world;
	++join->count;
	join->last_seen = observation.timestamp;
	join->last_frame = observation.timestamp;
	fate = ObservationFate::kCandidate;
	return Status::ok();
}

Status TextMapper::verifyAlongRay(const WordObservation &observation, ObservationFate &fate)
{
	const int frameIndex = findFrame(observation.timestamp);
	if (frameIndex < 0) {
		++stats_.observations_unknown_frame;
		return Status::ok();
	}
	++stats_.near_misses;
	fate = ObservationFate::kUnverified;
	const Eigen::Isometry3d T_camera_world = framePose(frameIndex).inverse();
	int found = -1;
	for (const TextLandmark &landmark : landmarks_) {
		if (!sameText(observation.word, observation.text.view(), landmark.word, landmark.text.view()))
			continue;
		const Eigen::Vector3d p = T_camera_world * landmarkPosition(landmark.id);
		const double range = p.norm();
		if (p.z() <= 0.0 || range > config_.max_association_distance)
			continue;
		if (std::acos(std::clamp(p.dot(observation.ray_camera) / range, -1.0, 1.0)) > observation.ray_radius)
			continue;
		/* Two landmarks of the word along one ray: the ray cannot tell which was read. */
		if (found >= 0)
			return Status::ok();
		found = landmark.id;
	}
	if (found < 0)
		return Status::ok();
	if (landmarkLastFrame_[static_cast<std::size_t>(found)] == observation.timestamp) {
		++stats_.duplicate_in_frame;
		fate = ObservationFate::kDuplicate;
		return Status::ok();
	}
	landmarkLastFrame_[static_cast<std::size_t>(found)] = observation.timestamp;
	++stats_.near_misses_verified;
	++stats_.near_misses_along_ray;
	fate = ObservationFate::kVerified;
	return Status::ok();
}

Status TextMapper::verifyNearMiss(int landmarkId, const Measurement &measurement, bool closure, double mahalanobis2, ObservationFate &fate)
{
	/*
	 * A loop's gate is the widest (the drift since the landmark was last seen), so a
	 * misreading passes it most easily, and a wrong closure costs the most: where near
	 * misses are measurements, a loop is closed by accepted readings alone, and near
	 * misses follow them.
	 */
	if (closure && config_.near_miss_measurements != 0) {
		++stats_.near_misses_stale;
		fate = ObservationFate::kUnverified;
		return Status::ok();
	}
	/* Unmeasured, it leaves last_seen alone: the accepted reading that measures the landmark after a gap still closes the loop. */
	if (config_.near_miss_measurements != 0)
		WAYWORD_RETURN_IF_ERROR(addMeasurement(landmarkId, measurement));
	else
		landmarkLastFrame_[static_cast<std::size_t>(landmarkId)] = measurement.timestamp;
	++stats_.near_misses_verified;
	log(measurement, landmarkId, AssociationOutcome::kVerified, mahalanobis2);
	fate = ObservationFate::kVerified;
	return Status::ok();
}

Status TextMapper::addDriftRate(const KeyframeRecord *previous, double walked, KeyframeRecord &record)
{
	const VioNoiseModel &vio = config_.vio;
	if (!previous) {
		/* The first keyframe's rate: a device's drift, unknown in direction. */
		Expected<int> drift = smoother_->addVariable(smoother::VariableType::kPoint3, smoother::point3Value(Eigen::Vector3d::Zero()));
		if (!drift)
			return drift.status();
		record.drift_variable = *drift;
		const Expected<int> prior = smoother_->addFactor(
			smoother::priorFactor(record.drift_variable, smoother::VariableType::kPoint3, smoother::point3Value(Eigen::Vector3d::Zero()),
					      smoother::sqrtInformationFromSigmas({vio.drift_rate_sigma, vio.drift_rate_sigma, vio.drift_rate_vertical_sigma})));
		return prior ? Status::ok() : prior.status();
	}
	/* The rate keeps most of itself over a step and takes the rest anew (Gauss-Markov over the distance walked). */
	const double keep = std::exp(-walked / vio.drift_rate_correlation_m);
	/* At least what 5 mm of walking renews: standing still must not tie the rates rigidly (a badly conditioned factor). */
	const double renewed = std::sqrt(std::max(1.0 - keep * keep, 1e-6));
	Expected<int> drift =
		smoother_->addVariable(smoother::VariableType::kPoint3, smoother::point3Value(keep * smoother_->value(previous->drift_variable).head<3>()));
	if (!drift)
		return drift.status();
	record.drift_variable = *drift;
	smoother::Factor walk = smoother::betweenFactor(
		smoother::FactorKind::kBetweenPoint3, previous->drift_variable, record.drift_variable, smoother::point3Value(Eigen::Vector3d::Zero()),
		smoother::sqrtInformationFromSigmas({renewed * vio.drift_rate_sigma, renewed * vio.drift_rate_sigma, renewed * vio.drift_rate_vertical_sigma}));
	walk.decay = keep;
	const Expected<int> added = smoother_->addFactor(walk);
	return added ? Status::ok() : added.status();
}

bool TextMapper::gate(int landmarkId, const Measurement &measurement, double &mahalanobis2) const
{
	const TextLandmark &landmark = landmarks_[static_cast<std::size_t>(landmarkId)];
	const int poseVariable = keyframes_[static_cast<std::size_t>(measurement.keyframe)].variable;
	mahalanobis2 = std::numeric_limits<double>::infinity();
	if (!smoother_->isPlaced(poseVariable) || !smoother_->isPlaced(landmark.variable))
		return false;
	Eigen::Matrix<double, 12, 12> joint;
	if (!smoother_->jointMarginalCovariance(poseVariable, landmark.variable, joint))
		return false;
	const Eigen::Isometry3d T_w_k = poseOf(smoother_->value(poseVariable));
	const Eigen::Matrix3d R_k_w = T_w_k.rotation().transpose();
	const Eigen::Vector3d inKeyframe = R_k_w * (landmarkPosition(landmarkId) - T_w_k.translation());
	const Eigen::Vector3d innovation = inKeyframe - measurement.point_keyframe;
	/* d(innovation) / d(pose tangent dt, dtheta; landmark) */
	Eigen::Matrix<double, 3, 9> J;
	J.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
	J.block<3, 3>(0, 3) = smoother::skew(inKeyframe);
	J.block<3, 3>(0, 6) = R_k_w;
	const Eigen::Matrix3d S = J * joint.topLeftCorner<9, 9>() * J.transpose() + measurement.covariance;
	const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
	if (ldlt.info() != Eigen::Success)
		return false;
	mahalanobis2 = innovation.dot(ldlt.solve(innovation));
	return std::isfinite(mahalanobis2) && mahalanobis2 <= config_.gate_chi2;
}

Status TextMapper::addMeasurement(int landmarkId, const Measurement &measurement)
{
	TextLandmark &landmark = landmarks_[static_cast<std::size_t>(landmarkId)];
	Expected<Eigen::Matrix<double, 6, 6>> information = smoother::sqrtInformationFromCovariance(measurement.covariance);
	if (!information)
		return information.status();
	smoother::Factor factor = smoother::pointFactor(smoother::FactorKind::kPointInPose3,
							keyframes_[static_cast<std::size_t>(measurement.keyframe)].variable, landmark.variable,
							smoother::point3Value(measurement.point_keyframe), *information);
	factor.kernel = smoother::RobustKernel::kHuber;
	factor.kernel_width = config_.observation_huber;
	const Expected<int> added = smoother_->addFactor(factor);
	if (!added)
		return added.status();
	++stats_.measurements;
	++landmark.observations;
	landmark.last_seen = std::max(landmark.last_seen, measurement.timestamp);
	landmarkLastFrame_[static_cast<std::size_t>(landmarkId)] = measurement.timestamp;
	markChanged(landmarkId);
	dirty_ = true;
	return Status::ok();
}

Status TextMapper::promote(Candidate &candidate)
{
	candidate.live = false;
	const Eigen::Vector3d at = candidate.sum_world / candidate.count;
	/*
	 * Near a landmark of another text read more often: within exclusion_radius of it, or
	 * (a sign passed again before the loop is closed, the pose drifted) its latest
	 * reading inside that landmark's gate, which holds the drift.
	 */
	const Measurement &latest = candidate.pending[std::min(candidate.count, kMaxPending) - 1];
	for (const TextLandmark &landmark : landmarks_) {
		if (landmark.observations <= candidate.count || sameText(candidate.word, candidate.text.view(), landmark.word, landmark.text.view()))
			continue;
		double mahalanobis2 = 0.0;
		if ((landmarkPosition(landmark.id) - at).norm() < config_.exclusion_radius ||
		    (config_.exclusion_radius > 0.0 && gate(landmark.id, latest, mahalanobis2))) {
			++stats_.candidates_excluded;
			return Status::ok();
		}
	}
	if (landmarks_.full()) {
		++stats_.landmarks_over_capacity;
		return makeError(StatusCode::kResourceExhausted, "mapper.max_landmarks (", config_.max_landmarks, ") is full");
	}
	Expected<int> variable = smoother_->addVariable(smoother::VariableType::kPoint3, smoother::point3Value(at));
	if (!variable)
		return variable.status();
	TextLandmark landmark;
	landmark.id = static_cast<int>(landmarks_.size());
	landmark.word = candidate.word;
	landmark.text = candidate.text;
	landmark.variable = *variable;
	landmark.first_seen = candidate.pending[0].timestamp;
	(void)landmarks_.push_back(landmark);
	++stats_.candidates_promoted;
	const int pending = std::min(candidate.count, kMaxPending);
	/* A candidate deferred for long (tied with another text) was read more often than it keeps readings. */
	stats_.candidate_readings_dropped += static_cast<std::uint64_t>(candidate.count - pending);
	for (int i = 0; i < pending; ++i) {
		WAYWORD_RETURN_IF_ERROR(addMeasurement(landmark.id, candidate.pending[i]));
		log(candidate.pending[i], landmark.id, AssociationOutcome::kPromoted, 0.0);
	}
	/* The sign was read that often, whatever was kept: what "read more often" compares. */
	landmarks_[static_cast<std::size_t>(landmark.id)].observations += candidate.count - pending;
	return Status::ok();
}

void TextMapper::log(const Measurement &measurement, int landmark, AssociationOutcome outcome, double mahalanobis2)
{
	AssociationRecord record;
	record.timestamp = measurement.timestamp;
	record.landmark = landmark;
	record.outcome = outcome;
	record.mahalanobis2 = static_cast<float>(mahalanobis2);
	record.point_camera = measurement.point_camera;
	record.covariance_camera = measurement.covariance_camera;
	if (!log_.push_back(record))
		++stats_.log_over_capacity;
}

void TextMapper::markChanged(int landmark)
{
	char &flag = changedFlag_[static_cast<std::size_t>(landmark)];
	if (!flag) {
		flag = 1;
		(void)changed_.push_back(landmark);
	}
}

std::span<const int> TextMapper::takeChangedLandmarks()
{
	changedOut_.clear();
	for (const int id : changed_) {
		(void)changedOut_.push_back(id);
		changedFlag_[static_cast<std::size_t>(id)] = 0;
	}
	changed_.clear();
	return {changedOut_.data(), changedOut_.size()};
}

Status TextMapper::update()
{
	if (!dirty_)
		return Status::ok();
	dirty_ = false;
	StageTimer::Scope scope(updateTimer_);
	Status status = smoother_->update();
	if (!status)
		++stats_.smoother_errors;
	/* Every landmark may have moved; publishers are told about those measured meanwhile. */
	return status;
}

Status TextMapper::finish()
{
	WAYWORD_RETURN_IF_ERROR(update());
	if (keyframes_.empty())
		return Status::ok();
	return smoother_->relinearize();
}

Eigen::Isometry3d TextMapper::keyframePose(int keyframe) const
{
	return poseOf(smoother_->value(keyframes_[static_cast<std::size_t>(keyframe)].variable));
}

Eigen::Vector3d TextMapper::vioDriftRate() const
{
	if (keyframes_.empty() || keyframes_.back().drift_variable < 0)
		return Eigen::Vector3d::Zero();
	return smoother_->value(keyframes_.back().drift_variable).head<3>();
}

Eigen::Isometry3d TextMapper::framePose(int frame) const
{
	const FrameRecord &record = frames_[static_cast<std::size_t>(frame)];
	return keyframePose(record.keyframe) * record.T_keyframe_frame;
}

Status TextMapper::keyframePositionCovariance(int keyframe, Eigen::Matrix3d &out) const
{
	Eigen::Matrix<double, 6, 6> covariance;
	WAYWORD_RETURN_IF_ERROR(smoother_->marginalCovariance(keyframes_[static_cast<std::size_t>(keyframe)].variable, covariance));
	/* The tangent's translation is in the body frame: rotate it into the world. */
	const Eigen::Matrix3d R = keyframePose(keyframe).rotation();
	out = R * covariance.topLeftCorner<3, 3>() * R.transpose();
	return Status::ok();
}

Eigen::Vector3d TextMapper::landmarkPosition(int landmark) const
{
	return smoother_->value(landmarks_[static_cast<std::size_t>(landmark)].variable).head<3>();
}

Status TextMapper::landmarkCovariance(int landmark, Eigen::Matrix3d &out) const
{
	Eigen::Matrix<double, 6, 6> covariance;
	WAYWORD_RETURN_IF_ERROR(smoother_->marginalCovariance(landmarks_[static_cast<std::size_t>(landmark)].variable, covariance));
	out = covariance.topLeftCorner<3, 3>();
	return Status::ok();
}

} /* namespace wayword::mapping */
