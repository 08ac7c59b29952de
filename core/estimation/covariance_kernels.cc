#include "core/estimation/covariance_kernels.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace aerosens::covariance {
namespace {

// GCC vector extensions: a packet of 2 (SSE2) or 4 (AVX2) doubles. Arithmetic on them is the same
// IEEE operation on every lane, so a kernel's result does not depend on the packet width.
typedef double Packet2 __attribute__((vector_size(16)));
typedef double Packet4 __attribute__((vector_size(32)));

// The bodies are written once for a packet type V and inlined into the build's entry points below
// (an inline default-target function may be inlined into an avx2 one). Packets never cross a call,
// so no vector value is passed under either ABI. Loads and stores go through memcpy: the matrices
// are only 8-byte aligned. Every loop inside a column has a compile-time trip count and is unrolled
// (-O2 would keep the loop counter and branch, a third of a packet's instructions).
template <typename V>
constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(double));

// One packet of type P of a column: col[r ..] -= b_0[r ..] bc[0], then b_1[r ..] bc[1], ... for
// the M columns b_k = b + k * N.
template <typename P, int N, int M>
[[gnu::always_inline]] inline void SubtractPacket(double* col, const double* b, const double* bc,
                                                  int r) {
  P pv;
  std::memcpy(&pv, col + r, sizeof pv);
#pragma GCC unroll 16
  for (int k = 0; k < M; ++k) {
    P bv;
    std::memcpy(&bv, b + k * N + r, sizeof bv);
    pv -= bv * bc[k];
  }
  std::memcpy(col + r, &pv, sizeof pv);
}

// P -= b_0 b_0^T, then b_1 b_1^T, ... (M columns of b), column by column: whole packets of V, in
// the avx2 build a 2-lane packet for a tail of 2 or 3, then scalars.
template <typename V, int N, int M>
[[gnu::always_inline]] inline void SubtractOutersBody(double* p, const double* b) {
  for (int c = 0; c < N; ++c) {
    double bc[M];
#pragma GCC unroll 16
    for (int k = 0; k < M; ++k) bc[k] = b[k * N + c];
    double* col = p + c * N;
    int r = 0;
#pragma GCC unroll 16
    for (; r + kLanes<V> <= N; r += kLanes<V>) SubtractPacket<V, N, M>(col, b, bc, r);
    if constexpr (kLanes<V> == 4 && N % 4 >= 2) {
      SubtractPacket<Packet2, N, M>(col, b, bc, r);
      r += 2;
    }
#pragma GCC unroll 16
    for (; r < N; ++r) {
      double e = col[r];
#pragma GCC unroll 16
      for (int k = 0; k < M; ++k) e -= b[k * N + r] * bc[k];
      col[r] = e;
    }
  }
}

template <typename V, int N>
[[gnu::always_inline]] inline void SubtractOutersDispatch(double* p, const double* b, int m) {
  switch (m) {
    case 1:
      SubtractOutersBody<V, N, 1>(p, b);
      break;
    case 2:
      SubtractOutersBody<V, N, 2>(p, b);
      break;
    case 3:
      SubtractOutersBody<V, N, 3>(p, b);
      break;
    default:
      break;
  }
}

// out[r] = w_0 src[idx_0 * Stride + r] + w_1 src[idx_1 * Stride + r] + ... for r < Rows: whole
// packets of V, in the avx2 build a 2-lane packet for a tail of 2 or 3, then scalars.
template <typename V, int Stride, int Rows>
[[gnu::always_inline]] inline void CombineBody(double* out, const double* src, const int* idx,
                                               const double* w, int count) {
  static_assert(Rows <= Stride, "the rows must fit in a column");
  constexpr int kPackets = Rows / kLanes<V>;
  constexpr bool kHalf = kLanes<V> == 4 && Rows % 4 >= 2;
  constexpr int kTail = kPackets * kLanes<V> + (kHalf ? 2 : 0);
  V acc[kPackets > 0 ? kPackets : 1];
  Packet2 half{};
  double tail[Rows - kTail > 0 ? Rows - kTail : 1];
  {
    const double* col = src + idx[0] * Stride;
#pragma GCC unroll 16
    for (int j = 0; j < kPackets; ++j) {
      std::memcpy(&acc[j], col + j * kLanes<V>, sizeof(V));
      acc[j] *= w[0];
    }
    if constexpr (kHalf) {
      std::memcpy(&half, col + kPackets * kLanes<V>, sizeof half);
      half *= w[0];
    }
#pragma GCC unroll 16
    for (int r = kTail; r < Rows; ++r) tail[r - kTail] = col[r] * w[0];
  }
  for (int k = 1; k < count; ++k) {
    const double* col = src + idx[k] * Stride;
    const double wk = w[k];
#pragma GCC unroll 16
    for (int j = 0; j < kPackets; ++j) {
      V v;
      std::memcpy(&v, col + j * kLanes<V>, sizeof v);
      acc[j] += v * wk;
    }
    if constexpr (kHalf) {
      Packet2 v;
      std::memcpy(&v, col + kPackets * kLanes<V>, sizeof v);
      half += v * wk;
    }
#pragma GCC unroll 16
    for (int r = kTail; r < Rows; ++r) tail[r - kTail] += col[r] * wk;
  }
#pragma GCC unroll 16
  for (int j = 0; j < kPackets; ++j) std::memcpy(out + j * kLanes<V>, &acc[j], sizeof(V));
  if constexpr (kHalf) std::memcpy(out + kPackets * kLanes<V>, &half, sizeof half);
#pragma GCC unroll 16
  for (int r = kTail; r < Rows; ++r) out[r] = tail[r - kTail];
}

