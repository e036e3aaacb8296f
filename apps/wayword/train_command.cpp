// wayword train: junction-decoder models learned from walks, labelled by their ground
// truth (words.txt) or by the map a run of the pipeline made of them (run_labels.h).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "commands.h"
#include "run_labels.h"
#include "wayword/hal/replay_dataset.h"
#ifdef WAYWORD_HAVE_PIPELINE
#include "wayword/pipeline/pipeline_config.h"
#include "wayword/pipeline/replay_rectifier.h"
#endif
#include "wayword/textspot/letter_metrics.h"
#include "wayword/textspot/placement_check.h"
#include "wayword/textspot/sign_reader.h"
#include "wayword/textspot/text_spotter.h"
#include "wayword/textspot/verifier_training.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kTrainOptions = {
	{"out", "FILE", "write the decoder models here (required; load them with --models or spotter.models)"},
	{"every", "K", "train on every K-th frame (default 2)"},
	{"frames", "N", "at most N frames of each session (default: all)"},
	{"per-word", "N", "models (and counter-examples) learned per lexicon word from each session at most (default 48)"},
	{"max-models", "N", "models (and counter-examples) kept per lexicon word in the end, those that stand in best for all learned (default 128; 0: all)"},
	{"no-rendered", nullptr, "leave out the models rendered from TrueType faces"},
	{"squeeze", "F,...", "also learn each rectified crop squeezed to each share F of its width and stretched back, as a grazing view reads after rectification (default 0.25; none: off)"},
	{"squeeze-letters", "N", "squeeze the crops of words of at least N letters only (default 4: squeezed, shorter words pass for textures)"},
	{"no-rectify", nullptr, "learn the windows as they are, not rectified onto their wall (for spotter.rectify 0)"},
	{"exposure-ms", "MS", "the camera's exposure: each frame's crops are deconvolved for the motion blur its VIO shows over it, as the pipeline decodes them (default 12, spotter.deblur_exposure_ms; 0: off)"},
	{"no-counter-examples", nullptr, "skip the second pass, which learns the walk's false readings as counter-examples"},
	{"no-verifier", nullptr, "skip the third pass, which learns each word's verifier of the decoder's near misses (spotter.verify_near_misses)"},
	{"no-sign-reader", nullptr, "skip the fourth pass, which learns each word's sign reader from its labelled quads (tracker.enabled)"},
	{"labels", "RUN_DIRS", "comma-separated `wayword run` output directories, one per session in order: the readings their map kept are the labels, instead of words.txt (a site without ground truth)"},
	{"min-readings", "N", "with --labels: readings of landmarks read fewer times are not labels (default 3; two readings may be a misread plate)"},
	{"help", nullptr, "show this help"},
};

#ifdef WAYWORD_HAVE_PIPELINE
using Wall = textspot::WallRectifier;
#else
/* Without the pipeline (and its depth rectifier) windows are learned as they are. */
struct Wall {};
#endif

/* How much of each session is learned from. */
struct Walk {
	std::size_t step = 2;   /* every step-th frame */
	long max_frames = 0;    /* of each session */
	int cap = 48;           /* models, and counter-examples, per word and session */
	bool rectify = true;    /* onto the wall the depth frame shows (or the walls the pipeline assumes) */
	std::vector<float> squeeze{0.25f}; /* each rectified crop also learned squeezed to each of these shares of its width and stretched back */
	int squeeze_letters = 4; /* of words this long at least: squeezed, shorter ones pass for textures */
	double exposure = 0.0;   /* s: crops deconvolved for the motion blur over it (0: not) */
};

/* One frame being learned from: its image, its wall (null where there is none) and the labels at its time. */
struct LabelledFrame {
	const cv::Mat &gray;
	Wall *wall;
	std::span<const hal::WordTruth> words;
	long number; /* frames of this session walked so far, this one included */
};

/*
 * Spots each walked frame of a session and hands it with its labels to perFrame. Both
 * passes walk a session through here, so the second reads exactly the frames the
 * first learned from. An unreadable or oversized frame stops the walk with an error
 * naming it: a model set learned from part of a walk would be silently weaker.
 */
