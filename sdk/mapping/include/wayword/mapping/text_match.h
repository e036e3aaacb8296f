#pragma once

// When two OCR strings name the same sign: the second paper's rule. A room number
// in both that agrees is a match (and one that disagrees is not); otherwise the
// longest common subsequence of the lower-cased strings without white space must
// cover a fraction (about 60 %) of the longer one. No allocation: strings longer
// than kMaxMatchLength are compared on their first kMaxMatchLength characters.

#include <string_view>

namespace wayword::mapping {

constexpr int kMaxMatchLength = 64;

/* Length of the longest common subsequence of the normalised strings. */
int longestCommonSubsequence(std::string_view a, std::string_view b);

/* LCS over the longer normalised string (0 when either is empty). */
double lcsCoverage(std::string_view a, std::string_view b);

/* The room number in a string: its longest run of digits, e.g. "ROOM 213" -> "213". */
std::string_view roomNumber(std::string_view text);

/* The second paper's association rule for free OCR strings. */
bool textsMatch(std::string_view a, std::string_view b, double min_coverage = 0.6);

} /* namespace wayword::mapping */
