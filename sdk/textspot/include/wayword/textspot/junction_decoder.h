#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/textspot/junction.h"
#include "wayword/textspot/letter_count.h"
#include "wayword/textspot/model_bank.h"
#include "wayword/textspot/placement_verifier.h"
#include "wayword/textspot/resample_taps.h"
#include "wayword/textspot/solid_columns.h"

namespace wayword::textspot {

struct DecoderConfig {
	int height = 30;          /* crops are warped to this height (the paper: 30 px) */
	int max_width = 480;      /* and at most this wide */
	float accept_score = 0.80f;  /* cosine similarity a word must reach */
	float accept_margin = 0.03f; /* over the second-best word */
	/*
	 * Words of at most short_word_letters letters must reach short_word_score: on the
	 * simulated session 3-letter words were 90 % of the false positives at 0.80.
	 */
	int short_word_letters = 3;
	float short_word_score = 0.80f;
	/*
	 * A reading refused for its score or margin alone, at or above near_miss_score and
	 * passing every other test (evidence, other words, counter-examples, the letter
	 * count), is marked a near miss (Decoded::near_miss): the spotter hands such
	 * readings on for the map to verify against the landmarks it already holds (the
	 * first paper's section F). 0: none marked. Words of at most short_word_letters
	 * letters need near_miss_short_score: a short word's window sits on part of a
	 * longer sign, or half off its own word, as easily as on it.
	 */
	float near_miss_score = 0.0f;
	float near_miss_short_score = 0.85f;
	/*
	 * A searched reading about to be marked a near miss is accepted instead where the
	 * word's learned verifier (PlacementVerifier, in the models file `wayword train`
	 * writes) scores its placement at least verifier_logit, and the word has at least
	 * verifier_min_letters letters (a trainer learns verifiers of those words alone).
	 * Needs near misses marked (near_miss_score); words without a learned verifier are
	 * left as they are. On the main job logit 3 read 0.781 against 0.777 with one
	 * walk's models and verifiers of words of four letters or more, precision 0.994
	 * (2: a little more read, less precise); verifying the three-letter words too read
	 * 0.786 at 0.993, and 0.822 at 0.983 with eight walks' (docs/RESULTS.md). false: off.
	 */
	bool verify_near_misses = true;
	float verifier_logit = 3.0f;
	int verifier_min_letters = 3;
	/*
	 * Junction pixels per letter a crop must have: nearly empty crops give sparse
	 * descriptors whose cosine with some model is 1 by accident.
	 */
	float min_junctions_per_letter = 3.0f;
	/*
	 * Rectification of foreshortened crops: a crop narrower than its word would be
	 * (a sign seen at an angle) by more than rectify_min_stretch is stretched to the
	 * nearest of these widths (in crop heights) before it is read as that word, and so
	 * is a crop learned from. On the simulated corridor most readings of side-wall
	 * signs are below half their width. Empty: every crop is read as it is.
	 */
	std::vector<float> rectify_bins = {1.6f, 2.4f, 3.6f, 5.4f, 8.0f};
	float rectify_min_stretch = 1.3f;
	/* A crop narrower than 1 / rectify_max_stretch of a word is not read as it (0: no limit). */
	float rectify_max_stretch = 3.5f;
	/*
	 * Word search in frontal crops (decode(crop, true)): a placement is refused when the
	 * search_boundary x letter width of columns beside it hold more than
	 * search_boundary_density of the junctions per column inside it (ink there means a
	 * longer word: OUR inside FOUR). A word a longer lexicon word holds is also refused
	 * where those columns fall outside the crop on the side of the longer word's other
	 * letters.
	 */
	float search_boundary = 0.35f;
	float search_boundary_density = 0.3f;
	/*
	 * A placement is also refused when more than this fraction of those columns (the
	 * ones inside the crop, where they are at least half of them) hold ink in the
	 * middle half of the crop's height, or when they run past the crop's edge and the
	 * edge column holds ink (the text runs on beyond the crop). Junctions miss a
	 * neighbouring letter's plain strokes and rounds (the N before CEIVE when SEVEN is
	 * squeezed over CONCEIVED); ink does not. 0: junctions only.
	 */
	float search_boundary_ink = 0.7f;
	/*
	 * A searched word about to be accepted is refused when its placement holds more
	 * letters than the word has (LetterCounter: pieces of ink spanning the middle of
	 * the text line): a longer word squeezed into its width, YEARS over STAIRS, ARE
	 * over CARE. Blur joins letters, it does not split them, so too few is no sign.
	 */
	bool count_letters = true;
	/*
	 * Letters are counted on Otsu's ink and again on the strokes' cores: the pixels at
	 * least this share of the way from Otsu's threshold to the ink's mean level. Bold
	 * serifs blurred into their neighbour's (the A and I of STAIRS) join at Otsu's level
	 * and part at the cores'; strokes do not part. 0: Otsu's ink only.
	 */
	float letter_core = 0.2f;
	/*
	 * Text is a crop's minority level, but a wall or door beside a sign's plate at the
	 * letters' level can outweigh the plate: the light wall left of a dark FATHERS plate
	 * made the plate the "ink", and nothing read. The polarity is decided on the columns
	 * outside solid runs as well (SolidColumns: one level over their whole height, wider
	 * than any letter), and where the two disagree by the rows that pad the text.
	 * false: the crop's minority level.
	 */
	bool column_polarity = true;
	SolidColumnRules solid_columns;
	/*
	 * A searched word is scored at its placement and again with the placement's ends
	 * moved onto the word's ink (as the detection's quad is), the better counting: the
	 * placements step a sixteenth of the word at three scales 1.25x apart, so a word's
	 * letter cells straddle its letters wherever its width falls between two scales.
	 * false: the placement only.
	 */
	bool score_on_ink = true;
	/*
	 * A searched word about to be accepted is refused where one of its counter-examples
	 * (learnCounterExample: crops a trainer saw read as the word where it is not) fits
	 * its placement at least as well as its models do. false: they are kept but unused.
	 */
	bool counter_examples = true;
	/*
	 * Other words of the site's signs that are not landmarks (EXIT, STAIRS, ...): their
	 * models are rendered like the lexicon's, and a lexicon word about to be accepted
	 * is refused when one of them reads better on the same crop, or within
	 * accept_margin of it, as another lexicon word would refuse it (Decoded::other_word).
	 * A word not in the lexicon otherwise reads as the nearest one that is (STAIRS as
	 * YEARS). Scored only then, so they cost little time.
	 */
	std::vector<std::string> other_words;
	/*
	 * Widths a word is slid along a frontal crop at, in multiples of its nominal width
	 * (the letter metrics' advances at the text's height). The advances are about em
	 * units while the crop's text height is the cap height (0.72 em), so words run
	 * about 1.4 times the nominal width, less in condensed faces, more in bold ones:
	 * on the simulated corridor these three scales read 0.75 of the words seen at
	 * more than half their width, {0.88, 1, 1.14} 0.43 and {1.2, 1.4, 1.65} 0.68.
	 */
	std::vector<float> search_scales = {1.0f, 1.25f, 1.56f};
	/*
	 * Words of at least this many letters are also slid at the geometric mean of each
	 * two neighbouring scales (0: never). A quarter of a long word's width is two
	 * letters or more: between two scales it is either cut, which the boundary test
	 * refuses, or takes in the wall beside its plate (PROPOSITION, never read on two
	 * simulated walks, fitted neither 1.25 nor 1.56 of its width).
	 */
	int fine_search_letters = 7;
	/*
	 * How many scales, evenly spaced in ratio, a long word is also slid at between two
	 * neighbouring ones: two make steps of 1.077 (under one letter of eleven), where
	 * one (the geometric mean, 1.118) still cut PROPOSITION or took in its wall on
	 * another walk.
	 */
	int fine_search_steps = 2;
	/*
	 * A searched crop is scored against every model of only the words whose mean
	 * model fits its placement best, this many of them: the nearest-model search is
	 * the decoder's cost, growing with the models learned (several training walks make
	 * thousands), and a word whose mean fits far worse than others' is not the one
	 * read. The margin over the second word can only grow where the second-best was
	 * left out (on five walks with 5000 models, four words read what all 25 do within
	 * two detections). 0: every lexicon word.
	 */
	int shortlist_words = 4;
	/* Models learned per word at most (learn() beyond it is refused): decoding cost grows with them. */
	int max_models_per_word = 256;
	JunctionParams jbp = {16, 3, 5, 128, 4, true}; /* on the binarised crop: any change is an edge */
	/*
	 * TrueType faces the word models are rendered in (file names under
	 * /usr/share/fonts/truetype/{liberation2,dejavu}); without OpenCV's freetype
	 * module, OpenCV's Hershey faces are used instead (much less like sign faces).
	 */
	std::vector<std::string> fonts = {"LiberationSans-Regular", "LiberationSans-Bold", "DejaVuSans", "DejaVuSans-Bold",
					  "DejaVuSansCondensed", "DejaVuSansCondensed-Bold", "LiberationSerif-Bold", "DejaVuSerif"};
	std::vector<int> render_heights = {14, 22, 40}; /* small renderings look like distant, blurred signs */
};

struct Decoded {
	int word = -1;        /* index into the lexicon; -1 when rejected */
	int best = -1;        /* the best word even when rejected (for tuning and debugging) */
	float score = 0.0f;   /* cosine similarity with the word's model */
	float margin = 0.0f;  /* over the second-best word */
	bool other_word = false; /* refused: one of config.other_words read better */
	bool too_many_letters = false; /* refused: its placement holds more letters than the word (config.count_letters) */
	bool counter_example = false;  /* refused: a counter-example of the word fits as well (config.counter_examples) */
	bool near_miss = false;        /* refused for its score or margin alone, at or above config.near_miss_score: `best` is the word */
	bool verified = false;         /* accepted: a near miss its word's verifier passed (config.verify_near_misses) */
	/* Where the word was found along the crop (a searched decode), as fractions of its width; else 0 and 1. */
	float from = 0.0f, to = 1.0f;
	int second = -1;           /* the second-best word scored (-1: none) and its score: how near another reading came */
	float second_score = 0.0f;
};

/*
 * JunctionDecoder: the paper's junction decoder. A crop is warped to 30 px height
 * and binarised (Otsu); every pixel's JBP is computed; for a candidate word of n
 * letters the crop is cut into n letter cells by the word's letter widths and each
 * cell is described by a 2 x 3 grid of junction counts and a histogram of the 3 x 4 x
 * 4 junction classes (segments, vertical and horizontal pointing). The descriptor is
 * compared (cosine) with that word's models, learned from the word rendered in
 * several fonts at start-up and, optionally, from labelled crops. The best word wins
 * when its score and its margin over the second pass the thresholds: rejection is
 * tuned for precision, as the paper asks.
 *
 * Memory: scratch images and tables sized from the configuration at construction; a
 * word's models in a ModelBank. Learning and loading models allocate; the first decode
 * after them lays the changed banks out for scoring (allocates once); decoding after
 * that allocates nothing.
 * Thread contract: thread-bound. Ownership: owns its models and scratch images.
 */
class JunctionDecoder
{
public:
	JunctionDecoder(const std::vector<std::string> &lexicon, const DecoderConfig &config = {});

