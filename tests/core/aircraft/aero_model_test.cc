// Aerodynamic model against values computed by hand (an independent Python evaluation of the docs/method.md
// §2 formulas, numbers pasted below) and against the published Skywalker X8 trim point
// (Gryte et al. 2018, krisgry/x8 simX8.m).
#include "core/aircraft/aero_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/aircraft/aircraft.h"
#include "core/dynamics/equations_of_motion.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

struct HandPoint {
  Vec3d v_air, omega;
  double da, de, dp, rho;
  double CL, CD, CC, Cl, Cm, Cn;
  Vec3d force, moment;
};

TEST(AeroModel, StudyAircraftMatchesHandComputedPoints) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const HandPoint points[] = {
      {{16.7, 0.9, 0.8},
       {0.1, -0.05, 0.2},
       0.02,
       0.1,
       0.4,
       1.2,
       0.304500812449,
       0.0298163270248,
       -0.00782986900787,
       0.000125770043378,
       0.00438470705949,
       0.000107465789468,
       {2.13942408751, -1.18851972791, -38.5468712117},
       {0.0333191633927, 0.232320458864, 0.0284699766513}},
      {{20.0, -1.5, 2.0},
       {-0.3, 0.2, -0.1},
       -0.05,
       -0.03,
       0.8,
       1.1,
       0.487092225319,
       0.0256847904121,
       0.0193904209095,
       0.0104819025349,
       0.0211102535424,
       -0.00210270339647,
       {12.091743091, 3.5607223718, -81.6239422659},
       {3.68872890379, 1.48579901691, -0.739970894485}},
  };
  for (const auto& pt : points) {
    Controls<double> u{pt.da, pt.de, pt.dp};
    const auto fm = ComputeForcesMoments(ac, ac.params, pt.v_air, pt.omega, u, pt.rho);
    EXPECT_NEAR(fm.coef.CL, pt.CL, 1e-10);
    EXPECT_NEAR(fm.coef.CD, pt.CD, 1e-10);
    EXPECT_NEAR(fm.coef.CC, pt.CC, 1e-10);
    EXPECT_NEAR(fm.coef.Cl, pt.Cl, 1e-10);
    EXPECT_NEAR(fm.coef.Cm, pt.Cm, 1e-10);
    EXPECT_NEAR(fm.coef.Cn, pt.Cn, 1e-10);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(fm.force_body(i), pt.force(i), 1e-8) << "force " << i;
      EXPECT_NEAR(fm.moment_body(i), pt.moment(i), 1e-8) << "moment " << i;
    }
  }
}

TEST(AeroModel, SkywalkerX8PublishedTrimPointIsAnEquilibrium) {
  const Aircraft ac = LoadAircraft(Config("aircraft/skywalker_x8.yaml"));
  // krisgry/x8 simX8.m trim: V = 18 m/s, elevator 0.0370, throttle 0.1219, theta = 0.0308, rho = 1.2250,
  // g = 9.81 in that code.
  const Vec3d v_air(17.9914, 0.0, 0.5551);
  const Vec3d omega = Vec3d::Zero();
  const double theta = 0.0308;
  Controls<double> u{0.0, 0.0370, 0.1219};
  const auto fm = ComputeForcesMoments(ac, ac.params, v_air, omega, u, 1.2250);
  const MassProperties mp(ac.mass_kg, ac.Inertia());
  const Vec3d v_dot =
      TranslationalAcceleration(mp, v_air, omega, fm.force_body, GravityBody(theta, 0.0, 9.81));
  const Vec3d omega_dot = AngularAcceleration(mp, omega, fm.moment_body);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(v_dot(i), 0.0, 1e-2) << "v_dot " << i;
    EXPECT_NEAR(omega_dot(i), 0.0, 1e-2) << "omega_dot " << i;
  }
  // Published lift about 32.90 N, drag = thrust about 3.458 N.
  const double qbar_s = 0.5 * 1.2250 * v_air.squaredNorm() * ac.wing_area_m2;
  EXPECT_NEAR(qbar_s * fm.coef.CL, 32.90, 0.02);
  EXPECT_NEAR(qbar_s * fm.coef.CD, 3.458, 0.005);
  EXPECT_NEAR(fm.thrust, 3.458, 0.005);
  EXPECT_NEAR(fm.air.alpha * 180.0 / kPi, 1.767, 0.002);
}