// The heads of kHeadStride-row columns: `rows` rounded up to whole packets of V while they fit in
// the column (all kHeadStride rows otherwise).
template <typename V>
[[gnu::always_inline]] inline void CombineHeadsDispatch(double* out, const double* src, int rows,
                                                        const int* idx, const double* w,
                                                        int count) {
  constexpr int kL = kLanes<V>;
  switch ((rows + kL - 1) / kL) {
    case 1:
      return CombineBody<V, kHeadStride, kL>(out, src, idx, w, count);
    case 2:
      return CombineBody<V, kHeadStride, 2 * kL>(out, src, idx, w, count);
    case 3:
      if constexpr (3 * kL <= kHeadStride)
        return CombineBody<V, kHeadStride, 3 * kL>(out, src, idx, w, count);
      break;
    case 4:
      if constexpr (4 * kL <= kHeadStride)
        return CombineBody<V, kHeadStride, 4 * kL>(out, src, idx, w, count);
      break;
    default:
      break;
  }
  CombineBody<V, kHeadStride, kHeadStride>(out, src, idx, w, count);
}

void CombineHeadsGeneric(double* out, const double* src, int rows, const int* idx, const double* w,
                         int count) {
  CombineHeadsDispatch<Packet2>(out, src, rows, idx, w, count);
}

__attribute__((target("avx2"))) void CombineHeadsAvx2(double* out, const double* src, int rows,
                                                      const int* idx, const double* w, int count) {
  CombineHeadsDispatch<Packet4>(out, src, rows, idx, w, count);
}

template <int N>
void SubtractOuterGeneric(double* p, const double* b) {
  SubtractOutersBody<Packet2, N, 1>(p, b);
}
template <int N>
void SubtractOutersGeneric(double* p, const double* b, int m) {
  SubtractOutersDispatch<Packet2, N>(p, b, m);
}
template <int N>
void CombineColumnsGeneric(double* out, const double* p, const int* idx, const double* w,
                           int count) {
  CombineBody<Packet2, N, N>(out, p, idx, w, count);
}

// target("avx2") enables AVX and AVX2 but not FMA, so no multiply and subtract is fused.
template <int N>
__attribute__((target("avx2"))) void SubtractOuterAvx2(double* p, const double* b) {
  SubtractOutersBody<Packet4, N, 1>(p, b);
}
template <int N>
__attribute__((target("avx2"))) void SubtractOutersAvx2(double* p, const double* b, int m) {
  SubtractOutersDispatch<Packet4, N>(p, b, m);
}
template <int N>
__attribute__((target("avx2"))) void CombineColumnsAvx2(double* out, const double* p,
                                                        const int* idx, const double* w,
                                                        int count) {
  CombineBody<Packet4, N, N>(out, p, idx, w, count);
}

constexpr int kUnset = -1;
std::atomic<int> active_isa{kUnset};

Isa IsaFromEnvironment() {
  const char* value = std::getenv("AEROSENS_ISA");
  if (value == nullptr || *value == '\0' || std::strcmp(value, "auto") == 0) {
    return IsaSupported(Isa::kAvx2) ? Isa::kAvx2 : Isa::kGeneric;
  }
  if (std::strcmp(value, "generic") == 0) return Isa::kGeneric;
  if (std::strcmp(value, "avx2") == 0) {
    if (!IsaSupported(Isa::kAvx2)) {
      throw std::runtime_error("AEROSENS_ISA=avx2, but this processor has no AVX2");
    }
    return Isa::kAvx2;
  }
  throw std::runtime_error(std::string("AEROSENS_ISA: unknown value '") + value +
                           "' (expected auto, generic or avx2)");
}

}  // namespace

const char* IsaName(Isa isa) { return isa == Isa::kAvx2 ? "avx2" : "generic"; }

bool IsaSupported(Isa isa) {
  if (isa == Isa::kGeneric) return true;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

Isa ActiveIsa() {
  int isa = active_isa.load(std::memory_order_acquire);
  if (isa == kUnset) {
    isa = static_cast<int>(IsaFromEnvironment());
    int expected = kUnset;
    if (!active_isa.compare_exchange_strong(expected, isa, std::memory_order_acq_rel)) {
      isa = expected;
    }
  }
  return static_cast<Isa>(isa);
}

void RequireSupported(Isa isa, const char* who) {
  if (!IsaSupported(isa)) {
    throw std::invalid_argument(std::string(who) + ": this processor cannot run the " +
                                IsaName(isa) + " build");
  }
}

void SetIsa(Isa isa) {
  RequireSupported(isa, "covariance::SetIsa");
  active_isa.store(static_cast<int>(isa), std::memory_order_release);
}

template <int N>
const Kernels<N>& KernelsOf(Isa isa) {
  static const Kernels<N> kGeneric{&SubtractOuterGeneric<N>, &SubtractOutersGeneric<N>,
                                   &CombineColumnsGeneric<N>, &CombineHeadsGeneric};
  static const Kernels<N> kAvx2{&SubtractOuterAvx2<N>, &SubtractOutersAvx2<N>,
                                &CombineColumnsAvx2<N>, &CombineHeadsAvx2};
  return isa == Isa::kAvx2 ? kAvx2 : kGeneric;
}

template const Kernels<12>& KernelsOf<12>(Isa);
template const Kernels<13>& KernelsOf<13>(Isa);
template const Kernels<14>& KernelsOf<14>(Isa);
template const Kernels<15>& KernelsOf<15>(Isa);
template const Kernels<16>& KernelsOf<16>(Isa);
template const Kernels<17>& KernelsOf<17>(Isa);

}  // namespace aerosens::covariance
