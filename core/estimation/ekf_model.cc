#include "core/estimation/ekf_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aerosens {
EulerTrig EulerTrig::Of(double psi, double theta, double phi) {
  EulerTrig t;
  t.s_psi = std::sin(psi);
  t.c_psi = std::cos(psi);
  t.s_theta = std::sin(theta);
  t.c_theta = std::cos(theta);
  t.s_phi = std::sin(phi);
  t.c_phi = std::cos(phi);
  return t;
}

Mat3d EulerTrig::RotationNedFromBody() const {
  Mat3d r;
  r << c_theta * c_psi, s_phi * s_theta * c_psi - c_phi * s_psi,
      c_phi * s_theta * c_psi + s_phi * s_psi, c_theta * s_psi,
      s_phi * s_theta * s_psi + c_phi * c_psi, c_phi * s_theta * s_psi - s_phi * c_psi, -s_theta,
      s_phi * c_theta, c_phi * c_theta;
  return r;
}

OffsetLayout OffsetLayout::Of(const OffsetOptions& options) {
  OffsetLayout layout;
  if (!options.enabled) return layout;
  for (int i = 0; i < kNumOffsetCoefficients; ++i) {
    if (!options.coefficients[static_cast<std::size_t>(i)].estimated) continue;
    layout.param[static_cast<std::size_t>(layout.count++)] =
        kOffsetCoefficients[static_cast<std::size_t>(i)];
  }
  return layout;
}

template <int K>
EkfModelT<K>::EkfModelT(const EkfModelConstants& constants)
    : k_(constants),
      inertia_(constants.mass.inertia),
      inertia_inv_(constants.mass.inertia_inv),
      inv_mass_(1.0 / constants.mass.mass_kg) {
  if (constants.offsets.count != K) {
    throw std::invalid_argument("EkfModelT<" + std::to_string(K) + ">: the offset layout has " +
                                std::to_string(constants.offsets.count) + " offsets");
  }
}

template <int K>
const ModelParameters<double>& EkfModelT<K>::Parameters(const StateVec& x,
                                                        ModelParameters<double>* scratch) const {
  if constexpr (K == 0) {
    return k_.aircraft.params;
  } else {
    *scratch = k_.aircraft.params;
    for (int i = 0; i < K; ++i) {
      (*scratch)[k_.offsets.param[static_cast<std::size_t>(i)]] += x(State::kOffset + i);
    }
    return *scratch;
  }
}

template <int K>
void EkfModelT<K>::LinearizeAero(const Vec3d& v_air_body, const Vec3d& omega,
                                 const Controls<double>& u, const ModelParameters<double>& c,
                                 AeroLinearization* out) const {
  Linearize<true>(v_air_body, omega, u, c, out);
}

