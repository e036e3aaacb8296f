#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "wayword/mapping/text_mapper.h"

using namespace wayword;
using namespace wayword::mapping;

namespace {

constexpr Duration kFrame = 200'000'000; /* 5 Hz */

struct Sign {
	std::string text;
	int word;
	Eigen::Vector3d position;
};

/* T_world_camera looking along heading psi, level, at height 1.4 m. */
Eigen::Isometry3d cameraAt(const Eigen::Vector2d &xy, double psi)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	const Eigen::Vector3d forward(std::cos(psi), std::sin(psi), 0.0), down(0, 0, -1), right = down.cross(forward);
	T.linear().col(0) = right;
	T.linear().col(1) = down;
	T.linear().col(2) = forward;
	T.translation() = Eigen::Vector3d(xy.x(), xy.y(), 1.4);
	return T;
}

/*
 * A walker circling a 12 m x 8 m rectangle counter-clockwise, turning its head to
 * the outer wall; signs 1.2 m outside the path. The VIO drifts by a yaw bias.
 */
class LoopWalk
{
public:
	explicit LoopWalk(unsigned seed) : rng_(seed)
	{
		/* Two EXIT signs at opposite corners: the same text, two landmarks. */
		signs_ = {{"EXIT", 0, {2.0, -1.2, 1.5}},  {"FOUR", 1, {6.0, -1.2, 1.6}},  {"SCORE", 2, {13.2, 3.0, 1.5}},
			  {"EXIT", 0, {10.0, 9.2, 1.5}},  {"SEVEN", 3, {4.0, 9.2, 1.4}},  {"AND", 4, {-1.2, 5.0, 1.5}}};
	}
	/* The true pose at step k (0.2 m per step along the rectangle). */
	Eigen::Isometry3d truth(int k) const
	{
		const double perimeter = 2 * (12.0 + 8.0);
		double s = std::fmod(0.2 * k, perimeter);
		Eigen::Vector2d p;
		double psi;
		if (s < 12) p = {s, 0}, psi = 0;
		else if ((s -= 12) < 8) p = {12, s}, psi = M_PI / 2;
		else if ((s -= 8) < 12) p = {12 - s, 8}, psi = M_PI;
		else s -= 12, p = {0, 8 - s}, psi = -M_PI / 2;
		/* Look 40 degrees towards the outer wall (to the right). */
		return cameraAt(p, psi - 0.7);
	}
	/* VIO: the true steps with a yaw error growing by 0.0008 rad per metre (2.5 times the simulator's). */
	Eigen::Isometry3d vio(int k)
	{
		if (k == 0) {
			vio_ = truth(0);
			return vio_;
		}
		Eigen::Isometry3d step = truth(k - 1).inverse() * truth(k);
		const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.0008 * 0.2, Eigen::Vector3d(0, -1, 0)).toRotationMatrix(); /* camera -y is up */
		step.linear() = yaw * step.linear();
		vio_ = vio_ * step;
		vio_.translation() += 0.2 * drift_rate_; /* a velocity bias: metres of error per metre walked */
		return vio_;
	}
	void setDriftRate(const Eigen::Vector3d &rate) { drift_rate_ = rate; }
	/* Readings of every sign in view: point in the camera frame with 2 cm noise. */
	std::vector<WordObservation> observe(int k, Timestamp t)
	{
		std::vector<WordObservation> out;
		std::normal_distribution<double> noise(0.0, 0.02);
		for (const Sign &sign : signs_) {
			const Eigen::Vector3d p = truth(k).inverse() * sign.position;
			if (p.z() < 0.5 || p.z() > 5.0 || std::abs(p.x() / p.z()) > 0.6)
				continue;
			WordObservation o;
			o.timestamp = t;
			o.word = sign.word;
			o.text.assign(sign.text);
			o.score = 0.9f;
			o.has_point = true;
			o.point_camera = p + Eigen::Vector3d(noise(rng_), noise(rng_), noise(rng_));
			o.covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
			out.push_back(o);
		}
		return out;
	}
	const std::vector<Sign> &signs() const { return signs_; }

private:
	std::mt19937 rng_;
	std::vector<Sign> signs_;
	Eigen::Isometry3d vio_ = Eigen::Isometry3d::Identity();
	Eigen::Vector3d drift_rate_ = Eigen::Vector3d::Zero();
};

