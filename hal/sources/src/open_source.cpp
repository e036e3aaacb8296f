#include "wayword/hal/open_source.h"

#include <cstdlib>
#include <sstream>
#include <vector>

#include "wayword/hal/replay_source.h"
#ifdef WAYWORD_HAVE_SIM
#include "wayword/hal/sim/sim_source.h"
#endif

namespace wayword::hal {

namespace {

std::vector<std::pair<std::string, std::string>> splitOptions(const std::string &text, char separator)
{
	std::vector<std::pair<std::string, std::string>> options;
	std::stringstream stream(text);
	std::string item;
	while (std::getline(stream, item, separator)) {
		if (item.empty())
			continue;
		const auto eq = item.find('=');
		options.emplace_back(item.substr(0, eq), eq == std::string::npos ? "" : item.substr(eq + 1));
	}
	return options;
}

Expected<double> number(const std::string &uri, const std::string &key, const std::string &value)
{
	char *end = nullptr;
	const double parsed = std::strtod(value.c_str(), &end);
	if (value.empty() || *end != '\0')
		return makeError(StatusCode::kInvalidArgument, "source '", uri, "': ", key, "='", value, "' is not a number");
	return parsed;
}

Expected<std::unique_ptr<Source>> openReplay(const std::string &uri, const std::string &rest)
{
	std::string directory = rest;
	ReplayOptions options;
	if (const auto q = rest.find('?'); q != std::string::npos) {
		directory = rest.substr(0, q);
		for (const auto &[key, value] : splitOptions(rest.substr(q + 1), '&')) {
			if (key != "speed")
				return makeError(StatusCode::kInvalidArgument, "source '", uri, "': unknown replay option '", key,
						 "' (known: speed)");
			Expected<double> speed = number(uri, key, value);
			if (!speed)
				return speed.status();
			options.speed = *speed;
		}
	}
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(directory, options);
	if (!source)
		return source.status();
	return std::unique_ptr<Source>(std::move(*source));
}

Expected<std::unique_ptr<Source>> openSim(const std::string &uri, const std::string &rest)
{
#ifdef WAYWORD_HAVE_SIM
	sim::SimOptions options;
	for (const auto &[key, value] : splitOptions(rest, ',')) {
		if (key == "ideal") {
			options.ideal = true;
			continue;
		}
		if (key == "scene") {
			Expected<sim::Scene> scene = sim::loadScene(value);
			if (!scene)
				return scene.status();
			options.scene = *scene;
			continue;
		}
		Expected<double> parsed = number(uri, key, value);
		if (!parsed)
			return parsed.status();
		if (key == "seed")
			options.seed = static_cast<std::uint64_t>(*parsed);
		else if (key == "laps")
			options.scene.motion.laps = static_cast<int>(*parsed);
		else if (key == "duration")
			options.duration = *parsed;
		else
			return makeError(StatusCode::kInvalidArgument, "source '", uri, "': unknown sim option '", key,
					 "' (known: seed, laps, duration, scene, ideal)");
	}
	Expected<std::unique_ptr<sim::SimSource>> source = sim::SimSource::open(options);
	if (!source)
		return source.status();
	return std::unique_ptr<Source>(std::move(*source));
#else
	(void)rest;
	return makeError(StatusCode::kUnavailable, "source '", uri,
			 "': this build has no simulator (it needs Eigen and OpenCV's freetype module)");
#endif
}

} /* namespace */

Expected<std::unique_ptr<Source>> openSource(const std::string &uri)
{
	if (uri.rfind("sim:", 0) == 0)
		return openSim(uri, uri.substr(4));
	if (uri.rfind("replay:", 0) == 0)
		return openReplay(uri, uri.substr(7));
	if (const auto colon = uri.find(':'); colon != std::string::npos && colon > 1 && uri.find('/') > colon)
		return makeError(StatusCode::kInvalidArgument, "source '", uri, "': unknown scheme '", uri.substr(0, colon),
				 "' (known: replay:, sim:, or a replay directory)");
	return openReplay(uri, uri);
}

} /* namespace wayword::hal */