template <int K>
template <bool kMoments>
void EkfModelT<K>::Linearize(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                             const ModelParameters<double>& c, AeroLinearization* out) const {
  const Aircraft& ac = k_.aircraft;
  const double rho = k_.rho_kg_m3;
  out->fm = ComputeForcesMoments(ac, c, v_air_body, omega, u, rho);
  const ForcesMoments<double>& fm = out->fm;
  const AeroCoefficientsAt<double>& coef = fm.coef;
  // Written out in scalars (no small Eigen temporaries), every loop unrolled so that the arrays
  // stay in registers: this runs twice per filter step. Columns j of the derivatives are
  // z = [u, v, w, p, q, r].

  // Air data and its derivatives with respect to V_b, without trigonometric calls:
  // cos(alpha) = u / |(u, w)|, sin(alpha) = w / |(u, w)|, cos(beta) = |(u, w)| / V,
  // sin(beta) = v / V. Two divisions, 1 / |(u, w)| and 1 / V; every other quotient is a product
  // with them (a division costs several multiplications' throughput).
  const double uu = v_air_body(0), vv = v_air_body(1), ww = v_air_body(2);
  const double v = fm.air.airspeed;
  const double uw2 = uu * uu + ww * ww;
  const double uw = std::sqrt(uw2);
  const double inv_uw = 1.0 / uw, inv_v = 1.0 / v;
  const double ca = uu * inv_uw, sa = ww * inv_uw, cb = uw * inv_v, sb = vv * inv_v;
  const double d_airspeed[3] = {uu * inv_v, vv * inv_v, ww * inv_v};
  const double inv_uw2 = inv_uw * inv_uw;
  const double d_alpha[3] = {-ww * inv_uw2, 0.0, uu * inv_uw2};
  const double inv_beta_den = inv_v * inv_v * inv_uw;  // 1 / (V^2 |(u, w)|)
  const double d_beta[3] = {-uu * vv * inv_beta_den, uw2 * inv_beta_den, -vv * ww * inv_beta_den};

  // Partials of the coefficients of EvaluateCoefficients (aero_model.h), rows [CL, CD, CC, Cl, Cm,
  // Cn], by alpha, beta, V and by p, q, r (the controls enter additively and drop out).
  enum { kRowCL = 0, kRowCD, kRowCC, kRowCl, kRowCm, kRowCn };
  const double bv = 0.5 * ac.span_m * inv_v;
  const double cv = 0.5 * ac.chord_m * inv_v;
  const double p_hat = omega(0) * bv, q_hat = omega(1) * cv, r_hat = omega(2) * bv;
  double by_alpha[6] = {}, by_beta[6] = {}, by_v[6] = {}, by_p[6] = {}, by_q[6] = {}, by_r[6] = {};
  by_alpha[kRowCL] = c[kCLalpha];  // CL = CL0 + CLalpha alpha + CLq q_hat + CLde delta_e
  by_q[kRowCL] = c[kCLq] * cv;
  by_v[kRowCL] = -c[kCLq] * q_hat * inv_v;
  // CD = CD0 + CDalpha alpha + CDalpha2 alpha^2 + CDde delta_e [+ CDbeta beta + CDbeta2 beta^2 ...]
  by_alpha[kRowCD] = c[kCDalpha] + 2.0 * c[kCDalpha2] * fm.air.alpha;
  if (ac.form == ModelForm::kQuadratic)
    by_beta[kRowCD] = c[kCDbeta] + 2.0 * c[kCDbeta2] * fm.air.beta;
  // Lateral coefficients: X0 + Xbeta beta + Xp p_hat + Xr r_hat + Xda delta_a.
  const int lateral_rows[3] = {kRowCC, kRowCl, kRowCn};
  const int lateral_params[3][3] = {
      {kCYbeta, kCYp, kCYr}, {kClbeta, kClp, kClr}, {kCnbeta, kCnp, kCnr}};
#pragma GCC unroll 6
  for (int i = 0; i < 3; ++i) {
    const int row = lateral_rows[i];
    const double xp = c[lateral_params[i][1]];
    const double xr = c[lateral_params[i][2]];
    by_beta[row] = c[lateral_params[i][0]];
    by_p[row] = xp * bv;
    by_r[row] = xr * bv;
    by_v[row] = -(xp * p_hat + xr * r_hat) * inv_v;
  }
  by_alpha[kRowCm] = c[kCmalpha];  // Cm = Cm0 + Cmalpha alpha + Cmq q_hat + Cmde delta_e
  by_q[kRowCm] = c[kCmq] * cv;
  by_v[kRowCm] = -c[kCmq] * q_hat * inv_v;

  // The chain to z: dC/dz = dC/dalpha dalpha/dz + dC/dbeta dbeta/dz + dC/dV dV/dz for the velocity
  // columns (only the partials that the model has: CL and Cm have no beta term, CD no V term, the
  // lateral coefficients no alpha term), the rate partials for the rate columns.
  double dc[6][6];
#pragma GCC unroll 3
  for (int j = 0; j < 3; ++j) {
    dc[kRowCL][j] = by_alpha[kRowCL] * d_alpha[j] + by_v[kRowCL] * d_airspeed[j];
    dc[kRowCD][j] = by_alpha[kRowCD] * d_alpha[j] + by_beta[kRowCD] * d_beta[j];
    dc[kRowCm][j] = by_alpha[kRowCm] * d_alpha[j] + by_v[kRowCm] * d_airspeed[j];
#pragma GCC unroll 3
    for (int row : lateral_rows) dc[row][j] = by_beta[row] * d_beta[j] + by_v[row] * d_airspeed[j];
  }
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    dc[i][3] = by_p[i];
    dc[i][4] = by_q[i];
    dc[i][5] = by_r[i];
  }

  // Wind-frame force qbar S [-CD, CC, -CL] and its derivative; d(qbar S)/dz = rho S [u, v, w, 0..]
  // (zero for the rates, and CD has no rate term: the drag row of the rate columns is zero).
  const double qbar_s = 0.5 * rho * v * v * ac.wing_area_m2;
  const double rho_s = rho * ac.wing_area_m2;
  const double d_qbar_s[3] = {rho_s * uu, rho_s * vv, rho_s * ww};
  const double f_wind[3] = {-qbar_s * coef.CD, qbar_s * coef.CC, -qbar_s * coef.CL};
  double d_f_wind[3][6];
