#pragma once

// The subcommands of `wayword`. Each takes its arguments after the subcommand name
// and returns the process exit status (0 success, 1 failure, 2 usage error).

#include <string>
#include <vector>

namespace wayword::app {

int inspectCommand(const std::vector<std::string> &args);
int simCommand(const std::vector<std::string> &args);
int smoothCommand(const std::vector<std::string> &args);
int spotCommand(const std::vector<std::string> &args);
int decodeCommand(const std::vector<std::string> &args);
int trainCommand(const std::vector<std::string> &args);
int runCommand(const std::vector<std::string> &args);
int companionCommand(const std::vector<std::string> &args);

} /* namespace wayword::app */
