#include "run_labels.h"

#include <gtest/gtest.h>

#include "temp_dir.h"

namespace wayword::app {
namespace {

using test::TempDir;
using test::writeText;

/* A run whose map holds AND (3 readings), SCORE (2 readings) and FOUR (3 readings, read as FOUR twice in one frame). */
void writeRun(const TempDir &dir)
{
	writeText(dir / "landmarks.txt", "# id TEXT x y z sxx syy szz\n"
					 "0 AND 1 0 1.5 0.001 0.001 0.001\n"
					 "1 SCORE 2 0 1.5 0.001 0.001 0.001\n"
					 "2 FOUR 3 0 1.5 0.001 0.001 0.001\n");
	writeText(dir / "associations.txt", "# timestamp OUTCOME landmark TEXT mahalanobis2 x y z\n"
					    "10.0 promoted 0 AND 0.000 0 0 2\n"
					    "10.2 promoted 0 AND 0.000 0 0 2\n"
					    "10.4 mapped 0 AND 1.2 0 0 2\n"
					    "10.4 promoted 1 SCORE 0.000 1 0 2\n"
					    "10.6 promoted 1 SCORE 0.000 1 0 2\n"
					    "10.8 rejected 0 AND 40.0 3 0 2\n"
					    "11.0 mapped 2 FOUR 0.5 0 0 2\n"
					    "11.0 mapped 2 FOUR 0.5 0 0 2\n"
					    "11.2 loop_closure 2 FOUR 0.7 0 0 2\n"
					    "11.4 mapped 7 THIS 0.1 0 0 2\n");
	writeText(dir / "detections.txt", "# timestamp TEXT score u0 v0 u1 v1 u2 v2 u3 v3\n"
					  "10.000000 AND 0.97 10 10 50 10 50 30 10 30\n"
					  "10.200000 AND 0.96 12 10 52 10 52 30 12 30\n"
					  "10.300000 AND 0.95 14 10 54 10 54 30 14 30\n" /* no depth: no association */
					  "10.400000 AND 0.95 16 10 56 10 56 30 16 30\n"
					  "10.400000 SCORE 0.99 100 10 160 10 160 30 100 30\n"
					  "10.600000 SCORE 0.99 100 10 160 10 160 30 100 30\n"
					  "10.800000 AND 0.93 300 10 340 10 340 30 300 30\n" /* gated out */
					  "11.000000 FOUR 0.96 20 40 60 40 60 60 20 60\n"
					  "11.000000 FOUR 0.95 200 40 240 40 240 60 200 60\n"
					  "11.200000 FOUR 0.97 22 40 62 40 62 60 22 60\n"
					  "11.400000 THIS 0.97 22 80 62 80 62 99 22 99\n"); /* a landmark the final map lost */
}

TEST(RunLabels, TheReadingsTheMapKeptOnLandmarksReadOftenEnoughAreTheLabels)
{
	TempDir dir;
	writeRun(dir);
	const Expected<RunLabels> labels = readRunLabels(dir.path(), 3);
	ASSERT_TRUE(labels) << labels.status().toString();
	EXPECT_EQ(labels->readings, 11u);
	ASSERT_EQ(labels->words.size(), 6u); /* AND x3, FOUR x3 */
	EXPECT_EQ(labels->weak_landmark, 2u); /* SCORE: two readings */
	EXPECT_EQ(labels->without_landmark, 3u); /* no depth, gated out, landmark not in the map */
	EXPECT_EQ(labels->words[0].text, "AND");
	EXPECT_EQ(labels->words[0].timestamp, 10 * kNanosecondsPerSecond);
	EXPECT_EQ(labels->words[1].timestamp, 10 * kNanosecondsPerSecond + 200'000'000);
	EXPECT_DOUBLE_EQ(labels->words[2].quad[0], 16.0);
	/* Two readings of one word in one frame pair with its two associations in order. */
	EXPECT_EQ(labels->words[3].text, "FOUR");
	EXPECT_DOUBLE_EQ(labels->words[4].quad[0], 200.0);
	EXPECT_EQ(labels->map_texts, (std::vector<std::string>{"AND", "FOUR"}));

	/* With two readings enough, SCORE's are labels too. */
	const Expected<RunLabels> lenient = readRunLabels(dir.path(), 2);
	ASSERT_TRUE(lenient);
	EXPECT_EQ(lenient->words.size(), 8u);
	EXPECT_EQ(lenient->weak_landmark, 0u);
}

TEST(RunLabels, AMissingFileIsNamed)
{
	TempDir dir;
	writeRun(dir);
	std::remove((dir / "associations.txt").c_str());
	const Expected<RunLabels> labels = readRunLabels(dir.path(), 3);
	ASSERT_FALSE(labels);
	EXPECT_EQ(labels.status().code(), StatusCode::kNotFound);
	EXPECT_NE(labels.status().message().find("associations.txt"), std::string::npos);
}

TEST(RunLabels, MalformedLinesAreRefusedNamingFileAndLine)
{
	const struct {
		const char *file;
		const char *line;
		const char *says;
	} cases[] = {
		{"landmarks.txt", "x AND 1 0 1.5 0 0 0", "landmarks.txt:2: landmark id 'x'"},
		{"landmarks.txt", "0 AND 1 0 1.5", "landmarks.txt:2: expected 8 fields"},
		{"associations.txt", "10.0 merged 0 AND 0 0 0 2", "associations.txt:2: outcome 'merged'"},
		{"associations.txt", "ten promoted 0 AND 0 0 0 2", "associations.txt:2: timestamp 'ten'"},
		{"associations.txt", "10.0 promoted zero AND 0 0 0 2", "associations.txt:2: landmark 'zero'"},
		{"associations.txt", "10.0.5 promoted 0 AND 0 0 0 2", "associations.txt:2: timestamp '10.0.5'"},
		{"detections.txt", "10.0 AND high 10 10 50 10 50 30 10 30", "detections.txt:2: score 'high'"},
		{"detections.txt", "10.0 AND 0.9 10 10 50 10 50 30 10 nan", "detections.txt:2: corner coordinate 'nan'"},
		{"detections.txt", "10.0 AND 0.9 10 10", "detections.txt:2: expected 11 fields"},
	};
	for (const auto &c : cases) {
		TempDir dir;
		writeRun(dir);
		writeText(dir / c.file, std::string("# header\n") + c.line + "\n");
		const Expected<RunLabels> labels = readRunLabels(dir.path(), 3);
		ASSERT_FALSE(labels) << c.line;
		EXPECT_EQ(labels.status().code(), StatusCode::kParseError) << c.line;
		EXPECT_NE(labels.status().message().find(c.says), std::string::npos) << labels.status().message();
	}
}

} /* namespace */
} /* namespace wayword::app */
