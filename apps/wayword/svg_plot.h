#pragma once

// A small SVG plot writer for run reports: lines, shaded bands, markers and
// labels on linear axes with ticks and a legend. Pictures of a run (trajectories
// seen from above, errors over time) that open in any browser.

#include <string>
#include <utility>
#include <vector>

#include "wayword/core/status.h"

namespace wayword::app {

/*
 * SvgPlot: collects series, then renders them into one SVG file.
 *
 * Thread contract: a value type, thread-bound. Ownership: copies what it is given.
 */
class SvgPlot
{
public:
	using Points = std::vector<std::pair<double, double>>;

	SvgPlot(std::string title, std::string x_label, std::string y_label, bool equal_aspect, int width = 960, int height = 640);

	void addLine(const Points &points, const std::string &colour, double stroke_width, const std::string &label);
	/* The region between lower(x) and upper(x), for uncertainty bounds. */
	void addBand(const Points &lower, const Points &upper, const std::string &colour, double opacity, const std::string &label);
	void addMarkers(const Points &points, const std::string &colour, double radius, const std::string &label, bool hollow = false);
	void addLabel(double x, double y, const std::string &text, const std::string &colour);

	Status write(const std::string &path) const;

private:
	struct Series {
		enum class Kind { kLine, kBand, kMarkers } kind;
		Points points;
		Points upper;
		std::string colour;
		double size;
		std::string label;
		bool hollow;
	};
	struct Label {
		double x, y;
		std::string text, colour;
	};
	std::string title_, xLabel_, yLabel_;
	bool equalAspect_;
	int width_, height_;
	std::vector<Series> series_;
	std::vector<Label> labels_;
};

} /* namespace wayword::app */
