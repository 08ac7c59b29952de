// Truth dynamics, RK4, trim and maneuvers against independent references: conservation laws and the
// analytic torque-free motion of a rigid body, the published Skywalker X8 trim (Gryte et al. 2018,
// krisgry/x8 simX8.m), force balances evaluated directly with the aerodynamic model, and maneuver
// shapes from their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <utility>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/atmosphere/isa.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/math/rotations.h"
#include "core/sim/autopilot.h"
#include "core/sim/maneuvers.h"
#include "core/sim/trim.h"
#include "core/sim/truth_dynamics.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

TruthDynamics FreeBody(double jx, double jy, double jz, double jxz) {
  Aircraft ac;
  ac.mass_kg = 2.5;
  ac.jx_kgm2 = jx;
  ac.jy_kgm2 = jy;
  ac.jz_kgm2 = jz;
  ac.jxz_kgm2 = jxz;
  TruthForceOptions off;
  off.aerodynamics = false;
  off.gravity = false;
  return TruthDynamics(ac, off);
}

TruthVector Integrate(const TruthDynamics& dyn, TruthVector x, double dt, double t_end) {
  const int n = static_cast<int>(std::lround(t_end / dt));
  const Controls<double> u;
  for (int i = 0; i < n; ++i) Rk4Step(dyn, u, Vec3d::Zero(), Vec3d::Zero(), dt, &x);
  return x;
}

// IsaDensity rounds T / T0 (half an ulp) before raising it to n = 4.26, so it carries about n / 2
// ulp of rounding itself; 1.5e-15 relative (about 7 ulp) bounds that plus the expansion's own.
constexpr double kDensityRounding = 1.5e-15;

TEST(IsaDensityExpansion, EqualsIsaDensityToRoundingNearItsReference) {
  for (double h_ref : {0.0, 50.0, 270.0, 3000.0}) {
    const IsaDensityExpansion isa(h_ref);
    for (double dh = -0.4; dh <= 0.4; dh += 0.01) {
      ASSERT_TRUE(isa.Covers(h_ref + dh)) << h_ref << " " << dh;
      const double exact = IsaDensity(h_ref + dh);
      EXPECT_NEAR(isa.At(h_ref + dh), exact, kDensityRounding * exact) << h_ref << " " << dh;
    }
    // Beyond about 0.44 m the series is not used: At is the pow evaluation itself.
    EXPECT_FALSE(isa.Covers(h_ref + 0.5));
    EXPECT_EQ(isa.At(h_ref - 2.0), IsaDensity(h_ref - 2.0));
  }
}

TEST(TruthDensity, FollowsAClimbWithinRoundingOfIsa) {
  TruthDensity density{TruthForceOptions{}};
  TruthVector x = MakeTruthState(Vec3d(0.0, 0.0, -50.0), Vec3d(16.0, 0.0, 0.0), Quatd::Identity(),
                                 Vec3d::Zero());
  for (int k = 0; k <= 20000; ++k) {  // 50 m to 150 m in 5 mm steps
    x(kTruthPd) = -50.0 - 0.005 * k;
    const double exact = IsaDensity(-x(kTruthPd));
    ASSERT_NEAR(density.At(x), exact, kDensityRounding * exact) << k;
  }
  TruthForceOptions fixed;
  fixed.density_override_kg_m3 = 1.1;
  TruthDensity overridden(fixed);
  EXPECT_EQ(overridden.At(x), 1.1);
}

TEST(FreeRigidBody, ConservesAngularMomentumAndEnergy) {
  // Asymmetric inertia with a product of inertia, general initial rate and attitude.
  const TruthDynamics dyn = FreeBody(0.335, 0.140, 0.400, -0.031);
  const Mat3d j = dyn.aircraft().Inertia();
  const TruthVector x0 = MakeTruthState(Vec3d(1.0, -2.0, -50.0), Vec3d(3.0, -1.0, 2.0),
                                        QuaternionFromEuler(0.3, -0.2, 0.5), Vec3d(0.7, -1.1, 0.9));
  const auto momentum_ned = [&](const TruthVector& x) -> Vec3d {
    return TruthRotationNedBody(x) * (j * TruthRates(x));
  };
  const auto energy = [&](const TruthVector& x) {
    return 0.5 * TruthRates(x).dot(j * TruthRates(x));
  };
  const Vec3d l0 = momentum_ned(x0);
  const double e0 = energy(x0);
  const Vec3d v_ned0 = TruthRotationNedBody(x0) * TruthGroundVelocityBody(x0);

  TruthVector x = x0;
  const Controls<double> u;
  const double dt = 1e-3;
  double max_l_err = 0.0, max_e_err = 0.0;
  for (int i = 0; i < 10000; ++i) {
    Rk4Step(dyn, u, Vec3d::Zero(), Vec3d::Zero(), dt, &x);
    max_l_err = std::max(max_l_err, (momentum_ned(x) - l0).norm() / l0.norm());
    max_e_err = std::max(max_e_err, std::abs(energy(x) - e0) / e0);
  }
  EXPECT_LT(max_l_err, 1e-9);
  EXPECT_LT(max_e_err, 1e-9);
  // The body tumbles (the rates change a lot) while the NED velocity stays constant and the
  // position moves on a straight line.
  EXPECT_GT((TruthRates(x) - TruthRates(x0)).norm(), 0.1);
  const Vec3d v_ned = TruthRotationNedBody(x) * TruthGroundVelocityBody(x);
  EXPECT_LT((v_ned - v_ned0).norm(), 1e-9);
  EXPECT_LT((TruthPosition(x) - (TruthPosition(x0) + 10.0 * v_ned0)).norm(), 1e-8);
  EXPECT_NEAR(TruthAttitude(x).norm(), 1.0, 1e-14);
}

