// AirVelocityBody (core/math/rotations.h) against its inverse ComputeAirData: V_b of (V, alpha,
// beta) gives back V, alpha and beta, and its components are those of the wind-frame unit vector
// rotated into body axes.
#include "core/math/rotations.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace aerosens