Timestamp timeOf(int k) { return 1'000 * kNanosecondsPerSecond + k * kFrame; }

/* Frames [0, n) of the walk into the mapper, each with its VIO pose and its readings. */
void walkInto(TextMapper &mapper, LoopWalk &walk, int n)
{
	for (int k = 0; k < n; ++k) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
		ASSERT_TRUE(mapper.addObservations(walk.observe(k, timeOf(k))));
	}
	ASSERT_TRUE(mapper.update());
}

MapperConfig smallConfig()
{
	MapperConfig config;
	config.max_frames = 4000;
	config.max_keyframes = 2000;
	config.max_landmarks = 32;
	config.max_factors = 20000;
	config.smoother_nonzeros = std::size_t{1} << 20;
	config.max_association_log = 8000;
	config.vio.yaw_sigma_per_sqrt_m = 0.004;
	return config;
}

} /* namespace */

TEST(TextMapper, ClosesLoopsAndKeepsRepeatedWordsApart)
{
	LoopWalk walk(7);
	TextMapper mapper(smallConfig());
	const int steps = 3 * 200; /* three laps of 40 m */
	for (int k = 0; k < steps; ++k) {
		const Status added = mapper.addFrame(timeOf(k), walk.vio(k));
		ASSERT_TRUE(added) << added.toString();
		const std::vector<WordObservation> words = walk.observe(k, timeOf(k));
		const Status observed = mapper.addObservations(words);
		ASSERT_TRUE(observed) << observed.toString();
		const Status updated = mapper.update();
		ASSERT_TRUE(updated) << updated.toString();
	}
	ASSERT_TRUE(mapper.finish());
	/* Every sign once, the two EXITs apart. */
	ASSERT_EQ(mapper.landmarks().size(), walk.signs().size());
	int exits = 0;
	for (const TextLandmark &l : mapper.landmarks()) {
		double nearest = 1e9;
		for (const Sign &s : walk.signs())
			if (s.word == l.word)
				nearest = std::min(nearest, (s.position - mapper.landmarkPosition(l.id)).norm());
		EXPECT_LT(nearest, 0.25) << l.text.view();
		exits += l.text.view() == "EXIT";
	}
	EXPECT_EQ(exits, 2);
	EXPECT_GT(mapper.stats().loop_closures, 4u);
	/* The trajectory: text-SLAM well under the VIO's error at the end of the walk. */
	double slam = 0, vio = 0;
	for (int k = steps - 100; k < steps; ++k) {
		slam += (mapper.framePose(k).translation() - walk.truth(k).translation()).squaredNorm();
		vio += (mapper.frames()[static_cast<std::size_t>(k)].vio.translation() - walk.truth(k).translation()).squaredNorm();
	}
	EXPECT_LT(std::sqrt(slam), 0.35 * std::sqrt(vio)) << "slam " << std::sqrt(slam / 100) << " vio " << std::sqrt(vio / 100);
	Eigen::Matrix3d covariance;
	ASSERT_TRUE(mapper.landmarkCovariance(0, covariance));
	EXPECT_GT(covariance.trace(), 0.0);
	EXPECT_LT(covariance.trace(), 0.1);
}

/*
 * A VIO whose position drifts by a velocity bias (here 2 cm east, 1 cm north per metre
 * walked, with the yaw error): steps trusted as independent must be loose enough to
 * hold the drift over a lap, and then let each reading's noise bend the path. With the
 * drift rate a state, the steps are tight and the rate is learned from the signs.
 */