	/*
	 * Adds a model of `word` (lexicon index) from a labelled grey crop. With `search`
	 * the crop may hold more than the word (a rectified, widened window): the model
	 * is taken where the word's present models fit it best. `keep`, when given, sees
	 * that place (fractions of the crop's width, from and to) and may refuse it: a
	 * trainer that knows where the word truly is refuses a place that cuts it, or the
	 * model would teach the decoder to read part of a word as the whole (FOUR on a
	 * FOU the frame's edge cuts). A refused place is kFailedPrecondition.
	 */
	Status learn(const cv::Mat &crop, int word, bool search = false, const std::function<bool(float from, float to)> &keep = {});
	/*
	 * Adds a counter-example of `word` (lexicon index): a searched crop that reads as
	 * the word where the word is not, taken where the word's models place it. A
	 * trainer learns these from its walk's false readings: signs not in the lexicon
	 * (STAIRS read as YEARS, its serifs joined so no letter count tells them apart),
	 * words cut by the frame or a nearer surface (FOU of FOUR). Models learned from
	 * crops of the site lift such readings as much as true ones; a word nearest to a
	 * counter-example is not accepted (config.counter_examples).
	 */
	Status learnCounterExample(const cv::Mat &crop, int word);
	/*
	 * Writes every model to a text file (a header, then 'WORD n v1 .. vn' per model;
	 * with learnedOnly, not those rendered at construction, which any decoder renders;
	 * counter-examples as '!WORD n v1 .. vn'; a word's verifier as '?WORD n bias w1 ..
	 * w(n-1)', n = PlacementVerifier::kFeatures + 1, and its sign reader as '@WORD n
	 * bias w1 .. w(n-1)'),
	 * and reads such a file back, adding its models to those there are. Reading
	 * checks each line: a word not in the lexicon, a length that does not fit the
	 * word, a non-finite value is an error naming the file and line. A word whose
	 * models (or counter-examples) then number more than config.max_models_per_word
	 * keeps those that stand in best for all (ModelBank::condense, the rendered ones
	 * always among them); the others are counted (modelsDroppedAtLoad). Past
	 * heldAtLoad(cap) models (four times the cap, bounded) a word's lines are not held
	 * at all, so that a huge file can neither stall the start nor exhaust memory:
	 * those are counted too.
	 */
	Status saveModels(const std::string &path, bool learnedOnly = false) const;
	Status loadModels(const std::string &path);
	/* Drops every model, the verifier's and sign readers' too (e.g. the rendered ones, before loading learned ones). */
	void clearModels();
	/*
	 * Keeps at most `learned` learned models (besides the rendered ones) and `learned`
	 * counter-examples a word: those that stand in best for the rest
	 * (ModelBank::condense). Returns how many went. Several walks' views repeat one
	 * another; a trainer condenses them so that decoding costs what fewer walks' do.
	 */
	std::size_t condenseModels(int learned);
	/*
	 * Reads a grey crop of one word. With `search` the crop is a frontal view (a
	 * rectified window, widened) that holds the word somewhere: each lexicon word is
	 * slid along it at its own width (three scales), placed where its mean model fits
	 * best, and scored there against all its models. A window that frames only part
	 * of a word, or spills over a neighbour, then still reads the word.
	 */
	Decoded decode(const cv::Mat &crop, bool search = false);

