#include "identification/fit_options.h"

#include <cmath>
#include <sstream>

#include "core/aircraft/parameters.h"
#include "core/common/error.h"
#include "core/config/config_node.h"

namespace aerosens {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

void ReadWind(const ConfigNode& n, WindFitOptions* o) {
  std::string model = WindModelName(o->model);
  n.ReadChoice("model", &model, {"fixed", "constant", "piecewise_linear"});
  o->model = model == "fixed"      ? WindModel::kFixed
             : model == "constant" ? WindModel::kConstant
                                   : WindModel::kPiecewiseLinear;
  n.ReadPositive("segment_s", &o->segment_s);
  n.ReadInRange("random_walk_m_s_per_sqrt_s", &o->random_walk_m_s_per_sqrt_s, 0.0, 1e6);
  if (n.Has("fixed_ned_m_s")) {
    std::vector<double> v;
    n.Read("fixed_ned_m_s", &v);
    if (v.size() != 3) n.Fail("fixed_ned_m_s", "expected a list of 3 numbers [north, east, down]");
    o->fixed_ned = Vec3d(v[0], v[1], v[2]);
  }
  n.CheckNoUnknownKeys();
}

void ReadBiases(const ConfigNode& n, BiasFitOptions* o) {
  if (auto axes = n.OptionalChild("accelerometer")) {
    o->accel_axes = {false, false, false};
    for (const ConfigNode& item : axes->Items()) {
      const std::string a = item.AsString();
      if (a == "x")
        o->accel_axes[0] = true;
      else if (a == "y")
        o->accel_axes[1] = true;
      else if (a == "z")
        o->accel_axes[2] = true;
      else
        item.Fail("", "unknown accelerometer axis '" + a + "'; expected x, y or z");
    }
  }
  n.Read("airspeed_scale", &o->airspeed_scale);
  n.CheckNoUnknownKeys();
}

void ReadResiduals(const ConfigNode& n, ResidualOptions* o) {
  n.Read("specific_force", &o->specific_force);
  n.Read("airspeed", &o->airspeed);
  std::string vanes = o->vanes == UseChannel::kAuto  ? "auto"
                      : o->vanes == UseChannel::kYes ? "yes"
                                                     : "no";
  if (n.Has("vanes")) {
    const YAML::Node v = n.yaml()["vanes"];
    if (v.IsScalar() && (v.Scalar() == "true" || v.Scalar() == "false")) {
      vanes = v.Scalar() == "true" ? "yes" : "no";
    } else {
      n.ReadChoice("vanes", &vanes, {"auto", "yes", "no"});
    }
  }
  o->vanes = vanes == "auto"  ? UseChannel::kAuto
             : vanes == "yes" ? UseChannel::kYes
                              : UseChannel::kNo;
  n.Read("moments", &o->moments);
  n.ReadPositive("angular_accel_window_s", &o->angular_accel_window_s);
  n.CheckNoUnknownKeys();
}

void ReadSigmas(const ConfigNode& n, SigmaOptions* o) {
  n.ReadPositive("accel_m_s2", &o->accel_m_s2);
  n.ReadPositive("airspeed_m_s", &o->airspeed_m_s);
  n.ReadAngleDeg("vane_deg", &o->vane_rad);
  if (!(o->vane_rad > 0.0)) n.Fail("vane_deg", "must be > 0");
  n.ReadPositive("moment_N_m", &o->moment_n_m);
  n.CheckNoUnknownKeys();
}

void ReadPositiveAngle(const ConfigNode& n, const std::string& key, double* out_rad) {
  n.ReadAngleDeg(key, out_rad);
  if (!(*out_rad > 0.0)) n.Fail(key, "must be > 0");
}

void ReadReconstruction(const ConfigNode& n, ReconstructionOptions* o) {
  n.Read("enabled", &o->enabled);
  ReadPositiveAngle(n, "attitude_sigma_deg", &o->attitude_sigma_rad);
  double v = o->gyro_sigma_rad_s * kRadToDeg;
  n.ReadPositive("gyro_sigma_deg_s", &v);
  o->gyro_sigma_rad_s = v * kDegToRad;
  v = o->gyro_bias_sigma_rad_s * kRadToDeg;
  n.ReadPositive("gyro_bias_sigma_deg_s", &v);
  o->gyro_bias_sigma_rad_s = v * kDegToRad;
  n.ReadPositive("gyro_bias_walk_rad_s", &o->gyro_bias_walk_rad_s);
  n.ReadPositive("gnss_velocity_sigma_m_s", &o->gnss_velocity_sigma_m_s);
  n.ReadPositive("accel_sigma_m_s2", &o->accel_sigma_m_s2);
  n.ReadPositive("accel_bias_sigma_m_s2", &o->accel_bias_sigma_m_s2);
  n.ReadPositive("accel_bias_walk_m_s2", &o->accel_bias_walk_m_s2);
  n.CheckNoUnknownKeys();
}

void ReadLoss(const ConfigNode& n, LossOptions* o) {
  std::string type = o->type == LossType::kNone    ? "none"
                     : o->type == LossType::kHuber ? "huber"
                                                   : "cauchy";
  n.ReadChoice("type", &type, {"none", "huber", "cauchy"});
  o->type = type == "none"    ? LossType::kNone
            : type == "huber" ? LossType::kHuber
                              : LossType::kCauchy;
  n.ReadPositive("scale", &o->scale);
  n.CheckNoUnknownKeys();
}

void ReadBounds(const ConfigNode& n, std::map<int, Bound>* bounds) {
  if (!n.IsMap()) n.Fail("", "expected a mapping of coefficient name to {lower, upper}");
  for (const std::string& name : n.Keys()) {
    const int index = ParamFromNameOrThrow(name, n.file() + ": key 'bounds." + name + "'");
    const ConfigNode b = n.Child(name);
    Bound bound = EffectiveBound(FitOptions{}, index);
    b.Read("lower", &bound.lower);
    b.Read("upper", &bound.upper);
    b.CheckNoUnknownKeys();
    if (!(bound.lower < bound.upper))
      b.Fail("",
             "lower bound " + Num(bound.lower) + " must be below upper bound " + Num(bound.upper));
    (*bounds)[index] = bound;
  }
}

}  // namespace