TEST(FreeRigidBody, AxisymmetricBodyMatchesAnalyticSolution) {
  // Torque-free axisymmetric body (Jx = Jy = I, Jz = I3): r is constant and p + i q rotates at
  // lambda = (I3 - I) r / I (Euler's equations).
  const double i1 = 0.3, i3 = 0.5;
  const TruthDynamics dyn = FreeBody(i1, i1, i3, 0.0);
  const Vec3d w0(0.8, -0.4, 1.3);
  const TruthVector x0 = MakeTruthState(Vec3d::Zero(), Vec3d::Zero(), Quatd::Identity(), w0);
  const double t = 7.0;
  const TruthVector x = Integrate(dyn, x0, 1e-3, t);
  const double lambda = (i3 - i1) * w0(2) / i1;
  const std::complex<double> z =
      std::complex<double>(w0(0), w0(1)) * std::exp(std::complex<double>(0.0, lambda * t));
  EXPECT_NEAR(x(kTruthP), z.real(), 1e-11);
  EXPECT_NEAR(x(kTruthQ), z.imag(), 1e-11);
  EXPECT_NEAR(x(kTruthR), w0(2), 1e-13);
}

TEST(FreeRigidBody, Rk4ConvergesAtFourthOrder) {
  const TruthDynamics dyn = FreeBody(0.335, 0.140, 0.400, -0.031);
  const TruthVector x0 = MakeTruthState(Vec3d(0.0, 0.0, -10.0), Vec3d(5.0, 1.0, -2.0),
                                        QuaternionFromEuler(-1.0, 0.4, 2.0), Vec3d(2.0, -3.0, 1.5));
  const double t = 2.0;
  const TruthVector ref = Integrate(dyn, x0, 0.04 / 64.0, t);
  const double e1 = (Integrate(dyn, x0, 0.04, t) - ref).norm();
  const double e2 = (Integrate(dyn, x0, 0.02, t) - ref).norm();
  const double e3 = (Integrate(dyn, x0, 0.01, t) - ref).norm();
  EXPECT_GT(e1 / e2, 15.0);
  EXPECT_LT(e1 / e2, 17.0);
  EXPECT_GT(e2 / e3, 15.0);
  EXPECT_LT(e2 / e3, 17.0);
}

// The multirate scheme's step (core/sim/integrator.h): RK4 with the wind at mid-step taken from the
// wind itself. In a smoothly time-varying wind, with aerodynamics on, it converges at fourth order;
// with the mean of the two ends at mid-step (rk4_fixed's linear wind) the wind's curvature makes the
// error second order; and given that mean, it is Rk4Step bit for bit.
TEST(TruthDynamics, Rk4WithMidWindConvergesAtFourthOrderInATimeVaryingWind) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const TruthDynamics dyn(ac);
  const auto wind = [](double t) {
    return Vec3d(3.0 * std::sin(2.0 * t), 2.0 * std::cos(3.0 * t), 0.5 * std::sin(t));
  };
  const TruthVector x0 = MakeTruthState(Vec3d(0.0, 0.0, -50.0), Vec3d(16.5, 0.3, 1.0),
                                        QuaternionFromEuler(0.2, 0.05, 0.1), Vec3d(0.1, 0.05, 0.0));
  const Controls<double> u{0.0, 0.1, 0.3};
  const auto integrate = [&](double h, bool mid_sample) {
    TruthVector x = x0;
    TruthDensity density(dyn.options());
    const int n = static_cast<int>(std::lround(1.0 / h));
    for (int i = 0; i < n; ++i) {
      const double t = i * h;
      const TruthVector k1 = dyn.DerivativeAtDensity(x, u, wind(t), density.At(x));
      const Vec3d mid = mid_sample ? wind(t + 0.5 * h) : Vec3d(0.5 * (wind(t) + wind(t + h)));
      Rk4StepWithMidWind(dyn, u, mid, wind(t + h), h, k1, &density, &x);
    }
    return x;
  };
  const TruthVector ref = integrate(0.02 / 64.0, true);
  const double e1 = (integrate(0.02, true) - ref).norm();
  const double e2 = (integrate(0.01, true) - ref).norm();
  const double e3 = (integrate(0.005, true) - ref).norm();
  EXPECT_GT(e1 / e2, 14.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 18.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 14.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 18.0) << e2 << " " << e3;
  const double m1 = (integrate(0.02, false) - ref).norm();
  const double m2 = (integrate(0.01, false) - ref).norm();
  EXPECT_GT(m1 / m2, 3.5) << m1 << " " << m2;
  EXPECT_LT(m1 / m2, 4.5) << m1 << " " << m2;

  TruthVector a = x0, b = x0;
  TruthDensity da(dyn.options()), db(dyn.options());
  const TruthVector k1 = dyn.DerivativeAtDensity(x0, u, wind(0.0), da.At(x0));
  db.At(x0);
  Rk4Step(dyn, u, wind(0.0), wind(0.002), 0.002, k1, &da, &a);
  Rk4StepWithMidWind(dyn, u, Vec3d(0.5 * (wind(0.0) + wind(0.002))), wind(0.002), 0.002, k1, &db,
                     &b);
  for (int i = 0; i < kTruthSize; ++i) EXPECT_EQ(a(i), b(i)) << i;
}

