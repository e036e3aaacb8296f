#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wayword/core/clock.h"
#include "wayword/core/status.h"
#include "wayword/geometry/pinhole_camera.h"
#include "wayword/geometry/word_point.h"
#include "wayword/textspot/sign_reader.h"

namespace wayword::pipeline {

struct TrackerConfig {
	int enabled = 1;
	/*
	 * Past frames kept (their grey image, depth frame and VIO pose), in which a sign read
	 * now is read back: 3 s at 5 Hz. The main job read 0.842 of its words with 5, 0.847
	 * with 10, 0.850 with 15 and 0.851 with 20 (docs/RESULTS.md).
	 */
	int frames = 15;
	int max_tracks = 16;          /* signs followed at once (more: the stalest is let go, counted) */
	int max_walls = 256;          /* signs whose wall plane is remembered (more: the stalest forgotten) */
	int max_readings = 16;        /* tracked readings handed on a frame at most (more: counted) */
	/* Consecutive frames a sign may go unread before its track ends. */
	int max_misses = 0;
	/* m: a word accepted this near a track of its word renews that track. */
	double renew_radius = 0.5;
	/* A word's corners are cut with its wall's plane only where the ray meets it at least this steeply (|cos|). */
	double min_ray_cosine = 0.05;
	/*
	 * m: depth readings inside a predicted quad this much (and a tenth of the range)
	 * nearer than the sign's wall are an occluder (a corner hiding part of the word);
	 * min_occluder_readings of them refuse the reading. Truth, and a user, count a
	 * word only in full view; its sign reader still knows FOUR with the F hidden.
	 */
	double occluder_gap = 0.3;
	int min_occluder_readings = 3;
	/*
	 * The sign reader's logit 1 (odds of 2.7 to 1), not its own default 2: the prediction
	 * is a prior, the word read a frame away on this wall. On an unseen walk 0 read a
	 * plate outside the lexicon (STAIRS) as YEARS through ten frames (docs/RESULTS.md).
	 */
	textspot::SignReaderConfig reader = [] {
		textspot::SignReaderConfig c;
		c.min_logit = 1.0f;
		return c;
	}();
};

/* One word the tracker read: in this frame, or back in one kept. */
struct TrackedReading {
	Timestamp timestamp = 0;
	int word = -1;
	float logit = 0.0f;
	std::array<float, 8> quad{};
};

struct TrackerStats {
	std::uint64_t tracks_started = 0;
	std::uint64_t tracks_renewed = 0;
	std::uint64_t tracks_let_go = 0;      /* over max_tracks: the stalest ended */
	std::uint64_t seeds_without_plane = 0; /* accepted words without a depth plane, nor a remembered one (no track) */
	std::uint64_t seeds_on_remembered = 0; /* accepted words without a depth plane, tracked on their sign's remembered wall */
	std::uint64_t seeds_refused = 0;      /* accepted words their sign reader does not read there: no track (a misreading, often) */
	std::uint64_t reads = 0;              /* predicted quads read (a search each) */
	std::uint64_t read_forward = 0;       /* of those read as their word: in the frame after a reading */
	std::uint64_t read_back = 0;          /* and in a kept frame before the sign's reading */
	std::uint64_t off_frame = 0;          /* predictions outside the frame, behind the camera, or too small */
	std::uint64_t occluded = 0;           /* predictions with a nearer surface over them in the depth frame: not read */
	std::uint64_t readings_dropped = 0;   /* over max_readings in a frame */
};

/*
 * SignTracker: follows each sign the spotter reads through the frames before and
 * after, and reads it there with its word's SignReader. Word windows miss most views
 * of a sign at a grazing angle (a few pixels a letter leave no junctions), but a sign
 * read in one frame is where the VIO and its wall say in the next: its quad's corners
 * are cut with the plane the depth frame fitted under it, held in the VIO's world
 * frame, and projected into each frame by that frame's VIO pose (over a few frames the
 * VIO drifts by millimetres). Forward, a track is read in each new frame until it is
 * missed; back, a sign read now is read in the kept frames before, newest first, until
 * one misses (those readings come a frame or more late: a word for the map to show, and
 * the user, at its own time). A place where a word was accepted or already tracked is
 * not read again for that word; a near miss there is (the map verifies few of them:
 * the pipeline publishes one reading of a word at a place).
 *
 * Memory: the ring of frames (frames x max_width x max_height bytes, and their depth
 * frames), tracks, remembered walls and
 * readings are allocated in the constructor; no call allocates after. Thread contract:
 * thread-bound (the spotter's thread). Ownership: owns its ring, copies of the frames.
 */
class SignTracker
{
public:
	/* The RGB camera, the depth camera and T_rgb_depth (the depth frames' registration), the largest RGB frame. */
	SignTracker(const geometry::PinholeCamera &rgb, const geometry::PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth, std::size_t words,
		    int max_width, int max_height, const TrackerConfig &config);

