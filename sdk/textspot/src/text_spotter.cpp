#include "wayword/textspot/text_spotter.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <string_view>

namespace wayword::textspot {

namespace {

cv::Rect boundsOf(const std::array<float, 8> &q)
{
	const float x0 = std::min({q[0], q[2], q[4], q[6]}), x1 = std::max({q[0], q[2], q[4], q[6]});
	const float y0 = std::min({q[1], q[3], q[5], q[7]}), y1 = std::max({q[1], q[3], q[5], q[7]});
	return cv::Rect(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0) + 1, static_cast<int>(y1 - y0) + 1);
}

/* The decoder's configuration for a spotter: no near misses marked (their tests cost time) where none are kept. */
DecoderConfig decoderConfigOf(const SpotterConfig &config)
{
	DecoderConfig decoder = config.decoder;
	if (config.max_near_misses <= 0)
		decoder.near_miss_score = 0.0f;
	return decoder;
}

/* Accepted readings outrank near misses, which outrank the rest. */
int readingRank(const Decoded &d) { return d.word >= 0 ? 2 : d.near_miss ? 1 : 0; }

/* One reading per word and place: true when `word` overlaps a listed reading of it, which keeps the better score and its quad. */
bool mergeInto(std::span<Detection> listed, int word, float score, const std::array<float, 8> &quad)
{
	const cv::Rect found = boundsOf(quad);
	bool merged = false;
	for (Detection &other : listed) {
		if (merged || other.word != word || (boundsOf(other.quad) & found).area() <= 0)
			continue;
		merged = true;
		if (score > other.score)
			other.score = score, other.quad = quad;
	}
	return merged;
}

bool blank(char c)
{
	return std::isspace(static_cast<unsigned char>(c)) != 0;
}

/* `text` without the blanks at either end. */
std::string trimmed(std::string_view text)
{
	std::size_t first = 0, last = text.size();
	while (first < last && blank(text[first]))
		++first;
	while (last > first && blank(text[last - 1]))
		--last;
	return std::string(text.substr(first, last - first));
}

/* What makes a word unfit for a word list (lexicon or other words), if anything; each caller names where it was. */
enum class EntryProblem : std::uint8_t { kNone, kNonPrintable, kListedTwice };

EntryProblem entryProblem(const std::string &word, const std::vector<std::string> &listed)
{
	if (!std::all_of(word.begin(), word.end(), [](char c) { return std::isprint(static_cast<unsigned char>(c)) != 0; }))
		return EntryProblem::kNonPrintable;
	if (std::find(listed.begin(), listed.end(), word) != listed.end())
		return EntryProblem::kListedTwice;
	return EntryProblem::kNone;
}

} /* namespace */

const char *proposalSourceName(ProposalSource source)
{
	switch (source) {
	case ProposalSource::kJunctions: return "junctions";
	case ProposalSource::kRegions: return "regions";
	case ProposalSource::kBoth: return "both";
	}
	return "?";
}

bool parseProposalSource(const std::string &name, ProposalSource &source)
{
	for (const ProposalSource s : {ProposalSource::kJunctions, ProposalSource::kRegions, ProposalSource::kBoth})
		if (name == proposalSourceName(s)) {
			source = s;
			return true;
		}
	return false;
}

