#pragma once

#include <array>
#include <memory>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "wayword/core/stage_timer.h"
#include "wayword/core/status.h"
#include "wayword/textspot/junction_decoder.h"
#include "wayword/textspot/junction_detector.h"
#include "wayword/textspot/motion_deblur.h"
#ifdef WAYWORD_HAVE_TESSERACT
#include "wayword/textspot/tesseract_decoder.h"
#endif
#ifdef WAYWORD_HAVE_RECTIFIER
#include "wayword/textspot/occlusion.h"
#include "wayword/textspot/region_proposals.h"
#include "wayword/textspot/wall_rectifier.h"
#endif
#include "wayword/textspot/word_proposals.h"

namespace wayword::textspot {

/* An accepted word in a frame: what detections.txt records. */
struct Detection {
	int word = -1;
	float score = 0.0f;
	std::array<float, 8> quad{}; /* u0 v0 .. u3 v3: top-left, top-right, bottom-right, bottom-left */
};

/* Where word proposals come from: junction windows (Algorithm 1), extremal regions on the walls (Algorithm 2), or both. */
enum class ProposalSource : std::uint8_t { kJunctions, kRegions, kBoth };
const char *proposalSourceName(ProposalSource source);
/* "junctions", "regions" or "both" into `source`; false (source untouched) for anything else. */
bool parseProposalSource(const std::string &name, ProposalSource &source);

struct SpotterConfig {
	JunctionDetectorConfig junctions;
	ProposalConfig proposals;
	ProposalSource source = ProposalSource::kJunctions;
#ifdef WAYWORD_HAVE_RECTIFIER
	RegionProposalConfig regions;
#endif
	DecoderConfig decoder;
	int max_detections = 32;
	/* Rectified windows whose frontal crop holds no text line (WallRectifier) are not decoded. */
	bool skip_without_text_line = true;
	/*
	 * A word whose quad comes within frame_margin pixels of the frame's edge is not
	 * accepted: a letter beyond the edge may be missing (the word read may be part of
	 * a longer one), and the landmark's centre would be off. 0: off.
	 */
	int frame_margin = 8;
	/*
	 * px: a word whose quad is narrower in the image than this a letter is not
	 * accepted, nor handed to the map as a near miss (counted). Its letters are a few
	 * pixels wide, a sign seen past 80 degrees: models learned on many walks read
	 * some of them, but the quad then covers part of the word. With eight walks'
	 * models on the default session 4 px lifted precision 0.974 -> 0.980 at the same
	 * recall; the main job's one-walk models read none so narrow (docs/RESULTS.md).
	 * 0: off.
	 */
	float min_letter_px = 4.0f;
	/* A word mostly (70 %) inside a longer word's quad in the same frame is dropped: one place holds one word. */
	bool drop_inside_longer = true;
	/*
	 * With depth (a rectifier), a word a longer lexicon word holds is not accepted
	 * where a surface nearer by this many metres begins within 2.5 letters beyond the
	 * end where the longer word's other letters would be (nearerSurfaceBeyond): OUR
	 * where a wall hides FOUR's F. 0: off.
	 */
	float occluder_gap = 0.3f;
	/*
	 * Near misses kept a frame at most (the best scored): readings the decoder refused
	 * for their score alone (decoder.near_miss_score), past the occlusion test, at
	 * least their own width from the frame's sides (a word the edge cuts reads as
	 * itself on the letters left) and not on a place a word was accepted at. The
	 * pipeline hands them to the mapper, which keeps one only as a reading of a
	 * landmark of its word whose gate it passes (without depth: that lies along its
	 * ray). 0: none, and the decoder marks none.
	 */
	int max_near_misses = 0;
	/*
	 * Frames given a motion streak (setMotionStreak) are deconvolved for it
	 * (MotionDeblur): where the word windows lie, before the decoder reads them, or
	 * the whole frame before the proposals (deblur.for_proposals). Without a streak
	 * they are read as they come.
	 */
	MotionDeblurConfig deblur;
};

/*
 * TextSpotter: one frame in, accepted lexicon words out, by the first paper's
 * pipeline: word proposals (junction windows on the pyramid, or extremal regions on
 * the walls the depth frame shows, or both), then the junction decoder on each. Given a WallRectifier (holding the frame's depth), each window is first
 * rectified onto its wall and the word searched for in the frontal crop; a detection's
 * quad is then where the word was found, a perspective quad in the image. Timing of
 * each stage is kept (median, p99, max).
 *
 * Thread contract: thread-bound (the spotter thread). Ownership: owns its stages;
 * borrows the rectifier for the length of spot() or propose(); detections() and
 * windows() are valid until the next of them.
 */
class TextSpotter
{
public:
	TextSpotter(const std::vector<std::string> &lexicon, const SpotterConfig &config = {});

