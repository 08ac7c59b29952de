// The covariance kernels of the EKF step (core/estimation/ekf.cc) on column-major N x N matrices,
// N = State::kSize + K (12 to 17), in two builds chosen once per process:
//
//   generic  SSE2 packets of 2 doubles (every x86-64 processor);
//   avx2     AVX2 packets of 4 doubles, where the processor has AVX2 (runtime check).
//
// Both builds do exactly the same IEEE operations element by element, in the same order (a
// multiply and a subtract per term, never fused: the avx2 build does not enable FMA, and no kernel
// reduces across packets), so they give bit-identical results: the ISA changes the speed of a
// filter, never its numbers. tests/core/estimation/covariance_kernels_test.cc checks this bit for
// bit and checks each kernel against a plain loop.
//
// The build is chosen at the first use: avx2 where the processor has it, unless the environment
// variable AEROSENS_ISA is "generic" (or "avx2" to insist; an unknown value or avx2 on a processor
// without it is an error). SetIsa changes it for the filters constructed afterwards (benchmarks
// compare the two builds in one run with it).
#pragma once

#include <string>

namespace aerosens::covariance {

enum class Isa { kGeneric, kAvx2 };

// "generic" or "avx2".
const char* IsaName(Isa isa);
// Whether this processor can run the build.
bool IsaSupported(Isa isa);
// The build new filters use (see above). Throws std::runtime_error for a bad AEROSENS_ISA.
Isa ActiveIsa();
// Makes `isa` the build of filters constructed from now on; std::invalid_argument when the
// processor cannot run it. Not for use while other threads construct filters.
void SetIsa(Isa isa);
// std::invalid_argument "<who>: this processor cannot run the <isa> build" unless IsaSupported.
void RequireSupported(Isa isa, const char* who);

// The kernels of one build for N x N matrices. Column-major storage: element (r, c) at [c * N + r].
template <int N>
struct Kernels {
  // P -= b b^T: element (r, c) becomes P(r, c) - b(r) * b(c).
  void (*subtract_outer)(double* p, const double* b);
  // P -= b_0 b_0^T, then b_1 b_1^T, ... for the first m (0..3) columns b_k = b[k * N ...] of an
  // N x 3 matrix: element (r, c) becomes ((P(r, c) - b_0(r) b_0(c)) - b_1(r) b_1(c)) - ...
  void (*subtract_outers)(double* p, const double* b, int m);
  // out = w_0 P[:, idx_0], then out += w_k P[:, idx_k] for k = 1 .. count - 1 (count >= 1).
  void (*combine_columns)(double* out, const double* p, const int* idx, const double* w, int count);
  // The same for the heads of the columns of a matrix with kHeadStride rows (Predict's T[D, :]^T,
  // D the 9 dynamic states): out[r] = w_0 src[idx_0 * 9 + r] + ... for r < R, where R is `rows`
  // (1..9) rounded up to the build's packet width (at most 9). The rows beyond `rows` differ
  // between builds only in how many are written; the caller must not rely on them.
  void (*combine_heads)(double* out, const double* src, int rows, const int* idx, const double* w,
                        int count);
};

inline constexpr int kHeadStride = 9;

// The kernels of `isa` (which must be supported) for N = 12 .. 17.
template <int N>
const Kernels<N>& KernelsOf(Isa isa);

}  // namespace aerosens::covariance
