#include "core/estimation/ekf.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace aerosens {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Columns that can be non-zero in each row of F9 = I + dt df/dx (the dynamic block), from the
// structure of the equations of motion: the aerodynamics couple [u, v, w, p, q, r]; gravity adds
// theta and phi to the translational rows; psi_dot depends on q, r, theta, phi; theta_dot on q, r,
// phi; phi_dot on p, q, r, theta, phi; nothing depends on psi. The diagonal is always included.
struct DynamicRowPattern {
  int n;
  int cols[State::kDynamic];
};
constexpr DynamicRowPattern kTranslationalRow = {8, {0, 1, 2, 3, 4, 5, 7, 8}};
constexpr DynamicRowPattern kRotationalRow = {6, {0, 1, 2, 3, 4, 5}};
// clang-format off
constexpr DynamicRowPattern kDynamicPattern[State::kDynamic] = {
    kTranslationalRow, kTranslationalRow, kTranslationalRow,
    kRotationalRow, kRotationalRow, kRotationalRow,
    {5, {4, 5, 6, 7, 8}},  // psi
    {4, {4, 5, 7, 8}},     // theta
    {5, {3, 4, 5, 7, 8}},  // phi
};
// clang-format on

// A v for the dynamic block A = df/dx, on A's pattern (kDynamicPattern), both loops unrolled so
// that the pattern is compiled in (a general product, or a loop over the pattern at run time,
// costs several times the 56 multiply-adds).
DynamicVector MultiplyDynamic(const DynamicMatrix& a, const DynamicVector& v) {
  DynamicVector out;
#pragma GCC unroll 9
  for (int i = 0; i < State::kDynamic; ++i) {
    double sum = 0.0;
#pragma GCC unroll 9
    for (int m = 0; m < kDynamicPattern[i].n; ++m) {
      sum += a(i, kDynamicPattern[i].cols[m]) * v(kDynamicPattern[i].cols[m]);
    }
    out(i) = sum;
  }
  return out;
}

// The estimated coefficients' options in state order (State::kOffset + i).
template <int K>
std::array<OffsetCoefficientOptions, static_cast<std::size_t>(K)> OffsetStates(
    const OffsetOptions& o) {
  if (o.Count() != K) {
    throw std::invalid_argument("EkfT<" + std::to_string(K) + ">: the offset options estimate " +
                                std::to_string(o.Count()) + " coefficients");
  }
  std::array<OffsetCoefficientOptions, static_cast<std::size_t>(K)> states{};
  std::size_t n = 0;
  for (const OffsetCoefficientOptions& c : o.coefficients) {
    if (o.enabled && c.estimated) states[n++] = c;
  }
  return states;
}

template <int K>
StateVectorOf<K> ProcessDensitySquared(const EkfOptions& o, const OffsetOptions& offsets) {
  StateVectorOf<K> q;
  q.template head<State::kSize>() << o.q_air_velocity_m_s2, o.q_rate_rad_s2, o.q_attitude_rad_s,
      o.q_wind_m_s2;
  const auto states = OffsetStates<K>(offsets);
  for (int i = 0; i < K; ++i) {
    q(State::kOffset + i) = states[static_cast<std::size_t>(i)].process_noise_per_sqrt_s;
  }
  return q.cwiseProduct(q);
}

template <int K>
StateVectorOf<K> InitialSigma(const EkfOptions& o, const OffsetOptions& offsets) {
  StateVectorOf<K> sigma0;
  sigma0.template head<State::kSize>() << o.p0_air_velocity_m_s, o.p0_rate_rad_s, o.p0_attitude_rad,
      o.p0_wind_m_s;
  const auto states = OffsetStates<K>(offsets);
  for (int i = 0; i < K; ++i) {
    sigma0(State::kOffset + i) = states[static_cast<std::size_t>(i)].initial_sigma;
  }
  return sigma0;
}

EkfModelConstants WithOffsetLayout(const EkfModelConstants& constants,
                                   const OffsetOptions& offsets) {
  EkfModelConstants k = constants;
  k.offsets = OffsetLayout::Of(offsets);
  return k;
}

