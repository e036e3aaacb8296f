#include <gtest/gtest.h>

#include <fstream>

#include "temp_dir.h"
#include "wayword/pipeline/pipeline_config.h"

using namespace wayword;
using namespace wayword::pipeline;

namespace {

std::string writeFile(const test::TempDir &dir, const std::string &name, const std::string &text)
{
	const std::string path = dir.path() + "/" + name;
	std::ofstream(path) << text;
	return path;
}

} /* namespace */

TEST(PipelineConfig, DefaultsAreValidAndRoundTrip)
{
	PipelineConfig defaults;
	ASSERT_TRUE(validatePipelineConfig(defaults));
	test::TempDir dir;
	defaults.mapper.gate_chi2 = 9.5;
	defaults.decoder = "tesseract";
	defaults.assumed_walls = "0,60";
	defaults.other_words = "EXIT, NO SMOKING";
	defaults.column_polarity = 0;
	defaults.score_on_ink = 0;
	defaults.walls_on_text_side = 0;
	ASSERT_TRUE(writePipelineConfig(dir.path() + "/all.yaml", defaults));
	Expected<PipelineConfig> read = readPipelineConfig(dir.path() + "/all.yaml");
	ASSERT_TRUE(read) << read.status().toString();
	EXPECT_EQ(read->mapper.gate_chi2, 9.5);
	EXPECT_EQ(read->decoder, "tesseract");
	EXPECT_EQ(read->assumed_walls, "0,60");
	EXPECT_EQ(rectifierConfigOf(*read).assumed_walls, (std::vector<float>{0.0f, 60.0f}));
	EXPECT_EQ(rectifierConfigOf(PipelineConfig{}).assumed_walls, (std::vector<float>{0.0f, 77.0f, -77.0f})) << "head-on and past the grazing limit by default";
	EXPECT_TRUE(rectifierConfigOf(PipelineConfig{}).assumed_walls_on_text_side);
	EXPECT_FALSE(rectifierConfigOf(*read).assumed_walls_on_text_side);
	EXPECT_EQ(read->other_words, "EXIT, NO SMOKING");
	EXPECT_EQ(spotterConfigOf(*read).decoder.other_words, (std::vector<std::string>{"EXIT", "NO SMOKING"}));
	EXPECT_TRUE(spotterConfigOf(PipelineConfig{}).decoder.other_words.empty()) << "no other words by default";
	EXPECT_FALSE(spotterConfigOf(*read).decoder.column_polarity);
	EXPECT_FALSE(spotterConfigOf(*read).decoder.score_on_ink);
	EXPECT_TRUE(spotterConfigOf(PipelineConfig{}).decoder.column_polarity && spotterConfigOf(PipelineConfig{}).decoder.score_on_ink) << "both on by default";
	EXPECT_EQ(read->mapper.max_landmarks, defaults.mapper.max_landmarks);
	EXPECT_FLOAT_EQ(read->spotter.decoder.accept_score, defaults.spotter.decoder.accept_score);
}

TEST(PipelineConfig, PartialFileKeepsDefaults)
{
	test::TempDir dir;
	const std::string path = writeFile(dir, "part.yaml", "%YAML:1.0\n---\nmapper:\n   confirm_observations: 3\n");
	Expected<PipelineConfig> read = readPipelineConfig(path);
	ASSERT_TRUE(read) << read.status().toString();
	EXPECT_EQ(read->mapper.confirm_observations, 3);
	EXPECT_EQ(read->stages.frame_queue, PipelineConfig{}.stages.frame_queue);
}

TEST(PipelineConfig, BadInputNamesTheKey)
{
	test::TempDir dir;
	struct Case {
		const char *text;
		const char *expected;
	} cases[] = {
		{"%YAML:1.0\n---\nmapper:\n   gate_chi: 3\n", "mapper.gate_chi"},
		{"%YAML:1.0\n---\nmapperz:\n   gate_chi2: 3\n", "mapperz"},
		{"%YAML:1.0\n---\nmapper:\n   gate_chi2: -1\n", "mapper.gate_chi2"},
		{"%YAML:1.0\n---\nmapper:\n   max_landmarks: 2.5\n", "whole number"},
		{"%YAML:1.0\n---\nmapper:\n   gate_chi2: many\n", "expected a number"},
		{"%YAML:1.0\n---\nspotter:\n   decoder: deep\n", "spotter.decoder"},
		{"%YAML:1.0\n---\nstages:\n   flow_control: maybe\n", "flow_control"},
		{"%YAML:1.0\n---\nspotter:\n   assumed_walls: \"0,x\"\n", "spotter.assumed_walls"},
		{"%YAML:1.0\n---\nspotter:\n   assumed_walls: \"95\"\n", "outside -80..80"},
		{"%YAML:1.0\n---\nspotter:\n   other_words: \"EXIT,,STAIRS\"\n", "spotter.other_words: item 2"},
		{"%YAML:1.0\n---\nstages: 3\n", "expected a map"},
	};
	for (const Case &c : cases) {
		const std::string path = writeFile(dir, "bad.yaml", c.text);
		Expected<PipelineConfig> read = readPipelineConfig(path);
		ASSERT_FALSE(read) << c.text;
		EXPECT_NE(read.status().message().find(c.expected), std::string::npos) << read.status().toString();
		EXPECT_NE(read.status().message().find("bad.yaml"), std::string::npos) << read.status().toString();
	}
	EXPECT_EQ(readPipelineConfig(dir.path() + "/missing.yaml").status().code(), StatusCode::kNotFound);
	const std::string garbage = writeFile(dir, "garbage.yaml", "{{{ not yaml");
	EXPECT_FALSE(readPipelineConfig(garbage));
}
