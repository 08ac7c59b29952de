// Dryden continuous turbulence, low-altitude form of MIL-F-8785C (and the MIL-HDBK-1797 variant),
// as gust velocities [u_g, v_g, w_g] in m/s added to the profile wind in NED (docs/method.md §5: W =
// W_profile + [u_g, v_g, w_g]; u_g on north, v_g on east, w_g on down).
//
// Spectra (MIL-F-8785C and MIL-HDBK-1797; V = airspeed, omega = temporal frequency in rad/s), one-sided so
// that the variance is the integral over omega in [0, inf):
//   Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)                 (H_u, 1st
//   order) Phi_v(omega) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega /
//   V)^2)^2 Phi_w(omega)   likewise with sigma_w, L_w (H_v, H_w, 2nd order)
// MIL-F-8785C low altitude (h in feet): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
// MIL-HDBK-1797 halves the transverse scales (L_v = L_u / 2, L_w = h / 2) and writes the transverse
// spectra with 2 L in place of L (Phi_v = sigma_v^2 (2 L_v / (pi V)) (1 + 12 (L_v omega / V)^2) /
// (1 + 4 (L_v omega / V)^2)^2), so at a given altitude both specifications give the same spectra;
// they differ in what a directly given length scale means.
//
// Each filter is realised in state space and sampled exactly for the fixed step dt: x_{k+1} = Phi
// x_k + w_k with Phi = exp(A dt) and w_k ~ N(0, P - Phi P Phi^T), P the stationary covariance of
// the continuous filter driven by white noise of the spectral density that makes the output
// variance sigma^2. The initial state is drawn from N(0, P), so the gust is stationary from t = 0
// and each output's variance is sigma^2 for any dt (docs/wind-model.md).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "core/config/option_problem.h"
#include "core/math/random.h"
#include "core/math/types.h"

namespace aerosens {

class ConfigNode;

enum class DrydenSpec { kMilF8785C, kMilHdbk1797 };

// "mil_f_8785c" or "mil_hdbk_1797".
std::string DrydenSpecName(DrydenSpec spec);

// Default intensity: W20 that gives the study's disturbance at 16.8 m/s and 50 m
// (docs/wind-model.md).
inline constexpr double kDefaultDrydenW20MetresPerSecond = 2.2;

struct DrydenOptions {
  bool enabled = true;
  DrydenSpec spec = DrydenSpec::kMilF8785C;
  // Intensity: from W20 (wind speed at 20 ft), unless all three sigmas are given.
  double w20_m_s =
      kDefaultDrydenW20MetresPerSecond;  // m/s, >= 0 (light 7.72, moderate 15.4, severe 23.2)
  std::optional<double> sigma_u_m_s;     // m/s, >= 0
  std::optional<double> sigma_v_m_s;     // m/s, >= 0
  std::optional<double> sigma_w_m_s;     // m/s, >= 0
  // Length scales in the spec's convention: from altitude, unless all three are given.
  std::optional<double> length_u_m;  // m, > 0
  std::optional<double> length_v_m;  // m, > 0
  std::optional<double> length_w_m;  // m, > 0
};

// Intensities (m/s) and length scales (m) of the three components, in the spec's convention.
struct DrydenParameters {
  double sigma_u_m_s = 0.0;
  double sigma_v_m_s = 0.0;
  double sigma_w_m_s = 0.0;
  double length_u_m = 0.0;
  double length_v_m = 0.0;
  double length_w_m = 0.0;
};

// Low-altitude range of the formulas: 10 ft <= h <= 1000 ft.
inline constexpr double kDrydenMinAltitudeM = 3.048;
inline constexpr double kDrydenMaxAltitudeM = 304.8;

// Intensities and length scales for `options` at altitude_m (m above ground). Values given directly
// win; values derived from altitude need kDrydenMinAltitudeM <= altitude_m <= kDrydenMaxAltitudeM
// (InputError otherwise).
DrydenParameters ComputeDrydenParameters(const DrydenOptions& options, double altitude_m);

// One-sided Dryden PSDs in (m/s)^2 per (rad/s) at temporal frequency omega_rad_s, in the 8785C form
// (for 1797 transverse components pass 2 L). Their integral over [0, inf) is sigma^2.
double DrydenLongitudinalPsd(double sigma_m_s, double length_m, double airspeed_m_s,
                             double omega_rad_s);
double DrydenTransversePsd(double sigma_m_s, double length_m, double airspeed_m_s,
                           double omega_rad_s);

class DrydenTurbulence {
 public:
  // airspeed_m_s > 0, dt_s > 0; InputError on invalid options or out-of-range altitude. A disabled
  // model returns zero gusts and draws no random numbers. Random streams: Rng(seed, "dryden_u"),
  // Rng(seed, "dryden_v"), Rng(seed, "dryden_w").
  DrydenTurbulence(const DrydenOptions& options, double airspeed_m_s, double altitude_m,
                   double dt_s, std::uint64_t seed);

  // Gust [u_g, v_g, w_g] (m/s, NED) at the next sample time: the first call returns the gust at t =
  // 0, each later call advances by dt.
  Vec3d Step();

  const DrydenParameters& parameters() const { return parameters_; }
  bool enabled() const { return enabled_; }
  // Analytic one-sided PSD of component `axis` (0 = u, 1 = v, 2 = w) of the continuous process,
  // (m/s)^2 per (rad/s).
  double Psd(int axis, double omega_rad_s) const;
  // Stationary standard deviation of component `axis`, m/s (sigma of that component).
  double Sigma(int axis) const;

 private:
  struct FirstOrder {
    double phi = 0.0;    // exp(-a dt)
    double noise = 0.0;  // standard deviation of the discrete driving noise
    double x = 0.0;
  };
  struct SecondOrder {
    std::array<double, 4> phi{};  // row-major exp(A dt)
    std::array<double, 3>
        chol{};  // lower Cholesky factor of the discrete noise covariance: l11, l21, l22
    std::array<double, 2> c{};  // output row
    std::array<double, 2> x{};
  };
  static FirstOrder MakeFirstOrder(double sigma, double spectral_length, double airspeed,
                                   double dt);
  static SecondOrder MakeSecondOrder(double sigma, double spectral_length, double airspeed,
                                     double dt);
  static void Advance(SecondOrder* filter, Rng* rng);

  bool enabled_ = true;
  bool started_ = false;
  double airspeed_m_s_ = 0.0;
  DrydenParameters parameters_;
  std::array<double, 3> spectral_length_m_{};  // L in the 8785C-form filter of each component
  FirstOrder u_;
  SecondOrder v_;
  SecondOrder w_;
  Rng rng_u_;
  Rng rng_v_;
  Rng rng_w_;
};

// Reads a `turbulence:` mapping (docs/wind-model.md). Giving some but not all of sigma_u/v/w_m_s
// (or of length_u/v/w_m), or both w20_m_s and the sigmas, is an InputError.
// The ranges of the Dryden options, named by their key below `turbulence` ("w20_m_s"): the first
// value outside its range, if any. ParseDrydenOptions reports it at the key's line;
// ValidateDrydenOptions throws "<context>: <key>: <what>" for options set in code.
std::optional<OptionProblem> DrydenOptionsProblem(const DrydenOptions& options);
void ValidateDrydenOptions(const DrydenOptions& options, const std::string& context);
DrydenOptions ParseDrydenOptions(const ConfigNode& node);

}  // namespace aerosens
