#pragma once

// A small argument parser for the subcommands: "--flag", "--key value",
// "--key=value" and positional arguments, with errors that name the argument.

#include <optional>
#include <string>
#include <vector>

#include "wayword/core/status.h"

namespace wayword::app {

/* A subcommand's option table entry, also the source of its --help text. */
struct OptionSpec {
	const char *name;      /* without the leading "--" */
	const char *valueName; /* nullptr for a flag */
	const char *help;
};

class CommandLine
{
public:
	/* Parses args (without the program and subcommand names) against `options`. */
	static Expected<CommandLine> parse(const std::vector<std::string> &args,
					   const std::vector<OptionSpec> &options);

	bool has(const std::string &name) const;
	std::optional<std::string> value(const std::string &name) const;
	Expected<double> number(const std::string &name, double fallback) const;
	const std::vector<std::string> &positional() const { return positional_; }

private:
	std::vector<std::pair<std::string, std::string>> values_;
	std::vector<std::string> flags_;
	std::vector<std::string> positional_;
};

/*
 * --exposure-ms MS (the camera's exposure, which the motion deblur needs) into `ms`,
 * left as it is without the option. False, with a message naming the command, where
 * the build has no VIO motion model (`available` false) and the option is given, or
 * for anything but 0-1000 ms.
 */
bool readExposureMs(const CommandLine &line, const char *command, bool available, double &ms);

/* Prints "usage: wayword NAME USAGE", the description and the options table. */
void printHelp(const char *name, const char *usage, const char *description,
	       const std::vector<OptionSpec> &options);

/* What a subcommand tells its users: name, usage line, description, options. */
struct CommandSpec {
	const char *name;
	const char *usage;
	const char *description;
	const std::vector<OptionSpec> &options;
};

/*
 * The start every subcommand shares: parses `args`; on a usage error prints it
 * ("wayword NAME: ...") and sets `exit_code` to 2, on --help prints the help and sets
 * it to 0; in both cases returns nothing and the command returns `exit_code`.
 */
std::optional<CommandLine> parseCommand(const CommandSpec &spec, const std::vector<std::string> &args,
					int &exit_code);

} /* namespace wayword::app */
