// AMAE: adaptive moving-average smoothing of the wind estimates (docs/method.md §7).
//
// For each wind component, two trailing windows of T1 > T2 seconds give the means y1 (long) and
// y2 (short) of the raw estimates x_hat; with fixed weights a1, a2, a3 > 0 (a1 + a2 + a3 = 1), a
// gain k and a threshold d:
//   c  = clamp(k (d - |y1 - y2|), -a1, a2)
//   w1 = a1 + c,  w2 = a2 - c,  w3 = a3
//   x* = w1 y1 + w2 y2 + w3 x_hat
// When the two means disagree by more than d the wind is changing and the short window gets more
// weight; when they agree the long one does. The weights sum to 1 and w1, w2 stay in [0, 1 - a3].
//
// Causal, O(1) per sample whatever the window lengths: each window is a ring buffer sized once (at
// construction) with a running sum kept with Neumaier's compensated summation, so the mean does not
// drift over long runs. Until a window has filled, its mean is over the samples seen so far. Window
// lengths are converted to sample counts with the nominal sample period (round(T / dt), at least
// 1).
#pragma once

#include <vector>

#include "core/estimation/estimator_options.h"
#include "core/math/types.h"

namespace aerosens {

// Mean of the last `capacity` values pushed (or of all values while fewer have been pushed).
class TrailingMean {
 public:
  explicit TrailingMean(int capacity);
  // Adds x, dropping the oldest value when full; returns the new mean.
  double Push(double x);
  double mean() const;
  int count() const { return count_; }
  int capacity() const { return static_cast<int>(buffer_.size()); }

 private:
  void Add(double v);

  std::vector<double> buffer_;
  int head_ = 0;  // index of the oldest value once full
  int count_ = 0;
  double inv_count_ = 0.0;  // 1 / count_ (0 while empty)
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

struct AmaeWeights {
  double w_long, w_short, w_raw;
};

// The weights for the window means y1 (long) and y2 (short).
AmaeWeights ComputeAmaeWeights(const AmaeOptions& options, double y_long, double y_short);

// One scalar channel.
class AmaeChannel {
 public:
  AmaeChannel(const AmaeOptions& options, double sample_period_s);
  double Step(double x_hat);
  const AmaeWeights& last_weights() const { return last_weights_; }

 private:
  AmaeOptions options_;
  TrailingMean long_;
  TrailingMean short_;
  AmaeWeights last_weights_{};
};

// The three wind components [n, e, d].
class AmaeWind {
 public:
  AmaeWind(const AmaeOptions& options, double sample_period_s);
  Vec3d Step(const Vec3d& wind_hat_ned);
  const AmaeChannel& channel(int i) const { return channels_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<AmaeChannel> channels_;
};

// Window length in samples for a window of `window_s` at `sample_period_s`.
int AmaeWindowSamples(double window_s, double sample_period_s);

}  // namespace aerosens
