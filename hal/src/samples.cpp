#include "wayword/hal/samples.h"

#include "wayword/hal/replay_text.h"

namespace wayword::hal {

std::size_t bytesPerPixel(PixelFormat format)
{
	switch (format) {
	case PixelFormat::kBgr8: return 3;
	case PixelFormat::kGray8: return 1;
	case PixelFormat::kDepth16: return 2;
	}
	return 1;
}

const char *pixelFormatName(PixelFormat format)
{
	switch (format) {
	case PixelFormat::kBgr8: return "BGR8";
	case PixelFormat::kGray8: return "GRAY8";
	case PixelFormat::kDepth16: return "DEPTH16";
	}
	return "?";
}

Timestamp sampleTimestamp(const Sample &sample)
{
	return std::visit([](const auto &s) { return s.timestamp; }, sample);
}

std::string formatTimestamp(Timestamp t) { return replay_text::formatTimestamp(t); }

} /* namespace wayword::hal */