template <typename PerFrame>
Status walkSession(const hal::ReplayDataset &dataset, const std::vector<hal::WordTruth> &labels, const Walk &walk,
		   textspot::TextSpotter &spotter, PerFrame perFrame)
{
#ifdef WAYWORD_HAVE_PIPELINE
	/* Windows are learned as the pipeline decodes them: onto the depth frame's wall, or the walls it assumes where that shows none. */
	pipeline::ReplayRectifier walls(dataset, walk.rectify, pipeline::rectifierConfigOf(pipeline::PipelineConfig{}));
#endif
	const auto &rgb = dataset.rgb();
	std::size_t nextLabel = 0;
	long number = 0;
#ifdef WAYWORD_HAVE_PIPELINE
	/* The pipeline proposes on the frame as it came and decodes it deconvolved for its motion blur: so are the crops learned. */
	textspot::MotionDeblur deblur(dataset.calibration().rgb.width);
	cv::Mat deblurred;
#endif
	for (std::size_t i = 0; i < rgb.size() && number < walk.max_frames; i += walk.step) {
		cv::Mat gray = cv::imread(dataset.imagePath(rgb[i]), cv::IMREAD_GRAYSCALE);
#ifdef WAYWORD_HAVE_PIPELINE
		Wall *wall = walls.at(rgb[i].timestamp);
		/* Only the windows: the passes read them with the decoder being trained. */
		const bool spotted = !gray.empty() && spotter.propose(gray, wall);
		const Eigen::Vector2d streak = pipeline::replayMotionStreak(dataset, rgb[i].timestamp, walk.exposure);
		deblur.setStreak(static_cast<float>(streak.x()), static_cast<float>(streak.y()));
		if (spotted && deblur.apply(gray, deblurred))
			gray = deblurred;
#else
		Wall *wall = nullptr;
		const bool spotted = !gray.empty() && spotter.propose(gray);
#endif
		if (!spotted)
			return makeError(StatusCode::kInvalidArgument, dataset.imagePath(rgb[i]), ": cannot read, or larger than 1280x720");
		while (nextLabel < labels.size() && labels[nextLabel].timestamp < rgb[i].timestamp)
			++nextLabel;
		std::size_t count = 0;
		while (nextLabel + count < labels.size() && labels[nextLabel + count].timestamp == rgb[i].timestamp)
			++count;
		perFrame(LabelledFrame{gray, wall, std::span<const hal::WordTruth>(labels).subspan(nextLabel, count), ++number});
	}
	return Status::ok();
}

/* A proposal window's overlap with a true word's quad (IoU of their boxes). */
float overlap(const textspot::Proposal &p, const std::array<double, 8> &q)
{
	const double x0 = p.x, y0 = p.y, x1 = x0 + static_cast<double>(p.width), y1 = y0 + static_cast<double>(p.height);
	return static_cast<float>(textspot::boxOverlap({x0, y0, x1, y0, x1, y1, x0, y1}, q));
}

#ifdef WAYWORD_HAVE_PIPELINE
/* Where the decoder placed a word on the last rectified crop, in the image (as the spotter's detections are). */
std::array<double, 8> placedInImage(const Wall &wall, const cv::Mat &crop, float from, float to)
{
	const std::array<float, 8> quad = wall.textQuadInImage(crop, from, to);
	std::array<double, 8> placed{};
	std::copy(quad.begin(), quad.end(), placed.begin());
	return placed;
}
#endif

/*
 * perCrop(crop, rectified) for each crop the spotter reads a window from: the window on
 * the depth frame's wall; where that shows none, on each wall the pipeline assumes on the
 * side the window's text shows (the spotter keeps the best reading of those), or the
 * window as it is where none fits. Each crop is valid until the next.
 */
template <typename PerCrop>
void forEachCrop(textspot::TextSpotter &spotter, const cv::Mat &gray, const textspot::Proposal &p, Wall *wall, PerCrop perCrop)
{
#ifdef WAYWORD_HAVE_PIPELINE
	bool rectified = false;
	const cv::Mat crop = spotter.cropFor(gray, p, wall, rectified);
	if (rectified || !wall || wall->assumedWalls() == 0) {
		perCrop(crop, rectified);
		return;
	}
	if (wall->forEachAssumedCrop(gray, p, [&](const cv::Mat &assumed) { perCrop(assumed, true); }) == 0)
		perCrop(spotter.cropFor(gray, p, nullptr, rectified), false);
#else
	(void)spotter, (void)wall;
	perCrop(gray(cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)) &
		     cv::Rect(0, 0, gray.cols, gray.rows)),
		false);
#endif
}

/* "a,b,c" -> {"a", "b", "c"} (an empty name stays, and is refused as a missing directory). */
std::vector<std::string> splitCommas(const std::string &list)
{
	std::vector<std::string> parts;
	for (std::size_t start = 0; start <= list.size();) {
		const std::size_t comma = std::min(list.find(',', start), list.size());
		parts.push_back(list.substr(start, comma - start));
		start = comma + 1;
	}
	return parts;
}

