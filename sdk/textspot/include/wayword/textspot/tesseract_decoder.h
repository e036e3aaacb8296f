#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/textspot/junction_decoder.h"

namespace tesseract {
class TessBaseAPI;
} /* namespace tesseract */

namespace wayword::textspot {

struct TesseractConfig {
	std::string data_path;      /* tessdata folder; empty: Tesseract's default (Debian: /usr/share/tesseract-ocr/5/tessdata) */
	std::string language = "eng";
	int height = 48;            /* crops are scaled to this height first (Tesseract prefers 30-50 px text) */
	float max_distance = 0.34f; /* edit distance to the snapped word, per letter of the word */
	float accept_score = 0.5f;  /* (1 - distance/letters) x confidence */
};

/*
 * TesseractDecoder: the first paper's comparison decoder. Tesseract 5 (LSTM) reads a
 * word crop (page segmentation: a single word, upper-case letters, digits and space
 * allowed); the reading is snapped to the lexicon word at the smallest edit
 * distance, accepted when that distance is small, unique and Tesseract was
 * confident enough. The model is loaded once, in create().
 *
 * Memory: Tesseract allocates inside every call; this decoder is the comparison
 * path, not the fixed-memory one. Thread contract: thread-bound (one Tesseract
 * instance per thread). Ownership: owns the Tesseract instance.
 */
class TesseractDecoder
{
public:
	static Expected<std::unique_ptr<TesseractDecoder>> create(const std::vector<std::string> &lexicon, const TesseractConfig &config = {});
	~TesseractDecoder();
	TesseractDecoder(const TesseractDecoder &) = delete;
	TesseractDecoder &operator=(const TesseractDecoder &) = delete;

	Decoded decode(const cv::Mat &crop);
	/* What Tesseract read in the last decode(), before snapping. */
	const std::string &lastReading() const { return reading_; }

	/* Levenshtein distance (public for tests). */
	static int editDistance(const std::string &a, const std::string &b);

private:
	TesseractDecoder(const std::vector<std::string> &lexicon, const TesseractConfig &config);

	std::vector<std::string> lexicon_;
	TesseractConfig config_;
	std::unique_ptr<tesseract::TessBaseAPI> api_;
	std::string reading_;
	cv::Mat scaled_;
};

} /* namespace wayword::textspot */
