#include <gtest/gtest.h>

#include "run_evaluation.h"

using namespace wayword;
using namespace wayword::app;

namespace {

hal::LandmarkTruth sign(const char *text, Eigen::Vector3d at, Eigen::Vector3d normal)
{
	hal::LandmarkTruth s;
	s.text = text;
	s.position = {at.x(), at.y(), at.z()};
	normal.normalize();
	s.normal = {normal.x(), normal.y(), normal.z()};
	s.width = 0.4, s.height = 0.1;
	return s;
}

/* A word's box of 40 x 20 px centred on (u, v). */
hal::WordTruth wordAt(Timestamp t, const char *text, double u, double v)
{
	hal::WordTruth w;
	w.timestamp = t;
	w.text = text;
	w.quad = {u - 20, v - 10, u + 20, v - 10, u + 20, v + 10, u - 20, v + 10};
	return w;
}

/* The camera at the origin looking along +z (T_world_camera the identity) over [0, 1000]. */
GroundTruth cameraAtOrigin()
{
	GroundTruth truth;
	truth.poses = {hal::VioPose{0, {}}, hal::VioPose{1000, {}}};
	return truth;
}

hal::CameraIntrinsics pinhole()
{
	hal::CameraIntrinsics k;
	k.width = 640, k.height = 480, k.fx = k.fy = 500.0, k.cx = 320.0, k.cy = 240.0;
	return k;
}

} /* namespace */

TEST(TrueIncidence, IsTheAngleBetweenTheRayToTheSignAndItsNormal)
{
	GroundTruth truth = cameraAtOrigin();
	truth.landmarks = {sign("EXIT", {0, 0, 2}, {0, 0, -1}), sign("FOUR", {1, 0, 1}, {0, 0, -1}), sign("NO_SMOKING", {0, 0, 3}, {1, 0, -1})};
	EXPECT_NEAR(trueIncidence(truth, pinhole(), wordAt(500, "EXIT", 320, 240)), 0.0, 1e-6);
	EXPECT_NEAR(trueIncidence(truth, pinhole(), wordAt(500, "FOUR", 820, 240)), 45.0, 1e-6);
	EXPECT_NEAR(trueIncidence(truth, pinhole(), wordAt(500, "NO_SMOKING", 320, 240)), 45.0, 1e-6) << "a phrase's '_' is its space either way";
}

TEST(TrueIncidence, TakesTheSignOfItsTextNearestTheWordsBox)
{
	GroundTruth truth = cameraAtOrigin();
	/* Two EXIT signs: one straight ahead, seen head-on, one off to the left seen 45 degrees off its normal. */
	truth.landmarks = {sign("EXIT", {0, 0, 2}, {0, 0, -1}), sign("EXIT", {-1, 0, 1}, {0, 0, -1}), sign("EXIT", {0, 0, -2}, {0, 0, 1})};
	EXPECT_NEAR(trueIncidence(truth, pinhole(), wordAt(500, "EXIT", 330, 240)), 0.0, 1e-6);
	EXPECT_NEAR(trueIncidence(truth, pinhole(), wordAt(500, "EXIT", 0, 240)), 45.0, 1e-6) << "(-1, 0, 1) projects at u = -180";
}

TEST(TrueIncidence, UnknownWithoutAPoseOrASignInFront)
{
	GroundTruth truth = cameraAtOrigin();
	truth.landmarks = {sign("EXIT", {0, 0, 2}, {0, 0, -1}), sign("FOUR", {0, 0, -2}, {0, 0, 1})};
	EXPECT_LT(trueIncidence(truth, pinhole(), wordAt(2000, "EXIT", 320, 240)), 0.0) << "no true pose at t = 2000";
	EXPECT_LT(trueIncidence(truth, pinhole(), wordAt(500, "AND", 320, 240)), 0.0) << "no sign of its text";
	EXPECT_LT(trueIncidence(truth, pinhole(), wordAt(500, "FOUR", 320, 240)), 0.0) << "its sign is behind the camera";
}
