// Model errors applied to the estimator's copy of the aircraft only (the truth model stays
// nominal):
// `--error CL0=+0.05` adds 0.05 to CL0; `--error CL0=+10%` scales CL0 by 1.10 (relative to its
// value).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/aircraft/aircraft.h"

namespace aerosens {

struct CoefficientError {
  std::string name;    // a parameter name of core/aircraft/parameters.h (CL0, CD0, T_p, ...)
  double value = 0.0;  // absolute offset, or fraction when relative (0.1 for "+10%")
  bool relative = false;
};

// Parses "NAME=VALUE" or "NAME=VALUE%"; InputError naming the text for a bad form or unknown name.
CoefficientError ParseCoefficientError(std::string_view text);
// Applies the errors in order.
void ApplyCoefficientErrors(const std::vector<CoefficientError>& errors, Aircraft* aircraft);

}  // namespace aerosens