// The columns that can be non-zero in row i of F[D, :] = [F9, 0, dt B]: row i of kDynamicPattern,
// then for the force and moment rows the K offset columns (the only rows of B that are non-zero).
template <int K>
struct PredictColumns {
  std::array<int, State::kDynamic> n{};
  std::array<std::array<int, State::kDynamic + K>, State::kDynamic> cols{};
};
template <int K>
constexpr PredictColumns<K> MakePredictColumns() {
  PredictColumns<K> out;
  for (int i = 0; i < State::kDynamic; ++i) {
    const DynamicRowPattern& row = kDynamicPattern[i];
    int n = 0;
    for (int m = 0; m < row.n; ++m) out.cols[i][n++] = row.cols[m];
    if (i <= State::kR) {
      for (int o = 0; o < K; ++o) out.cols[i][n++] = State::kOffset + o;
    }
    out.n[i] = n;
  }
  return out;
}

template <int K>
inline constexpr PredictColumns<K> kPredictColumns = MakePredictColumns<K>();

// The weights of row I of F[D, :] in the order of kPredictColumns<K>: F9(I, c) = dt A(I, c) (+ 1 on
// the diagonal) for the dynamic columns, dt B(I, o) for the offsets. Expanded at compile time (a
// loop over the table at run time cost about ten instructions per weight).
template <int K, int I, std::size_t... M>
void PredictRowWeights(const DynamicMatrix& a, const typename EkfModelT<K>::OffsetColumns& b,
                       double dt, std::array<double, State::kDynamic + K>* w,
                       std::index_sequence<M...>) {
  constexpr const std::array<int, State::kDynamic + K>& cols = kPredictColumns<K>.cols[I];
  const auto weight = [&]<int C>() {
    if constexpr (C >= State::kDynamic) {
      return dt * b(I, C - State::kOffset);
    } else if constexpr (C == I) {
      return dt * a(I, C) + 1.0;
    } else {
      return dt * a(I, C);
    }
  };
  (((*w)[M] = weight.template operator()<cols[M]>()), ...);
}
template <int K, std::size_t... I>
void PredictWeights(const DynamicMatrix& a, const typename EkfModelT<K>::OffsetColumns& b,
                    double dt,
                    std::array<std::array<double, State::kDynamic + K>, State::kDynamic>* w,
                    std::index_sequence<I...>) {
  (PredictRowWeights<K, static_cast<int>(I)>(
       a, b, dt, &(*w)[I],
       std::make_index_sequence<static_cast<std::size_t>(kPredictColumns<K>.n[I])>{}),
   ...);
}

// Columns of the accelerometer rows: [u, v, w, p, q, r] and the offsets.
template <int K>
constexpr std::array<int, 6 + K> AccelColumns() {
  std::array<int, 6 + K> idx{};
  for (int i = 0; i < 6; ++i) idx[static_cast<std::size_t>(i)] = State::kU + i;
  for (int i = 0; i < K; ++i) idx[static_cast<std::size_t>(6 + i)] = State::kOffset + i;
  return idx;
}

// The pivots s_k and the off-diagonal c_kq (before scaling by 1 / s_q) of the L D L^T
// factorisation of the symmetric n x n block (n <= 3) whose lower triangle entry(k, q) gives: for
// a sensor's rows fused one after the other, S = H P H^T + R, s_k is row k's innovation variance
// given the rows before it and c_kq = h_k P_q h_q^T with P_q the covariance row q sees. Two
// divisions deep, so the rows' square roots do not wait on each other.
struct RowPivots {
  double s[3] = {0.0, 0.0, 0.0};
  double c[3][3] = {};
};
template <typename Entry>
RowPivots FactorRowBlock(int n, const Entry& entry) {
  RowPivots f;
  if (n > 0) f.s[0] = entry(0, 0);
  if (n > 1) {
    const double inv_s0 = 1.0 / f.s[0];
    f.c[1][0] = entry(1, 0);
    f.s[1] = entry(1, 1) - f.c[1][0] * f.c[1][0] * inv_s0;
    if (n > 2) {
      f.c[2][0] = entry(2, 0);
      f.c[2][1] = entry(2, 1) - f.c[2][0] * f.c[1][0] * inv_s0;
      f.s[2] = entry(2, 2) - f.c[2][0] * f.c[2][0] * inv_s0 - f.c[2][1] * f.c[2][1] / f.s[1];
    }
  }
  return f;
}