// The derivative composed of the shared model functions and Eigen expressions, as
// TruthDynamics::DerivativeAtDensity computed it before it was written out with scalars (the air
// data sharing its square roots), with the truth's alpha: asin(sin alpha) for u > 0 and |sin alpha|
// <= 0.7071, atan2 otherwise (compared with atan2 itself in AirDataAnglesEqualAtan2AndAsin).
TruthVector ReferenceDerivative(const TruthDynamics& dyn, const TruthVector& x,
                                const Controls<double>& u, const Vec3d& wind_ned, double rho,
                                TruthOutputs* out) {
  const Aircraft& ac = dyn.aircraft();
  const Mat3d r_ned_body = TruthRotationNedBody(x);
  const Vec3d v_ground_body = TruthGroundVelocityBody(x);
  const Vec3d omega = TruthRates(x);
  const Vec3d v_air_body = v_ground_body - r_ned_body.transpose() * wind_ned;
  Vec3d force_body = Vec3d::Zero(), moment_body = Vec3d::Zero();
  if (dyn.options().aerodynamics) {
    const double vu = v_air_body(0), vv = v_air_body(1), vw = v_air_body(2);
    const double uw = std::sqrt(vu * vu + vw * vw);
    AirData<double> air;
    air.airspeed = std::sqrt(vu * vu + vv * vv + vw * vw);
    const double inv_airspeed = 1.0 / air.airspeed;
    const double sb = vv * inv_airspeed;
    air.beta = std::asin(sb);
    const double sa_of_uw = uw > 0.0 ? vw * (1.0 / uw) : 0.0;
    air.alpha = uw > 0.0 && vu > 0.0 && std::abs(sa_of_uw) <= 0.7071 ? std::asin(sa_of_uw)
                                                                     : std::atan2(vw, vu);
    const double ca = uw > 0.0 ? vu * (1.0 / uw) : std::cos(air.alpha);
    const double sa = uw > 0.0 ? sa_of_uw : std::sin(air.alpha);
    out->forces = ComputeForcesMomentsFromAirData(
        ac, ac.params, air, RotationBodyFromWindCosSin(ca, sa, uw * inv_airspeed, sb), omega, u,
        rho);
    force_body = out->forces.force_body;
    moment_body = out->forces.moment_body;
  }
  const TruthForceOptions& o = dyn.options();
  const Vec3d gravity_body =
      o.gravity ? Vec3d(o.gravity_m_s2 * r_ned_body.row(2).transpose()) : Vec3d::Zero();
  const MassProperties& mp = dyn.mass_properties();
  TruthVector d;
  d.segment<3>(kTruthPn) = r_ned_body * v_ground_body;
  d.segment<3>(kTruthU) =
      TranslationalAcceleration(mp, v_ground_body, omega, force_body, gravity_body);
  const double qw = x(kTruthQw), qx = x(kTruthQx), qy = x(kTruthQy), qz = x(kTruthQz);
  const double p = omega(0), q = omega(1), rr = omega(2);
  d(kTruthQw) = -0.5 * (qx * p + qy * q + qz * rr);
  d(kTruthQx) = 0.5 * (qw * p + qy * rr - qz * q);
  d(kTruthQy) = 0.5 * (qw * q + qz * p - qx * rr);
  d(kTruthQz) = 0.5 * (qw * rr + qx * q - qy * p);
  d.segment<3>(kTruthP) = AngularAcceleration(mp, omega, moment_body);
  out->v_air_body = v_air_body;
  out->specific_force_body = force_body / mp.mass_kg;
  out->density_kg_m3 = rho;
  return d;
}

// Bit patterns, so that +0 and -0 (and NaN payloads) count as different.
std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void ExpectSameBits(const Vec3d& a, const Vec3d& b, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Bits(a(i)), Bits(b(i))) << what << " " << i;
}

