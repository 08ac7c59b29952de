// Zero heap allocations per estimator step after construction (issue 6: no heap
// allocation inside per-step loops). This binary links the counting global operator new and delete
// of tests/core/sim/allocation_counter.cc (so it is a test binary of its own), flies the steady
// scenario for 20 s, and counts the allocations of whole EKF steps (Predict, BeginUpdate, every
// fusion, EndStep) with and without the GNSS rows, and of AMAE steps, after construction and a
// warm-up; the same for the filter with offset states; and RunEkf's allocations do not grow with
// the log's length.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/estimation/amae.h"
#include "core/estimation/ekf.h"
#include "core/estimation/estimator_options.h"
#include "core/estimation/run_estimators.h"
#include "core/flight_log/flight_log.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "tests/core/sim/allocation_counter.h"

namespace aerosens {
namespace {

using testing_support::AllocationCount;

constexpr double kTimeTolerance_s = 1e-9;
constexpr std::size_t kWarmupSteps = 100;

// The filter inputs of one INS step, aligned as RunEkf aligns them.
struct StepInput {
  double dt_s = 0.0;
  Controls<double> u_prev, u;
  Vec3d rates = Vec3d::Zero(), euler = Vec3d::Zero(), accel = Vec3d::Zero();
  bool has_airspeed = false;
  double airspeed = 0.0;
  bool has_gnss = false;
  Vec3d gnss = Vec3d::Zero();  // the latest GNSS sample at or before the step
};

class AllocationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Scenario scenario =
        LoadScenario(std::string(AEROSENS_SOURCE_DIR) + "/configs/scenarios/steady.yaml");
    scenario.sim.duration_s = 20.0;
    log_ = new FlightLog(Simulate(scenario, 7));
    aircraft_ = new Aircraft(scenario.truth_aircraft);
    options_ = new EstimatorOptions(scenario.estimator_config.empty()
                                        ? EstimatorOptions{}
                                        : LoadEstimatorOptions(scenario.estimator_config));
    steps_ = new std::vector<StepInput>(MakeSteps(*log_));
  }
  static void TearDownTestSuite() {
    delete steps_;
    delete options_;
    delete aircraft_;
    delete log_;
  }

  static std::vector<StepInput> MakeSteps(const FlightLog& log) {
    std::vector<StepInput> steps;
    std::size_t ia = 0, ig = 0, ic = 0;
    Vec3d gnss = Vec3d::Zero();
    for (std::size_t i = 0; i < log.ins.size(); ++i) {
      const double t = log.ins.t[i];
      StepInput s;
      s.dt_s = i == 0 ? 0.0 : t - log.ins.t[i - 1];
      while (ic < log.controls.size() && log.controls.t[ic] <= t + kTimeTolerance_s) ++ic;
      const std::size_t c = ic == 0 ? 0 : ic - 1;
      s.u = Controls<double>{log.controls.delta_a[c], log.controls.delta_e[c],
                             log.controls.delta_p[c]};
      s.u_prev = steps.empty() ? s.u : steps.back().u;
      s.rates = Vec3d(log.ins.p[i], log.ins.q[i], log.ins.r[i]);
      s.euler = Vec3d(log.ins.psi[i], log.ins.theta[i], log.ins.phi[i]);
      s.accel = Vec3d(log.ins.ax[i], log.ins.ay[i], log.ins.az[i]);
      for (; ia < log.airspeed.size() && log.airspeed.t[ia] <= t + kTimeTolerance_s; ++ia) {
        s.has_airspeed = true;
        s.airspeed = log.airspeed.v[ia];
      }
      for (; ig < log.gnss.size() && log.gnss.t[ig] <= t + kTimeTolerance_s; ++ig) {
        s.has_gnss = true;
        gnss = Vec3d(log.gnss.vn[ig], log.gnss.ve[ig], log.gnss.vd[ig]);
      }
      s.gnss = gnss;
      steps.push_back(s);
    }
    return steps;
  }

