#include "core/estimation/estimator_options.h"

#include <cmath>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"

namespace aerosens {
namespace {

// Reads a positive value given in degrees (key ends in _deg) or degrees per second (_deg_s) into
// radians (per second).
void ReadPositiveDeg(const ConfigNode& node, const std::string& key, double* out_rad) {
  double deg = *out_rad * kRadToDeg;
  node.ReadPositive(key, &deg);
  *out_rad = deg * kDegToRad;
}

void ReadAxes(const ConfigNode& node, const char* const keys[3], Vec3d* out, bool degrees) {
  for (int i = 0; i < 3; ++i) {
    if (degrees) {
      ReadPositiveDeg(node, keys[i], &(*out)(i));
    } else {
      node.ReadPositive(keys[i], &(*out)(i));
    }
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
    r->ReadPositive("airspeed_m_s", &o->sigma_airspeed_m_s);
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
  node.ReadInRange("altitude_m", &o->altitude_m, -500.0, 10000.0);
  node.ReadInRange("pd_check_interval_steps", &o->pd_check_interval_steps, 1, 1000000);
  node.ReadPositive("max_prediction_step_s", &o->max_prediction_step_s);
  node.CheckNoUnknownKeys();
}

void ParseAmae(const ConfigNode& node, AmaeOptions* o) {
  node.Read("enabled", &o->enabled);
  node.ReadPositive("long_window_s", &o->long_window_s);
  node.ReadPositive("short_window_s", &o->short_window_s);
  node.ReadInRange("threshold_m_s", &o->threshold_m_s, 0.0, 1e6);
  node.ReadInRange("gain_per_m_s", &o->gain_per_m_s, 0.0, 1e9);
  node.ReadPositive("weight_long", &o->weight_long);
  node.ReadPositive("weight_short", &o->weight_short);
  node.ReadPositive("weight_raw", &o->weight_raw);
  node.CheckNoUnknownKeys();
  if (!(o->long_window_s > o->short_window_s)) {
    node.Fail("long_window_s",
              "long_window_s must be greater than short_window_s (T1 > T2, docs/method.md §7)");
  }
  if (std::abs(o->weight_long + o->weight_short + o->weight_raw - 1.0) > 1e-9) {
    node.Fail("weight_raw",
              "the AMAE weights must sum to 1 (docs/method.md §7); weight_long + weight_short + "
              "weight_raw = " +
                  std::to_string(o->weight_long + o->weight_short + o->weight_raw));
  }
}

void ParseDirect(const ConfigNode& node, DirectOptions* o) {
  node.Read("enabled", &o->enabled);
  std::string alignment = o->gnss_alignment == GnssAlignment::kHold ? "hold" : "interpolate";
  node.ReadChoice("gnss_alignment", &alignment, {"interpolate", "hold"});
  o->gnss_alignment = alignment == "hold" ? GnssAlignment::kHold : GnssAlignment::kInterpolate;
  node.CheckNoUnknownKeys();
}

// offsets: {enabled, coefficients: {<name>: {process_noise_per_sqrt_s, initial_sigma}, ...}}. A
// coefficients mapping replaces the default set: exactly the coefficients it names are estimated.
void ParseOffsets(const ConfigNode& node, OffsetOptions* o) {
  node.Read("enabled", &o->enabled);
  node.ReadInRange("max_prediction_step_s", &o->max_prediction_step_s, 1e-4, 0.1);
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
      if (!(c.process_noise_per_sqrt_s >= 0.0)) {
        entry.Fail("process_noise_per_sqrt_s",
                   "value " + FormatDouble(c.process_noise_per_sqrt_s) + " must be >= 0");
      }
      c.initial_sigma = entry.RequirePositive("initial_sigma");
      entry.CheckNoUnknownKeys();
    }
  }
  node.CheckNoUnknownKeys();
  if (o->enabled && o->Count() == 0) {
    node.Fail("enabled",
              "offsets are enabled but no coefficient is listed; list at least one under "
              "'coefficients' (" +
                  OffsetCoefficientList() + ") or set enabled: false");
  }
}

}  // namespace

int OffsetOptions::Count() const {
  if (!enabled) return 0;
  int n = 0;
  for (const OffsetCoefficientOptions& c : coefficients) n += c.estimated ? 1 : 0;
  return n;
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
  return o;
}

