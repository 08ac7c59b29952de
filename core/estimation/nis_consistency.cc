#include "core/estimation/nis_consistency.h"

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
  std::vector<double> samples;
  for (int g = 0; g < kNumEkfSensors; ++g) {
    const std::vector<double>& series = nis[static_cast<std::size_t>(g)];
    const double rows = kEkfSensorRows[static_cast<std::size_t>(g)];
    samples.clear();
    for (std::size_t k = 0; k < t.size() && k < series.size(); ++k) {
      if (t[k] >= t_start_s - 1e-9 && std::isfinite(series[k])) samples.push_back(series[k] / rows);
    }
    const std::size_t n = samples.size();
    const std::size_t batches = static_cast<std::size_t>(options.batches);
    if (n == 0) continue;
    any_data = true;
    double sum = 0.0;
    for (double v : samples) sum += v;
    const double ratio = sum / static_cast<double>(n);
    c.ratio[static_cast<std::size_t>(g)] = ratio;
    if (n < 2 * batches) continue;  // too few fusions for a standard error: no verdict
    // Batch b holds samples [b n / B, (b + 1) n / B).
    double sum_sq = 0.0;
    for (std::size_t b = 0; b < batches; ++b) {
      const std::size_t lo = b * n / batches, hi = (b + 1) * n / batches;
      double s = 0.0;
      for (std::size_t i = lo; i < hi; ++i) s += samples[i];
      const double d = s / static_cast<double>(hi - lo) - ratio;
      sum_sq += d * d;
    }
    const double se =
        std::sqrt(sum_sq / static_cast<double>(batches - 1) / static_cast<double>(batches));
    c.ratio_se[static_cast<std::size_t>(g)] = se;
    if (ratio - 1.0 > std::max(options.z * se, options.min_excess)) {
      c.inconsistent[static_cast<std::size_t>(g)] = true;
      failing += (failing.empty() ? "" : ", ") + std::string(EkfSensorName(static_cast<EkfSensor>(g)));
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
