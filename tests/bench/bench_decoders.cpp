// bench_decoders: both word decoders on real word crops of the papers' 25-word lexicon
// (../shared/data/scenetext/hcw_lexicon_word_crops/lab_dataset: Tango-era crops of
// FOUR, SCORE, AND, SEVEN). On crops held out of learning it prints top-1 accuracy,
// how many crops were accepted, the precision of the accepted ones and the median
// time per crop, for
//   - the junction decoder with its rendered-face models only,
//   - the junction decoder with models learned from the lab's training crops as well,
//   - the Tesseract decoder (single word, snapped to the lexicon by edit distance).
// Usage:
//   bench_decoders LAB_DATASET_DIR [--held-out FRACTION]      (default 0.2)
// A crop's label: a parent folder named N_WORD, or the lab's file names
// <class>_<nnn>.jpg with classes 0 FOUR, 1 SCORE, 2 AND, 3 SEVEN (its all_list.txt).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "session_truth.h"
#include "wayword/textspot/junction_decoder.h"
#ifdef WAYWORD_HAVE_TESSERACT
#include "wayword/textspot/tesseract_decoder.h"
#endif

using namespace wayword::textspot;

namespace {

const std::vector<std::string> kLexicon = {"FOUR",      "SCORE",       "AND",   "SEVEN",   "YEARS",   "AGO",   "OUR",
					   "FATHERS",   "BROUGHT",     "FORTH", "THIS",    "CONTINENT", "NEW", "NATION",
					   "CONCEIVED", "LIBERTY",     "DEDICATED", "THE", "PROPOSITION", "THAT", "ALL",
					   "MEN",       "ARE",         "CREATED", "EQUAL"};

struct Crop {
	cv::Mat image;
	int word = -1;
};

int wordIndex(const std::string &text)
{
	const auto it = std::find(kLexicon.begin(), kLexicon.end(), text);
	return it == kLexicon.end() ? -1 : static_cast<int>(it - kLexicon.begin());
}

/* Every labelled .jpg below `dir` (label from an N_WORD folder or a lab file name). */
std::vector<Crop> readCrops(const std::string &dir)
{
	static const char *kLabClasses[] = {"FOUR", "SCORE", "AND", "SEVEN"};
	std::vector<std::filesystem::path> files;
	for (const auto &entry : std::filesystem::recursive_directory_iterator(dir))
		if (entry.is_regular_file() && entry.path().extension() == ".jpg")
			files.push_back(entry.path());
	std::sort(files.begin(), files.end());
	std::vector<Crop> crops;
	for (const auto &file : files) {
		int word = -1;
		const std::string folder = file.parent_path().filename().string();
		if (const std::size_t underscore = folder.find('_'); underscore != std::string::npos)
			word = wordIndex(folder.substr(underscore + 1));
		const std::string name = file.filename().string();
		if (word < 0 && name.size() > 2 && name[1] == '_' && name[0] >= '0' && name[0] <= '3')
			word = wordIndex(kLabClasses[name[0] - '0']);
		cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
		if (word >= 0 && !image.empty())
			crops.push_back({image, word});
	}
	return crops;
}

template<typename Decoder>
void report(const char *name, const char *set, Decoder &decoder, const std::vector<Crop> &crops)
{
	int right = 0, accepted = 0, acceptedRight = 0;
	std::vector<double> ms;
	for (const Crop &c : crops) {
		const auto start = std::chrono::steady_clock::now();
		const Decoded d = decoder.decode(c.image);
		ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
		right += d.best == c.word;
		if (d.word >= 0) {
			++accepted;
			acceptedRight += d.word == c.word;
		}
	}
	const double n = std::max<double>(1.0, static_cast<double>(crops.size()));
	std::printf("| %s | %s | %zu | %.3f | %d (%.2f) | %.3f | %.3f | %.2f |\n", name, set, crops.size(), right / n, accepted, accepted / n,
		    accepted ? static_cast<double>(acceptedRight) / accepted : 0.0, acceptedRight / n, wayword::bench::median(ms));
}

/*
 * A crop read as the pipeline reads a rectified window: padded to the framing's
 * proportions (text three quarters of the height, 0.6 of it beside the word, edge
 * pixels repeated) and searched.
 */
struct Searched {
	JunctionDecoder &decoder;
	cv::Mat padded;
	Decoded decode(const cv::Mat &crop)
	{
		const int rim = std::max(1, crop.rows / 6), beside = std::max(1, crop.rows * 6 / 10);
		cv::copyMakeBorder(crop, padded, rim, rim, beside, beside, cv::BORDER_REPLICATE);
		return decoder.decode(padded, true);
	}
};

} /* namespace */

