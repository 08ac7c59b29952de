// Yardsticks of the machine for docs/performance.md: its scalar double-precision FLOP rate (the
// floor of an EKF step is its FLOP count divided by this rate), its clock, and the cost of a page
// fault.
//
// BM_ScalarDoubleFlopRate: kChains independent chains x_i <- x_i * a + b (one multiply and one add
// each, 2 FLOPs). The generic x86-64 target has no FMA, so the multiply and the add are separate
// scalar SSE2 instructions (mulsd, addsd); the empty asm statement keeps each chain in its own
// register, which stops the compiler from packing two chains into one SSE2 vector. With enough
// chains to cover the latency the loop is bound by the number of floating-point multiply and add
// pipes: the peak scalar rate. The items are FLOPs, so items_per_second is FLOP/s. BM_CoreClock
// gives the clock the rates are divided by (FLOPs per cycle), BM_PageFault the cost of touching
// fresh memory, BM_PointerChase the load latency of each level of the memory hierarchy.
#include <benchmark/benchmark.h>
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace aerosens::bench {
namespace {

constexpr int kChains = 12;  // 12 chains + the two constants fit the 16 SSE registers
constexpr int kInnerIterations = 1000;

// Keeps v in an SSE register and opaque to the optimiser, without emitting an instruction.
#define AEROSENS_OPAQUE(v) __asm__ volatile("" : "+x"(v))

void BM_ScalarDoubleFlopRate(benchmark::State& state) {
  // Each chain converges to b / (1 - a) = 1: no overflow, no denormals.
  const double a = 0.999999;
  const double b = 0.000001;
  double x0 = 1.00, x1 = 1.01, x2 = 1.02, x3 = 1.03, x4 = 1.04, x5 = 1.05;
  double x6 = 1.06, x7 = 1.07, x8 = 1.08, x9 = 1.09, x10 = 1.10, x11 = 1.11;
  for (auto _ : state) {
    for (int r = 0; r < kInnerIterations; ++r) {
      x0 = x0 * a + b;
      x1 = x1 * a + b;
      x2 = x2 * a + b;
      x3 = x3 * a + b;
      x4 = x4 * a + b;
      x5 = x5 * a + b;
      x6 = x6 * a + b;
      x7 = x7 * a + b;
      x8 = x8 * a + b;
      x9 = x9 * a + b;
      x10 = x10 * a + b;
      x11 = x11 * a + b;
      AEROSENS_OPAQUE(x0);
      AEROSENS_OPAQUE(x1);
      AEROSENS_OPAQUE(x2);
      AEROSENS_OPAQUE(x3);
      AEROSENS_OPAQUE(x4);
      AEROSENS_OPAQUE(x5);
      AEROSENS_OPAQUE(x6);
      AEROSENS_OPAQUE(x7);
      AEROSENS_OPAQUE(x8);
      AEROSENS_OPAQUE(x9);
      AEROSENS_OPAQUE(x10);
      AEROSENS_OPAQUE(x11);
    }
  }
  const double sum = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11;
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations() * std::int64_t{kInnerIterations} * kChains * 2);
}
BENCHMARK(BM_ScalarDoubleFlopRate);

// The same chains with one dependency: the latency-bound rate (a multiply and an add in series).
void BM_ScalarDoubleFlopRateDependent(benchmark::State& state) {
  double x = 1.0;
  const double a = 0.999999;
  const double b = 0.000001;
  for (auto _ : state) {
    for (int r = 0; r < kInnerIterations; ++r) {
      x = x * a + b;
      AEROSENS_OPAQUE(x);
    }
  }
  benchmark::DoNotOptimize(x);
  state.SetItemsProcessed(state.iterations() * std::int64_t{kInnerIterations} * 2);
}
BENCHMARK(BM_ScalarDoubleFlopRateDependent);

// A chain of dependent integer additions runs at one addition per cycle, so its rate is the core's
// clock: items_per_second = cycles per second while the benchmark runs.
void BM_CoreClock(benchmark::State& state) {
  std::uint64_t x = 0;
  for (auto _ : state) {
    for (int r = 0; r < kInnerIterations; ++r) {
      x += 1;
      __asm__ volatile("" : "+r"(x));
      x += 1;
      __asm__ volatile("" : "+r"(x));
      x += 1;
      __asm__ volatile("" : "+r"(x));
      x += 1;
      __asm__ volatile("" : "+r"(x));
    }
  }
  benchmark::DoNotOptimize(x);
  state.SetItemsProcessed(state.iterations() * std::int64_t{kInnerIterations} * 4);
}
BENCHMARK(BM_CoreClock);

// The cost of a first-touch page fault: a fresh anonymous mapping of kMappingBytes, one byte
// written per 4 kB page, unmapped again. With state.range(0) == 1 the mapping is 2 MB aligned and
// advised as transparent huge pages (MADV_HUGEPAGE), so one fault provides 512 pages. Items are 4
// kB pages.
constexpr std::size_t kMappingBytes = std::size_t{32} << 20;
constexpr std::size_t kPageBytes = 4096;
constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

void BM_PageFault(benchmark::State& state) {
  const bool huge = state.range(0) != 0;
  for (auto _ : state) {
    const std::size_t bytes = kMappingBytes + kHugePageBytes;
    void* raw = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      break;
    }
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    auto* p = reinterpret_cast<char*>((base + kHugePageBytes - 1) & ~(kHugePageBytes - 1));
    if (huge) madvise(p, kMappingBytes, MADV_HUGEPAGE);
    for (std::size_t i = 0; i < kMappingBytes; i += kPageBytes) p[i] = 1;
    benchmark::ClobberMemory();
    munmap(raw, bytes);
  }
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(kMappingBytes / kPageBytes));
}
BENCHMARK(BM_PageFault)->ArgName("huge_pages")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Load latency over a working set of state.range(0) kB: one random cycle through all its 8-byte
// slots (Sattolo's shuffle, fixed seed), followed load after load, so that every load waits for
// the previous one and no prefetcher can guess the next. Sizes in L1, L2, the last-level cache and
// DRAM; the counter per_load is the latency (seconds per load). docs/performance.md uses it to
// compare the two vCPUs (taskset -c 0 / -c 1).
constexpr std::int64_t kChaseLoads = 1 << 22;

void BM_PointerChase(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 / sizeof(std::size_t);
  std::vector<std::size_t> next(n);
  for (std::size_t i = 0; i < n; ++i) next[i] = i;
  std::mt19937_64 rng(12345);
  for (std::size_t i = n - 1; i > 0; --i) {
    std::uniform_int_distribution<std::size_t> pick(0, i - 1);
    std::swap(next[i], next[pick(rng)]);
  }
  std::size_t p = 0;
  for (auto _ : state) {
    for (std::int64_t k = 0; k < kChaseLoads; ++k) p = next[p];
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(state.iterations() * kChaseLoads);
  state.counters["per_load"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kChaseLoads),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PointerChase)
    ->ArgName("kB")
    ->Arg(16)
    ->Arg(256)
    ->Arg(2048)
    ->Arg(8192)
    ->Arg(16384)
    ->Arg(65536)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerosens::bench
