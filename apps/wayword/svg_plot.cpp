#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace wayword::app {

namespace {

std::string escape(const std::string &text)
{
	std::string out;
	for (const char c : text) {
		switch (c) {
		case '<': out += "&lt;"; break;
		case '>': out += "&gt;"; break;
		case '&': out += "&amp;"; break;
		default: out += c;
		}
	}
	return out;
}

/* A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks. */
double tickStep(double span, int count)
{
	if (!(span > 0.0))
		return 1.0;
	const double raw = span / count;
	const double power = std::pow(10.0, std::floor(std::log10(raw)));
	const double fraction = raw / power;
	return (fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0) * power;
}

std::string number(double v)
{
	char text[32];
	std::snprintf(text, sizeof(text), "%g", std::abs(v) < 1e-12 ? 0.0 : v);
	return text;
}

} /* namespace */

SvgPlot::SvgPlot(std::string title, std::string x_label, std::string y_label, bool equal_aspect, int width, int height)
	: title_(std::move(title)), xLabel_(std::move(x_label)), yLabel_(std::move(y_label)), equalAspect_(equal_aspect), width_(width),
	  height_(height)
{
}

void SvgPlot::addLine(const Points &points, const std::string &colour, double stroke_width, const std::string &label)
{
	series_.push_back({Series::Kind::kLine, points, {}, colour, stroke_width, label, false});
}

void SvgPlot::addBand(const Points &lower, const Points &upper, const std::string &colour, double opacity, const std::string &label)
{
	series_.push_back({Series::Kind::kBand, lower, upper, colour, opacity, label, false});
}

void SvgPlot::addMarkers(const Points &points, const std::string &colour, double radius, const std::string &label, bool hollow)
{
	series_.push_back({Series::Kind::kMarkers, points, {}, colour, radius, label, hollow});
}

void SvgPlot::addLabel(double x, double y, const std::string &text, const std::string &colour) { labels_.push_back({x, y, text, colour}); }

