#pragma once

// Text primitives of REPLAY_FORMAT.md: exact decimal-second timestamps, finite
// numbers, whitespace-separated fields and commented line walking. Shared by the replay
// reader, the recorder and the readers of a run's result files, so that every reader
// of the format accepts and refuses the same text. Stateless functions; LineCursor
// is a view over content the caller owns and keeps alive.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "wayword/core/clock.h"
#include "wayword/core/status.h"

namespace wayword::hal::replay_text {

/* "1305031102.175304" -> nanoseconds, exactly (up to 9 decimals; more are rounded). */
bool parseTimestamp(std::string_view text, Timestamp &out);

/* Seconds with 6 decimals, or 9 when the value has sub-microsecond digits. */
std::string formatTimestamp(Timestamp t);

/* A finite double; "nan", "inf" and trailing characters are rejected. */
bool parseFiniteDouble(std::string_view text, double &out);

/* The shortest text that parses back to exactly `value`. */
std::string formatDouble(double value);

/* A TEXT field is one token: a space (or tab) inside a word or phrase is written as '_' ("ROOM 213" -> "ROOM_213"). */
std::string tokenOfText(std::string_view text);
/* And read back: each '_' of a TEXT token is a space. */
std::string textOfToken(std::string_view token);

/* Splits at spaces and tabs; returns the field count (at most N are kept). */
template<std::size_t N>
std::size_t splitFields(std::string_view line, std::array<std::string_view, N> &fields)
{
	std::size_t count = 0;
	std::size_t i = 0;
	while (i < line.size()) {
		while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
			++i;
		if (i == line.size())
			break;
		std::size_t j = i;
		while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r')
			++j;
		if (count < N)
			fields[count] = line.substr(i, j - i);
		++count;
		i = j;
	}
	return count;
}

/*
 * Walks the lines of a text file held in memory, skipping blank lines and '#'
 * comments, and knows the 1-based number of the current line for messages.
 */
class LineCursor
{
public:
	LineCursor(std::string_view content) : content_(content) {}

	/* False at the end of the content. */
	bool next(std::string_view &line, int &number);

private:
	std::string_view content_;
	std::size_t pos_ = 0;
	int number_ = 0;
};

/* Reads a whole file; kNotFound or kIoError naming it. */
Expected<std::string> readFile(const std::string &path);

} /* namespace wayword::hal::replay_text */