  // A constructed, initialised filter after kWarmupSteps full steps.
  static Ekf WarmFilter() {
    const FlightLog& log = *log_;
    Ekf ekf(EkfModelConstants(*aircraft_, EstimatorAirDensity(log, options_->ekf)), options_->ekf);
    StateVector x0;
    const TruthStream& tr = log.truth;
    x0 << tr.u[0], tr.v[0], tr.w[0], tr.p[0], tr.q[0], tr.r[0], tr.psi[0], tr.theta[0], tr.phi[0],
        tr.wn[0], tr.we[0], tr.wd[0];
    ekf.Initialize(x0);
    for (std::size_t k = 1; k <= kWarmupSteps; ++k) Step((*steps_)[k], (*steps_)[k].has_gnss, &ekf);
    return ekf;
  }

  static bool Update(const StepInput& s, bool gnss, Ekf* ekf) {
    ekf->BeginUpdate(s.u);
    ekf->FuseRates(s.rates);
    ekf->FuseAttitude(s.euler);
    if (s.has_airspeed) ekf->FuseAirspeed(s.airspeed);
    if (gnss) ekf->FuseGnss(s.gnss);
    ekf->FuseAccelerometer(s.accel);
    return ekf->EndStep();
  }

  static bool Step(const StepInput& s, bool gnss, Ekf* ekf) {
    ekf->Predict(s.dt_s, s.u_prev);
    return Update(s, gnss, ekf);
  }

  static FlightLog* log_;
  static Aircraft* aircraft_;
  static EstimatorOptions* options_;
  static std::vector<StepInput>* steps_;
};

FlightLog* AllocationTest::log_ = nullptr;
Aircraft* AllocationTest::aircraft_ = nullptr;
EstimatorOptions* AllocationTest::options_ = nullptr;
std::vector<StepInput>* AllocationTest::steps_ = nullptr;

// The counter itself works: without this, a zero below could mean that nothing is counted.
TEST_F(AllocationTest, CounterSeesAllocations) {
  const std::int64_t before = AllocationCount();
  auto* values = new std::vector<double>(1000, 1.0);
  volatile double sink = (*values)[999];
  delete values;
  EXPECT_EQ(sink, 1.0);
  // At least the buffer (the compiler may elide the allocation of the vector object itself).
  EXPECT_GE(AllocationCount() - before, 1);
}

// Full steps in the log's sequence: GNSS rows on the steps with a GNSS sample (one in ten).
TEST_F(AllocationTest, FullEkfStepsAllocateNothing) {
  Ekf ekf = WarmFilter();
  const std::vector<StepInput>& steps = *steps_;
  ASSERT_GT(steps.size(), kWarmupSteps + 1000);
  std::size_t ok_steps = 0, gnss_steps = 0;
  const std::int64_t before = AllocationCount();
  for (std::size_t k = kWarmupSteps + 1; k < steps.size(); ++k) {
    ok_steps += Step(steps[k], steps[k].has_gnss, &ekf) ? 1 : 0;
    gnss_steps += steps[k].has_gnss ? 1 : 0;
  }
  const std::int64_t allocations = AllocationCount() - before;
  EXPECT_EQ(allocations, 0) << "over " << steps.size() - kWarmupSteps - 1 << " full steps";
  // The steps must have done their work: a diverged filter makes every call a no-op.
  EXPECT_EQ(ok_steps, steps.size() - kWarmupSteps - 1) << ekf.reason();
  EXPECT_GT(gnss_steps, 100u);
  EXPECT_TRUE(std::isfinite(ekf.step_nis(EkfSensor::kAccel)));
}

