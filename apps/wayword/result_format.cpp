#include "result_format.h"

#include <sys/resource.h>

namespace wayword::app {

std::string detectionFields(std::string_view text, float score, const std::array<float, 8> &quad)
{
	char buffer[256];
	int n = std::snprintf(buffer, sizeof(buffer), "%.*s %.3f", static_cast<int>(text.size()), text.data(), static_cast<double>(score));
	for (const float v : quad)
		if (n > 0 && static_cast<std::size_t>(n) < sizeof(buffer))
			n += std::snprintf(buffer + n, sizeof(buffer) - static_cast<std::size_t>(n), " %.1f", static_cast<double>(v));
	return buffer;
}

void writeStageTiming(std::FILE *out, const StageTimer &timer, const char *suffix)
{
	const TimingSummary t = timer.summary();
	std::fprintf(out, "    \"%s\": {\"count\": %llu, \"median_ms\": %.3f, \"p99_ms\": %.3f, \"max_ms\": %.3f}%s\n", timer.name().c_str(),
		     static_cast<unsigned long long>(t.count), t.median_ms, t.p99_ms, t.max_ms, suffix);
}

long peakResidentKiB()
{
	struct rusage usage {};
	getrusage(RUSAGE_SELF, &usage);
	return usage.ru_maxrss;
}

} /* namespace wayword::app */
