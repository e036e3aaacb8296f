#pragma once

#include <string>

#include "wayword/core/status.h"
#include "wayword/geometry/word_point.h"
#include "wayword/mapping/text_mapper.h"
#include "wayword/pipeline/sign_tracker.h"
#include "wayword/textspot/text_spotter.h"

namespace wayword::pipeline {

/* Where each stage runs and how much its queues hold. */
struct StageConfig {
	int source_core = -1;    /* -1: let the scheduler choose */
	int spotter_core = -1;
	int mapper_core = -1;
	int publisher_core = -1;
	int frame_queue = 4;     /* frames waiting for the spotter (the source's pool has 8) */
	int word_queue = 64;     /* frames of words waiting for the mapper */
	int event_queue = 4096;  /* VIO poses and frame times waiting for the mapper */
	int publish_queue = 256; /* map updates waiting for the publishers */
};

/*
 * Everything a run is configured by, with the defaults documented in
 * docs/CONFIGURATION.md and written out by `wayword run --write-config FILE`.
 */
struct PipelineConfig {
	StageConfig stages;
	std::string decoder = "junction";    /* junction or tesseract */
	std::string models;                  /* junction-decoder models (`wayword train`) added at start-up; "" none */
	std::string proposals = "junctions"; /* word proposals: junctions (Algorithm 1), regions (Algorithm 2) or both */
	int regions_without_depth = 0;       /* 1: region proposals also where the depth camera sees nothing */
	int rectify = 1;                     /* 1: word windows rectified onto their wall from the depth frame before decoding */
	int count_letters = 1;               /* 1: a searched word whose placement holds more letters than it has is refused */
	int column_polarity = 1;             /* 1: the decoder tells the letters' level from the columns outside walls beside a plate */
	int score_on_ink = 1;                /* 1: a searched word is scored again with its ends on its ink, the better counting */
	int verify_near_misses = 1;          /* 1: a near miss its word's learned verifier (in spotter.models) passes is accepted */
	/*
	 * Walls assumed where the depth frame shows none under a window: degrees each is
	 * turned from facing the camera, comma-separated (the default: head-on and 77
	 * degrees either way, past the depth camera's 75-degree grazing limit); "none" or
	 * empty: such windows are decoded as they are (docs/CONFIGURATION.md weighs them).
	 */
	std::string assumed_walls = "0,77,-77";
	/* 1: turned walls are tried only on the side the text's taper shows (RectifierConfig::assumed_walls_on_text_side). */
	int walls_on_text_side = 1;
	/*
	 * The site's other sign words, comma-separated ("EXIT, STAIRS, NO SMOKING"): not
	 * landmarks, but read against the lexicon, so that a sign showing one of them is
	 * not taken for the lexicon word nearest to it (docs/CONFIGURATION.md). Empty: none.
	 */
	std::string other_words;
	/*
	 * ms: the RGB camera's exposure. Each frame is deconvolved for the image motion
	 * the VIO shows over it (textspot::MotionDeblur): a walker turning the head blurs
	 * a frame by a few pixels along the axis a sign on a side wall is foreshortened
	 * along. 12 is the simulated phone's (docs/RESULTS.md); 0: off.
	 */
	double deblur_exposure_ms = 12.0;
	int deblur_proposals = 0; /* 1: the word proposals see the deconvolved frame too; 0: only the decoder does, where the windows lie */
	/*
	 * Stricter acceptance than the spotter's own defaults: a false word costs a
	 * spurious landmark, a missed one only a later reading (measured in
	 * docs/RESULTS.md: rectified and searched windows read at 0.88 / 0.95 with
	 * rendered models gave 19 of 25 signs, 3 spurious; at 0.84 / 0.92, 83 % precision).
	 */
	textspot::SpotterConfig spotter = [] {
		textspot::SpotterConfig c;
		c.decoder.accept_score = 0.88f;
		c.decoder.short_word_score = 0.95f;
		/* Four letters too: FOUR is what a bold serif EQUAL or a cut-off word most often reads as (precision 0.976 -> 1.00, 2 of 84 right words lost; docs/BENCHMARKS.md). */
		c.decoder.short_word_letters = 4;
		/*
		 * Readings refused at 0.6 or more go to the map, which keeps one only inside the
		 * gate of a landmark of its word (the first paper's section F; docs/RESULTS.md).
		 */
		c.decoder.near_miss_score = 0.6f;
		c.max_near_misses = 8;
		return c;
	}();
	geometry::WordPointConfig depth;
	/*
	 * Signs followed from the frames they are read in into the frames before and after
	 * (SignTracker, with the sign readers of spotter.models; docs/PIPELINE.md).
	 */
	TrackerConfig tracker;
	/*
	 * The mapper's own defaults: three readings confirm a word. Two were taken while
	 * the spotter read little (15 of 25 signs mapped against 7), but now it maps all 25
	 * either way, and with two a plate read twice in two frames as a lexicon word (ROOM
	 * 219 as YEARS, STORAGE as SCORE) became a landmark with some trainings' models.
	 */
	mapping::MapperConfig mapper;
	/*
	 * Replays (not live devices) may hold the source back when the spotter is busy
	 * instead of dropping frames: results then do not depend on machine load.
	 * "auto": on for replays delivered as fast as possible, off when paced or live.
	 */
	std::string flow_control = "auto";   /* auto, block or drop */
};

/*
 * Reads a YAML (or JSON) configuration through OpenCV's FileStorage. Keys it omits
 * keep their defaults; an unknown key, a value of the wrong type or out of range is
 * an error naming the file and the key ("run.yaml: mapper.gate_chi2: must be > 0").
 */
Expected<PipelineConfig> readPipelineConfig(const std::string &path);

/* Writes every key with its current value (the documented defaults for {}). */
Status writePipelineConfig(const std::string &path, const PipelineConfig &config);

/* The spotter configuration a pipeline runs: config.spotter with the proposal source of spotter.proposals. */
textspot::SpotterConfig spotterConfigOf(const PipelineConfig &config);
/* The rectifier configuration a pipeline runs: the defaults with the walls of spotter.assumed_walls. */
textspot::RectifierConfig rectifierConfigOf(const PipelineConfig &config);
/* Range checks of a configuration built in code. */
Status validatePipelineConfig(const PipelineConfig &config);

} /* namespace wayword::pipeline */