TextSpotter::TextSpotter(const std::vector<std::string> &lexicon, const SpotterConfig &config)
	: config_(config), detector_(config.junctions),
	  proposer_(config.proposals, lexicon, config.junctions.max_width, config.junctions.max_height, config.junctions.levels),
	  decoder_(lexicon, decoderConfigOf(config)), deblur_(config.junctions.max_width, config.deblur)
{
	deblurred_.create(std::max(1, config.junctions.max_height), std::max(1, config.junctions.max_width), CV_8UC1);
	{
		const std::size_t tilesX = static_cast<std::size_t>((deblurred_.cols + kDeblurTileWidth - 1) / kDeblurTileWidth);
		const std::size_t tilesY = static_cast<std::size_t>((deblurred_.rows + kDeblurTileHeight - 1) / kDeblurTileHeight);
		deblurTiles_.resize(tilesX * tilesY);
		deblurRuns_.resize(tilesY * (tilesX / 2 + 1)); /* a band's runs are separated by unmarked tiles */
	}
	detections_.resize(static_cast<std::size_t>(std::max(1, config.max_detections)));
	nearMisses_.resize(static_cast<std::size_t>(std::max(0, config.max_near_misses)));
	insideScratch_.resize(detections_.size());
	std::size_t windows = static_cast<std::size_t>(std::max(0, config.proposals.max_proposals));
#ifdef WAYWORD_HAVE_RECTIFIER
	if (config.source != ProposalSource::kJunctions) {
		regions_ = std::make_unique<RegionProposer>(config.regions, config.junctions.max_width, config.junctions.max_height);
		windows += static_cast<std::size_t>(std::max(0, config.regions.max_proposals));
		if (config.source == ProposalSource::kRegions || config.regions.level >= config.junctions.levels)
			regionPyramid_ = std::make_unique<ImagePyramid>(config.junctions.max_width, config.junctions.max_height,
									std::clamp(config.regions.level, 0, 4) + 1);
	}
#endif
	windows_.resize(std::max<std::size_t>(1, windows));
}

#ifdef WAYWORD_HAVE_RECTIFIER
bool TextSpotter::spot(const cv::Mat &gray, WallRectifier *rectifier)
{
	rectifier_ = rectifier;
	const bool ok = spot(gray);
	rectifier_ = nullptr;
	return ok;
}

bool TextSpotter::propose(const cv::Mat &gray, WallRectifier *rectifier)
{
	rectifier_ = rectifier;
	const bool ok = propose(gray);
	rectifier_ = nullptr;
	return ok;
}

cv::Mat TextSpotter::cropFor(const cv::Mat &gray, const Proposal &p, WallRectifier *rectifier, bool &rectified)
{
	rectified = rectifier && rectifier->rectify(gray, p, rectified_);
	if (rectified)
		return rectified_;
	const cv::Rect box = cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)) &
			     cv::Rect(0, 0, gray.cols, gray.rows);
	return gray(box);
}
#endif

cv::Mat TextSpotter::prepared(const cv::Mat &gray, bool aroundWindows)
{
	if (!deblur_.active() || gray.empty() || gray.type() != CV_8UC1 || gray.cols > deblurred_.cols || gray.rows > deblurred_.rows)
		return gray;
	StageTimer::Scope timed(deblurTimer_);
	cv::Mat frame = deblurred_(cv::Rect(0, 0, gray.cols, gray.rows));
	if (!aroundWindows)
		return deblur_.apply(gray, frame) ? frame : gray;
	gray.copyTo(frame);
	return deblur_.apply(gray, frame, windowRuns(gray.cols, gray.rows)) ? frame : gray;
}

