#include "core/estimation/amae.h"

#include <algorithm>
#include <cmath>

namespace aerosens {

int AmaeWindowSamples(double window_s, double sample_period_s) {
  const double n = std::round(window_s / sample_period_s);
  if (!(n >= 1.0)) return 1;
  if (n > 1e8) return 100000000;
  return static_cast<int>(n);
}

TrailingMean::TrailingMean(int capacity)
    : buffer_(static_cast<std::size_t>(std::max(capacity, 1)), 0.0) {}

void TrailingMean::Add(double v) {
  // Neumaier's variant of Kahan summation.
  const double t = sum_ + v;
  if (std::abs(sum_) >= std::abs(v)) {
    compensation_ += (sum_ - t) + v;
  } else {
    compensation_ += (v - t) + sum_;
  }
  sum_ = t;
}

double TrailingMean::Push(double x) {
  const int cap = capacity();
  if (count_ < cap) {
    buffer_[static_cast<std::size_t>(count_)] = x;
    ++count_;
    inv_count_ = 1.0 / count_;
    Add(x);
  } else {
    // Replace the oldest value: one compensated addition of the difference (exact for nearby
    // values, Sterbenz's lemma).
    double& oldest = buffer_[static_cast<std::size_t>(head_)];
    const double change = x - oldest;
    oldest = x;
    head_ = head_ + 1 == cap ? 0 : head_ + 1;
    Add(change);
  }
  return mean();
}

double TrailingMean::mean() const { return (sum_ + compensation_) * inv_count_; }

AmaeWeights ComputeAmaeWeights(const AmaeOptions& o, double y_long, double y_short) {
  const double c = std::clamp(o.gain_per_m_s * (o.threshold_m_s - std::abs(y_long - y_short)),
                              -o.weight_long, o.weight_short);
  return AmaeWeights{o.weight_long + c, o.weight_short - c, o.weight_raw};
}

AmaeChannel::AmaeChannel(const AmaeOptions& options, double sample_period_s)
    : options_(options),
      long_(AmaeWindowSamples(options.long_window_s, sample_period_s)),
      short_(AmaeWindowSamples(options.short_window_s, sample_period_s)) {}

double AmaeChannel::Step(double x_hat) {
  const double y1 = long_.Push(x_hat);
  const double y2 = short_.Push(x_hat);
  last_weights_ = ComputeAmaeWeights(options_, y1, y2);
  return last_weights_.w_long * y1 + last_weights_.w_short * y2 + last_weights_.w_raw * x_hat;
}

AmaeWind::AmaeWind(const AmaeOptions& options, double sample_period_s) {
  channels_.reserve(3);
  for (int i = 0; i < 3; ++i) channels_.emplace_back(options, sample_period_s);
}

Vec3d AmaeWind::Step(const Vec3d& w) {
  return Vec3d(channels_[0].Step(w(0)), channels_[1].Step(w(1)), channels_[2].Step(w(2)));
}

}  // namespace aerosens