EstimatorOptions LoadEstimatorOptions(const std::filesystem::path& path) {
  return ParseEstimatorOptions(ConfigNode::LoadFile(path));
}

namespace {

// The first problem, naming the field ("" when the options are valid).
std::string FirstProblem(const EstimatorOptions& o) {
  auto positive3 = [](const Vec3d& v) { return (v.array() > 0.0).all() && v.allFinite(); };
  const EkfOptions& e = o.ekf;
  if (!positive3(e.sigma_gnss_velocity_m_s)) return "ekf.measurement_noise.gnss_*: must be > 0";
  if (!positive3(e.sigma_rate_rad_s)) return "ekf.measurement_noise.{p,q,r}_deg_s: must be > 0";
  if (!positive3(e.sigma_attitude_rad))
    return "ekf.measurement_noise.{psi,theta,phi}_deg: must be > 0";
  if (!positive3(e.sigma_accel_m_s2)) return "ekf.measurement_noise.a*_m_s2: must be > 0";
  if (!(e.sigma_airspeed_m_s > 0.0)) return "ekf.measurement_noise.airspeed_m_s: must be > 0";
  if (!positive3(e.q_air_velocity_m_s2)) return "ekf.process_noise.{u,v,w}_m_s2: must be > 0";
  if (!positive3(e.q_rate_rad_s2)) return "ekf.process_noise.{p,q,r}_rad_s2: must be > 0";
  if (!positive3(e.q_attitude_rad_s)) return "ekf.process_noise.{psi,theta,phi}_rad_s: must be > 0";
  if (!positive3(e.q_wind_m_s2)) return "ekf.process_noise.wind_*_m_s2: must be > 0";
  if (!positive3(e.p0_air_velocity_m_s) || !positive3(e.p0_rate_rad_s) ||
      !positive3(e.p0_attitude_rad) || !positive3(e.p0_wind_m_s)) {
    return "ekf.initial_sigma: every value must be > 0";
  }
  if (e.pd_check_interval_steps < 1) return "ekf.pd_check_interval_steps: must be >= 1";
  if (!(e.max_prediction_step_s > 0.0)) return "ekf.max_prediction_step_s: must be > 0";
  const AmaeOptions& a = o.amae;
  if (!(a.long_window_s > a.short_window_s) || !(a.short_window_s > 0.0)) {
    return "amae: need long_window_s > short_window_s > 0";
  }
  if (!(a.weight_long > 0.0 && a.weight_short > 0.0 && a.weight_raw > 0.0) ||
      std::abs(a.weight_long + a.weight_short + a.weight_raw - 1.0) > 1e-9) {
    return "amae: weights must be > 0 and sum to 1";
  }
  if (!(a.threshold_m_s >= 0.0) || !(a.gain_per_m_s >= 0.0))
    return "amae: threshold_m_s and gain_per_m_s must be >= 0";
  const OffsetOptions& f = o.offsets;
  for (int i = 0; i < kNumOffsetCoefficients; ++i) {
    const OffsetCoefficientOptions& c = f.coefficients[static_cast<std::size_t>(i)];
    if (!c.estimated) continue;
    const auto key = [i] {
      return "offsets.coefficients." + std::string(OffsetCoefficientName(i));
    };
    if (!(c.process_noise_per_sqrt_s >= 0.0) || !std::isfinite(c.process_noise_per_sqrt_s))
      return key() + ".process_noise_per_sqrt_s: must be >= 0 and finite";
    if (!(c.initial_sigma > 0.0) || !std::isfinite(c.initial_sigma))
      return key() + ".initial_sigma: must be > 0 and finite";
  }
  if (f.enabled && f.Count() == 0)
    return "offsets.enabled: no coefficient is estimated (list one or disable the offsets)";
  if (!(f.max_prediction_step_s >= 1e-4 && f.max_prediction_step_s <= 0.1))
    return "offsets.max_prediction_step_s: must be in [1e-4, 0.1] s";
  return "";
}

}  // namespace

void ValidateEstimatorOptions(const EstimatorOptions& options, const std::string& context) {
  const std::string problem = FirstProblem(options);
  if (!problem.empty()) throw InputError(context + ": " + problem);
}

}  // namespace aerosens
