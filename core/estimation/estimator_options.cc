#include "core/estimation/estimator_options.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"

namespace aerosens {
namespace {

// Reads three values, one key per axis; keys ending in _deg or _deg_s are in degrees (per second)
// and stored in radians (per second).
void ReadAxes(const ConfigNode& node, const char* const keys[3], Vec3d* out, bool degrees) {
  for (int i = 0; i < 3; ++i) {
    double v = degrees ? (*out)(i)*kRadToDeg : (*out)(i);
    node.Read(keys[i], &v);
    (*out)(i) = degrees ? v * kDegToRad : v;
  }
}

void ParseEkf(const ConfigNode& node, EkfOptions* o) {
  if (auto r = node.OptionalChild("measurement_noise")) {
    static const char* const kGnss[3] = {"gnss_vn_m_s", "gnss_ve_m_s", "gnss_vd_m_s"};
    static const char* const kRates[3] = {"p_deg_s", "q_deg_s", "r_deg_s"};
    static const char* const kAtt[3] = {"psi_deg", "theta_deg", "phi_deg"};
    static const char* const kAcc[3] = {"ax_m_s2", "ay_m_s2", "az_m_s2"};
    ReadAxes(*r, kGnss, &o->sigma_gnss_velocity_m_s, false);
    ReadAxes(*r, kRates, &o->sigma_rate_rad_s, true);
    ReadAxes(*r, kAtt, &o->sigma_attitude_rad, true);
    ReadAxes(*r, kAcc, &o->sigma_accel_m_s2, false);
    r->Read("airspeed_m_s", &o->sigma_airspeed_m_s);
    r->CheckNoUnknownKeys();
  }
  if (auto q = node.OptionalChild("process_noise")) {
    static const char* const kVel[3] = {"u_m_s2", "v_m_s2", "w_m_s2"};
    static const char* const kRates[3] = {"p_rad_s2", "q_rad_s2", "r_rad_s2"};
    static const char* const kAtt[3] = {"psi_rad_s", "theta_rad_s", "phi_rad_s"};
    static const char* const kWind[3] = {"wind_n_m_s2", "wind_e_m_s2", "wind_d_m_s2"};
    ReadAxes(*q, kVel, &o->q_air_velocity_m_s2, false);
    ReadAxes(*q, kRates, &o->q_rate_rad_s2, false);
    ReadAxes(*q, kAtt, &o->q_attitude_rad_s, false);
    ReadAxes(*q, kWind, &o->q_wind_m_s2, false);
    q->Read("wind_couples_air_velocity", &o->wind_couples_air_velocity);
    q->CheckNoUnknownKeys();
  }
  if (auto p = node.OptionalChild("initial_sigma")) {
    static const char* const kVel[3] = {"u_m_s", "v_m_s", "w_m_s"};
    static const char* const kRates[3] = {"p_deg_s", "q_deg_s", "r_deg_s"};
    static const char* const kAtt[3] = {"psi_deg", "theta_deg", "phi_deg"};
    static const char* const kWind[3] = {"wind_n_m_s", "wind_e_m_s", "wind_d_m_s"};
    ReadAxes(*p, kVel, &o->p0_air_velocity_m_s, false);
    ReadAxes(*p, kRates, &o->p0_rate_rad_s, true);
    ReadAxes(*p, kAtt, &o->p0_attitude_rad, true);
    ReadAxes(*p, kWind, &o->p0_wind_m_s, false);
    p->CheckNoUnknownKeys();
  }
  node.Read("initial_alpha_from_lift", &o->initial_alpha_from_lift);
  node.Read("altitude_m", &o->altitude_m);
  node.Read("pd_check_interval_steps", &o->pd_check_interval_steps);
  node.Read("max_prediction_step_s", &o->max_prediction_step_s);
  node.CheckNoUnknownKeys();
}

void ParseAmae(const ConfigNode& node, AmaeOptions* o) {
  node.Read("enabled", &o->enabled);
  node.Read("long_window_s", &o->long_window_s);
  node.Read("short_window_s", &o->short_window_s);
  node.Read("threshold_m_s", &o->threshold_m_s);
  node.Read("gain_per_m_s", &o->gain_per_m_s);
  node.Read("weight_long", &o->weight_long);
  node.Read("weight_short", &o->weight_short);
  node.Read("weight_raw", &o->weight_raw);
  node.CheckNoUnknownKeys();
}

void ParseDirect(const ConfigNode& node, DirectOptions* o) {
  node.Read("enabled", &o->enabled);
  std::string alignment = o->gnss_alignment == GnssAlignment::kHold ? "hold" : "interpolate";
  node.ReadChoice("gnss_alignment", &alignment, {"interpolate", "hold"});
  o->gnss_alignment = alignment == "hold" ? GnssAlignment::kHold : GnssAlignment::kInterpolate;
  node.CheckNoUnknownKeys();
}

// offsets: {enabled, state_integration, max_prediction_step_s, coefficients: {<name>:
// {process_noise_per_sqrt_s, initial_sigma}, ...}}. A coefficients mapping replaces the default
// set: exactly the coefficients it names are estimated.
void ParseOffsets(const ConfigNode& node, OffsetOptions* o) {
  node.Read("enabled", &o->enabled);
  std::string integration = StateIntegrationName(o->state_integration);
  node.ReadChoice("state_integration", &integration, {"taylor", "euler"});
  o->state_integration = integration == "euler" ? OffsetOptions::StateIntegration::kEuler
                                                : OffsetOptions::StateIntegration::kTaylor;
  node.Read("max_prediction_step_s", &o->max_prediction_step_s);
  if (auto coefficients = node.OptionalChild("coefficients")) {
    if (!coefficients->IsMap()) {
      node.Fail("coefficients",
                "expected a mapping of coefficient names (" + OffsetCoefficientList() + ")");
    }
    for (OffsetCoefficientOptions& c : o->coefficients) c = OffsetCoefficientOptions{};
    for (const std::string& name : coefficients->Keys()) {
      int index = -1;
      for (int i = 0; i < kNumOffsetCoefficients; ++i) {
        if (OffsetCoefficientName(i) == name) index = i;
      }
      if (index < 0) {
        coefficients->Fail(name, "the offsets filter does not support coefficient '" + name +
                                     "'; supported: " + OffsetCoefficientList());
      }
      const ConfigNode entry = coefficients->Child(name);
      OffsetCoefficientOptions& c = o->coefficients[static_cast<std::size_t>(index)];
      c.estimated = true;
      if (!entry.IsMap()) {
        coefficients->Fail(name, "expected a mapping {process_noise_per_sqrt_s, initial_sigma}");
      }
      c.process_noise_per_sqrt_s = entry.RequireDouble("process_noise_per_sqrt_s");
      c.initial_sigma = entry.RequireDouble("initial_sigma");
      entry.CheckNoUnknownKeys();
    }
  }
  node.CheckNoUnknownKeys();
}

}  // namespace

int OffsetOptions::Count() const {
  if (!enabled) return 0;
  int n = 0;
  for (const OffsetCoefficientOptions& c : coefficients) n += c.estimated ? 1 : 0;
  return n;
}

const char* StateIntegrationName(OffsetOptions::StateIntegration integration) {
  return integration == OffsetOptions::StateIntegration::kEuler ? "euler" : "taylor";
}

std::string_view OffsetCoefficientName(int i) {
  return kParamNames[static_cast<std::size_t>(kOffsetCoefficients[static_cast<std::size_t>(i)])];
}

std::string OffsetCoefficientList() {
  std::string list;
  for (int i = 0; i < kNumOffsetCoefficients; ++i) {
    if (i > 0) list += ", ";
    list += OffsetCoefficientName(i);
  }
  return list;
}

namespace {

std::string Num(double v) { return FormatDouble(v); }

// Every range of the estimator options, in one place: the first option outside its range (named
// by its config key), if any.
std::optional<OptionProblem> FirstProblem(const EstimatorOptions& o) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  // Three per-axis values under `group`, in radians when the keys are in degrees.
  struct Axes {
    const char* group;
    const char* const* keys;
    const Vec3d* values;
  };
  static const char* const kGnss[3] = {"gnss_vn_m_s", "gnss_ve_m_s", "gnss_vd_m_s"};
  static const char* const kRatesDeg[3] = {"p_deg_s", "q_deg_s", "r_deg_s"};
  static const char* const kAttDeg[3] = {"psi_deg", "theta_deg", "phi_deg"};
  static const char* const kAcc[3] = {"ax_m_s2", "ay_m_s2", "az_m_s2"};
  static const char* const kQVel[3] = {"u_m_s2", "v_m_s2", "w_m_s2"};
  static const char* const kQRates[3] = {"p_rad_s2", "q_rad_s2", "r_rad_s2"};
  static const char* const kQAtt[3] = {"psi_rad_s", "theta_rad_s", "phi_rad_s"};
  static const char* const kQWind[3] = {"wind_n_m_s2", "wind_e_m_s2", "wind_d_m_s2"};
  static const char* const kP0Vel[3] = {"u_m_s", "v_m_s", "w_m_s"};
  static const char* const kP0Wind[3] = {"wind_n_m_s", "wind_e_m_s", "wind_d_m_s"};
  const EkfOptions& e = o.ekf;
  for (const Axes& a : {Axes{"ekf.measurement_noise.", kGnss, &e.sigma_gnss_velocity_m_s},
                        Axes{"ekf.measurement_noise.", kRatesDeg, &e.sigma_rate_rad_s},
                        Axes{"ekf.measurement_noise.", kAttDeg, &e.sigma_attitude_rad},
                        Axes{"ekf.measurement_noise.", kAcc, &e.sigma_accel_m_s2},
                        Axes{"ekf.process_noise.", kQVel, &e.q_air_velocity_m_s2},
                        Axes{"ekf.process_noise.", kQRates, &e.q_rate_rad_s2},
                        Axes{"ekf.process_noise.", kQAtt, &e.q_attitude_rad_s},
                        Axes{"ekf.process_noise.", kQWind, &e.q_wind_m_s2},
                        Axes{"ekf.initial_sigma.", kP0Vel, &e.p0_air_velocity_m_s},
                        Axes{"ekf.initial_sigma.", kRatesDeg, &e.p0_rate_rad_s},
                        Axes{"ekf.initial_sigma.", kAttDeg, &e.p0_attitude_rad},
                        Axes{"ekf.initial_sigma.", kP0Wind, &e.p0_wind_m_s}}) {
    for (int i = 0; i < 3; ++i) {
      if (!positive((*a.values)(i)))
        return OptionProblem{std::string(a.group) + a.keys[i], "must be > 0"};
    }
  }
  if (!positive(e.sigma_airspeed_m_s))
    return OptionProblem{"ekf.measurement_noise.airspeed_m_s", "must be > 0"};
  if (!(e.altitude_m >= -500.0 && e.altitude_m <= 10000.0))
    return OptionProblem{"ekf.altitude_m", "must be in [-500, 10000] m"};
  if (e.pd_check_interval_steps < 1 || e.pd_check_interval_steps > 1000000)
    return OptionProblem{"ekf.pd_check_interval_steps", "must be in [1, 1000000]"};
  if (!positive(e.max_prediction_step_s))
    return OptionProblem{"ekf.max_prediction_step_s", "must be > 0"};

