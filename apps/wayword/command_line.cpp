#include "command_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace wayword::app {

Expected<CommandLine> CommandLine::parse(const std::vector<std::string> &args,
					 const std::vector<OptionSpec> &options)
{
	CommandLine line;
	bool onlyPositional = false;
	for (std::size_t i = 0; i < args.size(); ++i) {
		const std::string &arg = args[i];
		if (onlyPositional || arg.size() < 3 || arg.compare(0, 2, "--") != 0) {
			if (arg == "--") {
				onlyPositional = true;
				continue;
			}
			if (!onlyPositional && arg.size() > 1 && arg[0] == '-' && arg != "-")
				return makeError(StatusCode::kInvalidArgument, "unknown option '", arg,
						 "' (options are spelled --name; see --help)");
			line.positional_.push_back(arg);
			continue;
		}
		std::string name = arg.substr(2);
		std::optional<std::string> inlineValue;
		if (const auto eq = name.find('='); eq != std::string::npos) {
			inlineValue = name.substr(eq + 1);
			name = name.substr(0, eq);
		}
		const auto spec = std::find_if(options.begin(), options.end(),
					       [&](const OptionSpec &o) { return name == o.name; });
		if (spec == options.end())
			return makeError(StatusCode::kInvalidArgument, "unknown option '--", name,
					 "' (see --help)");
		if (!spec->valueName) {
			if (inlineValue)
				return makeError(StatusCode::kInvalidArgument, "option '--", name,
						 "' takes no value");
			line.flags_.push_back(name);
			continue;
		}
		if (!inlineValue) {
			if (i + 1 >= args.size())
				return makeError(StatusCode::kInvalidArgument, "option '--", name,
						 "' needs a value ", spec->valueName);
			inlineValue = args[++i];
		}
		line.values_.emplace_back(name, *inlineValue);
	}
	return line;
}

bool CommandLine::has(const std::string &name) const
{
	return std::find(flags_.begin(), flags_.end(), name) != flags_.end() || value(name).has_value();
}

std::optional<std::string> CommandLine::value(const std::string &name) const
{
	for (auto it = values_.rbegin(); it != values_.rend(); ++it)
		if (it->first == name)
			return it->second;
	return std::nullopt;
}

Expected<double> CommandLine::number(const std::string &name, double fallback) const
{
	const std::optional<std::string> text = value(name);
	if (!text)
		return fallback;
	char *end = nullptr;
	const double parsed = std::strtod(text->c_str(), &end);
	if (text->empty() || *end != '\0' || !std::isfinite(parsed))
		return makeError(StatusCode::kInvalidArgument, "option '--", name, "': '", *text,
				 "' is not a number");
	return parsed;
}

bool readExposureMs(const CommandLine &line, const char *command, bool available, double &ms)
{
	if (!available && line.has("exposure-ms")) {
		std::fprintf(stderr, "wayword %s: --exposure-ms: this build has no VIO motion model (the pipeline library)\n", command);
		return false;
	}
	const Expected<double> value = line.number("exposure-ms", ms);
	if (!value || *value < 0.0 || *value > 1000.0) {
		std::fprintf(stderr, "wayword %s: --exposure-ms takes milliseconds from 0 to 1000\n", command);
		return false;
	}
	ms = *value;
	return true;
}

void printHelp(const char *name, const char *usage, const char *description,
	       const std::vector<OptionSpec> &options)
{
	std::printf("usage: wayword %s %s\n\n%s\n", name, usage, description);
	if (options.empty())
		return;
	std::printf("\noptions:\n");
	for (const OptionSpec &option : options) {
		std::string left = std::string("--") + option.name;
		if (option.valueName)
			left += std::string(" ") + option.valueName;
		std::printf("  %-22s %s\n", left.c_str(), option.help);
	}
}

std::optional<CommandLine> parseCommand(const CommandSpec &spec, const std::vector<std::string> &args,
					int &exit_code)
{
	Expected<CommandLine> line = CommandLine::parse(args, spec.options);
	if (!line) {
		std::fprintf(stderr, "wayword %s: %s\n", spec.name, line.status().message().c_str());
		exit_code = 2;
		return std::nullopt;
	}
	if (line->has("help")) {
		printHelp(spec.name, spec.usage, spec.description, spec.options);
		exit_code = 0;
		return std::nullopt;
	}
	return std::move(*line);
}

} /* namespace wayword::app */