Status SvgPlot::write(const std::string &path) const
{
	double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
	auto extend = [&](const Points &points) {
		for (const auto &[x, y] : points) {
			if (!std::isfinite(x) || !std::isfinite(y))
				continue;
			x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
		}
	};
	for (const Series &s : series_)
		extend(s.points), extend(s.upper);
	if (!(x1 >= x0))
		x0 = 0, x1 = 1, y0 = 0, y1 = 1;
	if (x1 - x0 < 1e-9)
		x1 = x0 + 1;
	if (y1 - y0 < 1e-9)
		y1 = y0 + 1;
	const double padX = 0.04 * (x1 - x0), padY = 0.06 * (y1 - y0);
	x0 -= padX, x1 += padX, y0 -= padY, y1 += padY;
	const double left = 70, right = 190, top = 40, bottom = 50;
	const double plotW = width_ - left - right, plotH = height_ - top - bottom;
	double sx = plotW / (x1 - x0), sy = plotH / (y1 - y0);
	if (equalAspect_) {
		const double s = std::min(sx, sy);
		/* Widen the short axis around its centre so one metre is one metre both ways. */
		const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
		x0 = cx - 0.5 * plotW / s, x1 = cx + 0.5 * plotW / s, y0 = cy - 0.5 * plotH / s, y1 = cy + 0.5 * plotH / s;
		sx = sy = s;
	}
	auto X = [&](double x) { return left + (x - x0) * sx; };
	auto Y = [&](double y) { return top + plotH - (y - y0) * sy; };

	std::ostringstream svg;
	svg.precision(6);
	svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_ << "\" viewBox=\"0 0 " << width_ << ' '
	    << height_ << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
	svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
	svg << "<text x=\"" << left << "\" y=\"24\" font-size=\"15\" font-weight=\"bold\">" << escape(title_) << "</text>\n";
	/* Grid and ticks. */
	const double stepX = tickStep(x1 - x0, 8), stepY = tickStep(y1 - y0, 6);
	for (double x = std::ceil(x0 / stepX) * stepX; x <= x1; x += stepX) {
		svg << "<line x1=\"" << X(x) << "\" y1=\"" << top << "\" x2=\"" << X(x) << "\" y2=\"" << top + plotH
		    << "\" stroke=\"#e4e4e4\"/>\n";
		svg << "<text x=\"" << X(x) << "\" y=\"" << top + plotH + 16 << "\" text-anchor=\"middle\">" << number(x) << "</text>\n";
	}
	for (double y = std::ceil(y0 / stepY) * stepY; y <= y1; y += stepY) {
		svg << "<line x1=\"" << left << "\" y1=\"" << Y(y) << "\" x2=\"" << left + plotW << "\" y2=\"" << Y(y)
		    << "\" stroke=\"#e4e4e4\"/>\n";
		svg << "<text x=\"" << left - 6 << "\" y=\"" << Y(y) + 4 << "\" text-anchor=\"end\">" << number(y) << "</text>\n";
	}
	svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plotW << "\" height=\"" << plotH
	    << "\" fill=\"none\" stroke=\"#888\"/>\n";
	svg << "<text x=\"" << left + plotW / 2 << "\" y=\"" << height_ - 12 << "\" text-anchor=\"middle\">" << escape(xLabel_) << "</text>\n";
	svg << "<text transform=\"translate(18," << top + plotH / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << escape(yLabel_)
	    << "</text>\n";
	svg << "<svg x=\"" << left << "\" y=\"" << top << "\" width=\"" << plotW << "\" height=\"" << plotH << "\" viewBox=\"" << left << ' '
	    << top << ' ' << plotW << ' ' << plotH << "\">\n";
	for (const Series &s : series_) {
		if (s.kind == Series::Kind::kBand) {
			svg << "<polygon fill=\"" << s.colour << "\" fill-opacity=\"" << s.size << "\" stroke=\"none\" points=\"";
			for (const auto &[x, y] : s.points)
				svg << X(x) << ',' << Y(y) << ' ';
			for (auto it = s.upper.rbegin(); it != s.upper.rend(); ++it)
				svg << X(it->first) << ',' << Y(it->second) << ' ';
			svg << "\"/>\n";
		} else if (s.kind == Series::Kind::kLine) {
			svg << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"" << s.size << "\" stroke-linejoin=\"round\" points=\"";
			for (const auto &[x, y] : s.points)
				svg << X(x) << ',' << Y(y) << ' ';
			svg << "\"/>\n";
		} else {
			for (const auto &[x, y] : s.points)
				svg << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(y) << "\" r=\"" << s.size << "\" "
				    << (s.hollow ? "fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"1.5\"" : "fill=\"" + s.colour + "\"") << "/>\n";
		}
	}
	for (const Label &l : labels_)
		svg << "<text x=\"" << X(l.x) + 4 << "\" y=\"" << Y(l.y) - 4 << "\" fill=\"" << l.colour << "\" font-size=\"10\">" << escape(l.text)
		    << "</text>\n";
	svg << "</svg>\n";
	/* Legend. */
	double ly = top + 10;
	for (const Series &s : series_) {
		if (s.label.empty())
			continue;
		const double lx = left + plotW + 14;
		if (s.kind == Series::Kind::kMarkers)
			svg << "<circle cx=\"" << lx + 10 << "\" cy=\"" << ly << "\" r=\"4\" fill=\"" << (s.hollow ? "none" : s.colour) << "\" stroke=\""
			    << s.colour << "\"/>\n";
		else if (s.kind == Series::Kind::kBand)
			svg << "<rect x=\"" << lx << "\" y=\"" << ly - 6 << "\" width=\"20\" height=\"12\" fill=\"" << s.colour << "\" fill-opacity=\""
			    << s.size << "\"/>\n";
		else
			svg << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 20 << "\" y2=\"" << ly << "\" stroke=\"" << s.colour
			    << "\" stroke-width=\"3\"/>\n";
		svg << "<text x=\"" << lx + 26 << "\" y=\"" << ly + 4 << "\">" << escape(s.label) << "</text>\n";
		ly += 20;
	}
	svg << "</svg>\n";
	std::ofstream out(path);
	out << svg.str();
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write");
	return Status::ok();
}

} /* namespace wayword::app */