// The scalar derivative is the shared model bit for bit: both aircraft (linear model and thrust;
// quadratic model and aerosonde propulsion), aerodynamics and gravity on and off, states with
// negative u, large sideslip, u = w = 0, a quaternion off unit norm, and their outputs.
TEST(TruthDynamics, DerivativeEqualsTheSharedModelBitForBit) {
  std::mt19937_64 gen(15);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (const char* file : {"aircraft/study_flying_wing.yaml", "aircraft/skywalker_x8.yaml"}) {
    const Aircraft ac = LoadAircraft(Config(file));
    for (const bool aero : {true, false}) {
      for (const bool gravity : {true, false}) {
        TruthForceOptions options;
        options.aerodynamics = aero;
        options.gravity = gravity;
        const TruthDynamics dyn(ac, options);
        for (int n = 0; n < 20000; ++n) {
          const Vec3d v_ground(n % 97 == 0 ? 0.0 : 18.0 + 15.0 * uni(gen), 12.0 * uni(gen),
                               n % 97 == 0 ? 0.0 : 8.0 * uni(gen));
          const Quatd q(uni(gen), uni(gen), uni(gen), uni(gen));
          TruthVector x =
              MakeTruthState(Vec3d(uni(gen), uni(gen), -50.0 + 20.0 * uni(gen)), v_ground, q,
                             Vec3d(3.0 * uni(gen), 3.0 * uni(gen), 3.0 * uni(gen)));
          x.segment<4>(kTruthQw) *= 1.0 + 1e-3 * uni(gen);  // the RK4 stages are off unit norm
          const Vec3d wind =
              n % 97 == 0 ? Vec3d::Zero() : Vec3d(8.0 * uni(gen), 8.0 * uni(gen), 3.0 * uni(gen));
          const Controls<double> u{0.3 * uni(gen), 0.3 * uni(gen), 0.5 + 0.5 * uni(gen)};
          const double rho = 1.2 + 0.05 * uni(gen);
          TruthOutputs got, want;
          const TruthVector d = dyn.DerivativeAtDensity(x, u, wind, rho, &got);
          const TruthVector d_ref = ReferenceDerivative(dyn, x, u, wind, rho, &want);
          const std::string what = std::string(file) + " aero " + std::to_string(aero) +
                                   " gravity " + std::to_string(gravity) + " n " +
                                   std::to_string(n);
          for (int i = 0; i < kTruthSize; ++i)
            ASSERT_EQ(Bits(d(i)), Bits(d_ref(i))) << what << " component " << i;
          ExpectSameBits(got.v_air_body, want.v_air_body, what + " v_air");
          ExpectSameBits(got.specific_force_body, want.specific_force_body, what + " f/m");
          EXPECT_EQ(Bits(got.density_kg_m3), Bits(want.density_kg_m3)) << what;
          if (!aero) continue;
          ExpectSameBits(got.forces.force_body, want.forces.force_body, what + " force");
          ExpectSameBits(got.forces.moment_body, want.forces.moment_body, what + " moment");
          EXPECT_EQ(Bits(got.forces.thrust), Bits(want.forces.thrust)) << what;
          for (const auto& [a, b] : {std::pair{got.forces.air.airspeed, want.forces.air.airspeed},
                                     {got.forces.air.alpha, want.forces.air.alpha},
                                     {got.forces.air.beta, want.forces.air.beta},
                                     {got.forces.coef.CL, want.forces.coef.CL},
                                     {got.forces.coef.CD, want.forces.coef.CD},
                                     {got.forces.coef.CC, want.forces.coef.CC},
                                     {got.forces.coef.Cl, want.forces.coef.Cl},
                                     {got.forces.coef.Cm, want.forces.coef.Cm},
                                     {got.forces.coef.Cn, want.forces.coef.Cn}}) {
            ASSERT_EQ(Bits(a), Bits(b)) << what;
          }
        }
      }
    }
  }
}

// The truth's alpha (asin of its sine inside +-45 deg) and beta equal atan2(w, u) and asin(v / V)
// to 1e-15 rad, on a grid of air velocities with u of both signs, |alpha| up to 180 deg (the
// switch to atan2 at 45 deg included) and sideslip up to 80 deg.
TEST(TruthDynamics, AirDataAnglesEqualAtan2AndAsin) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const TruthDynamics dyn(ac);
  const Controls<double> u{0.0, 0.05, 0.5};
  double worst_alpha = 0.0, worst_beta = 0.0;
  int n = 0;
  for (double alpha_deg = -180.0; alpha_deg <= 180.0; alpha_deg += 0.37) {
    for (double beta_deg = -80.0; beta_deg <= 80.0; beta_deg += 2.9) {
      const double a = alpha_deg * kDegToRad, b = beta_deg * kDegToRad;
      const Vec3d v_air = AirVelocityBody(17.0, a, b);
      const TruthVector x =
          MakeTruthState(Vec3d(0.0, 0.0, -50.0), v_air, Quatd::Identity(), Vec3d::Zero());
      TruthOutputs out;
      dyn.DerivativeAtDensity(x, u, Vec3d::Zero(), 1.2, &out);
      const Vec3d& va = out.v_air_body;
      worst_alpha =
          std::max(worst_alpha, std::abs(out.forces.air.alpha - std::atan2(va(2), va(0))));
      worst_beta =
          std::max(worst_beta, std::abs(out.forces.air.beta - std::asin(va(1) / va.norm())));
      ++n;
    }
  }
  EXPECT_GT(n, 50000);
  EXPECT_LE(worst_alpha, 1e-15);
  EXPECT_LE(worst_beta, 1e-15);
}

