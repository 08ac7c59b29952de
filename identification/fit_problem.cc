// The Ceres problem of a fit (fit_problem.h).
#include "identification/fit_problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/parameters.h"
#include "core/math/rotations.h"

namespace aerosens::identification {
namespace {

class ProgressPrinter : public ceres::IterationCallback {
 public:
  ProgressPrinter(std::ostream* out, std::string label) : out_(out), label_(std::move(label)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    char line[200];
    std::snprintf(
        line, sizeof(line),
        "%s iter %3d  cost %.6e  cost_change %+.3e  |gradient| %.3e  |step| %.3e  tr_radius %.2e",
        label_.c_str(), s.iteration, s.cost, s.cost_change, s.gradient_max_norm, s.step_norm,
        s.trust_region_radius);
    *out_ << line << "\n";
    out_->flush();
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::ostream* out_;
  std::string label_;
};

}  // namespace

ResidualLayout MakeLayout(const FitOptions& o) {
  ResidualLayout l;
  l.free_params = o.free_params;
  l.wind_knots = o.wind.model == WindModel::kFixed      ? 0
                 : o.wind.model == WindModel::kConstant ? 1
                                                        : 2;
  l.accel_axes = o.biases.accel_axes;
  l.airspeed_scale = o.biases.airspeed_scale;
  l.fixed_wind_ned = o.wind.fixed_ned;
  return l;
}

FitProblem::FitProblem(const FitData& data, const Aircraft& prior, const FitOptions& options,
                       const ChannelSet& channels, const ResidualLayout& layout,
                       std::vector<std::string>* warnings)
    : data_(data),
      prior_(prior),
      options_(options),
      channels_(channels),
      layout_(layout),
      mp_(prior.mass_kg, prior.Inertia()) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(po);
  if (options.loss.type == LossType::kHuber)
    loss_ = std::make_unique<ceres::HuberLoss>(options.loss.scale);
  if (options.loss.type == LossType::kCauchy)
    loss_ = std::make_unique<ceres::CauchyLoss>(options.loss.scale);

  coeffs_.resize(layout_.free_params.size());
  for (std::size_t i = 0; i < coeffs_.size(); ++i) {
    const int p = layout_.free_params[i];
    const Bound b = EffectiveBound(options, p);
    double v = prior.params[p];
    if (v < b.lower || v > b.upper) {
      const double clamped = std::clamp(v, b.lower, b.upper);
      warnings->push_back("prior " + std::string(kParamNames[static_cast<std::size_t>(p)]) + " = " +
                          std::to_string(v) + " is outside its bounds; the fit starts from " +
                          std::to_string(clamped));
      v = clamped;
    }
    coeffs_[i] = v;
  }
  bias_ = layout_.fixed_accel_bias;
  scale_ = layout_.fixed_airspeed_scale;
  wind_ = MakeWindKnots(options.wind, data.t_begin(), data.t_end());
  if (layout_.wind_knots == 0) wind_.fixed_ned = layout_.fixed_wind_ned;
  DropUnsupportedKnots(warnings);
  if (layout_.wind_knots == 2 && wind_.wind_ned.size() < 2) layout_.wind_knots = 1;
  InitialWind();
  wind_storage_.resize(3 * wind_.wind_ned.size());
  for (std::size_t j = 0; j < wind_.wind_ned.size(); ++j) {
    for (int i = 0; i < 3; ++i)
      wind_storage_[3 * j + static_cast<std::size_t>(i)] = wind_.wind_ned[j](i);
  }
  Build();
}

ceres::Solver::Summary FitProblem::Solve(std::ostream* progress, const std::string& label) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = num_unknowns() <= 100 ? ceres::DENSE_QR : ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options_.solver.max_iterations;
  so.function_tolerance = options_.solver.function_tolerance;
  so.gradient_tolerance = options_.solver.gradient_tolerance;
  so.parameter_tolerance = options_.solver.parameter_tolerance;
  so.num_threads = options_.solver.threads;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ProgressPrinter printer(progress, label);
  if (progress != nullptr && options_.solver.progress) so.callbacks.push_back(&printer);
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem_.get(), &summary);
  // Copy the solution out.
  for (std::size_t j = 0; j < wind_.wind_ned.size(); ++j) {
    wind_.wind_ned[j] =
        Vec3d(wind_storage_[3 * j], wind_storage_[3 * j + 1], wind_storage_[3 * j + 2]);
  }
  for (int i = 0; i < 3; ++i) {
    if (layout_.accel_axes[static_cast<std::size_t>(i)])
      bias_(i) = bias_storage_[static_cast<std::size_t>(i)];
  }
  return summary;
}