	/* An 8-bit grey frame; false when it exceeds the configured size. */
	bool spot(const cv::Mat &gray);
	/* Only the word windows of a frame (windows()), none decoded: for a trainer, which decodes them itself. */
	bool propose(const cv::Mat &gray);
#ifdef WAYWORD_HAVE_RECTIFIER
	/* The same, with the rectifier's scene priors for the region proposals. */
	bool propose(const cv::Mat &gray, WallRectifier *rectifier);
	/*
	 * The same, with each word window rectified onto its wall (from the rectifier's
	 * depth frame) before it is decoded; windows with no wall under them are decoded
	 * as they are. Learned models should be learned through the same rectifier.
	 */
	bool spot(const cv::Mat &gray, WallRectifier *rectifier);
	/*
	 * What the decoder reads for a window: its rectified, widened crop where the
	 * rectifier finds a wall (then `rectified` is true and the word is searched for in
	 * it), else the window. Valid until the next call.
	 */
	cv::Mat cropFor(const cv::Mat &gray, const Proposal &window, WallRectifier *rectifier, bool &rectified);
#endif

	/*
	 * The image motion (px, along the image's x and y) during the exposure of the
	 * frames spot() and propose() take from now on, which they are deconvolved for
	 * (config.deblur). (0, 0): read as they come. The pipeline sets it each frame from
	 * the VIO.
	 */
	void setMotionStreak(float dx, float dy) { deblur_.setStreak(dx, dy); }
	const MotionDeblur &deblur() const { return deblur_; }
	/*
	 * The frame the last spot() decoded its windows in: the one given, or where it was
	 * deconvolved (setMotionStreak), the deconvolved one, sharp where the windows lie.
	 * A tool that decodes those windows again must read this one. Empty where the last
	 * spot() refused its frame. A view, not a copy: valid while the frame given lives and
	 * until the next spot() (it holds a reference to a reference-counted frame until then).
	 */
	const cv::Mat &decodedFrame() const { return decodedFrame_; }

	std::span<const Detection> detections() const { return {detections_.data(), count_}; }
	/* The last frame's near misses (config.max_near_misses): not accepted, for the map to verify. */
	std::span<const Detection> nearMisses() const { return {nearMisses_.data(), nearMissCount_}; }
	const std::vector<std::string> &lexicon() const { return decoder_.lexicon(); }
	JunctionDecoder &decoder() { return decoder_; }
	const JunctionDecoder &decoder() const { return decoder_; }
#ifdef WAYWORD_HAVE_TESSERACT
	/* Decodes proposals with Tesseract instead of the junction decoder (loads the model now). */
	Status useTesseract(const TesseractConfig &config = {});
#endif
	const JunctionDetector &junctions() const { return detector_; }
	const WordProposer &proposer() const { return proposer_; }
#ifdef WAYWORD_HAVE_RECTIFIER
	/* The region proposer, when the configuration uses it (else null). */
	const RegionProposer *regions() const { return regions_.get(); }
#endif
	/* Every proposal of the last frame, of both sources, in the order decoded. */
	std::span<const Proposal> windows() const { return {windows_.data(), windowCount_}; }
	const StageTimer &regionTimer() const { return regionTimer_; }
	const StageTimer &junctionTimer() const { return junctionTimer_; }
	const StageTimer &proposalTimer() const { return proposalTimer_; }
	const StageTimer &decodeTimer() const { return decodeTimer_; }
	const StageTimer &deblurTimer() const { return deblurTimer_; }
	std::uint64_t dropped() const { return dropped_; } /* accepted words over max_detections */
	std::uint64_t windowsWithoutLine() const { return withoutLine_; } /* rectified windows not decoded: no text line */
	std::uint64_t cutByFrame() const { return cutByFrame_; }     /* words read but not accepted: within frame_margin of the edge */
	std::uint64_t tooNarrow() const { return tooNarrow_; }       /* words read but not accepted: under min_letter_px a letter wide */
	std::uint64_t insideLonger() const { return insideLonger_; } /* words read but dropped: mostly inside a longer word read there */
	std::uint64_t occluded() const { return occluded_; }         /* words read but not accepted: a nearer surface hides where a longer word would go on */
	std::uint64_t nearMissesDropped() const { return nearMissesDropped_; } /* near misses beyond max_near_misses (the lowest scored) */

private:
	/*
	 * The frame the stages read: `gray` deconvolved for the motion streak into
	 * deblurred_ (the whole of it, or with aroundWindows only where the frame's windows
	 * may be sampled), or `gray` itself where there is nothing to deconvolve.
	 */
	cv::Mat prepared(const cv::Mat &gray, bool aroundWindows);
	/* Runs of tiles (deblurRuns_) a window's crop may sample, over a frame of cols x rows. */
	std::span<const cv::Rect> windowRuns(int cols, int rows);
	bool proposeFrame(const cv::Mat &gray);
	void decodeWindows(const cv::Mat &gray);
	/* The configured decoder on one crop (searching the word when it is a frontal crop). */
	Decoded decodeCrop(const cv::Mat &crop, bool rectified);
	/* A decoded word's quad in the image: the window's box, or where it was found on the (rectified) crop just made. */
	void quadOf(const Decoded &d, const cv::Rect &box, const cv::Mat &crop, bool rectified, std::array<float, 8> &quad) const;
	/* A nearer surface hides the end of the word's quad where a longer lexicon word holding it would go on (config.occluder_gap). */
	bool hiddenWhereLongerGoesOn(int word, const std::array<float, 8> &quad);
	/* A near miss into the frame's list: merged with one of its word there, or in place of a lower-scored one when full. */
	void keepNearMiss(int word, float score, const std::array<float, 8> &quad);
	void dropNearMissesOnDetections();