/* The labels of each session from the map of a run of it (dirs[k] for sessions[k]). */
Expected<std::vector<RunLabels>> readLabels(const std::vector<std::string> &dirs, const std::vector<hal::ReplayDataset> &sessions, int minReadings)
{
	std::vector<RunLabels> runLabels;
	for (std::size_t k = 0; k < dirs.size(); ++k) {
		Expected<RunLabels> read = readRunLabels(dirs[k], minReadings);
		if (!read)
			return makeError(read.status().code(), "--labels: ", read.status().message());
		std::printf("train: labels for %s from %s: %zu of its %llu readings, on %zu signs (%llu not kept by the map, %llu of landmarks read fewer than %d times)\n",
			    sessions[k].directory().c_str(), dirs[k].c_str(), read->words.size(), static_cast<unsigned long long>(read->readings),
			    read->map_texts.size(), static_cast<unsigned long long>(read->without_landmark), static_cast<unsigned long long>(read->weak_landmark),
			    minReadings);
		/* A run of another session labels none of this one's frames: say so rather than learn nothing. */
		const auto &rgb = sessions[k].rgb();
		const bool anyFrame = std::any_of(read->words.begin(), read->words.end(), [&](const hal::WordTruth &w) {
			const auto at = std::lower_bound(rgb.begin(), rgb.end(), w.timestamp, [](const hal::ImageEntry &e, Timestamp t) { return e.timestamp < t; });
			return at != rgb.end() && at->timestamp == w.timestamp;
		});
		if (!read->words.empty() && !anyFrame)
			return makeError(StatusCode::kInvalidArgument, "--labels: no reading of ", dirs[k], " is at a frame of ", sessions[k].directory(),
					 " (a run of another session?)");
		runLabels.push_back(std::move(*read));
	}
	return runLabels;
}

/* What the two passes learned, for the summary line. */
struct Learned {
	std::vector<int> models; /* per lexicon word */
	long frames = 0, refused = 0, counter_examples = 0, squeezed = 0; /* squeezed: models of squeezed crops (--squeeze), among models */
	long placements = 0; /* verifier examples gathered (third pass) */
	long quads = 0;      /* sign-reader examples gathered (fourth pass) */
	int total() const { return std::accumulate(models.begin(), models.end(), 0); }
};

/* First pass: each window over a labelled word becomes a model of it (at most walk.cap a word and session). */
Status learnLabelledWords(const hal::ReplayDataset &dataset, const std::vector<hal::WordTruth> &labels, const Walk &walk,
			  textspot::TextSpotter &spotter, textspot::JunctionDecoder &trained, Learned &learned)
{
	const std::vector<std::string> &lexicon = dataset.lexicon();
	std::vector<int> here(lexicon.size(), 0);
	return walkSession(dataset, labels, walk, spotter, [&](const LabelledFrame &frame) {
		++learned.frames;
		for (const hal::WordTruth &truth : frame.words) {
			const auto it = std::find(lexicon.begin(), lexicon.end(), truth.text);
			if (it == lexicon.end())
				continue;
			const std::size_t index = static_cast<std::size_t>(it - lexicon.begin());
			for (const textspot::Proposal &p : spotter.proposer().proposals()) {
				if (overlap(p, truth.quad) < 0.5f)
					continue;
				forEachCrop(spotter, frame.gray, p, frame.wall, [&](const cv::Mat &crop, bool rectified) {
					if (here[index] >= walk.cap)
						return;
					std::function<bool(float, float)> keep;
#ifdef WAYWORD_HAVE_PIPELINE
					/* Only where the word was placed over the whole true word: a model of part of it reads parts (and an assumed wall that is not its wall places it badly). */
					if (rectified)
						keep = [&](float from, float to) { return textspot::placementCoversWord(placedInImage(*frame.wall, crop, from, to), truth.quad); };
#endif
					const Status learnt = trained.learn(crop, static_cast<int>(index), rectified, keep);
					here[index] += learnt.isOk();
					learned.models[index] += learnt.isOk();
					learned.refused += learnt.code() == StatusCode::kFailedPrecondition;
					/*
					 * A word seen at a grazing angle spans a few image pixels a letter, and its
					 * rectified crop is those pixels stretched: the view learned as such a crop.
					 */
					const bool squeeze = learnt.isOk() && rectified && static_cast<int>(truth.text.size()) >= walk.squeeze_letters;
					for (std::size_t k = 0; squeeze && k < walk.squeeze.size(); ++k) {
						const float share = walk.squeeze[k];
						cv::Mat narrow, stretched;
						cv::resize(crop, narrow, cv::Size(std::max(8, static_cast<int>(static_cast<float>(crop.cols) * share)), crop.rows), 0, 0, cv::INTER_AREA);
						cv::resize(narrow, stretched, crop.size(), 0, 0, cv::INTER_LINEAR);
						const Status squeezed = trained.learn(stretched, static_cast<int>(index), true, keep);
						learned.models[index] += squeezed.isOk();
						learned.squeezed += squeezed.isOk();
					}
				});
			}
		}
		if (frame.number % 20 == 0)
			std::fprintf(stderr, "\rtrain: %s, frame %ld, %d models learned   ", dataset.directory().c_str(), frame.number, learned.total());
	});
}

