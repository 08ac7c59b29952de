#include "core/math/random.h"

#include <cmath>

namespace aerosens {
namespace {

double HalfNormalDensity(double x) { return std::exp(-0.5 * x * x); }

// Area under f beyond r: sqrt(pi / 2) erfc(r / sqrt(2)).
double TailArea(double r) { return 1.2533141373155002512 * std::erfc(r * 0.70710678118654752440); }

// Builds the layers x_1 = r, x_{i+1} = f^-1(f(x_i) + v / x_i) for the tail start r. Returns the
// height reached above the last layer minus 1: > 0 (or +inf when the layers close early) when r is
// too small, < 0 when r is too large.
double CloseLayers(double r, GaussianTables* z) {
  constexpr int n = GaussianTables::kLayers;
  const double v = r * HalfNormalDensity(r) + TailArea(r);
  z->r = r;
  z->v = v;
  double x = r;
  for (int i = 1; i < n; ++i) {
    z->f_at[static_cast<std::size_t>(i)] = HalfNormalDensity(x);
    const double f_next = z->f_at[static_cast<std::size_t>(i)] + v / x;
    if (i == n - 1) return f_next - 1.0;
    if (!(f_next < 1.0)) return INFINITY;
    z->inner[static_cast<std::size_t>(i)] = std::sqrt(-2.0 * std::log(f_next));
    z->scaled_width[static_cast<std::size_t>(i)] = x * 0x1.0p-53;
    x = z->inner[static_cast<std::size_t>(i)];
  }
  return 0.0;
}

}  // namespace

GaussianTables MakeGaussianTables() {
  constexpr int n = GaussianTables::kLayers;
  GaussianTables z;
  double lo = 3.0, hi = 4.5;  // CloseLayers(lo) > 0 > CloseLayers(hi) for 256 layers
  for (int iter = 0; iter < 200 && hi - lo > 0.0; ++iter) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (CloseLayers(mid, &z) > 0.0 ? lo : hi) = mid;
  }
  CloseLayers(hi, &z);
  // The top layer n - 1 spans [f(x_{n-1}), 1] with x_n = 0; layer 0 is the base and the tail.
  z.inner[n - 1] = 0.0;
  z.scaled_width[n - 1] = z.inner[n - 2] * 0x1.0p-53;
  z.f_at[n] = 1.0;
  z.f_at[0] = HalfNormalDensity(z.r);
  z.inner[0] = z.r;
  z.scaled_width[0] = z.v / HalfNormalDensity(z.r) * 0x1.0p-53;
  return z;
}

double Rng::GaussianOutsideRectangle(const GaussianTables& z, std::uint64_t bits, double x) {
  for (;;) {
    const int layer = static_cast<int>(bits & 0xFF);
    const bool negative = (bits & 0x100) != 0;
    double sample = 0.0;
    if (SampleOutsideRectangles(z, layer, x, &sample)) return negative ? -sample : sample;
    bits = NextU64();
    const int next_layer = static_cast<int>(bits & 0xFF);
    x = static_cast<double>(bits >> 11) * z.scaled_width[next_layer];
    if (x < z.inner[next_layer]) return (bits & 0x100) != 0 ? -x : x;
  }
}

bool Rng::SampleOutsideRectangles(const GaussianTables& z, int layer, double x, double* sample) {
  if (layer == 0) {
    // Tail x > r: x = r + e1 / r with e1, e2 exponential, accepted when 2 e2 > (e1 / r)^2.
    for (;;) {
      const double e1 = -std::log(1.0 - Uniform()) / z.r;
      const double e2 = -std::log(1.0 - Uniform());
      if (e2 + e2 > e1 * e1) {
        *sample = z.r + e1;
        return true;
      }
    }
  }
  const auto i = static_cast<std::size_t>(layer);
  const double y = z.f_at[i] + Uniform() * (z.f_at[i + 1] - z.f_at[i]);
  if (y < HalfNormalDensity(x)) {
    *sample = x;
    return true;
  }
  return false;
}

}  // namespace aerosens