TEST(TextMapper, LearnsTheVioDriftRateFromTheSigns)
{
	const int steps = 3 * 200;
	auto run = [&](bool modelDrift, Eigen::Vector3d &rate) {
		LoopWalk walk(13);
		walk.setDriftRate({0.02, 0.01, 0.0});
		MapperConfig config = smallConfig();
		if (modelDrift) {
			config.vio.drift_rate_sigma = 0.03;
			config.vio.horizontal_sigma_per_sqrt_m = 0.005;
		} else {
			config.vio.drift_rate_sigma = 0.0;
			config.vio.horizontal_sigma_per_sqrt_m = 0.06;
		}
		TextMapper mapper(config);
		for (int k = 0; k < steps; ++k) {
			EXPECT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
			EXPECT_TRUE(mapper.addObservations(walk.observe(k, timeOf(k))));
			EXPECT_TRUE(mapper.update());
		}
		EXPECT_TRUE(mapper.finish());
		EXPECT_GT(mapper.stats().loop_closures, 4u);
		rate = mapper.vioDriftRate();
		double squared = 0;
		for (int k = 0; k < steps; ++k)
			squared += (mapper.framePose(k).translation() - walk.truth(k).translation()).squaredNorm();
		return std::sqrt(squared / steps);
	};
	Eigen::Vector3d withRate, withoutRate;
	const double modelled = run(true, withRate), steps_alone = run(false, withoutRate);
	EXPECT_EQ(withoutRate, Eigen::Vector3d::Zero()) << "no drift state without drift_rate_sigma";
	EXPECT_NEAR(withRate.x(), 0.02, 0.006) << withRate.transpose();
	EXPECT_NEAR(withRate.y(), 0.01, 0.006) << withRate.transpose();
	EXPECT_LT(modelled, 0.7 * steps_alone) << "RMS error " << modelled << " m with the drift rate a state, " << steps_alone << " m without";
}

TEST(TextMapper, WrongPlaceIsRejectedNotMerged)
{
	LoopWalk walk(3);
	TextMapper mapper(smallConfig());
	int k = 60;
	walkInto(mapper, walk, k);
	const std::size_t before = mapper.landmarks().size();
	ASSERT_GE(before, 1u);
	/* A reading of FOUR three metres from the mapped FOUR: outside the gate, a new candidate. */
	ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
	WordObservation o;
	o.timestamp = timeOf(k);
	o.word = 1;
	o.text.assign("FOUR");
	o.has_point = true;
	o.point_camera = walk.truth(k).inverse() * Eigen::Vector3d(6.0, -4.2, 1.6);
	o.covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
	const std::uint64_t rejected = mapper.stats().rejected_associations;
	ASSERT_TRUE(mapper.addObservations({&o, 1}));
	EXPECT_EQ(mapper.stats().rejected_associations, rejected + 1);
	EXPECT_EQ(mapper.landmarks().size(), before);
	/* The log says which landmark gated it out, and by how much. */
	const AssociationRecord &last = mapper.associations().back();
	EXPECT_EQ(last.outcome, AssociationOutcome::kRejected);
	EXPECT_EQ(last.timestamp, timeOf(k));
	EXPECT_EQ(mapper.landmarks()[static_cast<std::size_t>(last.landmark)].text.view(), "FOUR");
	EXPECT_GT(last.mahalanobis2, 11.34f);
}

/*
 * Another word read again and again on a mapped sign (OUR inside FOUR) is a misreading
 * of that sign: with the exclusion radius it is not mapped, without it it would be.
 */
TEST(TextMapper, AnotherWordOnAMappedSignIsAMisreading)
{
	for (const double radius : {0.1, 0.0}) {
		LoopWalk walk(4);
		MapperConfig config = smallConfig();
		config.exclusion_radius = radius;
		TextMapper mapper(config);
		int k = 60;
		walkInto(mapper, walk, k);
		const std::size_t before = mapper.landmarks().size();
		/* FOUR is mapped; now OUR is read on it in consecutive frames. */
		int four = -1;
		for (const TextLandmark &l : mapper.landmarks())
			if (l.text.view() == "FOUR")
				four = l.id;
		ASSERT_GE(four, 0);
		for (int i = 0; i < config.confirm_observations + 1; ++i, ++k) {
			ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
			const Eigen::Isometry3d pose = mapper.framePose(static_cast<int>(mapper.frames().size()) - 1);
			WordObservation o;
			o.timestamp = timeOf(k);
			o.word = 5;
			o.text.assign("OUR");
			o.has_point = true;
			o.point_camera = pose.inverse() * mapper.landmarkPosition(four) + Eigen::Vector3d(0.02, 0.0, 0.0);
			o.covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
			ASSERT_TRUE(mapper.addObservations({&o, 1}));
		}
		if (radius > 0.0) {
			EXPECT_EQ(mapper.landmarks().size(), before);
			EXPECT_GE(mapper.stats().candidates_excluded, 1u);
		} else {
			EXPECT_EQ(mapper.landmarks().size(), before + 1);
			EXPECT_EQ(mapper.stats().candidates_excluded, 0u);
		}
	}
}