// Every step with the 13 rows, then every step with the 10 rows (no GNSS).
TEST_F(AllocationTest, StepsWithAndWithoutGnssAllocateNothing) {
  const std::vector<StepInput>& steps = *steps_;
  for (const bool gnss : {true, false}) {
    Ekf ekf = WarmFilter();
    std::size_t ok_steps = 0;
    constexpr std::size_t kSteps = 500;
    const std::int64_t before = AllocationCount();
    for (std::size_t k = kWarmupSteps + 1; k <= kWarmupSteps + kSteps; ++k) {
      ok_steps += Step(steps[k], gnss, &ekf) ? 1 : 0;
    }
    const std::int64_t allocations = AllocationCount() - before;
    EXPECT_EQ(allocations, 0) << (gnss ? "with" : "without") << " GNSS";
    EXPECT_EQ(ok_steps, kSteps) << ekf.reason();
    EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kGnss), gnss ? 3 : 0);
    EXPECT_EQ(ekf.step_nis_rows(EkfSensor::kAccel), 3);
  }
}

TEST_F(AllocationTest, AmaeStepAllocatesNothing) {
  AmaeWind amae(options_->amae, 0.01);
  const TruthStream& tr = log_->truth;
  amae.Step(Vec3d(tr.wn[0], tr.we[0], tr.wd[0]));  // warm-up
  std::int64_t before = AllocationCount();
  const Vec3d w1 = amae.Step(Vec3d(tr.wn[1], tr.we[1], tr.wd[1]));
  EXPECT_EQ(AllocationCount() - before, 0) << "one AMAE step";
  EXPECT_TRUE(w1.allFinite());
  // Past the filling of both windows (10 s at 100 Hz) too.
  before = AllocationCount();
  Vec3d w = Vec3d::Zero();
  for (std::size_t i = 2; i < tr.size(); ++i) w = amae.Step(Vec3d(tr.wn[i], tr.we[i], tr.wd[i]));
  EXPECT_EQ(AllocationCount() - before, 0) << "over " << tr.size() - 2 << " AMAE steps";
  EXPECT_TRUE(w.allFinite());
}

