// Benchmarks of the wind estimators (core/estimation/): the EKF step and its parts, the offsets
// filter's step, the AMAE step, the direct calculation, and a whole 90 s run. "items" are filter
// steps, so Google Benchmark's items_per_second is filter steps per second. Inputs:
// bench/bench_data.h.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>

#include "bench/bench_data.h"
#include "core/estimation/amae.h"
#include "core/estimation/covariance_kernels.h"
#include "core/estimation/direct.h"
#include "core/estimation/ekf.h"
#include "core/estimation/run_estimators.h"

namespace aerosens::bench {
namespace {

// The part benchmarks (prediction alone, update alone) leave the filter's normal cycle, so the
// filter is restored from the warm copy this often (the copy, about 2 kB, costs under 1 % of the
// steps).
constexpr std::size_t kRestoreInterval = 100;

// Walks the prepared steps from the warm state; Restart() goes back to it.
template <int K = 0>
class StepCursor {
 public:
  // `isa`: the covariance kernels' build (default: the process's, covariance::ActiveIsa()).
  explicit StepCursor(const PreparedFlight& p, covariance::Isa isa = covariance::ActiveIsa())
      : p_(p), isa_(isa), ekf_(Warm(p)) {
    ekf_.UseIsa(isa_);
  }
  EkfT<K>* ekf() { return &ekf_; }
  const EkfStepInput& input() const { return p_.steps[k_]; }
  // Next step; at the end of the log (or after `restore_every` steps when given) restart.
  void Advance(std::size_t restore_every = 0) {
    ++k_;
    ++since_restore_;
    if (k_ == p_.steps.size() || (restore_every > 0 && since_restore_ == restore_every)) Restart();
  }
  void Restart() {
    ekf_ = Warm(p_);
    ekf_.UseIsa(isa_);
    k_ = kWarmupSteps + 1;
    since_restore_ = 0;
  }