// TruthEuler (asin of the sines of psi and phi inside +-45 deg) equals EulerFromRotation (atan2) to
// 1e-15 rad over all headings and bank angles and pitch up to 85 deg, also for a quaternion off unit
// norm as RK4 leaves it.
TEST(TruthDynamics, EulerAnglesEqualEulerFromRotation) {
  double worst = 0.0;
  for (double psi = -179.0; psi <= 180.0; psi += 3.1) {
    for (double theta = -85.0; theta <= 85.0; theta += 4.3) {
      for (double phi = -179.5; phi <= 180.0; phi += 2.3) {
        TruthVector x =
            MakeTruthState(Vec3d::Zero(), Vec3d::Zero(),
                           QuaternionFromEuler(psi * kDegToRad, theta * kDegToRad, phi * kDegToRad),
                           Vec3d::Zero());
        x.segment<4>(kTruthQw) *= 1.0 + 1e-9 * std::sin(psi + theta + phi);
        const Vec3d got = TruthEuler(x);
        const Vec3d want = EulerFromRotation<double>(TruthRotationNedBody(x));
        worst = std::max(worst, (got - want).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LE(worst, 1e-15);
}

TEST(TruthDynamics, AirRelativeVelocityUsesTheWindInBodyAxes) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const TruthDynamics dyn(ac);
  const Quatd q = QuaternionFromEuler(0.8, 0.05, -0.1);
  const Vec3d v_air(16.0, 0.5, 1.0);
  const Vec3d wind_ned(4.0, -3.0, 1.0);
  const Vec3d v_ground_body = v_air + q.toRotationMatrix().transpose() * wind_ned;
  const TruthVector x =
      MakeTruthState(Vec3d(0.0, 0.0, -100.0), v_ground_body, q, Vec3d(0.1, 0.2, -0.1));
  TruthOutputs out;
  const Controls<double> u{0.01, 0.05, 0.5};
  const TruthVector d = dyn.Derivative(x, u, wind_ned, &out);
  EXPECT_LT((out.v_air_body - v_air).norm(), 1e-12);
  EXPECT_NEAR(out.density_kg_m3, IsaDensity(100.0), 1e-15);
  // Independent evaluation: forces from the aerodynamic model with the air velocity, Newton in NED.
  const ForcesMoments<double> fm =
      ComputeForcesMoments(ac, ac.params, v_air, TruthRates(x), u, IsaDensity(100.0));
  const Mat3d r = q.toRotationMatrix();
  const Vec3d a_ned = r * fm.force_body / ac.mass_kg + Vec3d(0.0, 0.0, kGravity);
  // d(R v_b)/dt = R (v_b_dot + omega x v_b)
  const Vec3d a_ned_sim = r * (d.segment<3>(kTruthU) + TruthRates(x).cross(v_ground_body));
  EXPECT_LT((a_ned_sim - a_ned).norm(), 1e-10);
  EXPECT_LT((out.specific_force_body - fm.force_body / ac.mass_kg).norm(), 1e-12);
  EXPECT_LT((d.segment<3>(kTruthPn) - r * v_ground_body).norm(), 1e-12);
}

// Force and moment balance of a trim, evaluated with the aerodynamic model directly.
void ExpectEquilibrium(const Aircraft& ac, const TrimResult& t, double g, double tol_force,
                       double tol_moment) {
  const Mat3d r = TruthRotationNedBody(t.state);
  const ForcesMoments<double> fm = ComputeForcesMoments(
      ac, ac.params, t.v_air_body, Vec3d::Zero().eval(), t.controls, t.density_kg_m3);
  const Vec3d net_ned = r * fm.force_body + Vec3d(0.0, 0.0, ac.mass_kg * g);
  EXPECT_LT(net_ned.norm(), tol_force) << net_ned.transpose();
  EXPECT_LT(fm.moment_body.norm(), tol_moment) << fm.moment_body.transpose();
}

TEST(Trim, StudyAircraftIsAnEquilibrium) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const double heading = 0.7;
  const TrimResult t = TrimStraightLevel(ac, 16.8, 50.0, heading);
  ASSERT_TRUE(t.ok()) << t.message;
  const TruthDynamics dyn(ac);
  const TruthVector d = dyn.Derivative(t.state, t.controls, Vec3d::Zero());
  EXPECT_LT(d.segment<3>(kTruthU).norm(), 1e-8);
  EXPECT_LT(d.segment<3>(kTruthP).norm(), 1e-8);
  EXPECT_NEAR(d(kTruthPd), 0.0, 1e-10);  // level
  ExpectEquilibrium(ac, t, kGravity, 1e-7, 1e-8);
  EXPECT_NEAR(t.v_air_body.norm(), 16.8, 1e-12);
  const Vec3d euler = TruthEuler(t.state);
  EXPECT_NEAR(euler(0), heading, 1e-12);
  EXPECT_NEAR(euler(2), t.phi_rad, 1e-12);
  EXPECT_NEAR(-t.state(kTruthPd), 50.0, 1e-12);
  // Lift about equals weight: C_L ~ m g / (qbar S) = 0.304 at 50 m (docs/method.md §2 numbers).
  const double qbar_s = 0.5 * IsaDensity(50.0) * 16.8 * 16.8 * 0.75;
  const auto fm = ComputeForcesMoments(ac, ac.params, t.v_air_body, Vec3d::Zero().eval(),
                                       t.controls, t.density_kg_m3);
  EXPECT_NEAR(fm.coef.CL, 4.0 * kGravity / qbar_s, 2e-3);
  // The lateral zero terms CY0, Cl0, Cn0 need small sideslip, aileron and bank.
  EXPECT_GT(std::abs(t.beta_rad), 1e-4);
  EXPECT_GT(std::abs(t.controls.delta_a), 1e-4);
  EXPECT_LT(std::abs(t.beta_rad), 3.0 * kDegToRad);
  EXPECT_LT(std::abs(t.phi_rad), 3.0 * kDegToRad);
  EXPECT_GT(t.controls.delta_p, 0.0);
  EXPECT_LT(t.controls.delta_p, 1.0);
}

TEST(Trim, SkywalkerX8ReproducesThePublishedTrim) {
  // krisgry/x8 simX8.m: V = 18 m/s, h = 200 m, rho = 1.2250, g = 9.81: theta 0.0308, elevator
  // 0.0370, aileron 0, throttle 0.1219, u = 17.9914 m/s, w = 0.5551 m/s (Gryte et al. 2018).
  const Aircraft ac = LoadAircraft(Config("aircraft/skywalker_x8.yaml"));
  TrimOptions opt;
  opt.density_kg_m3 = 1.2250;
  opt.gravity_m_s2 = 9.81;
  const TrimResult t = TrimStraightLevel(ac, 18.0, 200.0, 0.0, opt);
  ASSERT_TRUE(t.ok()) << t.message;
  EXPECT_NEAR(t.theta_rad, 0.0308, 2e-4);
  EXPECT_NEAR(t.alpha_rad, 0.0308, 2e-4);
  EXPECT_NEAR(t.controls.delta_e, 0.0370, 2e-4);
  EXPECT_NEAR(t.controls.delta_p, 0.1219, 5e-4);
  EXPECT_NEAR(t.controls.delta_a, 0.0, 1e-9);
  EXPECT_NEAR(t.beta_rad, 0.0, 1e-9);
  EXPECT_NEAR(t.phi_rad, 0.0, 1e-9);
  EXPECT_NEAR(t.v_air_body(0), 17.9914, 5e-3);
  EXPECT_NEAR(t.v_air_body(2), 0.5551, 5e-3);
  ExpectEquilibrium(ac, t, 9.81, 1e-7, 1e-8);
  // Published force figures: lift about 32.90 N, thrust = drag about 3.458 N.
  const auto fm =
      ComputeForcesMoments(ac, ac.params, t.v_air_body, Vec3d::Zero().eval(), t.controls, 1.2250);
  const double qbar_s = 0.5 * 1.2250 * 18.0 * 18.0 * 0.75;
  EXPECT_NEAR(fm.coef.CL * qbar_s, 32.90, 0.05);
  EXPECT_NEAR(fm.thrust, 3.458, 0.01);
}

TEST(Trim, ClimbAngleSetsTheVerticalSpeed) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  TrimOptions opt;
  opt.flight_path_angle_rad = -3.0 * kDegToRad;
  const TrimResult t = TrimStraightLevel(ac, 16.8, 50.0, 0.0, opt);
  ASSERT_TRUE(t.ok()) << t.message;
  const TruthDynamics dyn(ac);
  const TruthVector d = dyn.Derivative(t.state, t.controls, Vec3d::Zero());
  EXPECT_NEAR(d(kTruthPd), 16.8 * std::sin(3.0 * kDegToRad), 1e-9);
  EXPECT_LT(d.segment<3>(kTruthU).norm(), 1e-8);
  EXPECT_LT(d.segment<3>(kTruthP).norm(), 1e-8);
  const TrimResult level = TrimStraightLevel(ac, 16.8, 50.0, 0.0);
  EXPECT_LT(t.controls.delta_p, level.controls.delta_p);  // descending needs less thrust
}

TEST(Trim, ReportsImpossibleTrims) {
  Aircraft weak = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  weak.params[kTp] = 1.0;  // 1 N cannot balance about 4 N of drag
  const TrimResult t = TrimStraightLevel(weak, 16.8, 50.0, 0.0);
  EXPECT_FALSE(t.ok());
  EXPECT_NE(t.message.find("throttle"), std::string::npos) << t.message;

  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const TrimResult slow = TrimStraightLevel(ac, 6.0, 50.0, 0.0);  // C_L of about 2.4: beyond stall
  EXPECT_FALSE(slow.ok());
  EXPECT_FALSE(slow.message.empty());
}

TEST(Autopilot, ClampKeepsBothElevonsWithinTheLimit) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const double lim = ac.elevon_max_rad;
  for (double de : {-1.0, -0.4, 0.0, 0.2, 0.5, 0.9}) {
    for (double da : {-0.8, -0.3, 0.0, 0.1, 0.6}) {
      const Controls<double> c = ClampControls(ac, Controls<double>{da, de, 1.7});
      double left = 0.0, right = 0.0;
      AileronElevatorToElevons(c.delta_a, c.delta_e, &left, &right);
      EXPECT_LE(std::abs(left), lim + 1e-15);
      EXPECT_LE(std::abs(right), lim + 1e-15);
      EXPECT_EQ(c.delta_p, 1.0);
      if (std::abs(de) + std::abs(da) <= lim) {
        EXPECT_EQ(c.delta_a, da);
        EXPECT_EQ(c.delta_e, de);
      }
    }
  }
  EXPECT_EQ(ClampControls(ac, Controls<double>{0.0, 0.0, -0.2}).delta_p, 0.0);
}

