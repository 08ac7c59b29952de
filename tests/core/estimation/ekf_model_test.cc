// The EKF's fast model path against its templated definition (the shared simulator equations), and
// its hand-derived Jacobians against central finite differences of that definition (relative error
// < 1e-6) and against exact jets (ceres::Jet through the shared templates), for the 12 states and
// for the coefficient-offset states.
#include "core/estimation/ekf_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/aircraft/aircraft.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

// A state away from every symmetry: sideslip, rates on all axes, bank, pitch and yaw.
StateVector TestState(int variant) {
  StateVector x;
  if (variant == 0) {
    x << 16.5, 0.8, 1.1, 0.12, -0.07, 0.09, 0.6, 0.08, -0.25, 4.0, 5.5, -0.9;
  } else if (variant == 1) {
    x << 21.0, -1.7, -0.6, -0.3, 0.15, -0.2, -2.9, -0.2, 0.5, -3.0, 1.0, 0.7;
  } else {
    x << 12.0, 0.1, 2.5, 0.02, 0.3, -0.05, 3.0, 0.35, 0.9, 0.5, -6.0, -1.5;
  }
  return x;
}

Controls<double> TestControls(int variant) {
  if (variant == 0) return Controls<double>{0.02, -0.04, 0.45};
  if (variant == 1) return Controls<double>{-0.05, 0.03, 0.8};
  return Controls<double>{0.01, 0.08, 0.2};
}

// max_ij |a_ij - b_ij| / max(|b|_max, 1e-3) over the matrix: the relative error of a Jacobian.
template <typename A, typename B>
double RelativeError(const A& a, const B& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-3);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

// Per-entry check: |a - b| <= tol * max(|b|, floor), reported with the entry.
template <typename A, typename B>
void ExpectEntriesClose(const A& a, const B& b, double tol, double floor, const std::string& what) {
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < a.cols(); ++j) {
      EXPECT_LE(std::abs(a(i, j) - b(i, j)), tol * std::max(std::abs(b(i, j)), floor))
          << what << " (" << i << "," << j << "): " << a(i, j) << " vs " << b(i, j);
    }
  }
}

class EkfModelTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    aircraft_ = LoadAircraft(Config("aircraft/" + GetParam()));
    constants_ = EkfModelConstants(aircraft_, 1.2);
  }
  using Jet = ceres::Jet<double, State::kSize>;
  // x as jets seeded with the identity: the derivatives of anything computed from it are its
  // gradients with respect to the state.
  static StateVectorT<Jet> Jets(const StateVector& x) {
    StateVectorT<Jet> xj;
    for (int i = 0; i < State::kSize; ++i) xj(i) = Jet(x(i), i);
    return xj;
  }
  Aircraft aircraft_;
  EkfModelConstants constants_;
};

TEST_P(EkfModelTest, ValuesMatchTheTemplatedDefinition) {
  const EkfModel model(constants_);
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    const StateVector f_ref = ProcessDerivative<double>(constants_, x, u);
    const ObsVector z_ref = Observation<double>(constants_, x, u);
    StateVector x_next;
    StateMatrix f_jac;
    const double dt = 0.01;
    model.EulerStep(x, u, dt, &x_next, &f_jac);
    for (int i = 0; i < State::kSize; ++i) {
      EXPECT_NEAR(x_next(i), x(i) + dt * f_ref(i), 1e-13 * (1.0 + std::abs(x(i)))) << "state " << i;
    }
    ObsVector z;
    ObsJacobian h;
    model.ObserveAll(x, u, &z, &h);
    for (int i = 0; i < Obs::kSize; ++i) {
      EXPECT_NEAR(z(i), z_ref(i), 1e-12 * (1.0 + std::abs(z_ref(i)))) << "observation " << i;
    }
  }
}

