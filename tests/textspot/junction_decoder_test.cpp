#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "shared_data.h"
#include "allocation_counter.h"
#include "wayword/textspot/junction_decoder.h"
#include "wayword/textspot/text_spotter.h"

namespace wayword::textspot {
namespace {

/* A file in the test's temporary directory, named by this process: runs side by side (two build trees, CI beside a developer) do not share it. */
std::string tempPath(const char *name)
{
	return ::testing::TempDir() + "/wayword_" + std::to_string(::getpid()) + "_" + name;
}

const std::vector<std::string> kLexicon = {"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO", "OUR", "FATHERS", "THIS", "THE"};

cv::Mat render(const std::string &text, int font, int thickness)
{
	int base = 0;
	const cv::Size size = cv::getTextSize(text, font, 1.5, thickness, &base);
	cv::Mat canvas(size.height + 12, size.width + 12, CV_8UC1, cv::Scalar(215));
	cv::putText(canvas, text, cv::Point(6, size.height + 6), font, 1.5, cv::Scalar(35), thickness, cv::LINE_AA);
	return canvas;
}

/*
 * A decoder whose only models are the lexicon rendered in Hershey's duplex face: the
 * faces rendered at start-up differ by build (FreeType or Hershey), this does not.
 */
void learnHersheyOnly(JunctionDecoder &decoder, const std::vector<std::string> &lexicon)
{
	decoder.clearModels();
	for (const std::string &word : lexicon)
		ASSERT_TRUE(decoder.learn(render(word, cv::FONT_HERSHEY_DUPLEX, 3), decoder.wordIndex(word))) << word;
}

/* Text in Hershey's duplex face with plate either side, as a rectified window frames it. */
cv::Mat onPlate(const cv::Mat &text)
{
	cv::Mat out;
	cv::copyMakeBorder(text, out, 0, 0, 24, 24, cv::BORDER_CONSTANT, cv::Scalar(215));
	return out;
}

TEST(JunctionDecoder, ReadsWordsOfAFaceItLearned)
{
	JunctionDecoder decoder(kLexicon);
	for (std::size_t w = 0; w < kLexicon.size(); ++w)
		ASSERT_TRUE(decoder.learn(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	int correct = 0;
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		/* Another weight of the face, another size. */
		const Decoded d = decoder.decode(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 4));
		correct += d.best == static_cast<int>(w);
		if (d.word >= 0) {
			EXPECT_EQ(d.word, static_cast<int>(w)) << kLexicon[w] << " read as " << kLexicon[static_cast<std::size_t>(d.word)];
		}
		/* The runner-up is another word, and the margin is what the best holds over it. */
		ASSERT_GE(d.second, 0) << kLexicon[w];
		EXPECT_NE(d.second, d.best);
		EXPECT_LE(d.second_score, d.score);
		EXPECT_NEAR(d.margin, d.score - d.second_score, 1e-5f) << kLexicon[w];
	}
	EXPECT_GE(correct, 9);
}

/*
 * A sign seen at an angle is narrower than the word: squeezed to 0.4 of its width, its
 * letters no longer match the frontal models unless the crop is rectified first.
 */
TEST(JunctionDecoder, ReadsForeshortenedWordsByRectifyingThem)
{
	DecoderConfig plain;
	plain.rectify_bins.clear();
	JunctionDecoder rectifying(kLexicon), asIs(kLexicon, plain);
	/* Only the frontal renderings learned here: the faces rendered at start-up differ by build (FreeType or not). */
	rectifying.clearModels();
	asIs.clearModels();
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		ASSERT_TRUE(rectifying.learn(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
		ASSERT_TRUE(asIs.learn(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	}
	/* Read means accepted (score and margin over the thresholds) as the right word. */
	int rectified = 0, plainRead = 0;
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		const cv::Mat frontal = render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 4);
		cv::Mat squeezed;
		cv::resize(frontal, squeezed, cv::Size(std::max(8, frontal.cols * 2 / 5), frontal.rows), 0, 0, cv::INTER_AREA);
		rectified += rectifying.decode(squeezed).word == static_cast<int>(w);
		plainRead += asIs.decode(squeezed).word == static_cast<int>(w);
	}
	std::printf("foreshortened to 0.4: %d of %zu read rectified, %d as they are\n", rectified, kLexicon.size(), plainRead);
	EXPECT_GE(rectified, 7) << "of " << kLexicon.size();
	EXPECT_GT(rectified, plainRead + 2) << "rectification should read clearly more (" << plainRead << " without)";
	/* Beyond rectify_max_stretch a crop is not that word at all. */
	cv::Mat sliver;
	cv::resize(render("FATHERS", cv::FONT_HERSHEY_DUPLEX, 4), sliver, cv::Size(20, 40), 0, 0, cv::INTER_AREA);
	EXPECT_NE(rectifying.decode(sliver).best, 7);
	EXPECT_FALSE(rectifying.learn(sliver, 7));
}

/*
 * The word search in a frontal crop: a word with plate around it is found wherever
 * it sits, and a lexicon word inside a longer one (OUR inside FOUR) is not placed
 * there, since ink goes on beside it.
 */
TEST(JunctionDecoder, SearchesFrontalCropsForWholeWords)
{
	JunctionDecoder decoder(kLexicon);
	decoder.clearModels();
	for (std::size_t w = 0; w < kLexicon.size(); ++w)
		ASSERT_TRUE(decoder.learn(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	int found = 0;
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		const cv::Mat word = render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 4);
		/* Plate on both sides, more on the left: the word is not where a window would put it. */
		cv::Mat crop(word.rows, word.cols + word.rows * 2, CV_8UC1, cv::Scalar(215));
		word.copyTo(crop(cv::Rect(word.rows * 3 / 2, 0, word.cols, word.rows)));
		const Decoded d = decoder.decode(crop, true);
		found += d.best == static_cast<int>(w);
		if (d.best >= 0 && d.second >= 0) {
			EXPECT_NE(d.second, d.best);
			EXPECT_NEAR(d.margin, d.score - d.second_score, 1e-5f) << "searched, " << kLexicon[w];
		}
		if (kLexicon[w] == "FOUR") {
			EXPECT_EQ(d.best, static_cast<int>(w)) << "FOUR read as " << (d.best >= 0 ? kLexicon[static_cast<std::size_t>(d.best)] : "-");
			EXPECT_GT(d.from, 0.2f) << "placed where it is";
		}
	}
	EXPECT_GE(found, 9) << "of " << kLexicon.size();
}

/*
 * A crop that ends where a longer lexicon word's other letters would be (FOUR whose F
 * the window cut off): what it shows may be part of that word, so the word it holds
 * is not placed against that edge. With plate on that side, or with no longer word in
 * the lexicon, it is read; but not where the crop's edge cuts through ink: the text
 * runs on beyond it, into a word the lexicon may not hold.
 */
TEST(JunctionDecoder, DoesNotReadPartOfALongerWordAtTheCropEdge)
{
	const std::vector<std::string> withFour = {"FOUR", "OUR", "SEVEN"}, withoutFour = {"OUR", "SEVEN"};
	/* The edge rules alone: the letter count would refuse a placement that cuts a letter too. */
	DecoderConfig edgeRules;
	edgeRules.count_letters = false;
	JunctionDecoder both(withFour, edgeRules), alone(withoutFour, edgeRules);
	both.clearModels();
	alone.clearModels();
	for (std::size_t w = 0; w < withFour.size(); ++w)
		ASSERT_TRUE(both.learn(render(withFour[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	for (std::size_t w = 0; w < withoutFour.size(); ++w)
		ASSERT_TRUE(alone.learn(render(withoutFour[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	const cv::Mat word = render("OUR", cv::FONT_HERSHEY_DUPLEX, 4);
	/* The letters start at the crop's left edge; plate on the right. */
	int first = 0;
	while (first < word.cols && cv::countNonZero(word.col(first) < 128) == 0)
		++first;
	ASSERT_LT(first, word.cols / 2);
	/* Two columns of plate before the letters (at the decoder's 30 px height, about one). */
	const int plate = 2;
	cv::Mat cut(word.rows, word.cols - first + plate + word.rows, CV_8UC1, cv::Scalar(215));
	word(cv::Rect(first, 0, word.cols - first, word.rows)).copyTo(cut(cv::Rect(plate, 0, word.cols - first, word.rows)));
	const Decoded inAlone = alone.decode(cut, true);
	EXPECT_EQ(inAlone.best, 0) << "no longer word in the lexicon: OUR (score " << inAlone.score << ")";
	const Decoded inBoth = both.decode(cut, true);
	EXPECT_NE(inBoth.best, 1) << "OUR placed against the edge where FOUR's F would be (score " << inBoth.score << ")";
	EXPECT_LT(inBoth.word, 0);
	/* Plate on both sides: nothing cut off, OUR is read. */
	cv::Mat plated(word.rows, word.cols + word.rows, CV_8UC1, cv::Scalar(215));
	word.copyTo(plated(cv::Rect(word.rows / 2, 0, word.cols, word.rows)));
	EXPECT_EQ(both.decode(plated, true).best, 1);
	/* The crop's edge through the O: refused whatever the lexicon holds. */
	const int into = first + std::max(2, word.rows / 10);
	cv::Mat through(word.rows, word.cols - into + word.rows, CV_8UC1, cv::Scalar(215));
	word(cv::Rect(into, 0, word.cols - into, word.rows)).copyTo(through(cv::Rect(0, 0, word.cols - into, word.rows)));
	ASSERT_GT(cv::countNonZero(through.col(0) < 128), 0) << "the premise: ink in the crop's first column";
	EXPECT_LT(alone.decode(through, true).word, 0);
	DecoderConfig junctionsOnly = edgeRules;
	junctionsOnly.search_boundary_ink = 0.0f;
	JunctionDecoder aloneByJunctions(withoutFour, junctionsOnly);
	aloneByJunctions.clearModels();
	for (std::size_t w = 0; w < withoutFour.size(); ++w)
		ASSERT_TRUE(aloneByJunctions.learn(render(withoutFour[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	EXPECT_EQ(aloneByJunctions.decode(through, true).word, 0) << "by junctions alone the cut O still reads as OUR";
}

TEST(JunctionDecoder, RejectsWhatIsNotAWord)
{
	JunctionDecoder decoder(kLexicon);
	EXPECT_EQ(decoder.decode(cv::Mat()).word, -1);
	EXPECT_EQ(decoder.decode(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))).word, -1);
	cv::Mat noise(30, 90, CV_8UC1);
	cv::randu(noise, 0, 255);
	EXPECT_EQ(decoder.decode(noise).word, -1);
	EXPECT_FALSE(decoder.learn(render("FOUR", cv::FONT_HERSHEY_DUPLEX, 3), 99));
}

/*
 * A word not in the lexicon reads as the nearest word that is (YEARN as YEARS); listed
 * among the site's other words, it takes that reading away, while the lexicon word
 * itself still reads.
 */
TEST(JunctionDecoder, RefusesALexiconWordWhereAnotherSignWordReadsBetter)
{
	const std::vector<std::string> lexicon = {"YEARS", "EXIT", "NATION"};
	DecoderConfig withOthers;
	withOthers.other_words = {"YEARN", "EXIT", "STAIRS"}; /* EXIT is in the lexicon: not an other word */
	JunctionDecoder plain(lexicon), guarded(lexicon, withOthers);
	/* The test's face learned for every word (the faces rendered at start-up differ by build: FreeType or not). */
	for (const char *word : {"YEARS", "EXIT", "NATION"}) {
		ASSERT_TRUE(plain.learn(render(word, cv::FONT_HERSHEY_DUPLEX, 3), plain.wordIndex(word)));
		ASSERT_TRUE(guarded.learn(render(word, cv::FONT_HERSHEY_DUPLEX, 3), guarded.wordIndex(word)));
	}
	ASSERT_EQ(guarded.wordIndex("YEARN"), 3);
	EXPECT_EQ(plain.wordIndex("YEARN"), -1);
	for (const char *word : {"YEARN", "STAIRS"})
		ASSERT_TRUE(guarded.learn(render(word, cv::FONT_HERSHEY_DUPLEX, 3), guarded.wordIndex(word)));
	auto padded = [](const cv::Mat &crop) {
		cv::Mat out;
		cv::copyMakeBorder(crop, out, 0, 0, 24, 24, cv::BORDER_CONSTANT, cv::Scalar(215));
		return out;
	};
	const cv::Mat yearn = padded(render("YEARN", cv::FONT_HERSHEY_DUPLEX, 4)), years = padded(render("YEARS", cv::FONT_HERSHEY_DUPLEX, 4));
	const Decoded misread = plain.decode(yearn, true);
	ASSERT_EQ(misread.word, 0) << "the premise: without the other words YEARN reads as YEARS (best " << misread.best << ", score " << misread.score << ")";
	const Decoded refused = guarded.decode(yearn, true);
	EXPECT_EQ(refused.word, -1);
	EXPECT_TRUE(refused.other_word);
	EXPECT_EQ(refused.best, 0);
	const Decoded read = guarded.decode(years, true);
	EXPECT_EQ(read.word, 0) << "best " << read.best << ", score " << read.score;
	EXPECT_FALSE(read.other_word);
	EXPECT_EQ(guarded.decode(render("YEARS", cv::FONT_HERSHEY_DUPLEX, 4)).word, 0); /* the unsearched path too */
	EXPECT_EQ(guarded.lexicon(), lexicon);     /* the other words stay out of the lexicon */
}

TEST(WordList, ParsesCommaSeparatedWordsAndNamesTheBadItem)
{
	std::vector<std::string> words;
	ASSERT_TRUE(parseWordList(" EXIT, NO SMOKING ,STAIRS", words).isOk());
	EXPECT_EQ(words, (std::vector<std::string>{"EXIT", "NO SMOKING", "STAIRS"}));
	ASSERT_TRUE(parseWordList("   ", words).isOk());
	EXPECT_TRUE(words.empty());
	const Status empty = parseWordList("EXIT,,STAIRS", words);
	ASSERT_FALSE(empty.isOk());
	EXPECT_NE(empty.message().find("item 2"), std::string::npos) << empty.message();
	const Status twice = parseWordList("EXIT, STAIRS, EXIT", words);
	ASSERT_FALSE(twice.isOk());
	EXPECT_NE(twice.message().find("'EXIT' (item 3)"), std::string::npos) << twice.message();
	EXPECT_FALSE(parseWordList("EXIT,\tST\x01AIRS", words).isOk());
}

/*
 * The lab's test/ crops are byte-identical copies of train/ crops, so learning train/
 * and reading test/ proves nothing. The last fifth of each class (by file number:
 * later frames) is held out of learning instead.
 */
TEST(JunctionDecoder, ReadsHeldOutLabCropsAfterLearningTheOthers)
{
	const std::string root = test::sharedDataPath("scenetext/hcw_lexicon_word_crops/lab_dataset");
	WAYWORD_SKIP_WITHOUT(root + "/train");
	/* File names start with the class: 0 FOUR, 1 SCORE, 2 AND, 3 SEVEN (all_list.txt). */
	std::vector<std::filesystem::path> files[4];
	for (const auto &entry : std::filesystem::directory_iterator(root + "/train"))
		files[std::stoi(entry.path().filename().string().substr(0, 1))].push_back(entry.path());
	JunctionDecoder decoder(kLexicon);
	std::vector<std::pair<std::filesystem::path, int>> heldOut;
	for (int label = 0; label < 4; ++label) {
		std::sort(files[label].begin(), files[label].end());
		const std::size_t cut = files[label].size() * 4 / 5;
		for (std::size_t i = 0; i < files[label].size(); ++i) {
			if (i < cut)
				ASSERT_TRUE(decoder.learn(cv::imread(files[label][i].string(), cv::IMREAD_GRAYSCALE), label));
			else
				heldOut.emplace_back(files[label][i], label);
		}
	}
	int accepted = 0, correct = 0, best = 0;
	for (const auto &[file, label] : heldOut) {
		const Decoded d = decoder.decode(cv::imread(file.string(), cv::IMREAD_GRAYSCALE));
		best += d.best == label;
		if (d.word >= 0) {
			++accepted;
			correct += d.word == label;
		}
	}
	const double total = static_cast<double>(heldOut.size());
	ASSERT_GT(total, 100);
	EXPECT_GE(best / total, 0.90) << best << " of " << total << " best-scored right";
	EXPECT_GE(correct / total, 0.75) << correct << " of " << total << " accepted and right";
	EXPECT_GE(static_cast<double>(correct) / std::max(accepted, 1), 0.98) << correct << " of " << accepted << " accepted";
}

/*
 * Junction counts miss a neighbouring letter's plain strokes (NEW inside NEWT and ANEW:
 * the T's stem and the A's legs have few junctions beside the placement); their ink
 * does not, and refuses the placement, while each word alone still reads. One search
 * scale: squeezed over the whole longer word (NEW at 1.25 over NEWT) no ink lies beside
 * the placement, and that is what the short-word score holds off, not this rule.
 */
TEST(JunctionDecoder, InkBesideAPlacementRefusesIt)
{
	const std::vector<std::string> lexicon = {"MEN", "NEW", "AGO", "SEVEN", "ARE"};
	DecoderConfig junctionsOnly, withInk;
	ASSERT_GT(withInk.search_boundary_ink, 0.0f) << "on by default";
	junctionsOnly.search_boundary_ink = 0.0f;
	junctionsOnly.search_scales = withInk.search_scales = {1.0f};
	/* The ink rule alone: the letter count would refuse these too. */
	junctionsOnly.count_letters = withInk.count_letters = false;
	JunctionDecoder plain(lexicon, junctionsOnly), guarded(lexicon, withInk);
	learnHersheyOnly(plain, lexicon);
	learnHersheyOnly(guarded, lexicon);
	auto padded = [](const std::string &text) { return onPlate(render(text, cv::FONT_HERSHEY_DUPLEX, 4)); };
	for (const char *longer : {"NEWT", "ANEW"}) {
		const Decoded misread = plain.decode(padded(longer), true);
		ASSERT_EQ(misread.word, 1) << "the premise: by junctions alone " << longer << " reads as NEW (best " << misread.best << ", score " << misread.score << ")";
		EXPECT_EQ(guarded.decode(padded(longer), true).word, -1) << longer;
	}
	/* Each word alone reads as it did by junctions alone (SEVEN, at one scale, either way not). */
	int reads = 0;
	for (const std::string &word : lexicon) {
		const Decoded read = guarded.decode(padded(word), true), before = plain.decode(padded(word), true);
		EXPECT_EQ(read.word, before.word) << word << ": best " << read.best << ", score " << read.score;
		reads += read.word == guarded.wordIndex(word) ? 1 : 0;
	}
	EXPECT_GE(reads, 4);
}

/*
 * A sign's plate beside a wall at the letters' level: light letters on a dark plate
 * with a light wall as wide as the plate, or dark letters on a light plate beside a
 * dark door, `gap` pixels of plate between the wall and the first letter. Being half
 * the crop, the wall makes the letters' level the majority, so the plate became the
 * "ink" and nothing read (the light wall left of a dark FATHERS plate).
 */
cv::Mat besideWall(const std::string &text, bool lightText, int gap = 24)
{
	cv::Mat plate;
	cv::copyMakeBorder(render(text, cv::FONT_HERSHEY_DUPLEX, 4), plate, 0, 0, gap, 24, cv::BORDER_CONSTANT, cv::Scalar(215));
	if (lightText)
		plate = 250 - plate; /* 35 on 215 -> 215 on 35 */
	cv::Mat out;
	cv::copyMakeBorder(plate, out, 0, 0, plate.cols, 0, cv::BORDER_CONSTANT, cv::Scalar(lightText ? 205 : 45));
	return out;
}

/* The columns outside the wall's solid run decide the polarity, the wall far from the letters or near them. */
TEST(JunctionDecoder, ReadsAPlateBesideAWallAtTheLettersLevel)
{
	DecoderConfig asItWas;
	asItWas.column_polarity = false;
	ASSERT_TRUE(DecoderConfig{}.column_polarity) << "on by default";
	JunctionDecoder plain(kLexicon, asItWas), byColumns(kLexicon);
	learnHersheyOnly(plain, kLexicon);
	learnHersheyOnly(byColumns, kLexicon);
	for (const int gap : {24, 2}) {
		int before = 0, after = 0, beside = 0;
		for (const bool lightText : {true, false})
			for (const std::string &word : kLexicon) {
				const int index = byColumns.wordIndex(word);
				before += plain.decode(besideWall(word, lightText, gap), true).word == index ? 1 : 0;
				const Decoded read = byColumns.decode(besideWall(word, lightText, gap), true);
				after += read.word == index ? 1 : 0;
				EXPECT_TRUE(read.word == index || read.word == -1) << word << " read as " << read.word;
				/* Nothing read on the wall: the word is placed on the plate, the right half of the crop. */
				beside += read.word == index && read.from >= 0.45f ? 1 : 0;
			}
		EXPECT_LE(before, 4) << "the premise: beside a wall " << gap << " px away the words did not read";
		EXPECT_GE(after, 16) << "of 20, the wall " << gap << " px away";
		EXPECT_EQ(beside, after);
	}
	/* The plate alone reads as it did. */
	for (const std::string &word : kLexicon)
		EXPECT_EQ(byColumns.decode(onPlate(render(word, cv::FONT_HERSHEY_DUPLEX, 4)), true).word,
			  plain.decode(onPlate(render(word, cv::FONT_HERSHEY_DUPLEX, 4)), true).word) << word;
}

/*
 * A searched crop is scored against every model of only the few words whose mean
 * model fits best (DecoderConfig::shortlist_words): on words in several faces and
 * widths the four-word shortlist reads what scoring every word reads, with the same
 * score. Its margin over the second word is the same but where the second-best word
 * was left out, and never smaller (the second is the best of fewer words). A
 * shortlist of one has no second word to hold a margin against.
 */
TEST(JunctionDecoder, AShortlistOfWordsReadsAsScoringEveryWordDoes)
{
	ASSERT_EQ(DecoderConfig{}.shortlist_words, 4) << "on by default";
	DecoderConfig everyConfig, oneConfig;
	everyConfig.shortlist_words = 0;
	oneConfig.shortlist_words = 1;
	JunctionDecoder every(kLexicon, everyConfig), shortlist(kLexicon), one(kLexicon, oneConfig);
	for (JunctionDecoder *decoder : {&every, &shortlist, &one}) {
		decoder->clearModels();
		for (const std::string &word : kLexicon)
			for (const int font : {cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_TRIPLEX})
				ASSERT_TRUE(decoder->learn(render(word, font, 3), decoder->wordIndex(word))) << word;
	}
	int crops = 0, read = 0, sameReading = 0, sameMargin = 0, smallerMargin = 0, oneWithoutMargin = 0;
	for (const std::string &word : kLexicon)
		for (const int font : {cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_PLAIN})
			for (const double stretch : {0.8, 1.0, 1.2}) {
				cv::Mat text = render(word, font, 2), stretched;
				cv::resize(text, stretched, cv::Size(static_cast<int>(text.cols * stretch), text.rows), 0, 0, cv::INTER_AREA);
				const cv::Mat crop = onPlate(stretched);
				const Decoded a = every.decode(crop, true), b = shortlist.decode(crop, true), c = one.decode(crop, true);
				++crops;
				read += a.word == every.wordIndex(word);
				sameReading += a.best == b.best && a.word == b.word && a.score == b.score;
				sameMargin += a.margin == b.margin;
				smallerMargin += b.margin < a.margin;
				oneWithoutMargin += c.best >= 0 && c.margin == c.score;
			}
	EXPECT_EQ(sameReading, crops) << "of " << crops << " crops";
	EXPECT_GE(sameMargin, crops * 19 / 20) << "of " << crops << " crops";
	EXPECT_EQ(smallerMargin, 0);
	EXPECT_GT(read, crops / 2) << "the crops are words the decoder reads";
	EXPECT_GT(oneWithoutMargin, crops / 2) << "a shortlist of one scores no second word";
}

/*
 * A long word between two search scales, on a plate that ends close beside it (a wall
 * left of it, the crop's edge right of it): the nearer-scale placement cuts a letter,
 * which the boundary test refuses, and the wider one takes in the wall. Long words
 * are therefore also slid between the scales (DecoderConfig::fine_search_letters).
 */
TEST(JunctionDecoder, SlidesLongWordsBetweenTheSearchScales)
{
	const std::vector<std::string> lexicon = {"PROPOSITION", "CONTINENT", "DEDICATED", "CONCEIVED", "LIBERTY", "FATHERS", "BROUGHT", "CREATED", "NATION", "FOUR"};
	ASSERT_EQ(DecoderConfig{}.fine_search_letters, 7) << "on by default";
	ASSERT_EQ(DecoderConfig{}.fine_search_steps, 2);
	DecoderConfig coarseConfig, oneStepConfig;
	coarseConfig.fine_search_letters = 0;
	oneStepConfig.fine_search_steps = 1;
	JunctionDecoder coarse(lexicon, coarseConfig), oneStep(lexicon, oneStepConfig), fine(lexicon);
	learnHersheyOnly(coarse, lexicon);
	learnHersheyOnly(oneStep, lexicon);
	learnHersheyOnly(fine, lexicon);
	int coarseRead = 0, oneStepRead = 0, fineRead = 0, shortSame = 0, shortWords = 0;
	for (const std::string &word : lexicon)
		for (const double stretch : {0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4}) {
			cv::Mat text = render(word, cv::FONT_HERSHEY_DUPLEX, 4), stretched;
			cv::resize(text(cv::Rect(4, 0, text.cols - 8, text.rows)), stretched, cv::Size(static_cast<int>(text.cols * stretch), text.rows), 0, 0, cv::INTER_AREA);
			/* Light letters on a dark plate, 3 px of plate each side, a light wall left of it. */
			cv::Mat plate, crop;
			cv::copyMakeBorder(250 - stretched, plate, 0, 0, 3, 3, cv::BORDER_CONSTANT, cv::Scalar(35));
			cv::copyMakeBorder(plate, crop, 0, 0, plate.cols / 3, 0, cv::BORDER_CONSTANT, cv::Scalar(205));
			const int index = fine.wordIndex(word);
			const Decoded c = coarse.decode(crop, true), o = oneStep.decode(crop, true), f = fine.decode(crop, true);
			EXPECT_TRUE(f.word == index || f.word == -1) << word << " x" << stretch << " read as " << f.word;
			EXPECT_TRUE(o.word == index || o.word == -1) << word << " x" << stretch << " read as " << o.word;
			if (word.size() >= 7) {
				coarseRead += c.word == index ? 1 : 0;
				oneStepRead += o.word == index ? 1 : 0;
				fineRead += f.word == index ? 1 : 0;
			} else {
				/* Shorter words are read as before (a long word's extra placements may score higher on them, under acceptance). */
				++shortWords;
				shortSame += c.word == f.word ? 1 : 0;
			}
		}
	EXPECT_GT(oneStepRead, coarseRead + 3) << "of 56 long-word crops; coarse scales read " << coarseRead;
	EXPECT_GE(fineRead, oneStepRead) << "of 56 long-word crops; two scales between each two read " << fineRead << ", one " << oneStepRead;
	EXPECT_EQ(shortSame, shortWords);
	std::printf("long-word crops read: %d coarse, %d with one scale between, %d with two (of 56)\n", coarseRead, oneStepRead, fineRead);
}

/*
 * The search places a word at three widths 1.25x apart, in steps of a sixteenth of the
 * word: a word whose width falls between two of them is placed with its letter cells
 * astride its letters, and its score falls below acceptance. Scored again with the
 * placement's ends on the word's ink, it reads.
 */
TEST(JunctionDecoder, ScoresASearchedWordWithItsEndsOnItsInk)
{
	DecoderConfig placedOnly, onInkConfig;
	placedOnly.score_on_ink = false;
	ASSERT_TRUE(onInkConfig.score_on_ink) << "on by default";
	/* The three widths alone: the finer ones for long words (SlidesLongWordsBetweenTheSearchScales) place many of these well anyway. */
	placedOnly.fine_search_letters = onInkConfig.fine_search_letters = 0;
	JunctionDecoder plain(kLexicon, placedOnly), onInk(kLexicon, onInkConfig);
	learnHersheyOnly(plain, kLexicon);
	learnHersheyOnly(onInk, kLexicon);
	/* A serif face the duplex models do not hold, three weights, narrower and wider than it is. */
	int before = 0, after = 0, wrongBefore = 0, wrongAfter = 0;
	for (const int thickness : {2, 3, 4})
		for (const double stretch : {0.8, 0.9, 1.0, 1.12, 1.25, 1.4})
			for (const std::string &word : kLexicon) {
				cv::Mat text;
				cv::resize(render(word, cv::FONT_HERSHEY_COMPLEX, thickness), text, cv::Size(), stretch, 1.0, cv::INTER_AREA);
				const cv::Mat crop = onPlate(text);
				const int index = onInk.wordIndex(word);
				const Decoded placed = plain.decode(crop, true), read = onInk.decode(crop, true);
				before += placed.word == index ? 1 : 0;
				after += read.word == index ? 1 : 0;
				wrongBefore += placed.word >= 0 && placed.word != index ? 1 : 0;
				wrongAfter += read.word >= 0 && read.word != index ? 1 : 0;
			}
	/* Measured: 101 -> 109 right of 180, 0 -> 1 wrong. */
	EXPECT_GE(after, before + 5) << "of 180";
	EXPECT_LE(wrongAfter, wrongBefore + 1);
}

/*
 * A longer word squeezed into a shorter one's widest placement (ARE over all of CARE,
 * YEARS over the six letters of STAIRS) has no ink beside it for the boundary tests to
 * see; its placement holds more letters than the word, and the letter count refuses it.
 */
TEST(JunctionDecoder, RefusesAPlacementHoldingMoreLettersThanItsWord)
{
	const std::vector<std::string> lexicon = {"ARE", "AGO", "YEARS", "MEN", "NEW"};
	DecoderConfig uncounted, counted;
	ASSERT_TRUE(counted.count_letters) << "on by default";
	uncounted.count_letters = false;
	JunctionDecoder plain(lexicon, uncounted), guarded(lexicon, counted);
	learnHersheyOnly(plain, lexicon);
	learnHersheyOnly(guarded, lexicon);
	auto padded = [](const std::string &text) { return onPlate(render(text, cv::FONT_HERSHEY_DUPLEX, 3)); };
	/* Without the count, all but ANEW read as the shorter word (Hershey's duplex face; LAGO as AGO beside the L's thin stem). */
	int squeezed = 0;
	for (const char *longer : {"CARE", "BARE", "LAGO", "SAGO", "STAIRS", "YEARNS", "OMEN", "ANEW"}) {
		const Decoded misread = plain.decode(padded(longer), true);
		if (misread.word < 0)
			continue;
		++squeezed;
		const Decoded read = guarded.decode(padded(longer), true);
		EXPECT_EQ(read.word, -1) << longer << " read as " << lexicon[static_cast<std::size_t>(misread.word)];
		EXPECT_TRUE(read.too_many_letters) << longer;
	}
	ASSERT_GE(squeezed, 4) << "the premise: without the count, longer words read as shorter ones";
	/* Each word alone reads as it did without the count. */
	for (const std::string &word : lexicon) {
		const Decoded read = guarded.decode(padded(word), true), before = plain.decode(padded(word), true);
		EXPECT_EQ(read.word, before.word) << word;
		EXPECT_FALSE(read.too_many_letters) << word;
	}
}

/*
 * Blurred bold serifs join a letter to its neighbour at Otsu's level (the A and I of
 * STAIRS on a dark plate): the letters are counted again on the strokes' cores, where
 * such a join parts.
 */
TEST(JunctionDecoder, CountsLettersOnTheStrokesCoresWhereSerifsTouch)
{
	const std::vector<std::string> lexicon = {"YEARS", "MEN", "NEW"};
	DecoderConfig otsuOnly, cores;
	ASSERT_GT(cores.letter_core, 0.0f) << "on by default";
	otsuOnly.letter_core = 0.0f;
	JunctionDecoder plain(lexicon, otsuOnly), guarded(lexicon, cores);
	learnHersheyOnly(plain, lexicon);
	learnHersheyOnly(guarded, lexicon);
	/*
	 * A word with a faint join along the baseline under every letter: grey between ink
	 * (35) and plate (215), ink at Otsu's level after the decoder's resampling (from 120
	 * to 130 here), not at the cores'.
	 */
	auto joinedAlongTheBaseline = [](const std::string &text) {
		cv::Mat word = render(text, cv::FONT_HERSHEY_DUPLEX, 3);
		cv::line(word, cv::Point(8, word.rows - 7), cv::Point(word.cols - 8, word.rows - 7), cv::Scalar(125), 2);
		return onPlate(word);
	};
	const cv::Mat stairs = joinedAlongTheBaseline("STAIRS");
	const Decoded joined = plain.decode(stairs, true), parted = guarded.decode(stairs, true);
	ASSERT_EQ(joined.word, 0) << "the premise: joined, STAIRS reads as YEARS on Otsu's ink";
	EXPECT_EQ(parted.word, -1);
	EXPECT_TRUE(parted.too_many_letters);
	/* YEARS alone, joined the same way, still reads. */
	EXPECT_EQ(guarded.decode(joinedAlongTheBaseline("YEARS"), true).word, 0);
}

/* A searched decode that accepts a word (letter count, other words and snapping included) allocates nothing once warm. */
TEST(JunctionDecoder, SearchedDecodeAllocatesNothing)
{
	DecoderConfig config;
	config.other_words = {"EXIT", "STAIRS"};
	JunctionDecoder decoder({"SEVEN", "YEARS", "AGO"}, config);
	std::vector<cv::Mat> crops;
	for (const char *text : {"SEVEN", "YEARS", "STAIRS", "AGO"})
		crops.push_back(onPlate(render(text, cv::FONT_HERSHEY_DUPLEX, 3)));
	crops.push_back(besideWall("SEVEN", true)); /* the polarity by solid columns too */
	/* And the counter-examples' check, which runs on every word about to be accepted. */
	ASSERT_TRUE(decoder.learnCounterExample(onPlate(render("SEVEN", cv::FONT_HERSHEY_DUPLEX, 5)), 0));
	for (const cv::Mat &crop : crops)
		(void)decoder.decode(crop, true);
	int accepted = 0;
	wayword::test::AllocationScope scope;
	for (int round = 0; round < 2; ++round)
		for (const cv::Mat &crop : crops)
			accepted += decoder.decode(crop, true).word >= 0 ? 1 : 0;
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GE(accepted, 4) << "the count ran on accepted words";
}

/*
 * A lexicon word needs accept_margin over the site's other words as over the other
 * lexicon words: an other word that reads nearly as well refuses it.
 */
TEST(JunctionDecoder, AnOtherWordWithinTheMarginRefusesTheWord)
{
	const cv::Mat learnYears = render("YEARS", cv::FONT_HERSHEY_DUPLEX, 3), learnYearn = render("YEARN", cv::FONT_HERSHEY_DUPLEX, 3);
	const cv::Mat years = onPlate(render("YEARS", cv::FONT_HERSHEY_DUPLEX, 4));
	/* Each word's own score on the crop, read alone. */
	JunctionDecoder yearsAlone({"YEARS"}), yearnAlone({"YEARN"});
	ASSERT_TRUE(yearsAlone.learn(learnYears, 0));
	ASSERT_TRUE(yearnAlone.learn(learnYearn, 0));
	const float own = yearsAlone.decode(years, true).score, other = yearnAlone.decode(years, true).score;
	ASSERT_GT(own, other) << "the premise: YEARS reads better as itself";
	ASSERT_LT(own - other, 0.2f) << "the premise: YEARN reads nearly as well";
	auto decodeWithMargin = [&](float margin) {
		DecoderConfig config;
		config.accept_margin = margin;
		config.other_words = {"YEARN"};
		JunctionDecoder decoder({"YEARS"}, config);
		EXPECT_TRUE(decoder.learn(learnYears, 0));
		EXPECT_TRUE(decoder.learn(learnYearn, decoder.wordIndex("YEARN")));
		return decoder.decode(years, true);
	};
	const Decoded within = decodeWithMargin(own - other + 0.01f);
	EXPECT_EQ(within.word, -1);
	EXPECT_TRUE(within.other_word);
	const Decoded beyond = decodeWithMargin(std::max(0.0f, own - other - 0.01f));
	EXPECT_EQ(beyond.word, 0) << "score " << beyond.score;
	EXPECT_FALSE(beyond.other_word);
}

TEST(JunctionDecoder, ATrainerSeesWhereASearchedWordIsPlacedAndMayRefuseIt)
{
	JunctionDecoder decoder(kLexicon);
	const cv::Mat crop = onPlate(render("SCORE", cv::FONT_HERSHEY_DUPLEX, 3));
	const int score = 1, before = decoder.modelCount(score);
	float seenFrom = -1.0f, seenTo = -1.0f;
	const Status refused = decoder.learn(crop, score, true, [&](float from, float to) {
		seenFrom = from, seenTo = to;
		return false;
	});
	EXPECT_EQ(refused.code(), StatusCode::kFailedPrecondition) << refused.toString();
	EXPECT_EQ(decoder.modelCount(score), before) << "a refused place adds no model";
	/* The plate pads the word by 24 columns a side: the place is the word, inside the crop. */
	EXPECT_GT(seenFrom, 0.02f);
	EXPECT_LT(seenTo, 0.98f);
	EXPECT_GT(seenTo - seenFrom, 0.6f);
	ASSERT_TRUE(decoder.learn(crop, score, true, [](float, float) { return true; }));
	EXPECT_EQ(decoder.modelCount(score), before + 1);
}

TEST(JunctionDecoder, ACounterExampleRefusesWhatItIsNearestTo)
{
	/* YEARN is no lexicon word: a decoder of YEARS alone reads its sign as YEARS. */
	DecoderConfig config;
	config.accept_score = 0.5f;
	JunctionDecoder decoder({"YEARS", "AGO"}, config);
	learnHersheyOnly(decoder, {"YEARS", "AGO"});
	const cv::Mat yearn = onPlate(render("YEARN", cv::FONT_HERSHEY_DUPLEX, 3)), years = onPlate(render("YEARS", cv::FONT_HERSHEY_DUPLEX, 3));
	ASSERT_EQ(decoder.decode(yearn, true).word, 0) << "the premise: YEARN reads as YEARS";
	ASSERT_EQ(decoder.decode(years, true).word, 0);
	/* Learned from another rendering of the false reading (its thickness differs). */
	ASSERT_TRUE(decoder.learnCounterExample(onPlate(render("YEARN", cv::FONT_HERSHEY_DUPLEX, 4)), 0));
	EXPECT_EQ(decoder.counterExampleCount(0), 1);
	const Decoded refused = decoder.decode(yearn, true);
	EXPECT_EQ(refused.word, -1);
	EXPECT_TRUE(refused.counter_example);
	EXPECT_EQ(decoder.refusedByCounterExample(), 1u);
	/* The true word is still nearer its models than the counter-example. */
	EXPECT_EQ(decoder.decode(years, true).word, 0);
	/* Switched off, the counter-example is kept but unused. */
	config.counter_examples = false;
	JunctionDecoder off({"YEARS", "AGO"}, config);
	learnHersheyOnly(off, {"YEARS", "AGO"});
	ASSERT_TRUE(off.learnCounterExample(onPlate(render("YEARN", cv::FONT_HERSHEY_DUPLEX, 4)), 0));
	EXPECT_EQ(off.decode(yearn, true).word, 0);
	/* Counter-examples round-trip through the models file ('!WORD'), and only of lexicon words. */
	const std::string path = tempPath("counter.txt");
	ASSERT_TRUE(decoder.saveModels(path, true));
	JunctionDecoder loaded({"YEARS", "AGO"}, config);
	ASSERT_TRUE(loaded.loadModels(path));
	EXPECT_EQ(loaded.counterExampleCount(0), 1);
	EXPECT_EQ(loaded.counterExampleCount(1), 0);
	EXPECT_FALSE(decoder.learnCounterExample(yearn, 2).isOk()) << "not a lexicon word";
	/* A file's counter-example of one of the site's other words is refused, naming the line. */
	DecoderConfig withOthers;
	withOthers.other_words = {"EXIT"};
	JunctionDecoder others({"YEARS"}, withOthers);
	{
		std::ofstream bad(path);
		bad << "# wayword junction decoder models v2: WORD n v1 .. vn\n!EXIT " << 4 * 54;
		for (int v = 0; v < 4 * 54; ++v)
			bad << " 0.1";
		bad << "\n";
	}
	const Status refusedFile = others.loadModels(path);
	EXPECT_EQ(refusedFile.code(), StatusCode::kParseError);
	EXPECT_NE(refusedFile.message().find(":2: a counter-example of 'EXIT', which is not a lexicon word"), std::string::npos) << refusedFile.toString();
	std::remove(path.c_str());
}

TEST(JunctionDecoder, SavesTheLearnedModelsAloneWhenAsked)
{
	JunctionDecoder decoder(kLexicon);
	const int rendered = decoder.modelCount(0);
	ASSERT_TRUE(decoder.learn(render("FOUR", cv::FONT_HERSHEY_DUPLEX, 3), 0));
	const std::string path = tempPath("learned_only.txt");
	ASSERT_TRUE(decoder.saveModels(path, true));
	JunctionDecoder loaded(kLexicon);
	ASSERT_TRUE(loaded.loadModels(path));
	/* Its own rendered models, and the one learned: the rendered ones are not doubled. */
	EXPECT_EQ(loaded.modelCount(0), rendered + 1);
	EXPECT_EQ(loaded.modelCount(1), decoder.modelCount(1));
	ASSERT_TRUE(decoder.saveModels(path));
	JunctionDecoder all(kLexicon);
	ASSERT_TRUE(all.loadModels(path));
	EXPECT_EQ(all.modelCount(0), 2 * rendered + 1);
	std::remove(path.c_str());
}

TEST(JunctionDecoder, CondensingKeepsTheRenderedModelsAndTheLearnedThatStandInForTheRest)
{
	JunctionDecoder decoder(kLexicon);
	const int rendered = decoder.modelCount(0);
	/* FOUR learned in two faces, four sizes each; SCORE once. */
	for (const int font : {cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_TRIPLEX})
		for (const int thickness : {2, 3, 4, 5})
			ASSERT_TRUE(decoder.learn(render("FOUR", font, thickness), 0));
	ASSERT_TRUE(decoder.learn(render("SCORE", cv::FONT_HERSHEY_DUPLEX, 3), 1));
	EXPECT_EQ(decoder.condenseModels(2), 6u);
	EXPECT_EQ(decoder.modelCount(0), rendered + 2);
	EXPECT_EQ(decoder.modelCount(1), decoder.modelCount(2) + 1);
	/* The rendered ones are kept as they were: saved without them, two models of FOUR are left. */
	const std::string path = tempPath("condensed.txt");
	ASSERT_TRUE(decoder.saveModels(path, true));
	std::ifstream in(path);
	int four = 0, lines = 0;
	for (std::string line; std::getline(in, line);)
		if (!line.empty() && line[0] != '#')
			++lines, four += line.rfind("FOUR ", 0) == 0;
	EXPECT_EQ(four, 2);
	EXPECT_EQ(lines, 3);
	/* A face either of the two kept stand in for still reads. */
	for (const int font : {cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_TRIPLEX})
		EXPECT_EQ(decoder.decode(render("FOUR", font, 3)).best, 0) << font;
	std::remove(path.c_str());
}

TEST(JunctionDecoder, HoldsABoundedNumberOfModelsAWordWhileAFileLoads)
{
	/* Four times the cap, no more than 2048 past it, and only the cap from 2048 on: condensing's n x n table stays small. */
	EXPECT_EQ(JunctionDecoder::heldAtLoad(3), 12u);
	EXPECT_EQ(JunctionDecoder::heldAtLoad(256), 1024u);
	EXPECT_EQ(JunctionDecoder::heldAtLoad(1000), 3048u);
	EXPECT_EQ(JunctionDecoder::heldAtLoad(2048), 2048u);
	EXPECT_EQ(JunctionDecoder::heldAtLoad(65536), 65536u);
	EXPECT_EQ(JunctionDecoder::heldAtLoad(0), 0u);
}

TEST(JunctionDecoder, CountsTheModelsAFileHoldsPastTheCap)
{
	JunctionDecoder decoder(kLexicon);
	const int rendered = decoder.modelCount(0);
	const std::string path = tempPath("capped.txt");
	ASSERT_TRUE(decoder.saveModels(path));
	DecoderConfig config;
	config.max_models_per_word = 3;
	ASSERT_LT(config.max_models_per_word, rendered);
	JunctionDecoder capped(kLexicon, config);
	capped.clearModels();
	ASSERT_TRUE(capped.loadModels(path));
	/* Each word keeps three; every model past them is counted, none lost unsaid. */
	std::uint64_t expected = 0;
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		EXPECT_EQ(capped.modelCount(static_cast<int>(w)), std::min(3, decoder.modelCount(static_cast<int>(w))));
		expected += static_cast<std::uint64_t>(std::max(0, decoder.modelCount(static_cast<int>(w)) - 3));
	}
	EXPECT_GT(expected, 0u);
	EXPECT_EQ(capped.modelsDroppedAtLoad(), expected);
	JunctionDecoder roomy(kLexicon);
	roomy.clearModels();
	ASSERT_TRUE(roomy.loadModels(path));
	EXPECT_EQ(roomy.modelsDroppedAtLoad(), 0u);
	std::remove(path.c_str());
}

} /* namespace */
} /* namespace wayword::textspot */

TEST(JunctionDecoder, ModelsRoundTripAndBadFilesNameTheLine)
{
	const std::vector<std::string> lexicon = {"FOUR", "SCORE"};
	wayword::textspot::JunctionDecoder decoder(lexicon);
	const int rendered = decoder.modelCount(0);
	ASSERT_GT(rendered, 0);
	const std::string path = wayword::textspot::tempPath("models.txt");
	ASSERT_TRUE(decoder.saveModels(path));
	wayword::textspot::JunctionDecoder loaded(lexicon);
	loaded.clearModels();
	EXPECT_EQ(loaded.modelCount(0), 0);
	ASSERT_TRUE(loaded.loadModels(path));
	EXPECT_EQ(loaded.modelCount(0), rendered);
	EXPECT_EQ(loaded.modelCount(1), decoder.modelCount(1));
	/* The same models read the same. */
	cv::Mat sign(60, 260, CV_8UC1, cv::Scalar(220));
	cv::putText(sign, "SCORE", cv::Point(8, 48), cv::FONT_HERSHEY_DUPLEX, 1.6, cv::Scalar(20), 3, cv::LINE_AA);
	const wayword::textspot::Decoded a = decoder.decode(sign), b = loaded.decode(sign);
	EXPECT_EQ(a.best, b.best);
	EXPECT_NEAR(a.score, b.score, 1e-3);

	struct Case {
		const char *text, *expected;
	} cases[] = {
		{"SEVEN 270 0\n", "not in the lexicon"},
		{"FOUR 10 1 2 3 4 5 6 7 8 9 10\n", "values do not fit"},
		{"FOUR 216 1 2 3\n", "finite numbers"},
		{"FOUR\n", "expected 'WORD n"},
		{"# wayword junction decoder models v1: WORD n v1 .. vn\n", "another decoder version"},
	};
	for (const Case &c : cases) {
		const std::string bad = wayword::textspot::tempPath("bad_models.txt");
		std::ofstream(bad) << "# header\n" << c.text;
		const wayword::Status status = loaded.loadModels(bad);
		ASSERT_FALSE(status) << c.text;
		EXPECT_NE(status.message().find(c.expected), std::string::npos) << status.toString();
		EXPECT_NE(status.message().find("bad_models.txt:2"), std::string::npos) << status.toString();
		std::remove(bad.c_str());
	}
	EXPECT_EQ(loaded.loadModels("/nonexistent/models.txt").code(), wayword::StatusCode::kNotFound);
	std::remove(path.c_str());
}

namespace wayword::textspot {
namespace {

/* A decoder for which every searched reading of a known word is a near miss: accepted only at a score no crop reaches. */
DecoderConfig nearMissesOnly()
{
	DecoderConfig config;
	config.accept_score = 0.9999f;
	config.short_word_score = 0.9999f;
	config.near_miss_score = 0.05f;
	config.near_miss_short_score = 0.05f;
	config.count_letters = false;
	return config;
}

/*
 * A near miss is accepted where its word's verifier passes the placement, and only
 * there: not where it fails it, nor with the verifier off, nor for a word shorter than
 * verifier_min_letters, nor for a word without a verifier; none of it allocates.
 */
TEST(JunctionDecoder, AVerifierAcceptsTheNearMissesItPasses)
{
	const std::vector<std::string> lexicon = {"SEVEN", "YEARS", "AGO"};
	const cv::Mat seven = onPlate(render("SEVEN", cv::FONT_HERSHEY_DUPLEX, 3));
	const std::vector<float> none(PlacementVerifier::kFeatures, 0.0f);
	const auto decodeWith = [&](DecoderConfig config, float bias) {
		JunctionDecoder decoder(lexicon, config);
		learnHersheyOnly(decoder, lexicon);
		if (bias != 0.0f) {
			EXPECT_TRUE(decoder.verifier().setModel(0, bias, none));
		}
		Decoded d = decoder.decode(seven, true);
		EXPECT_EQ(decoder.acceptedByVerifier(), d.verified ? 1u : 0u);
		return d;
	};
	const Decoded without = decodeWith(nearMissesOnly(), 0.0f);
	ASSERT_EQ(without.best, 0);
	ASSERT_TRUE(without.near_miss) << "score " << without.score;
	EXPECT_EQ(without.word, -1);

	const Decoded passed = decodeWith(nearMissesOnly(), 10.0f);
	EXPECT_EQ(passed.word, 0);
	EXPECT_TRUE(passed.verified);
	EXPECT_FALSE(passed.near_miss);
	EXPECT_EQ(passed.score, without.score) << "the decoder's own score is kept";

	const Decoded failed = decodeWith(nearMissesOnly(), -10.0f);
	EXPECT_EQ(failed.word, -1);
	EXPECT_TRUE(failed.near_miss);
	EXPECT_FALSE(failed.verified);

	DecoderConfig off = nearMissesOnly();
	off.verify_near_misses = false;
	EXPECT_TRUE(decodeWith(off, 10.0f).near_miss);
	DecoderConfig longer = nearMissesOnly();
	longer.verifier_min_letters = 6;
	EXPECT_TRUE(decodeWith(longer, 10.0f).near_miss) << "SEVEN has five letters";
	DecoderConfig noNearMisses = nearMissesOnly();
	noNearMisses.near_miss_score = 0.0f;
	EXPECT_EQ(decodeWith(noNearMisses, 10.0f).word, -1) << "only near misses are verified";

	JunctionDecoder decoder(lexicon, nearMissesOnly());
	learnHersheyOnly(decoder, lexicon);
	ASSERT_TRUE(decoder.verifier().setModel(0, 10.0f, none));
	(void)decoder.decode(seven, true);
	wayword::test::AllocationScope scope;
	int verified = 0;
	for (int round = 0; round < 3; ++round)
		verified += decoder.decode(seven, true).verified ? 1 : 0;
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_EQ(verified, 3);
}

/* Which words get a verifier: three letters or more by default (AND, OUR, THE are most of what the walks leave unread), not the lexicon's one-letter words. */
TEST(JunctionDecoder, WordsOfThreeLettersOrMoreAreVerifiable)
{
	const std::vector<std::string> lexicon = {"A", "ON", "AND", "FOUR"};
	const JunctionDecoder decoder(lexicon, DecoderConfig{});
	EXPECT_FALSE(decoder.verifiable(0));
	EXPECT_FALSE(decoder.verifiable(1));
	EXPECT_TRUE(decoder.verifiable(2));
	EXPECT_TRUE(decoder.verifiable(3));
	EXPECT_FALSE(decoder.verifiable(-1)) << "no word";
	DecoderConfig fourOrMore;
	fourOrMore.verifier_min_letters = 4;
	const JunctionDecoder longer(lexicon, fourOrMore);
	EXPECT_FALSE(longer.verifiable(2));
	EXPECT_TRUE(longer.verifiable(3));
}

TEST(JunctionDecoder, VerifiersRoundTripThroughTheModelsFileAndBadOnesNameTheLine)
{
	DecoderConfig config;
	config.other_words = {"EXIT"};
	const std::vector<std::string> lexicon = {"FOUR", "SCORE"};
	JunctionDecoder decoder(lexicon, config);
	std::vector<float> weights(PlacementVerifier::kFeatures);
	for (std::size_t i = 0; i < weights.size(); ++i)
		weights[i] = 0.001f * static_cast<float>(i) - 0.7f;
	ASSERT_TRUE(decoder.verifier().setModel(1, -1.25f, weights));
	std::vector<float> reader(weights.rbegin(), weights.rend());
	ASSERT_TRUE(decoder.signReaders().setModel(0, 0.5f, reader));
	const std::string path = tempPath("verifier_models.txt");
	ASSERT_TRUE(decoder.saveModels(path, true));
	JunctionDecoder loaded(lexicon, config);
	ASSERT_TRUE(loaded.loadModels(path));
	EXPECT_FALSE(loaded.verifier().hasModel(0));
	ASSERT_TRUE(loaded.verifier().hasModel(1));
	EXPECT_EQ(loaded.verifier().bias(1), -1.25f);
	EXPECT_TRUE(std::equal(weights.begin(), weights.end(), loaded.verifier().weights(1).begin())) << "written in full precision";
	/* The sign reader ('@WORD') beside it, and only where it was set. */
	EXPECT_EQ(loaded.signReaders().models(), 1u);
	ASSERT_TRUE(loaded.signReaders().hasModel(0));
	EXPECT_EQ(loaded.signReaders().bias(0), 0.5f);
	EXPECT_TRUE(std::equal(reader.begin(), reader.end(), loaded.signReaders().weights(0).begin()));
	loaded.clearModels();
	EXPECT_EQ(loaded.verifier().models(), 0u);
	EXPECT_EQ(loaded.signReaders().models(), 0u);
	std::remove(path.c_str());

	const std::string ones = [] {
		std::string s;
		for (std::size_t i = 0; i < PlacementVerifier::kFeatures; ++i)
			s += " 1";
		return s;
	}();
	struct Case {
		std::string text;
		const char *expected;
	} cases[] = {
		{"?FOUR 10 1 2 3 4 5 6 7 8 9 10\n", "values for the verifier of 'FOUR'"},
		{"?FOUR 1621 0.5 1 2\n", "finite numbers"},
		{"?FOUR 1621 nan" + ones + "\n", "finite numbers"},
		{"?EXIT 1621 0" + ones + "\n", "a verifier of 'EXIT', which is not a lexicon word"},
		{"?SEVEN 1621 0" + ones + "\n", "'SEVEN' is not in the lexicon"},
		{"@FOUR 10 1 2 3 4 5 6 7 8 9 10\n", "values for the sign reader of 'FOUR'"},
		{"@FOUR 1621 inf" + ones + "\n", "finite numbers"},
		{"@EXIT 1621 0" + ones + "\n", "a sign reader of 'EXIT', which is not a lexicon word"},
	};
	for (const Case &c : cases) {
		const std::string bad = tempPath("bad_verifier.txt");
		std::ofstream(bad) << "# header\n" << c.text;
		const Status status = loaded.loadModels(bad);
		ASSERT_FALSE(status) << c.text.substr(0, 40);
		EXPECT_NE(status.message().find(c.expected), std::string::npos) << status.toString();
		EXPECT_NE(status.message().find("bad_verifier.txt:2"), std::string::npos) << status.toString();
		std::remove(bad.c_str());
	}
}

} /* namespace */
} /* namespace wayword::textspot */