#ifdef WAYWORD_HAVE_PIPELINE
/* The most a labelled word of `text` overlaps a placed quad (IoU of their boxes); 0 where the frame labels none. */
double labelledCover(std::span<const hal::WordTruth> words, const std::string &text, const std::array<double, 8> &placed)
{
	double cover = 0.0;
	for (const hal::WordTruth &truth : words)
		if (truth.text == text)
			cover = std::max(cover, textspot::boxOverlap(placed, truth.quad));
	return cover;
}

/*
 * The labels say `text` is not where it was placed: no labelled word of it covers the
 * placement by 0.3, and with a run's labels the map holds no landmark of it either
 * (a run labels only the readings its map kept, so a mapped word may be there unlabelled).
 */
bool knownAbsent(double cover, const std::vector<std::string> *mapped, const std::string &text)
{
	return cover < 0.3 && !(mapped && std::find(mapped->begin(), mapped->end(), text) != mapped->end());
}

/*
 * Second pass, with all the models just learned: every searched window the decoder
 * now accepts where the labels hold no such word (a sign not in the lexicon, a word
 * the frame or a nearer surface cuts) becomes a counter-example of the word it read.
 * Learned models lift those readings as much as the true ones. With a run's labels
 * only a word the map holds no landmark of (`mapped`) is known to be false where read.
 */
Status mineCounterExamples(const hal::ReplayDataset &dataset, const std::vector<hal::WordTruth> &labels, const std::vector<std::string> *mapped,
			   const Walk &walk, textspot::TextSpotter &spotter, textspot::JunctionDecoder &trained, Learned &learned)
{
	const std::vector<std::string> &lexicon = dataset.lexicon();
	std::vector<int> here(lexicon.size(), 0);
	return walkSession(dataset, labels, walk, spotter, [&](const LabelledFrame &frame) {
		for (const textspot::Proposal &p : spotter.proposer().proposals())
			forEachCrop(spotter, frame.gray, p, frame.wall, [&](const cv::Mat &crop, bool rectified) {
				if (!rectified) /* only windows on a wall, seen or assumed, are searched (none without a rectifier) */
					return;
				const textspot::Decoded d = trained.decode(crop, true);
				if (d.word < 0 || here[static_cast<std::size_t>(d.word)] >= walk.cap)
					return;
				const std::string &read = lexicon[static_cast<std::size_t>(d.word)];
				const std::array<double, 8> placed = placedInImage(*frame.wall, crop, d.from, d.to);
				if (knownAbsent(labelledCover(frame.words, read, placed), mapped, read) && trained.learnCounterExample(crop, d.word)) {
					++here[static_cast<std::size_t>(d.word)];
					++learned.counter_examples;
				}
			});
		if (frame.number % 20 == 0)
			std::fprintf(stderr, "\rtrain: %s, counter-examples, frame %ld, %ld learned   ", dataset.directory().c_str(), frame.number,
				     learned.counter_examples);
	});
}

/*
 * Third pass, with the models and counter-examples as they are written: every
 * searched window's best word (accepted or not) at its placement is an example for
 * that word's verifier: true where the labels hold the word over half the placement's
 * box, false where they hold none of it there (and, with a run's labels, the map holds
 * no landmark of it). Placements between the two teach nothing certain and are left.
 */