std::string WindModelName(WindModel model) {
  switch (model) {
    case WindModel::kFixed:
      return "fixed";
    case WindModel::kConstant:
      return "constant";
    case WindModel::kPiecewiseLinear:
      return "piecewise_linear";
  }
  return "constant";
}

std::map<int, Bound> DefaultBounds() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{kCLalpha, {0.0, inf}}, {kCD0, {0.0, inf}}, {kCDalpha2, {0.0, inf}}, {kTp, {1e-3, inf}}};
}

Bound EffectiveBound(const FitOptions& options, int param) {
  const auto user = options.bounds.find(param);
  if (user != options.bounds.end()) return user->second;
  const auto defaults = DefaultBounds();
  const auto d = defaults.find(param);
  return d != defaults.end() ? d->second : Bound{};
}

std::vector<int> ParseFreeList(const std::string& list, const std::string& context) {
  std::vector<int> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = Trim(item);
    if (item.empty()) continue;
    const int index = ParamFromNameOrThrow(item, context);
    for (int existing : out) {
      if (existing == index)
        throw InputError(context + ": coefficient '" + item + "' is listed twice");
    }
    out.push_back(index);
  }
  if (out.empty()) throw InputError(context + ": the list of free coefficients is empty");
  return out;
}

FitOptions ParseFitOptions(const ConfigNode& node) {
  FitOptions o;
  if (node.Has("free")) {
    const ConfigNode list = node.Child("free");
    for (const ConfigNode& item : list.Items()) {
      const std::string name = item.AsString();
      const int index = ParamFromNameOrThrow(
          name, item.file() + ":" + std::to_string(item.line()) + ": key 'free'");
      for (int existing : o.free_params) {
        if (existing == index) item.Fail("", "coefficient '" + name + "' is listed twice");
      }
      o.free_params.push_back(index);
    }
  }
  if (auto n = node.OptionalChild("wind")) ReadWind(*n, &o.wind);
  if (auto n = node.OptionalChild("biases")) ReadBiases(*n, &o.biases);
  if (auto n = node.OptionalChild("residuals")) ReadResiduals(*n, &o.residuals);
  if (auto n = node.OptionalChild("sigmas")) ReadSigmas(*n, &o.sigmas);
  if (auto n = node.OptionalChild("reconstruction")) ReadReconstruction(*n, &o.reconstruction);
  if (auto n = node.OptionalChild("loss")) ReadLoss(*n, &o.loss);
  if (auto n = node.OptionalChild("bounds")) ReadBounds(*n, &o.bounds);
  if (auto n = node.OptionalChild("air")) {
    n->ReadPositive("density_kg_m3", &o.density_kg_m3);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("window")) {
    n->Read("start_s", &o.t_start_s);
    n->Read("end_s", &o.t_end_s);
    if (!(o.t_start_s < o.t_end_s)) n->Fail("end_s", "must be greater than start_s");
    n->ReadInRange("sample_stride", &o.sample_stride, 1, 1000);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("segments")) {
    n->ReadPositive("min_airspeed_m_s", &o.segments.min_airspeed_m_s);
    n->ReadInRange("min_duration_s", &o.segments.min_duration_s, 0.0, 1e9);
    n->ReadPositive("max_gap_s", &o.segments.max_gap_s);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("validation")) {
    n->ReadInRange("fraction", &o.validation_fraction, 0.0, 0.9);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("covariance")) {
    n->Read("coloured_residuals", &o.covariance.coloured_residuals);
    n->ReadPositive("max_lag_s", &o.covariance.max_lag_s);
    n->ReadInRange("min_reciprocal_condition", &o.covariance.min_reciprocal_condition, 1e-300,
                   1e-2);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("identifiability")) {
    n->ReadInRange("correlation_threshold", &o.identifiability.correlation_threshold, 1e-6,
                   1.0 - 1e-9);
    n->ReadPositive("relative_error_threshold", &o.identifiability.relative_error_threshold);
    n->ReadInRange("rank_tolerance", &o.identifiability.rank_tolerance, 1e-300, 1e-2);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("solver")) {
    n->ReadInRange("max_iterations", &o.solver.max_iterations, 1, 100000);
    n->ReadPositive("function_tolerance", &o.solver.function_tolerance);
    n->ReadPositive("gradient_tolerance", &o.solver.gradient_tolerance);
    n->ReadPositive("parameter_tolerance", &o.solver.parameter_tolerance);
    n->ReadInRange("threads", &o.solver.threads, 1, 256);
    n->Read("progress", &o.solver.progress);
    n->CheckNoUnknownKeys();
  }
  return o;
}