  const AmaeOptions& a = o.amae;
  if (!positive(a.short_window_s)) return OptionProblem{"amae.short_window_s", "must be > 0"};
  if (!positive(a.long_window_s)) return OptionProblem{"amae.long_window_s", "must be > 0"};
  if (!(a.long_window_s > a.short_window_s)) {
    return OptionProblem{"amae.long_window_s",
                         "must be greater than short_window_s (T1 > T2, docs/method.md §7)"};
  }
  if (!(a.threshold_m_s >= 0.0 && a.threshold_m_s <= 1e6))
    return OptionProblem{"amae.threshold_m_s", "must be in [0, 1e6]"};
  if (!(a.gain_per_m_s >= 0.0 && a.gain_per_m_s <= 1e9))
    return OptionProblem{"amae.gain_per_m_s", "must be in [0, 1e9]"};
  for (const auto& [key, v] : {std::pair<const char*, double>{"amae.weight_long", a.weight_long},
                               {"amae.weight_short", a.weight_short},
                               {"amae.weight_raw", a.weight_raw}}) {
    if (!positive(v)) return OptionProblem{key, "must be > 0"};
  }
  if (std::abs(a.weight_long + a.weight_short + a.weight_raw - 1.0) > 1e-9) {
    return OptionProblem{"amae.weight_raw",
                         "the AMAE weights must sum to 1 (docs/method.md §7); weight_long + "
                         "weight_short + weight_raw = " +
                             Num(a.weight_long + a.weight_short + a.weight_raw)};
  }