Status gatherVerifierExamples(const hal::ReplayDataset &dataset, const std::vector<hal::WordTruth> &labels, const std::vector<std::string> *mapped,
			      const Walk &walk, textspot::TextSpotter &spotter, textspot::JunctionDecoder &trained, textspot::VerifierTrainer &examples,
			      Learned &learned)
{
	const std::vector<std::string> &lexicon = dataset.lexicon();
	return walkSession(dataset, labels, walk, spotter, [&](const LabelledFrame &frame) {
		for (const textspot::Proposal &p : spotter.proposer().proposals())
			forEachCrop(spotter, frame.gray, p, frame.wall, [&](const cv::Mat &crop, bool rectified) {
				if (!rectified) /* the verifier judges searched readings only */
					return;
				const textspot::Decoded d = trained.decode(crop, true);
				if (!trained.verifiable(d.best))
					return;
				const std::string &read = lexicon[static_cast<std::size_t>(d.best)];
				const std::array<double, 8> placed = placedInImage(*frame.wall, crop, d.from, d.to);
				const double cover = labelledCover(frame.words, read, placed);
				const bool there = cover >= 0.5;
				if ((there || knownAbsent(cover, mapped, read)) && trained.verifier().describe(crop, d.from, d.to)) {
					examples.add(d.best, trained.verifier().features(), there);
					++learned.placements;
				}
			});
		if (frame.number % 20 == 0)
			std::fprintf(stderr, "\rtrain: %s, verifier, frame %ld, %ld placements   ", dataset.directory().c_str(), frame.number, learned.placements);
	});
}
#endif

/* Detail across of grazing views, as shares of a word's frontal width in pixels: a frontal view is also learned so. */
constexpr int kProposalNegatives = 8;
constexpr float kGrazingShares[] = {0.2f, 0.3f, 0.45f};

/*
 * Fourth pass: each word's sign reader (textspot::SignReader), learned from every
 * frame's labelled quads as they are in the frame (no deblur: the tracker reads frames
 * as they came). A labelled word is an example of its word and a counter-example of
 * every other; so is it again with its detail across cut to that of a grazing view
 * (kGrazingShares of its frontal width: few walks show enough grazing views of each
 * word, and those are what the readers are for). Its quad moved across by 0.7 of its
 * width (part of the word and the wall beside it) and moved to two places where no
 * labelled word lies are counter-examples of every word, and so are word windows the
 * spotter proposes where none lies.
 */
Status gatherSignReaderExamples(const hal::ReplayDataset &dataset, const std::vector<hal::WordTruth> &labels, const Walk &walk,
				textspot::TextSpotter &spotter, textspot::PlacementVerifier &describer, textspot::VerifierTrainer &examples, Learned &learned)
{
	const std::vector<std::string> &lexicon = dataset.lexicon();
	const auto &rgb = dataset.rgb();
	std::mt19937 random(7);
	std::size_t nextLabel = 0;
	long number = 0;
	const auto addAll = [&](int word) {
		for (std::size_t w = 0; w < lexicon.size(); ++w)
			examples.add(static_cast<int>(w), describer.features(), static_cast<int>(w) == word);
		++learned.quads;
	};
	for (std::size_t i = 0; i < rgb.size() && number < walk.max_frames; ++i, ++number) {
		while (nextLabel < labels.size() && labels[nextLabel].timestamp < rgb[i].timestamp)
			++nextLabel;
		std::size_t count = 0;
		while (nextLabel + count < labels.size() && labels[nextLabel + count].timestamp == rgb[i].timestamp)
			++count;
		const bool proposing = i % walk.step == 0;
		if (count == 0 && !proposing)
			continue;
		const cv::Mat gray = cv::imread(dataset.imagePath(rgb[i]), cv::IMREAD_GRAYSCALE);
		if (gray.empty())
			return makeError(StatusCode::kInvalidArgument, dataset.imagePath(rgb[i]), ": cannot read");
		const std::span<const hal::WordTruth> words(labels.data() + nextLabel, count);
		const auto clear = [&](const std::array<float, 8> &q) { /* no labelled word within the quad's box */
			const std::array<double, 8> box{q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7]};
			return std::none_of(words.begin(), words.end(), [&](const hal::WordTruth &t) { return textspot::boxOverlap(box, t.quad) > 0.0; });
		};
		/*
		 * The hard counter-examples: word windows the spotter proposes where no labelled
		 * word lies frame text-like things (plates outside the lexicon, STAIRS read as
		 * YEARS), the readers' likeliest false readings. Every walk.step-th frame, a few.
		 */
		if (proposing && spotter.propose(gray)) {
			int taken = 0;
			for (const textspot::Proposal &p : spotter.proposer().proposals()) {
				const std::array<float, 8> q{p.x, p.y, p.x + p.width, p.y, p.x + p.width, p.y + p.height, p.x, p.y + p.height};
				if (taken < kProposalNegatives && clear(q) && describer.describeQuad(gray, q)) {
					addAll(-1);
					++taken;
				}
			}
		}
		for (const hal::WordTruth &truth : words) {
			const auto it = std::find(lexicon.begin(), lexicon.end(), truth.text);
			if (it == lexicon.end())
				continue;
			const int word = static_cast<int>(it - lexicon.begin());
			std::array<float, 8> quad{};
			std::transform(truth.quad.begin(), truth.quad.end(), quad.begin(), [](double v) { return static_cast<float>(v); });
			const float height = textspot::quadHeight(quad);
			if (height < textspot::SignReaderConfig{}.min_height_px || !describer.describeQuad(gray, quad))
				continue;
			addAll(word);
			const float width = textspot::quadWidth(quad);
			const float frontal = height * textspot::wordAspect(truth.text);
			for (const float share : kGrazingShares) {
				const int columns = static_cast<int>(std::lround(frontal * share));
				if (static_cast<float>(columns) < width - 2.0f && describer.describeQuad(gray, quad, columns))
					addAll(word);
			}
			for (const float side : {-0.7f, 0.7f})
				if (describer.describeQuad(gray, textspot::movedQuad(quad, side * width, 0.0f)))
					addAll(-1);
			std::uniform_real_distribution<float> across(-3.0f, 3.0f), up(-2.0f, 2.0f);
			for (int k = 0; k < 2; ++k) {
				const std::array<float, 8> q = textspot::movedQuad(quad, across(random) * width, up(random) * height);
				if (clear(q) && describer.describeQuad(gray, q))
					addAll(-1);
			}
		}
		if (number % 50 == 0)
			std::fprintf(stderr, "\rtrain: %s, sign readers, frame %ld, %ld quads   ", dataset.directory().c_str(), number, learned.quads);
	}
	return Status::ok();
}

} /* namespace */

