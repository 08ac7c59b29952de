// Benchmarks of the identification (identification/fit.h) on the refit study of
// configs/identification/refit_study.yaml: the identification scenario (maneuvers) simulated once
// with its seed, the prior with CL0, CLalpha and CD0 wrong, a piecewise-linear wind.
//
// BM_IdentCostJacobian: one evaluation of the cost, the residuals and the sparse Jacobian of the
// fit problem through ceres::Problem::Evaluate: the SampleResidual functor of
// identification/residuals.h with Ceres autodiff, one residual block per sample of the fit window,
// parameter blocks as in the fit (the free coefficients, the two wind knots around each sample).
// "items" are samples (residual blocks).
//
// BM_IdentFit: FitFlightLog on the simulated log: data preparation and flight-path reconstruction,
// the Ceres solve, covariance, identifiability and validation, without writing anything.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "identification/fit.h"
#include "identification/fit_data.h"
#include "identification/fit_job.h"
#include "identification/residuals.h"

namespace aerosens::bench {
namespace {

struct IdentInputs {
  FitJob job;
  FlightLog log;
  Aircraft prior;
  std::optional<Aircraft> truth;
  FitData fit;
  FitData validation;
};

const IdentInputs& Inputs() {
  static const std::unique_ptr<IdentInputs> inputs = [] {
    auto in = std::make_unique<IdentInputs>();
    in->job =
        LoadFitJob(std::string(AEROSENS_SOURCE_DIR) + "/configs/identification/refit_study.yaml");
    std::string description;
    in->log = AcquireFitLog(in->job, &description, &in->truth);
    in->prior = LoadAircraft(in->job.prior);
    const FitData all = PrepareFitData(in->log, in->job.options);
    SplitFitData(all, in->job.options.validation_fraction, &in->fit, &in->validation);
    return in;
  }();
  return *inputs;
}

// The fit problem at the prior, built from the public residual functor.
class CostProblem {
 public:
  explicit CostProblem(const IdentInputs& in) : in_(in), mp_(in.prior.mass_kg, in.prior.Inertia()) {
    const FitOptions& o = in.job.options;
    channels_ = SelectChannels(o, in.fit);
    layout_.free_params = o.free_params;
    layout_.wind_knots = o.wind.model == WindModel::kFixed      ? 0
                         : o.wind.model == WindModel::kConstant ? 1
                                                                : 2;
    layout_.accel_axes = o.biases.accel_axes;
    layout_.airspeed_scale = o.biases.airspeed_scale;
    layout_.fixed_wind_ned = o.wind.fixed_ned;
    knots_ = MakeWindKnots(o.wind, in.fit.t_begin(), in.fit.t_end());
    if (layout_.wind_knots == 2 && knots_.wind_ned.size() < 2) layout_.wind_knots = 1;
    coeffs_.clear();
    for (int p : layout_.free_params) coeffs_.push_back(in.prior.params[p]);
    wind_.assign(3 * std::max<std::size_t>(knots_.wind_ned.size(), 1), 0.0);
    bias_ = {0.0, 0.0, 0.0};
    ceres::Problem::Options po;
    problem_ = std::make_unique<ceres::Problem>(po);
    for (const FitSample& s : in.fit.samples) {
      std::size_t j = 0;
      double lambda = 0.0;
      knots_.Locate(s.t_s, &j, &lambda);
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SampleResidual, 8>(new SampleResidual(
          &in.prior, &mp_, &s, in.fit.density_kg_m3, &layout_, &channels_, lambda));
      std::vector<double*> args;
      if (!coeffs_.empty()) {
        cost->AddParameterBlock(static_cast<int>(coeffs_.size()));
        args.push_back(coeffs_.data());
      }
      if (layout_.wind_knots >= 1) {
        cost->AddParameterBlock(3);
        args.push_back(&wind_[3 * j]);
        if (layout_.wind_knots == 2) {
          cost->AddParameterBlock(3);
          args.push_back(&wind_[3 * std::min(j + 1, knots_.wind_ned.size() - 1)]);
        }
      }
      for (int i = 0; i < 3; ++i) {
        if (!layout_.accel_axes[static_cast<std::size_t>(i)]) continue;
        cost->AddParameterBlock(1);
        args.push_back(&bias_[static_cast<std::size_t>(i)]);
      }
      if (layout_.airspeed_scale) {
        cost->AddParameterBlock(1);
        args.push_back(&scale_);
      }
      cost->SetNumResiduals(channels_.Count());
      problem_->AddResidualBlock(cost, nullptr, args);
    }
  }

  ceres::Problem& problem() { return *problem_; }
  std::size_t samples() const { return in_.fit.samples.size(); }

 private:
  const IdentInputs& in_;
  MassProperties mp_;
  ChannelSet channels_;
  ResidualLayout layout_;
  WindKnots knots_;
  std::vector<double> coeffs_;
  std::vector<double> wind_;
  std::array<double, 3> bias_{};
  double scale_ = 1.0;
  std::unique_ptr<ceres::Problem> problem_;
};

void BM_IdentCostJacobian(benchmark::State& state) {
  CostProblem cp(Inputs());
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = 1;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  for (auto _ : state) {
    if (!cp.problem().Evaluate(eo, &cost, &residuals, nullptr, &jacobian)) {
      state.SkipWithError("ceres::Problem::Evaluate failed");
      break;
    }
    benchmark::DoNotOptimize(jacobian.values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cp.samples()));
  state.counters["samples"] = static_cast<double>(cp.samples());
  state.counters["residuals"] = static_cast<double>(residuals.size());
  state.counters["unknowns"] = static_cast<double>(jacobian.num_cols);
}
BENCHMARK(BM_IdentCostJacobian)->Unit(benchmark::kMillisecond);

void BM_IdentFit(benchmark::State& state) {
  const IdentInputs& in = Inputs();
  const Aircraft* truth = in.truth ? &*in.truth : nullptr;
  int iterations = 0;
  for (auto _ : state) {
    const FitResult r = FitFlightLog(in.log, in.prior, in.job.options, truth, nullptr);
    benchmark::DoNotOptimize(r.final_cost);
    iterations = r.iterations;
  }
  state.counters["solver_iterations"] = static_cast<double>(iterations);
}
BENCHMARK(BM_IdentFit)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerosens::bench