/*
 * OUR and FOUR read on one new sign in the same frames: neither is mapped while they
 * are tied; FOUR, read once more, is, and OUR is then a misreading of it.
 */
TEST(TextMapper, TwoTextsOnOneNewSignRaceToTheConfirmation)
{
	LoopWalk walk(4);
	MapperConfig config = smallConfig();
	TextMapper mapper(config);
	int k = 60;
	walkInto(mapper, walk, k);
	const std::size_t before = mapper.landmarks().size();
	const Eigen::Vector3d sign(9.0, -0.6, 1.5); /* no sign of the walk there */
	/* One frame's readings, as the pipeline hands them over: one batch. */
	auto read = [&](std::initializer_list<std::pair<const char *, int>> words) {
		const Eigen::Isometry3d pose = mapper.framePose(static_cast<int>(mapper.frames().size()) - 1);
		std::vector<WordObservation> batch;
		for (const auto &[text, word] : words) {
			WordObservation o;
			o.timestamp = timeOf(k);
			o.word = word;
			o.text.assign(text);
			o.has_point = true;
			o.point_camera = pose.inverse() * sign + Eigen::Vector3d(word == 5 ? 0.02 : 0.0, 0.0, 0.0);
			o.covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
			batch.push_back(o);
		}
		ASSERT_TRUE(mapper.addObservations(batch));
	};
	/* Tied for ten frames: more readings than a candidate keeps (8). */
	for (int i = 0; i < 10; ++i, ++k) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
		read({{"FOUR", 1}, {"OUR", 5}});
	}
	EXPECT_EQ(mapper.landmarks().size(), before) << "tied: neither is mapped";
	EXPECT_GE(mapper.stats().promotions_deferred, 4u);
	ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
	read({{"FOUR", 1}});
	++k;
	ASSERT_EQ(mapper.landmarks().size(), before + 1);
	EXPECT_EQ(mapper.landmarks().back().text.view(), "FOUR");
	EXPECT_EQ(mapper.landmarks().back().observations, 11) << "every reading counts, though 8 are kept";
	EXPECT_EQ(mapper.stats().candidate_readings_dropped, 3u) << "the 3 not kept are counted";
	ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
	read({{"OUR", 5}});
	EXPECT_EQ(mapper.landmarks().size(), before + 1) << "OUR on the mapped FOUR is a misreading";
	EXPECT_GE(mapper.stats().candidates_excluded, 1u);

	/* Without the radius both are mapped as they are confirmed. */
	config.exclusion_radius = 0.0;
	TextMapper open(config);
	k = 60;
	walkInto(open, walk, k);
	ASSERT_TRUE(open.addFrame(timeOf(k), walk.vio(k)));
	for (int i = 0; i < config.confirm_observations; ++i, ++k) {
		if (i > 0) {
			ASSERT_TRUE(open.addFrame(timeOf(k), walk.vio(k)));
		}
		std::vector<WordObservation> batch(2);
		for (int w = 0; w < 2; ++w) {
			batch[static_cast<std::size_t>(w)].timestamp = timeOf(k);
			batch[static_cast<std::size_t>(w)].word = w == 0 ? 1 : 5;
			batch[static_cast<std::size_t>(w)].text.assign(w == 0 ? "FOUR" : "OUR");
			batch[static_cast<std::size_t>(w)].has_point = true;
			batch[static_cast<std::size_t>(w)].point_camera = open.framePose(static_cast<int>(open.frames().size()) - 1).inverse() * sign;
			batch[static_cast<std::size_t>(w)].covariance = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
		}
		ASSERT_TRUE(open.addObservations(batch));
	}
	EXPECT_EQ(open.landmarks().size(), before + 2);
	EXPECT_EQ(open.stats().promotions_deferred, 0u);
}

