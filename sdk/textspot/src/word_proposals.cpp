#include "wayword/textspot/word_proposals.h"

#include <algorithm>
#include <cmath>

#include "wayword/textspot/letter_metrics.h"

namespace wayword::textspot {

namespace {

/* Nominal width and narrower ones: a sign seen obliquely is foreshortened, never widened much. */
constexpr int kWidthFactorCount = 6;
constexpr float kWidthFactors[kWidthFactorCount] = {0.3f, 0.42f, 0.58f, 0.78f, 1.0f, 1.25f};

} /* namespace */

float windowOverlap(const Proposal &a, const Proposal &b)
{
	const float x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
	const float x1 = std::min(a.x + a.width, b.x + b.width), y1 = std::min(a.y + a.height, b.y + b.height);
	if (x1 <= x0 || y1 <= y0)
		return 0.0f;
	const float inter = (x1 - x0) * (y1 - y0);
	return inter / (a.width * a.height + b.width * b.height - inter);
}

std::size_t suppressNonMaxima(std::span<Proposal> candidates, float max_overlap, std::span<Proposal> kept, std::size_t &overflow)
{
	std::sort(candidates.begin(), candidates.end(), [](const Proposal &a, const Proposal &b) { return a.score > b.score; });
	std::size_t count = 0;
	overflow = 0;
	for (const Proposal &c : candidates) {
		bool suppressed = false;
		for (std::size_t k = 0; k < count && !suppressed; ++k)
			suppressed = windowOverlap(c, kept[k]) > max_overlap;
		if (suppressed)
			continue;
		if (count == kept.size())
			++overflow;
		else
			kept[count++] = c;
	}
	return count;
}

float WordProposer::aspectOf(const std::string &word)
{
	return wordAspect(word);
}

WordProposer::WordProposer(const ProposalConfig &config, const std::vector<std::string> &lexicon, int max_width,
			   int max_height, int levels)
	: config_(config), lexicon_(lexicon), levels_(std::max(1, levels))
{
	config_.cell = std::max(1, config_.cell);
	for (const std::string &word : lexicon_) {
		aspect_.push_back(aspectOf(word));
		characters_.push_back(std::max(1, static_cast<int>(word.size())));
	}
	cellEdges_.resize(static_cast<std::size_t>(characters_.empty() ? 1 : *std::max_element(characters_.begin(), characters_.end())) + 1);
	gridWidth_ = max_width / config_.cell + 2;
	gridHeight_ = max_height / config_.cell + 2;
	integral_.assign(static_cast<std::size_t>(levels_) * 3 * static_cast<std::size_t>(gridWidth_) * static_cast<std::size_t>(gridHeight_), 0);
	candidates_.resize(static_cast<std::size_t>(std::max(1, config_.max_candidates)));
	bands_.assign(static_cast<std::size_t>(gridWidth_) * static_cast<std::size_t>(gridHeight_), 0);
	rises_.assign(bands_.size(), 0);
	shapes_.resize(lexicon_.size() * kWidthFactorCount + 1);
	proposals_.resize(static_cast<std::size_t>(std::max(1, config_.max_proposals)));
}

void WordProposer::propose(std::span<const Junction> junctions, int width, int height)
{
	stats_ = ProposalStats{};
	candidateCount_ = proposalCount_ = 0;
	const int cell = config_.cell;
	usedGridWidth_ = std::min(gridWidth_, width / cell + 2);
	usedGridHeight_ = std::min(gridHeight_, height / cell + 2);
	const std::size_t plane = static_cast<std::size_t>(gridWidth_) * static_cast<std::size_t>(gridHeight_);
	for (int l = 0; l < levels_; ++l)
		for (int c = 0; c < 3; ++c) {
			std::int32_t *I = &integral_[(static_cast<std::size_t>(l) * 3 + static_cast<std::size_t>(c)) * plane];
			for (int y = 0; y < usedGridHeight_; ++y)
				std::fill_n(I + static_cast<std::size_t>(y) * static_cast<std::size_t>(gridWidth_), usedGridWidth_, 0);
		}
	/* Counts per cell (stored one cell right and down), then prefix sums. */
	for (const Junction &j : junctions) {
		const int l = std::min<int>(j.level, levels_ - 1);
		const int cx = std::clamp(static_cast<int>(j.x) / cell, 0, usedGridWidth_ - 2) + 1;
		const int cy = std::clamp(static_cast<int>(j.y) / cell, 0, usedGridHeight_ - 2) + 1;
		const std::size_t at = static_cast<std::size_t>(cy) * static_cast<std::size_t>(gridWidth_) + static_cast<std::size_t>(cx);
		std::int32_t *base = &integral_[static_cast<std::size_t>(l) * 3 * plane];
		++base[at];
		if (j.code.pointsDownOnly())
			++base[plane + at];
		if (j.code.pointsUpOnly())
			++base[2 * plane + at];
	}
	for (int l = 0; l < levels_; ++l)
		for (int c = 0; c < 3; ++c) {
			std::int32_t *I = &integral_[(static_cast<std::size_t>(l) * 3 + static_cast<std::size_t>(c)) * plane];
			for (int y = 1; y < usedGridHeight_; ++y) {
				std::int32_t row = 0;
				std::int32_t *line = I + static_cast<std::size_t>(y) * static_cast<std::size_t>(gridWidth_);
				const std::int32_t *above = line - gridWidth_;
				for (int x = 1; x < usedGridWidth_; ++x) {
					row += line[x];
					line[x] = above[x] + row;
				}
			}
		}

	const int maxX = usedGridWidth_ - 1, maxY = usedGridHeight_ - 1;
	/* Nominal width and narrower ones: a sign seen obliquely is foreshortened, never widened much. */
	const float *factors = kWidthFactors;
	for (int h = config_.min_height; h <= config_.max_height; h += std::max(1, config_.height_step)) {
		if (h > height)
			break;
		const int level = std::clamp(static_cast<int>(std::lround(std::log2(static_cast<double>(h) / config_.text_height_per_level))), 0,
					     levels_ - 1);
		const int hc = std::max(3, h / cell);
		const int stride = std::max(1, static_cast<int>(std::lround(static_cast<float>(h) * config_.stride_fraction / static_cast<float>(cell))));
		const int third = std::max(1, hc / 3);
		const int ringY = std::max(1, hc / 2);
		/* Window shapes (width in cells, characters) for this height, each tested once for all words sharing it. */
		std::size_t shapes = 0;
		for (std::size_t w = 0; w < lexicon_.size(); ++w)
			for (int f = 0; f < kWidthFactorCount; ++f) {
				const float factor = factors[f];
				const int n = characters_[w];
				const int wc = std::max(n, static_cast<int>(std::lround(aspect_[w] * factor * static_cast<float>(h) /
											     static_cast<float>(cell))));
				if (wc < maxX)
					shapes_[shapes++] = Shape{wc, n, static_cast<int>(w)};
			}
		std::sort(shapes_.begin(), shapes_.begin() + static_cast<std::ptrdiff_t>(shapes),
			  [](const Shape &a, const Shape &b) { return a.width != b.width ? a.width < b.width : a.characters < b.characters; });
		/* Every shape of this height scans the same bands of rows: their column counts once, for all of them. */
		{
			const std::size_t gw = static_cast<std::size_t>(gridWidth_);
			const std::int32_t *allRows = &integral_[static_cast<std::size_t>(level) * 3 * plane];
			for (int y0 = 0, band = 0; y0 + hc <= maxY; y0 += stride, ++band) {
				const std::int32_t *top = allRows + static_cast<std::size_t>(y0) * gw, *bottom = allRows + static_cast<std::size_t>(y0 + hc) * gw;
				std::int32_t *columns = &bands_[static_cast<std::size_t>(band) * gw];
				for (int x = 0; x <= maxX; ++x)
					columns[x] = bottom[x] - top[x];
				/* rise[x]: the first column after x where the count grows (maxX + 1: none). */
				std::int32_t *rise = &rises_[static_cast<std::size_t>(band) * gw];
				for (int x = maxX, next = maxX + 1; x >= 0; --x) {
					rise[x] = next;
					if (x > 0 && columns[x] > columns[x - 1])
						next = x;
				}
			}
		}
		for (std::size_t s = 0; s < shapes; ++s) {
			if (s > 0 && shapes_[s].width == shapes_[s - 1].width && shapes_[s].characters == shapes_[s - 1].characters)
				continue;
			const int n = shapes_[s].characters;
			const int wc = shapes_[s].width;
			const std::size_t w = static_cast<std::size_t>(shapes_[s].word);
			const int minAll = static_cast<int>(std::ceil(config_.min_junctions_per_char * static_cast<float>(n)));
			/* The character cells' edges within the window, in cells from its left edge. */
			for (int c = 0; c <= n; ++c)
				cellEdges_[static_cast<std::size_t>(c)] = c * wc / n;
			const int minOriented = static_cast<int>(std::ceil(config_.min_oriented_per_char * static_cast<float>(n)));
			{
				/* Integral-image rows of this level, by channel: the window tests read them directly. */
				const std::size_t gw = static_cast<std::size_t>(gridWidth_);
				const std::int32_t *allRows = &integral_[static_cast<std::size_t>(level) * 3 * plane];
				const std::int32_t *downRows = allRows + plane, *upRows = allRows + 2 * plane;
				auto box = [gw](const std::int32_t *rows, int x0, int ya, int x1, int yb) {
					const std::int32_t *top = rows + static_cast<std::size_t>(ya) * gw, *bottom = rows + static_cast<std::size_t>(yb) * gw;
					return bottom[x1] - bottom[x0] - top[x1] + top[x0];
				};
				for (int y0 = 0, band = 0; y0 + hc <= maxY; y0 += stride, ++band) {
					const int y1 = y0 + hc;
					const std::int32_t *columns = &bands_[static_cast<std::size_t>(band) * gw];
					/* The whole band first: nothing to find in an empty row of windows. */
					if (columns[maxX] - columns[0] < minAll)
						continue;
					stats_.windows += static_cast<std::uint64_t>(wc <= maxX ? (maxX - wc) / stride + 1 : 0);
					const std::int32_t *rise = &rises_[static_cast<std::size_t>(band) * gw];
					for (int x0 = 0; x0 + wc <= maxX; x0 += stride) {
						const int x1 = x0 + wc;
						const int all = columns[x1] - columns[x0];
						if (all < minAll && !config_.skip_sparse)
							continue;
						if (all < minAll) {
							/*
							 * Too few junctions: so are all windows until the right edge reaches
							 * the column where the count passes this one's left edge's by minAll
							 * (the counts only grow). Step there, over the rises between.
							 */
							const std::int32_t target = columns[x0] + minAll;
							int reach = x1;
							while (reach <= maxX && columns[reach] < target)
								reach = rise[reach];
							if (reach > maxX)
								break;
							/* To the last window short of it (the loop steps once more): the strides that leave x0 + stride + wc short of reach. */
							if (const int gap = reach - stride - wc - x0; gap > 0)
								x0 += (gap + stride - 1) / stride * stride;
							continue;
						}
						++stats_.passed_count;
						const int down = box(downRows, x0, y0, x1, y0 + third);
						const int up = box(upRows, x0, y1 - third, x1, y1);
						if (down < minOriented || up < minOriented)
							continue;
						++stats_.passed_oriented;
						int cellsOk = 0;
						const int half = y0 + hc / 2;
						for (int c = 0; c < n; ++c) {
							const int cx0 = x0 + cellEdges_[static_cast<std::size_t>(c)], cx1 = x0 + cellEdges_[static_cast<std::size_t>(c) + 1];
							if (cx1 <= cx0)
								continue;
							if (box(downRows, cx0, y0, cx1, half) + box(upRows, cx0, half, cx1, y1) > 0)
								++cellsOk;
						}
						if (static_cast<float>(cellsOk) < config_.min_character_fraction * static_cast<float>(n))
							continue;
						const int rx0 = std::max(0, x0 - ringY), rx1 = std::min(maxX, x1 + ringY);
						const int ry0 = std::max(0, y0 - ringY), ry1 = std::min(maxY, y1 + ringY);
						const int outside = box(allRows, rx0, ry0, rx1, ry1) - all;
						if (static_cast<float>(outside) > config_.max_outside_ratio * static_cast<float>(all))
							continue;
						if (candidateCount_ == candidates_.size()) {
							++stats_.dropped_candidates;
							continue;
						}
						Proposal &p = candidates_[candidateCount_++];
						p.x = static_cast<float>(x0 * cell);
						p.y = static_cast<float>(y0 * cell);
						p.width = static_cast<float>(wc * cell);
						p.height = static_cast<float>(hc * cell);
						p.word = static_cast<int>(w);
						p.score = static_cast<float>(down + up) / static_cast<float>(all + outside) *
							  static_cast<float>(cellsOk) / static_cast<float>(n);
					}
				}
			}
		}
	}
	stats_.candidates = candidateCount_;

	/* Greedy non-maximum suppression across words: the best-supported window of a region wins. */
	std::size_t overflow = 0;
	proposalCount_ = suppressNonMaxima({candidates_.data(), candidateCount_}, config_.nms_overlap, proposals_, overflow);
	stats_.proposals = proposalCount_;
}

} /* namespace wayword::textspot */