// Sub-stepped predictions (a 50 ms gap) and every fusion, on a filter that is not fed from a log.
TEST(EkfAllocations, FilterStepsDoNotAllocate) {
  const Aircraft ac =
      LoadAircraft(std::string(AEROSENS_SOURCE_DIR) + "/configs/aircraft/study_flying_wing.yaml");
  Ekf ekf(EkfModelConstants(ac, 1.219), EkfOptions{});
  StateVector x0;
  x0 << 16.7, 0.0, 0.8, 0.0, 0.0, 0.0, 0.3, 0.03, 0.0, 5.0, 5.0, -1.0;
  ekf.Initialize(x0);
  const Controls<double> u{0.0, 0.02, 0.4};
  const std::int64_t before = AllocationCount();
  for (int k = 0; k < 5000; ++k) {
    ekf.Predict(k % 7 == 0 ? 0.05 : 0.01, u);
    ekf.BeginUpdate(u);
    ekf.FuseRates(Vec3d(0.001, -0.002, 0.0005));
    ekf.FuseAttitude(Vec3d(0.3, 0.03, 0.001));
    ekf.FuseAirspeed(16.72);
    if (k % 10 == 0) ekf.FuseGnss(Vec3d(21.0, 9.8, -1.0));
    ekf.FuseAccelerometer(Vec3d(0.1, 0.0, -9.7));
    ASSERT_TRUE(ekf.EndStep()) << ekf.reason();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
}

// The same with the offsets filter: two (CL0, CD0) and all five offset states.
template <int K>
void ExpectOffsetsFilterStepsDoNotAllocate(const OffsetOptions& offsets) {
  const Aircraft ac =
      LoadAircraft(std::string(AEROSENS_SOURCE_DIR) + "/configs/aircraft/study_flying_wing.yaml");
  EkfT<K> ekf(EkfModelConstants(ac, 1.219), EkfOptions{}, offsets);
  StateVectorOf<K> x0 = StateVectorOf<K>::Zero();
  x0.template head<State::kSize>() << 16.7, 0.0, 0.8, 0.0, 0.0, 0.0, 0.3, 0.03, 0.0, 5.0, 5.0, -1.0;
  ekf.Initialize(x0);
  const Controls<double> u{0.0, 0.02, 0.4};
  const std::int64_t before = AllocationCount();
  for (int k = 0; k < 5000; ++k) {
    ekf.Predict(k % 7 == 0 ? 0.05 : 0.01, u);
    ekf.BeginUpdate(u);
    ekf.FuseRates(Vec3d(0.001, -0.002, 0.0005));
    ekf.FuseAttitude(Vec3d(0.3, 0.03, 0.001));
    ekf.FuseAirspeed(16.72);
    if (k % 10 == 0) ekf.FuseGnss(Vec3d(21.0, 9.8, -1.0));
    ekf.FuseAccelerometer(Vec3d(0.1, 0.0, -9.7));
    ASSERT_TRUE(ekf.EndStep()) << ekf.reason();
  }
  EXPECT_EQ(AllocationCount() - before, 0) << K << " offsets";
}

TEST(EkfAllocations, OffsetsFilterStepsDoNotAllocate) {
  ExpectOffsetsFilterStepsDoNotAllocate<2>(OffsetOptions{});
  OffsetOptions all;
  for (auto& c : all.coefficients) c = {true, 1e-4, 0.05};
  ExpectOffsetsFilterStepsDoNotAllocate<5>(all);
}

// The steady scenario flown for 10 s and for 30 s, for the tests of whole runs.
struct ShortAndLongLogs {
  Scenario scenario =
      LoadScenario(std::string(AEROSENS_SOURCE_DIR) + "/configs/scenarios/steady.yaml");
  FlightLog short_log, long_log;
  ShortAndLongLogs() {
    scenario.sim.duration_s = 10.0;
    short_log = Simulate(scenario, 1);
    scenario.sim.duration_s = 30.0;
    long_log = Simulate(scenario, 2);
  }
};

// RunEkf reserves its buffers once: the same number of allocations for a 10 s and a 30 s log.
TEST(EkfAllocations, RunEkfAllocationsDoNotGrowWithLogLength) {
  const ShortAndLongLogs logs;
  std::int64_t counts[2];
  int i = 0;
  for (const FlightLog* log : {&logs.short_log, &logs.long_log}) {
    EstimateSeries series;
    EkfDiagnostics diag;
    const std::int64_t before = AllocationCount();
    RunEkf(*log, logs.scenario.truth_aircraft, EkfOptions{}, &series, &diag);
    counts[i++] = AllocationCount() - before;
    ASSERT_EQ(series.status, "ok");
  }
  EXPECT_EQ(counts[0], counts[1]);
}

// A sweep thread reuses one Estimates (RunEstimatorsInto): after the first run, a run on a log of
// any length allocates only a handful of small objects (the two filters' and smoothers' working
// memory, the density notes, option copies; 22 here, 10 of them without the offsets filter), not
// its ~80 output vectors again.
TEST(EkfAllocations, RunEstimatorsIntoReusesItsBuffers) {
  const ShortAndLongLogs logs;
  const Aircraft& aircraft = logs.scenario.truth_aircraft;
  const EstimatorOptions options;
  Estimates e;
  std::int64_t before = AllocationCount();
  RunEstimatorsInto(logs.long_log, aircraft, options, &e);
  const std::int64_t first = AllocationCount() - before;
  ASSERT_EQ(e.ekf.status, "ok");
  ASSERT_EQ(e.direct.status, "ok");
  std::int64_t again[2];
  int i = 0;
  for (const FlightLog* log : {&logs.short_log, &logs.long_log}) {
    before = AllocationCount();
    RunEstimatorsInto(*log, aircraft, options, &e);
    again[i++] = AllocationCount() - before;
    ASSERT_EQ(e.ekf.size(), log->ins.size());
  }
  EXPECT_GE(first, 40) << "the first run allocates the output vectors";
  EXPECT_EQ(again[0], again[1]) << "independent of the log's length";
  EXPECT_LE(again[1], 26) << "first run: " << first;
}

}  // namespace
}  // namespace aerosens