// Whether the symmetric N x N matrix p (column-major) is positive definite: symmetric Gaussian
// elimination (the L D L^T factorisation) of its lower triangle in a copy, which fails at the first
// pivot that is not positive (or not a number); a symmetric matrix is positive definite exactly when
// all of its pivots are. Written out because Eigen's LLT, run every pd_check_interval_steps, cost
// several times the factorisation's 650 FLOPs, and without the square roots of a Cholesky
// factorisation: one division per pivot is the whole dependency chain between pivots.
template <int N>
bool PositiveDefinite(const double* p) {
  double l[N * N];  // element (i, k) at l[k * N + i]; only i >= k is used
  std::memcpy(l, p, sizeof l);
  for (int j = 0; j < N; ++j) {
    const double* col_j = l + j * N;
    const double d = col_j[j];
    if (!(d > 0.0)) return false;
    const double inv_d = 1.0 / d;
    for (int k = j + 1; k < N; ++k) {
      const double m = col_j[k] * inv_d;
      double* col_k = l + k * N;
      for (int i = k; i < N; ++i) col_k[i] -= m * col_j[i];
    }
  }
  return true;
}

}  // namespace

const char* EkfSensorName(EkfSensor sensor) {
  switch (sensor) {
    case EkfSensor::kGnss:
      return "gnss";
    case EkfSensor::kAirspeed:
      return "airspeed";
    case EkfSensor::kRates:
      return "rates";
    case EkfSensor::kAttitude:
      return "attitude";
    case EkfSensor::kAccel:
      return "accel";
    case EkfSensor::kCount:
      break;
  }
  return "unknown";
}

template <int K>
EkfT<K>::EkfT(const EkfModelConstants& constants, const EkfOptions& options,
              const OffsetOptions& offsets)
    : model_(WithOffsetLayout(constants, offsets)),
      options_(options),
      q_density2_(ProcessDensitySquared<K>(options, offsets)),
      p0_sigma_(InitialSigma<K>(options, offsets)),
      r_gnss_(options.sigma_gnss_velocity_m_s.cwiseProduct(options.sigma_gnss_velocity_m_s)),
      r_rates_(options.sigma_rate_rad_s.cwiseProduct(options.sigma_rate_rad_s)),
      r_attitude_(options.sigma_attitude_rad.cwiseProduct(options.sigma_attitude_rad)),
      r_accel_(options.sigma_accel_m_s2.cwiseProduct(options.sigma_accel_m_s2)),
      r_airspeed_(options.sigma_airspeed_m_s * options.sigma_airspeed_m_s),
      taylor_(K > 0 && offsets.state_integration == OffsetOptions::StateIntegration::kTaylor),
      state_step_s_(K > 0 && !taylor_ ? offsets.max_prediction_step_s
                                      : options.max_prediction_step_s),
      isa_(covariance::ActiveIsa()),
      kernels_(&covariance::KernelsOf<kSize>(isa_)) {
  step_nis_.fill(kNaN);
}

template <int K>
void EkfT<K>::UseIsa(covariance::Isa isa) {
  covariance::RequireSupported(isa, "EkfT::UseIsa");
  isa_ = isa;
  kernels_ = &covariance::KernelsOf<kSize>(isa);
}

template <int K>
void EkfT<K>::Initialize(const StateVec& x0) {
  x_ = x0;
  p_ = p0_sigma_.cwiseProduct(p0_sigma_).asDiagonal();
  x_lin_ = x0;
  step_nis_.fill(kNaN);
  step_rows_.fill(0);
  skipped_rows_.fill(0);
  steps_ = 0;
  diverged_ = false;
  reason_.clear();
  if (!x_.allFinite()) Diverge("non-finite initial state");
}

template <int K>
void EkfT<K>::Diverge(const char* what) {
  if (diverged_) return;
  diverged_ = true;
  reason_ = std::string(what) + " at step " + std::to_string(steps_);
}