	/* The sign readers (JunctionDecoder::signReaders()); without any the tracker reads nothing. */
	Status setModels(const textspot::PlacementVerifier &readers);
	bool active() const { return config_.enabled != 0 && reader_.models() > 0; }

	/* A new frame, once the spotter has read it, and its depth frame (pixels null: none): kept, and the readings of the last frame cleared. */
	void beginFrame(const cv::Mat &gray, Timestamp timestamp, const Eigen::Isometry3d &T_world_camera, const geometry::DepthImageView &depth);
	/*
	 * A word the spotter accepted in this frame, with the plane depth fitted under it
	 * (a point on it and its normal, camera frame; null: none): where its sign reader
	 * reads it there too, it starts or renews its sign's track; its place is not read
	 * again either way.
	 */
	void accepted(int word, const std::array<float, 8> &quad, const Eigen::Vector3d *point, const Eigen::Vector3d *normal);
	/* Reads the tracks in this frame and the new ones back in the kept frames; readings() then holds what it read. */
	void finishFrame();

	std::span<const TrackedReading> readings() const { return {readings_.data(), readingCount_}; }
	const TrackerStats &stats() const { return stats_; }
	std::size_t tracks() const { return trackCount_; }

private:
	struct Mark {
		int word = -1;
		std::array<float, 8> quad{};
	};
	struct Slot {
		cv::Mat gray;  /* the largest frame's size; the frame itself in its top-left `size` */
		cv::Size size;
		Timestamp timestamp = 0;
		Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
		std::vector<Mark> marks; /* capacity kMarksPerFrame */
		std::vector<std::uint16_t> depth; /* the depth frame's raw readings, the depth camera's size; empty: none */
		double depthScale = 1000.0;
		bool hasDepth = false;
		std::size_t markCount = 0;
		bool valid = false;
		cv::Mat frame() const { return gray(cv::Rect(0, 0, size.width, size.height)); }
	};
	/* A sign's wall as depth last showed it, in the VIO's world: a plane is all a later view without depth needs (drift along the wall does not move it). */
	struct Wall {
		int word = -1;
		Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
		Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();
		std::uint64_t seen = 0;
	};
	struct Track {
		int word = -1;
		std::array<Eigen::Vector3d, 4> corners_world{};
		std::uint64_t last_read = 0; /* frame sequence of its last reading (accepted or tracked) */
		int misses = 0;
		bool fresh = false;         /* started or renewed this frame: read back */
	};

	Slot &slot(std::size_t back) { return ring_[(head_ + ring_.size() - back) % ring_.size()]; }
	bool predict(const Track &track, const Slot &slot, std::array<float, 8> &quad) const;
	/* The quad's corners cut with a plane (camera frame), into the world; false where a ray meets it too flat. */
	bool cornersOn(const std::array<float, 8> &quad, const Eigen::Vector3d &point, const Eigen::Vector3d &normal, const Eigen::Isometry3d &T_world_camera,
		       std::array<Eigen::Vector3d, 4> &corners) const;
	void rememberWall(int word, const Eigen::Vector3d &centre_world, const Eigen::Vector3d &normal_world);
	/* The remembered wall of a sign of `word` whose centre falls inside the quad grown by its height; null: none. */
	const Wall *wallUnder(int word, const std::array<float, 8> &quad, const Slot &slot) const;
	void startTrack(Track &seed);
	bool marked(const Slot &slot, int word, const std::array<float, 8> &quad) const;
	/* Whether the slot's depth frame shows a nearer surface over the track's quad (`quad`: its prediction there). */
	bool occluded(const Track &track, const Slot &slot, const std::array<float, 8> &quad) const;
	void mark(Slot &slot, int word, const std::array<float, 8> &quad);
	/* Reads a track in a kept frame; true where it was read (and handed on). */
	bool readIn(Slot &slot, const Track &track, bool back);

	static constexpr std::size_t kMarksPerFrame = 64;
	geometry::PinholeCamera camera_, depthCamera_;
	Eigen::Isometry3d T_rgb_depth_, T_depth_rgb_;
	TrackerConfig config_;
	textspot::SignReader reader_;
	std::vector<Slot> ring_;
	std::size_t head_ = 0, filled_ = 0;
	std::uint64_t sequence_ = 0;
	std::vector<Wall> walls_;
	std::size_t wallCount_ = 0;
	std::vector<Track> tracks_;
	std::size_t trackCount_ = 0;
	std::vector<TrackedReading> readings_;
	std::size_t readingCount_ = 0;
	TrackerStats stats_;
};

} /* namespace wayword::pipeline */
