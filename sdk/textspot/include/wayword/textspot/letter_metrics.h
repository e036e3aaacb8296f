#pragma once

#include <string>

namespace wayword::textspot {

/* Advance width of a capital (or digit, or space), in cap heights, for a typical sans-serif sign face. */
float letterAdvance(char c);
/* Width / height of a word in capitals, letter spacing included. */
float wordAspect(const std::string &word);

} /* namespace wayword::textspot */
