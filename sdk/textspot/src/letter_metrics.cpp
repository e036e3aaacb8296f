#include "wayword/textspot/letter_metrics.h"

#include <algorithm>

namespace wayword::textspot {

float letterAdvance(char c)
{
	switch (c) {
	case 'I': return 0.30f;
	case 'J': return 0.52f;
	case 'M': return 0.92f;
	case 'W': return 1.02f;
	case 'E': case 'F': case 'L': case 'T': case 'Z': case 'S': case 'P': return 0.62f;
	case ' ': return 0.35f;
	default: return (c >= '0' && c <= '9') ? 0.62f : 0.72f;
	}
}

float wordAspect(const std::string &word)
{
	float width = 0.0f;
	for (const char c : word)
		width += letterAdvance(c);
	return width + 0.06f * static_cast<float>(std::max<std::size_t>(word.size(), 1) - 1);
}

} /* namespace wayword::textspot */