int main(int argc, char **argv)
{
	if (argc < 2 || std::string(argv[1]) == "--help") {
		std::fprintf(stderr, "usage: bench_decoders LAB_DATASET_DIR [--held-out FRACTION] [--column-polarity 0|1] [--score-on-ink 0|1]\n");
		return argc < 2 ? 2 : 0;
	}
	const std::string lab = argv[1];
	double heldOut = 0.2;
	DecoderConfig config;
	for (int i = 2; i + 1 < argc; i += 2) {
		const std::string key = argv[i];
		if (key == "--held-out")
			heldOut = std::clamp(std::atof(argv[i + 1]), 0.05, 0.95);
		else if (key == "--column-polarity")
			config.column_polarity = std::atoi(argv[i + 1]) != 0;
		else if (key == "--score-on-ink")
			config.score_on_ink = std::atoi(argv[i + 1]) != 0;
	}
	if (!std::filesystem::is_directory(lab + "/train")) {
		std::fprintf(stderr, "bench_decoders: %s has no train/ folder\n", lab.c_str());
		return 1;
	}
	/*
	 * The lab's test/ crops (and tag_text's) are byte-identical copies of train/ crops,
	 * so they measure nothing learned. Instead the last crops of each class (by file
	 * number, i.e. later frames) are held out and the decoder learns from the others.
	 */
	const std::vector<Crop> all = readCrops(lab + "/train");
	std::vector<Crop> training, test;
	for (int word = 0; word < static_cast<int>(kLexicon.size()); ++word) {
		std::vector<const Crop *> of;
		for (const Crop &c : all)
			if (c.word == word)
				of.push_back(&c);
		const std::size_t cut = of.size() - static_cast<std::size_t>(std::lround(heldOut * static_cast<double>(of.size())));
		for (std::size_t i = 0; i < of.size(); ++i)
			(i < cut ? training : test).push_back(*of[i]);
	}
	JunctionDecoder rendered(kLexicon, config), learned(kLexicon, config);
	int learnedCount = 0;
	for (const Crop &c : training)
		learnedCount += learned.learn(c.image, c.word).isOk();
	std::printf("%zu crops of %s/train: %d learned, the last %.0f %% of each class (%zu) held out; lexicon of %zu words\n", all.size(),
		    lab.c_str(), learnedCount, 100.0 * heldOut, test.size(), kLexicon.size());
	std::printf("| decoder | set | crops | top-1 accuracy | accepted (share) | precision of accepted | right and accepted | median ms a crop |\n");
	std::printf("|---|---|---|---|---|---|---|---|\n");
	report("junction, rendered faces", "held out", rendered, test);
	report("junction, + learned crops", "held out", learned, test);
	/* Searched as rectified windows are, with and without the letter count. */
	DecoderConfig uncounted = config;
	uncounted.count_letters = false;
	JunctionDecoder renderedUncounted(kLexicon, uncounted);
	Searched searched{rendered, {}}, searchedUncounted{renderedUncounted, {}};
	report("junction, rendered faces, searched in the padded crop", "all", searched, all);
	report("the same without the letter count", "all", searchedUncounted, all);
#ifdef WAYWORD_HAVE_TESSERACT
	auto tesseract = TesseractDecoder::create(kLexicon);
	if (tesseract)
		report("Tesseract 5, snapped", "held out", **tesseract, test);
	else
		std::fprintf(stderr, "bench_decoders: no Tesseract: %s\n", tesseract.status().toString().c_str());
#endif
	return 0;
}
