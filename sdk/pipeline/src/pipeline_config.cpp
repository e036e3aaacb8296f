#include "wayword/pipeline/pipeline_config.h"

#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include <opencv2/core/persistence.hpp>

namespace wayword::pipeline {

namespace {

/* One configuration key: where it lives in the struct and what it may hold. */
struct Key {
	const char *section;
	const char *name;
	std::variant<int *, double *, std::size_t *, float *, std::string *> target;
	double min = -std::numeric_limits<double>::infinity();
	double max = std::numeric_limits<double>::infinity();
	const char *help = "";
};

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Key> keysOf(PipelineConfig &c)
{
	StageConfig &s = c.stages;
	mapping::MapperConfig &m = c.mapper;
	mapping::VioNoiseModel &v = c.mapper.vio;
	geometry::WordPointConfig &d = c.depth;
	textspot::SpotterConfig &t = c.spotter;
	return {
		{"stages", "source_core", &s.source_core, -1, 1023, "CPU of the source thread (-1: any)"},
		{"stages", "spotter_core", &s.spotter_core, -1, 1023, "CPU of the spotter thread"},
		{"stages", "mapper_core", &s.mapper_core, -1, 1023, "CPU of the mapper thread"},
		{"stages", "publisher_core", &s.publisher_core, -1, 1023, "CPU of the publisher thread"},
		{"stages", "frame_queue", &s.frame_queue, 1, 6, "frames waiting for the spotter (at most the source pool - 2)"},
		{"stages", "word_queue", &s.word_queue, 1, 1 << 16, "frames of words waiting for the mapper"},
		{"stages", "event_queue", &s.event_queue, 16, 1 << 20, "VIO poses and frame times waiting for the mapper"},
		{"stages", "publish_queue", &s.publish_queue, 1, 1 << 16, "map updates waiting for the publishers"},
		{"stages", "flow_control", &c.flow_control, 0, 0, "auto, block (replays wait for the spotter) or drop (oldest frame, counted)"},
		{"spotter", "decoder", &c.decoder, 0, 0, "junction or tesseract"},
		{"spotter", "models", &c.models, 0, 0, "junction-decoder models and counter-examples written by `wayword train` (empty: rendered faces only)"},
		{"spotter", "max_models_per_word", &t.decoder.max_models_per_word, 1, 65536, "junction decoder: models (and counter-examples) kept a word; a word with more in spotter.models keeps those that stand in best for the rest, and the others are counted"},
		{"spotter", "proposals", &c.proposals, 0, 0, "junctions (windows, Algorithm 1), regions (extremal regions on walls, Algorithm 2) or both"},
		{"spotter", "regions_level", &t.regions.level, 0, 3, "regions: pyramid level they are extracted at (1: half the frame's size)"},
		{"spotter", "regions_min_letter_height", &t.regions.min_letter_height, 0.001, 10, "regions: m, the shortest letter on a sign"},
		{"spotter", "regions_max_letter_height", &t.regions.max_letter_height, 0.001, 10, "regions: m, the tallest letter on a sign"},
		{"spotter", "regions_without_depth", &c.regions_without_depth, 0, 1, "regions: 1 also searches where the depth camera sees nothing (no size test)"},
		{"spotter", "regions_max_proposals", &t.regions.max_proposals, 1, 1024, "regions: word proposals per frame at most"},
		{"spotter", "rectify", &c.rectify, 0, 1, "1: word windows rectified onto their wall (depth) before decoding"},
		{"spotter", "assumed_walls", &c.assumed_walls, 0, 0, "degrees, comma-separated: walls assumed (turned from facing the camera) where the depth shows none; \"none\" or empty: none"},
		{"spotter", "walls_on_text_side", &c.walls_on_text_side, 0, 1, "1: turned assumed walls are tried only on the side the text's taper shows (its far end smaller)"},
		{"spotter", "other_words", &c.other_words, 0, 0, "comma-separated: the site's other sign words; a lexicon word is refused where one of them reads within accept_margin of it"},
		{"spotter", "frame_margin", &t.frame_margin, 0, 1000, "px: words whose quad comes this near the frame's edge are not accepted (0: off)"},
		{"spotter", "min_letter_px", &t.min_letter_px, 0, 100, "px: words whose quad is narrower in the image than this a letter are not accepted (0: off)"},
		{"spotter", "boundary_ink", &t.decoder.search_boundary_ink, 0, 1, "junction decoder: share of ink columns just beside a placement that refuses it (0: off)"},
		{"spotter", "occluder_gap", &t.occluder_gap, 0, 100, "m: a word a longer lexicon word holds is not accepted where a surface this much nearer begins where the longer word would go on (0: off)"},
		{"spotter", "count_letters", &c.count_letters, 0, 1, "junction decoder: 1 refuses a word whose placement holds more letters than it has, or cuts one (a longer word)"},
		{"spotter", "score_on_ink", &c.score_on_ink, 0, 1, "junction decoder: 1 scores a searched word again with its placement's ends on the word's ink, the better counting"},
		{"spotter", "column_polarity", &c.column_polarity, 0, 1, "junction decoder: 1 tells the letters' level from the columns outside solid runs (a wall beside the plate); 0: the crop's minority level"},
		{"spotter", "max_detections", &t.max_detections, 1, 1024, "accepted words per frame at most"},
		{"spotter", "max_proposals", &t.proposals.max_proposals, 1, 4096, "word windows decoded per frame at most"},
		{"spotter", "accept_score", &t.decoder.accept_score, 0, 1, "junction decoder: cosine similarity a word must reach"},
		{"spotter", "accept_margin", &t.decoder.accept_margin, 0, 1, "junction decoder: margin over the second-best word"},
		{"spotter", "short_word_letters", &t.decoder.short_word_letters, 0, 64, "junction decoder: words this short need short_word_score"},
		{"spotter", "short_word_score", &t.decoder.short_word_score, 0, 1, "junction decoder: score short words must reach"},
		{"spotter", "near_miss_score", &t.decoder.near_miss_score, 0, 1, "junction decoder: refused readings scoring this much, passing every other test, go to the map to verify (0: none)"},
		{"spotter", "near_miss_short_score", &t.decoder.near_miss_short_score, 0, 1, "junction decoder: the same for words of at most short_word_letters letters"},
		{"spotter", "max_near_misses", &t.max_near_misses, 0, 64, "near misses handed to the map per frame at most, the best scored (0: none)"},
		{"spotter", "verify_near_misses", &c.verify_near_misses, 0, 1, "junction decoder: 1 accepts a near miss where its word's verifier, learned by `wayword train` into spotter.models, passes its placement"},
		{"spotter", "verifier_logit", &t.decoder.verifier_logit, -100, 100, "junction decoder: the verifier's logit a near miss must reach to be accepted"},
		{"spotter", "verifier_min_letters", &t.decoder.verifier_min_letters, 1, 64, "junction decoder: words shorter than this are not verified"},
		{"spotter", "fast_threshold", &t.junctions.fast_threshold, 1, 255, "FAST-9 threshold of the junction keypoints"},
		{"spotter", "deblur_exposure_ms", &c.deblur_exposure_ms, 0, 1000, "ms: the RGB camera's exposure; each frame is deconvolved for the motion the VIO shows over it (0: off)"},
		{"spotter", "deblur_wiener", &t.deblur.wiener, 1e-6, 10, "motion deblur: the Wiener filter's noise-to-signal power (lower lifts more of the letters and of the noise)"},
		{"spotter", "deblur_min_streak_px", &t.deblur.min_streak_px, 0, 1000, "motion deblur: px, shorter streaks are left as they are"},
		{"spotter", "deblur_proposals", &c.deblur_proposals, 0, 1, "motion deblur: 1 the word proposals see the deconvolved frame too; 0 only the decoder does (cheaper)"},
		{"tracker", "enabled", &c.tracker.enabled, 0, 1, "1: a sign read in a frame is followed into the frames after and read back in the kept frames before, by its sign reader (in spotter.models)"},
		{"tracker", "frames", &c.tracker.frames, 0, 64, "past frames kept (grey image, depth frame and VIO pose) to read a sign back in"},
		{"tracker", "max_tracks", &c.tracker.max_tracks, 1, 1024, "signs followed at once"},
		{"tracker", "max_readings", &c.tracker.max_readings, 1, 32, "tracked readings handed on a frame at most"},
		{"tracker", "max_misses", &c.tracker.max_misses, 0, 64, "frames a followed sign may go unread before its track ends"},
		{"tracker", "min_logit", &c.tracker.reader.min_logit, -100, 100, "the sign reader's logit a tracked reading must reach"},
		{"tracker", "min_height_px", &c.tracker.reader.min_height_px, 4, 1000, "px: predicted quads shorter than this are not read"},
		{"tracker", "search_across", &c.tracker.reader.search_across, 0, 2, "share of the quad's height the prediction is moved across at most"},
		{"tracker", "search_up", &c.tracker.reader.search_up, 0, 2, "share of the quad's height the prediction is moved up and down"},
		{"depth", "min_samples", &d.min_samples, 1, 1e6, "depth readings inside a word needed for its 3D point"},
		{"depth", "inner_fraction", &d.inner_fraction, 0.05, 1, "central part of the quad that is sampled"},
		{"depth", "max_relative_spread", &d.max_relative_spread, 0, 10, "depth spread (MAD / median) above which a word straddles an edge"},
		{"depth", "pixel_sigma", &d.pixel_sigma, 1e-3, 1e3, "px: noise of a word's centre, at least"},
		{"depth", "centre_sigma_fraction", &d.centre_sigma_fraction, 0, 1, "and this share of the word's size in the image"},
		{"depth", "depth_sigma", &d.depth_sigma, 0, 10, "m: constant depth noise"},
		{"depth", "depth_sigma_per_m2", &d.depth_sigma_per_m2, 0, 10, "m per m^2: depth noise growing with z^2"},
		{"mapper", "max_frames", &m.max_frames, 1, 1e8, "RGB frames kept for the trajectory"},
		{"mapper", "max_keyframes", &m.max_keyframes, 1, 1e7, "keyframe poses in the smoother"},
		{"mapper", "max_landmarks", &m.max_landmarks, 1, 1e6, "mapped text landmarks"},
		{"mapper", "max_candidates", &m.max_candidates, 1, 1e5, "words seen too few times to be mapped yet"},
		{"mapper", "max_factors", &m.max_factors, 16, 1e8, "smoother factors"},
		{"mapper", "smoother_nonzeros", &m.smoother_nonzeros, 1024, 1e10, "doubles of the square-root factor"},
		{"mapper", "max_association_log", &m.max_association_log, 1, 1e8, "landmark measurements remembered for the report"},
		{"mapper", "keyframe_distance", &m.keyframe_distance, 0, kInf, "m of motion between keyframes"},
		{"mapper", "keyframe_angle", &m.keyframe_angle, 0, kInf, "rad of rotation between keyframes"},
		{"mapper", "keyframe_interval", &m.keyframe_interval, 0, kInf, "s between keyframes at most"},
		{"mapper", "gate_chi2", &m.gate_chi2, 1e-6, kInf, "Mahalanobis gate of an association (chi2, 3 dof)"},
		{"mapper", "max_association_distance", &m.max_association_distance, 0, kInf, "m: landmarks further away are not tested"},
		{"mapper", "candidate_radius", &m.candidate_radius, 0, kInf, "m: repeated readings of a new word within this join it"},
		{"mapper", "exclusion_radius", &m.exclusion_radius, 0, kInf, "m: a new word this near (or in the gate of) a landmark of another text read more often is a misreading; 0: off"},
		{"mapper", "candidate_timeout", &m.candidate_timeout, 0, kInf, "s: an unconfirmed word not seen again is dropped"},
		{"mapper", "confirm_observations", &m.confirm_observations, 1, 8, "readings before a word becomes a landmark"},
		{"mapper", "loop_closure_gap", &m.loop_closure_gap, 0, kInf, "s unseen after which a re-reading counts as a loop closure"},
		{"mapper", "text_match_coverage", &m.text_match_coverage, 0, 1, "free OCR text: LCS share of the longer string"},
		{"mapper", "observation_huber", &m.observation_huber, 1e-3, kInf, "sigmas: Huber kernel of landmark measurements"},
		{"mapper", "near_miss_measurements", &m.near_miss_measurements, 0, 1, "1: near misses the map verified are measurements of their landmark too; 0: only reported"},
		{"mapper", "relinearize_every", &m.smoother.relinearize_every, 0, 1e9, "smoother updates between re-linearisations"},
		{"vio", "horizontal_sigma_per_sqrt_m", &v.horizontal_sigma_per_sqrt_m, 0, kInf, "m per sqrt(m walked)"},
		{"vio", "vertical_sigma_per_sqrt_m", &v.vertical_sigma_per_sqrt_m, 0, kInf, "m per sqrt(m walked)"},
		{"vio", "translation_sigma_floor", &v.translation_sigma_floor, 1e-9, kInf, "m per keyframe step"},
		{"vio", "yaw_sigma_per_sqrt_m", &v.yaw_sigma_per_sqrt_m, 0, kInf, "rad per sqrt(m walked)"},
		{"vio", "yaw_sigma_floor", &v.yaw_sigma_floor, 1e-9, kInf, "rad per keyframe step"},
		{"vio", "tilt_sigma", &v.tilt_sigma, 1e-9, kInf, "rad per keyframe step, roll and pitch"},
		{"vio", "max_step", &v.max_step, 0, kInf, "m between frames beyond which the VIO jumped"},
		{"vio", "max_gap", &v.max_gap, 0, kInf, "s between frames beyond which the VIO had a gap"},
		{"vio", "jump_sigma", &v.jump_sigma, 1e-6, kInf, "m and rad: how far a jump is trusted"},
		{"vio", "drift_rate_sigma", &v.drift_rate_sigma, 0, 1, "m per m walked: the drift rate's spread, each horizontal axis; the rate is then a state of the smoother (0: steps alone)"},
		{"vio", "drift_rate_vertical_sigma", &v.drift_rate_vertical_sigma, 1e-9, 1, "m per m walked: the drift rate's spread, vertical"},
		{"vio", "drift_rate_correlation_m", &v.drift_rate_correlation_m, 1e-3, kInf, "m walked over which the drift rate decorrelates"},
	};
}

double numberOf(const Key &key)
{
	return std::visit(
		[](auto *p) -> double {
			if constexpr (std::is_same_v<decltype(p), std::string *>)
				return 0.0;
			else
				return static_cast<double>(*p);
		},
		key.target);
}

} /* namespace */

Status validatePipelineConfig(const PipelineConfig &config)
{
	PipelineConfig copy = config;
	for (const Key &key : keysOf(copy)) {
		if (std::holds_alternative<std::string *>(key.target))
			continue;
		const double value = numberOf(key);
		if (!(value >= key.min && value <= key.max))
			return makeError(StatusCode::kOutOfRange, key.section, ".", key.name, ": ", value, " is outside ", key.min, "..",
					 key.max);
	}
	if (config.decoder != "junction" && config.decoder != "tesseract")
		return makeError(StatusCode::kInvalidArgument, "spotter.decoder: '", config.decoder, "' is not junction or tesseract");
	if (config.spotter.regions.min_letter_height > config.spotter.regions.max_letter_height)
		return makeError(StatusCode::kOutOfRange, "spotter.regions_min_letter_height: ", config.spotter.regions.min_letter_height,
				 " is above spotter.regions_max_letter_height ", config.spotter.regions.max_letter_height);
	if (textspot::ProposalSource source; !textspot::parseProposalSource(config.proposals, source))
		return makeError(StatusCode::kInvalidArgument, "spotter.proposals: '", config.proposals, "' is not junctions, regions or both");
	std::vector<float> turns;
	if (Status parsed = textspot::parseAssumedWalls(config.assumed_walls, turns); !parsed)
		return makeError(parsed.code(), "spotter.assumed_walls: ", parsed.message());
	std::vector<std::string> others;
	if (Status parsed = textspot::parseWordList(config.other_words, others); !parsed)
		return makeError(parsed.code(), "spotter.other_words: ", parsed.message());
	if (config.flow_control != "auto" && config.flow_control != "block" && config.flow_control != "drop")
		return makeError(StatusCode::kInvalidArgument, "stages.flow_control: '", config.flow_control, "' is not auto, block or drop");
	return Status::ok();
}

textspot::SpotterConfig spotterConfigOf(const PipelineConfig &config)
{
	textspot::SpotterConfig spotter = config.spotter;
	if (!textspot::parseProposalSource(config.proposals, spotter.source)) /* validated before: junctions else */
		spotter.source = textspot::ProposalSource::kJunctions;
	spotter.regions.keep_without_depth = config.regions_without_depth != 0;
	spotter.decoder.count_letters = config.count_letters != 0;
	spotter.deblur.for_proposals = config.deblur_proposals != 0;
	spotter.decoder.column_polarity = config.column_polarity != 0;
	spotter.decoder.score_on_ink = config.score_on_ink != 0;
	spotter.decoder.verify_near_misses = config.verify_near_misses != 0;
	(void)textspot::parseWordList(config.other_words, spotter.decoder.other_words); /* validated before: none else */
	return spotter;
}

textspot::RectifierConfig rectifierConfigOf(const PipelineConfig &config)
{
	textspot::RectifierConfig rectifier;
	(void)textspot::parseAssumedWalls(config.assumed_walls, rectifier.assumed_walls); /* validated before: none else */
	rectifier.assumed_walls_on_text_side = config.walls_on_text_side != 0;
	return rectifier;
}

Expected<PipelineConfig> readPipelineConfig(const std::string &path)
{
	PipelineConfig config;
	cv::FileStorage fs;
	try {
		if (!fs.open(path, cv::FileStorage::READ))
			return makeError(StatusCode::kNotFound, path, ": cannot open the configuration");
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kParseError, path, ": not a YAML or JSON file OpenCV can read (", e.msg, ")");
	}
	std::vector<Key> keys = keysOf(config);
	const cv::FileNode root = fs.root();
	for (const std::string &section : root.keys()) {
		bool knownSection = false;
		for (const Key &key : keys)
			knownSection = knownSection || section == key.section;
		if (!knownSection)
			return makeError(StatusCode::kParseError, path, ": unknown section '", section, "'");
		const cv::FileNode node = root[section];
		if (!node.isMap())
			return makeError(StatusCode::kParseError, path, ": ", section, ": expected a map of keys");
		for (const std::string &name : node.keys()) {
			Key *match = nullptr;
			for (Key &key : keys)
				if (section == key.section && name == key.name)
					match = &key;
			if (!match)
				return makeError(StatusCode::kParseError, path, ": unknown key '", section, ".", name, "'");
			const cv::FileNode value = node[name];
			if (auto *text = std::get_if<std::string *>(&match->target)) {
				if (!value.isString())
					return makeError(StatusCode::kParseError, path, ": ", section, ".", name, ": expected a string");
				**text = static_cast<std::string>(value);
				continue;
			}
			if (!value.isInt() && !value.isReal())
				return makeError(StatusCode::kParseError, path, ": ", section, ".", name, ": expected a number");
			const double number = value.real();
			const bool integral = !std::holds_alternative<double *>(match->target) && !std::holds_alternative<float *>(match->target);
			if (!std::isfinite(number) || number < match->min || number > match->max || (integral && number != std::floor(number)))
				return makeError(StatusCode::kOutOfRange, path, ": ", section, ".", name, ": ", number, " must be ",
						 integral ? "a whole number " : "", "in ", match->min, "..", match->max);
			std::visit(
				[number](auto *p) {
					if constexpr (!std::is_same_v<decltype(p), std::string *>)
						*p = static_cast<std::remove_pointer_t<decltype(p)>>(number);
				},
				match->target);
		}
	}
	Status valid = validatePipelineConfig(config);
	if (!valid)
		return valid.prepend(path + ": ");
	return config;
}

Status writePipelineConfig(const std::string &path, const PipelineConfig &config)
{
	PipelineConfig copy = config;
	const std::vector<Key> keys = keysOf(copy);
	std::FILE *out = std::fopen(path.c_str(), "w");
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write");
	std::fprintf(out, "%%YAML:1.0\n---\n# Wayword pipeline configuration (docs/CONFIGURATION.md); omitted keys keep these defaults.\n");
	const char *section = "";
	for (const Key &key : keys) {
		if (std::string(section) != key.section) {
			section = key.section;
			std::fprintf(out, "%s:\n", section);
		}
		if (const auto *text = std::get_if<std::string *>(&key.target))
			std::fprintf(out, "   %s: \"%s\"   # %s\n", key.name, (*text)->c_str(), key.help);
		else
			std::fprintf(out, std::holds_alternative<float *>(key.target) ? "   %s: %.6g   # %s\n" : "   %s: %.10g   # %s\n", key.name,
				     numberOf(key), key.help);
	}
	const bool ok = std::fclose(out) == 0;
	return ok ? Status::ok() : makeError(StatusCode::kIoError, path, ": cannot write");
}

} /* namespace wayword::pipeline */
