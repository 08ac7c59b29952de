// AnalyzeStudy on sweep directories made by the engine with cheap run functions: per-point failure
// counts and statistics, and a Sobol design evaluated on the Ishigami function (analytic indices)
// in which one estimator fails on some points, so that the dropped base rows are reported.
#include "sweeps/analysis.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/common/csv.h"
#include "tests/sweeps/fake_study.h"
#include "tests/sweeps/test_files.h"

namespace aerosens::sweeps {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path TempDir(const std::string& name) {
  return ::aerosens::sweeps::testing::ScratchPath("aerosens_analysis_test_", name);
}

TEST(Analysis, OatSummaryCountsFailuresPerPoint) {
  const StudyPlan plan = fake::FakePlan();
  fake::FakeCounters counters;
  const fs::path dir = TempDir("oat");
  RunSweep(plan, fake::FakeFunctions(plan, &counters), fake::FakeProvenance(), EngineOptions{},
           dir);
  const AnalysisSummary a = AnalyzeStudy(dir);
  EXPECT_EQ(a.points, plan.num_points());
  auto summary = CsvReader::Open(dir / "summary.csv");
  int rows = 0;
  while (summary->Next()) {
    ++rows;
    const double x = summary->Double(summary->RequireColumn("x"));
    const double y = summary->Double(summary->RequireColumn("y"));
    const std::string est = summary->Cell(summary->RequireColumn("estimator"));
    const std::int64_t failed = summary->Int64(summary->RequireColumn("n_failed"));
    EXPECT_EQ(summary->Int64(summary->RequireColumn("n_runs")), 4);
    if (x == -2 && est == "ekf") {
      EXPECT_EQ(failed, 4);
      EXPECT_TRUE(std::isnan(summary->Double(summary->RequireColumn("mean_alpha_deg_mean"))));
    } else if (x != 2) {
      EXPECT_EQ(failed, 0);
      // mean_alpha_deg = 2 y + N(0, 0.01^2): the mean over 4 seeds is within 0.05 and inside its CI
      // at this noise level.
      EXPECT_NEAR(summary->Double(summary->RequireColumn("mean_alpha_deg_mean")), 2 * y, 0.05);
      EXPECT_LT(summary->Double(summary->RequireColumn("mean_alpha_deg_ci_low")),
                summary->Double(summary->RequireColumn("mean_alpha_deg_ci_high")));
    }
  }
  EXPECT_EQ(rows, static_cast<int>(plan.num_points() * 3));
  // oat.csv: per factor its levels in order, the nominal point included.
  auto oat = CsvReader::Open(dir / "oat.csv");
  std::vector<std::string> xs;
  while (oat->Next()) {
    if (oat->Cell(oat->RequireColumn("factor")) == "x" &&
        oat->Cell(oat->RequireColumn("estimator")) == "direct") {
      xs.push_back(oat->Cell(oat->RequireColumn("level")));
    }
  }
  EXPECT_EQ(xs, (std::vector<std::string>{"-2", "-1", "0", "1", "2"}));
  // tornado.csv: rmse_hspeed = |x| + noise, so x has the largest range (about 2) and y none.
  auto tornado = CsvReader::Open(dir / "tornado.csv");
  while (tornado->Next()) {
    if (tornado->Cell(tornado->RequireColumn("estimator")) != "direct" ||
        tornado->Cell(tornado->RequireColumn("metric")) != "rmse_hspeed") {
      continue;
    }
    const std::string f = tornado->Cell(tornado->RequireColumn("factor"));
    const double range = tornado->Double(tornado->RequireColumn("range"));
    if (f == "x") {
      EXPECT_EQ(tornado->Int64(tornado->RequireColumn("rank")), 1);
      EXPECT_NEAR(range, 2.0, 0.3);
    }
  }
}

TEST(Analysis, OatAcrossAFactorAnalysesEachBlockAgainstItsOwnNominal) {
  // y is crossed: the block over x is repeated at y = 0, 1, 2. mean_alpha_deg = 2 y + noise, so
  // each block's rows sit at their own y (never at the y = 0 of the first nominal point), and
  // rmse_hspeed = |x| + noise ranks x first in each block's tornado, y not among its factors.
  StudyPlan plan = fake::FakePlan();
  plan.design = MakeOatDesign({{-2, -1, 0, 1, 2}, {0, 1, 2}}, {0, 0}, {false, true});
  plan.point_scenario.assign(plan.design.size(), "fake_scenario");
  plan.point_truth.clear();
  for (const auto& x : plan.design.values)
    plan.point_truth.push_back(static_cast<std::size_t>(x[0] + 2));
  AddPlanIdentity(&plan);
  fake::FakeCounters counters;
  const fs::path dir = TempDir("oat_across");
  RunSweep(plan, fake::FakeFunctions(plan, &counters), fake::FakeProvenance(), EngineOptions{},
           dir);
  AnalyzeStudy(dir);
  auto oat = CsvReader::Open(dir / "oat.csv");
  std::map<std::string, std::vector<std::string>> levels;  // context -> x levels (direct)
  while (oat->Next()) {
    if (oat->Cell(oat->RequireColumn("estimator")) != "direct") continue;
    const std::string context = oat->Cell(oat->RequireColumn("context"));
    EXPECT_EQ(oat->Cell(oat->RequireColumn("factor")), "x");
    levels[context].push_back(oat->Cell(oat->RequireColumn("level")));
    const double y = context == "y=0" ? 0 : context == "y=1" ? 1 : 2;
    const double mean = oat->Double(oat->RequireColumn("mean_alpha_deg_mean"));
    // The fake fails odd seeds at x = 2, y = 0: that mean may have no ok seed.
    if (std::isnan(mean) && context == "y=0" && levels[context].back() == "2") continue;
    EXPECT_NEAR(mean, 2 * y, 0.05) << context;
  }
  const std::vector<std::string> x_levels = {"-2", "-1", "0", "1", "2"};
  EXPECT_EQ(levels, (std::map<std::string, std::vector<std::string>>{
                        {"y=0", x_levels}, {"y=1", x_levels}, {"y=2", x_levels}}));
  auto tornado = CsvReader::Open(dir / "tornado.csv");
  std::set<std::string> contexts;
  while (tornado->Next()) {
    if (tornado->Cell(tornado->RequireColumn("metric")) != "mean_alpha_deg" ||
        tornado->Cell(tornado->RequireColumn("estimator")) != "direct") {
      continue;
    }
    const std::string context = tornado->Cell(tornado->RequireColumn("context"));
    contexts.insert(context);
    EXPECT_EQ(tornado->Cell(tornado->RequireColumn("factor")), "x");
    const double y = context == "y=0" ? 0 : context == "y=1" ? 1 : 2;
    EXPECT_NEAR(tornado->Double(tornado->RequireColumn("nominal_mean")), 2 * y, 0.05);
  }
  EXPECT_EQ(contexts, (std::set<std::string>{"y=0", "y=1", "y=2"}));
}

TEST(Analysis, SobolOnIshigamiReportsDroppedRows) {
  StudyPlan plan;
  plan.study_name = "ishigami";
  Distribution d;
  d.min = -kPi;
  d.max = kPi;
  const int n = 2048;
  plan.design = MakeSaltelliDesign(n, {d, d, d}, SaltelliBase::kSobolSequence, 1);
  plan.factor_names = {"x1", "x2", "x3"};
  plan.factor_is_column = {true, true, true};
  plan.seeds = {1};
  plan.point_scenario.assign(plan.design.size(), "none");
  plan.point_truth.assign(plan.design.size(), 0);
  plan.estimators = {"direct", "ekf"};
  plan.metrics = {"rmse_vertical"};
  AddPlanIdentity(&plan);
  RunFunctions f;
  f.simulate = [](std::size_t, std::uint64_t) { return std::make_shared<const FlightLog>(); };
  f.evaluate = [&plan](const FlightLog&, std::size_t point, std::uint64_t) {
    const auto& x = plan.design.values[point];
    RunOutput out;
    EstimatorOutcome o;
    o.metrics[2] = std::sin(x[0]) + 7 * std::sin(x[1]) * std::sin(x[1]) +
                   0.1 * std::pow(x[2], 4) * std::sin(x[0]);
    out.estimators["direct"] = o;
    if (point % 97 == 5) o.status = "diverged";
    out.estimators["ekf"] = o;
    return out;
  };
  StudyProvenance prov = fake::FakeProvenance();
  prov.design_type = "sobol";
  prov.design_parameters["bootstrap"] = 100;
  const fs::path dir = TempDir("sobol");
  RunSweep(plan, f, prov, EngineOptions{}, dir);
  AnalyzeStudy(dir);
  std::set<int> bad_rows;
  for (std::size_t p = 0; p < plan.design.size(); ++p) {
    if (p % 97 == 5) bad_rows.insert(plan.design.tags[p].row);
  }
  // Analytic Ishigami indices for a = 7, b = 0.1 (see sensitivity_test.cc).
  const double s1[3] = {0.3139, 0.4424, 0.0}, st[3] = {0.5576, 0.4424, 0.2437};
  auto sobol = CsvReader::Open(dir / "sobol.csv");
  int rows = 0;
  while (sobol->Next()) {
    ++rows;
    const std::string est = sobol->Cell(sobol->RequireColumn("estimator"));
    const std::string factor = sobol->Cell(sobol->RequireColumn("factor"));
    const int i = factor[1] - '1';
    EXPECT_EQ(sobol->Int64(sobol->RequireColumn("n_base")), n);
    if (est == "direct") {
      EXPECT_EQ(sobol->Int64(sobol->RequireColumn("n_dropped")), 0);
      EXPECT_NEAR(sobol->Double(sobol->RequireColumn("S1")), s1[i], 0.03) << factor;
      EXPECT_NEAR(sobol->Double(sobol->RequireColumn("ST")), st[i], 0.03) << factor;
    } else {
      EXPECT_EQ(sobol->Int64(sobol->RequireColumn("n_dropped")),
                static_cast<std::int64_t>(bad_rows.size()));
      EXPECT_EQ(sobol->Int64(sobol->RequireColumn("n_used")),
                n - static_cast<std::int64_t>(bad_rows.size()));
    }
  }
  EXPECT_EQ(rows, 2 * 1 * 3);
}

}  // namespace
}  // namespace aerosens::sweeps