// AlphaFromLiftCoefficient inverts the lift equation of EvaluateCoefficients: at the alpha it
// returns for the model's C_L the model gives the same C_L, with the pitch-rate term (q != 0) and
// without it (q = 0, q_hat = 0). LiftCoefficientFromSpecificForce is the inverse of the lift force
// -qbar S C_L / m along body z at alpha = beta = 0.
TEST(AeroModel, AlphaFromLiftCoefficientInvertsTheLiftModel) {
  for (const char* file : {"aircraft/study_flying_wing.yaml", "aircraft/skywalker_x8.yaml"}) {
    const Aircraft ac = LoadAircraft(Config(file));
    for (const double q : {0.0, 0.35, -0.2}) {
      for (const double alpha : {-0.1, 0.02, 0.15}) {
        const double v = 19.0, de = 0.04;
        const AirData<double> air{v, alpha, 0.0};
        const Controls<double> u{0.0, de, 0.5};
        const double cl = EvaluateCoefficients(ac, ac.params, air, Vec3d(0.0, q, 0.0), u).CL;
        const double q_hat = q * ac.chord_m / (2.0 * v);
        EXPECT_NEAR(AlphaFromLiftCoefficient(ac.params, cl, q_hat, de), alpha, 1e-14)
            << file << " q " << q;
      }
    }
    const double rho = 1.2, v = 20.0;
    const Controls<double> u{0.0, 0.0, 0.0};
    const Vec3d v_air(v, 0.0, 0.0), omega(0.0, 0.0, 0.0);
    const auto fm = ComputeForcesMoments(ac, ac.params, v_air, omega, u, rho);
    const double qbar_s = 0.5 * rho * v * v * ac.wing_area_m2;
    EXPECT_NEAR(LiftCoefficientFromSpecificForce(ac, qbar_s, fm.force_body(2) / ac.mass_kg),
                fm.coef.CL, 1e-14);
  }
}

// dT/dV: a dual number through Thrust (the same bits, by construction of the formula's order) and a
// central difference (independent), for both propulsion models and throttles across the range.
TEST(AeroModel, ThrustAirspeedDerivativeMatchesADualNumberAndADifference) {
  using Jet1 = ceres::Jet<double, 1>;
  for (const char* file : {"aircraft/study_flying_wing.yaml", "aircraft/skywalker_x8.yaml"}) {
    const Aircraft ac = LoadAircraft(Config(file));
    const ModelParameters<Jet1> jet_params = ac.params.Cast<Jet1>();
    for (const double dp : {0.0, 0.3, 0.72, 1.0}) {
      for (const double v : {12.0, 18.5, 27.0}) {
        const double rho = 1.18;
        const double d = ThrustAirspeedDerivative(ac, v, dp, rho);
        const double jet = Thrust(ac, jet_params, Jet1(v, 0), Jet1(dp), Jet1(rho)).v(0);
        EXPECT_EQ(d, jet) << file << " dp " << dp << " V " << v;
        const double h = 1e-4;
        const double diff =
            (Thrust(ac, ac.params, v + h, dp, rho) - Thrust(ac, ac.params, v - h, dp, rho)) /
            (2 * h);
        EXPECT_NEAR(d, diff, 1e-8 * (1.0 + std::abs(diff))) << file << " dp " << dp << " V " << v;
      }
    }
  }
}

}  // namespace
}  // namespace aerosens
