#include "wayword/hal/replay_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

namespace wayword::hal::replay_text {

bool parseTimestamp(std::string_view text, Timestamp &out)
{
	if (text.empty())
		return false;
	/* Exponent notation is not TUM style but is legal text for a number. */
	if (text.find_first_of("eE") != std::string_view::npos) {
		double seconds = 0.0;
		if (!parseFiniteDouble(text, seconds) || std::abs(seconds) > 9.2e9)
			return false;
		out = static_cast<Timestamp>(std::llround(seconds * 1e9));
		return true;
	}
	bool negative = false;
	std::size_t i = 0;
	if (text[0] == '-' || text[0] == '+') {
		negative = text[0] == '-';
		++i;
	}
	std::int64_t seconds = 0;
	std::size_t digits = 0;
	for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++digits) {
		if (seconds > 9'000'000'000)
			return false;
		seconds = seconds * 10 + (text[i] - '0');
	}
	std::int64_t fraction = 0;
	std::size_t fractionDigits = 0;
	bool roundUp = false;
	if (i < text.size() && text[i] == '.') {
		++i;
		for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++digits) {
			if (fractionDigits < 9) {
				fraction = fraction * 10 + (text[i] - '0');
				++fractionDigits;
			} else if (fractionDigits == 9) {
				roundUp = text[i] >= '5';
				++fractionDigits;
			}
		}
	}
	if (i != text.size() || digits == 0)
		return false;
	for (std::size_t k = std::min<std::size_t>(fractionDigits, 9); k < 9; ++k)
		fraction *= 10;
	std::int64_t ns = seconds * kNanosecondsPerSecond + fraction + (roundUp ? 1 : 0);
	out = negative ? -ns : ns;
	return true;
}

std::string formatTimestamp(Timestamp t)
{
	const bool negative = t < 0;
	const std::uint64_t magnitude = negative ? static_cast<std::uint64_t>(-(t + 1)) + 1
						 : static_cast<std::uint64_t>(t);
	const std::uint64_t seconds = magnitude / 1'000'000'000u;
	const std::uint64_t ns = magnitude % 1'000'000'000u;
	char buffer[48];
	if (ns % 1000 == 0)
		std::snprintf(buffer, sizeof(buffer), "%s%llu.%06llu", negative ? "-" : "",
			      static_cast<unsigned long long>(seconds),
			      static_cast<unsigned long long>(ns / 1000));
	else
		std::snprintf(buffer, sizeof(buffer), "%s%llu.%09llu", negative ? "-" : "",
			      static_cast<unsigned long long>(seconds),
			      static_cast<unsigned long long>(ns));
	return buffer;
}

bool parseFiniteDouble(std::string_view text, double &out)
{
	if (!text.empty() && text[0] == '+')
		text.remove_prefix(1);
	if (text.empty())
		return false;
	double value = 0.0;
	const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
	if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
		return false;
	out = value;
	return true;
}

std::string tokenOfText(std::string_view text)
{
	std::string token(text);
	for (char &c : token)
		if (c == ' ' || c == '\t')
			c = '_';
	return token;
}

std::string textOfToken(std::string_view token)
{
	std::string text(token);
	std::replace(text.begin(), text.end(), '_', ' ');
	return text;
}

std::string formatDouble(double value)
{
	char buffer[32];
	const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
	if (ec != std::errc())
		return "nan";
	return std::string(buffer, end);
}

bool LineCursor::next(std::string_view &line, int &number)
{
	while (pos_ < content_.size()) {
		std::size_t end = content_.find('\n', pos_);
		if (end == std::string_view::npos)
			end = content_.size();
		std::string_view candidate = content_.substr(pos_, end - pos_);
		pos_ = end + 1;
		++number_;
		std::size_t first = candidate.find_first_not_of(" \t\r");
		if (first == std::string_view::npos || candidate[first] == '#')
			continue;
		line = candidate;
		number = number_;
		return true;
	}
	return false;
}

Expected<std::string> readFile(const std::string &path)
{
	std::ifstream in(path, std::ios::binary);
	if (!in)
		return makeError(StatusCode::kNotFound, path, ": cannot open");
	std::ostringstream content;
	content << in.rdbuf();
	if (in.bad())
		return makeError(StatusCode::kIoError, path, ": read failed");
	return content.str();
}

} /* namespace wayword::hal::replay_text */
