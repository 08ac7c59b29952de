// Residuals of the aerodynamic fit (equation error on the measured outputs), templated on the
// scalar for Ceres autodiff and built on the shared model of core/aircraft/aero_model.h (no second
// copy of the physics). For one sample, with wind W(t) (constant or linear between two knots):
//
//   V_b = R_body_ned (V_g - W(t))                                      air-relative velocity, body
//   axes a_x, a_y, a_z: F_body(V_b, omega, u; theta) / m + b_a - a_meas     (ComputeForcesMoments;
//   m/s^2) airspeed:      k_V |V_b| - V_meas                                   (m/s) vanes:
//   atan2(w, u) - alpha_vane,  asin(v / V) - beta_vane   (rad) moments:       M_body(V_b, omega, u;
//   theta) - (J omega_dot + omega x J omega)   (N m)
//
// each divided by its sigma. theta holds the prior coefficients with the free ones replaced by the
// unknowns; b_a (accelerometer bias) and k_V (airspeed scale factor) are optional unknowns.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/dynamics/equations_of_motion.h"
#include "identification/fit_data.h"
#include "identification/fit_options.h"

namespace aerosens::identification {

enum FitChannel : int {
  kChAx,
  kChAy,
  kChAz,
  kChAirspeed,
  kChAlpha,
  kChBeta,
  kChMomentL,
  kChMomentM,
  kChMomentN,
  kNumFitChannels
};

inline constexpr std::array<const char*, kNumFitChannels> kFitChannelNames = {
    "a_x", "a_y", "a_z", "airspeed", "alpha_vane", "beta_vane", "moment_l", "moment_m", "moment_n"};
inline constexpr std::array<const char*, kNumFitChannels> kFitChannelUnits = {
    "m/s^2", "m/s^2", "m/s^2", "m/s", "rad", "rad", "N m", "N m", "N m"};

// Channels in use and their sigma.
struct ChannelSet {
  std::array<bool, kNumFitChannels> on{};
  std::array<double, kNumFitChannels> sigma{};
  int Count() const {
    int n = 0;
    for (bool b : on) n += b ? 1 : 0;
    return n;
  }
  std::vector<int> Active() const {
    std::vector<int> a;
    for (int c = 0; c < kNumFitChannels; ++c) {
      if (on[static_cast<std::size_t>(c)]) a.push_back(c);
    }
    return a;
  }
};

// Channels of `options` that `data` supports (vanes in auto mode only when the log has them).
ChannelSet SelectChannels(const FitOptions& options, const FitData& data);

// The moment the rigid body needs for the sample's measured rates and their derivative, N m:
// M = J omega_dot + omega x J omega (the measured side of the moment residuals).
inline Vec3d MeasuredMoment(const FitSample& s, const MassProperties& mp) {
  return mp.inertia * s.omega_dot_body + s.omega_body.cross(mp.inertia * s.omega_body);
}

// The measured value of a channel (physical units).
double MeasuredChannel(const FitSample& s, const MassProperties& mp, int channel);

// Model prediction of every channel (physical units) for parameters `c`, wind `wind_ned`,
// accelerometer bias and airspeed scale factor.
template <typename T>
void PredictChannels(const Aircraft& ac, const ModelParameters<T>& c, const FitSample& s,
                     double rho, const Vec3<T>& wind_ned, const Vec3<T>& accel_bias,
                     const T& airspeed_scale, std::array<T, kNumFitChannels>* out) {
  const Vec3<T> v_ground = s.v_ground_ned.cast<T>();
  const Vec3<T> v_air_body = s.r_body_ned.cast<T>() * (v_ground - wind_ned);
  const Vec3<T> omega = s.omega_body.cast<T>();
  const Controls<T> u{T(s.controls.delta_a), T(s.controls.delta_e), T(s.controls.delta_p)};
  const ForcesMoments<T> fm = ComputeForcesMoments(ac, c, v_air_body, omega, u, T(rho));
  const T inv_mass = T(1.0 / ac.mass_kg);
  auto& o = *out;
  for (int i = 0; i < 3; ++i)
    o[static_cast<std::size_t>(kChAx + i)] = fm.force_body(i) * inv_mass + accel_bias(i);
  o[kChAirspeed] = airspeed_scale * fm.air.airspeed;
  o[kChAlpha] = fm.air.alpha;
  o[kChBeta] = fm.air.beta;
  for (int i = 0; i < 3; ++i) o[static_cast<std::size_t>(kChMomentL + i)] = fm.moment_body(i);
}

// Which parameter blocks a sample residual reads, in order: [coefficients] (when any are free),
// [wind knot a (3)] [wind knot b (3)] (when the wind is estimated; b only for piecewise-linear),
// [accel bias x (1)] [y] [z] (estimated axes), [airspeed scale (1)].
struct ResidualLayout {
  std::vector<int> free_params;
  int wind_knots = 0;  // 0 (fixed wind), 1 (constant) or 2 (piecewise-linear)
  std::array<bool, 3> accel_axes = {false, false, false};
  bool airspeed_scale = false;
  Vec3d fixed_wind_ned = Vec3d::Zero();    // m/s, the wind when wind_knots == 0
  Vec3d fixed_accel_bias = Vec3d::Zero();  // m/s^2, on the axes not estimated
  double fixed_airspeed_scale = 1.0;       // when airspeed_scale is not estimated

