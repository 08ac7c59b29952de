#include "core/estimation/nis_consistency.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace aerosens {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

NisConsistency AssessNisConsistency(const std::vector<double>& t,
                                    const std::array<std::vector<double>, kNumEkfSensors>& nis,
                                    double t_start_s, const NisConsistencyOptions& options) {
  NisConsistency c;
  c.ratio.fill(kNaN);
  c.ratio_se.fill(kNaN);
  c.inconsistent.fill(false);
  std::string failing;
  bool any_data = false;
  for (int g = 0; g < kNumEkfSensors; ++g) {
    const std::vector<double>& series = nis[static_cast<std::size_t>(g)];
    const double rows = kEkfSensorRows[static_cast<std::size_t>(g)];
    const std::size_t steps = std::min(t.size(), series.size());
    const auto used = [&](std::size_t k) {
      return t[k] >= t_start_s - 1e-9 && std::isfinite(series[k]);
    };
    // Pass 1: the number of fusions used and their mean ratio.
    std::size_t n = 0;
    double sum = 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
      if (!used(k)) continue;
      sum += series[k] / rows;
      ++n;
    }
    const std::size_t batches = static_cast<std::size_t>(options.batches);
    if (n == 0) continue;
    any_data = true;
    const double ratio = sum / static_cast<double>(n);
    c.ratio[static_cast<std::size_t>(g)] = ratio;
    if (n < 2 * batches) continue;  // too few fusions for a standard error: no verdict
    // Pass 2: batch b holds the used fusions [b n / B, (b + 1) n / B).
    double sum_sq = 0.0, batch_sum = 0.0;
    std::size_t i = 0, b = 0, hi = n / batches;
    for (std::size_t k = 0; k < steps; ++k) {
      if (!used(k)) continue;
      batch_sum += series[k] / rows;
      if (++i == hi) {
        const std::size_t lo = b * n / batches;
        const double d = batch_sum / static_cast<double>(hi - lo) - ratio;
        sum_sq += d * d;
        batch_sum = 0.0;
        ++b;
        hi = (b + 1) * n / batches;
      }
    }
    const double se =
        std::sqrt(sum_sq / static_cast<double>(batches - 1) / static_cast<double>(batches));
    c.ratio_se[static_cast<std::size_t>(g)] = se;
    if (ratio - 1.0 > std::max(options.z * se, options.min_excess)) {
      c.inconsistent[static_cast<std::size_t>(g)] = true;
      failing +=
          (failing.empty() ? "" : ", ") + std::string(EkfSensorName(static_cast<EkfSensor>(g)));
    }
  }
  c.verdict = !any_data ? "no_data" : failing.empty() ? "ok" : "inconsistent: " + failing;
  return c;
}

void WindowedNisRatio(const std::vector<double>& t, const std::vector<double>& nis, int rows,
                      double window_s, std::vector<double>* out) {
  out->assign(t.size(), kNaN);
  double sum = 0.0;
  std::size_t count = 0, lo = 0;
  for (std::size_t k = 0; k < t.size() && k < nis.size(); ++k) {
    if (std::isfinite(nis[k])) {
      sum += nis[k];
      ++count;
    }
    while (lo <= k && t[lo] <= t[k] - window_s) {
      if (std::isfinite(nis[lo])) {
        sum -= nis[lo];
        --count;
      }
      ++lo;
    }
    if (count > 0) (*out)[k] = sum / static_cast<double>(count) / rows;
  }
}

}  // namespace aerosens
