// Deterministic, portable random streams.
//
// Every random stream in aerosens is a Rng seeded from (seed, stream name or id), never from time
// or thread id, so that the same config and seed give bit-identical output on any machine and
// thread count. The generator is xoshiro256++ (Blackman & Vigna, 2019) seeded through SplitMix64.
//
// Gaussian samples use the ziggurat method of Marsaglia & Tsang ("The Ziggurat Method for
// Generating Random Variables", J. Stat. Software 5(8), 2000) with 256 layers, implemented here
// rather than through std::normal_distribution, whose algorithm differs between standard
// libraries. One 64-bit draw gives the layer (bits 0-7), the sign (bit 8) and a 53-bit uniform
// (bits 11-63); about 99 % of the samples are accepted from that draw alone, with one multiply and
// one compare. The rest (the wedges between the layers' rectangles and the curve, and the tail
// beyond r = 3.654) are exact rejection steps (GaussianTables), so the samples are exactly
// standard normal up to the 53-bit resolution of the uniform.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace aerosens {

// 64-bit FNV-1a hash of a stream name, to derive independent stream ids from readable names.
constexpr std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// Ziggurat of the half-normal density f(x) = exp(-x^2 / 2), x >= 0: kLayers layers of equal area
// v. Layer 0 is the rectangle [0, r] x [0, f(r)] plus the tail x > r; layer i >= 1 is the rectangle
// [0, x_i] x [f(x_i), f(x_{i+1})] with x_1 = r > x_2 > ... > x_kLayers = 0, each covering the
// curve above f(x_i). Computed once (MakeGaussianTables), with r found by bisection so that the
// layers close exactly at the top (f(x_kLayers) = 1).
struct GaussianTables {
  static constexpr int kLayers = 256;
  double r = 0.0;  // start of the tail, x_1
  double v = 0.0;  // area of each layer
  // width[i] * 2^-53: the layer's width (x_i; for layer 0 the pseudo-width v / f(r)), scaled so
  // that a 53-bit integer times it is uniform on [0, width).
  std::array<double, kLayers> scaled_width{};
  // inner[i] = x_{i+1}: below it a point of layer i lies under the curve of the layer above.
  std::array<double, kLayers> inner{};
  // f_at[i] = f(x_i), i = 1..kLayers (f_at[0] = f(r) too, unused).
  std::array<double, kLayers + 1> f_at{};
};

GaussianTables MakeGaussianTables();

// The tables, built on first use (thread-safe static initialisation, immutable afterwards).
inline const GaussianTables& GetGaussianTables() {
  static const GaussianTables tables = MakeGaussianTables();
  return tables;
}

class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t x = seed ^ (stream * 0x9E3779B97F4A7C15ull) ^ 0xD1B54A32D192ED03ull;
    for (auto& s : s_) s = SplitMix64(&x);
  }
  Rng(std::uint64_t seed, std::string_view stream_name) : Rng(seed, HashName(stream_name)) {}

  std::uint64_t NextU64() {
    const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  // Standard normal sample (ziggurat; see the file comment). Only the first draw's rectangle test
  // is inline; the rare rest (the same steps, the same draws) is GaussianOutsideRectangle, so that
  // the common path is small enough to inline into the turbulence filters and the sensors.
  double Gaussian() {
    const GaussianTables& z = GetGaussianTables();
    const std::uint64_t bits = NextU64();
    const int layer = static_cast<int>(bits & 0xFF);
    const double x = static_cast<double>(bits >> 11) * z.scaled_width[layer];
    if (x < z.inner[layer]) return (bits & 0x100) != 0 ? -x : x;
    return GaussianOutsideRectangle(z, bits, x);
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t SplitMix64(std::uint64_t* x) {
    std::uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  // Gaussian from a draw `bits` whose x = (bits >> 11) scaled_width[layer] lies outside its layer's
  // rectangle: the wedge or tail step, then new draws until one is accepted.
  double GaussianOutsideRectangle(const GaussianTables& z, std::uint64_t bits, double x);

  // The rare steps of Gaussian: for layer 0 a sample of the tail beyond r (Marsaglia's method,
  // always accepted), for the other layers the wedge test of x (accepted when a uniform height in
  // the layer falls under the curve). Returns false when the wedge rejects x.
  bool SampleOutsideRectangles(const GaussianTables& z, int layer, double x, double* sample);

  std::uint64_t s_[4];
};

}  // namespace aerosens
