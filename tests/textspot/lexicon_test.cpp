#include <gtest/gtest.h>

#include "temp_dir.h"
#include "wayword/textspot/text_spotter.h"

namespace wayword::textspot {
namespace {

TEST(Lexicon, ReadsWordsAndPhrasesSkippingComments)
{
	test::TempDir dir;
	test::writeText(dir / "lexicon.txt", "# task lexicon\nEXIT\n  LAB 210  \n\nFOUR\n");
	Expected<std::vector<std::string>> words = readLexicon(dir / "lexicon.txt");
	ASSERT_TRUE(words) << words.status().toString();
	EXPECT_EQ(*words, (std::vector<std::string>{"EXIT", "LAB 210", "FOUR"}));
}

TEST(Lexicon, BadFilesNameTheLine)
{
	test::TempDir dir;
	test::writeText(dir / "twice.txt", "EXIT\nLAB\nEXIT\n");
	Expected<std::vector<std::string>> twice = readLexicon(dir / "twice.txt");
	ASSERT_FALSE(twice);
	EXPECT_NE(twice.status().message().find("twice.txt:3: 'EXIT' is listed twice"), std::string::npos) << twice.status().message();
	test::writeText(dir / "empty.txt", "# nothing\n\n");
	Expected<std::vector<std::string>> empty = readLexicon(dir / "empty.txt");
	ASSERT_FALSE(empty);
	EXPECT_NE(empty.status().message().find("holds no word"), std::string::npos);
	test::writeText(dir / "binary.txt", std::string("EXIT\nLA\x01" "B\n"));
	Expected<std::vector<std::string>> binary = readLexicon(dir / "binary.txt");
	ASSERT_FALSE(binary);
	EXPECT_NE(binary.status().message().find("binary.txt:2:"), std::string::npos);
	EXPECT_EQ(readLexicon(dir / "missing.txt").status().code(), StatusCode::kNotFound);
}

} /* namespace */
} /* namespace wayword::textspot */
