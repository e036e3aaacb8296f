#include "wayword/textspot/junction_decoder.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#ifdef WAYWORD_HAVE_FREETYPE
#include <opencv2/freetype.hpp>
#endif
#include <cstdio>

#include "wayword/textspot/letter_metrics.h"

namespace wayword::textspot {

JunctionDecoder::JunctionDecoder(const std::vector<std::string> &lexicon, const DecoderConfig &config)
	: lexicon_(lexicon), config_(config), encoder_(config.jbp), models_(lexicon.size())
{
	const int margin = encoder_.margin() + 1;
	normalized_.create(config_.height, config_.max_width, CV_8UC1);
	binary_.create(config_.height, config_.max_width, CV_8UC1);
	padded_.create(config_.height + 2 * margin, config_.max_width + 2 * margin, CV_8UC1);
	codes_.resize(static_cast<std::size_t>(config_.height) * static_cast<std::size_t>(config_.max_width));
	for (std::size_t w = 0; w < lexicon_.size(); ++w)
		learnRendered(static_cast<int>(w));
}

bool JunctionDecoder::prepare(const cv::Mat &input)
{
	if (input.empty() || input.rows < 4 || input.cols < 4)
		return false;
	cv::Mat gray = input;
	if (input.channels() == 3)
		cv::cvtColor(input, gray, cv::COLOR_BGR2GRAY);
	const double scale = static_cast<double>(config_.height) / input.rows;
	width_ = std::clamp(static_cast<int>(std::lround(input.cols * scale)), 8, config_.max_width);
	cv::Mat normalized = normalized_(cv::Rect(0, 0, width_, config_.height));
	cv::resize(gray, normalized, normalized.size(), 0, 0, cv::INTER_AREA);
	cv::Mat binary = binary_(cv::Rect(0, 0, width_, config_.height));
	cv::threshold(normalized, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
	/* Text is the minority: make it the foreground (255). */
	if (static_cast<std::size_t>(cv::countNonZero(binary)) > binary.total() / 2)
		cv::bitwise_not(binary, binary);
	const int margin = encoder_.margin() + 1;
	padded_.setTo(0);
	binary.copyTo(padded_(cv::Rect(margin, margin, width_, config_.height)));
	encoder_.setStride(static_cast<int>(padded_.step));
	for (int y = 0; y < config_.height; ++y)
		for (int x = 0; x < width_; ++x) {
			JunctionCode &code = codes_[static_cast<std::size_t>(y * config_.max_width + x)];
			code = JunctionCode{};
			const std::uint8_t *p = padded_.ptr<std::uint8_t>(y + margin) + x + margin;
			if (*p == 0 || !encoder_.encode(p, code))
				code = JunctionCode{};
		}
	return true;
}

JunctionDecoder::Descriptor JunctionDecoder::describe(int word) const
{
	const std::string &text = lexicon_[static_cast<std::size_t>(word)];
	const int n = std::max<int>(1, static_cast<int>(text.size()));
	Descriptor d(static_cast<std::size_t>(n * kCellFeatures), 0.0f);
	/* Letter cells by the word's letter widths. */
	const float total = wordAspect(text);
	float start = 0.0f;
	for (int letter = 0; letter < n; ++letter) {
		const float advance = letterAdvance(text[static_cast<std::size_t>(letter)]) + (letter + 1 < n ? 0.06f : 0.0f);
		const int x0 = static_cast<int>(std::lround(start / total * static_cast<float>(width_)));
		const int x1 = std::max(x0 + 1, static_cast<int>(std::lround((start + advance) / total * static_cast<float>(width_))));
		start += advance;
		float *cell = &d[static_cast<std::size_t>(letter * kCellFeatures)];
		for (int y = 0; y < config_.height; ++y)
			for (int x = x0; x < std::min(x1, width_); ++x) {
				const JunctionCode &code = codes_[static_cast<std::size_t>(y * config_.max_width + x)];
				if (code.segments == 0)
					continue;
				const int gx = (x - x0) * 2 / (x1 - x0), gy = y * 3 / config_.height;
				cell[gy * 2 + gx] += 1.0f;
				cell[6 + code.descriptorClass()] += 1.0f;
			}
		/* Each letter weighs the same, whatever its junction count. */
		float norm = 0.0f;
		for (int i = 0; i < kCellFeatures; ++i)
			norm += cell[i] * cell[i];
		if (norm > 0.0f)
			for (int i = 0; i < kCellFeatures; ++i)
				cell[i] /= std::sqrt(norm);
	}
	return d;
}

namespace {

float cosine(const std::vector<float> &a, const std::vector<float> &b)
{
	float ab = 0.0f, aa = 0.0f, bb = 0.0f;
	for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
		ab += a[i] * b[i];
		aa += a[i] * a[i];
		bb += b[i] * b[i];
	}
	return aa > 0.0f && bb > 0.0f ? ab / std::sqrt(aa * bb) : 0.0f;
}

} /* namespace */

#ifdef WAYWORD_HAVE_FREETYPE
namespace {

std::string fontFile(const std::string &face)
{
	for (const char *dir : {"/usr/share/fonts/truetype/liberation2/", "/usr/share/fonts/truetype/dejavu/"}) {
		const std::string path = std::string(dir) + face + ".ttf";
		if (std::FILE *f = std::fopen(path.c_str(), "rb")) {
			std::fclose(f);
			return path;
		}
	}
	return {};
}

} /* namespace */
#endif

void JunctionDecoder::learnRendered(int word)
{
	const std::string &text = lexicon_[static_cast<std::size_t>(word)];
	bool rendered = false;
#ifdef WAYWORD_HAVE_FREETYPE
	for (const std::string &face : config_.fonts) {
		const std::string path = fontFile(face);
		if (path.empty())
			continue;
		cv::Ptr<cv::freetype::FreeType2> type = cv::freetype::createFreeType2();
		type->loadFontData(path, 0);
		for (const int height : config_.render_heights) {
			int base = 0;
			const cv::Size size = type->getTextSize(text, height, -1, &base);
			const int pad = std::max(2, height / 6);
			/* FreeType2::putText draws into colour images only. */
			cv::Mat canvas(size.height + 2 * pad, size.width + 2 * pad, CV_8UC3, cv::Scalar(230, 230, 230));
			type->putText(canvas, text, cv::Point(pad, pad + size.height), height, cv::Scalar(25, 25, 25), -1, cv::LINE_AA, true);
			rendered = learn(canvas, word).isOk() || rendered;
		}
		if (word == 0)
			faces_.push_back(face);
	}
#endif
	if (rendered)
		return;
	const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX};
	for (const int font : fonts)
		for (const int thickness : {3, 5, 7}) {
			int base = 0;
			const double scale = 2.0;
			const cv::Size size = cv::getTextSize(text, font, scale, thickness, &base);
			cv::Mat canvas(size.height + 2 * thickness + 4, size.width + 2 * thickness + 4, CV_8UC1, cv::Scalar(230));
			cv::putText(canvas, text, cv::Point(thickness + 2, size.height + thickness + 2), font, scale, cv::Scalar(25), thickness,
				    cv::LINE_AA);
			(void)learn(canvas, word);
		}
	if (word == 0)
		faces_.push_back("hershey");
}