TEST(TextMapper, LateAndUnknownObservations)
{
	LoopWalk walk(5);
	TextMapper mapper(smallConfig());
	std::vector<std::vector<WordObservation>> held;
	for (int k = 0; k < 80; ++k) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
		held.push_back(walk.observe(k, timeOf(k)));
	}
	/* Words of old frames, newest first: accepted out of time order. */
	for (auto it = held.rbegin(); it != held.rend(); ++it)
		ASSERT_TRUE(mapper.addObservations(*it));
	ASSERT_TRUE(mapper.update());
	EXPECT_GE(mapper.landmarks().size(), 2u);
	EXPECT_EQ(mapper.stats().observations_unknown_frame, 0u);
	/* A frame never announced, and a word without depth: counted, not mapped. */
	WordObservation o = held[10].empty() ? WordObservation{} : held[10][0];
	o.timestamp = timeOf(10) + 1;
	ASSERT_TRUE(mapper.addObservations({&o, 1}));
	EXPECT_EQ(mapper.stats().observations_unknown_frame, 1u);
	o.timestamp = timeOf(10);
	o.has_point = false;
	ASSERT_TRUE(mapper.addObservations({&o, 1}));
	EXPECT_EQ(mapper.stats().observations_without_point, 1u);
	/* Frames must come in time order. */
	EXPECT_FALSE(mapper.addFrame(timeOf(5), walk.vio(5)));
}

TEST(TextMapper, StandingStillThenWalkingOn)
{
	/* A minute in front of the first sign (a keyframe a second, no distance walked), then the walk. */
	LoopWalk walk(17);
	TextMapper mapper(smallConfig());
	const Eigen::Isometry3d still = walk.vio(0);
	int k = 0;
	for (; k < 300; ++k) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k), still));
		ASSERT_TRUE(mapper.addObservations(walk.observe(0, timeOf(k))));
		ASSERT_TRUE(mapper.update());
	}
	for (int step = 1; step < 250; ++step, ++k) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(step)));
		ASSERT_TRUE(mapper.addObservations(walk.observe(step, timeOf(k))));
		ASSERT_TRUE(mapper.update());
	}
	ASSERT_TRUE(mapper.finish());
	EXPECT_GE(mapper.stats().keyframes, 60u);
	EXPECT_TRUE(mapper.vioDriftRate().allFinite());
	EXPECT_LT((mapper.framePose(k - 1).translation() - walk.truth(249).translation()).norm(), 0.25);
}

TEST(TextMapper, VioJumpIsCountedAndSurvived)
{
	LoopWalk walk(9);
	TextMapper mapper(smallConfig());
	for (int k = 0; k < 100; ++k) {
		Eigen::Isometry3d vio = walk.vio(k);
		if (k >= 50)
			vio.translation() += Eigen::Vector3d(3.0, 0.0, 0.0); /* the VIO reset by 3 m */
		ASSERT_TRUE(mapper.addFrame(timeOf(k), vio));
		ASSERT_TRUE(mapper.addObservations(walk.observe(k, timeOf(k))));
		ASSERT_TRUE(mapper.update());
	}
	EXPECT_EQ(mapper.stats().vio_jumps, 1u);
	for (int k = 0; k < 100; ++k)
		EXPECT_TRUE(mapper.framePose(k).translation().allFinite());
}

TEST(TextMapper, CapacityIsAnErrorNotACrash)
{
	LoopWalk walk(1);
	MapperConfig config = smallConfig();
	config.max_frames = 10;
	TextMapper mapper(config);
	for (int k = 0; k < 10; ++k)
		ASSERT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
	const Status full = mapper.addFrame(timeOf(10), walk.vio(10));
	EXPECT_EQ(full.code(), StatusCode::kResourceExhausted);
	EXPECT_NE(full.message().find("max_frames"), std::string::npos);
	EXPECT_EQ(mapper.stats().frames_over_capacity, 1u);
}

TEST(TextMapper, NoAllocationsPerFrame)
{
	LoopWalk walk(11);
	TextMapper mapper(smallConfig());
	std::vector<std::vector<WordObservation>> words;
	const int steps = 400;
	for (int k = 0; k < steps; ++k)
		words.push_back(walk.observe(k, timeOf(k)));
	std::uint64_t allocations = 0;
	for (int k = 0; k < steps; ++k) {
		const Eigen::Isometry3d vio = walk.vio(k);
		/* The first lap maps the signs (their first readings); the second is steady state. */
		test::AllocationScope scope;
		ASSERT_TRUE(mapper.addFrame(timeOf(k), vio));
		ASSERT_TRUE(mapper.addObservations(words[static_cast<std::size_t>(k)]));
		ASSERT_TRUE(mapper.update());
		(void)mapper.takeChangedLandmarks();
		if (k >= steps / 2)
			allocations += scope.allocations();
	}
	EXPECT_GT(mapper.stats().loop_closures, 0u);
	EXPECT_EQ(allocations, 0u);
}