	const std::vector<std::string> &lexicon() const { return lexicon_; }
	/* The index learn() takes for a word: its lexicon index, or one past the lexicon for config.other_words; -1 for neither. */
	int wordIndex(const std::string &word) const;
	/* A longer word (lexicon or other) holds `word` with letters before it / after it (F before OUR in FOUR). */
	bool continuesBefore(int word) const { return continuesLeft_[static_cast<std::size_t>(word)]; }
	bool continuesAfter(int word) const { return continuesRight_[static_cast<std::size_t>(word)]; }
	int modelCount(int word) const { return static_cast<int>(models_[static_cast<std::size_t>(word)].size()); }
	int counterExampleCount(int word) const { return static_cast<int>(counterExamples_[static_cast<std::size_t>(word)].size()); }
	/*
	 * A word's models held while a file loads, before condensing: four times
	 * max_models_per_word, but no more than 2048 past it, and none past a cap of 2048
	 * or more. Condensing keeps an n x n table of floats: 4 MB at the default cap of
	 * 256, 67 MB at most (a cap just under 2048).
	 */
	static std::size_t heldAtLoad(int cap);
	/* Models (and counter-examples) of the files loaded that were not kept: their word had more than max_models_per_word (loadModels). */
	std::uint64_t modelsDroppedAtLoad() const { return modelsDroppedAtLoad_; }
	/* The learned second opinion on near misses (config.verify_near_misses): a trainer fits it, loadModels() fills it. */
	PlacementVerifier &verifier() { return verifier_; }
	const PlacementVerifier &verifier() const { return verifier_; }
	/*
	 * The sign readers (SignReader): a word's logistic regression on the gradients of a
	 * quad predicted for it, learned from labelled quads by a trainer and kept in the
	 * models file beside the decoder's own models; the decoder does not use them.
	 */
	PlacementVerifier &signReaders() { return signReaders_; }
	const PlacementVerifier &signReaders() const { return signReaders_; }
	/* A lexicon word long enough to be verified (config.verifier_min_letters): a trainer learns verifiers of these alone. */
	bool verifiable(int word) const;
	/* Near misses accepted because their word's verifier passed them. */
	std::uint64_t acceptedByVerifier() const { return acceptedByVerifier_; }
	/* Searched readings refused because a counter-example of the word fit as well (config.counter_examples). */
	std::uint64_t refusedByCounterExample() const { return refusedByCounterExample_; }
	/* Searched readings refused because their placement held more letters than the word, or cut one (config.count_letters). */
	std::uint64_t refusedByLetterCount() const { return refusedByLetterCount_; }
	/* Faces the models were rendered in ("hershey" when TrueType was not available). */
	const std::vector<std::string> &renderedFaces() const { return faces_; }

private:
	static constexpr int kCellFeatures = 6 + 48;
	static constexpr std::size_t kColumnFeatures = 3 + 48; /* per column: junctions per third of the height, per class */
	/* v2: foreshortened crops are rectified before they are described (v1 models do not fit). */
	static constexpr const char *kModelsHeader = "# wayword junction decoder models v2";
	using Descriptor = std::vector<float>;

