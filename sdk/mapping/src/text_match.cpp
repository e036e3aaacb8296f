#include "wayword/mapping/text_match.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace wayword::mapping {

namespace {

/* Lower case, white space and '_' (a space in replay files) removed. */
int normalise(std::string_view text, std::array<char, kMaxMatchLength> &out)
{
	int n = 0;
	for (const char c : text) {
		if (n == kMaxMatchLength)
			break;
		if (std::isspace(static_cast<unsigned char>(c)) || c == '_')
			continue;
		out[static_cast<std::size_t>(n++)] = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
	}
	return n;
}

} /* namespace */

int longestCommonSubsequence(std::string_view a, std::string_view b)
{
	std::array<char, kMaxMatchLength> x{}, y{};
	const int n = normalise(a, x), m = normalise(b, y);
	/* One row of the dynamic programme, updated in place. */
	std::array<int, kMaxMatchLength + 1> row{};
	for (int i = 1; i <= n; ++i) {
		int diagonal = 0;
		for (int j = 1; j <= m; ++j) {
			const int above = row[static_cast<std::size_t>(j)];
			row[static_cast<std::size_t>(j)] = x[static_cast<std::size_t>(i - 1)] == y[static_cast<std::size_t>(j - 1)]
								   ? diagonal + 1
								   : std::max(above, row[static_cast<std::size_t>(j - 1)]);
			diagonal = above;
		}
	}
	return row[static_cast<std::size_t>(m)];
}

double lcsCoverage(std::string_view a, std::string_view b)
{
	std::array<char, kMaxMatchLength> x{}, y{};
	const int longer = std::max(normalise(a, x), normalise(b, y));
	return longer == 0 ? 0.0 : static_cast<double>(longestCommonSubsequence(a, b)) / longer;
}

std::string_view roomNumber(std::string_view text)
{
	std::size_t best = 0, bestLength = 0;
	for (std::size_t i = 0; i < text.size();) {
		if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
			++i;
			continue;
		}
		std::size_t j = i;
		while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])))
			++j;
		if (j - i > bestLength)
			best = i, bestLength = j - i;
		i = j;
	}
	return text.substr(best, bestLength);
}

bool textsMatch(std::string_view a, std::string_view b, double min_coverage)
{
	const std::string_view ra = roomNumber(a), rb = roomNumber(b);
	/* Room numbers of two digits or more identify a door; a lone digit is too common. */
	if (ra.size() >= 2 && rb.size() >= 2)
		return ra == rb;
	return lcsCoverage(a, b) >= min_coverage;
}

} /* namespace wayword::mapping */