#pragma GCC unroll 3
  for (int j = 0; j < 3; ++j) {
    d_f_wind[0][j] = -(d_qbar_s[j] * coef.CD + qbar_s * dc[kRowCD][j]);
    d_f_wind[1][j] = d_qbar_s[j] * coef.CC + qbar_s * dc[kRowCC][j];
    d_f_wind[2][j] = -(d_qbar_s[j] * coef.CL + qbar_s * dc[kRowCL][j]);
  }
#pragma GCC unroll 3
  for (int j = 3; j < 6; ++j) {
    d_f_wind[1][j] = qbar_s * dc[kRowCC][j];
    d_f_wind[2][j] = -(qbar_s * dc[kRowCL][j]);
  }

  // Body force R_bw f_wind (+ thrust): R_bw d f_wind + (dR/dalpha f_wind) dalpha/dz + (dR/dbeta
  // f_wind) dbeta/dz for the velocity columns, R_bw d f_wind for the rates.
  const double r_bw[3][3] = {{ca * cb, -ca * sb, -sa}, {sb, cb, 0.0}, {sa * cb, -sa * sb, ca}};
  const double dr_da_f[3] = {-sa * cb * f_wind[0] + sa * sb * f_wind[1] - ca * f_wind[2], 0.0,
                             ca * cb * f_wind[0] - ca * sb * f_wind[1] - sa * f_wind[2]};
  const double dr_db_f[3] = {-ca * sb * f_wind[0] - ca * cb * f_wind[1],
                             cb * f_wind[0] - sb * f_wind[1],
                             -sa * sb * f_wind[0] - sa * cb * f_wind[1]};
  // Thrust depends on the airspeed (aerosonde model) and the throttle.
  const double d_thrust_dv = ThrustAirspeedDerivative(ac, v, u.delta_p, rho);
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 3
    for (int j = 0; j < 3; ++j) {
      double d = r_bw[i][0] * d_f_wind[0][j] + r_bw[i][1] * d_f_wind[1][j] +
                 r_bw[i][2] * d_f_wind[2][j] + dr_da_f[i] * d_alpha[j] + dr_db_f[i] * d_beta[j];
      if (i == 0) d += d_thrust_dv * d_airspeed[j];
      out->d_force(i, j) = d;
    }
#pragma GCC unroll 3
    for (int j = 3; j < 6; ++j) {
      out->d_force(i, j) = r_bw[i][1] * d_f_wind[1][j] + r_bw[i][2] * d_f_wind[2][j];
    }
  }

  // Moments qbar S [b Cl, cbar Cm, b Cn] (when asked for: the accelerometer needs only the forces,
  // and without them the moments' partials above are not computed either).
  if constexpr (!kMoments) {
    out->d_moment.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const double lever[3] = {ac.span_m, ac.chord_m, ac.span_m};
  const double moment_coef[3] = {coef.Cl, coef.Cm, coef.Cn};
  const int moment_rows[3] = {kRowCl, kRowCm, kRowCn};
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    const double lever_qbar_s = qbar_s * lever[i];
#pragma GCC unroll 3
    for (int j = 0; j < 3; ++j) {
      out->d_moment(i, j) =
          lever[i] * moment_coef[i] * d_qbar_s[j] + lever_qbar_s * dc[moment_rows[i]][j];
    }
#pragma GCC unroll 3
    for (int j = 3; j < 6; ++j) out->d_moment(i, j) = lever_qbar_s * dc[moment_rows[i]][j];
  }
}