template <int K>
void EkfT<K>::Predict(double dt_s, const Controls<double>& u) {
  if (diverged_) return;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    Diverge("non-positive or non-finite prediction step");
    return;
  }
  // The covariance in n steps of h <= ekf.max_prediction_step_s. Within each, the state: by forward
  // Euler (the plain filter), by the series of the offsets filter's taylor, or in `substeps`
  // forward-Euler sub-steps of hs <= offsets.max_prediction_step_s (its euler). Forward Euler's
  // error in the mean is what the offsets filter's finer integration is for (docs/method.md §6.2).
  const int n = dt_s <= options_.max_prediction_step_s
                    ? 1
                    : static_cast<int>(std::ceil(dt_s / options_.max_prediction_step_s));
  const double h = dt_s / n;
  const int substeps =
      taylor_ || h <= state_step_s_ ? 1 : static_cast<int>(std::ceil(h / state_step_s_));
  const double hs = h / substeps;
  constexpr int kD = State::kDynamic;
  for (int step = 0; step < n; ++step) {
    const EulerTrig trig = EulerTrig::Of(x_(State::kPsi), x_(State::kTheta), x_(State::kPhi));
    DynamicVector f;
    DynamicMatrix a;
    typename EkfModelT<K>::OffsetColumns b;
    AeroLinearization sub_step_aero;
    model_.Process(x_, u, trig, &f, &a, step == 0 ? &prediction_aero_ : &sub_step_aero, &b);
    if (taylor_) {
      // The offsets and the controls are constant over the step, so d2x/dt2 = A f, and A (A f) is
      // the linear part of d3x/dt3.
      const DynamicVector af = MultiplyDynamic(a, f);
      const DynamicVector aaf = MultiplyDynamic(a, af);
      x_.template head<kD>() += h * f + (h * h / 2.0) * af + (h * h * h / 6.0) * aaf;
    } else {
      x_.template head<kD>() += hs * f;
    }
    const double dt = h;  // the covariance's step

    // P = F P F^T with F = [[F9, 0, dt B], [0, I, 0], [0, 0, I]] (D: dynamic, W: wind, O: offsets),
    // using the sparsity of F9 (kDynamicPattern) and of B (only the force and moment rows):
    //   T = P F[D, :]^T = P[:, D] F9^T + P[:, O] (dt B)^T  (n x 9) gives the cross blocks T[W, :]
    //   and T[O, :]; P[D, D] = F[D, :] T = F9 T[D, :] + dt B T[O, :], column i = sum_k F9(i, k)
    //   T[D, :]^T column k + sum_o dt B(i, o) T[O, :]^T column o (P is symmetric). P[W, W],
    //   P[W, O], P[O, O] are unchanged.
    // Row i of F[D, :] as (column, weight) pairs (PredictColumns): F9 = I + dt A on the pattern,
    // dt B on the offsets. Column i of T combines these columns of P; column i of P[D, D] the same
    // columns of T[D, :]^T (the wind columns are never among them).
    static constexpr PredictColumns<K> kColumns = kPredictColumns<K>;
    std::array<std::array<double, kD + K>, kD> weights;
    PredictWeights<K>(a, b, dt, &weights, std::make_index_sequence<kD>{});
    Eigen::Matrix<double, kSize, kD> t;
    for (int i = 0; i < kD; ++i) {
      kernels_->combine_columns(t.col(i).data(), p_.data(), kColumns.cols[i].data(),
                                weights[i].data(), kColumns.n[i]);
    }
    // T^T laid out with P's column numbers: columns D from T[D, :], columns O from T[O, :] (the
    // wind columns unused).
    static_assert(covariance::kHeadStride == kD);
    Eigen::Matrix<double, kD, kSize> t_transposed;
    t_transposed.template leftCols<kD>() = t.template topRows<kD>().transpose();
    if constexpr (K > 0) {
      t_transposed.template rightCols<K>() = t.template bottomRows<K>().transpose();
    }
    // P[D, D] is symmetric: column i is needed only down to row i (45 of the 81 elements, and the
    // few more that the kernel's packets round up to), then the upper triangle is mirrored, so P
    // stays exactly symmetric.
    for (int i = 0; i < kD; ++i) {
      kernels_->combine_heads(p_.col(i).data(), t_transposed.data(), i + 1, kColumns.cols[i].data(),
                              weights[i].data(), kColumns.n[i]);
    }
#pragma GCC unroll 9
    for (int i = 0; i < kD; ++i) {
#pragma GCC unroll 9
      for (int r = i + 1; r < kD; ++r) p_(r, i) = p_(i, r);
    }
    p_.template block<kSize - kD, kD>(kD, 0) = t.template bottomRows<kSize - kD>();
    p_.template block<kD, kSize - kD>(0, kD) = t.template bottomRows<kSize - kD>().transpose();

    p_.diagonal() += dt * q_density2_;
    if (options_.wind_couples_air_velocity) {
      // Wind noise n enters as dW = n, dV_b = -R^T n: Q += G Sigma G^T, G = [-R^T; 0; 0; I]
      // (the W-W block Sigma is already on the diagonal above).
      // Written out: G Sigma G^T has the blocks R^T Sigma R (u-u), -R^T Sigma (u-W) and its
      // transpose.
      const Mat3d r = trig.RotationNedFromBody();
      double rt_sigma[3][3];  // R^T Sigma
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 3
        for (int k = 0; k < 3; ++k) {
          rt_sigma[i][k] = r(k, i) * (dt * q_density2_(State::kWindN + k));
          p_(State::kU + i, State::kWindN + k) -= rt_sigma[i][k];
          p_(State::kWindN + k, State::kU + i) -= rt_sigma[i][k];
        }
      }
      // R^T Sigma R is symmetric up to rounding: its upper triangle is added to both halves, so P
      // stays exactly symmetric.
#pragma GCC unroll 3
      for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 3
        for (int j = i; j < 3; ++j) {
          const double q =
              rt_sigma[i][0] * r(0, j) + rt_sigma[i][1] * r(1, j) + rt_sigma[i][2] * r(2, j);
          p_(State::kU + i, State::kU + j) += q;
          if (j != i) p_(State::kU + j, State::kU + i) += q;
        }
      }
    }

    for (int sub = 1; sub < substeps; ++sub) {
      const EulerTrig sub_trig = EulerTrig::Of(x_(State::kPsi), x_(State::kTheta), x_(State::kPhi));
      ForcesMoments<double> fm;
      model_.Derivative(x_, u, sub_trig, &f, &fm);
      x_.template head<kD>() += hs * f;
    }
  }
}

