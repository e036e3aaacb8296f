#include "wayword/core/status.h"

#include <cstdio>
#include <cstdlib>

namespace wayword {

std::string_view statusCodeName(StatusCode code)
{
	switch (code) {
	case StatusCode::kOk: return "ok";
	case StatusCode::kInvalidArgument: return "invalid argument";
	case StatusCode::kParseError: return "parse error";
	case StatusCode::kNotFound: return "not found";
	case StatusCode::kIoError: return "I/O error";
	case StatusCode::kOutOfRange: return "out of range";
	case StatusCode::kResourceExhausted: return "resource exhausted";
	case StatusCode::kUnavailable: return "unavailable";
	case StatusCode::kFailedPrecondition: return "failed precondition";
	case StatusCode::kEndOfStream: return "end of stream";
	case StatusCode::kInternal: return "internal error";
	}
	return "unknown";
}

std::string Status::toString() const
{
	if (isOk())
		return "ok";
	std::string text(statusCodeName(code_));
	if (!message_.empty()) {
		text += ": ";
		text += message_;
	}
	return text;
}

Status &Status::prepend(std::string_view context)
{
	if (!isOk()) {
		std::string joined(context);
		joined += ": ";
		joined += message_;
		message_ = std::move(joined);
	}
	return *this;
}

void abortOnBadExpectedAccess(const Status &status)
{
	std::fprintf(stderr, "wayword: value() of an Expected holding an error (%s)\n",
		     status.toString().c_str());
	std::abort();
}

} /* namespace wayword */