namespace {

/* The walk's readings of frame k as near misses only. */
std::vector<WordObservation> asNearMisses(std::vector<WordObservation> words)
{
	for (WordObservation &w : words)
		w.near_miss = true;
	return words;
}

/* Walks (readings accepted) until two landmarks are mapped and the next frame reads a sign; returns that frame, announced, not yet read. */
int walkUntilTwoMappedAndOneInView(TextMapper &mapper, LoopWalk &walk)
{
	int k = 0;
	for (; k < 200; ++k) {
		EXPECT_TRUE(mapper.addFrame(timeOf(k), walk.vio(k)));
		if (mapper.landmarks().size() >= 2 && !walk.observe(k, timeOf(k)).empty())
			return k;
		EXPECT_TRUE(mapper.addObservations(walk.observe(k, timeOf(k))));
	}
	return k;
}

} /* namespace */

TEST(TextMapper, NearMissesAreVerifiedOnlyByALandmarkOfTheirWord)
{
	MapperConfig config = smallConfig();
	config.near_miss_measurements = 1;
	TextMapper mapper(config);
	LoopWalk walk(21);
	const int k = walkUntilTwoMappedAndOneInView(mapper, walk);
	ASSERT_LT(k, 200);
	ASSERT_EQ(mapper.landmarks().size(), 2u);
	const std::uint64_t measurements = mapper.stats().measurements;

	/* This frame's readings, refused by the spotter: those of a mapped sign are verified. */
	std::vector<WordObservation> words = asNearMisses(walk.observe(k, timeOf(k)));
	const auto mapped = [&](const WordObservation &w) {
		for (const TextLandmark &l : mapper.landmarks())
			if (l.word == w.word)
				return true;
		return false;
	};
	std::size_t ofMapped = 0;
	for (const WordObservation &w : words)
		ofMapped += mapped(w) ? 1u : 0u;
	ASSERT_GT(ofMapped, 0u);
	/* A near miss of a mapped word 2 m from its sign, and of a word never mapped. */
	WordObservation elsewhere = words.front();
	elsewhere.word = mapper.landmarks()[0].word, elsewhere.text = mapper.landmarks()[0].text;
	elsewhere.point_camera += Eigen::Vector3d(2.0, 0.0, 0.0);
	WordObservation unmapped = words.front();
	unmapped.word = 3, unmapped.text.assign("SEVEN");
	words.push_back(elsewhere);
	words.push_back(unmapped);
	std::vector<ObservationFate> fates(words.size(), ObservationFate::kNoPoint);
	ASSERT_TRUE(mapper.addObservations(words, fates));
	for (std::size_t i = 0; i + 2 < words.size(); ++i)
		EXPECT_EQ(fates[i], mapped(words[i]) ? ObservationFate::kVerified : ObservationFate::kUnverified) << words[i].text.view();
	EXPECT_EQ(fates[words.size() - 2], ObservationFate::kUnverified) << "2 m from its sign: outside the gate";
	EXPECT_EQ(fates[words.size() - 1], ObservationFate::kUnverified);
	EXPECT_EQ(mapper.stats().near_misses, words.size());
	EXPECT_EQ(mapper.stats().near_misses_verified, ofMapped);
	/* Verified near misses are measurements (near_miss_measurements 1); the others start nothing. */
	EXPECT_EQ(mapper.stats().measurements, measurements + ofMapped);
	EXPECT_EQ(mapper.associations().back().outcome, AssociationOutcome::kVerified);
	const std::uint64_t candidates = mapper.stats().candidates_created;
	for (int j = 1; j <= 4; ++j) {
		ASSERT_TRUE(mapper.addFrame(timeOf(k + j), walk.vio(k + j)));
		unmapped.timestamp = timeOf(k + j);
		ASSERT_TRUE(mapper.addObservations(std::vector<WordObservation>{unmapped}));
	}
	EXPECT_EQ(mapper.landmarks().size(), 2u) << "near misses of an unmapped word must never become a landmark";
	EXPECT_EQ(mapper.stats().candidates_created, candidates);
}