template <int K>
void EkfModelT<K>::OffsetDerivatives(const Vec3d& v_air_body, const AeroLinearization& aero,
                                     Eigen::Matrix<double, 3, K>* d_force,
                                     Eigen::Matrix<double, 3, K>* d_moment) const {
  // The offsets enter the coefficients linearly: dCL/dCL0 = 1, dCL/dCLalpha = alpha, dCD/dCD0 = 1,
  // dCC/dCYbeta = beta, dCm/dCm0 = 1 (EvaluateCoefficients; no other term of either model form
  // contains them). Forces: F_body = R_bw qbar S [-CD, CC, -CL], so dF/dd = qbar S R_bw [-dCD, dCC,
  // -dCL] with the columns of R_bw = [V_b / V, (-ca sb, cb, -sa sb), (-sa, 0, ca)]; moments:
  // dM/dCm0 = [0, qbar S cbar, 0].
  if constexpr (K == 0) {
    return;
  } else {
    const Aircraft& ac = k_.aircraft;
    const double uu = v_air_body(0), vv = v_air_body(1), ww = v_air_body(2);
    const double v = aero.fm.air.airspeed;
    const double uw = std::sqrt(uu * uu + ww * ww);
    const double inv_uw = 1.0 / uw, inv_v = 1.0 / v;
    const double ca = uu * inv_uw, sa = ww * inv_uw, cb = uw * inv_v, sb = vv * inv_v;
    const double qbar_s = 0.5 * k_.rho_kg_m3 * v * v * ac.wing_area_m2;
    const Vec3d wind_x = v_air_body * inv_v;
    const Vec3d wind_y(-ca * sb, cb, -sa * sb);
    const Vec3d wind_z(-sa, 0.0, ca);
    d_force->setZero();
    d_moment->setZero();
    for (int i = 0; i < K; ++i) {
      switch (k_.offsets.param[static_cast<std::size_t>(i)]) {
        case kCL0:
          d_force->col(i) = -qbar_s * wind_z;
          break;
        case kCLalpha:
          d_force->col(i) = (-qbar_s * aero.fm.air.alpha) * wind_z;
          break;
        case kCD0:
          d_force->col(i) = -qbar_s * wind_x;
          break;
        case kCYbeta:
          d_force->col(i) = (qbar_s * aero.fm.air.beta) * wind_y;
          break;
        case kCm0:
          (*d_moment)(1, i) = qbar_s * ac.chord_m;
          break;
        default:
          break;
      }
    }
  }
}

template <int K>
template <bool kMoments>
void EkfModelT<K>::LinearizeAeroAt(const StateVec& x, const Controls<double>& u,
                                   AeroLinearization* aero) const {
  const Vec3d v_air = x.template segment<3>(State::kU);
  const Vec3d omega = x.template segment<3>(State::kP);
  if constexpr (K == 0) {
    Linearize<kMoments>(v_air, omega, u, k_.aircraft.params, aero);
  } else {
    ModelParameters<double> c;
    Linearize<kMoments>(v_air, omega, u, Parameters(x, &c), aero);
  }
}

template <int K>
void EkfModelT<K>::DerivativeFrom(const StateVec& x, const EulerTrig& trig,
                                  const ForcesMoments<double>& fm, DynamicVector* f) const {
  const Vec3d v_air = x.template segment<3>(State::kU);
  const Vec3d omega = x.template segment<3>(State::kP);
  const double g = k_.gravity_m_s2;
  const double sth = trig.s_theta, cth = trig.c_theta, sph = trig.s_phi, cph = trig.c_phi;
  const double tth = sth / cth;
  const Vec3d gravity_body(-g * sth, g * cth * sph, g * cth * cph);  // = GravityBody(theta, phi, g)
  f->segment<3>(State::kU) =
      TranslationalAcceleration(k_.mass, v_air, omega, fm.force_body, gravity_body);
  f->segment<3>(State::kP) = AngularAcceleration(k_.mass, omega, fm.moment_body);
  const double a_term = sph * omega(1) + cph * omega(2);  // enters psi_dot and phi_dot
  (*f)(State::kPsi) = a_term / cth;                       // = EulerRates(theta, phi, omega)
  (*f)(State::kTheta) = cph * omega(1) - sph * omega(2);
  (*f)(State::kPhi) = omega(0) + a_term * tth;
}