int trainCommand(const std::vector<std::string> &args)
{
	static const char *kUsage =
		"SESSION_DIR... --out MODELS [--every K] [--frames N] [--per-word N] [--max-models N] [--squeeze F,...] [--no-counter-examples] [--no-verifier] [--labels RUN_DIR,...]";
	static const char *kDescription =
		"Learns junction-decoder models from a session with ground truth (words.txt), e.g. a\n"
		"simulated walk: every word window the spotter proposes over a true word (overlap at\n"
		"least a half) becomes a model of that word, so the decoder knows words as its own\n"
		"proposals cut them, loose edges, blur and perspective included, where the word\n"
		"was placed over the whole true word. Windows without a wall in the depth frame are\n"
		"learned on the walls the pipeline assumes there, on the side their text shows. Each\n"
		"rectified crop of a word of four letters or more is also learned squeezed to a\n"
		"quarter of its width and stretched back (--squeeze): a word seen at a grazing angle\n"
		"reads so after rectification, and few walks show enough such views. A second pass\n"
		"reads the walk again with those models: what they read where the true words hold no\n"
		"such word (a sign not in the lexicon, a word the frame cuts) is learned as a\n"
		"counter-example of the word read. A third pass reads it once more: each searched\n"
		"window's best word, where the labels hold it or none of it, teaches that word's\n"
		"verifier (a logistic regression on the placement's gradients), which the pipeline\n"
		"asks about the readings the decoder refused for their score alone\n"
		"(spotter.verify_near_misses; --no-verifier skips it). A fourth pass learns each\n"
		"word's sign reader from every frame's labelled quads (as they are, and with the\n"
		"detail across of a grazing view), which the pipeline's tracker reads a sign with\n"
		"in the frames before and after one it was read in (tracker.enabled;\n"
		"--no-sign-reader skips it).\n"
		"Several sessions (walks with the same lexicon) are learned from in turn, and all\n"
		"their models read each in the second pass. Train on other sessions than the ones\n"
		"you evaluate on. Before that pass, a word with more than --max-models models keeps\n"
		"those that stand in best for the rest (several walks' views repeat one another;\n"
		"decoding costs grow with the models kept).\n"
		"\n"
		"A site without ground truth: run the pipeline on its walk first (`wayword run\n"
		"SESSION --out RUN`), then `wayword train SESSION --labels RUN`: the readings the\n"
		"map kept (placed on a landmark read at least --min-readings times) stand for\n"
		"words.txt, and the second pass learns as counter-examples only readings of words\n"
		"the map holds no landmark of.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"train", kUsage, kDescription, kTrainOptions}, args, exitCode);
	if (!line)
		return exitCode;
	const Expected<double> every = line->number("every", 2), limit = line->number("frames", 1e12), perWord = line->number("per-word", 48),
			       minReadings = line->number("min-readings", 3), maxModels = line->number("max-models", 128);
	if (line->positional().empty() || !line->value("out") || !every || !limit || !perWord || !minReadings || *every < 1 || *limit < 1 ||
	    *perWord < 1 || *minReadings < 1) {
		std::fprintf(stderr, "wayword train: expected SESSION_DIR... --out MODELS and positive numbers (see --help)\n");
		return 2;
	}
	if (!maxModels || *maxModels < 0 || *maxModels > 65536 || *maxModels != static_cast<double>(static_cast<int>(*maxModels))) {
		std::fprintf(stderr, "wayword train: --max-models takes a whole number from 0 (keep all) to 65536\n");
		return 2;
	}
	/* --squeeze and --squeeze-letters, checked before any session is read. */
	std::vector<float> squeeze = Walk{}.squeeze;
	if (line->value("squeeze"))
		squeeze.clear();
	for (const std::string &item : line->value("squeeze") && *line->value("squeeze") != "none" ? splitCommas(*line->value("squeeze")) : std::vector<std::string>{}) {
		char *end = nullptr;
		const float share = std::strtof(item.c_str(), &end);
		if (item.empty() || *end != '\0' || !(share > 0.0f && share < 1.0f)) {
			std::fprintf(stderr, "wayword train: --squeeze: '%s' is not a share of the width between 0 and 1\n", item.c_str());
			return 2;
		}
		squeeze.push_back(share);
	}
	const Expected<double> squeezeLettersValue = line->number("squeeze-letters", Walk{}.squeeze_letters);
	if (!squeezeLettersValue || *squeezeLettersValue < 1 || *squeezeLettersValue != static_cast<double>(static_cast<int>(*squeezeLettersValue))) {
		std::fprintf(stderr, "wayword train: --squeeze-letters takes a whole number of letters, 1 or more\n");
		return 2;
	}
	const int squeezeLetters = static_cast<int>(*squeezeLettersValue);
#ifdef WAYWORD_HAVE_PIPELINE
	double exposureMs = pipeline::PipelineConfig{}.deblur_exposure_ms;
	constexpr bool kMotionModel = true;
#else
	double exposureMs = 0.0;
	constexpr bool kMotionModel = false;
#endif
	if (!readExposureMs(*line, "train", kMotionModel, exposureMs))
		return 2;
	std::vector<hal::ReplayDataset> sessions;
	for (const std::string &directory : line->positional()) {
		Expected<hal::ReplayDataset> dataset = hal::ReplayDataset::open(directory);
		if (!dataset) {
			std::fprintf(stderr, "wayword train: %s\n", dataset.status().toString().c_str());
			return 1;
		}
		if (!dataset->hasLexicon() || (!dataset->hasWords() && !line->has("labels"))) {
			std::fprintf(stderr, "wayword train: %s has no %s: nothing to learn from%s\n", dataset->directory().c_str(),
				     dataset->hasLexicon() ? "words.txt" : "lexicon.txt", dataset->hasLexicon() ? " (--labels takes a run's map instead)" : "");
			return 1;
		}
		if (!sessions.empty() && dataset->lexicon() != sessions.front().lexicon()) {
			std::fprintf(stderr, "wayword train: %s: its lexicon differs from %s's (models are learned for one lexicon)\n",
				     dataset->directory().c_str(), sessions.front().directory().c_str());
			return 1;
		}
		sessions.push_back(std::move(*dataset));
	}
	/* The labels: each session's words.txt, or the readings a run of it mapped. */
	const std::vector<std::string> runDirs = line->value("labels") ? splitCommas(*line->value("labels")) : std::vector<std::string>{};
	if (line->value("labels") && runDirs.size() != sessions.size()) {
		std::fprintf(stderr, "wayword train: --labels names %zu run directories for %zu sessions (one each, in order)\n", runDirs.size(), sessions.size());
		return 2;
	}
	const Expected<std::vector<RunLabels>> runLabels = readLabels(runDirs, sessions, static_cast<int>(*minReadings));
	if (!runLabels) {
		std::fprintf(stderr, "wayword train: %s\n", runLabels.status().message().c_str());
		return 1;
	}
	const auto labelsOf = [&](std::size_t k) -> const std::vector<hal::WordTruth> & { return runLabels->empty() ? sessions[k].words() : (*runLabels)[k].words; };

	const std::vector<std::string> &lexicon = sessions.front().lexicon();
	textspot::TextSpotter spotter(lexicon);
	textspot::DecoderConfig config;
	config.max_models_per_word = 1 << 20;
	/*
	 * The second pass mines false readings a little below the pipeline's acceptance
	 * (0.88, and 0.95 up to four letters), so that readings just under it are
	 * counter-examples too. Learning ignores these thresholds.
	 */
	config.accept_score = 0.86f;
	config.short_word_score = 0.94f;
	config.short_word_letters = 4;
	textspot::JunctionDecoder trained(lexicon, config);
	if (line->has("no-rendered"))
		trained.clearModels();
	Walk walk;
	walk.step = static_cast<std::size_t>(*every);
	walk.max_frames = static_cast<long>(*limit);
	walk.cap = static_cast<int>(*perWord);
	walk.squeeze = squeeze;
	walk.squeeze_letters = squeezeLetters;
	walk.rectify = !line->has("no-rectify");
	walk.exposure = exposureMs * 1e-3;
	Learned learned;
	learned.models.assign(lexicon.size(), 0);
	for (std::size_t k = 0; k < sessions.size(); ++k) {
		const Status status = learnLabelledWords(sessions[k], labelsOf(k), walk, spotter, trained, learned);
		if (!status) {
			std::fprintf(stderr, "\nwayword train: %s\n", status.message().c_str());
			return 1;
		}
	}
	/* The second pass mines with the models that will be written. */
	std::size_t condensed = *maxModels > 0 ? trained.condenseModels(static_cast<int>(*maxModels)) : 0;
#ifdef WAYWORD_HAVE_PIPELINE
	/* A later pass over every session in turn, with the map's words of each where a run labels it; false (said) where a session fails. */
	const auto eachSession = [&](const auto &pass) {
		for (std::size_t k = 0; k < sessions.size(); ++k) {
			const std::vector<std::string> *mapped = runLabels->empty() ? nullptr : &(*runLabels)[k].map_texts;
			if (const Status status = pass(sessions[k], labelsOf(k), mapped); !status) {
				std::fprintf(stderr, "\nwayword train: %s\n", status.message().c_str());
				return false;
			}
		}
		return true;
	};
	const bool mine = !line->has("no-counter-examples") && walk.rectify;
	if (mine && !eachSession([&](const hal::ReplayDataset &session, const std::vector<hal::WordTruth> &labels, const std::vector<std::string> *mapped) {
		    return mineCounterExamples(session, labels, mapped, walk, spotter, trained, learned);
	    }))
		return 1;
#endif
	if (*maxModels > 0) /* and the counter-examples it mined */
		condensed += trained.condenseModels(static_cast<int>(*maxModels));
	std::size_t verifiers = 0;
#ifdef WAYWORD_HAVE_PIPELINE
	/* The verifiers learn the readings of the models just condensed: those the pipeline will load. */
	if (!line->has("no-verifier") && walk.rectify) {
		textspot::VerifierTrainer examples(lexicon.size());
		if (!eachSession([&](const hal::ReplayDataset &session, const std::vector<hal::WordTruth> &labels, const std::vector<std::string> *mapped) {
			    return gatherVerifierExamples(session, labels, mapped, walk, spotter, trained, examples, learned);
		    }))
			return 1;
		verifiers = examples.fit(trained.verifier());
	}
#endif
	std::size_t signReaders = 0;
	if (!line->has("no-sign-reader")) {
		textspot::VerifierTrainer examples(lexicon.size());
		textspot::PlacementVerifier describer(lexicon.size(), 1, 1);
		for (std::size_t k = 0; k < sessions.size(); ++k)
			if (const Status status = gatherSignReaderExamples(sessions[k], labelsOf(k), walk, spotter, describer, examples, learned); !status) {
				std::fprintf(stderr, "\nwayword train: %s\n", status.message().c_str());
				return 1;
			}
		signReaders = examples.fit(trained.signReaders());
	}
	Status saved = trained.saveModels(*line->value("out"), true); /* the rendered ones every decoder renders itself */
	if (!saved) {
		std::fprintf(stderr, "\nwayword train: %s\n", saved.toString().c_str());
		return 1;
	}
	std::fprintf(stderr, "\n");
	const long none = std::count(learned.models.begin(), learned.models.end(), 0);
	std::printf("train: %ld frames, %d models learned (%ld of them from squeezed crops; %ld lexicon words without any; %ld windows refused: the word placed "
		    "over part of the true word; %zu not kept: the others of their word stand in for them, --max-models), %ld counter-examples, "
		    "verifiers of %zu words (from %ld placements), sign readers of %zu words (from %ld quads), written to %s\n",
		    learned.frames, learned.total(), learned.squeezed, none, learned.refused, condensed, learned.counter_examples, verifiers, learned.placements,
		    signReaders, learned.quads, line->value("out")->c_str());
	return 0;
}

} /* namespace wayword::app */