	/* Takes a crop (grey view, native width at the normalised height); false when unusable. */
	bool load(const cv::Mat &crop);
	/* The width a word is read at: the native one, a rectified one for a foreshortened crop, 0: not at all. */
	int widthFor(int word) const;
	/* The loaded crop binarised at the normalised height and `width`, with per-pixel junction classes. */
	void prepareAt(int width);
	Descriptor describe(int word) const;
	void describeInto(int word, float *out) const;
	/* The word's descriptor over columns [from, to) of the prepared crop (describeInto: the whole crop). */
	void describeRange(int word, int from, int to, float *out) const;
	/* The lexicon followed by the other words that are not in it. */
	static std::vector<std::string> withOtherWords(const std::vector<std::string> &lexicon, const std::vector<std::string> &other);
	/* The raw (unnormalised) features of the letter cell over columns [x0, x1). */
	void letterCell(int x0, int x1, float *cell) const;
	/* perCell(letter, x0, x1) for each letter cell of the word placed over [from, to). */
	template<typename PerCell>
	void forEachLetter(int word, int from, int to, PerCell perCell) const;
	/* The cosine of describeRange(word, from, to) with a unit-length model, computed cell by cell (the word search's inner loop). */
	float placementScore(int word, int from, int to, const float *model) const;
	void buildColumnSums();
	/* inkColumns_ from the packed ink (ink_) of the prepared crop. */
	void buildInkColumns();
	/* Columns of [from, to) (clamped to the crop) with ink in the middle half of its height. */
	int inkColumnsIn(int from, int to) const;
	/* The unit mean of a word's models, which places it in a search. */
	void updateMean(int word);
	/* Condenses the word's bank to `models` (its rendered ones kept) and its counter-examples to `counterExamples`, then its mean; returns how many went. */
	std::size_t condenseWord(std::size_t word, std::size_t models, std::size_t counterExamples);
	/* Where along the prepared crop the word fits its mean model best: [from, to). */
	bool placeWord(int word, int &from, int &to, float *fit = nullptr);
	/* Whether the search may place `word` over [x, x + span): ink, boundaries, crop edges. */
	bool placementAllowed(int word, int x, int span) const;
	/* The word's width at the normalised height, the search's scale 1. */
	float nominalWidth(int word) const;
	/* The word's score at a placement, or with its ends on the word's ink where better (config.score_on_ink); -1: no junction. */
	float searchedScore(int word, int from, int to, ModelBank *models = nullptr);
	/* Places `word` along the prepared crop and appends its descriptor there to `into` (learn, learnCounterExample); `keep` may refuse the place. */
	Status addPlaced(int word, const std::function<bool(float from, float to)> &keep, ModelBank &into);
	/* Lays out the banks that changed since the last decode (allocates only then). */
	void packModels();
	/* Junction pixels of the prepared crop in columns [from, to) (clamped). */
	int junctionsIn(int from, int to) const;
	/* The best cosine of the descriptor in scratch_ with the word's models; -1 when it holds no junction. */
	float scoreScratch(std::size_t word);
	/* The same against another bank of the word's layout (its counter-examples). */
	float scoreScratch(ModelBank &models);
	Decoded decodeSearching();
	/* The placement [from, to) of a word of `letters` letters holds more letters, or cuts one (config.count_letters). */
	bool holdsAnotherWord(int letters, int from, int to);
	/* A placed word's columns [from, to) moved onto the ink of the word it covers (at most a letter further). */
	void snapToInk(int letters, int &from, int &to) const;
	/* One of config.other_words scores above `best` on this crop (searched along the prepared crop, or each at its own width). */
	bool otherWordReadsBetter(float best, bool search);
	/* Acceptance: score, margin, short-word threshold, enough junctions. */
	Decoded verdict(int bestWord, float best, int secondWord, float second, int junctions) const;
	/* Area/linear resampling to the normalised height (once per crop), then to a width. */
	void resampleRows(const cv::Mat &src);
	void resampleColumns(cv::Mat &dst);
	/* The binarised crop into ink_, a bit a pixel. */
	void packInk(const cv::Mat &binary);
	static constexpr int kMaxCropHeight = 1080; /* taller crops are refused */
	static constexpr int kMaxCropWidth = 4096;  /* and wider ones */
	static constexpr int kMinPlacement = 8;     /* columns: the narrowest placement of a searched word */
	void learnRendered(int word);

