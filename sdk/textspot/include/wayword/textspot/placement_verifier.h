#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/textspot/resample_taps.h"

namespace wayword::textspot {

/*
 * PlacementVerifier: a second opinion, learned from a walk, on where the junction
 * decoder placed a word. Junctions are read off a binarised crop, and a blurred,
 * foreshortened view of a few pixels a letter binarises into blobs whose junctions
 * fit no model well: the decoder then refuses its own best word for the score alone
 * (a near miss). The grey levels still hold the letters' strokes. The verifier
 * resamples the placed columns of the crop to kRows x kCols and describes them by the
 * orientations of their grey-level gradients (unsigned, so a dark or a light text
 * reads the same: a histogram of oriented gradients, kBins bins in kCell-pixel cells,
 * each 2 x 2 block of cells normalised, clipped at 0.2 and normalised again), then
 * scores that with a logistic regression of the word (a logit: > 0 says the word is
 * there). `wayword train` learns one a word (VerifierTrainer) from the readings whose
 * best word is that word, at its placement: true where the walk's labels hold the word
 * there, false where they hold none of it.
 *
 * Memory: buffers sized at construction for crops of at most max_rows x max_cols;
 * describe(), describeQuad() and logit() allocate nothing; setModel() allocates (a loading path).
 * Thread contract: thread-bound. Ownership: owns its buffers and weights; describe()
 * reads the crop for the length of the call.
 */
class PlacementVerifier
{
public:
	static constexpr int kRows = 24, kCols = 96, kCell = 6, kBins = 9;
	static constexpr int kCellRows = kRows / kCell, kCellCols = kCols / kCell;
	static constexpr int kBlockRows = kCellRows - 1, kBlockCols = kCellCols - 1; /* 2 x 2 cells, a cell apart */
	static constexpr std::size_t kBlockFeatures = 4 * kBins;
	static constexpr std::size_t kFeatures = static_cast<std::size_t>(kBlockRows) * kBlockCols * kBlockFeatures; /* 1620 */

	PlacementVerifier(std::size_t words, int max_rows, int max_cols);

	/*
	 * Describes columns [from, to) (fractions of the width) of an 8-bit grey crop into
	 * features(); false (features() unchanged) for an empty placement or a crop larger
	 * than the buffers.
	 */
	bool describe(const cv::Mat &gray, float from, float to);
	/*
	 * Describes the image inside `quad` (u0 v0 .. u3 v3: top-left, top-right,
	 * bottom-right, bottom-left, as Detection::quad) of an 8-bit grey frame, sampled
	 * onto the kRows x kCols placement through the quad's perspective map (each cell
	 * the mean of up to 2 x 2 bilinear samples, so a large quad aliases little). With
	 * `columns` under kCols only that many columns are sampled and then stretched to
	 * kCols: the quad's detail across as a view showing it that many pixels wide would
	 * hold (a trainer's grazing views from frontal ones). false (features() unchanged)
	 * for a quad with a corner off the frame or sides under a pixel.
	 */
	bool describeQuad(const cv::Mat &gray, const std::array<float, 8> &quad, int columns = kCols);
	std::span<const float> features() const { return features_; }

	bool hasModel(int word) const;
	/* The word's logit for the last features described (hasModel(word) first). */
	float logit(int word) const;
	/* Sets a word's model: a bias and kFeatures finite weights, else an error (the model is then unchanged). */
	Status setModel(int word, float bias, std::span<const float> weights);
	float bias(int word) const { return bias_[static_cast<std::size_t>(word)]; }
	std::span<const float> weights(int word) const { return weights_[static_cast<std::size_t>(word)]; }
	std::size_t words() const { return weights_.size(); }
	/* Words with a model. */
	std::size_t models() const;
	void clear();

private:
	void gradients();

	int maxRows_, maxCols_;
	ResampleTaps rowTaps_, columnTaps_;
	std::vector<float> rows_;   /* max_cols: one row of the crop resampled vertically */
	std::vector<float> placed_; /* kRows x kCols */
	std::vector<float> narrow_; /* kRows x kCols: describeQuad()'s columns before they are stretched */
	std::vector<float> cells_;  /* kCellRows x kCellCols x kBins */
	std::vector<float> features_;
	std::vector<std::vector<float>> weights_; /* per word: kFeatures, or empty without a model */
	std::vector<float> bias_;
};

} /* namespace wayword::textspot */
