#include <gtest/gtest.h>

#include "temp_dir.h"
#include "wayword/hal/sim/scene.h"

namespace wayword::hal::sim {
namespace {

TEST(Scene, DefaultSceneIsValidAndHasThePapersLexicon)
{
	const Scene scene = defaultScene();
	ASSERT_TRUE(validateScene(scene).isOk()) << validateScene(scene).toString();
	EXPECT_EQ(sceneLexicon(scene), gettysburgLexicon());
	EXPECT_EQ(gettysburgLexicon().size(), 25u);
	int doors = 0, distractors = 0;
	for (const SignSpec &sign : scene.signs) {
		doors += sign.kind == SignKind::kDoor;
		distractors += sign.kind == SignKind::kDistractor;
		EXPECT_GE(sign.height, 1.2);
		EXPECT_LE(sign.height, 1.9);
	}
	EXPECT_GE(doors, 4);
	EXPECT_GE(distractors, 2);
	EXPECT_FALSE(scene.clutter.empty());
}

TEST(Scene, LexiconSignsAreOneToTwoMetresApart)
{
	const Scene scene = defaultScene();
	const SignSpec *previous = nullptr;
	for (const SignSpec &sign : scene.signs) {
		if (sign.kind != SignKind::kLexicon)
			continue;
		if (previous && previous->wall == sign.wall) {
			const double gap = previous->offset - sign.offset;
			EXPECT_GE(gap, 1.0) << sign.text;
			EXPECT_LE(gap, 2.5) << sign.text;
		}
		previous = &sign;
	}
}

TEST(Scene, WriteThenLoadGivesTheSameScene)
{
	wayword::test::TempDir dir;
	const Scene scene = defaultScene(3);
	ASSERT_TRUE(writeScene(dir / "scene.yaml", scene).isOk());
	Expected<Scene> loaded = loadScene(dir / "scene.yaml");
	ASSERT_TRUE(loaded) << loaded.status().toString();
	ASSERT_EQ(loaded->signs.size(), scene.signs.size());
	for (std::size_t i = 0; i < scene.signs.size(); ++i) {
		EXPECT_EQ(loaded->signs[i].text, scene.signs[i].text);
		EXPECT_EQ(loaded->signs[i].wall, scene.signs[i].wall);
		EXPECT_NEAR(loaded->signs[i].offset, scene.signs[i].offset, 1e-9);
		EXPECT_EQ(loaded->signs[i].font, scene.signs[i].font);
		EXPECT_EQ(loaded->signs[i].style, scene.signs[i].style);
	}
	EXPECT_EQ(loaded->doors.size(), scene.doors.size());
	EXPECT_EQ(loaded->clutter.size(), scene.clutter.size());
	EXPECT_EQ(loaded->walls, scene.walls);
	EXPECT_EQ(loaded->motion.laps, scene.motion.laps);
	EXPECT_EQ(loaded->sensors.rgb.distortion, scene.sensors.rgb.distortion);
	/* JSON works as well: FileStorage picks the format from the extension. */
	ASSERT_TRUE(writeScene(dir / "scene.json", scene).isOk());
	EXPECT_TRUE(loadScene(dir / "scene.json"));
}

struct BadScene {
	const char *name;
	const char *yaml;
	const char *expected;
};

class SceneErrors : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneErrors, NameTheKey)
{
	wayword::test::TempDir dir;
	wayword::test::writeText(dir / "scene.yaml", std::string("%YAML:1.0\n---\n") + GetParam().yaml);
	Expected<Scene> scene = loadScene(dir / "scene.yaml");
	ASSERT_FALSE(scene) << "accepted: " << GetParam().yaml;
	EXPECT_NE(scene.status().message().find(GetParam().expected), std::string::npos) << scene.status().message();
	EXPECT_NE(scene.status().message().find("scene.yaml"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
	Files, SceneErrors,
	::testing::Values(
		BadScene{"UnknownTopKey", "colour: red\n", "unknown key 'colour'"},
		BadScene{"UnknownNestedKey", "layout: { width: 20, wdith: 3 }\n", "unknown key 'layout.wdith'"},
		BadScene{"UnknownSignKey", "signs: [ { text: FOUR, wall: outer_south, offset: 5, colour: red } ]\n",
			 "unknown key 'signs[0].colour'"},
		BadScene{"SignOffItsWall", "signs: [ { text: FOUR, wall: outer_south, offset: 19.95 } ]\n",
			 "'signs[0].offset' 19.95 puts the sign 'FOUR'"},
		BadScene{"SignThroughCeiling", "signs: [ { text: FOUR, wall: outer_south, offset: 5, height: 2.69 } ]\n",
			 "'signs[0].height'"},
		BadScene{"UnknownWall", "signs: [ { text: FOUR, wall: roof, offset: 5 } ]\n", "'signs[0].wall' is 'roof'"},
		BadScene{"OverlappingWalls", "layout: { width: 6, depth: 6, corridor_width: 2.9 }\n",
			 "'layout.corridor_width' 2.9 makes the walls overlap"},
		BadScene{"PathThroughWall", "motion: { lateral_wander: 1.5 }\n",
			 "'motion.lateral_wander' 1.5 m would take the camera path through a wall"},
		BadScene{"OutOfRange", "sensors: { rgb: { fx: -3 } }\n", "'sensors.rgb.fx' is -3"},
		BadScene{"TextForNumber", "motion: { laps: many }\n", "'motion.laps' must be a number"},
		BadScene{"MissingSignText", "signs: [ { wall: outer_south, offset: 5 } ]\n", "'signs[0]' needs text"},
		BadScene{"UnknownFont", "signs: [ { text: FOUR, wall: outer_south, offset: 5, font: Comic } ]\n",
			 "'signs[0].font' 'Comic'"},
		BadScene{"BadFormat", "sensors: { rgb: { format: bmp } }\n", "'sensors.rgb.format' 'bmp'"}),
	[](const auto &test_info) { return std::string(test_info.param.name); });

TEST(Scene, MissingFileIsNotFound)
{
	Expected<Scene> scene = loadScene("/nonexistent/scene.yaml");
	ASSERT_FALSE(scene);
	EXPECT_EQ(scene.status().code(), StatusCode::kNotFound);
}

} /* namespace */
} /* namespace wayword::hal::sim */