std::span<const cv::Rect> TextSpotter::windowRuns(int cols, int rows)
{
	/*
	 * Tiles a window's crop may sample: the rectifier widens a window by 0.6 of its
	 * height each side and frames its text line inside; its height either way and half
	 * of it above and below hold all of that. Runs of marked tiles along a band of
	 * rows are then deconvolved once each, however many windows overlap there.
	 */
	const int tilesX = (cols + kDeblurTileWidth - 1) / kDeblurTileWidth, tilesY = (rows + kDeblurTileHeight - 1) / kDeblurTileHeight;
	std::fill_n(deblurTiles_.begin(), static_cast<std::size_t>(tilesX) * static_cast<std::size_t>(tilesY), std::uint8_t{0});
	for (const Proposal &p : std::span<const Proposal>(windows_.data(), windowCount_)) {
		const float reachX = p.height + 8.0f, reachY = 0.5f * p.height + 4.0f;
		const int x0 = std::clamp(static_cast<int>((p.x - reachX) / kDeblurTileWidth), 0, tilesX - 1);
		const int x1 = std::clamp(static_cast<int>((p.x + p.width + reachX) / kDeblurTileWidth), 0, tilesX - 1);
		const int y0 = std::clamp(static_cast<int>((p.y - reachY) / kDeblurTileHeight), 0, tilesY - 1);
		const int y1 = std::clamp(static_cast<int>((p.y + p.height + reachY) / kDeblurTileHeight), 0, tilesY - 1);
		for (int ty = y0; ty <= y1; ++ty)
			std::fill_n(deblurTiles_.begin() + ty * tilesX + x0, x1 - x0 + 1, std::uint8_t{1});
	}
	std::size_t runs = 0;
	for (int ty = 0; ty < tilesY; ++ty)
		for (int tx = 0; tx < tilesX;) {
			if (!deblurTiles_[static_cast<std::size_t>(ty * tilesX + tx)]) {
				++tx;
				continue;
			}
			const int first = tx;
			while (tx < tilesX && deblurTiles_[static_cast<std::size_t>(ty * tilesX + tx)])
				++tx;
			deblurRuns_[runs++] = cv::Rect(first * kDeblurTileWidth, ty * kDeblurTileHeight, (tx - first) * kDeblurTileWidth, kDeblurTileHeight);
		}
	return {deblurRuns_.data(), runs};
}

bool TextSpotter::spot(const cv::Mat &gray)
{
	decodedFrame_.release();
	/* Deconvolved first for the proposals too (config.deblur.for_proposals), or after them where the windows lie. */
	const bool first = config_.deblur.for_proposals;
	const cv::Mat proposed = first ? prepared(gray, false) : gray;
	if (!proposeFrame(proposed))
		return false;
	const cv::Mat frame = first ? proposed : prepared(gray, true);
	decodedFrame_ = frame;
	StageTimer::Scope timed(decodeTimer_);
	decodeWindows(frame);
	return true;
}

bool TextSpotter::propose(const cv::Mat &gray) { return proposeFrame(config_.deblur.for_proposals ? prepared(gray, false) : gray); }

bool TextSpotter::proposeFrame(const cv::Mat &gray)
{
	count_ = 0;
	nearMissCount_ = 0;
	windowCount_ = 0;
	if (gray.empty() || gray.type() != CV_8UC1)
		return false;
	const GrayView view{gray.data, gray.cols, gray.rows, static_cast<int>(gray.step)};
	if (gray.cols > config_.junctions.max_width || gray.rows > config_.junctions.max_height)
		return false;
	if (config_.source != ProposalSource::kRegions) {
		{
			StageTimer::Scope timed(junctionTimer_);
			if (!detector_.detect(view))
				return false;
		}
		StageTimer::Scope timed(proposalTimer_);
		proposer_.propose(detector_.junctions(), gray.cols, gray.rows);
		for (const Proposal &p : proposer_.proposals())
			if (windowCount_ < windows_.size())
				windows_[windowCount_++] = p;
	}
#ifdef WAYWORD_HAVE_RECTIFIER
	if (regions_) {
		StageTimer::Scope timed(regionTimer_);
		const int level = std::clamp(config_.regions.level, 0, 4);
		const GrayView *image = nullptr;
		if (regionPyramid_) {
			if (!regionPyramid_->build(view))
				return false;
			image = &regionPyramid_->level(level);
		} else {
			image = &detector_.pyramid().level(level);
		}
		/* Without depth there are no priors: every pixel is searched and no size is tested. */
		const geometry::SurfacePriors *priors = rectifier_ ? &rectifier_->surfaces() : nullptr;
		regions_->propose(*image, priors, rectifier_ ? rectifier_->roll() : 0.0f);
		for (const Proposal &p : regions_->proposals())
			if (windowCount_ < windows_.size())
				windows_[windowCount_++] = p;
	}
#endif
	return true;
}

Decoded TextSpotter::decodeCrop(const cv::Mat &crop, bool rectified)
{
#ifdef WAYWORD_HAVE_TESSERACT
	if (tesseract_)
		return tesseract_->decode(crop);
#endif
	return decoder_.decode(crop, rectified);
}

