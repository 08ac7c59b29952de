#include "core/metrics/metric_table.h"

namespace aerosens {

std::optional<std::size_t> MetricIndex(std::string_view name) {
  for (std::size_t i = 0; i < kMetrics.size(); ++i) {
    if (kMetrics[i].name == name) return i;
  }
  return std::nullopt;
}

const MetricInfo* FindMetric(std::string_view name) {
  const std::optional<std::size_t> i = MetricIndex(name);
  return i ? &kMetrics[*i] : nullptr;
}

}  // namespace aerosens