  const OffsetOptions& f = o.offsets;
  for (int i = 0; i < kNumOffsetCoefficients; ++i) {
    const OffsetCoefficientOptions& c = f.coefficients[static_cast<std::size_t>(i)];
    if (!c.estimated) continue;
    // Built only for a problem: the validator runs once per estimator run, allocation-free.
    const auto key = [i] {
      return "offsets.coefficients." + std::string(OffsetCoefficientName(i));
    };
    if (!(c.process_noise_per_sqrt_s >= 0.0) || !std::isfinite(c.process_noise_per_sqrt_s)) {
      return OptionProblem{key() + ".process_noise_per_sqrt_s",
                           "value " + Num(c.process_noise_per_sqrt_s) + " must be >= 0 and finite"};
    }
    if (!positive(c.initial_sigma)) {
      return OptionProblem{key() + ".initial_sigma",
                           "value " + Num(c.initial_sigma) + " must be > 0 and finite"};
    }
  }
  if (f.enabled && f.Count() == 0) {
    return OptionProblem{"offsets.enabled",
                         "offsets are enabled but no coefficient is listed; list at least one "
                         "under 'coefficients' (" +
                             OffsetCoefficientList() + ") or set enabled: false"};
  }
  if (!(f.max_prediction_step_s >= 1e-4 && f.max_prediction_step_s <= 0.1))
    return OptionProblem{"offsets.max_prediction_step_s", "must be in [1e-4, 0.1] s"};
  return std::nullopt;
}

}  // namespace

EstimatorOptions ParseEstimatorOptions(const ConfigNode& node) {
  EstimatorOptions o;
  node.CheckFormatVersion(kEstimatorFormatVersion, "estimator");
  std::string name;
  node.Read("name", &name);
  if (auto ekf = node.OptionalChild("ekf")) ParseEkf(*ekf, &o.ekf);
  if (auto amae = node.OptionalChild("amae")) ParseAmae(*amae, &o.amae);
  if (auto direct = node.OptionalChild("direct")) ParseDirect(*direct, &o.direct);
  if (auto offsets = node.OptionalChild("offsets")) ParseOffsets(*offsets, &o.offsets);
  node.CheckNoUnknownKeys();
  if (const std::optional<OptionProblem> problem = FirstProblem(o))
    node.FailAtPath(problem->key, problem->what);
  return o;
}

EstimatorOptions LoadEstimatorOptions(const std::filesystem::path& path) {
  return ParseEstimatorOptions(ConfigNode::LoadFile(path));
}

void ValidateEstimatorOptions(const EstimatorOptions& options, const std::string& context) {
  if (const std::optional<OptionProblem> problem = FirstProblem(options))
    throw InputError(context + ": " + problem->Describe());
}

}  // namespace aerosens