template <int K>
void EkfModelT<K>::Derivative(const StateVec& x, const Controls<double>& u, const EulerTrig& trig,
                              DynamicVector* f, ForcesMoments<double>* fm) const {
  ModelParameters<double> scratch;
  *fm = ComputeForcesMoments(k_.aircraft, Parameters(x, &scratch),
                             Vec3d(x.template segment<3>(State::kU)),
                             Vec3d(x.template segment<3>(State::kP)), u, k_.rho_kg_m3);
  DerivativeFrom(x, trig, *fm, f);
}

template <int K>
void EkfModelT<K>::Process(const StateVec& x, const Controls<double>& u, const EulerTrig& trig,
                           DynamicVector* f, DynamicMatrix* a, AeroLinearization* aero,
                           OffsetColumns* b) const {
  const Vec3d v_air = x.template segment<3>(State::kU);
  const Vec3d omega = x.template segment<3>(State::kP);
  LinearizeAeroAt<true>(x, u, aero);
  DerivativeFrom(x, trig, aero->fm, f);
  const double g = k_.gravity_m_s2;
  const double sth = trig.s_theta, cth = trig.c_theta, sph = trig.s_phi, cph = trig.c_phi;
  const double tth = sth / cth;
  const double m = k_.mass.mass_kg;
  const double p = omega(0), q = omega(1), r = omega(2);
  const double a_term = sph * q + cph * r;  // enters psi_dot and phi_dot
  const double b_term = cph * q - sph * r;  // = theta_dot

  // Every entry of A is written: first those that are structurally zero (one by one: setZero
  // compiles to a string store whose start-up cost a third of this function's time), then the
  // others. Nothing depends on psi; du/dt has no phi term (gravity's x component is -g sin theta);
  // the rates' rows have no attitude terms; the Euler rates depend on p, q, r, theta, phi only
  // (psi_dot not on p, theta_dot not on p or theta).
#pragma GCC unroll 9
  for (int i = 0; i < State::kDynamic; ++i) (*a)(i, State::kPsi) = 0.0;
  (*a)(State::kU, State::kPhi) = 0.0;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    (*a)(State::kP + i, State::kTheta) = 0.0;
    (*a)(State::kP + i, State::kPhi) = 0.0;
#pragma GCC unroll 3
    for (int j = 0; j < 3; ++j) (*a)(State::kPsi + i, State::kU + j) = 0.0;
  }
  (*a)(State::kPsi, State::kP) = 0.0;
  (*a)(State::kTheta, State::kP) = 0.0;
  (*a)(State::kTheta, State::kTheta) = 0.0;
  // Translational rows: dF/dz / m + the Coriolis term -omega x v (written out: this runs every
  // prediction step).
  const double inv_m = inv_mass_;
  const Mat36& df = aero->d_force;
  const Mat36& dm = aero->d_moment;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 6
    for (int j = 0; j < 6; ++j) (*a)(State::kU + i, State::kU + j) = df(i, j) * inv_m;
  }
  // d(-omega x v)/dv = -[omega]x, d(-omega x v)/domega = [v]x.
  (*a)(State::kU, State::kV) += r;
  (*a)(State::kU, State::kW) -= q;
  (*a)(State::kV, State::kU) -= r;
  (*a)(State::kV, State::kW) += p;
  (*a)(State::kW, State::kU) += q;
  (*a)(State::kW, State::kV) -= p;
  const double vu = v_air(0), vv = v_air(1), vw = v_air(2);
  (*a)(State::kU, State::kQ) -= vw;
  (*a)(State::kU, State::kR) += vv;
  (*a)(State::kV, State::kP) += vw;
  (*a)(State::kV, State::kR) -= vu;
  (*a)(State::kW, State::kP) -= vv;
  (*a)(State::kW, State::kQ) += vu;
  (*a)(State::kU, State::kTheta) = -g * cth;
  (*a)(State::kV, State::kTheta) = -g * sth * sph;
  (*a)(State::kW, State::kTheta) = -g * sth * cph;
  (*a)(State::kV, State::kPhi) = g * cth * cph;
  (*a)(State::kW, State::kPhi) = -g * cth * sph;
  // Rotational rows: J^-1 (dM/dz - d(omega x J omega)/dz); d(omega x J omega)/domega =
  // [omega]x J - [J omega]x, zero for the air velocity.
  const Mat3d& j = inertia_;
  const Vec3d j_omega(j(0, 0) * p + j(0, 1) * q + j(0, 2) * r,
                      j(1, 0) * p + j(1, 1) * q + j(1, 2) * r,
                      j(2, 0) * p + j(2, 1) * q + j(2, 2) * r);
  double gyro[3][3];  // [omega]x J - [J omega]x
