#include "core/estimation/ekf_model.h"

#include <ceres/jet.h>

#include <cmath>

namespace aerosens {
namespace {

// [a]x, the cross-product matrix: [a]x b = a x b.
Mat3d Skew(const Vec3d& a) {
  Mat3d s;
  s << 0.0, -a(2), a(1), a(2), 0.0, -a(0), -a(1), a(0), 0.0;
  return s;
}

// Partial derivatives of the six coefficients of EvaluateCoefficients (aero_model.h) with respect
// to y = [alpha, beta, V, p, q, r] (columns), rows [CL, CD, CC, Cl, Cm, Cn]. The controls enter the
// coefficients additively, so they do not appear.
Eigen::Matrix<double, 6, 6> CoefficientPartials(const Aircraft& ac,
                                                const ModelParameters<double>& c,
                                                const AirData<double>& air, const Vec3d& omega) {
  enum { kA = 0, kB, kVel, kP, kQ, kR };
  const double v = air.airspeed;
  const double bv = ac.span_m / (2.0 * v);
  const double cv = ac.chord_m / (2.0 * v);
  const double p_hat = omega(0) * bv;
  const double q_hat = omega(1) * cv;
  const double r_hat = omega(2) * bv;
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Zero();
  // CL = CL0 + CLalpha alpha + CLq q_hat + CLde delta_e
  d(0, kA) = c[kCLalpha];
  d(0, kQ) = c[kCLq] * cv;
  d(0, kVel) = -c[kCLq] * q_hat / v;
  // CD = CD0 + CDalpha alpha + CDalpha2 alpha^2 + CDde delta_e [+ CDbeta beta + CDbeta2 beta^2 +
  // ...]
  d(1, kA) = c[kCDalpha] + 2.0 * c[kCDalpha2] * air.alpha;
  if (ac.form == ModelForm::kQuadratic) d(1, kB) = c[kCDbeta] + 2.0 * c[kCDbeta2] * air.beta;
  // Lateral coefficients: X0 + Xbeta beta + Xp p_hat + Xr r_hat + Xda delta_a
  const int lateral_rows[3] = {2, 3, 5};
  const int lateral_params[3][3] = {
      {kCYbeta, kCYp, kCYr}, {kClbeta, kClp, kClr}, {kCnbeta, kCnp, kCnr}};
  for (int i = 0; i < 3; ++i) {
    const int row = lateral_rows[i];
    const double xp = c[lateral_params[i][1]];
    const double xr = c[lateral_params[i][2]];
    d(row, kB) = c[lateral_params[i][0]];
    d(row, kP) = xp * bv;
    d(row, kR) = xr * bv;
    d(row, kVel) = -(xp * p_hat + xr * r_hat) / v;
  }
  // Cm = Cm0 + Cmalpha alpha + Cmq q_hat + Cmde delta_e
  d(4, kA) = c[kCmalpha];
  d(4, kQ) = c[kCmq] * cv;
  d(4, kVel) = -c[kCmq] * q_hat / v;
  return d;
}

}  // namespace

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

EkfModel::EkfModel(const EkfModelConstants& constants)
    : k_(constants), inertia_(constants.mass.inertia), inertia_inv_(constants.mass.inertia_inv) {}

void EkfModel::LinearizeAero(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                             AeroLinearization* out) const {
  const Aircraft& ac = k_.aircraft;
  const double rho = k_.rho_kg_m3;
  out->fm = ComputeForcesMoments(ac, ac.params, v_air_body, omega, u, rho);
  const ForcesMoments<double>& fm = out->fm;

  // Air data and its derivatives with respect to V_b, without trigonometric calls:
  // cos(alpha) = u / |(u, w)|, sin(alpha) = w / |(u, w)|, cos(beta) = |(u, w)| / V, sin(beta) = v /
  // V.
  const double uu = v_air_body(0), vv = v_air_body(1), ww = v_air_body(2);
  const double v = fm.air.airspeed;
  const double uw2 = uu * uu + ww * ww;
  const double uw = std::sqrt(uw2);
  const double ca = uu / uw, sa = ww / uw, cb = uw / v, sb = vv / v;
  const Eigen::RowVector3d d_airspeed = v_air_body.transpose() / v;
  const Eigen::RowVector3d d_alpha(-ww / uw2, 0.0, uu / uw2);
  const Eigen::RowVector3d d_beta = Eigen::RowVector3d(-uu * vv, uw2, -vv * ww) / (v * v * uw);

  // Chain: coefficient partials in (alpha, beta, V, p, q, r), then to (u, v, w, p, q, r).
  const Eigen::Matrix<double, 6, 6> dc_dy = CoefficientPartials(ac, ac.params, fm.air, omega);
  Eigen::Matrix<double, 6, 6> dc_dz;  // rows CL, CD, CC, Cl, Cm, Cn
  dc_dz.leftCols<3>().noalias() =
      dc_dy.col(0) * d_alpha + dc_dy.col(1) * d_beta + dc_dy.col(2) * d_airspeed;
  dc_dz.rightCols<3>() = dc_dy.rightCols<3>();

  const double qbar_s = 0.5 * rho * v * v * ac.wing_area_m2;
  Eigen::Matrix<double, 1, 6> d_qbar_s = Eigen::Matrix<double, 1, 6>::Zero();
  d_qbar_s.head<3>() = rho * ac.wing_area_m2 * v_air_body.transpose();

  const Vec3d f_wind(-qbar_s * fm.coef.CD, qbar_s * fm.coef.CC, -qbar_s * fm.coef.CL);
  Mat36 d_f_wind;
  d_f_wind.row(0) = -(d_qbar_s * fm.coef.CD + qbar_s * dc_dz.row(1));
  d_f_wind.row(1) = d_qbar_s * fm.coef.CC + qbar_s * dc_dz.row(2);
  d_f_wind.row(2) = -(d_qbar_s * fm.coef.CL + qbar_s * dc_dz.row(0));

  Mat3d r_bw, dr_da, dr_db;
  r_bw << ca * cb, -ca * sb, -sa, sb, cb, 0.0, sa * cb, -sa * sb, ca;
  dr_da << -sa * cb, sa * sb, -ca, 0.0, 0.0, 0.0, ca * cb, -ca * sb, -sa;
  dr_db << -ca * sb, -ca * cb, 0.0, cb, -sb, 0.0, -sa * sb, -sa * cb, 0.0;

  out->d_force = r_bw * d_f_wind;
  out->d_force.leftCols<3>() += (dr_da * f_wind) * d_alpha + (dr_db * f_wind) * d_beta;

  // Thrust depends on the airspeed (aerosonde model) and the throttle.
  using Jet1 = ceres::Jet<double, 1>;
  ModelParameters<Jet1> thrust_params;
  thrust_params[kTp] = Jet1(ac.params[kTp]);
  const Jet1 thrust = Thrust(ac, thrust_params, Jet1(v, 0), Jet1(u.delta_p), Jet1(rho));
  out->d_force.block<1, 3>(0, 0) += thrust.v(0) * d_airspeed;

  const Vec3d lever(ac.span_m, ac.chord_m, ac.span_m);
  const Vec3d c_moment(fm.coef.Cl, fm.coef.Cm, fm.coef.Cn);
  out->d_moment = lever.cwiseProduct(c_moment) * d_qbar_s;
  out->d_moment.row(0) += qbar_s * ac.span_m * dc_dz.row(3);
  out->d_moment.row(1) += qbar_s * ac.chord_m * dc_dz.row(4);
  out->d_moment.row(2) += qbar_s * ac.span_m * dc_dz.row(5);
}

void EkfModel::Process(const StateVector& x, const Controls<double>& u, const EulerTrig& trig,
                       Eigen::Matrix<double, State::kDynamic, 1>* f, DynamicMatrix* a,
                       AeroLinearization* aero) const {
  const Vec3d v_air = x.segment<3>(State::kU);
  const Vec3d omega = x.segment<3>(State::kP);
  LinearizeAero(v_air, omega, u, aero);
  const double g = k_.gravity_m_s2;
  const double sth = trig.s_theta, cth = trig.c_theta, sph = trig.s_phi, cph = trig.c_phi;
  const double tth = sth / cth;
  const Vec3d gravity_body(-g * sth, g * cth * sph, g * cth * cph);  // = GravityBody(theta, phi, g)

  const double m = k_.mass.mass_kg;
  f->segment<3>(State::kU) =
      TranslationalAcceleration(k_.mass, v_air, omega, aero->fm.force_body, gravity_body);
  f->segment<3>(State::kP) = AngularAcceleration(k_.mass, omega, aero->fm.moment_body);
  const double p = omega(0), q = omega(1), r = omega(2);
  const double a_term = sph * q + cph * r;  // enters psi_dot and phi_dot
  const double b_term = cph * q - sph * r;  // = theta_dot
  (*f)(State::kPsi) = a_term / cth;         // = EulerRates(theta, phi, omega)
  (*f)(State::kTheta) = b_term;
  (*f)(State::kPhi) = p + a_term * tth;

  a->setZero();
  // Translational rows.
  a->block<3, 3>(State::kU, State::kU) = aero->d_force.leftCols<3>() / m - Skew(omega);
  a->block<3, 3>(State::kU, State::kP) = aero->d_force.rightCols<3>() / m + Skew(v_air);
  (*a)(State::kU, State::kTheta) = -g * cth;
  (*a)(State::kV, State::kTheta) = -g * sth * sph;
  (*a)(State::kW, State::kTheta) = -g * sth * cph;
  (*a)(State::kV, State::kPhi) = g * cth * cph;
  (*a)(State::kW, State::kPhi) = -g * cth * sph;
  // Rotational rows: J^-1 (dM - ([omega]x J - [J omega]x)).
  a->block<3, 3>(State::kP, State::kU) = inertia_inv_ * aero->d_moment.leftCols<3>();
  a->block<3, 3>(State::kP, State::kP) =
      inertia_inv_ *
      (aero->d_moment.rightCols<3>() - Skew(omega) * inertia_ + Skew(inertia_ * omega));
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
}

void EkfModel::Accelerometer(const StateVector& x, const Controls<double>& u, Vec3d* a, Mat36* h,
                             AeroLinearization* aero) const {
  LinearizeAero(x.segment<3>(State::kU), x.segment<3>(State::kP), u, aero);
  const double inv_m = 1.0 / k_.mass.mass_kg;
  *a = aero->fm.force_body * inv_m;
  *h = aero->d_force * inv_m;
}

void EkfModel::GnssVelocity(const StateVector& x, const EulerTrig& t, Vec3d* v_ned, Mat3d* h_v_air,
                            Mat3d* h_euler) {
  const Vec3d v_air = x.segment<3>(State::kU);
  *h_v_air = t.RotationNedFromBody();
  const Vec3d rv = *h_v_air * v_air;
  *v_ned = rv + x.segment<3>(State::kWindN);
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

void EkfModel::ObserveAll(const StateVector& x, const Controls<double>& u, ObsVector* z,
                          ObsJacobian* h) const {
  h->setZero();
  const EulerTrig trig = EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi));
  Vec3d v_ned;
  Mat3d h_v, h_e;
  GnssVelocity(x, trig, &v_ned, &h_v, &h_e);
  z->segment<3>(Obs::kVn) = v_ned;
  h->block<3, 3>(Obs::kVn, State::kU) = h_v;
  h->block<3, 3>(Obs::kVn, State::kPsi) = h_e;
  h->block<3, 3>(Obs::kVn, State::kWindN).setIdentity();
  z->segment<3>(Obs::kP) = x.segment<3>(State::kP);
  h->block<3, 3>(Obs::kP, State::kP).setIdentity();
  z->segment<3>(Obs::kPsi) = x.segment<3>(State::kPsi);
  h->block<3, 3>(Obs::kPsi, State::kPsi).setIdentity();
  Vec3d a;
  Mat36 h_a;
  AeroLinearization aero;
  Accelerometer(x, u, &a, &h_a, &aero);
  z->segment<3>(Obs::kAx) = a;
  h->block<3, 6>(Obs::kAx, State::kU) = h_a;
  const double v = aero.fm.air.airspeed;
  (*z)(Obs::kAirspeed) = v;
  h->block<1, 3>(Obs::kAirspeed, State::kU) = x.segment<3>(State::kU).transpose() / v;
}

void EkfModel::EulerStep(const StateVector& x, const Controls<double>& u, double dt,
                         StateVector* x_next, StateMatrix* f_jac) const {
  const EulerTrig trig = EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi));
  Eigen::Matrix<double, State::kDynamic, 1> f;
  DynamicMatrix a;
  AeroLinearization aero;
  Process(x, u, trig, &f, &a, &aero);
  *x_next = x;
  x_next->head<State::kDynamic>() += dt * f;
  f_jac->setIdentity();
  f_jac->topLeftCorner<State::kDynamic, State::kDynamic>() += dt * a;
}

}  // namespace aerosens