template <int K>
void EkfT<K>::BeginUpdate(const Controls<double>& u) {
  x_lin_ = x_;
  update_controls_ = u;
  step_nis_.fill(kNaN);
  step_rows_.fill(0);
}

template <int K>
void EkfT<K>::AddNis(EkfSensor s, double nis) {
  const int i = static_cast<int>(s);
  step_nis_[i] = (step_rows_[i] == 0 ? 0.0 : step_nis_[i]) + nis;
  ++step_rows_[i];
}

template <int K>
double EkfT<K>::FuseRow(const StateVec& a, double s, double y) {
  if (!(s > 0.0) || !std::isfinite(s) || !std::isfinite(y)) {
    Diverge("non-positive or non-finite innovation variance");
    return kNaN;
  }
  // With b = a / sqrt(s) and the normalised innovation nu = y / sqrt(s): K = a / s = b / sqrt(s),
  // x += K y = b nu, P -= K a^T = b b^T, y^2 / s = nu^2. Every P_ij is updated with b_i b_j, the
  // same product as P_ji, so P stays exactly symmetric.
  const double inv_sqrt_s = 1.0 / std::sqrt(s);
  const StateVec b = a * inv_sqrt_s;
  const double nu = y * inv_sqrt_s;
  x_ += b * nu;
  kernels_->subtract_outer(p_.data(), b.data());
  return nu * nu;
}

template <int K>
template <int N>
double EkfT<K>::ScalarUpdate(const std::array<int, N>& idx, const Eigen::Matrix<double, N, 1>& h,
                             double y, double r) {
  StateVec a;
  kernels_->combine_columns(a.data(), p_.data(), idx.data(), h.data(), N);
  double hph = 0.0;
  for (int k = 0; k < N; ++k) hph += h(k) * a(idx[k]);
  return FuseRow(a, hph + r, y);
}

