// Benchmarks of the identification (identification/fit.h) on the refit study of
// configs/identification/refit_study.yaml: the identification scenario (maneuvers) simulated once
// with its seed, the prior with CL0, CLalpha and CD0 wrong, a piecewise-linear wind.
//
// BM_IdentCostJacobian: one evaluation of the cost, the residuals and the sparse Jacobian of the
// fit problem through ceres::Problem::Evaluate: the SampleResidual functor of
// identification/residuals.h with Ceres autodiff, one residual block per sample of the fit window,
// parameter blocks as in the fit (the free coefficients, the two wind knots around each sample),
// plus the wind-smoothness blocks between knots: the problem the fit solves, at the prior.
// "items" are samples.
//
// BM_IdentFit: FitFlightLog on the simulated log: data preparation and flight-path reconstruction,
// the Ceres solve, covariance, identifiability and validation, without writing anything.
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "identification/fit.h"
#include "identification/fit_data.h"
#include "identification/fit_job.h"
#include "identification/fit_problem.h"
#include "identification/residuals.h"

namespace aerosens::bench {

using identification::AcquireFitLog;
using identification::ChannelSet;
using identification::FitAerodynamicModel;
using identification::FitData;
using identification::FitFlightLog;
using identification::FitJob;
using identification::FitProblem;
using identification::FitResult;
using identification::LoadFitJob;
using identification::MakeLayout;
using identification::PrepareFitData;
using identification::SampleResidual;
using identification::SelectChannels;
using identification::SplitFitData;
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

// The fit problem at the prior: the one FitAerodynamicModel solves (identification/fit_problem.h).
struct CostProblem {
  explicit CostProblem(const IdentInputs& in)
      : channels(SelectChannels(in.job.options, in.fit)),
        problem(in.fit, in.prior, in.job.options, channels, MakeLayout(in.job.options), &warnings) {
  }
  std::vector<std::string> warnings;
  ChannelSet channels;
  FitProblem problem;
};

void BM_IdentCostJacobian(benchmark::State& state) {
  const IdentInputs& in = Inputs();
  CostProblem cp(in);
  ceres::Problem::EvaluateOptions eo;
  eo.num_threads = 1;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  for (auto _ : state) {
    if (!cp.problem.problem().Evaluate(eo, &cost, &residuals, nullptr, &jacobian)) {
      state.SkipWithError("ceres::Problem::Evaluate failed");
      break;
    }
    benchmark::DoNotOptimize(jacobian.values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.fit.samples.size()));
  state.counters["samples"] = static_cast<double>(in.fit.samples.size());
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
