#include "core/config/option_problem.h"

#include <cmath>

#include "core/common/csv.h"

namespace aerosens {

std::string ValueText(double v) { return "value " + FormatDouble(v); }

std::optional<OptionProblem> PositiveProblem(std::string_view key, double v) {
  if (v > 0.0 && std::isfinite(v)) return std::nullopt;
  return OptionProblem{std::string(key), ValueText(v) + " must be > 0"};
}

std::optional<OptionProblem> NonNegativeProblem(std::string_view key, double v) {
  if (v >= 0.0 && std::isfinite(v)) return std::nullopt;
  return OptionProblem{std::string(key), ValueText(v) + " must be >= 0"};
}

}  // namespace aerosens