TEST_P(EkfModelTest, CachedTrigonometryMatchesSharedKinematics) {
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const EulerTrig t = EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi));
    const Mat3d r = RotationNedFromBody(x(State::kPsi), x(State::kTheta), x(State::kPhi));
    EXPECT_LT((t.RotationNedFromBody() - r).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST_P(EkfModelTest, ProcessJacobianMatchesCentralDifferences) {
  const EkfModel model(constants_);
  const double dt = 0.01;
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    StateVector x_next;
    StateMatrix f_jac;
    model.EulerStep(x, u, dt, &x_next, &f_jac);
    // Central differences of the definition x + dt f(x), through the shared templates.
    StateMatrix fd;
    for (int j = 0; j < State::kSize; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(x(j)));
      StateVector xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const StateVector gp = xp + dt * ProcessDerivative<double>(constants_, xp, u);
      const StateVector gm = xm + dt * ProcessDerivative<double>(constants_, xm, u);
      fd.col(j) = (gp - gm) / (2.0 * h);
    }
    EXPECT_LT(RelativeError(f_jac, fd), 1e-6) << "variant " << v;
    // The df/dx part alone, entry by entry against central differences of f, so that entries too
    // small to show in F = I + dt df/dx are checked as well.
    const StateMatrix a = (f_jac - StateMatrix::Identity()) / dt;
    StateMatrix a_fd;
    for (int j = 0; j < State::kSize; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(x(j)));
      StateVector xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      a_fd.col(j) = (ProcessDerivative<double>(constants_, xp, u) -
                     ProcessDerivative<double>(constants_, xm, u)) /
                    (2.0 * h);
    }
    ExpectEntriesClose(a, a_fd, 1e-6, 1e-2, "df/dx variant " + std::to_string(v));
  }
}

TEST_P(EkfModelTest, ObservationJacobianMatchesCentralDifferences) {
  const EkfModel model(constants_);
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    ObsVector z;
    ObsJacobian h;
    model.ObserveAll(x, u, &z, &h);
    ObsJacobian fd;
    for (int j = 0; j < State::kSize; ++j) {
      const double step = 1e-5 * std::max(1.0, std::abs(x(j)));
      StateVector xp = x, xm = x;
      xp(j) += step;
      xm(j) -= step;
      fd.col(j) =
          (Observation<double>(constants_, xp, u) - Observation<double>(constants_, xm, u)) /
          (2.0 * step);
    }
    EXPECT_LT(RelativeError(h, fd), 1e-6) << "variant " << v;
    ExpectEntriesClose(h, fd, 1e-6, 1e-2, "dh/dx variant " + std::to_string(v));
  }
}

TEST_P(EkfModelTest, JacobiansMatchJetsThroughTheSharedTemplates) {
  const EkfModel model(constants_);
  const double dt = 0.01;
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    const StateVectorT<Jet> xj = Jets(x);
    const StateVectorT<Jet> fj = ProcessDerivative<Jet>(constants_, xj, u);
    const ObsVectorT<Jet> zj = Observation<Jet>(constants_, xj, u);
    StateMatrix f_exact = StateMatrix::Identity();
    ObsJacobian h_exact;
    for (int i = 0; i < State::kSize; ++i) f_exact.row(i) += dt * fj(i).v.transpose();
    for (int i = 0; i < Obs::kSize; ++i) h_exact.row(i) = zj(i).v.transpose();
    StateVector x_next;
    StateMatrix f_jac;
    model.EulerStep(x, u, dt, &x_next, &f_jac);
    ObsVector z;
    ObsJacobian h;
    model.ObserveAll(x, u, &z, &h);
    ExpectEntriesClose(f_jac, f_exact, 1e-11, 1e-6, "F vs jet");
    ExpectEntriesClose(h, h_exact, 1e-11, 1e-6, "H vs jet");
  }
}

// Process writes every entry of A = df/dx itself (it does not clear the matrix first): from a
// matrix of NaNs it gives the jets' derivative everywhere, the structural zeros exactly zero.
TEST_P(EkfModelTest, ProcessWritesEveryEntryOfTheJacobian) {
  const EkfModel model(constants_);
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    const StateVectorT<Jet> fj = ProcessDerivative<Jet>(constants_, Jets(x), u);
    DynamicVector f;
    DynamicMatrix a = DynamicMatrix::Constant(std::numeric_limits<double>::quiet_NaN());
    EkfModel::OffsetColumns b;
    AeroLinearization aero;
    model.Process(x, u, EulerTrig::Of(x(State::kPsi), x(State::kTheta), x(State::kPhi)), &f, &a,
                  &aero, &b);
    ASSERT_TRUE(a.allFinite()) << "variant " << v << "\n" << a;
    for (int i = 0; i < State::kDynamic; ++i) {
      for (int j = 0; j < State::kDynamic; ++j) {
        const double exact = fj(i).v(j);
        if (exact == 0.0) {
          EXPECT_EQ(a(i, j), 0.0) << "A(" << i << ", " << j << ") variant " << v;
        } else {
          EXPECT_NEAR(a(i, j), exact, 1e-11 * (1.0 + std::abs(exact)))
              << "A(" << i << ", " << j << ") variant " << v;
        }
      }
    }
  }
}

