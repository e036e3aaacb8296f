#include "wayword/textspot/junction_decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <span>
#include <sstream>
#include <utility>

#include <opencv2/imgproc.hpp>
#ifdef WAYWORD_HAVE_FREETYPE
#include <opencv2/freetype.hpp>
#endif
#include <cstdio>

#include "wayword/textspot/letter_metrics.h"
#include "wayword/textspot/rounding.h"

namespace wayword::textspot {

void JunctionDecoder::resampleRows(const cv::Mat &src)
{
	/*
	 * The vertical pass once per crop, into float rows: each width is then one cheap
	 * horizontal pass. Row by row of the source, so the inner loop runs along memory
	 * (and the compiler vectorises it); the taps' unit weights need no division.
	 */
	(void)rowTaps_.build(src.rows, config_.height); /* load() keeps src.rows within kMaxCropHeight */
	const std::size_t stride = static_cast<std::size_t>(kMaxCropWidth);
	for (int y = 0; y < config_.height; ++y)
		rowTaps_.accumulateRow(y, [&src](int row) { return src.ptr<std::uint8_t>(row); }, src.cols, &rows_[static_cast<std::size_t>(y) * stride]);
	sourceWidth_ = src.cols;
}

void JunctionDecoder::resampleColumns(cv::Mat &dst)
{
	(void)columnTaps_.build(sourceWidth_, dst.cols); /* within kMaxCropWidth and max_width by load() and widthFor() */
	const std::size_t stride = static_cast<std::size_t>(kMaxCropWidth);
	for (int y = 0; y < dst.rows; ++y) {
		const float *row = &rows_[static_cast<std::size_t>(y) * stride];
		std::uint8_t *out = dst.ptr<std::uint8_t>(y);
		for (int x = 0; x < dst.cols; ++x) {
			const float v = columnTaps_.applyUnit([row](int k) { return row[k]; }, x);
			out[x] = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
		}
	}
}

bool JunctionDecoder::verifiable(int word) const
{
	return word >= 0 && static_cast<std::size_t>(word) < lexicon_.size() &&
	       static_cast<int>(lexicon_[static_cast<std::size_t>(word)].size()) >= config_.verifier_min_letters;
}

int JunctionDecoder::wordIndex(const std::string &word) const
{
	const auto it = std::find(words_.begin(), words_.end(), word);
	return it == words_.end() ? -1 : static_cast<int>(it - words_.begin());
}

std::vector<std::string> JunctionDecoder::withOtherWords(const std::vector<std::string> &lexicon, const std::vector<std::string> &other)
{
	std::vector<std::string> words = lexicon;
	for (const std::string &word : other)
		if (!word.empty() && std::find(words.begin(), words.end(), word) == words.end())
			words.push_back(word);
	return words;
}

JunctionDecoder::JunctionDecoder(const std::vector<std::string> &lexicon, const DecoderConfig &config)
	: lexicon_(lexicon), words_(withOtherWords(lexicon, config.other_words)), config_(config), encoder_(config.jbp), models_(words_.size()),
	  rowTaps_(kMaxCropHeight, config.height),
	  columnTaps_(kMaxCropWidth, config.max_width), letters_(config.max_width, config.height),
	  verifier_(lexicon.size(), kMaxCropHeight, kMaxCropWidth), signReaders_(lexicon.size(), 1, 1)
{
	const int margin = encoder_.margin() + 1;
	normalized_.create(config_.height, config_.max_width, CV_8UC1);
	binary_.create(config_.height, config_.max_width, CV_8UC1);
	core_.create(config_.height, config_.max_width, CV_8UC1);
	inkMargin_ = margin;
	inkWordsPerRow_ = InkBits::wordsPerRow(config_.max_width, margin);
	ink_.resize(static_cast<std::size_t>(config_.height + 2 * margin) * static_cast<std::size_t>(inkWordsPerRow_));
	codes_.resize(static_cast<std::size_t>(config_.height) * static_cast<std::size_t>(config_.max_width));
	std::size_t longest = 1;
	for (const std::string &word : words_)
		longest = std::max(longest, word.size());
	scratch_.resize(longest * kCellFeatures);
	rows_.resize(static_cast<std::size_t>(config_.height) * static_cast<std::size_t>(kMaxCropWidth));
	for (const std::string &word : words_)
		aspect_.push_back(wordAspect(word));
	wordWidth_.resize(words_.size());
	columnSums_.resize(static_cast<std::size_t>(config_.max_width + 1) * kColumnFeatures);
	inkColumns_.resize(static_cast<std::size_t>(config_.max_width + 1));
	columnSet_.resize(static_cast<std::size_t>(config_.max_width));
	means_.resize(words_.size());
	distinctWidths_.resize(words_.size() + 1);
	placed_.reserve(lexicon_.size());
	/* Where a longer lexicon word holds a word, its other letters lie before or after it (F before OUR in FOUR). */
	continuesLeft_.resize(words_.size());
	continuesRight_.resize(words_.size());
	for (std::size_t w = 0; w < words_.size(); ++w)
		for (std::size_t v = 0; v < words_.size(); ++v)
			for (std::size_t at = words_[v].find(words_[w]); v != w && at != std::string::npos; at = words_[v].find(words_[w], at + 1)) {
				continuesLeft_[w] = continuesLeft_[w] || at > 0;
				continuesRight_[w] = continuesRight_[w] || at + words_[w].size() < words_[v].size();
			}
	renderedModels_.resize(words_.size());
	counterExamples_.resize(words_.size());
	for (std::size_t w = 0; w < words_.size(); ++w) {
		models_[w] = ModelBank(std::max<std::size_t>(1, words_[w].size()) * kCellFeatures);
		counterExamples_[w] = ModelBank(models_[w].dims());
	}
	if (!config_.search_scales.empty())
		narrowestScale_ = *std::min_element(config_.search_scales.begin(), config_.search_scales.end());
	for (std::size_t w = 0; w < words_.size(); ++w) {
		learnRendered(static_cast<int>(w));
		renderedModels_[w] = models_[w].size();
	}
}

bool JunctionDecoder::load(const cv::Mat &input)
{
	if (input.empty() || input.rows < 4 || input.cols < 4 || input.rows > kMaxCropHeight || input.cols > kMaxCropWidth)
		return false;
	if (input.channels() == 3)
		cv::cvtColor(input, gray_, cv::COLOR_BGR2GRAY);
	else
		gray_ = input;
	const double scale = static_cast<double>(config_.height) / input.rows;
	nativeWidth_ = std::clamp(static_cast<int>(std::lround(input.cols * scale)), 8, config_.max_width);
	resampleRows(gray_);
	return true;
}

int JunctionDecoder::widthFor(int word) const
{
	/* Foreshortened (narrower than the word would be) by more than the bin step: rectified to a bin. */
	const float nominal = static_cast<float>(config_.height) * aspect_[static_cast<std::size_t>(word)];
	/* Narrower than any readable view of the word: it is not that word. */
	if (config_.rectify_max_stretch > 0.0f && static_cast<float>(nativeWidth_) * config_.rectify_max_stretch < nominal)
		return 0;
	if (config_.rectify_bins.empty() || static_cast<float>(nativeWidth_) * config_.rectify_min_stretch >= nominal)
		return nativeWidth_;
	int best = nativeWidth_;
	float bestRatio = 1e9f;
	for (const float aspect : config_.rectify_bins) {
		const int width = std::min(config_.max_width, static_cast<int>(std::lround(aspect * static_cast<float>(config_.height))));
		const float ratio = std::abs(std::log(static_cast<float>(width) / nominal));
		if (width > nativeWidth_ && ratio < bestRatio)
			best = width, bestRatio = ratio;
	}
	return best;
}

void JunctionDecoder::prepareAt(int width)
{
	width_ = width;
	cv::Mat normalized = normalized_(cv::Rect(0, 0, width_, config_.height));
	resampleColumns(normalized);
	cv::Mat binary = binary_(cv::Rect(0, 0, width_, config_.height));
	otsu_ = cv::threshold(normalized, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
	/* Text is the minority, outside walls beside the plate too: make it the foreground (255). */
	if (config_.column_polarity) {
		const BinaryView view{binary.data, width_, config_.height, static_cast<int>(binary.step)};
		const std::span<std::int32_t> columns(columnSet_.data(), static_cast<std::size_t>(width_));
		countSetPerColumn(view, columns);
		darkInk_ = !setIsInk(view, columns, config_.solid_columns);
	} else {
		darkInk_ = static_cast<std::size_t>(cv::countNonZero(binary)) > binary.total() / 2;
	}
	if (darkInk_)
		cv::bitwise_not(binary, binary);
	packInk(binary);
	InkBits ink;
	ink.words = ink_.data();
	ink.words_per_row = inkWordsPerRow_;
	ink.width = width_;
	ink.height = config_.height;
	ink.margin = inkMargin_;
	/* The layout is the one the constructor sized for max_width and the encoder's margin: it cannot be refused. */
	(void)encoder_.encodeInk(ink, codes_.data(), static_cast<std::size_t>(config_.max_width));
	buildColumnSums();
	buildInkColumns();
}

void JunctionDecoder::buildInkColumns()
{
	/*
	 * The middle half of the height: letters fill it, rules and plate edges above and
	 * below the text do not. Its rows are OR-ed a packed word (64 columns) at a time.
	 */
	const std::size_t perRow = static_cast<std::size_t>(inkWordsPerRow_);
	inkColumns_[0] = 0;
	for (int x = 0; x < width_;) {
		const std::size_t word = static_cast<std::size_t>((x + inkMargin_) >> 6);
		std::uint64_t any = 0;
		for (int y = config_.height / 4; y < config_.height * 3 / 4; ++y)
			any |= ink_[static_cast<std::size_t>(y + inkMargin_) * perRow + word];
		for (; x < width_ && static_cast<std::size_t>((x + inkMargin_) >> 6) == word; ++x)
			inkColumns_[static_cast<std::size_t>(x + 1)] =
				inkColumns_[static_cast<std::size_t>(x)] + static_cast<std::int32_t>((any >> ((x + inkMargin_) & 63)) & 1u);
	}
}

int JunctionDecoder::inkColumnsIn(int from, int to) const
{
	from = std::clamp(from, 0, width_), to = std::clamp(to, 0, width_);
	return to > from ? inkColumns_[static_cast<std::size_t>(to)] - inkColumns_[static_cast<std::size_t>(from)] : 0;
}

void JunctionDecoder::packInk(const cv::Mat &binary)
{
	std::fill(ink_.begin(), ink_.end(), 0);
	for (int y = 0; y < binary.rows; ++y) {
		const std::uint8_t *row = binary.ptr<std::uint8_t>(y);
		std::uint64_t *bits = &ink_[static_cast<std::size_t>(y + inkMargin_) * static_cast<std::size_t>(inkWordsPerRow_)];
		for (int x = 0; x < binary.cols; ++x)
			if (row[x] != 0) {
				const int at = x + inkMargin_;
				bits[at >> 6] |= std::uint64_t{1} << (at & 63);
			}
	}
}

JunctionDecoder::Descriptor JunctionDecoder::describe(int word) const
{
	Descriptor d(static_cast<std::size_t>(std::max<std::size_t>(1, words_[static_cast<std::size_t>(word)].size()) * kCellFeatures));
	describeInto(word, d.data());
	return d;
}

void JunctionDecoder::buildColumnSums()
{
	/* Per column: junction pixels in each third of the height, and per junction class; then prefix sums. */
	const std::size_t stride = kColumnFeatures;
	std::fill_n(columnSums_.begin(), static_cast<std::size_t>(width_ + 1) * kColumnFeatures, 0);
	for (int y = 0; y < config_.height; ++y) {
		const int band = y * 3 / config_.height;
		for (int x = 0; x < width_; ++x) {
			const JunctionCode &code = codes_[static_cast<std::size_t>(y * config_.max_width + x)];
			if (code.segments == 0)
				continue;
			std::int32_t *column = &columnSums_[static_cast<std::size_t>(x + 1) * stride];
			++column[band];
			++column[3 + code.descriptorClass()];
		}
	}
	for (int x = 1; x <= width_; ++x)
		for (std::size_t f = 0; f < stride; ++f)
			columnSums_[static_cast<std::size_t>(x) * stride + f] += columnSums_[static_cast<std::size_t>(x - 1) * stride + f];
}

void JunctionDecoder::letterCell(int x0, int x1, float *cell) const
{
	/* Split in a left and right half and three bands; then the 48 junction classes over the whole cell. */
	const std::size_t stride = kColumnFeatures;
	auto sums = [&](int a, int b, std::size_t f) {
		a = std::clamp(a, 0, width_), b = std::clamp(b, 0, width_);
		return b > a ? static_cast<float>(columnSums_[static_cast<std::size_t>(b) * stride + f] - columnSums_[static_cast<std::size_t>(a) * stride + f])
			     : 0.0f;
	};
	const int mid = x0 + (x1 - x0 + 1) / 2;
	for (std::size_t band = 0; band < 3; ++band) {
		cell[band * 2] = sums(x0, mid, band);
		cell[band * 2 + 1] = sums(mid, x1, band);
	}
	/* The 48 class counts are contiguous in both prefix rows: one plain loop (sums() per class, clamped, did not vectorise). */
	const int a = std::clamp(x0, 0, width_), b = std::clamp(x1, 0, width_);
	if (b > a) {
		const std::int32_t *after = &columnSums_[static_cast<std::size_t>(b) * stride + 3], *before = &columnSums_[static_cast<std::size_t>(a) * stride + 3];
		for (std::size_t c = 0; c < 48; ++c)
			cell[6 + c] = static_cast<float>(after[c] - before[c]);
	} else {
		std::fill(cell + 6, cell + kCellFeatures, 0.0f);
	}
}

template<typename PerCell>
void JunctionDecoder::forEachLetter(int word, int from, int to, PerCell perCell) const
{
	/* Letter cells by the word's letter widths. */
	const std::string &text = words_[static_cast<std::size_t>(word)];
	const int n = std::max<int>(1, static_cast<int>(text.size()));
	const int span = std::max(1, to - from);
	const float total = wordAspect(text);
	float start = 0.0f;
	for (int letter = 0; letter < n; ++letter) {
		const float advance = letterAdvance(text[static_cast<std::size_t>(letter)]) + (letter + 1 < n ? 0.06f : 0.0f);
		const int x0 = from + roundHalfAway(start / total * static_cast<float>(span));
		const int x1 = std::max(x0 + 1, from + roundHalfAway((start + advance) / total * static_cast<float>(span)));
		start += advance;
		perCell(letter, x0, x1);
	}
}

void JunctionDecoder::describeRange(int word, int from, int to, float *d) const
{
	forEachLetter(word, from, to, [&](int letter, int x0, int x1) {
		float *cell = &d[static_cast<std::size_t>(letter * kCellFeatures)];
		letterCell(x0, x1, cell);
		/* Each letter weighs the same, whatever its junction count. */
		float norm = 0.0f;
		for (int i = 0; i < kCellFeatures; ++i)
			norm += cell[i] * cell[i];
		if (norm > 0.0f)
			for (int i = 0; i < kCellFeatures; ++i)
				cell[i] /= std::sqrt(norm);
	});
}

float JunctionDecoder::placementScore(int word, int from, int to, const float *model) const
{
	/*
	 * The cosine of describeRange(word, from, to) with a unit-length model, without
	 * writing the descriptor: each letter cell is unit length there, so the descriptor's
	 * length is the root of its non-empty cells and each cell adds its raw dot product
	 * with the model's cell over its raw length (one division a cell, not 54).
	 */
	float products = 0.0f;
	int cells = 0;
	forEachLetter(word, from, to, [&](int letter, int x0, int x1) {
		float cell[kCellFeatures];
		letterCell(x0, x1, cell);
		const float *m = model + static_cast<std::size_t>(letter * kCellFeatures);
		/* In four lanes: one running sum each would chain all 54 multiply-adds one after another. */
		typedef float Lanes __attribute__((vector_size(16)));
		Lanes norms{}, products4{};
		int i = 0;
		for (; i + 4 <= kCellFeatures; i += 4) {
			Lanes c, w;
			std::memcpy(&c, cell + i, sizeof c);
			std::memcpy(&w, m + i, sizeof w);
			norms += c * c;
			products4 += c * w;
		}
		float norm = (norms[0] + norms[1]) + (norms[2] + norms[3]), product = (products4[0] + products4[1]) + (products4[2] + products4[3]);
		for (; i < kCellFeatures; ++i) {
			norm += cell[i] * cell[i];
			product += cell[i] * m[i];
		}
		if (norm > 0.0f) {
			products += product / std::sqrt(norm);
			++cells;
		}
	});
	return cells > 0 ? products / std::sqrt(static_cast<float>(cells)) : 0.0f;
}

void JunctionDecoder::describeInto(int word, float *d) const
{
	describeRange(word, 0, width_, d);
}

namespace {

/* Refuses a reading about to be accepted or handed on as a near miss; 1 when it was about to be accepted (the refusal counters count those). */
std::uint64_t refuse(Decoded &d)
{
	const std::uint64_t accepted = d.word >= 0 ? 1 : 0;
	d.word = -1;
	d.near_miss = false;
	return accepted;
}

/* Four partial sums: the loop vectorises without -ffast-math reassociating a single one. */
float dot(const float *a, const float *b, std::size_t n)
{
	float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
	std::size_t i = 0;
	for (; i + 4 <= n; i += 4) {
		s0 += a[i] * b[i];
		s1 += a[i + 1] * b[i + 1];
		s2 += a[i + 2] * b[i + 2];
		s3 += a[i + 3] * b[i + 3];
	}
	for (; i < n; ++i)
		s0 += a[i] * b[i];
	return (s0 + s1) + (s2 + s3);
}

/* Models are kept at unit length, so a cosine is one dot product over the crop's norm. */
void normalise(std::vector<float> &d)
{
	const float norm = std::sqrt(dot(d.data(), d.data(), d.size()));
	if (norm > 0.0f)
		for (float &v : d)
			v /= norm;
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
	const std::string &text = words_[static_cast<std::size_t>(word)];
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

Status JunctionDecoder::learn(const cv::Mat &crop, int word, bool search, const std::function<bool(float from, float to)> &keep)
{
	if (word < 0 || static_cast<std::size_t>(word) >= words_.size())
		return makeError(StatusCode::kInvalidArgument, "junction decoder: word ", word, " is not in the lexicon");
	if (!load(crop))
		return makeError(StatusCode::kInvalidArgument, "junction decoder: crop too small to learn from");
	const int width = search ? nativeWidth_ : widthFor(word);
	if (width == 0)
		return makeError(StatusCode::kInvalidArgument, "junction decoder: crop too narrow for '", words_[static_cast<std::size_t>(word)],
				 "' (foreshortened beyond rectify_max_stretch)");
	prepareAt(width);
	auto &models = models_[static_cast<std::size_t>(word)];
	if (static_cast<int>(models.size()) >= config_.max_models_per_word)
		return makeError(StatusCode::kResourceExhausted, "junction decoder: '", words_[static_cast<std::size_t>(word)], "' has ",
				 config_.max_models_per_word, " models already (max_models_per_word)");
	if (search && !means_[static_cast<std::size_t>(word)].empty()) {
		WAYWORD_RETURN_IF_ERROR(addPlaced(word, keep, models));
	} else {
		Descriptor d = describe(word);
		normalise(d);
		models.add(d);
	}
	updateMean(word);
	return Status::ok();
}

Status JunctionDecoder::addPlaced(int word, const std::function<bool(float from, float to)> &keep, ModelBank &into)
{
	int from = 0, to = width_;
	if (!placeWord(word, from, to))
		return makeError(StatusCode::kInvalidArgument, "junction decoder: no place for '", words_[static_cast<std::size_t>(word)], "' in the crop");
	if (keep && !keep(static_cast<float>(from) / static_cast<float>(width_), static_cast<float>(to) / static_cast<float>(width_)))
		return makeError(StatusCode::kFailedPrecondition, "junction decoder: '", words_[static_cast<std::size_t>(word)], "' placed where the trainer refused it");
	Descriptor d(into.dims());
	describeRange(word, from, to, d.data());
	normalise(d);
	into.add(d);
	return Status::ok();
}

Status JunctionDecoder::learnCounterExample(const cv::Mat &crop, int word)
{
	if (word < 0 || static_cast<std::size_t>(word) >= lexicon_.size())
		return makeError(StatusCode::kInvalidArgument, "junction decoder: word ", word, " is not in the lexicon");
	if (!load(crop))
		return makeError(StatusCode::kInvalidArgument, "junction decoder: crop too small to learn from");
	auto &counter = counterExamples_[static_cast<std::size_t>(word)];
	if (static_cast<int>(counter.size()) >= config_.max_models_per_word)
		return makeError(StatusCode::kResourceExhausted, "junction decoder: '", words_[static_cast<std::size_t>(word)], "' has ",
				 config_.max_models_per_word, " counter-examples already (max_models_per_word)");
	prepareAt(nativeWidth_);
	return addPlaced(word, {}, counter);
}

void JunctionDecoder::clearModels()
{
	for (auto &models : models_)
		models.clear();
	for (auto &mean : means_)
		mean.clear();
	std::fill(renderedModels_.begin(), renderedModels_.end(), 0);
	for (auto &counter : counterExamples_)
		counter.clear();
	verifier_.clear();
	signReaders_.clear();
}

Status JunctionDecoder::saveModels(const std::string &path, bool learnedOnly) const
{
	std::FILE *out = std::fopen(path.c_str(), "w");
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write the decoder models");
	std::fprintf(out, "%s: WORD n v1 .. vn (n = letters x %d)\n", kModelsHeader, kCellFeatures);
	std::fprintf(out, "# '!WORD n v1 .. vn': a counter-example of WORD; '?WORD %zu bias w1 .. w%zu': WORD's near-miss verifier; '@WORD' (the same): its sign reader\n",
		     PlacementVerifier::kFeatures + 1, PlacementVerifier::kFeatures);
	/* One line a descriptor; spaces in a word become '_', a counter-example's word is prefixed with '!'. */
	Descriptor d;
	const auto write = [&](const char *prefix, std::size_t w, const ModelBank &bank, std::size_t m) {
		d.resize(bank.dims());
		bank.model(m, d);
		std::string text = words_[w];
		std::replace(text.begin(), text.end(), ' ', '_');
		std::fprintf(out, "%s%s %zu", prefix, text.c_str(), d.size());
		for (const float v : d)
			std::fprintf(out, " %.4g", static_cast<double>(v));
		std::fprintf(out, "\n");
	};
	for (std::size_t w = 0; w < words_.size(); ++w)
		for (std::size_t m = learnedOnly ? renderedModels_[w] : 0; m < models_[w].size(); ++m)
			write("", w, models_[w], m);
	for (std::size_t w = 0; w < words_.size(); ++w)
		for (std::size_t m = 0; m < counterExamples_[w].size(); ++m)
			write("!", w, counterExamples_[w], m);
	/* The verifiers' and sign readers' weights in full precision: their logits are compared with a threshold. */
	for (const auto &[prefix, models] : {std::pair<const char *, const PlacementVerifier *>{"?", &verifier_}, {"@", &signReaders_}})
		for (std::size_t w = 0; w < lexicon_.size(); ++w) {
			if (!models->hasModel(static_cast<int>(w)))
				continue;
			std::string text = words_[w];
			std::replace(text.begin(), text.end(), ' ', '_');
			std::fprintf(out, "%s%s %zu %.9g", prefix, text.c_str(), PlacementVerifier::kFeatures + 1, static_cast<double>(models->bias(static_cast<int>(w))));
			for (const float v : models->weights(static_cast<int>(w)))
				std::fprintf(out, " %.9g", static_cast<double>(v));
			std::fprintf(out, "\n");
		}
	return std::fclose(out) == 0 ? Status::ok() : makeError(StatusCode::kIoError, path, ": cannot write the decoder models");
}

Status JunctionDecoder::loadModels(const std::string &path)
{
	std::ifstream in(path);
	if (!in)
		return makeError(StatusCode::kNotFound, path, ": cannot open the decoder models");
	int number = 0;
	for (std::string line; std::getline(in, line);) {
		++number;
		if (line.rfind("# wayword junction decoder models", 0) == 0 && line.rfind(kModelsHeader, 0) != 0)
			return makeError(StatusCode::kParseError, path, ":", number, ": models of another decoder version ('", line.substr(2, 38),
					 "'; this one reads v2): learn them again with wayword train");
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream fields(line);
		std::string text;
		std::size_t n = 0;
		if (!(fields >> text >> n))
			return makeError(StatusCode::kParseError, path, ":", number, ": expected 'WORD n v1 .. vn'");
		/* '!WORD': a counter-example of the word; '?WORD': its verifier; '@WORD': its sign reader. */
		const bool counter = !text.empty() && text[0] == '!';
		const bool reader = !text.empty() && text[0] == '@';
		const bool verifier = (!text.empty() && text[0] == '?') || reader;
		if (counter || verifier)
			text.erase(0, 1);
		std::replace(text.begin(), text.end(), '_', ' ');
		const int index = wordIndex(text);
		if (index < 0)
			return makeError(StatusCode::kParseError, path, ":", number, ": '", text, "' is not in the lexicon");
		const std::size_t word = static_cast<std::size_t>(index);
		if (verifier) {
			if (word >= lexicon_.size())
				return makeError(StatusCode::kParseError, path, ":", number, ": a ", reader ? "sign reader" : "verifier", " of '", text, "', which is not a lexicon word");
			if (n != PlacementVerifier::kFeatures + 1)
				return makeError(StatusCode::kParseError, path, ":", number, ": ", n, " values for the ", reader ? "sign reader" : "verifier", " of '", text, "' (",
						 PlacementVerifier::kFeatures + 1, " expected: the bias, then a weight a feature)");
			float bias = 0.0f;
			std::vector<float> weights(PlacementVerifier::kFeatures);
			bool read = static_cast<bool>(fields >> bias) && std::isfinite(bias);
			for (float &v : weights)
				read = read && static_cast<bool>(fields >> v) && std::isfinite(v);
			if (!read)
				return makeError(StatusCode::kParseError, path, ":", number, ": expected ", n, " finite numbers");
			(void)(reader ? signReaders_ : verifier_).setModel(index, bias, weights); /* sizes and values checked above */
			continue;
		}
		if (n != std::max<std::size_t>(1, text.size()) * kCellFeatures)
			return makeError(StatusCode::kParseError, path, ":", number, ": ", n, " values do not fit '", text, "' (",
					 std::max<std::size_t>(1, text.size()) * kCellFeatures, " expected)");
		Descriptor d(n);
		for (float &v : d)
			if (!(fields >> v) || !std::isfinite(v))
				return makeError(StatusCode::kParseError, path, ":", number, ": expected ", n, " finite numbers");
		if (counter && word >= lexicon_.size())
			return makeError(StatusCode::kParseError, path, ":", number, ": a counter-example of '", text, "', which is not a lexicon word");
		normalise(d);
		ModelBank &into = counter ? counterExamples_[word] : models_[word];
		if (into.size() < heldAtLoad(config_.max_models_per_word))
			into.add(d);
		else
			++modelsDroppedAtLoad_;
	}
	/* Over the cap, a word keeps the models that stand in best for all it was given, not the file's first ones. */
	const std::size_t cap = static_cast<std::size_t>(std::max(0, config_.max_models_per_word));
	for (std::size_t w = 0; w < words_.size(); ++w)
		modelsDroppedAtLoad_ += condenseWord(w, cap, cap);
	return Status::ok();
}

std::size_t JunctionDecoder::heldAtLoad(int cap)
{
	const std::size_t c = static_cast<std::size_t>(std::max(0, cap));
	return c >= 2048 ? c : std::min(4 * c, c + 2048);
}

std::size_t JunctionDecoder::condenseModels(int learned)
{
	const std::size_t keep = static_cast<std::size_t>(std::max(0, learned));
	std::size_t dropped = 0;
	for (std::size_t w = 0; w < words_.size(); ++w)
		dropped += condenseWord(w, renderedModels_[w] + keep, keep);
	return dropped;
}

std::size_t JunctionDecoder::condenseWord(std::size_t word, std::size_t models, std::size_t counterExamples)
{
	const std::size_t dropped = models_[word].condense(models, renderedModels_[word]) + counterExamples_[word].condense(counterExamples);
	updateMean(static_cast<int>(word));
	return dropped;
}

void JunctionDecoder::updateMean(int word)
{
	Descriptor &mean = means_[static_cast<std::size_t>(word)];
	const auto &models = models_[static_cast<std::size_t>(word)];
	mean.clear();
	if (models.empty())
		return;
	mean.assign(models.dims(), 0.0f);
	models.addTo(mean);
	normalise(mean);
}

void JunctionDecoder::packModels()
{
	/* Models learned or loaded since the last decode: laid out for scoring once, not per crop. */
	for (ModelBank &bank : models_)
		if (bank.stale())
			bank.pack();
	for (ModelBank &bank : counterExamples_)
		if (bank.stale())
			bank.pack();
}

int JunctionDecoder::junctionsIn(int from, int to) const
{
	from = std::clamp(from, 0, width_), to = std::clamp(to, 0, width_);
	int count = 0;
	for (std::size_t band = 0; band < 3; ++band)
		count += columnSums_[static_cast<std::size_t>(to) * kColumnFeatures + band] - columnSums_[static_cast<std::size_t>(from) * kColumnFeatures + band];
	return count;
}

float JunctionDecoder::scoreScratch(std::size_t word)
{
	return scoreScratch(models_[word]);
}

float JunctionDecoder::scoreScratch(ModelBank &models)
{
	const float norm = std::sqrt(dot(scratch_.data(), scratch_.data(), models.dims()));
	if (norm <= 0.0f)
		return -1.0f;
	return std::max(0.0f, models.best(scratch_.data())) / norm;
}

bool JunctionDecoder::placementAllowed(int word, int x, int span) const
{
	const int letters = std::max(1, static_cast<int>(words_[static_cast<std::size_t>(word)].size()));
	const int beside = std::max(2, static_cast<int>(std::lround(config_.search_boundary * static_cast<float>(span) / static_cast<float>(letters))));
	const int junctions = junctionsIn(x, x + span);
	/* Too little ink for the word: verdict() would refuse it anyway. */
	if (static_cast<float>(junctions) < config_.min_junctions_per_letter * static_cast<float>(letters))
		return false;
	/* A word ends where the ink does: a placement with letters just beside it is part of a longer word (OUR in FOUR). */
	const float inside = static_cast<float>(junctions) / static_cast<float>(span);
	const float outside = static_cast<float>(std::max(junctionsIn(x - beside, x), junctionsIn(x + span, x + span + beside))) / static_cast<float>(beside);
	if (outside > config_.search_boundary_density * inside)
		return false;
	/* Nor can it be told from one when the crop ends where the longer word's other letters would be. */
	if ((continuesLeft_[static_cast<std::size_t>(word)] && x < beside) || (continuesRight_[static_cast<std::size_t>(word)] && x + span + beside > width_))
		return false;
	/*
	 * Ink just beside it, in the columns the crop holds there; where those run past
	 * the crop's edge, ink in the edge column itself: the text runs on beyond the
	 * crop (NATION in the POSITION of a PROPOSITION its window cut).
	 */
	if (config_.search_boundary_ink > 0.0f) {
		const int left = x - std::max(0, x - beside), right = std::min(width_, x + span + beside) - (x + span);
		const auto inked = [&](int start, int columns) {
			return 2 * columns >= beside && static_cast<float>(inkColumnsIn(start, start + columns)) > config_.search_boundary_ink * static_cast<float>(columns);
		};
		if (inked(x - left, left) || inked(x + span, right))
			return false;
		if ((left < beside && inkColumnsIn(0, 1) > 0) || (right < beside && inkColumnsIn(width_ - 1, width_) > 0))
			return false;
	}
	return true;
}

float JunctionDecoder::nominalWidth(int word) const
{
	/* The word's width at the crop's height: text about three quarters of it, as in the models' renderings. */
	return static_cast<float>(config_.height) * (0.75f * aspect_[static_cast<std::size_t>(word)] + 0.25f);
}

float JunctionDecoder::searchedScore(int word, int from, int to, ModelBank *models)
{
	const std::size_t w = static_cast<std::size_t>(word);
	ModelBank &against = models ? *models : models_[w];
	describeRange(word, from, to, scratch_.data());
	float score = scoreScratch(against);
	/*
	 * The placement's ends miss the word's by up to a step and a scale apart, so its
	 * letter cells straddle letters. Scored again with the ends moved onto the word's
	 * ink (where the rules of a placement allow them), the better score counts. Not
	 * narrower than the search's narrowest placement: a longer word squeezed onto a
	 * shorter one's ink (FOUR onto the OUR its window cut) reads as anything.
	 */
	if (config_.score_on_ink && !config_.search_scales.empty()) {
		const int minSpan = std::max(kMinPlacement, static_cast<int>(std::lround(nominalWidth(word) * narrowestScale_)));
		int inkFrom = from, inkTo = to;
		snapToInk(static_cast<int>(words_[w].size()), inkFrom, inkTo);
		if ((inkFrom != from || inkTo != to) && inkTo - inkFrom >= minSpan && placementAllowed(word, inkFrom, inkTo - inkFrom)) {
			describeRange(word, inkFrom, inkTo, scratch_.data());
			score = std::max(score, scoreScratch(against));
		}
	}
	return score;
}

bool JunctionDecoder::placeWord(int word, int &from, int &to, float *fit)
{
	const Descriptor &mean = means_[static_cast<std::size_t>(word)];
	if (mean.empty())
		return false;
	const float nominal = nominalWidth(word);
	float best = -1.0f;
	/* The mean model's cosine with the placement [x, x + span), or -1 where ink just beside it refuses the placement. */
	auto scoreAt = [&](int x, int span) { return placementAllowed(word, x, span) ? placementScore(word, x, x + span, mean.data()) : -1.0f; };
	const auto slideAt = [&](float scale) {
		/* A word wider than the crop is not all in it: squeezed, it would read as anything. */
		if (nominal * scale > static_cast<float>(width_))
			return;
		const int span = std::max(kMinPlacement, static_cast<int>(std::lround(nominal * scale)));
		/* Steps of a sixteenth of the word: coarser ones refined around their best let textures find better placements. */
		const int step = std::max(2, span / 16);
		for (int x = 0; x + span <= width_ || x == 0; x += step) {
			const float score = scoreAt(x, span);
			if (score > best)
				best = score, from = x, to = x + span;
			if (x + span >= width_)
				break;
			/* The last step flush with the crop's right end, which the grid would step over. */
			if (x + step + span > width_ && x + span < width_)
				x = width_ - span - step;
		}
	};
	/* Long words also between the scales: there a scale's step is two letters or more (config.fine_search_letters). */
	const bool fine = config_.fine_search_letters > 0 && words_[static_cast<std::size_t>(word)].size() >= static_cast<std::size_t>(config_.fine_search_letters);
	for (std::size_t k = 0; k < config_.search_scales.size(); ++k) {
		slideAt(config_.search_scales[k]);
		if (!fine || k + 1 == config_.search_scales.size())
			continue;
		const float ratio = config_.search_scales[k + 1] / config_.search_scales[k];
		for (int j = 1; j <= config_.fine_search_steps; ++j)
			slideAt(config_.search_scales[k] * std::pow(ratio, static_cast<float>(j) / static_cast<float>(config_.fine_search_steps + 1)));
	}
	if (fit)
		*fit = best;
	return best > 0.0f;
}

Decoded JunctionDecoder::decode(const cv::Mat &crop, bool search)
{
	Decoded result;
	if (!load(crop))
		return result;
	packModels();
	if (search)
		return decodeSearching();
	/* Words grouped by the width they are read at: each width is prepared once. */
	int widths = 0;
	for (std::size_t w = 0; w < lexicon_.size(); ++w) {
		wordWidth_[w] = models_[w].empty() ? 0 : widthFor(static_cast<int>(w));
		if (wordWidth_[w] == 0)
			continue;
		bool known = false;
		for (int k = 0; k < widths && !known; ++k)
			known = distinctWidths_[static_cast<std::size_t>(k)] == wordWidth_[w];
		if (!known)
			distinctWidths_[static_cast<std::size_t>(widths++)] = wordWidth_[w];
	}
	float best = -1.0f, second = -1.0f;
	int bestWord = -1, bestJunctions = 0, secondWord = -1;
	for (int k = 0; k < widths; ++k) {
		prepareAt(distinctWidths_[static_cast<std::size_t>(k)]);
		for (std::size_t w = 0; w < lexicon_.size(); ++w) {
			if (wordWidth_[w] != width_)
				continue;
			/* Into scratch: decoding allocates nothing. */
			describeInto(static_cast<int>(w), scratch_.data());
			const float score = std::max(0.0f, scoreScratch(w));
			if (score > best) {
				second = best, secondWord = bestWord;
				best = score;
				bestWord = static_cast<int>(w);
				bestJunctions = junctionsIn(0, width_);
			} else if (score > second) {
				second = score, secondWord = static_cast<int>(w);
			}
		}
	}
	result = verdict(bestWord, best, secondWord, second, bestJunctions);
	if ((result.word >= 0 || result.near_miss) && otherWordReadsBetter(best, false))
		refuse(result), result.other_word = true;
	return result;
}

bool JunctionDecoder::otherWordReadsBetter(float best, bool search)
{
	/* Read as the lexicon words were: searched along the prepared crop, or at each word's own width. */
	for (std::size_t w = lexicon_.size(); w < words_.size(); ++w) {
		if (models_[w].empty())
			continue;
		float score = 0.0f;
		if (search) {
			int from = 0, to = width_;
			if (!placeWord(static_cast<int>(w), from, to))
				continue;
			score = searchedScore(static_cast<int>(w), from, to);
		} else {
			const int width = widthFor(static_cast<int>(w));
			if (width == 0)
				continue;
			if (width != width_)
				prepareAt(width);
			describeInto(static_cast<int>(w), scratch_.data());
			score = scoreScratch(w);
		}
		/* The margin a lexicon word needs over the second best, it needs over the other words too. */
		if (score > best - config_.accept_margin)
			return true;
	}
	return false;
}

Decoded JunctionDecoder::verdict(int bestWord, float best, int secondWord, float second, int junctions) const
{
	Decoded result;
	result.best = bestWord;
	result.score = std::max(best, 0.0f);
	result.second = secondWord;
	result.second_score = std::max(second, 0.0f);
	result.margin = best - result.second_score;
	/* Short words carry few letter cells of evidence: textures pass as them far more often. */
	const bool shortWord = bestWord >= 0 && static_cast<int>(words_[static_cast<std::size_t>(bestWord)].size()) <= config_.short_word_letters;
	const float needed = shortWord ? std::max(config_.accept_score, config_.short_word_score) : config_.accept_score;
	const bool enoughEvidence = bestWord >= 0 && static_cast<float>(junctions) >=
								    config_.min_junctions_per_letter * static_cast<float>(words_[static_cast<std::size_t>(bestWord)].size());
	if (bestWord >= 0 && enoughEvidence && best >= needed && result.margin >= config_.accept_margin)
		result.word = bestWord;
	else if (bestWord >= 0 && enoughEvidence && config_.near_miss_score > 0.0f && result.margin > 0.0f &&
		 best >= (shortWord ? std::max(config_.near_miss_score, config_.near_miss_short_score) : config_.near_miss_score))
		result.near_miss = true;
	return result;
}

void JunctionDecoder::snapToInk(int letters, int &from, int &to) const
{
	/*
	 * The search places a word at one of a few widths and steps, so its ends miss the
	 * word's by up to a letter; the quad (and the landmark's position along the wall)
	 * should be the word's. Grow each end over ink no further than a letter-gap away,
	 * then trim empty columns.
	 */
	const int gap = std::max(2, (to - from) / std::max(1, 4 * letters));
	const int reach = std::max(2, (to - from) / std::max(1, letters));
	const int left = from, right = to;
	while (from > 0 && left - from < reach) {
		int ink = -1;
		for (int x = from - 1; x >= std::max(0, from - gap) && ink < 0; --x)
			ink = junctionsIn(x, x + 1) > 0 ? x : -1;
		if (ink < 0)
			break;
		from = ink;
	}
	while (to < width_ && to - right < reach) {
		int ink = -1;
		for (int x = to; x < std::min(width_, to + gap) && ink < 0; ++x)
			ink = junctionsIn(x, x + 1) > 0 ? x : -1;
		if (ink < 0)
			break;
		to = ink + 1;
	}
	while (from < to - 1 && junctionsIn(from, from + 1) == 0)
		++from;
	while (to > from + 1 && junctionsIn(to - 1, to) == 0)
		--to;
}

bool JunctionDecoder::holdsAnotherWord(int letters, int from, int to)
{
	const cv::Mat binary = binary_(cv::Rect(0, 0, width_, config_.height));
	const LetterCounter::Ink ink{binary.data, width_, config_.height, static_cast<int>(binary.step)};
	LetterCounter::Ink coreInk{};
	const LetterCounter::Ink *core = nullptr;
	if (config_.letter_core > 0.0f) {
		/* The strokes' cores: blurred serifs that touch a neighbour's at Otsu's level part there. */
		const cv::Mat normalized = normalized_(cv::Rect(0, 0, width_, config_.height));
		cv::Mat cores = core_(cv::Rect(0, 0, width_, config_.height));
		const double inkLevel = cv::mean(normalized, binary)[0];
		cv::threshold(normalized, cores, otsu_ + static_cast<double>(config_.letter_core) * (inkLevel - otsu_), 255,
			      darkInk_ ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
		coreInk = {cores.data, width_, config_.height, static_cast<int>(cores.step)};
		core = &coreInk;
	}
	/* Pieces of ink reaching across the middle fifth of the height: letters, not rules or the next line's cut ends. */
	const int top = config_.height * 2 / 5, bottom = config_.height * 3 / 5;
	const LetterCounter::Letters found = letters_.count(ink, core, from, to, top, bottom);
	/* More letters than the word, or one the placement cuts: a longer word. */
	return found.inside > letters || found.straddling > 0;
}

Decoded JunctionDecoder::decodeSearching()
{
	prepareAt(nativeWidth_);
	float best = -1.0f, second = -1.0f;
	int bestWord = -1, bestJunctions = 0, bestFrom = 0, bestTo = width_;
	int secondWord = -1;
	placed_.clear();
	for (std::size_t w = 0; w < lexicon_.size(); ++w) {
		Placed p{static_cast<int>(w), 0, width_, 0.0f};
		if (!models_[w].empty() && placeWord(p.word, p.from, p.to, &p.fit))
			placed_.push_back(p);
	}
	if (config_.shortlist_words > 0 && placed_.size() > static_cast<std::size_t>(config_.shortlist_words)) {
		const auto keep = placed_.begin() + config_.shortlist_words;
		std::nth_element(placed_.begin(), keep - 1, placed_.end(), [](const Placed &a, const Placed &b) { return a.fit > b.fit; });
		placed_.erase(keep, placed_.end());
	}
	for (const Placed &p : placed_) {
		/* The letter count keeps the placement itself: ends grown onto ink beside the word would cut it. */
		const float score = searchedScore(p.word, p.from, p.to);
		if (score < 0.0f) /* no junction in the placed cells */
			continue;
		if (score > best) {
			second = best, secondWord = bestWord;
			best = score;
			bestWord = p.word;
			bestFrom = p.from, bestTo = p.to;
			bestJunctions = junctionsIn(p.from, p.to);
		} else if (score > second) {
			second = score, secondWord = p.word;
		}
	}
	Decoded result = verdict(bestWord, best, secondWord, second, bestJunctions);
	/* Read only when a lexicon word is about to be accepted (or handed on as a near miss): the other words cost nothing otherwise. */
	const auto pending = [&result] { return result.word >= 0 || result.near_miss; };
	if (pending() && otherWordReadsBetter(best, true))
		refuse(result), result.other_word = true;
	/* Nearer a crop read as the word where it was not than the word's models: not the word either. */
	ModelBank *counter = bestWord >= 0 ? &counterExamples_[static_cast<std::size_t>(bestWord)] : nullptr;
	if (pending() && config_.counter_examples && !counter->empty() && searchedScore(bestWord, bestFrom, bestTo, counter) >= best)
		refusedByCounterExample_ += refuse(result), result.counter_example = true;
	if (pending() && config_.count_letters && holdsAnotherWord(static_cast<int>(words_[static_cast<std::size_t>(bestWord)].size()), bestFrom, bestTo))
		refusedByLetterCount_ += refuse(result), result.too_many_letters = true;
	if (bestWord >= 0)
		snapToInk(static_cast<int>(words_[static_cast<std::size_t>(bestWord)].size()), bestFrom, bestTo);
	result.from = static_cast<float>(bestFrom) / static_cast<float>(width_);
	result.to = static_cast<float>(bestTo) / static_cast<float>(width_);
	/* A near miss its word's verifier passes: the grey levels of the placement hold the word the binarised junctions only nearly fit. */
	if (result.near_miss && config_.verify_near_misses && verifier_.hasModel(bestWord) && verifiable(bestWord) &&
	    verifier_.describe(gray_, result.from, result.to) && verifier_.logit(bestWord) >= config_.verifier_logit) {
		result.word = bestWord;
		result.near_miss = false;
		result.verified = true;
		++acceptedByVerifier_;
	}
	return result;
}

} /* namespace wayword::textspot */
