#include "core/common/suggest.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace aerosens {
namespace {

char Fold(char c) {
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == 'o') return '0';
  if (lower == 'l' || lower == 'i') return '1';
  return lower;
}

int SubstitutionCost(char a, char b) {
  if (a == b) return 0;
  return Fold(a) == Fold(b) ? 1 : 2;
}

}  // namespace

int EditDistance(std::string_view a, std::string_view b) {
  // One row of the Wagner-Fischer table at a time.
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = 2 * static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = 2 * static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] =
          std::min({above + 2, row[j - 1] + 2, diagonal + SubstitutionCost(a[i - 1], b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::vector<std::string> NearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count) {
  // Names of one or two characters get a look-alike only: any other is as near as everything.
  const int limit = name.size() < 3 ? 1 : 2 * std::max<int>(1, static_cast<int>(name.size()) / 3);
  int best = limit + 1;
  std::vector<std::string> nearest;
  for (const std::string& c : candidates) {
    if (c == name) return {};
    const int d = EditDistance(name, c);
    if (d > limit) continue;
    if (d < best) {
      best = d;
      nearest.clear();
    }
    if (d == best && nearest.size() < max_count &&
        std::find(nearest.begin(), nearest.end(), c) == nearest.end()) {
      nearest.push_back(c);
    }
  }
  return nearest;
}

std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::vector<std::string> nearest = NearestNames(name, candidates);
  if (nearest.empty()) return "";
  std::string text = " (did you mean ";
  for (std::size_t i = 0; i < nearest.size(); ++i) {
    if (i > 0) text += i + 1 == nearest.size() ? " or " : ", ";
    text += "'" + nearest[i] + "'";
  }
  return text + "?)";
}

}  // namespace aerosens
