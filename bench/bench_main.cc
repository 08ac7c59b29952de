// The main of aerosens_bench: tunes the heap as the aerosens program does
// (core/common/allocator_tuning.h), so the benchmarks time what a sweep or a command sees, then runs
// Google Benchmark. AEROSENS_BENCH_DEFAULT_MALLOC=1 in the environment keeps glibc's defaults, to
// measure what the tuning saves (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "core/common/allocator_tuning.h"
#include "core/estimation/covariance_kernels.h"

int main(int argc, char** argv) {
  const char* keep_default = std::getenv("AEROSENS_BENCH_DEFAULT_MALLOC");
  const bool tune = keep_default == nullptr || std::string(keep_default) != "1";
  if (tune) aerosens::TuneAllocatorForRepeatedRuns();
  benchmark::AddCustomContext("allocator_tuning", tune ? "on" : "off (glibc defaults)");
  benchmark::AddCustomContext("covariance_isa",
                              aerosens::covariance::IsaName(aerosens::covariance::ActiveIsa()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