// The accelerometer's linearisation leaves out the moments, which the specific force does not
// need: its forces and their Jacobian are the full linearisation's, bit for bit, its d_moment NaN.
TEST_P(EkfModelTest, AccelerometerLinearisesTheForcesOnly) {
  const EkfModel model(constants_);
  for (int v = 0; v < 3; ++v) {
    const StateVector x = TestState(v);
    const Controls<double> u = TestControls(v);
    AeroLinearization full, accel;
    model.LinearizeAero(x.segment<3>(State::kU), x.segment<3>(State::kP), u, &full);
    Vec3d a;
    Mat36 h;
    model.Accelerometer(x, u, &a, &h, &accel);
    EXPECT_EQ(accel.fm.force_body, full.fm.force_body) << "variant " << v;
    EXPECT_EQ(accel.d_force, full.d_force) << "variant " << v;
    EXPECT_TRUE(accel.d_moment.array().isNaN().all()) << "variant " << v;
    EXPECT_TRUE(full.d_moment.allFinite()) << "variant " << v;
  }
}

// The offset states: the fast path's values and its new columns of F and H (and the columns of the
// dynamic states, which the offsets change through the coefficients) against the templated
// definition, central differences and jets. All five offsets (K = 5, canonical order) and a subset
// in its own order (K = 2: CLalpha, CYbeta, whose columns depend on alpha and beta).
OffsetOptions Offsets(std::initializer_list<int> indices) {
  OffsetOptions o;
  for (auto& c : o.coefficients) c = OffsetCoefficientOptions{};
  for (int i : indices) o.coefficients[static_cast<std::size_t>(i)] = {true, 1e-4, 0.1};
  return o;
}

template <int K>
StateVectorOf<K> OffsetTestState(int variant) {
  const double offsets[5] = {0.03, -0.004, 0.35, -0.012, 0.06};
  StateVectorOf<K> x;
  x.template head<State::kSize>() = TestState(variant);
  for (int i = 0; i < K; ++i) x(State::kOffset + i) = (variant == 1 ? -1.0 : 1.0) * offsets[i];
  return x;
}

template <int K>
void CheckOffsetModel(const EkfModelConstants& base, const OffsetOptions& options) {
  using StateVec = StateVectorOf<K>;
  using StateMat = StateMatrixOf<K>;
  constexpr int kN = State::kSize + K;
  EkfModelConstants constants = base;
  constants.offsets = OffsetLayout::Of(options);
  ASSERT_EQ(constants.offsets.count, K);
  const EkfModelT<K> model(constants);
  const double dt = 0.01;
  for (int v = 0; v < 3; ++v) {
    const StateVec x = OffsetTestState<K>(v);
    const Controls<double> u = TestControls(v);
    const std::string where = "K " + std::to_string(K) + " variant " + std::to_string(v);
    // Values against the definition.
    const StateVec f_ref = ProcessDerivative<double>(constants, x, u);
    const ObsVector z_ref = Observation<double>(constants, x, u);
    StateVec x_next;
    StateMat f_jac;
    model.EulerStep(x, u, dt, &x_next, &f_jac);
    for (int i = 0; i < kN; ++i) {
      EXPECT_NEAR(x_next(i), x(i) + dt * f_ref(i), 1e-13 * (1.0 + std::abs(x(i))))
          << where << " state " << i;
    }
    ObsVector z;
    ObsJacobianOf<K> h;
    model.ObserveAll(x, u, &z, &h);
    for (int i = 0; i < Obs::kSize; ++i) {
      EXPECT_NEAR(z(i), z_ref(i), 1e-12 * (1.0 + std::abs(z_ref(i)))) << where << " obs " << i;
    }
    // Central differences of f and h over every state, offsets included.
    StateMat a_fd;
    ObsJacobianOf<K> h_fd;
    for (int j = 0; j < kN; ++j) {
      const double step = 1e-5 * std::max(1.0, std::abs(x(j)));
      StateVec xp = x, xm = x;
      xp(j) += step;
      xm(j) -= step;
      a_fd.col(j) = (ProcessDerivative<double>(constants, xp, u) -
                     ProcessDerivative<double>(constants, xm, u)) /
                    (2.0 * step);
      h_fd.col(j) =
          (Observation<double>(constants, xp, u) - Observation<double>(constants, xm, u)) /
          (2.0 * step);
    }
    const StateMat a = (f_jac - StateMat::Identity()) / dt;
    ExpectEntriesClose(a, a_fd, 1e-6, 1e-2, "df/dx " + where);
    ExpectEntriesClose(h, h_fd, 1e-6, 1e-2, "dh/dx " + where);
    // The offset columns are not trivially zero: each offset moves the forces or moments.
    for (int o = 0; o < K; ++o) {
      EXPECT_GT(a.col(State::kOffset + o).norm(), 1e-3) << where << " offset " << o;
    }
    // Exact jets through the shared templates.
    using Jet = ceres::Jet<double, kN>;
    Eigen::Matrix<Jet, kN, 1> xj;
    for (int i = 0; i < kN; ++i) xj(i) = Jet(x(i), i);
    const Eigen::Matrix<Jet, kN, 1> fj = ProcessDerivative<Jet>(constants, xj, u);
    const ObsVectorT<Jet> zj = Observation<Jet>(constants, xj, u);
    StateMat f_exact = StateMat::Identity();
    ObsJacobianOf<K> h_exact;
    for (int i = 0; i < kN; ++i) f_exact.row(i) += dt * fj(i).v.transpose();
    for (int i = 0; i < Obs::kSize; ++i) h_exact.row(i) = zj(i).v.transpose();
    ExpectEntriesClose(f_jac, f_exact, 1e-11, 1e-6, "F vs jet " + where);
    ExpectEntriesClose(h, h_exact, 1e-11, 1e-6, "H vs jet " + where);
  }
}