void TextSpotter::quadOf(const Decoded &d, const cv::Rect &box, const cv::Mat &crop, bool rectified, std::array<float, 8> &quad) const
{
	/* The word's quad: the window, or where the search found the word on the wall, back in the image. */
	quad = {static_cast<float>(box.x), static_cast<float>(box.y), static_cast<float>(box.x + box.width), static_cast<float>(box.y),
		static_cast<float>(box.x + box.width), static_cast<float>(box.y + box.height), static_cast<float>(box.x), static_cast<float>(box.y + box.height)};
#ifdef WAYWORD_HAVE_RECTIFIER
	if (rectified)
		quad = rectifier_->textQuadInImage(crop, d.from, d.to);
#else
	(void)d, (void)crop, (void)rectified;
#endif
}

#ifdef WAYWORD_HAVE_RECTIFIER
bool TextSpotter::hiddenWhereLongerGoesOn(int word, const std::array<float, 8> &quad)
{
	const bool before = decoder_.continuesBefore(word), after = decoder_.continuesAfter(word);
	if (!rectifier_ || config_.occluder_gap <= 0.0f || (!before && !after))
		return false;
	/* One letter beyond the end: where the longer word's next letter would stand. */
	const float width = 0.5f * (std::hypot(quad[2] - quad[0], quad[3] - quad[1]) + std::hypot(quad[4] - quad[6], quad[5] - quad[7]));
	const float reach = width / static_cast<float>(std::max<std::size_t>(1, lexicon()[static_cast<std::size_t>(word)].size()));
	const geometry::SurfacePriors &priors = rectifier_->surfaces();
	return (before && nearerSurfaceBeyond(priors, quad, WordEnd::kLeft, reach, config_.occluder_gap)) ||
	       (after && nearerSurfaceBeyond(priors, quad, WordEnd::kRight, reach, config_.occluder_gap));
}
#endif

void TextSpotter::decodeWindows(const cv::Mat &gray)
{
	for (const Proposal &p : windows()) {
		const cv::Rect box = cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)) &
				     cv::Rect(0, 0, gray.cols, gray.rows);
		if (box.width < 4 || box.height < 4)
			continue;
		bool rectified = false;
#ifdef WAYWORD_HAVE_RECTIFIER
		const cv::Mat crop = cropFor(gray, p, rectifier_, rectified);
		/* A frontal crop with no line of text in it holds no word: not decoded (on the simulated walk 4 of 53 windows a frame, no word lost). */
		if (rectified && config_.skip_without_text_line && rectifier_->lastWithoutLine()) {
			++withoutLine_;
			continue;
		}
#else
		const cv::Mat crop = gray(box);
#endif
		Decoded d;
		std::array<float, 8> quad;
		const auto readAsIs = [&] {
			d = decodeCrop(crop, rectified);
			if (d.word >= 0 || d.near_miss)
				quadOf(d, box, crop, rectified, quad);
		};
#ifdef WAYWORD_HAVE_RECTIFIER
		const bool onAssumedWalls = !rectified && rectifier_ && rectifier_->assumedWalls() > 0;
		const WallSide turned = onAssumedWalls ? rectifier_->textSide(gray, p) : WallSide::kAny;
		/*
		 * A window whose text shows no turn is read on the head-on assumed wall, which
		 * frames and searches it: read as it is as well, it added nothing on the default
		 * session, at about 0.5 ms a frame. One whose text shows a turn is also read as it
		 * is, its wall perhaps turned other than the walls assumed: the map verifies some
		 * of what that reads (docs/RESULTS.md, session 26).
		 */
		const bool readFirstAsIs = !onAssumedWalls || turned != WallSide::kHeadOn;
		if (readFirstAsIs)
			readAsIs();
		/* No wall under the window in the depth frame: the walls assumed instead, the best read kept (accepted over near misses). */
		if (onAssumedWalls &&
		    rectifier_->forEachAssumedCrop(gray, p, turned, [&](const cv::Mat &assumed) {
				if (config_.skip_without_text_line && rectifier_->lastWithoutLine())
					return;
				const Decoded a = decodeCrop(assumed, true);
				const int rankA = readingRank(a), rankD = readingRank(d);
				if (rankA == 0 || rankA < rankD || (rankA == rankD && a.score <= d.score))
					return;
				d = a;
				quadOf(d, box, assumed, true, quad);
			}) == 0 && !readFirstAsIs)
			/*
			 * No head-on wall fits the window: read as it is after all. (One that fits
			 * but shows no line of text is not: a frontal crop without one holds no
			 * word, as on a wall from depth.)
			 */
			readAsIs();
#else
		readAsIs();
#endif
		if (d.word < 0 && !d.near_miss)
			continue;
		const bool nearMiss = d.word < 0;
#ifdef WAYWORD_HAVE_RECTIFIER
		if (hiddenWhereLongerGoesOn(nearMiss ? d.best : d.word, quad)) {
			occluded_ += nearMiss ? 0 : 1;
			continue;
		}
#endif
		const cv::Rect found = boundsOf(quad);
		/*
		 * A word at the frame's edge may run on beyond it: what is read may be part of it,
		 * and its centre is off. A near miss must keep its own width from the side edges:
		 * a word the edge cuts scores low for it, and so often reads as a shorter word, or
		 * as itself, on the letters left (ALL on the AL of a cut ALL, PROPOSITION on
		 * PROPOSIT: on the default session most wrong near misses the map verified).
		 */
		const int margin = config_.frame_margin;
		const int side = nearMiss && margin > 0 ? std::max(margin, found.width) : margin;
		if (margin > 0 && (found.x < side || found.y < margin || found.x + found.width > gray.cols - side || found.y + found.height > gray.rows - margin)) {
			cutByFrame_ += nearMiss ? 0 : 1;
			continue;
		}
		/* Too few pixels a letter to place the word: not accepted, nor handed to the map (which would verify it at the same place). */
		if (!nearMiss && static_cast<float>(found.width) < config_.min_letter_px * static_cast<float>(lexicon()[static_cast<std::size_t>(d.word)].size())) {
			++tooNarrow_;
			continue;
		}
		if (nearMiss) {
			keepNearMiss(d.best, d.score, quad);
			continue;
		}
		/* One detection per word and place: a better-scored overlapping one replaces it. */
		if (mergeInto({detections_.data(), count_}, d.word, d.score, quad))
			continue;
		if (count_ == detections_.size()) {
			++dropped_;
			continue;
		}
		Detection &det = detections_[count_++];
		det.word = d.word;
		det.score = d.score;
		det.quad = quad;
	}
	if (config_.drop_inside_longer) {
		const std::size_t kept = dropWordsInsideLonger({detections_.data(), count_}, lexicon(), insideScratch_);
		insideLonger_ += count_ - kept;
		count_ = kept;
	}
	dropNearMissesOnDetections();
}

void TextSpotter::keepNearMiss(int word, float score, const std::array<float, 8> &quad)
{
	if (nearMisses_.empty())
		return;
	if (mergeInto({nearMisses_.data(), nearMissCount_}, word, score, quad))
		return;
	/* Full: the lowest scored gives way to a better one. */
	if (nearMissCount_ == nearMisses_.size()) {
		Detection *lowest = &nearMisses_[0];
		for (Detection &n : nearMisses_)
			if (n.score < lowest->score)
				lowest = &n;
		++nearMissesDropped_;
		if (lowest->score >= score)
			return;
		*lowest = Detection{word, score, quad};
		return;
	}
	nearMisses_[nearMissCount_++] = Detection{word, score, quad};
}

void TextSpotter::dropNearMissesOnDetections()
{
	/* Where a word was accepted, a near miss overlapping it by half is a poorer reading of that place. */
	std::size_t kept = 0;
	for (std::size_t i = 0; i < nearMissCount_; ++i) {
		const cv::Rect box = boundsOf(nearMisses_[i].quad);
		bool covered = false;
		for (std::size_t k = 0; k < count_ && !covered; ++k)
			covered = 2.0 * static_cast<double>((boundsOf(detections_[k].quad) & box).area()) >= static_cast<double>(box.area());
		if (!covered)
			nearMisses_[kept++] = nearMisses_[i];
	}
	nearMissCount_ = kept;
}