ManeuverOptions ParseManeuvers(const std::string& yaml) {
  const ConfigNode root = ConfigNode::LoadString(yaml, "test.yaml");
  return ParseManeuverOptions(root.Child("maneuvers"));
}

TEST(Maneuvers, DoubletAnd3211HaveTheirExactShapes) {
  const ManeuverSchedule s(ParseManeuvers(
      "maneuvers:\n"
      "  - {type: doublet, start_s: 10, channel: elevator, amplitude_deg: 2, pulse_width_s: 0.5}\n"
      "  - {type: 3211, start_s: 20, channel: aileron, amplitude_deg: -3, pulse_width_s: 0.4}\n"
      "  - {type: doublet, start_s: 30, channel: throttle, amplitude: 0.1, pulse_width_s: 1}\n"));
  const double a = 2.0 * kPi / 180.0;
  EXPECT_EQ(s.Excitation(9.999).delta_e, 0.0);
  EXPECT_DOUBLE_EQ(s.Excitation(10.0).delta_e, a);
  EXPECT_DOUBLE_EQ(s.Excitation(10.49).delta_e, a);
  EXPECT_DOUBLE_EQ(s.Excitation(10.5).delta_e, -a);
  EXPECT_DOUBLE_EQ(s.Excitation(10.99).delta_e, -a);
  EXPECT_EQ(s.Excitation(11.0).delta_e, 0.0);
  EXPECT_EQ(s.Excitation(10.2).delta_a, 0.0);
  // 3-2-1-1 with w = 0.4: +A on [0, 1.2), -A on [1.2, 2.0), +A on [2.0, 2.4), -A on [2.4, 2.8).
  const double b = -3.0 * kPi / 180.0;
  const double expected[][2] = {{19.9, 0.0}, {20.05, b}, {21.15, b},  {21.25, -b}, {21.95, -b},
                                {22.05, b},  {22.35, b}, {22.45, -b}, {22.75, -b}, {22.85, 0.0}};
  for (const auto& e : expected)
    EXPECT_DOUBLE_EQ(s.Excitation(e[0]).delta_a, e[1]) << "t = " << e[0];
  EXPECT_DOUBLE_EQ(s.Excitation(30.5).delta_p, 0.1);
  EXPECT_DOUBLE_EQ(s.Excitation(31.5).delta_p, -0.1);
  EXPECT_EQ(s.Excitation(32.0).delta_p, 0.0);
}