	SpotterConfig config_;
	JunctionDetector detector_;
	WordProposer proposer_;
	JunctionDecoder decoder_;
#ifdef WAYWORD_HAVE_TESSERACT
	std::unique_ptr<TesseractDecoder> tesseract_;
#endif
#ifdef WAYWORD_HAVE_RECTIFIER
	WallRectifier *rectifier_ = nullptr; /* the current spot()'s, if any (borrowed) */
	std::unique_ptr<RegionProposer> regions_;
	std::unique_ptr<ImagePyramid> regionPyramid_; /* when junctions are off, the pyramid the regions come from */
#endif
	static constexpr int kDeblurTileWidth = 32, kDeblurTileHeight = 16;
	MotionDeblur deblur_;
	cv::Mat deblurred_; /* the largest frame's size, allocated at start-up */
	cv::Mat decodedFrame_; /* a header onto the caller's frame or deblurred_: no allocation */
	std::vector<std::uint8_t> deblurTiles_; /* tiles a window's crop may sample (windowRuns), sized at start-up */
	std::vector<cv::Rect> deblurRuns_;      /* runs of them along each band of rows, sized at start-up */
	std::vector<Proposal> windows_;
	std::size_t windowCount_ = 0;
	cv::Mat rectified_;
	std::vector<Detection> detections_;
	std::vector<std::uint8_t> insideScratch_; /* per detection, for dropWordsInsideLonger() (sized at start-up) */
	std::size_t count_ = 0;
	std::vector<Detection> nearMisses_; /* sized at start-up */
	std::size_t nearMissCount_ = 0;
	std::uint64_t nearMissesDropped_ = 0;
	std::uint64_t dropped_ = 0;
	std::uint64_t withoutLine_ = 0;
	std::uint64_t cutByFrame_ = 0;
	std::uint64_t tooNarrow_ = 0;
	std::uint64_t insideLonger_ = 0;
	std::uint64_t occluded_ = 0;
	StageTimer junctionTimer_{"junctions", 4096}, proposalTimer_{"proposals", 4096}, decodeTimer_{"decode", 4096};
	StageTimer regionTimer_{"regions", 4096}, deblurTimer_{"deblur", 4096};
};

/*
 * Drops each detection whose quad's box lies mostly (70 %) inside the box of a
 * detection of a longer word, keeping the others in order; returns how many are
 * kept. `inside` is scratch for detections.size() flags (no allocation); detections
 * past its size are kept unchecked.
 */
std::size_t dropWordsInsideLonger(std::span<Detection> detections, const std::vector<std::string> &lexicon, std::span<std::uint8_t> inside);

/* Reads a lexicon file: one word or phrase a line, '#' comments; errors name the line. */
Expected<std::vector<std::string>> readLexicon(const std::string &path);
/*
 * A comma-separated list of words ("EXIT, STAIRS, NO SMOKING") into `words`, each
 * trimmed; empty text gives no word. An error names the item: an empty one, a
 * non-printable character, or a word listed twice.
 */
Status parseWordList(const std::string &text, std::vector<std::string> &words);

} /* namespace wayword::textspot */
