// wayword: the command-line entry point of the SDK (git-style subcommands).

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.h"

namespace {

struct Subcommand {
	const char *name;
	int (*run)(const std::vector<std::string> &args);
	const char *summary;
};

constexpr Subcommand kSubcommands[] = {
	{"inspect", wayword::app::inspectCommand, "validate a replay directory and show what it holds"},
#ifdef WAYWORD_HAVE_SIM
	{"sim", wayword::app::simCommand, "render a simulated Tango-like session into a replay directory"},
#endif
	{"spot", wayword::app::spotCommand, "spot lexicon words in a replay or in images (junction features)"},
	{"decode", wayword::app::decodeCommand, "read word crops with the junction decoder"},
	{"train", wayword::app::trainCommand, "learn junction-decoder models from a session with ground truth"},
#ifdef WAYWORD_HAVE_PIPELINE
	{"run", wayword::app::runCommand, "text-SLAM end to end on a replay or the simulated device"},
#endif
#ifdef WAYWORD_HAVE_PUBSUB
	{"companion", wayword::app::companionCommand, "subscribe to a run's DDS topics: live map, changes, map on exit"},
#endif
#ifdef WAYWORD_HAVE_SMOOTHER
	{"smooth", wayword::app::smoothCommand, "solve a SLAM dataset (iSAM or g2o format) incrementally or in batch"},
#endif
};

void printUsage(std::FILE *out)
{
	std::fprintf(out, "usage: wayword <command> [options] [arguments]\n\n"
			  "Wayword: text-landmark navigation SDK for depth-camera phones.\n\n"
			  "commands:\n");
	for (const Subcommand &command : kSubcommands)
		std::fprintf(out, "  %-10s %s\n", command.name, command.summary);
	std::fprintf(out, "\n'wayword <command> --help' describes a command.\n");
}

} /* namespace */

int main(int argc, char **argv)
{
	if (argc < 2) {
		printUsage(stderr);
		return 2;
	}
	const std::string name = argv[1];
	if (name == "--help" || name == "-h" || name == "help") {
		printUsage(stdout);
		return 0;
	}
	if (name == "--version") {
		std::printf("wayword 0.1.0\n");
		return 0;
	}
	for (const Subcommand &command : kSubcommands) {
		if (name == command.name)
			return command.run(std::vector<std::string>(argv + 2, argv + argc));
	}
	std::fprintf(stderr, "wayword: '%s' is not a command\n\n", name.c_str());
	printUsage(stderr);
	return 2;
}