// Phase by integrating the instantaneous frequency numerically (Simpson's rule), independent of the
// closed form.
double IntegratedPhase(double f0, double f1, double duration, bool log_spacing, double tau) {
  const auto f = [&](double s) {
    return log_spacing ? f0 * std::pow(f1 / f0, s / duration) : f0 + (f1 - f0) * s / duration;
  };
  const int n = 2000;
  const double h = tau / n;
  double sum = f(0.0) + f(tau);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(i * h);
  return 2.0 * kPi * sum * h / 3.0;
}

TEST(Maneuvers, SweepsFollowTheirInstantaneousFrequency) {
  const ManeuverSchedule s(
      ParseManeuvers("maneuvers:\n"
                     "  - {type: sweep, start_s: 5, channel: elevator, amplitude_deg: 1, "
                     "duration_s: 20, f_start_hz: 0.2, f_end_hz: 3}\n"
                     "  - {type: sweep, start_s: 5, channel: aileron, amplitude_deg: 1, "
                     "duration_s: 20, f_start_hz: 0.2, f_end_hz: 3, spacing: log}\n"));
  const double a = kPi / 180.0;
  for (double tau : {0.0, 1.3, 7.7, 12.1, 19.9}) {
    EXPECT_NEAR(s.Excitation(5.0 + tau).delta_e,
                a * std::sin(IntegratedPhase(0.2, 3.0, 20.0, false, tau)), 1e-8 * a)
        << tau;
    EXPECT_NEAR(s.Excitation(5.0 + tau).delta_a,
                a * std::sin(IntegratedPhase(0.2, 3.0, 20.0, true, tau)), 1e-8 * a)
        << tau;
  }
  EXPECT_EQ(s.Excitation(4.99).delta_e, 0.0);
  EXPECT_EQ(s.Excitation(25.0).delta_a, 0.0);
}

TEST(Maneuvers, MultisineChannelsAreOrthogonalOverThePeriod) {
  const ManeuverSchedule s(
      ParseManeuvers("maneuvers:\n"
                     "  - type: multisine\n"
                     "    start_s: 3\n"
                     "    period_s: 8\n"
                     "    cycles: 2\n"
                     "    f_max_hz: 2.0\n"
                     "    channels:\n"
                     "      - {channel: elevator, amplitude_deg: 2}\n"
                     "      - {channel: aileron, amplitude_deg: 3}\n"
                     "      - {channel: throttle, amplitude: 0.05}\n"));
  const int n = 8000;  // samples over one period, far above twice the highest harmonic (16)
  const double period = 8.0;
  double dot[3][3] = {};
  double peak[3] = {};
  for (int i = 0; i < n; ++i) {
    const double t = 3.0 + period * i / n;
    const Controls<double> u = s.Excitation(t);
    const double x[3] = {u.delta_e, u.delta_a, u.delta_p};
    for (int a = 0; a < 3; ++a) {
      peak[a] = std::max(peak[a], std::abs(x[a]));
      for (int b = 0; b < 3; ++b) dot[a][b] += x[a] * x[b];
    }
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      EXPECT_LT(std::abs(dot[a][b]) / std::sqrt(dot[a][a] * dot[b][b]), 1e-10) << a << " " << b;
    }
  }
  EXPECT_NEAR(peak[0], 2.0 * kDegToRad, 0.02 * 2.0 * kDegToRad);
  EXPECT_NEAR(peak[1], 3.0 * kDegToRad, 0.02 * 3.0 * kDegToRad);
  EXPECT_NEAR(peak[2], 0.05, 0.02 * 0.05);
  // Periodic over the two cycles, zero outside.
  EXPECT_NEAR(s.Excitation(4.234).delta_e, s.Excitation(12.234).delta_e, 1e-12);
  EXPECT_EQ(s.Excitation(2.99).delta_e, 0.0);
  EXPECT_EQ(s.Excitation(19.0).delta_a, 0.0);
  // Harmonics dealt round-robin: the elevator holds harmonics 1, 4, 7, ... of 1/8 Hz only.
  const auto dft_power = [&](int k) {
    std::complex<double> acc = 0.0;
    for (int i = 0; i < n; ++i) {
      const double tau = period * i / n;
      acc += s.Excitation(3.0 + tau).delta_e *
             std::exp(std::complex<double>(0.0, -2.0 * kPi * k * tau / period));
    }
    return std::norm(acc);
  };
  EXPECT_GT(dft_power(1), 1e-3);
  EXPECT_GT(dft_power(4), 1e-3);
  EXPECT_LT(dft_power(2), 1e-16);
  EXPECT_LT(dft_power(3), 1e-16);
}

