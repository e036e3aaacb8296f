#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "shared_data.h"
#include "temp_dir.h"
#include "wayword/smoother/dataset.h"

namespace wayword::smoother {
namespace {

#define SKIP_WITHOUT(path) WAYWORD_SKIP_WITHOUT(path)

TEST(Dataset, ReadsManhattan)
{
	const std::string path = test::slamDataPath("isam_kaess/manhattanOlson3500.txt");
	SKIP_WITHOUT(path);
	Expected<Dataset> d = readDataset(path);
	ASSERT_TRUE(d) << d.status().toString();
	EXPECT_EQ(d->pose_count, 3500);
	EXPECT_EQ(d->measurements.size(), 5598u);
	EXPECT_FALSE(d->three_d);
	/* iSAM writes square-root information: 44.72 on the diagonal, Omega = 2000. */
	EXPECT_NEAR(d->measurements[0].sqrt_information(0, 0), 44.72135955, 1e-9);
}

TEST(Dataset, ReadsVictoriaParkWithLandmarks)
{
	const std::string path = test::slamDataPath("isam_kaess/victoriaPark.txt");
	SKIP_WITHOUT(path);
	Expected<Dataset> d = readDataset(path);
	ASSERT_TRUE(d) << d.status().toString();
	EXPECT_EQ(d->used_poses, 6969);
	EXPECT_GE(d->pose_count, 6969);
	std::size_t landmarks = 0;
	std::set<int> distinct;
	for (const Measurement &m : d->measurements)
		if (m.kind == MeasurementKind::kPoint2InPose) {
			++landmarks;
			distinct.insert(m.to);
		}
	EXPECT_EQ(landmarks, 3640u);
	EXPECT_EQ(distinct.size(), 151u);
}

TEST(Dataset, GtsamVictoriaCovarianceMatchesTheIsamSquareRootInformation)
{
	const std::string isam = test::slamDataPath("isam_kaess/victoriaPark.txt"), gtsam = test::slamDataPath("gtsam/victoria_park.txt");
	SKIP_WITHOUT(gtsam);
	Expected<Dataset> a = readDataset(isam);
	Expected<Dataset> b = readDataset(gtsam, NoiseConvention::kCovariance);
	ASSERT_TRUE(a && b) << b.status().toString();
	ASSERT_EQ(a->measurements.size(), b->measurements.size());
	/* Odometry: covariance 1e-4 is sqrt information 100. */
	EXPECT_NEAR(b->measurements[0].sqrt_information(0, 0), a->measurements[0].sqrt_information(0, 0), 1e-6);
}

TEST(Dataset, ReadsSphereAndG2o)
{
	const std::string sphere = test::slamDataPath("isam_kaess/sphere2500.txt");
	SKIP_WITHOUT(sphere);
	Expected<Dataset> s = readDataset(sphere);
	ASSERT_TRUE(s) << s.status().toString();
	EXPECT_TRUE(s->three_d);
	EXPECT_EQ(s->measurements.size(), 4949u);
	Expected<Dataset> g = readDataset(test::slamDataPath("gtsam/pose2example.txt"));
	ASSERT_TRUE(g) << g.status().toString();
	EXPECT_FALSE(g->initial_poses.empty());
	Expected<Dataset> g3 = readDataset(test::slamDataPath("gtsam/pose3example.txt"));
	ASSERT_TRUE(g3) << g3.status().toString();
	EXPECT_TRUE(g3->three_d);
}

struct BadDataset {
	const char *name;
	const char *text;
	const char *expected;
};

class DatasetErrors : public ::testing::TestWithParam<BadDataset> {};

TEST_P(DatasetErrors, NameTheLine)
{
	test::TempDir dir;
	test::writeText(dir / "bad.txt", GetParam().text);
	Expected<Dataset> d = readDataset(dir / "bad.txt");
	ASSERT_FALSE(d);
	EXPECT_NE(d.status().message().find(GetParam().expected), std::string::npos) << d.status().message();
}

INSTANTIATE_TEST_SUITE_P(
	Lines, DatasetErrors,
	::testing::Values(
		BadDataset{"MissingValue", "ODOMETRY 0 1 1 0 0 10 0 0 10 0\n", "bad.txt:1: ODOMETRY needs 11 values, found 10"},
		BadDataset{"TextForNumber", "ODOMETRY 0 1 1 zero 0 10 0 0 10 0 10\n", "bad.txt:1: 'zero' is not a finite number"},
		BadDataset{"NonFinite", "ODOMETRY 0 1 1 0 0 10 0 0 nan 0 10\n", "bad.txt:1: 'nan' is not a finite number"},
		BadDataset{"NonPositiveNoise", "ODOMETRY 0 1 1 0 0 10 0 0 -10 0 10\n", "bad.txt:1: square-root information has a non-positive diagonal"},
		BadDataset{"NotPositiveDefinite", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n",
			   "bad.txt:3: information matrix is not positive definite"},
		BadDataset{"UnknownPose", "ODOMETRY 0 1 1 0 0 10 0 0 10 0 10\nEDGE2 5 7 1 0 0 10 0 0 10 0 10\n",
			   "bad.txt:2: pose 5 is measured before any measurement reaches it"},
		BadDataset{"EdgeWithoutVertex", "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 5 1 0 0 1 0 0 1 0 1\n", "bad.txt:2: edge names pose 5"},
		BadDataset{"UnknownRecord", "ODOMETRY 0 1 1 0 0 10 0 0 10 0 10\nWALL 1 2 3\n", "bad.txt:2: unknown record 'WALL'"},
		BadDataset{"NegativeId", "ODOMETRY -1 1 1 0 0 10 0 0 10 0 10\n", "bad.txt:1: ODOMETRY needs two non-negative integer ids"},
		BadDataset{"Empty", "# nothing\n", "no measurements"}),
	[](const auto &test_info) { return std::string(test_info.param.name); });

TEST(Dataset, MissingFileIsNotFound)
{
	Expected<Dataset> d = readDataset("/nonexistent/data.g2o");
	ASSERT_FALSE(d);
	EXPECT_EQ(d.status().code(), StatusCode::kNotFound);
}

} /* namespace */
} /* namespace wayword::smoother */