  // The columns of the unknowns, in the one order that the problem's parameter blocks
  // (fit_problem.cc), the reported quantities and their covariance rows (fit.cc) follow: the free
  // coefficients, the estimated accelerometer-bias axes (x, y, z), the airspeed scale, then three
  // per wind knot (north, east, down).
  int CoefficientColumn(std::size_t i) const { return static_cast<int>(i); }
  // -1 when the axis (0 = x) is not estimated.
  int AccelBiasColumn(int axis) const {
    if (!accel_axes[static_cast<std::size_t>(axis)]) return -1;
    int c = static_cast<int>(free_params.size());
    for (int a = 0; a < axis; ++a) c += accel_axes[static_cast<std::size_t>(a)] ? 1 : 0;
    return c;
  }
  // -1 when the scale is not estimated.
  int AirspeedScaleColumn() const { return airspeed_scale ? FirstWindColumn() - 1 : -1; }
  int FirstWindColumn() const {
    int c = static_cast<int>(free_params.size()) + (airspeed_scale ? 1 : 0);
    for (bool a : accel_axes) c += a ? 1 : 0;
    return c;
  }
  int WindColumn(std::size_t knot, int axis) const {
    return FirstWindColumn() + 3 * static_cast<int>(knot) + axis;
  }
};

// One sample's residual vector (the active channels in FitChannel order).
class SampleResidual {
 public:
  // `prior`, `sample`, `layout` and `channels` must outlive the functor. `knot_weight` is the
  // weight of knot b in W(t) = (1 - w) W_a + w W_b.
  SampleResidual(const Aircraft* prior, const MassProperties* mp, const FitSample* sample,
                 double rho, const ResidualLayout* layout, const ChannelSet* channels,
                 double knot_weight)
      : prior_(prior),
        mp_(mp),
        s_(sample),
        rho_(rho),
        layout_(layout),
        channels_(channels),
        knot_weight_(knot_weight),
        moment_measured_(MeasuredMoment(*sample, *mp)) {}

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    int block = 0;
    ModelParameters<T> c = prior_->params.Cast<T>();
    if (!layout_->free_params.empty()) {
      const T* coef = p[block++];
      for (std::size_t i = 0; i < layout_->free_params.size(); ++i)
        c[layout_->free_params[i]] = coef[i];
    }
    Vec3<T> wind = layout_->fixed_wind_ned.cast<T>();
    if (layout_->wind_knots >= 1) {
      const T* wa = p[block++];
      wind = Vec3<T>(wa[0], wa[1], wa[2]);
      if (layout_->wind_knots == 2) {
        const T* wb = p[block++];
        const T w(knot_weight_);
        wind = (T(1) - w) * wind + w * Vec3<T>(wb[0], wb[1], wb[2]);
      }
    }
    Vec3<T> bias = layout_->fixed_accel_bias.cast<T>();
    for (int i = 0; i < 3; ++i) {
      if (layout_->accel_axes[static_cast<std::size_t>(i)]) bias(i) = p[block++][0];
    }
    T scale(layout_->fixed_airspeed_scale);
    if (layout_->airspeed_scale) scale = p[block++][0];

    std::array<T, kNumFitChannels> pred;
    PredictChannels(*prior_, c, *s_, rho_, wind, bias, scale, &pred);
    int k = 0;
    for (int ch = 0; ch < kNumFitChannels; ++ch) {
      const auto i = static_cast<std::size_t>(ch);
      if (!channels_->on[i]) continue;
      residual[k++] = (pred[i] - T(Measured(ch))) / T(channels_->sigma[i]);
    }
    return true;
  }

 private:
  // MeasuredChannel, with the moments computed once per sample.
  double Measured(int ch) const {
    return ch >= kChMomentL ? moment_measured_(ch - kChMomentL) : MeasuredChannel(*s_, *mp_, ch);
  }

  const Aircraft* prior_;
  const MassProperties* mp_;
  const FitSample* s_;
  double rho_;
  const ResidualLayout* layout_;
  const ChannelSet* channels_;
  double knot_weight_;
  Vec3d moment_measured_;
};

// Random-walk prior between adjacent wind knots: (W_b - W_a) / sigma (3 residuals), sigma = q
// sqrt(dt).
struct WindSmoothnessResidual {
  double inv_sigma;
  template <typename T>
  bool operator()(const T* wa, const T* wb, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = (wb[i] - wa[i]) * T(inv_sigma);
    return true;
  }
};

}  // namespace aerosens::identification