std::size_t dropWordsInsideLonger(std::span<Detection> detections, const std::vector<std::string> &lexicon, std::span<std::uint8_t> inside)
{
	/* One place holds one word: a word mostly inside a longer one's quad is part of it (MEN inside CONTINENT). */
	const auto letters = [&](const Detection &d) {
		return d.word >= 0 && static_cast<std::size_t>(d.word) < lexicon.size() ? lexicon[static_cast<std::size_t>(d.word)].size() : 0;
	};
	const std::size_t count = std::min(detections.size(), inside.size());
	for (std::size_t i = 0; i < count; ++i) {
		const cv::Rect inner = boundsOf(detections[i].quad);
		bool within = false;
		for (std::size_t k = 0; k < count && !within; ++k)
			within = k != i && letters(detections[k]) > letters(detections[i]) &&
				 static_cast<double>((boundsOf(detections[k].quad) & inner).area()) >= 0.7 * static_cast<double>(inner.area());
		inside[i] = within ? 1 : 0;
	}
	std::size_t kept = 0;
	for (std::size_t i = 0; i < count; ++i)
		if (inside[i] == 0)
			detections[kept++] = detections[i];
	/* Past the scratch's size: kept unchecked (the spotter's scratch holds all it keeps). */
	for (std::size_t i = count; i < detections.size(); ++i)
		detections[kept++] = detections[i];
	return kept;
}

#ifdef WAYWORD_HAVE_TESSERACT
Status TextSpotter::useTesseract(const TesseractConfig &config)
{
	Expected<std::unique_ptr<TesseractDecoder>> created = TesseractDecoder::create(lexicon(), config);
	if (!created)
		return created.status();
	tesseract_ = std::move(*created);
	return Status::ok();
}
#endif

Expected<std::vector<std::string>> readLexicon(const std::string &path)
{
	std::ifstream in(path);
	if (!in)
		return makeError(StatusCode::kNotFound, path, ": cannot open the lexicon");
	std::vector<std::string> words;
	int number = 0;
	for (std::string raw; std::getline(in, raw);) {
		++number;
		const std::string line = trimmed(raw);
		if (line.empty() || line[0] == '#')
			continue;
		switch (entryProblem(line, words)) {
		case EntryProblem::kNonPrintable:
			return makeError(StatusCode::kParseError, path, ":", number, ": a lexicon entry holds a non-printable character");
		case EntryProblem::kListedTwice:
			return makeError(StatusCode::kParseError, path, ":", number, ": '", line, "' is listed twice");
		case EntryProblem::kNone:
			break;
		}
		words.push_back(line);
	}
	if (words.empty())
		return makeError(StatusCode::kParseError, path, ": the lexicon holds no word");
	return words;
}

Status parseWordList(const std::string &text, std::vector<std::string> &words)
{
	words.clear();
	if (std::all_of(text.begin(), text.end(), blank))
		return Status::ok();
	std::size_t item = 0;
	for (std::size_t start = 0; start <= text.size(); ++item) {
		const std::size_t comma = std::min(text.find(',', start), text.size());
		const std::string word = trimmed(std::string_view(text).substr(start, comma - start));
		if (word.empty())
			return makeError(StatusCode::kInvalidArgument, "item ", item + 1, " of '", text, "' is empty");
		switch (entryProblem(word, words)) {
		case EntryProblem::kNonPrintable:
			return makeError(StatusCode::kInvalidArgument, "item ", item + 1, " of the word list holds a non-printable character");
		case EntryProblem::kListedTwice:
			return makeError(StatusCode::kInvalidArgument, "'", word, "' (item ", item + 1, ") is listed twice");
		case EntryProblem::kNone:
			break;
		}
		words.push_back(word);
		start = comma + 1;
	}
	return Status::ok();
}

} /* namespace wayword::textspot */