TEST_P(EkfModelTest, OffsetColumnsMatchDefinitionDifferencesAndJets) {
  CheckOffsetModel<5>(constants_, Offsets({0, 1, 2, 3, 4}));
  CheckOffsetModel<2>(constants_, Offsets({2, 4}));  // CLalpha, CYbeta
  CheckOffsetModel<1>(constants_, Offsets({3}));     // Cm0
}

// With every offset zero, the offsets model is the plain model: the same values and the same
// dynamic block, bit for bit.
TEST_P(EkfModelTest, ZeroOffsetsGiveThePlainModel) {
  EkfModelConstants with_offsets = constants_;
  with_offsets.offsets = OffsetLayout::Of(Offsets({0, 1, 2, 3, 4}));
  const EkfModelT<5> offsets_model(with_offsets);
  const EkfModel plain(constants_);
  for (int v = 0; v < 3; ++v) {
    StateVectorOf<5> x = StateVectorOf<5>::Zero();
    x.head<State::kSize>() = TestState(v);
    const Controls<double> u = TestControls(v);
    StateVectorOf<5> x5;
    StateMatrixOf<5> f5;
    offsets_model.EulerStep(x, u, 0.01, &x5, &f5);
    StateVector x0;
    StateMatrix f0;
    plain.EulerStep(x.head<State::kSize>(), u, 0.01, &x0, &f0);
    EXPECT_EQ(x5.head<State::kSize>(), x0);
    EXPECT_EQ((f5.topLeftCorner<State::kSize, State::kSize>()), f0);
    ObsVector z5, z0;
    ObsJacobianOf<5> h5;
    ObsJacobian h0;
    offsets_model.ObserveAll(x, u, &z5, &h5);
    plain.ObserveAll(x.head<State::kSize>(), u, &z0, &h0);
    EXPECT_EQ(z5, z0);
    EXPECT_EQ((h5.leftCols<State::kSize>()), h0);
  }
}

TEST(EkfModelOffsets, LayoutFollowsTheCanonicalOrderAndMustMatchK) {
  const OffsetLayout layout = OffsetLayout::Of(Offsets({4, 1}));
  ASSERT_EQ(layout.count, 2);
  EXPECT_EQ(layout.param[0], kCD0);
  EXPECT_EQ(layout.param[1], kCYbeta);
  OffsetOptions disabled = Offsets({0, 1});
  disabled.enabled = false;
  EXPECT_EQ(OffsetLayout::Of(disabled).count, 0);
  EkfModelConstants constants(LoadAircraft(Config("aircraft/study_flying_wing.yaml")), 1.2);
  constants.offsets = layout;
  EXPECT_THROW(EkfModelT<3>{constants}, std::invalid_argument);
  EXPECT_THROW(EkfModel{constants}, std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Aircraft, EkfModelTest,
                         ::testing::Values("study_flying_wing.yaml", "skywalker_x8.yaml"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace aerosens
