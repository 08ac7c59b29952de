// AirVelocityBody (core/math/rotations.h) against its inverse ComputeAirData: V_b of (V, alpha,
// beta) gives back V, alpha and beta, and its components are those of the wind-frame unit vector
// rotated into body axes. WrapPi against the IEEE remainder it is defined by.
#include "core/math/rotations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace aerosens {
namespace {

TEST(AirVelocityBody, ComputeAirDataRecoversAirspeedAlphaBeta) {
  for (const double v : {3.0, 18.0, 31.5}) {
    for (const double alpha : {-0.3, -0.05, 0.0, 0.12, 0.4}) {
      for (const double beta : {-0.25, 0.0, 0.07, 0.3}) {
        const Vec3d vb = AirVelocityBody(v, alpha, beta);
        const AirData<double> a = ComputeAirData(vb);
        EXPECT_NEAR(a.airspeed, v, 1e-13 * v);
        EXPECT_NEAR(a.alpha, alpha, 1e-14);
        EXPECT_NEAR(a.beta, beta, 1e-14);
      }
    }
  }
}

TEST(AirVelocityBody, IsTheWindAxisRotatedIntoBodyAxes) {
  const double v = 22.0, alpha = 0.1, beta = -0.04;
  const Vec3d expected = RotationBodyFromWind(alpha, beta) * Vec3d(v, 0.0, 0.0);
  const Vec3d vb = AirVelocityBody(v, alpha, beta);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(vb(i), expected(i), 1e-13 * v);
  // beta = 0: the velocity lies in the body x-z plane.
  const Vec3d planar = AirVelocityBody(v, alpha, 0.0);
  EXPECT_EQ(planar(1), 0.0);
  EXPECT_EQ(planar(0), v * std::cos(alpha));
  EXPECT_EQ(planar(2), v * std::sin(alpha));
}

// The result in (-pi, pi] from std::remainder and the correction at -pi, for angles on both sides
// of the short cut for angles already in range (bit for bit, the boundaries and their neighbours
// included).
TEST(WrapPi, IsTheRemainderOfTwoPiInMinusPiToPi) {
  const auto reference = [](double a) {
    a = std::remainder(a, 2.0 * kPi);
    return a <= -kPi ? a + 2.0 * kPi : a;
  };
  std::vector<double> angles = {0.0, -0.0, 1e-300, 0.3, -2.9, 3.0, 7.5, -7.5, 100.0, -1e6};
  for (const double edge : {kPi, -kPi, 2.0 * kPi, -2.0 * kPi, 3.0 * kPi}) {
    angles.push_back(edge);
    angles.push_back(std::nextafter(edge, 0.0));
    angles.push_back(std::nextafter(edge, edge * 2.0));
  }
  for (const double a : angles) {
    const double w = WrapPi(a), r = reference(a);
    EXPECT_EQ(std::memcmp(&w, &r, sizeof w), 0) << a << ": " << w << " against " << r;
    EXPECT_GT(w, -kPi) << a;
    EXPECT_LE(w, kPi) << a;
  }
  EXPECT_TRUE(std::isnan(WrapPi(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace aerosens