template <int K>
void EkfT<K>::FuseIdentityRows(EkfSensor sensor, int first, const Vec3d& z, const Vec3d& r,
                               bool wrap_first) {
  // Row j has h = e_i (i = first + j): P h^T is column i of P and h P h^T its diagonal element.
  // The rows are fused one after the other, but P is written once: the column that row j sees,
  // P e_i after the rows before it, is a_j = P e_i - sum_{k<j} b_k b_k(i), and the
  // subtract_outers kernel applies P -= b_0 b_0^T, b_1 b_1^T, ... element by element in the same
  // order, so P is as if updated after every row (one pass over P instead of three).
  int rows[3];  // the rows with a measurement
  int n = 0;
  for (int j = 0; j < 3; ++j) {
    if (std::isfinite(z(j))) {
      rows[n++] = j;
    } else {
      ++skipped_rows_[static_cast<int>(sensor)];
    }
  }
  // Their innovation variances s_k = a_k(i_k) + r_k (row k given the rows before it) from the
  // L D L^T factorisation of their block S = P[I, I] + R (FactorRowBlock): the same numbers up to
  // rounding as from the columns a_k, without a square root and a division per row in sequence.
  const RowPivots pivots = FactorRowBlock(n, [&](int k, int l) {
    const int ik = first + rows[k], il = first + rows[l];
    return k == l ? p_(ik, ik) + r(rows[k]) : p_(ik, il);
  });
  const double* s = pivots.s;
  Eigen::Matrix<double, kSize, 3> b;
  for (int k = 0; k < n; ++k) {
    const int j = rows[k];
    const int i = first + j;
    double y = z(j) - x_(i);
    if (j == 0 && wrap_first) y = WrapPi(y);
    if (!(s[k] > 0.0) || !std::isfinite(s[k]) || !std::isfinite(y)) {
      kernels_->subtract_outers(p_.data(), b.data(), k);
      Diverge("non-positive or non-finite innovation variance");
      return;
    }
    StateVec a = p_.col(i);
    for (int q = 0; q < k; ++q) a -= b.col(q) * b(i, q);
    // As in FuseRow.
    const double inv_sqrt_s = 1.0 / std::sqrt(s[k]);
    b.col(k) = a * inv_sqrt_s;
    const double nu = y * inv_sqrt_s;
    x_ += b.col(k) * nu;
    AddNis(sensor, nu * nu);
  }
  kernels_->subtract_outers(p_.data(), b.data(), n);
}

template <int K>
void EkfT<K>::FuseRates(const Vec3d& z) {
  if (diverged_) return;
  FuseIdentityRows(EkfSensor::kRates, State::kP, z, r_rates_, false);
}

template <int K>
void EkfT<K>::FuseAttitude(const Vec3d& z) {
  if (diverged_) return;
  FuseIdentityRows(EkfSensor::kAttitude, State::kPsi, z, r_attitude_, true);  // psi wrapped
}

template <int K>
void EkfT<K>::FuseAccelerometer(const Vec3d& z) {
  if (diverged_) return;
  if (!z.allFinite()) {
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(z(j))) ++skipped_rows_[static_cast<int>(EkfSensor::kAccel)];
    }
  }
  Vec3d a0;
  Mat36 h;
  typename EkfModelT<K>::AccelOffsetColumns h_offsets;
  model_.Accelerometer(x_lin_, update_controls_, &a0, &h, &update_aero_, &h_offsets);
  if (!a0.allFinite() || !h.allFinite() || !h_offsets.allFinite()) {
    Diverge("non-finite specific-force prediction");
    return;
  }
  // The rows with a measurement, fused one after the other but computed from the covariance P0
  // before the sensor, with P written once (as FuseIdentityRows does): with A_k = P0 h_k^T and the
  // factorisation of S = H P0 H^T + R over the rows (FactorRowBlock: pivots s_k, the innovation
  // variances, and c_kq), row k's column is a_k = A_k - sum_{q<k} b_q c_kq / sqrt(s_q) (b_q^T h_k^T
  // = c_kq / sqrt(s_q)) and b_k = a_k / sqrt(s_k).
  // The same update as row by row up to rounding, without the chain from each row's P update to
  // the next row's P h^T.
  static constexpr std::array<int, 6 + K> kIdx = AccelColumns<K>();
  int rows[3];
  int n = 0;
  for (int j = 0; j < 3; ++j) {
    if (std::isfinite(z(j))) rows[n++] = j;
  }
  std::array<Eigen::Matrix<double, 6 + K, 1>, 3> h_rows;
  std::array<StateVec, 3> p_h;  // A_k = P0 h_k^T
  for (int k = 0; k < n; ++k) {
    const int j = rows[k];
    if constexpr (K == 0) {
      h_rows[k] = h.row(j).transpose();
    } else {
      h_rows[k] << h.row(j).transpose(), h_offsets.row(j).transpose();
    }
    kernels_->combine_columns(p_h[k].data(), p_.data(), kIdx.data(), h_rows[k].data(), 6 + K);
  }
  const auto s_entry = [&](int k, int q) {  // (H P0 H^T + R)(k, q)
    double e = 0.0;
    for (int i = 0; i < 6 + K; ++i) e += h_rows[k](i) * p_h[q](kIdx[i]);
    return k == q ? e + r_accel_(rows[k]) : e;
  };
  const RowPivots pivots = FactorRowBlock(n, s_entry);
  const double* s = pivots.s;
  Eigen::Matrix<double, kSize, 3> b;
  double inv_sqrt_s[3];
  for (int k = 0; k < n; ++k) {
    const int j = rows[k];
    const StateVec dx = x_ - x_lin_;
    double y = z(j) - a0(j) - h.row(j).dot(dx.template head<6>());
    if constexpr (K > 0) y -= h_offsets.row(j).dot(dx.template tail<K>());
    if (!(s[k] > 0.0) || !std::isfinite(s[k]) || !std::isfinite(y)) {
      kernels_->subtract_outers(p_.data(), b.data(), k);
      Diverge("non-positive or non-finite innovation variance");
      return;
    }
    StateVec col = p_h[k];
    for (int q = 0; q < k; ++q) col -= b.col(q) * (pivots.c[k][q] * inv_sqrt_s[q]);
    // As in FuseRow.
    inv_sqrt_s[k] = 1.0 / std::sqrt(s[k]);
    b.col(k) = col * inv_sqrt_s[k];
    const double nu = y * inv_sqrt_s[k];
    x_ += b.col(k) * nu;
    AddNis(EkfSensor::kAccel, nu * nu);
  }
  kernels_->subtract_outers(p_.data(), b.data(), n);
}

