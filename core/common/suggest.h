// Suggestions for a misspelt name: the one edit distance used wherever aerosens answers an unknown
// key, factor, coefficient, column or value with "did you mean ...?".
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace aerosens {

// Edit distance between `a` and `b` in half steps: inserting, deleting or substituting a character
// costs 2; substituting a character for one that differs only in case or looks alike ('0' and 'O',
// '1', 'l' and 'I') costs 1, so that "CLO" is nearer to "CL0" than to "CLq".
int EditDistance(std::string_view a, std::string_view b);

// The candidates nearest to `name` (all tied at the smallest distance, at most `max_count`, in
// the candidates' order) when that distance is at most a third of the name's length (at least one
// edit; for a name of one or two characters, a look-alike substitution only); none otherwise, and
// none for a name that is itself a candidate.
std::vector<std::string> NearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count = 3);

// " (did you mean 'X'?)", " (did you mean 'X' or 'Y'?)" for the nearest names, "" when none.
std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace aerosens
