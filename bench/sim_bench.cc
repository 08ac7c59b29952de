// Benchmark of the truth simulation (core/sim/simulator.h): the steady scenario of METHOD.md §5,
// 90 s at 1 kHz with RK4, Dryden turbulence, autopilot and the sensor suite writing the log.
// "items" are integration steps; minor_faults_per_run counts the pages the run touches for the
// first time.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "bench/bench_data.h"
#include "core/sim/simulator.h"

namespace aerosens::bench {
namespace {

void BM_Simulate90s(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  std::int64_t steps = 0;
  const std::int64_t faults_before = MinorPageFaults();
  for (auto _ : state) {
    SimulationSummary summary;
    const FlightLog log = Simulate(p.scenario, 1, &summary);
    benchmark::DoNotOptimize(log.ins.t.data());
    steps += summary.num_steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["minor_faults_per_run"] = static_cast<double>(MinorPageFaults() - faults_before) /
                                           static_cast<double>(state.iterations());
}
BENCHMARK(BM_Simulate90s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerosens::bench
