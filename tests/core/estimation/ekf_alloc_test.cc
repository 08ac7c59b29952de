// Zero heap allocations per EKF step: this binary replaces the global operator new with a counting
// one. A filter step (predict, all fusions, health check) must not allocate, and RunEkf must
// allocate the same number of times whatever the log length (all buffers are reserved once).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "core/aircraft/aircraft.h"
#include "core/estimation/ekf.h"
#include "core/estimation/run_estimators.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

TEST(EkfAllocations, FilterStepsDoNotAllocate) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  Ekf ekf(EkfModelConstants(ac, 1.219), EkfOptions{});
  StateVector x0;
  x0 << 16.7, 0.0, 0.8, 0.0, 0.0, 0.0, 0.3, 0.03, 0.0, 5.0, 5.0, -1.0;
  ekf.Initialize(x0);
  const Controls<double> u{0.0, 0.02, 0.4};
  const long long before = g_allocations.load();
  for (int k = 0; k < 5000; ++k) {
    ekf.Predict(k % 7 == 0 ? 0.05 : 0.01, u);  // include sub-stepped predictions
    ekf.BeginUpdate(u);
    ekf.FuseRates(Vec3d(0.001, -0.002, 0.0005));
    ekf.FuseAttitude(Vec3d(0.3, 0.03, 0.001));
    ekf.FuseAirspeed(16.72);
    if (k % 10 == 0) ekf.FuseGnss(Vec3d(21.0, 9.8, -1.0));
    ekf.FuseAccelerometer(Vec3d(0.1, 0.0, -9.7));
    ASSERT_TRUE(ekf.EndStep()) << ekf.reason();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(EkfAllocations, RunEkfAllocationsDoNotGrowWithLogLength) {
  Scenario s = LoadScenario(Config("scenarios/steady.yaml"));
  s.sim.duration_s = 10.0;
  const FlightLog short_log = Simulate(s, 1);
  s.sim.duration_s = 30.0;
  const FlightLog long_log = Simulate(s, 1);
  long long counts[2];
  int i = 0;
  for (const FlightLog* log : {&short_log, &long_log}) {
    EstimateSeries series;
    EkfDiagnostics diag;
    const long long before = g_allocations.load();
    RunEkf(*log, s.truth_aircraft, EkfOptions{}, &series, &diag);
    counts[i++] = g_allocations.load() - before;
    ASSERT_EQ(series.status, "ok");
  }
  EXPECT_EQ(counts[0], counts[1]);
}

}  // namespace
}  // namespace aerosens