Status JunctionDecoder::learn(const cv::Mat &crop, int word)
{
	if (word < 0 || static_cast<std::size_t>(word) >= lexicon_.size())
		return makeError(StatusCode::kInvalidArgument, "junction decoder: word ", word, " is not in the lexicon");
	if (!prepare(crop))
		return makeError(StatusCode::kInvalidArgument, "junction decoder: crop too small to learn from");
	models_[static_cast<std::size_t>(word)].push_back(describe(word));
	return Status::ok();
}

Decoded JunctionDecoder::decode(const cv::Mat &crop)
{
	Decoded result;
	if (!prepare(crop))
		return result;
	float best = -1.0f, second = -1.0f;
	int bestWord = -1;
	for (std::size_t w = 0; w < lexicon_.size(); ++w) {
		if (models_[w].empty())
			continue;
		const Descriptor d = describe(static_cast<int>(w));
		float score = 0.0f;
		for (const Descriptor &model : models_[w])
			score = std::max(score, cosine(d, model));
		if (score > best) {
			second = best;
			best = score;
			bestWord = static_cast<int>(w);
		} else if (score > second) {
			second = score;
		}
	}
	result.best = bestWord;
	result.score = std::max(best, 0.0f);
	result.margin = best - std::max(second, 0.0f);
	/* Short words carry few letter cells of evidence: textures pass as them far more often. */
	const bool shortWord = bestWord >= 0 && static_cast<int>(lexicon_[static_cast<std::size_t>(bestWord)].size()) <= config_.short_word_letters;
	const float needed = shortWord ? std::max(config_.accept_score, config_.short_word_score) : config_.accept_score;
	if (bestWord >= 0 && best >= needed && result.margin >= config_.accept_margin)
		result.word = bestWord;
	return result;
}

} /* namespace wayword::textspot */
