// Sweep throughput (sweeps/engine.h): a one-at-a-time study of the CL0 error of the estimator's
// model in the steady scenario (5 design points x 8 seeds = 40 runs of 90 s) run through the real
// run functions (sweeps/study_model.h) into a scratch directory, at 1, 2, ... threads (up to the
// hardware threads), with and without common random numbers (CRN: one simulated flight per seed
// shared by the design points; without: one flight per run). "items" are runs, so items_per_second
// is runs per second of wall-clock time (UseRealTime), since the work is spread over threads; the
// CPU column is the CPU time of the whole process (every thread), so CPU time / runs is the cost of
// one run.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "bench/bench_data.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "sweeps/engine.h"
#include "sweeps/study_model.h"
#include "sweeps/study_spec.h"

namespace aerosens::bench {
namespace {

std::string StudyYaml() {
  return "format_version: 1\n"
         "name: bench_cl0_oat\n"
         "seed: 1\n"
         "scenario: " +
         SteadyScenarioPath() +
         "\n"
         "replications: 8\n"
         "design:\n"
         "  type: oat\n"
         "factors:\n"
         "  - name: CL0\n"
         "    levels: {from: -0.06, to: 0.06, step: 0.03}\n";
}

// A fresh empty directory under the system's temporary directory, removed by the destructor.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "aerosens_bench_XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr)
      throw JobError("bench: cannot create a scratch directory in " + tmpl);
    path_ = buf.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Runs `sweep(dir)` once per iteration into a fresh directory of a scratch directory (removed
// outside the timed region); items are the runs executed; a failed run marks the benchmark.
template <typename Sweep>
void TimeSweeps(benchmark::State& state, const Sweep& sweep) {
  ScratchDir scratch;
  std::uint64_t runs = 0, failed = 0;
  int n = 0;
  for (auto _ : state) {
    const std::filesystem::path dir = scratch.path() / ("sweep_" + std::to_string(n++));
    const sweeps::SweepSummary s = sweep(dir);
    runs += s.runs_executed;
    failed += s.runs_failed;
    state.PauseTiming();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    state.ResumeTiming();
  }
  if (failed > 0) state.SkipWithError("some sweep runs failed");
  state.SetItemsProcessed(static_cast<std::int64_t>(runs));
}

void BM_SweepThroughput(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const bool crn = state.range(1) != 0;
  sweeps::StudyModel model(
      sweeps::ParseStudySpec(ConfigNode::LoadString(StudyYaml(), "bench_cl0_oat.yaml")));
  const sweeps::StudyPlan plan = model.BuildPlan();
  const sweeps::RunFunctions functions = model.Functions();
  const sweeps::StudyProvenance provenance = model.Provenance();
  sweeps::EngineOptions options;
  options.threads = threads;
  options.common_random_numbers = crn;
  TimeSweeps(state, [&](const std::filesystem::path& dir) {
    return sweeps::RunSweep(plan, functions, provenance, options, dir);
  });
  state.counters["runs_per_sweep"] = static_cast<double>(plan.num_runs());
}

void SweepArguments(benchmark::internal::Benchmark* b) {
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<int> threads = {1};
  for (int t = 2; t <= hw; t *= 2) threads.push_back(t);
  if (threads.back() != hw) threads.push_back(hw);
  for (int crn : {1, 0}) {
    for (int t : threads) b->Args({t, crn});
  }
}
BENCHMARK(BM_SweepThroughput)
    ->ArgNames({"threads", "crn"})
    ->Apply(SweepArguments)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);

// The main job: `make demo`'s sweep, configs/sweeps/study.yaml (29 design points x 16 seeds = 464
// runs of 90 s) with its analysis, exactly as `aerosens sweep` runs it (RunStudy), at 1 thread and
// at every hardware thread, common random numbers on. One iteration each: the time is the study's
// wall-clock time (issue 4's target: under 10 s on 2 cores).
void BM_StudySweep(benchmark::State& state) {
  sweeps::EngineOptions options;
  options.threads = static_cast<int>(state.range(0));
  TimeSweeps(state, [&](const std::filesystem::path& dir) {
    return sweeps::RunStudy(std::string(AEROSENS_SOURCE_DIR) + "/configs/sweeps/study.yaml", dir,
                            options);
  });
}
BENCHMARK(BM_StudySweep)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(std::max(1, static_cast<int>(std::thread::hardware_concurrency())))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(1);

}  // namespace
}  // namespace aerosens::bench