#pragma GCC unroll 3
  for (int col = 0; col < 3; ++col) {
    gyro[0][col] = q * j(2, col) - r * j(1, col);
    gyro[1][col] = r * j(0, col) - p * j(2, col);
    gyro[2][col] = p * j(1, col) - q * j(0, col);
  }
  gyro[0][1] += j_omega(2);
  gyro[0][2] -= j_omega(1);
  gyro[1][0] -= j_omega(2);
  gyro[1][2] += j_omega(0);
  gyro[2][0] += j_omega(1);
  gyro[2][1] -= j_omega(0);
  double dm_net[3][6];
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 6
    for (int col = 0; col < 6; ++col) {
      dm_net[i][col] = col < 3 ? dm(i, col) : dm(i, col) - gyro[i][col - 3];
    }
  }
  const Mat3d& ji = inertia_inv_;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 6
    for (int col = 0; col < 6; ++col) {
      (*a)(State::kP + i, State::kU + col) =
          ji(i, 0) * dm_net[0][col] + ji(i, 1) * dm_net[1][col] + ji(i, 2) * dm_net[2][col];
    }
  }
  // Euler-rate rows.
  const double inv_c = 1.0 / cth;
  (*a)(State::kPsi, State::kQ) = sph * inv_c;
  (*a)(State::kPsi, State::kR) = cph * inv_c;
  (*a)(State::kPsi, State::kTheta) = a_term * sth * inv_c * inv_c;
  (*a)(State::kPsi, State::kPhi) = b_term * inv_c;
  (*a)(State::kTheta, State::kQ) = cph;
  (*a)(State::kTheta, State::kR) = -sph;
  (*a)(State::kTheta, State::kPhi) = -a_term;
  (*a)(State::kPhi, State::kP) = 1.0;
  (*a)(State::kPhi, State::kQ) = sph * tth;
  (*a)(State::kPhi, State::kR) = cph * tth;
  (*a)(State::kPhi, State::kTheta) = a_term * inv_c * inv_c;
  (*a)(State::kPhi, State::kPhi) = b_term * tth;

  if constexpr (K > 0) {
    // Offset columns: the forces drive the translational rows, the moments the rotational rows.
    Eigen::Matrix<double, 3, K> d_force, d_moment;
    OffsetDerivatives(v_air, *aero, &d_force, &d_moment);
    b->template topRows<3>() = d_force / m;
    b->template middleRows<3>(State::kP) = inertia_inv_ * d_moment;
    b->template bottomRows<3>().setZero();  // not b->setZero(): a string store, as for A
  }
}

template <int K>
void EkfModelT<K>::Accelerometer(const StateVec& x, const Controls<double>& u, Vec3d* a, Mat36* h,
                                 AeroLinearization* aero, AccelOffsetColumns* h_offsets) const {
  LinearizeAeroAt<false>(x, u, aero);
  const double inv_m = inv_mass_;
  *a = aero->fm.force_body * inv_m;
  *h = aero->d_force * inv_m;
  if constexpr (K > 0) {
    Eigen::Matrix<double, 3, K> d_moment;
    OffsetDerivatives(x.template segment<3>(State::kU), *aero, h_offsets, &d_moment);
    *h_offsets *= inv_m;
  }
}