TEST(TextMapper, NearMissesNeedNotBeMeasuredAndMeasuredOnesCloseNoLoop)
{
	MapperConfig config = smallConfig();
	TextMapper mapper(config);
	LoopWalk walk(22);
	const int k = walkUntilTwoMappedAndOneInView(mapper, walk);
	ASSERT_LT(k, 200);
	const std::uint64_t measurements = mapper.stats().measurements;
	std::vector<WordObservation> words;
	for (const WordObservation &w : asNearMisses(walk.observe(k, timeOf(k))))
		for (const TextLandmark &l : mapper.landmarks())
			if (l.word == w.word)
				words.push_back(w);
	ASSERT_FALSE(words.empty());
	std::vector<ObservationFate> fates(words.size());
	ASSERT_TRUE(mapper.addObservations(words, fates));
	for (const ObservationFate f : fates)
		EXPECT_EQ(f, ObservationFate::kVerified);
	EXPECT_EQ(mapper.stats().measurements, measurements) << "near_miss_measurements 0 (the default): verified, but no factor";

	/*
	 * Standing still past loop_closure_gap: unmeasured, the same readings are verified
	 * again (they close nothing); measured, they would close a loop, and are not kept.
	 */
	for (const int measured : {0, 1}) {
		config.near_miss_measurements = measured;
		TextMapper again(config);
		LoopWalk same(22);
		ASSERT_EQ(walkUntilTwoMappedAndOneInView(again, same), k);
		const Eigen::Isometry3d still = again.frames().back().vio; /* where frame k was read from */
		int j = k + 1;
		for (; toSeconds(timeOf(j) - timeOf(k)) < config.loop_closure_gap + 1.0; ++j)
			ASSERT_TRUE(again.addFrame(timeOf(j), still));
		std::vector<WordObservation> late = words;
		for (WordObservation &w : late)
			w.timestamp = timeOf(j - 1);
		std::vector<ObservationFate> lateFates(late.size());
		ASSERT_TRUE(again.addObservations(late, lateFates));
		for (const ObservationFate f : lateFates)
			EXPECT_EQ(f, measured ? ObservationFate::kUnverified : ObservationFate::kVerified);
		EXPECT_EQ(again.stats().near_misses_stale, measured ? late.size() : 0u);
		EXPECT_EQ(again.stats().loop_closures, 0u);
	}
}

/* Without depth, a near miss is verified when a landmark of its word lies inside its quad's ray cone; it is not a measurement. */
TEST(TextMapper, NearMissesWithoutDepthAreVerifiedAlongTheirRay)
{
	TextMapper mapper(smallConfig());
	LoopWalk walk(23);
	const int k = walkUntilTwoMappedAndOneInView(mapper, walk);
	ASSERT_LT(k, 200);
	std::vector<WordObservation> words;
	for (WordObservation w : asNearMisses(walk.observe(k, timeOf(k))))
		for (const TextLandmark &l : mapper.landmarks())
			if (l.word == w.word) {
				w.has_point = false;
				w.ray_camera = w.point_camera.normalized();
				w.ray_radius = 0.05; /* a word of 0.2 m seen from 2 m */
				words.push_back(w);
			}
	ASSERT_FALSE(words.empty());
	WordObservation aside = words.front();
	aside.ray_camera = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * aside.ray_camera).normalized();
	WordObservation noRay = words.front();
	noRay.ray_radius = 0.0;
	words.push_back(aside);
	words.push_back(noRay);
	const std::uint64_t measurements = mapper.stats().measurements;
	std::vector<ObservationFate> fates(words.size());
	ASSERT_TRUE(mapper.addObservations(words, fates));
	for (std::size_t i = 0; i + 2 < words.size(); ++i)
		EXPECT_EQ(fates[i], ObservationFate::kVerified) << words[i].text.view();
	EXPECT_EQ(fates[words.size() - 2], ObservationFate::kUnverified) << "a ray 0.3 rad off the landmark";
	EXPECT_EQ(fates[words.size() - 1], ObservationFate::kNoPoint) << "no point and no ray: nothing to verify with";
	EXPECT_EQ(mapper.stats().near_misses_along_ray, words.size() - 2);
	EXPECT_EQ(mapper.stats().measurements, measurements) << "a ray is no measurement";
}
