#include "core/estimation/ekf_model.h"

#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>
#include <string>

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
    : k_(constants), inertia_(constants.mass.inertia), inertia_inv_(constants.mass.inertia_inv) {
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
  const Aircraft& ac = k_.aircraft;
  const double rho = k_.rho_kg_m3;
  out->fm = ComputeForcesMoments(ac, c, v_air_body, omega, u, rho);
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
  const Eigen::Matrix<double, 6, 6> dc_dy = CoefficientPartials(ac, c, fm.air, omega);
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

  const Mat3d r_bw = RotationBodyFromWindCosSin(ca, sa, cb, sb);
  Mat3d dr_da, dr_db;
  dr_da << -sa * cb, sa * sb, -ca, 0.0, 0.0, 0.0, ca * cb, -ca * sb, -sa;
  dr_db << -ca * sb, -ca * cb, 0.0, cb, -sb, 0.0, -sa * sb, -sa * cb, 0.0;

  out->d_force = r_bw * d_f_wind;
  out->d_force.leftCols<3>() += (dr_da * f_wind) * d_alpha + (dr_db * f_wind) * d_beta;

  // Thrust depends on the airspeed (aerosonde model) and the throttle.
  using Jet1 = ceres::Jet<double, 1>;
  ModelParameters<Jet1> thrust_params;
  thrust_params[kTp] = Jet1(c[kTp]);
  const Jet1 thrust = Thrust(ac, thrust_params, Jet1(v, 0), Jet1(u.delta_p), Jet1(rho));
  out->d_force.block<1, 3>(0, 0) += thrust.v(0) * d_airspeed;

  const Vec3d lever(ac.span_m, ac.chord_m, ac.span_m);
  const Vec3d c_moment(fm.coef.Cl, fm.coef.Cm, fm.coef.Cn);
  out->d_moment = lever.cwiseProduct(c_moment) * d_qbar_s;
  out->d_moment.row(0) += qbar_s * ac.span_m * dc_dz.row(3);
  out->d_moment.row(1) += qbar_s * ac.chord_m * dc_dz.row(4);
  out->d_moment.row(2) += qbar_s * ac.span_m * dc_dz.row(5);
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
    const double ca = uu / uw, sa = ww / uw, cb = uw / v, sb = vv / v;
    const double qbar_s = 0.5 * k_.rho_kg_m3 * v * v * ac.wing_area_m2;
    const Vec3d wind_x = v_air_body / v;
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
void EkfModelT<K>::LinearizeAeroAt(const StateVec& x, const Controls<double>& u,
                                   AeroLinearization* aero) const {
  const Vec3d v_air = x.template segment<3>(State::kU);
  const Vec3d omega = x.template segment<3>(State::kP);
  if constexpr (K == 0) {
    LinearizeAero(v_air, omega, u, aero);
  } else {
    ModelParameters<double> c;
    LinearizeAero(v_air, omega, u, Parameters(x, &c), aero);
  }
}

template <int K>
void EkfModelT<K>::Process(const StateVec& x, const Controls<double>& u, const EulerTrig& trig,
                           DynamicVector* f, DynamicMatrix* a, AeroLinearization* aero,
                           OffsetColumns* b) const {
  const Vec3d v_air = x.template segment<3>(State::kU);
  const Vec3d omega = x.template segment<3>(State::kP);
  LinearizeAeroAt(x, u, aero);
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

  if constexpr (K > 0) {
    // Offset columns: the forces drive the translational rows, the moments the rotational rows.
    Eigen::Matrix<double, 3, K> d_force, d_moment;
    OffsetDerivatives(v_air, *aero, &d_force, &d_moment);
    b->setZero();
    b->template topRows<3>() = d_force / m;
    b->template middleRows<3>(State::kP) = inertia_inv_ * d_moment;
  }
}

template <int K>
void EkfModelT<K>::Accelerometer(const StateVec& x, const Controls<double>& u, Vec3d* a, Mat36* h,
                                 AeroLinearization* aero, AccelOffsetColumns* h_offsets) const {
  LinearizeAeroAt(x, u, aero);
  const double inv_m = 1.0 / k_.mass.mass_kg;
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