	std::vector<std::string> lexicon_;
	std::vector<std::string> words_; /* the lexicon, then the other words (config.other_words not in it): every per-word table spans these */
	DecoderConfig config_;
	JunctionEncoder encoder_;
	std::vector<ModelBank> models_;
	std::vector<std::size_t> renderedModels_; /* per word: how many of its first models were rendered at construction */
	std::vector<ModelBank> counterExamples_; /* per lexicon word: crops read as it where it is not */
	std::uint64_t modelsDroppedAtLoad_ = 0;  /* lines of model files past max_models_per_word */
	cv::Mat gray_, normalized_, binary_, core_; /* core_: the strokes' cores of the prepared crop (config.letter_core) */
	double otsu_ = 0.0;    /* Otsu's threshold of the prepared crop */
	bool darkInk_ = false; /* its ink is darker than its background */
	std::vector<std::uint64_t> ink_; /* binary_ packed a bit a pixel inside a zero border, for JunctionEncoder::encodeInk */
	int inkMargin_ = 0, inkWordsPerRow_ = 0;
	std::vector<float> aspect_;       /* nominal width / height per word */
	std::vector<int> wordWidth_;      /* per word: the width the current crop is read at */
	std::vector<int> distinctWidths_; /* the widths to prepare for the current crop */
	struct Placed {
		int word, from, to;
		float fit; /* the mean model's cosine there */
	};
	std::vector<Placed> placed_; /* a searched crop's lexicon words where they fit best */
	int nativeWidth_ = 0;
	float narrowestScale_ = 0.0f; /* the smallest of config.search_scales (computed once: searchedScore runs per placed word) */
	std::vector<JunctionCode> codes_;  /* per pixel of the crop (segments 0: none) */
	std::vector<std::string> faces_;
	std::vector<float> scratch_; /* one descriptor of the longest word */
	std::vector<std::int32_t> columnSums_; /* (max_width + 1) x kColumnFeatures prefix sums over columns */
	std::vector<std::int32_t> columnSet_;  /* max_width: per column, the binarised crop's pixels above Otsu's level (SolidColumns) */
	std::vector<std::int32_t> inkColumns_; /* (max_width + 1) prefix sums of the columns with ink in the middle half of the height */
	std::vector<Descriptor> means_;        /* per word */
	std::vector<bool> continuesLeft_, continuesRight_; /* per word: a longer lexicon word holds it with letters before / after it */
	std::vector<float> rows_;    /* the crop resampled vertically (height x kMaxCropWidth), before the horizontal pass */
	int sourceWidth_ = 0;
	ResampleTaps rowTaps_, columnTaps_;      /* the crop's vertical taps (per crop) and horizontal ones (per width) */
	LetterCounter letters_; /* sized for the normalised height and max_width */
	std::uint64_t refusedByLetterCount_ = 0;
	std::uint64_t refusedByCounterExample_ = 0;
	PlacementVerifier verifier_; /* per lexicon word, sized for the largest crop */
	PlacementVerifier signReaders_; /* per lexicon word: models only (quads are described by a SignReader's own) */
	std::uint64_t acceptedByVerifier_ = 0;
	int width_ = 0;
};

} /* namespace wayword::textspot */
