#include "wayword/textspot/tesseract_decoder.h"

#include <algorithm>
#include <cctype>

#include <opencv2/imgproc.hpp>
#include <tesseract/baseapi.h>

/* OpenMP's runtime call, weak: present when libgomp is loaded (Tesseract brings it). */
extern "C" void omp_set_max_active_levels(int) __attribute__((weak));

namespace wayword::textspot {

TesseractDecoder::TesseractDecoder(const std::vector<std::string> &lexicon, const TesseractConfig &config)
	: lexicon_(lexicon), config_(config), api_(std::make_unique<tesseract::TessBaseAPI>())
{
}

TesseractDecoder::~TesseractDecoder()
{
	if (api_)
		api_->End();
}

Expected<std::unique_ptr<TesseractDecoder>> TesseractDecoder::create(const std::vector<std::string> &lexicon,
									const TesseractConfig &config)
{
	/*
	 * One thread, as the spotter's budget assumes: Tesseract's OpenMP teams would spin
	 * on every core (4x slower here). The environment is read before main(), so the
	 * runtime is told directly, when the process has one (libtesseract brings libgomp).
	 */
	if (omp_set_max_active_levels)
		omp_set_max_active_levels(0);
	std::unique_ptr<TesseractDecoder> decoder(new TesseractDecoder(lexicon, config));
	const char *path = config.data_path.empty() ? nullptr : config.data_path.c_str();
	if (decoder->api_->Init(path, config.language.c_str(), tesseract::OEM_LSTM_ONLY) != 0)
		return makeError(StatusCode::kNotFound, "tesseract: cannot load the '", config.language, "' model",
				 path ? std::string(" from ") + path : std::string(" (install tesseract-ocr-eng)"));
	decoder->api_->SetPageSegMode(tesseract::PSM_SINGLE_WORD);
	decoder->api_->SetVariable("tessedit_char_whitelist", "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 ");
	decoder->api_->SetVariable("debug_file", "/dev/null");
	return decoder;
}

int TesseractDecoder::editDistance(const std::string &a, const std::string &b)
{
	std::vector<int> row(b.size() + 1);
	for (std::size_t j = 0; j <= b.size(); ++j)
		row[j] = static_cast<int>(j);
	for (std::size_t i = 1; i <= a.size(); ++i) {
		int diagonal = row[0];
		row[0] = static_cast<int>(i);
		for (std::size_t j = 1; j <= b.size(); ++j) {
			const int up = row[j];
			row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
			diagonal = up;
		}
	}
	return row[b.size()];
}

Decoded TesseractDecoder::decode(const cv::Mat &input)
{
	Decoded result;
	reading_.clear();
	if (input.empty() || input.rows < 4 || input.cols < 4)
		return result;
	cv::Mat gray = input;
	if (input.channels() == 3)
		cv::cvtColor(input, gray, cv::COLOR_BGR2GRAY);
	const double scale = static_cast<double>(config_.height) / gray.rows;
	cv::resize(gray, scaled_, cv::Size(std::max(8, static_cast<int>(gray.cols * scale)), config_.height), 0, 0, cv::INTER_CUBIC);
	api_->SetImage(scaled_.data, scaled_.cols, scaled_.rows, 1, static_cast<int>(scaled_.step));
	std::unique_ptr<char[]> text(api_->GetUTF8Text());
	const float confidence = static_cast<float>(std::max(0, api_->MeanTextConf())) / 100.0f;
	if (text)
		for (const char *c = text.get(); *c; ++c)
			if (std::isalnum(static_cast<unsigned char>(*c)) || *c == ' ')
				reading_.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(*c))));
	while (!reading_.empty() && reading_.back() == ' ')
		reading_.pop_back();
	if (reading_.empty())
		return result;
	int best = -1, bestDistance = 1 << 20, secondDistance = 1 << 20;
	for (std::size_t w = 0; w < lexicon_.size(); ++w) {
		const int d = editDistance(reading_, lexicon_[w]);
		if (d < bestDistance) {
			secondDistance = bestDistance;
			bestDistance = d;
			best = static_cast<int>(w);
		} else if (d < secondDistance) {
			secondDistance = d;
		}
	}
	const float letters = static_cast<float>(std::max<std::size_t>(1, lexicon_[static_cast<std::size_t>(best)].size()));
	result.best = best;
	result.score = (1.0f - static_cast<float>(bestDistance) / letters) * confidence;
	result.margin = static_cast<float>(secondDistance - bestDistance) / letters;
	if (static_cast<float>(bestDistance) <= config_.max_distance * letters && secondDistance > bestDistance &&
	    result.score >= config_.accept_score)
		result.word = best;
	return result;
}

} /* namespace wayword::textspot */
