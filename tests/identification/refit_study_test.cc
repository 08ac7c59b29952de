// The documented refit example (docs/identification.md) end to end: simulate the identification
// scenario with the truth model, fit CL0, CLalpha and CD0 (and the wind) from the deliberately
// wrong prior, and check
//  - each fitted coefficient within 3 standard errors of the truth and within 0.01, 0.2, 0.002;
//  - the mean fitted wind within 0.3 m/s of the mean true wind, per component;
//  - the steady scenario estimated by the EKF with the fitted model: vertical-wind RMSE within 25 %
//  of
//    the RMSE with the true model (and below the prior's);
//  - the same fit on a log without maneuvers reports the unidentifiable pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "core/aircraft/parameters.h"
#include "core/estimation/estimator_options.h"
#include "core/evaluation/evaluate.h"
#include "core/sim/scenario.h"
#include "identification/fit.h"
#include "identification/fit_job.h"
#include "identification/fit_report.h"

namespace aerosens::identification {
namespace {

std::string Repo(const std::string& rel) { return std::string(AEROSENS_SOURCE_DIR) + "/" + rel; }

struct Refit {
  FitJob job;
  FitResult result;
  Aircraft truth;
  Aircraft prior;
};

Refit RunRefit(const std::string& config) {
  Refit r;
  r.job = LoadFitJob(Repo(config));
  r.job.options.solver.progress = false;
  std::string source;
  std::optional<Aircraft> truth;
  const FlightLog log = AcquireFitLog(r.job, &source, &truth);
  EXPECT_TRUE(truth.has_value());
  r.truth = *truth;
  r.prior = LoadAircraft(r.job.prior);
  r.result = FitFlightLog(log, r.prior, r.job.options, &r.truth, nullptr);
  std::cout << FormatEstimateTable(r.result) << FormatIssues(r.result)
            << FormatChannelTable(r.result);
  for (const auto& w : r.result.warnings) std::cout << "warning: " << w << "\n";
  return r;
}

TEST(RefitStudy, RecoversCoefficientsAndWindAndRepairsTheEstimator) {
  const Refit r = RunRefit("configs/identification/refit_study.yaml");
  const FitResult& f = r.result;
  const struct {
    const char* name;
    double tolerance;
  } coefficients[] = {{"CL0", 0.01}, {"CLalpha", 0.2}, {"CD0", 0.002}};
  for (const auto& c : coefficients) {
    const EstimatedQuantity* q = f.Find(c.name);
    ASSERT_NE(q, nullptr) << c.name;
    EXPECT_LT(std::abs(q->estimate - q->truth), 3.0 * q->std_error) << c.name;
    EXPECT_LT(std::abs(q->estimate - q->truth), c.tolerance) << c.name;
    EXPECT_TRUE(q->identified) << c.name;
  }
  for (const char* name : {"wind_n", "wind_e", "wind_d"}) {
    const EstimatedQuantity* q = f.Find(name);
    ASSERT_NE(q, nullptr) << name;
    EXPECT_LT(std::abs(q->estimate - q->truth), 0.3) << name;
  }
  EXPECT_TRUE(f.Identified());

  // The steady scenario estimated with the true, prior and fitted models (same log: common random
  // numbers).
  const Scenario steady = LoadScenario(Repo("configs/scenarios/steady.yaml"));
  const EstimatorOptions est = LoadEstimatorOptions(steady.estimator_config);
  FlightLog log;
  const RunResult with_truth = RunScenario(steady, r.truth, est, 1, {}, &log);
  const MetricsOptions metrics;
  const RunResult with_prior = EvaluateLog(log, r.prior, est, metrics);
  const RunResult with_fit = EvaluateLog(log, f.fitted, est, metrics);
  const double rmse_truth = with_truth.estimators.at("ekf").rmse_vertical;
  const double rmse_prior = with_prior.estimators.at("ekf").rmse_vertical;
  const double rmse_fit = with_fit.estimators.at("ekf").rmse_vertical;
  std::cout << "steady scenario, EKF vertical-wind RMSE: true model " << rmse_truth << ", prior "
            << rmse_prior << ", fitted " << rmse_fit << " m/s\n";
  EXPECT_LT(std::abs(rmse_fit - rmse_truth), 0.25 * rmse_truth);
  EXPECT_GT(rmse_prior, rmse_fit);
}

TEST(RefitStudy, WithoutManeuversReportsUnidentifiablePairs) {
  const Refit r = RunRefit("configs/identification/refit_no_maneuvers.yaml");
  const FitResult& f = r.result;
  EXPECT_FALSE(f.Identified());
  bool lift_pair = false;
  for (const auto& issue : f.issues) {
    const auto has = [&](const std::string& n) {
      return std::find(issue.parameters.begin(), issue.parameters.end(), n) !=
             issue.parameters.end();
    };
    if (has("CL0") && has("CLalpha")) lift_pair = true;
  }
  EXPECT_TRUE(lift_pair);
  EXPECT_FALSE(f.Find("CL0")->identified);
  EXPECT_FALSE(f.Find("CLalpha")->identified);
  // The excitation issues say why, and every quantity one names is marked.
  bool pitch_issue = false;
  for (const auto& issue : f.issues) {
    if (issue.kind != IssueKind::kNoExcitation) continue;
    pitch_issue = pitch_issue || issue.message.find("no pitch excitation") != std::string::npos;
    for (const auto& n : issue.parameters) EXPECT_FALSE(f.Find(n)->identified) << n;
  }
  EXPECT_TRUE(pitch_issue);
  // One heading: nothing checks the horizontal wind against an airspeed error, so it is marked.
  EXPECT_FALSE(f.Find("wind_n")->identified);
  EXPECT_FALSE(f.Find("wind_e")->identified);
}

}  // namespace
}  // namespace aerosens::identification