TEST(Maneuvers, TurnsAndOrbitsShiftTheHeadingCommand) {
  const ManeuverSchedule s(
      ParseManeuvers("maneuvers:\n"
                     "  - {type: turn, start_s: 10, heading_change_deg: -90, rate_deg_s: 15}\n"
                     "  - {type: orbit, start_s: 40, duration_s: 24, rate_deg_s: 15}\n"));
  double off = 0.0, rate = 0.0;
  s.HeadingOffset(5.0, &off, &rate);
  EXPECT_EQ(off, 0.0);
  EXPECT_EQ(rate, 0.0);
  s.HeadingOffset(12.0, &off, &rate);
  EXPECT_NEAR(off, -30.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(rate, -15.0 * kDegToRad, 1e-12);
  s.HeadingOffset(30.0, &off, &rate);
  EXPECT_NEAR(off, -90.0 * kDegToRad, 1e-12);
  EXPECT_EQ(rate, 0.0);
  s.HeadingOffset(50.0, &off, &rate);
  EXPECT_NEAR(off, (-90.0 + 150.0) * kDegToRad, 1e-12);
  EXPECT_NEAR(rate, 15.0 * kDegToRad, 1e-12);
  s.HeadingOffset(70.0, &off, &rate);
  EXPECT_NEAR(off, (-90.0 + 360.0) * kDegToRad, 1e-12);
  EXPECT_EQ(s.Excitation(50.0).delta_e, 0.0);
}

// One owner of the maneuvers' ranges: the parser reports a value out of range at its key's line,
// a maneuver built in code gets the same key from ValidateManeuverOptions (and ManeuverSchedule).
TEST(Maneuvers, OneValidatorForFileAndCode) {
  const auto error_of = [](const std::string& yaml) {
    try {
      ParseManeuvers(yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("maneuvers:\n  - type: doublet\n    channel: elevator\n    amplitude_deg: 2\n"
                     "    pulse_width_s: -1\n"),
            "test.yaml:5: key 'maneuvers[0].pulse_width_s': value -1 must be > 0");
  EXPECT_EQ(error_of("maneuvers:\n  - {type: doublet, channel: throttle, amplitude: 1.5}\n"),
            "test.yaml:2: key 'maneuvers[0].amplitude': value 1.5 must be in [-1, 1]");
  ManeuverOptions o;
  Maneuver m;
  m.type = ManeuverType::kOrbit;
  m.duration_s = 10.0;
  m.turn_rate_rad_s = 0.0;
  o.items.push_back(m);
  try {
    ManeuverSchedule schedule(o);
    ADD_FAILURE() << "an orbit at zero rate accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "maneuvers: maneuver 0 (orbit): rate_deg_s: must be non-zero (+ turns right, - left)");
  }
}

TEST(Maneuvers, RejectsBadItems) {
  const auto bad = [](const std::string& item) {
    EXPECT_THROW(ParseManeuvers("maneuvers:\n  - " + item + "\n"), InputError) << item;
  };
  bad("{type: doublet, channel: throttle, amplitude_deg: 2}");
  bad("{type: doublet, channel: elevator, amplitude: 0.1}");
  bad("{type: doublet, channel: elevator}");
  bad("{type: doublet, channel: elevator, amplitude_deg: 2, width_s: 1}");
  bad("{type: hop, channel: elevator, amplitude_deg: 2}");
  bad("{type: doublet, channel: rudder, amplitude_deg: 2}");
  bad("{type: doublet, channel: elevator, amplitude_deg: 45}");
  bad("{type: multisine, period_s: 2, f_max_hz: 0.6, channels: [{channel: elevator, amplitude_deg: "
      "1}, "
      "{channel: aileron, amplitude_deg: 1}]}");
  bad("{type: multisine, channels: [{channel: elevator, amplitude_deg: 1}, {channel: elevator, "
      "amplitude_deg: 1}]}");
  bad("{type: orbit, duration_s: 10, rate_deg_s: 0}");
  bad("{type: turn, rate_deg_s: 10}");
  try {
    ParseManeuvers(
        "maneuvers:\n  - {type: doublet, channel: elevator, amplitude_deg: 2, width_s: 1}\n");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("width_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerosens
