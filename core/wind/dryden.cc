#include "core/wind/dryden.h"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"

namespace aerosens {

namespace {

constexpr double kFeetPerMetre = 1.0 / 0.3048;
constexpr double kSqrt3 = 1.7320508075688772935;

std::string Num(double v) { return std::to_string(v); }

// 1 - exp(-x) (1 + x + x^2 / 2), the regularised incomplete gamma P(3, x), without cancellation.
double OneMinusExpTimesQuadratic(double x) {
  if (x > 2.0) return 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x);
  double term = x * x * x / 6.0;
  double sum = 0.0;
  for (int k = 4; k < 60 && term > 1e-18 * sum; ++k) {
    sum += term;
    term *= x / k;
  }
  return std::exp(-x) * sum;
}

void CheckSigma(double v, const char* name) {
  if (!(std::isfinite(v) && v >= 0.0))
    throw InputError(std::string("Dryden ") + name + " must be >= 0, got " + Num(v));
}
void CheckLength(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0))
    throw InputError(std::string("Dryden ") + name + " must be > 0, got " + Num(v));
}

// Altitude in feet for the low-altitude formulas; InputError outside their range.
double LowAltitudeFeet(double altitude_m, const char* what) {
  if (!(altitude_m >= kDrydenMinAltitudeM && altitude_m <= kDrydenMaxAltitudeM)) {
    throw InputError(std::string("Dryden ") + what + " from altitude needs " +
                     Num(kDrydenMinAltitudeM) + " m <= altitude <= " + Num(kDrydenMaxAltitudeM) +
                     " m (low-altitude form), got " + Num(altitude_m) +
                     " m; give them directly instead");
  }
  return altitude_m * kFeetPerMetre;
}

}  // namespace

std::string DrydenSpecName(DrydenSpec spec) {
  return spec == DrydenSpec::kMilF8785C ? "mil_f_8785c" : "mil_hdbk_1797";
}

DrydenParameters ComputeDrydenParameters(const DrydenOptions& o, double altitude_m) {
  DrydenParameters p;
  const bool any_sigma = o.sigma_u_m_s || o.sigma_v_m_s || o.sigma_w_m_s;
  const bool all_sigma = o.sigma_u_m_s && o.sigma_v_m_s && o.sigma_w_m_s;
  if (any_sigma && !all_sigma)
    throw InputError(
        "Dryden intensities: give all of sigma_u_m_s, sigma_v_m_s, sigma_w_m_s or none");
  if (all_sigma) {
    p.sigma_u_m_s = *o.sigma_u_m_s;
    p.sigma_v_m_s = *o.sigma_v_m_s;
    p.sigma_w_m_s = *o.sigma_w_m_s;
  } else {
    CheckSigma(o.w20_m_s, "w20_m_s");
    const double h_ft = LowAltitudeFeet(altitude_m, "intensities");
    p.sigma_w_m_s = 0.1 * o.w20_m_s;
    p.sigma_u_m_s = p.sigma_w_m_s / std::pow(0.177 + 0.000823 * h_ft, 0.4);
    p.sigma_v_m_s = p.sigma_u_m_s;
  }
  CheckSigma(p.sigma_u_m_s, "sigma_u_m_s");
  CheckSigma(p.sigma_v_m_s, "sigma_v_m_s");
  CheckSigma(p.sigma_w_m_s, "sigma_w_m_s");

  const bool any_length = o.length_u_m || o.length_v_m || o.length_w_m;
  const bool all_length = o.length_u_m && o.length_v_m && o.length_w_m;
  if (any_length && !all_length)
    throw InputError(
        "Dryden length scales: give all of length_u_m, length_v_m, length_w_m or none");
  if (all_length) {
    p.length_u_m = *o.length_u_m;
    p.length_v_m = *o.length_v_m;
    p.length_w_m = *o.length_w_m;
  } else {
    const double h_ft = LowAltitudeFeet(altitude_m, "length scales");
    const double length_u_ft = h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2);
    p.length_u_m = length_u_ft / kFeetPerMetre;
    if (o.spec == DrydenSpec::kMilF8785C) {
      p.length_v_m = p.length_u_m;
      p.length_w_m = altitude_m;
    } else {
      p.length_v_m = 0.5 * p.length_u_m;
      p.length_w_m = 0.5 * altitude_m;
    }
  }
  CheckLength(p.length_u_m, "length_u_m");
  CheckLength(p.length_v_m, "length_v_m");
  CheckLength(p.length_w_m, "length_w_m");
  return p;
}

double DrydenLongitudinalPsd(double sigma_m_s, double length_m, double airspeed_m_s,
                             double omega_rad_s) {
  const double x = length_m * omega_rad_s / airspeed_m_s;
  return sigma_m_s * sigma_m_s * 2.0 * length_m / (kPi * airspeed_m_s) / (1.0 + x * x);
}

double DrydenTransversePsd(double sigma_m_s, double length_m, double airspeed_m_s,
                           double omega_rad_s) {
  const double x2 = std::pow(length_m * omega_rad_s / airspeed_m_s, 2);
  return sigma_m_s * sigma_m_s * length_m / (kPi * airspeed_m_s) * (1.0 + 3.0 * x2) /
         ((1.0 + x2) * (1.0 + x2));
}

// H_u(s) = sigma sqrt(2L / (pi V)) / (1 + (L/V) s) is x' = -a x + b xi with a = V / L. Sampled
// exactly: x_{k+1} = exp(-a dt) x_k + sigma sqrt(1 - exp(-2 a dt)) n_k, stationary variance
// sigma^2.
DrydenTurbulence::FirstOrder DrydenTurbulence::MakeFirstOrder(double sigma, double spectral_length,
                                                              double airspeed, double dt) {
  const double a_dt = airspeed / spectral_length * dt;
  FirstOrder f;
  f.phi = std::exp(-a_dt);
  f.noise = sigma * std::sqrt(-std::expm1(-2.0 * a_dt));
  return f;
}

// H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) T s) / (1 + T s)^2, T = L / V = 1 / a, realised as
// x1' = x2, x2' = -a^2 x1 - 2 a x2 + xi with white noise xi of two-sided intensity pi (so that the
// variance is the integral of the one-sided PSD). Its stationary covariance is diag(pi / (4 a^3),
// pi / (4 a)); in the coordinates z = diag(2 a^1.5, 2 a^0.5) x / sqrt(pi) it is the identity, the
// output is y = (sigma / 2)(z1 + sqrt(3) z2) and, with tau = a dt,
//   exp(A dt) = exp(-tau) [[1 + tau, tau], [-tau, 1 - tau]],   Q = I - exp(A dt) exp(A dt)^T:
//   Q11 = 1 - exp(-2 tau)(1 + 2 tau + 2 tau^2), Q12 = 2 tau^2 exp(-2 tau), Q22 = 1 - exp(-2 tau)(1
//   - 2 tau + 2 tau^2).
DrydenTurbulence::SecondOrder DrydenTurbulence::MakeSecondOrder(double sigma,
                                                                double spectral_length,
                                                                double airspeed, double dt) {
  const double tau = airspeed / spectral_length * dt;
  const double e = std::exp(-tau);
  const double x = 2.0 * tau;
  SecondOrder f;
  f.phi = {e * (1.0 + tau), e * tau, -e * tau, e * (1.0 - tau)};
  const double q11 = OneMinusExpTimesQuadratic(x);
  const double q12 = 0.5 * x * x * std::exp(-x);
  const double q22 = -std::expm1(-x) + std::exp(-x) * x * (1.0 - 0.5 * x);
  const double l11 = std::sqrt(q11);
  const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
  f.chol = {l11, l21, std::sqrt(std::fmax(0.0, q22 - l21 * l21))};
  f.c = {0.5 * sigma, 0.5 * kSqrt3 * sigma};
  return f;
}

DrydenTurbulence::DrydenTurbulence(const DrydenOptions& options, double airspeed_m_s,
                                   double altitude_m, double dt_s, std::uint64_t seed)
    : enabled_(options.enabled),
      airspeed_m_s_(airspeed_m_s),
      rng_u_(seed, "dryden_u"),
      rng_v_(seed, "dryden_v"),
      rng_w_(seed, "dryden_w") {
  if (!enabled_) return;
  if (!(std::isfinite(airspeed_m_s) && airspeed_m_s > 0.0)) {
    throw InputError("Dryden turbulence needs airspeed > 0, got " + Num(airspeed_m_s) + " m/s");
  }
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InputError("Dryden turbulence needs dt > 0, got " + Num(dt_s) + " s");
  ValidateDrydenOptions(options, "wind.turbulence");  // options changed after parsing
  parameters_ = ComputeDrydenParameters(options, altitude_m);
  const double transverse_factor = options.spec == DrydenSpec::kMilHdbk1797 ? 2.0 : 1.0;
  spectral_length_m_ = {parameters_.length_u_m, transverse_factor * parameters_.length_v_m,
                        transverse_factor * parameters_.length_w_m};
  u_ = MakeFirstOrder(parameters_.sigma_u_m_s, spectral_length_m_[0], airspeed_m_s, dt_s);
  v_ = MakeSecondOrder(parameters_.sigma_v_m_s, spectral_length_m_[1], airspeed_m_s, dt_s);
  w_ = MakeSecondOrder(parameters_.sigma_w_m_s, spectral_length_m_[2], airspeed_m_s, dt_s);
  // Stationary start: x0 ~ N(0, P) (P = sigma^2 for u, the identity for the scaled v and w states).
  u_.x = parameters_.sigma_u_m_s * rng_u_.Gaussian();
  v_.x = {rng_v_.Gaussian(), rng_v_.Gaussian()};
  w_.x = {rng_w_.Gaussian(), rng_w_.Gaussian()};
}

// Inline: Step calls it twice per sample, and the call (register saves, the Gaussian tables' guard
// loaded again) cost as much as its arithmetic.
inline void DrydenTurbulence::Advance(SecondOrder* f, Rng* rng) {
  const double n1 = rng->Gaussian();
  const double n2 = rng->Gaussian();
  const double x1 = f->phi[0] * f->x[0] + f->phi[1] * f->x[1] + f->chol[0] * n1;
  const double x2 = f->phi[2] * f->x[0] + f->phi[3] * f->x[1] + f->chol[1] * n1 + f->chol[2] * n2;
  f->x = {x1, x2};
}

Vec3d DrydenTurbulence::Step() {
  if (!enabled_) return Vec3d::Zero();
  if (started_) {
    u_.x = u_.phi * u_.x + u_.noise * rng_u_.Gaussian();
    Advance(&v_, &rng_v_);
    Advance(&w_, &rng_w_);
  }
  started_ = true;
  return Vec3d(u_.x, v_.c[0] * v_.x[0] + v_.c[1] * v_.x[1], w_.c[0] * w_.x[0] + w_.c[1] * w_.x[1]);
}

double DrydenTurbulence::Psd(int axis, double omega_rad_s) const {
  if (!enabled_) return 0.0;
  const double sigma = Sigma(axis);
  const double length = spectral_length_m_[static_cast<std::size_t>(axis)];
  return axis == 0 ? DrydenLongitudinalPsd(sigma, length, airspeed_m_s_, omega_rad_s)
                   : DrydenTransversePsd(sigma, length, airspeed_m_s_, omega_rad_s);
}

double DrydenTurbulence::Sigma(int axis) const {
  if (!enabled_) return 0.0;
  if (axis == 0) return parameters_.sigma_u_m_s;
  return axis == 1 ? parameters_.sigma_v_m_s : parameters_.sigma_w_m_s;
}

std::optional<OptionProblem> DrydenOptionsProblem(const DrydenOptions& o) {
  if (auto problem = NonNegativeProblem("w20_m_s", o.w20_m_s)) return problem;
  for (const auto& [key, v, positive] :
       {std::tuple<const char*, const std::optional<double>*, bool>{"sigma_u_m_s", &o.sigma_u_m_s,
                                                                    false},
        {"sigma_v_m_s", &o.sigma_v_m_s, false},
        {"sigma_w_m_s", &o.sigma_w_m_s, false},
        {"length_u_m", &o.length_u_m, true},
        {"length_v_m", &o.length_v_m, true},
        {"length_w_m", &o.length_w_m, true}}) {
    if (!v->has_value()) continue;
    if (auto problem = positive ? PositiveProblem(key, **v) : NonNegativeProblem(key, **v))
      return problem;
  }
  return std::nullopt;
}

DrydenOptions ParseDrydenOptions(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a mapping");
  for (const char* key : {"enabled", "spec", "w20_m_s", "sigma_u_m_s", "sigma_v_m_s", "sigma_w_m_s",
                          "length_u_m", "length_v_m", "length_w_m"}) {
    node.Allow(key);
  }
  node.CheckNoUnknownKeys();
  DrydenOptions o;
  node.Read("enabled", &o.enabled);
  std::string spec = DrydenSpecName(o.spec);
  node.ReadChoice("spec", &spec, {"mil_f_8785c", "mil_hdbk_1797"});
  o.spec = spec == "mil_f_8785c" ? DrydenSpec::kMilF8785C : DrydenSpec::kMilHdbk1797;

  const auto read_optional = [&node](const std::string& key, std::optional<double>* out) {
    if (!node.Has(key)) return;
    double v = 0.0;
    node.Read(key, &v);
    *out = v;
  };
  const auto check_all_or_none = [&node](const std::vector<std::string>& keys) {
    int present = 0;
    for (const auto& k : keys) present += node.Has(k) ? 1 : 0;
    if (present != 0 && present != static_cast<int>(keys.size())) {
      std::string missing;
      for (const auto& k : keys) {
        if (!node.Has(k)) missing += (missing.empty() ? "" : ", ") + k;
      }
      node.Fail("", "give all of " + keys[0] + ", " + keys[1] + ", " + keys[2] +
                        " or none (missing: " + missing + ")");
    }
  };

  check_all_or_none({"sigma_u_m_s", "sigma_v_m_s", "sigma_w_m_s"});
  if (node.Has("sigma_u_m_s") && node.Has("w20_m_s")) {
    node.Fail("w20_m_s", "give either w20_m_s or sigma_u_m_s/sigma_v_m_s/sigma_w_m_s, not both");
  }
  node.Read("w20_m_s", &o.w20_m_s);
  read_optional("sigma_u_m_s", &o.sigma_u_m_s);
  read_optional("sigma_v_m_s", &o.sigma_v_m_s);
  read_optional("sigma_w_m_s", &o.sigma_w_m_s);
  check_all_or_none({"length_u_m", "length_v_m", "length_w_m"});
  read_optional("length_u_m", &o.length_u_m);
  read_optional("length_v_m", &o.length_v_m);
  read_optional("length_w_m", &o.length_w_m);
  if (const std::optional<OptionProblem> problem = DrydenOptionsProblem(o))
    node.FailAtPath(problem->key, problem->what);
  return o;
}

void ValidateDrydenOptions(const DrydenOptions& options, const std::string& context) {
  if (const std::optional<OptionProblem> problem = DrydenOptionsProblem(options))
    throw InputError(context + ": " + problem->Describe());
}

}  // namespace aerosens
