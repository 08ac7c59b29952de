#include "identification/fit_options.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "core/aircraft/parameters.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"

namespace aerosens::identification {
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
  n.Read("segment_s", &o->segment_s);
  n.Read("random_walk_m_s_per_sqrt_s", &o->random_walk_m_s_per_sqrt_s);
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
  n.Read("angular_accel_window_s", &o->angular_accel_window_s);
  n.CheckNoUnknownKeys();
}

void ReadSigmas(const ConfigNode& n, SigmaOptions* o) {
  n.Read("accel_m_s2", &o->accel_m_s2);
  n.Read("airspeed_m_s", &o->airspeed_m_s);
  n.ReadAngleDeg("vane_deg", &o->vane_rad);
  n.Read("moment_N_m", &o->moment_n_m);
  n.CheckNoUnknownKeys();
}

void ReadReconstruction(const ConfigNode& n, ReconstructionOptions* o) {
  n.Read("enabled", &o->enabled);
  n.ReadAngleDeg("attitude_sigma_deg", &o->attitude_sigma_rad);
  double v = o->gyro_sigma_rad_s * kRadToDeg;
  n.Read("gyro_sigma_deg_s", &v);
  o->gyro_sigma_rad_s = v * kDegToRad;
  v = o->gyro_bias_sigma_rad_s * kRadToDeg;
  n.Read("gyro_bias_sigma_deg_s", &v);
  o->gyro_bias_sigma_rad_s = v * kDegToRad;
  n.Read("gyro_bias_walk_rad_s", &o->gyro_bias_walk_rad_s);
  n.Read("gnss_velocity_sigma_m_s", &o->gnss_velocity_sigma_m_s);
  n.Read("accel_sigma_m_s2", &o->accel_sigma_m_s2);
  n.Read("accel_bias_sigma_m_s2", &o->accel_bias_sigma_m_s2);
  n.Read("accel_bias_walk_m_s2", &o->accel_bias_walk_m_s2);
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
  n.Read("scale", &o->scale);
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

namespace {

// Every range of the fit options, in one place: the first option outside its range, if any.
std::optional<OptionProblem> FirstProblem(const FitOptions& o) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  for (int p : o.free_params) {
    if (p < 0 || p >= kNumParams)
      return OptionProblem{"free", "index " + std::to_string(p) + " is out of range"};
  }
  if (!positive(o.wind.segment_s)) return OptionProblem{"wind.segment_s", "must be > 0"};
  if (!(o.wind.random_walk_m_s_per_sqrt_s >= 0.0 && o.wind.random_walk_m_s_per_sqrt_s <= 1e6))
    return OptionProblem{"wind.random_walk_m_s_per_sqrt_s", "must be in [0, 1e6]"};
  if (!o.wind.fixed_ned.allFinite()) return OptionProblem{"wind.fixed_ned_m_s", "must be finite"};
  if (!positive(o.residuals.angular_accel_window_s))
    return OptionProblem{"residuals.angular_accel_window_s", "must be > 0"};
  if (!o.residuals.specific_force && !o.residuals.airspeed &&
      o.residuals.vanes == UseChannel::kNo && !o.residuals.moments) {
    return OptionProblem{"residuals", "no residual channel is enabled"};
  }
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"sigmas.accel_m_s2", o.sigmas.accel_m_s2},
        {"sigmas.airspeed_m_s", o.sigmas.airspeed_m_s},
        {"sigmas.vane_deg", o.sigmas.vane_rad},
        {"sigmas.moment_N_m", o.sigmas.moment_n_m}}) {
    if (!positive(v)) return OptionProblem{key, "must be > 0"};
  }
  const auto& r = o.reconstruction;
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"reconstruction.attitude_sigma_deg", r.attitude_sigma_rad},
        {"reconstruction.gyro_sigma_deg_s", r.gyro_sigma_rad_s},
        {"reconstruction.gyro_bias_sigma_deg_s", r.gyro_bias_sigma_rad_s},
        {"reconstruction.gyro_bias_walk_rad_s", r.gyro_bias_walk_rad_s},
        {"reconstruction.gnss_velocity_sigma_m_s", r.gnss_velocity_sigma_m_s},
        {"reconstruction.accel_sigma_m_s2", r.accel_sigma_m_s2},
        {"reconstruction.accel_bias_sigma_m_s2", r.accel_bias_sigma_m_s2},
        {"reconstruction.accel_bias_walk_m_s2", r.accel_bias_walk_m_s2}}) {
    if (!positive(v)) return OptionProblem{key, "must be > 0"};
  }
  if (!positive(o.loss.scale)) return OptionProblem{"loss.scale", "must be > 0"};
  for (const auto& [p, b] : o.bounds) {
    if (p < 0 || p >= kNumParams)
      return OptionProblem{"bounds", "bound on an unknown parameter index"};
    if (!(b.lower < b.upper)) {
      return OptionProblem{
          "bounds." + std::string(kParamNames[static_cast<std::size_t>(p)]),
          "lower bound " + Num(b.lower) + " must be below upper bound " + Num(b.upper)};
    }
  }
  if (!(o.density_kg_m3 >= 0.0) || !std::isfinite(o.density_kg_m3))
    return OptionProblem{"air.density_kg_m3", "must be > 0 (or 0 for the log's metadata)"};
  if (!(o.t_start_s < o.t_end_s))
    return OptionProblem{"window.end_s", "must be greater than window.start_s"};
  if (o.sample_stride < 1 || o.sample_stride > 1000)
    return OptionProblem{"window.sample_stride", "must be in [1, 1000]"};
  if (!(o.segments.min_airspeed_m_s >= 0.0) || !std::isfinite(o.segments.min_airspeed_m_s))
    return OptionProblem{"segments.min_airspeed_m_s", "must be > 0 (or 0 for the prior's default)"};
  if (!(o.segments.min_duration_s >= 0.0 && o.segments.min_duration_s <= 1e9))
    return OptionProblem{"segments.min_duration_s", "must be in [0, 1e9]"};
  if (!positive(o.segments.max_gap_s)) return OptionProblem{"segments.max_gap_s", "must be > 0"};
  if (!(o.validation_fraction >= 0.0 && o.validation_fraction <= 0.9))
    return OptionProblem{"validation.fraction", "must be in [0, 0.9]"};
  if (!positive(o.covariance.max_lag_s))
    return OptionProblem{"covariance.max_lag_s", "must be > 0"};
  if (!(o.covariance.min_reciprocal_condition >= 1e-300 &&
        o.covariance.min_reciprocal_condition <= 1e-2))
    return OptionProblem{"covariance.min_reciprocal_condition", "must be in [1e-300, 1e-2]"};
  const auto& id = o.identifiability;
  if (!(id.correlation_threshold >= 1e-6 && id.correlation_threshold <= 1.0 - 1e-9))
    return OptionProblem{"identifiability.correlation_threshold", "must be in [1e-6, 1 - 1e-9]"};
  if (!positive(id.relative_error_threshold))
    return OptionProblem{"identifiability.relative_error_threshold", "must be > 0"};
  if (!(id.rank_tolerance >= 1e-300 && id.rank_tolerance <= 1e-2))
    return OptionProblem{"identifiability.rank_tolerance", "must be in [1e-300, 1e-2]"};
  if (o.solver.max_iterations < 1 || o.solver.max_iterations > 100000)
    return OptionProblem{"solver.max_iterations", "must be in [1, 100000]"};
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"solver.function_tolerance", o.solver.function_tolerance},
        {"solver.gradient_tolerance", o.solver.gradient_tolerance},
        {"solver.parameter_tolerance", o.solver.parameter_tolerance}}) {
    if (!positive(v)) return OptionProblem{key, "must be > 0"};
  }
  if (o.solver.threads < 1 || o.solver.threads > 256)
    return OptionProblem{"solver.threads", "must be in [1, 256]"};
  return std::nullopt;
}

}  // namespace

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
    n->Read("density_kg_m3", &o.density_kg_m3);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("window")) {
    n->Read("start_s", &o.t_start_s);
    n->Read("end_s", &o.t_end_s);
    n->Read("sample_stride", &o.sample_stride);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("segments")) {
    n->Read("min_airspeed_m_s", &o.segments.min_airspeed_m_s);
    n->Read("min_duration_s", &o.segments.min_duration_s);
    n->Read("max_gap_s", &o.segments.max_gap_s);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("validation")) {
    n->Read("fraction", &o.validation_fraction);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("covariance")) {
    n->Read("coloured_residuals", &o.covariance.coloured_residuals);
    n->Read("max_lag_s", &o.covariance.max_lag_s);
    n->Read("min_reciprocal_condition", &o.covariance.min_reciprocal_condition);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("identifiability")) {
    n->Read("correlation_threshold", &o.identifiability.correlation_threshold);
    n->Read("relative_error_threshold", &o.identifiability.relative_error_threshold);
    n->Read("rank_tolerance", &o.identifiability.rank_tolerance);
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("solver")) {
    n->Read("max_iterations", &o.solver.max_iterations);
    n->Read("function_tolerance", &o.solver.function_tolerance);
    n->Read("gradient_tolerance", &o.solver.gradient_tolerance);
    n->Read("parameter_tolerance", &o.solver.parameter_tolerance);
    n->Read("threads", &o.solver.threads);
    n->Read("progress", &o.solver.progress);
    n->CheckNoUnknownKeys();
  }
  if (const auto problem = FirstProblem(o)) node.FailAtPath(problem->key, problem->what);
  return o;
}

void ValidateFitOptions(const FitOptions& o, const std::string& context) {
  if (const auto problem = FirstProblem(o)) throw InputError(context + ": " + problem->Describe());
}

}  // namespace aerosens::identification