// The prior with the estimated coefficients.
Aircraft FitProblem::Fitted() const {
  Aircraft a = prior_;
  for (std::size_t i = 0; i < coeffs_.size(); ++i) a.params[layout_.free_params[i]] = coeffs_[i];
  return a;
}

void FitProblem::DropUnsupportedKnots(std::vector<std::string>* warnings) {
  // A knot in a data gap (between airborne segments, or a dropout) has no samples on either side:
  // nothing determines it but the random-walk prior, so it is removed. One warning for them all.
  std::size_t dropped = 0;
  double first = 0.0, last = 0.0;
  while (wind_.t_s.size() > 2) {
    std::vector<double> support(wind_.t_s.size(), 0.0);
    for (const FitSample& s : data_.samples) {
      std::size_t j = 0;
      double w = 0.0;
      wind_.Locate(s.t_s, &j, &w);
      support[j] += 1.0 - w;
      support[j + 1] += w;
    }
    WindKnots kept;
    for (std::size_t j = 0; j < support.size(); ++j) {
      const bool keep = support[j] >= 1e-6 ||
                        kept.t_s.size() + (support.size() - j) <= 2;  // at least 2 knots stay
      if (keep) {
        kept.t_s.push_back(wind_.t_s[j]);
        kept.wind_ned.push_back(wind_.wind_ned[j]);
        continue;
      }
      if (dropped++ == 0) first = wind_.t_s[j];
      last = wind_.t_s[j];
    }
    if (kept.t_s.size() == wind_.t_s.size()) break;
    wind_.t_s = std::move(kept.t_s);
    wind_.wind_ned = std::move(kept.wind_ned);
  }
  if (dropped > 0) {
    warnings->push_back(
        std::to_string(dropped) + " wind knot(s) between t = " + std::to_string(first) + " and " +
        std::to_string(last) + " s have no samples nearby (data gaps) and were removed");
  }
}

void FitProblem::InitialWind() {
  if (wind_.wind_ned.empty()) return;
  const Aircraft& ac = prior_;
  std::vector<Vec3d> sum(wind_.wind_ned.size(), Vec3d::Zero());
  std::vector<double> weight(wind_.wind_ned.size(), 0.0);
  for (const FitSample& s : data_.samples) {
    const Mat3d r_ned_body = s.r_body_ned.transpose();
    double v = s.airspeed_m_s > 1.0 ? s.airspeed_m_s / scale_ : s.v_ground_ned.norm();
    v = std::max(v, 1.0);
    const double qbar_s = 0.5 * data_.density_kg_m3 * v * v * ac.wing_area_m2;
    const double cl =
        LiftCoefficientFromSpecificForce(ac, qbar_s, s.specific_force_body(2) - bias_(2));
    double alpha = 0.05;
    if (ac.params[kCLalpha] > 0.5) {
      // Without the pitch-rate term (q_hat = 0).
      alpha =
          std::clamp(AlphaFromLiftCoefficient(ac.params, cl, 0.0, s.controls.delta_e), -0.3, 0.3);
    }
    const Vec3d v_body = AirVelocityBody(v, alpha, 0.0);
    const Vec3d w = s.v_ground_ned - r_ned_body * v_body;
    std::size_t j = 0;
    double lambda = 0.0;
    wind_.Locate(s.t_s, &j, &lambda);
    sum[j] += (1.0 - lambda) * w;
    weight[j] += 1.0 - lambda;
    if (j + 1 < sum.size()) {
      sum[j + 1] += lambda * w;
      weight[j + 1] += lambda;
    }
  }
  for (std::size_t j = 0; j < sum.size(); ++j) {
    if (weight[j] > 0.0) wind_.wind_ned[j] = sum[j] / weight[j];
  }
}