template <int K>
void EkfModelT<K>::GnssVelocity(const StateVec& x, const EulerTrig& t, Vec3d* v_ned, Mat3d* h_v_air,
                                Mat3d* h_euler) {
  const Vec3d v_air = x.template segment<3>(State::kU);
  *h_v_air = t.RotationNedFromBody();
  const Vec3d rv = *h_v_air * v_air;
  *v_ned = rv + x.template segment<3>(State::kWindN);
  // d(R v)/dpsi = [-(R v)_e, (R v)_n, 0]
  h_euler->col(0) = Vec3d(-rv(1), rv(0), 0.0);
  // d(R v)/dtheta
  const double lat = t.s_phi * v_air(1) + t.c_phi * v_air(2);
  const double horiz = -t.s_theta * v_air(0) + t.c_theta * lat;
  h_euler->col(1) =
      Vec3d(t.c_psi * horiz, t.s_psi * horiz, -t.c_theta * v_air(0) - t.s_theta * lat);
  // dR/dphi = [0, R_col2, -R_col1]
  h_euler->col(2) = h_v_air->col(2) * v_air(1) - h_v_air->col(1) * v_air(2);
}

template <int K>
void EkfModelT<K>::ObserveAll(const StateVec& x, const Controls<double>& u, ObsVector* z,
                              ObsJacobianOf<K>* h) const {
  h->setZero();
  const EulerTrig trig = EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi));
  Vec3d v_ned;
  Mat3d h_v, h_e;
  GnssVelocity(x, trig, &v_ned, &h_v, &h_e);
  z->segment<3>(Obs::kVn) = v_ned;
  h->template block<3, 3>(Obs::kVn, State::kU) = h_v;
  h->template block<3, 3>(Obs::kVn, State::kPsi) = h_e;
  h->template block<3, 3>(Obs::kVn, State::kWindN).setIdentity();
  z->segment<3>(Obs::kP) = x.template segment<3>(State::kP);
  h->template block<3, 3>(Obs::kP, State::kP).setIdentity();
  z->segment<3>(Obs::kPsi) = x.template segment<3>(State::kPsi);
  h->template block<3, 3>(Obs::kPsi, State::kPsi).setIdentity();
  Vec3d a;
  Mat36 h_a;
  AccelOffsetColumns h_offsets;
  AeroLinearization aero;
  Accelerometer(x, u, &a, &h_a, &aero, &h_offsets);
  z->segment<3>(Obs::kAx) = a;
  h->template block<3, 6>(Obs::kAx, State::kU) = h_a;
  if constexpr (K > 0) h->template block<3, K>(Obs::kAx, State::kOffset) = h_offsets;
  const double v = aero.fm.air.airspeed;
  (*z)(Obs::kAirspeed) = v;
  h->template block<1, 3>(Obs::kAirspeed, State::kU) =
      x.template segment<3>(State::kU).transpose() / v;
}

template <int K>
void EkfModelT<K>::EulerStep(const StateVec& x, const Controls<double>& u, double dt,
                             StateVec* x_next, StateMat* f_jac) const {
  const EulerTrig trig = EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi));
  DynamicVector f;
  DynamicMatrix a;
  OffsetColumns b;
  AeroLinearization aero;
  Process(x, u, trig, &f, &a, &aero, &b);
  *x_next = x;
  x_next->template head<State::kDynamic>() += dt * f;
  f_jac->setIdentity();
  f_jac->template topLeftCorner<State::kDynamic, State::kDynamic>() += dt * a;
  if constexpr (K > 0) f_jac->template block<State::kDynamic, K>(0, State::kOffset) = dt * b;
}

template class EkfModelT<0>;
template class EkfModelT<1>;
template class EkfModelT<2>;
template class EkfModelT<3>;
template class EkfModelT<4>;
template class EkfModelT<5>;

}  // namespace aerosens
