#include "run_spotting.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "wayword/hal/replay_text.h"

namespace wayword::app {

namespace {

struct Box {
	double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
	double area() const { return std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0); }
};

template <typename Quad>
Box boxOf(const Quad &q)
{
	Box b;
	b.x0 = std::min({q[0], q[2], q[4], q[6]}), b.x1 = std::max({q[0], q[2], q[4], q[6]});
	b.y0 = std::min({q[1], q[3], q[5], q[7]}), b.y1 = std::max({q[1], q[3], q[5], q[7]});
	return b;
}

double overlap(const Box &a, const Box &b)
{
	const Box inter{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
	if (inter.x1 <= inter.x0 || inter.y1 <= inter.y0)
		return 0.0;
	return inter.area() / (a.area() + b.area() - inter.area());
}

double sideHeight(const std::array<double, 8> &u)
{
	return 0.5 * (std::hypot(u[6] - u[0], u[7] - u[1]) + std::hypot(u[4] - u[2], u[5] - u[3]));
}

/* Recall over the views of known incidence in each [edges[b], edges[b + 1]) (a last bin ending at 90 also holds 90). */
std::vector<IncidenceRecall> countByIncidence(const std::vector<ViewOutcome> &views, std::span<const double> edges)
{
	std::vector<IncidenceRecall> bins;
	for (std::size_t b = 0; b + 1 < edges.size(); ++b)
		bins.push_back({edges[b], edges[b + 1], {}});
	for (const ViewOutcome &v : views)
		for (IncidenceRecall &bin : bins) {
			const bool in = v.incidence_deg >= bin.from_deg && (v.incidence_deg < bin.to_deg || (bin.to_deg >= 90.0 && v.incidence_deg <= 90.0));
			if (!in)
				continue;
			++bin.counts.words;
			bin.counts.by_spotter += v.read == ViewOutcome::Read::kBySpotter ? 1 : 0;
			bin.counts.with_map += v.read != ViewOutcome::Read::kNot ? 1 : 0;
			break;
		}
	return bins;
}

} /* namespace */

SpottingEvaluation evaluateSpotting(const std::vector<SpottedWord> &published, const std::vector<hal::WordTruth> &truth,
				    const std::vector<Timestamp> &frames, double minHeight, const IncidenceOf &incidenceOf)
{
	SpottingEvaluation e;
	e.frames = static_cast<int>(frames.size());
	const auto mapped = [&](Timestamp t) { return std::binary_search(frames.begin(), frames.end(), t); };
	/* Published words by time (they come in time order per frame; sorted to be sure). */
	std::vector<const SpottedWord *> byTime;
	for (const SpottedWord &w : published)
		if (mapped(w.timestamp))
			byTime.push_back(&w);
	std::stable_sort(byTime.begin(), byTime.end(), [](const SpottedWord *a, const SpottedWord *b) { return a->timestamp < b->timestamp; });
	const auto inFrame = [&](Timestamp t) {
		const auto from = std::lower_bound(byTime.begin(), byTime.end(), t, [](const SpottedWord *w, Timestamp x) { return w->timestamp < x; });
		const auto to = std::upper_bound(from, byTime.end(), t, [](Timestamp x, const SpottedWord *w) { return x < w->timestamp; });
		return std::pair{from, to};
	};
	std::vector<const hal::WordTruth *> truths;
	for (const hal::WordTruth &t : truth)
		if (mapped(t.timestamp))
			truths.push_back(&t);
	std::stable_sort(truths.begin(), truths.end(), [](const hal::WordTruth *a, const hal::WordTruth *b) { return a->timestamp < b->timestamp; });

	/* Precision: each published word against the true words of its frame. */
	for (const SpottedWord *w : byTime) {
		const auto from = std::lower_bound(truths.begin(), truths.end(), w->timestamp, [](const hal::WordTruth *t, Timestamp x) { return t->timestamp < x; });
		bool right = false;
		for (auto it = from; it != truths.end() && (*it)->timestamp == w->timestamp && !right; ++it)
			right = hal::replay_text::textOfToken((*it)->text) == w->text && overlap(boxOf(w->quad), boxOf((*it)->quad)) >= 0.5;
		(w->tracked ? e.tracked : w->near_miss ? e.near_misses : e.accepted) += 1;
		(w->tracked ? e.tracked_right : w->near_miss ? e.near_misses_right : e.accepted_right) += right ? 1 : 0;
	}
	/* Recall: each true word tall enough, read by an accepted word, by a verified near miss, or by the tracker. */
	for (const hal::WordTruth *t : truths) {
		if (sideHeight(t->quad) < minHeight)
			continue;
		const std::string text = hal::replay_text::textOfToken(t->text);
		const Box box = boxOf(t->quad);
		bool accepted = false, nearMiss = false, tracked = false;
		const auto [from, to] = inFrame(t->timestamp);
		for (auto it = from; it != to; ++it)
			if ((*it)->text == text && overlap(boxOf((*it)->quad), box) >= 0.5)
				((*it)->tracked ? tracked : (*it)->near_miss ? nearMiss : accepted) = true;
		const double incidence = incidenceOf ? incidenceOf(*t) : -1.0;
		const ViewOutcome::Read read = accepted ? ViewOutcome::Read::kBySpotter
					       : nearMiss ? ViewOutcome::Read::kByMap
					       : tracked  ? ViewOutcome::Read::kByTracker
							  : ViewOutcome::Read::kNot;
		e.views.push_back({read, t->timestamp, text, incidence});
		const double letterWidth = (box.x1 - box.x0) / static_cast<double>(std::max<std::size_t>(1, text.size()));
		for (RecallCounts *counts : {&e.all, letterWidth >= 12.0 ? &e.legible : nullptr}) {
			if (!counts)
				continue;
			++counts->words;
			counts->by_spotter += accepted ? 1 : 0;
			counts->with_map += accepted || nearMiss || tracked ? 1 : 0;
		}
	}
	/* The bands, and the views within 70 degrees of head-on, from the views' incidences. */
	if (incidenceOf) {
		constexpr double kBands[] = {0.0, 45.0, 60.0, 70.0, 80.0, 90.0};
		constexpr double kHeadOn[] = {0.0, 70.0};
		e.by_incidence = countByIncidence(e.views, kBands);
		e.within_70_deg = countByIncidence(e.views, kHeadOn).front().counts;
	}
	return e;
}

std::vector<IncidenceRecall> recallByIncidence(const std::vector<ViewOutcome> &views, double width_deg)
{
	if (!(width_deg > 0.0))
		return {};
	std::vector<double> edges;
	const int count = static_cast<int>(std::ceil(90.0 / width_deg - 1e-9));
	for (int b = 0; b < count; ++b)
		edges.push_back(b * width_deg);
	edges.push_back(90.0);
	return countByIncidence(views, edges);
}

} /* namespace wayword::app */
