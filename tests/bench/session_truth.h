// The parts of a session the text-spotter benchmarks read: the lexicon, the RGB frames
// and the ground-truth word quads (words.txt, REPLAY_FORMAT.md), plus the overlap test
// they score detections with. Benchmarks only: the SDK reads sessions through hal.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace wayword::bench {

struct WordTruth {
	std::string text;
	float x0 = 0, y0 = 0, x1 = 0, y1 = 0; /* bounding box of the quad */
	float height = 0;                     /* mean of the left and right edges */
	float quad[8] = {};                   /* u0 v0 .. u3 v3: top-left, top-right, bottom-right, bottom-left */
};

struct Box {
	float x = 0, y = 0, width = 0, height = 0;
};

/* The bounding box of a detection's quad (u0 v0 .. u3 v3; a perspective quad where the word was searched on its wall). */
inline Box quadBounds(const std::array<float, 8> &q)
{
	const float x0 = std::min({q[0], q[2], q[4], q[6]}), x1 = std::max({q[0], q[2], q[4], q[6]});
	const float y0 = std::min({q[1], q[3], q[5], q[7]}), y1 = std::max({q[1], q[3], q[5], q[7]});
	return {x0, y0, x1 - x0, y1 - y0};
}

struct SessionTruth {
	std::vector<std::string> lexicon;
	std::vector<std::pair<std::string, std::string>> rgb; /* timestamp as written, image path relative to the session */
	std::map<std::string, std::vector<WordTruth>> words;  /* by timestamp as written */
	std::map<std::string, float> aspect;                  /* width / height of each sign's word (landmarks_gt.txt) */

	/* How much of its frontal width a true word shows (1: seen head-on); 1 when unknown. */
	float widthShown(const WordTruth &w) const
	{
		const auto it = aspect.find(w.text);
		if (it == aspect.end() || w.height <= 0.0f)
			return 1.0f;
		return (w.x1 - w.x0) / (w.height * it->second);
	}
};

/* Reads lexicon.txt, rgb.txt and words.txt of `dir`; a missing file leaves its part empty. */
inline SessionTruth readSessionTruth(const std::string &dir)
{
	SessionTruth s;
	std::ifstream lexicon(dir + "/lexicon.txt");
	for (std::string line; std::getline(lexicon, line);)
		if (!line.empty() && line[0] != '#')
			s.lexicon.push_back(line);
	std::ifstream rgb(dir + "/rgb.txt");
	for (std::string line; std::getline(rgb, line);) {
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream fields(line);
		std::string t, path;
		fields >> t >> path;
		s.rgb.emplace_back(t, path);
	}
	std::ifstream words(dir + "/words.txt");
	for (std::string line; std::getline(words, line);) {
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream fields(line);
		std::string t;
		WordTruth w;
		float u[8];
		fields >> t >> w.text;
		for (float &v : u)
			fields >> v;
		std::copy(u, u + 8, w.quad);
		w.x0 = std::min({u[0], u[2], u[4], u[6]});
		w.x1 = std::max({u[0], u[2], u[4], u[6]});
		w.y0 = std::min({u[1], u[3], u[5], u[7]});
		w.y1 = std::max({u[1], u[3], u[5], u[7]});
		w.height = 0.5f * (std::hypot(u[6] - u[0], u[7] - u[1]) + std::hypot(u[4] - u[2], u[5] - u[3]));
		s.words[t].push_back(w);
	}
	std::ifstream signs(dir + "/landmarks_gt.txt");
	for (std::string line; std::getline(signs, line);) {
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream fields(line);
		std::string text;
		double x, y, z, nx, ny, nz, width = 0, height = 0;
		if (fields >> text >> x >> y >> z >> nx >> ny >> nz >> width >> height && height > 0)
			s.aspect[text] = static_cast<float>(width / height);
	}
	return s;
}

/* Intersection over union of a box and a true word's bounding box. */
inline float iou(const Box &p, const WordTruth &t)
{
	const float x0 = std::max(p.x, t.x0), y0 = std::max(p.y, t.y0);
	const float x1 = std::min(p.x + p.width, t.x1), y1 = std::min(p.y + p.height, t.y1);
	if (x1 <= x0 || y1 <= y0)
		return 0.0f;
	const float inter = (x1 - x0) * (y1 - y0);
	return inter / (p.width * p.height + (t.x1 - t.x0) * (t.y1 - t.y0) - inter);
}

inline double median(std::vector<double> v)
{
	if (v.empty())
		return 0.0;
	std::sort(v.begin(), v.end());
	return v[v.size() / 2];
}

} /* namespace wayword::bench */