void ValidateFitOptions(const FitOptions& o, const std::string& context) {
  const auto fail = [&](const std::string& what) { throw InputError(context + ": " + what); };
  for (int p : o.free_params) {
    if (p < 0 || p >= kNumParams)
      fail("free parameter index " + std::to_string(p) + " out of range");
  }
  if (!(o.wind.segment_s > 0.0)) fail("wind.segment_s must be > 0");
  if (!(o.wind.random_walk_m_s_per_sqrt_s >= 0.0))
    fail("wind.random_walk_m_s_per_sqrt_s must be >= 0");
  if (!o.wind.fixed_ned.allFinite()) fail("wind.fixed_ned_m_s must be finite");
  if (!(o.residuals.angular_accel_window_s > 0.0))
    fail("residuals.angular_accel_window_s must be > 0");
  if (!o.residuals.specific_force && !o.residuals.airspeed &&
      o.residuals.vanes == UseChannel::kNo && !o.residuals.moments) {
    fail("no residual channel is enabled");
  }
  if (!(o.sigmas.accel_m_s2 > 0.0 && o.sigmas.airspeed_m_s > 0.0 && o.sigmas.vane_rad > 0.0 &&
        o.sigmas.moment_n_m > 0.0)) {
    fail("every sigma must be > 0");
  }
  const auto& r = o.reconstruction;
  if (!(r.attitude_sigma_rad > 0.0 && r.gyro_sigma_rad_s > 0.0 && r.gyro_bias_sigma_rad_s > 0.0 &&
        r.gyro_bias_walk_rad_s > 0.0 && r.gnss_velocity_sigma_m_s > 0.0 &&
        r.accel_sigma_m_s2 > 0.0 && r.accel_bias_sigma_m_s2 > 0.0 &&
        r.accel_bias_walk_m_s2 > 0.0)) {
    fail("every reconstruction sigma must be > 0");
  }
  if (!(o.loss.scale > 0.0)) fail("loss.scale must be > 0");
  for (const auto& [p, b] : o.bounds) {
    if (p < 0 || p >= kNumParams) fail("bound on an unknown parameter index");
    if (!(b.lower < b.upper))
      fail("bound on " + std::string(kParamNames[static_cast<std::size_t>(p)]) +
           ": lower must be below upper");
  }
  if (!(o.density_kg_m3 >= 0.0))
    fail("air.density_kg_m3 must be > 0 (or 0 for the log's metadata)");
  if (!(o.t_start_s < o.t_end_s)) fail("window.end_s must be greater than window.start_s");
  if (o.sample_stride < 1) fail("window.sample_stride must be >= 1");
  if (!(o.segments.min_airspeed_m_s >= 0.0))
    fail("segments.min_airspeed_m_s must be > 0 (or 0 for the prior's default)");
  if (!(o.segments.min_duration_s >= 0.0)) fail("segments.min_duration_s must be >= 0");
  if (!(o.segments.max_gap_s > 0.0)) fail("segments.max_gap_s must be > 0");
  if (!(o.validation_fraction >= 0.0 && o.validation_fraction <= 0.9))
    fail("validation.fraction must be in [0, 0.9]");
  if (!(o.covariance.max_lag_s > 0.0)) fail("covariance.max_lag_s must be > 0");
  if (!(o.covariance.min_reciprocal_condition > 0.0))
    fail("covariance.min_reciprocal_condition must be > 0");
  const auto& id = o.identifiability;
  if (!(id.correlation_threshold > 0.0 && id.correlation_threshold < 1.0))
    fail("identifiability.correlation_threshold must be in (0, 1)");
  if (!(id.relative_error_threshold > 0.0))
    fail("identifiability.relative_error_threshold must be > 0");
  if (!(id.rank_tolerance > 0.0)) fail("identifiability.rank_tolerance must be > 0");
  if (o.solver.max_iterations < 1) fail("solver.max_iterations must be >= 1");
  if (!(o.solver.function_tolerance > 0.0 && o.solver.gradient_tolerance > 0.0 &&
        o.solver.parameter_tolerance > 0.0)) {
    fail("solver tolerances must be > 0");
  }
  if (o.solver.threads < 1) fail("solver.threads must be >= 1");
}

}  // namespace aerosens
