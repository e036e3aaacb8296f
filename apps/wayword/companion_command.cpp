// wayword companion: a DDS subscriber that keeps the live landmark map a run
// publishes, prints its changes, and writes it out when it stops.

#include <signal.h>

#include <csignal>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "svg_plot.h"
#include "wayword/pubsub/map_subscriber.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kCompanionOptions = {
	{"duration", "S", "stop after S seconds (default: at Ctrl-C or SIGTERM)"},
	{"map-out", "FILE", "on exit, write the received map in the landmarks.txt format"},
	{"svg", "FILE", "on exit, draw the received map (and the last pose) from above"},
	{"prefix", "PREFIX", "topic prefix (default rt/wayword), as the publishing run uses"},
	{"quiet", nullptr, "no line per landmark change, only the summary"},
	{"help", nullptr, "show this help"},
};

volatile std::sig_atomic_t stopRequested = 0;

void onSignal(int) { stopRequested = 1; }

} /* namespace */

int companionCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "[--duration S] [--map-out FILE] [--svg FILE] [--prefix PREFIX]";
	static const char *kDescription =
		"Subscribes to the map, poses and detections a `wayword run` publishes over DDS (ROS 2\n"
		"topics rt/wayword/...), keeps the live map and prints a line per landmark change\n"
		"('+' new, '~' moved or re-observed, '-' gone). A companion started late receives the\n"
		"whole current map at once. Honours CYCLONEDDS_URI and ROS_DOMAIN_ID like any Cyclone\n"
		"DDS program. On exit (Ctrl-C, SIGTERM, --duration) it writes what it received.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"companion", kUsage, kDescription, kCompanionOptions}, args, exitCode);
	if (!line)
		return exitCode;
	const Expected<double> duration = line->number("duration", 0.0);
	if (!duration || *duration < 0.0 || !line->positional().empty()) {
		std::fprintf(stderr, "wayword companion: --duration takes seconds >= 0 and there are no arguments (see --help)\n");
		return 2;
	}
	pubsub::PubsubConfig config;
	config.topic_prefix = line->value("prefix").value_or(config.topic_prefix);
	Expected<std::unique_ptr<pubsub::MapSubscriber>> created = pubsub::MapSubscriber::create(config);
	if (!created) {
		std::fprintf(stderr, "wayword companion: %s\n", created.status().toString().c_str());
		return 1;
	}
	pubsub::MapSubscriber &subscriber = **created;
	struct sigaction action {};
	action.sa_handler = onSignal;
	sigaction(SIGINT, &action, nullptr);
	sigaction(SIGTERM, &action, nullptr);
	const bool quiet = line->has("quiet");
	std::fprintf(stderr, "companion: listening on domain %d, %s/landmarks\n", subscriber.domain(), config.topic_prefix.c_str());

	std::map<std::uint32_t, pubsub::LandmarkMessage> known;
	std::uint64_t changes = 0;
	const Timestamp start = MonotonicClock::now();
	while (!stopRequested) {
		if (*duration > 0.0 && toSeconds(MonotonicClock::now() - start) >= *duration)
			break;
		Expected<bool> polled = subscriber.poll(100'000'000);
		if (!polled) {
			std::fprintf(stderr, "wayword companion: %s\n", polled.status().toString().c_str());
			return 1;
		}
		if (!*polled)
			continue;
		std::map<std::uint32_t, pubsub::LandmarkMessage> now;
		for (const pubsub::LandmarkMessage &l : subscriber.map())
			now[l.id] = l;
		for (const auto &[id, l] : now) {
			const auto it = known.find(id);
			const char *mark = nullptr;
			if (it == known.end())
				mark = "+";
			else if (it->second.observations != l.observations ||
				 std::hypot(it->second.position[0] - l.position[0], it->second.position[1] - l.position[1],
					    it->second.position[2] - l.position[2]) > 0.05)
				mark = "~";
			if (!mark)
				continue;
			++changes;
			if (!quiet)
				std::printf("%s %u %s %.3f %.3f %.3f (%u readings)\n", mark, id, l.text.data(), l.position[0], l.position[1],
					    l.position[2], l.observations);
		}
		for (const auto &[id, l] : known)
			if (!now.count(id)) {
				++changes;
				if (!quiet)
					std::printf("- %u %s\n", id, l.text.data());
			}
		known = std::move(now);
		std::fflush(stdout);
	}
	const TimingSummary latency = subscriber.latency().summary();
	const pubsub::SubscriberStats &s = subscriber.stats();
	std::fprintf(stderr,
		     "companion: %llu maps, %llu poses, %llu detections received; %zu landmarks, %llu changes; "
		     "publish-to-receive latency median %.2f ms, p99 %.2f ms, max %.2f ms\n",
		     static_cast<unsigned long long>(s.maps), static_cast<unsigned long long>(s.poses),
		     static_cast<unsigned long long>(s.detections), known.size(), static_cast<unsigned long long>(changes), latency.median_ms,
		     latency.p99_ms, latency.max_ms);
	if (const auto path = line->value("map-out")) {
		std::FILE *out = std::fopen(path->c_str(), "w");
		if (!out) {
			std::fprintf(stderr, "wayword companion: %s: cannot write\n", path->c_str());
			return 1;
		}
		std::fprintf(out, "# text landmarks received over DDS: world position (m) and marginal variances (m^2)\n"
				  "# id TEXT x y z sxx syy szz\n");
		for (const auto &[id, l] : known)
			std::fprintf(out, "%u %s %.4f %.4f %.4f %.6g %.6g %.6g\n", id, l.text.data(), l.position[0], l.position[1], l.position[2],
				     l.covariance[0], l.covariance[4], l.covariance[8]);
		std::fclose(out);
	}
	if (const auto path = line->value("svg")) {
		SvgPlot plot("Landmark map received over DDS", "x (m)", "y (m)", true);
		SvgPlot::Points points;
		for (const auto &[id, l] : known) {
			points.emplace_back(l.position[0], l.position[1]);
			plot.addLabel(l.position[0], l.position[1], l.text.data(), "#a02c10");
		}
		plot.addMarkers(points, "#e4572e", 4, "text landmarks");
		if (const auto &pose = subscriber.lastPose())
			plot.addMarkers({{pose->translation[0], pose->translation[1]}}, "#3b7dd8", 6, "last camera pose");
		Status written = plot.write(*path);
		if (!written) {
			std::fprintf(stderr, "wayword companion: %s\n", written.toString().c_str());
			return 1;
		}
	}
	return 0;
}

} /* namespace wayword::app */