 private:
  static const EkfT<K>& Warm(const PreparedFlight& p) {
    if constexpr (K == 0) {
      return *p.warm_ekf;
    } else {
      static_assert(K == 2, "the prepared offsets filter has two offset states");
      return *p.warm_offsets_ekf;
    }
  }
  const PreparedFlight& p_;
  covariance::Isa isa_;
  EkfT<K> ekf_;
  std::size_t k_ = kWarmupSteps + 1;
  std::size_t since_restore_ = 0;
};

void BM_EkfPredict(benchmark::State& state) {
  StepCursor<> c(Prepared());
  for (auto _ : state) {
    c.ekf()->Predict(c.input().dt_s, c.input().u_prev);
    c.Advance(kRestoreInterval);
  }
  benchmark::DoNotOptimize(c.ekf()->x().data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfPredict);

// BeginUpdate, rates, attitude, airspeed, accelerometer (10 rows), [GNSS (3 rows),] EndStep.
void TimeUpdates(benchmark::State& state, bool gnss) {
  StepCursor<> c(Prepared());
  for (auto _ : state) {
    if (!EkfUpdate(c.input(), gnss, c.ekf())) {
      state.SkipWithError("the filter diverged");
      break;
    }
    c.Advance(kRestoreInterval);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_EkfUpdateNoGnss(benchmark::State& state) { TimeUpdates(state, false); }
BENCHMARK(BM_EkfUpdateNoGnss);

void BM_EkfUpdateGnss(benchmark::State& state) { TimeUpdates(state, true); }
BENCHMARK(BM_EkfUpdateGnss);

// Predict + update in the log's own sequence: GNSS rows on every tenth step (10 Hz of 100 Hz).
void TimeFullSteps(benchmark::State& state, covariance::Isa isa) {
  StepCursor<> c(Prepared(), isa);
  state.SetLabel(covariance::IsaName(isa));
  for (auto _ : state) {
    if (!EkfFullStep(c.input(), c.ekf())) {
      state.SkipWithError("the filter diverged");
      break;
    }
    c.Advance();
  }
  state.SetItemsProcessed(state.iterations());
}

// With the process's build of the covariance kernels (avx2 where the processor has it).
void BM_EkfFullStep(benchmark::State& state) { TimeFullSteps(state, covariance::ActiveIsa()); }
BENCHMARK(BM_EkfFullStep);

// With the generic build, in the same run: what the avx2 build buys.
void BM_EkfFullStepGeneric(benchmark::State& state) {
  TimeFullSteps(state, covariance::Isa::kGeneric);
}
BENCHMARK(BM_EkfFullStepGeneric);

// The same with the offsets filter's two offset states (CL0, CD0): 14 states instead of 12, and its
// state integrated as RunEkfOffsets integrates it by default (the Taylor series over each 10 ms INS
// step, offsets.state_integration: taylor).
void BM_EkfOffsetsFullStep(benchmark::State& state) {
  StepCursor<2> c(Prepared());
  for (auto _ : state) {
    if (!EkfFullStep(c.input(), c.ekf())) {
      state.SkipWithError("the filter diverged");
      break;
    }
    c.Advance();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfOffsetsFullStep);

// One AMAE step of the three wind components.
void BM_AmaeStep(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  const TruthStream& tr = p.log.truth;
  AmaeWind amae(p.options.amae, 0.01);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3d w = amae.Step(Vec3d(tr.wn[i], tr.we[i], tr.wd[i]));
    benchmark::DoNotOptimize(w.data());
    if (++i == tr.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AmaeStep);

// The direct calculation over the whole log (RunDirect has no per-step entry point), per INS step.
void BM_DirectStep(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  std::size_t steps = 0;
  for (auto _ : state) {
    const EstimateSeries s = RunDirect(p.log, p.estimator_aircraft, p.options.direct);
    benchmark::DoNotOptimize(s.wn.data());
    steps += s.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
}
BENCHMARK(BM_DirectStep)->Unit(benchmark::kMicrosecond);

// RunEkf + RunAmae on the prepared 90 s log: 9,000 filter steps with the log look-ups and the
// output series. minor_faults_per_run counts the pages the run touches for the first time (fresh
// output buffers).
void BM_EkfAmaeRun90s(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  EstimateSeries ekf;
  EkfDiagnostics diag;
  std::int64_t steps = 0;
  const std::int64_t faults_before = MinorPageFaults();
  for (auto _ : state) {
    RunEkf(p.log, p.estimator_aircraft, p.options.ekf, &ekf, &diag);
    const EstimateSeries amae = RunAmae(ekf, p.options.amae);
    benchmark::DoNotOptimize(amae.wn.data());
    if (ekf.status != "ok") {
      state.SkipWithError("the filter diverged");
      break;
    }
    steps += diag.steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["steps_per_run"] = static_cast<double>(diag.steps);
  state.counters["minor_faults_per_run"] = static_cast<double>(MinorPageFaults() - faults_before) /
                                           static_cast<double>(state.iterations());
}
BENCHMARK(BM_EkfAmaeRun90s)->Unit(benchmark::kMillisecond);

// RunEkf alone (the same run without AMAE).
void BM_EkfRun90s(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  EstimateSeries ekf;
  EkfDiagnostics diag;
  std::int64_t steps = 0;
  const std::int64_t faults_before = MinorPageFaults();
  for (auto _ : state) {
    RunEkf(p.log, p.estimator_aircraft, p.options.ekf, &ekf, &diag);
    benchmark::DoNotOptimize(ekf.wn.data());
    steps += diag.steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["minor_faults_per_run"] = static_cast<double>(MinorPageFaults() - faults_before) /
                                           static_cast<double>(state.iterations());
}
BENCHMARK(BM_EkfRun90s)->Unit(benchmark::kMillisecond);

// Everything a sweep run evaluates on a flight: EKF, AMAE and the direct calculation.
void BM_RunEstimators90s(benchmark::State& state) {
  const PreparedFlight& p = Prepared();
  for (auto _ : state) {
    const Estimates e = RunEstimators(p.log, p.estimator_aircraft, p.options);
    benchmark::DoNotOptimize(e.ekf_amae.wn.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RunEstimators90s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerosens::bench
