// International Standard Atmosphere, troposphere (0-11 km): temperature, pressure and density at a
// geometric altitude above mean sea level (ICAO Doc 7488; sea level 288.15 K, 101325 Pa,
// lapse rate 0.0065 K/m, R = 287.05287 J/(kg K), g = 9.80665 m/s^2).
#pragma once

#include <cmath>

namespace aerosens {

inline constexpr double kIsaT0 = 288.15;     // K
inline constexpr double kIsaP0 = 101325.0;   // Pa
inline constexpr double kIsaLapse = 0.0065;  // K/m
inline constexpr double kIsaR = 287.05287;   // J/(kg K)
inline constexpr double kIsaRho0 = 1.225;    // kg/m^3 (= P0 / (R T0))

// Air density in kg/m^3 at altitude h (m, above mean sea level), valid for h < 11000 m.
template <typename T>
T IsaDensity(const T& altitude_m) {
  using std::pow;
  const T temp = T(kIsaT0) - T(kIsaLapse) * altitude_m;
  const double exponent = 9.80665 / (kIsaLapse * kIsaR) - 1.0;  // 4.2559
  return T(kIsaRho0) * pow(temp / T(kIsaT0), exponent);
}

inline double IsaTemperature(double altitude_m) { return kIsaT0 - kIsaLapse * altitude_m; }

// ISA density at altitudes near a reference altitude, from the density rho_ref_kg_m3 =
// IsaDensity(altitude_ref_m) there, without pow calls: rho = rho_ref (1 + e)^n with e = -lapse
// (altitude_m - altitude_ref_m) / T(altitude_ref_m) and n = g / (lapse R) - 1, the binomial series
// summed to e^4 when |e| <= 1e-5 (|dh| <= 0.44 m near sea level; the omitted terms are below 1e-26
// relative, so At equals IsaDensity(altitude_m) to rounding), IsaDensity(altitude_m) otherwise.
// For the stages of one integration step, whose altitudes differ by millimetres.
class IsaDensityExpansion {
 public:
  IsaDensityExpansion(double altitude_ref_m, double rho_ref_kg_m3)
      : altitude_ref_m_(altitude_ref_m),
        rho_ref_kg_m3_(rho_ref_kg_m3),
        de_dh_per_m_(-kIsaLapse / IsaTemperature(altitude_ref_m)) {}
  explicit IsaDensityExpansion(double altitude_ref_m)
      : IsaDensityExpansion(altitude_ref_m, IsaDensity(altitude_ref_m)) {}

  // Whether At(altitude_m) uses the series (no pow call).
  bool Covers(double altitude_m) const {
    return std::abs(de_dh_per_m_ * (altitude_m - altitude_ref_m_)) <= kMaxRelativeTemperatureChange;
  }

  double At(double altitude_m) const {
    const double e = de_dh_per_m_ * (altitude_m - altitude_ref_m_);
    if (!(std::abs(e) <= kMaxRelativeTemperatureChange)) return IsaDensity(altitude_m);
    constexpr double n = 9.80665 / (kIsaLapse * kIsaR) - 1.0;
    const double series =
        n * e *
        (1.0 + (n - 1.0) / 2.0 * e * (1.0 + (n - 2.0) / 3.0 * e * (1.0 + (n - 3.0) / 4.0 * e)));
    return rho_ref_kg_m3_ + rho_ref_kg_m3_ * series;
  }

 private:
  static constexpr double kMaxRelativeTemperatureChange = 1e-5;  // |e|
  double altitude_ref_m_;
  double rho_ref_kg_m3_;
  double de_dh_per_m_;  // 1/m
};

inline double IsaPressure(double altitude_m) {
  return kIsaP0 * std::pow(IsaTemperature(altitude_m) / kIsaT0, 9.80665 / (kIsaLapse * kIsaR));
}

}  // namespace aerosens
