// What one sweep run produces: per estimator a status, a reason and the metric values, in the
// column order of results.csv (docs/file-formats.md). The metric set is the metric table of
// core/metrics/metric_table.h, the estimators those of core/estimation/estimator_table.h.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <string>

#include "core/metrics/metric_table.h"

namespace aerosens::sweeps {

struct EstimatorOutcome {
  std::string status =
      "ok";            // "ok", or the estimator's failure status ("diverged", ...), or "error"
  std::string reason;  // empty when ok
  // The filter's innovation-consistency verdict ("ok", "inconsistent: <groups>"), empty for an
  // estimator without a filter (core/estimation/nis_consistency.h).
  std::string consistency;
  std::array<double, kNumMetrics> metrics;
  EstimatorOutcome() { metrics.fill(std::numeric_limits<double>::quiet_NaN()); }
};

struct RunOutput {
  std::map<std::string, EstimatorOutcome> estimators;  // by estimator name
};

}  // namespace aerosens::sweeps