void FitProblem::Build() {
  ceres::Problem& pb = *problem_;
  bias_storage_ = {bias_(0), bias_(1), bias_(2)};
  if (!coeffs_.empty()) {
    pb.AddParameterBlock(coeffs_.data(), static_cast<int>(coeffs_.size()));
    blocks_.push_back(coeffs_.data());
    block_sizes_.push_back(static_cast<int>(coeffs_.size()));
    for (std::size_t i = 0; i < coeffs_.size(); ++i) {
      const Bound b = EffectiveBound(options_, layout_.free_params[i]);
      if (std::isfinite(b.lower))
        pb.SetParameterLowerBound(coeffs_.data(), static_cast<int>(i), b.lower);
      if (std::isfinite(b.upper))
        pb.SetParameterUpperBound(coeffs_.data(), static_cast<int>(i), b.upper);
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!layout_.accel_axes[static_cast<std::size_t>(i)]) continue;
    double* b = &bias_storage_[static_cast<std::size_t>(i)];
    pb.AddParameterBlock(b, 1);
    blocks_.push_back(b);
    block_sizes_.push_back(1);
  }
  if (layout_.airspeed_scale) {
    pb.AddParameterBlock(&scale_, 1);
    pb.SetParameterLowerBound(&scale_, 0, 0.5);
    pb.SetParameterUpperBound(&scale_, 0, 2.0);
    blocks_.push_back(&scale_);
    block_sizes_.push_back(1);
  }
  int columns = 0;
  for (int s : block_sizes_) columns += s;
  if (columns != layout_.FirstWindColumn())
    throw std::logic_error("fit problem: parameter blocks out of the layout's column order");
  for (std::size_t j = 0; j < wind_.wind_ned.size(); ++j) {
    double* w = &wind_storage_[3 * j];
    pb.AddParameterBlock(w, 3);
    blocks_.push_back(w);
    block_sizes_.push_back(3);
  }

  const int nres = channels_.Count();
  for (const FitSample& s : data_.samples) {
    std::size_t j = 0;
    double lambda = 0.0;
    wind_.Locate(s.t_s, &j, &lambda);
    auto* functor =
        new SampleResidual(&prior_, &mp_, &s, data_.density_kg_m3, &layout_, &channels_, lambda);
    auto* cost = new ceres::DynamicAutoDiffCostFunction<SampleResidual, 8>(functor);
    std::vector<double*> args;
    if (!coeffs_.empty()) {
      cost->AddParameterBlock(static_cast<int>(coeffs_.size()));
      args.push_back(coeffs_.data());
    }
    if (layout_.wind_knots >= 1) {
      cost->AddParameterBlock(3);
      args.push_back(&wind_storage_[3 * j]);
      if (layout_.wind_knots == 2) {
        cost->AddParameterBlock(3);
        args.push_back(&wind_storage_[3 * std::min(j + 1, wind_.wind_ned.size() - 1)]);
      }
    }
    for (int i = 0; i < 3; ++i) {
      if (!layout_.accel_axes[static_cast<std::size_t>(i)]) continue;
      cost->AddParameterBlock(1);
      args.push_back(&bias_storage_[static_cast<std::size_t>(i)]);
    }
    if (layout_.airspeed_scale) {
      cost->AddParameterBlock(1);
      args.push_back(&scale_);
    }
    cost->SetNumResiduals(nres);
    sample_blocks_.push_back(pb.AddResidualBlock(cost, loss_.get(), args));
  }
  all_residual_blocks_ = sample_blocks_;
  if (layout_.wind_knots == 2 && options_.wind.random_walk_m_s_per_sqrt_s > 0.0) {
    for (std::size_t j = 0; j + 1 < wind_.wind_ned.size(); ++j) {
      const double sigma =
          options_.wind.random_walk_m_s_per_sqrt_s * std::sqrt(wind_.t_s[j + 1] - wind_.t_s[j]);
      auto* cost = new ceres::AutoDiffCostFunction<WindSmoothnessResidual, 3, 3, 3>(
          new WindSmoothnessResidual{1.0 / sigma});
      all_residual_blocks_.push_back(
          pb.AddResidualBlock(cost, nullptr, &wind_storage_[3 * j], &wind_storage_[3 * j + 3]));
    }
  }
}

}  // namespace aerosens::identification