template <int K>
void EkfT<K>::FuseAirspeed(double z) {
  if (diverged_) return;
  if (!std::isfinite(z)) {
    ++skipped_rows_[static_cast<int>(EkfSensor::kAirspeed)];
    return;
  }
  const Vec3d v_lin = x_lin_.template head<3>();
  const double v0 = v_lin.norm();
  const Vec3d h = v_lin / v0;
  const double y = z - v0 - h.dot((x_ - x_lin_).template head<3>());
  const double nis = ScalarUpdate<3>({State::kU, State::kV, State::kW}, h, y, r_airspeed_);
  if (diverged_) return;
  AddNis(EkfSensor::kAirspeed, nis);
}

template <int K>
void EkfT<K>::FuseGnss(const Vec3d& z) {
  if (diverged_) return;
  const EulerTrig trig =
      EulerTrig::Of(x_lin_(State::kPsi), x_lin_(State::kTheta), x_lin_(State::kPhi));
  Vec3d v0;
  Mat3d h_v, h_e;
  EkfModelT<K>::GnssVelocity(x_lin_, trig, &v0, &h_v, &h_e);
  for (int j = 0; j < 3; ++j) {
    if (!std::isfinite(z(j))) {
      ++skipped_rows_[static_cast<int>(EkfSensor::kGnss)];
      continue;
    }
    const StateVec dx = x_ - x_lin_;
    const double y = z(j) - v0(j) - h_v.row(j).dot(dx.template segment<3>(State::kU)) -
                     h_e.row(j).dot(dx.template segment<3>(State::kPsi)) - dx(State::kWindN + j);
    Eigen::Matrix<double, 7, 1> h;
    h << h_v.row(j).transpose(), h_e.row(j).transpose(), 1.0;
    const std::array<int, 7> idx = {State::kU,     State::kV,   State::kW,        State::kPsi,
                                    State::kTheta, State::kPhi, State::kWindN + j};
    const double nis = ScalarUpdate<7>(idx, h, y, r_gnss_(j));
    if (diverged_) return;
    AddNis(EkfSensor::kGnss, nis);
  }
}

template <int K>
bool EkfT<K>::EndStep() {
  if (diverged_) return false;
  ++steps_;
  // P needs no symmetrisation: Predict and every row update keep it exactly symmetric.
  x_(State::kPsi) = WrapPi(x_(State::kPsi));
  if (!x_.allFinite()) {
    Diverge("non-finite state");
    return false;
  }
  for (int i = 0; i < kSize; ++i) {
    if (!(p_(i, i) > 0.0) || !std::isfinite(p_(i, i))) {
      Diverge("covariance lost positive definiteness (non-positive or non-finite variance)");
      return false;
    }
  }
  if (steps_ % options_.pd_check_interval_steps == 0) {
    if (!p_.allFinite()) {
      Diverge("non-finite covariance");
      return false;
    }
    if (!PositiveDefinite<kSize>(p_.data())) {
      Diverge("covariance lost positive definiteness (a pivot of its factorisation)");
      return false;
    }
  }
  return true;
}

template class EkfT<0>;
template class EkfT<1>;
template class EkfT<2>;
template class EkfT<3>;
template class EkfT<4>;
template class EkfT<5>;

}  // namespace aerosens
