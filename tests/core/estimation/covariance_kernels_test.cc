// The covariance kernels of the EKF (core/estimation/covariance_kernels.h): each kernel of each
// build against a plain scalar loop written here (the same IEEE operations in the same order, so
// equality is exact), for every size N = 12 .. 17 (packet tails of 0 to 3 elements); then the
// whole filter run with the generic and the avx2 builds, whose estimates must be bit-identical.
#include "core/estimation/covariance_kernels.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/estimation/estimator_options.h"
#include "core/estimation/run_estimators.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace aerosens::covariance {
namespace {

std::vector<double> RandomValues(std::mt19937_64* rng, int n) {
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = d(*rng);
  return v;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The builds this processor can run (generic always).
std::vector<Isa> Builds() {
  std::vector<Isa> builds = {Isa::kGeneric};
  if (IsaSupported(Isa::kAvx2)) builds.push_back(Isa::kAvx2);
  return builds;
}

template <int N>
void CheckKernels() {
  std::mt19937_64 rng(N);
  for (Isa isa : Builds()) {
    SCOPED_TRACE(std::string(IsaName(isa)) + ", N = " + std::to_string(N));
    const Kernels<N>& k = KernelsOf<N>(isa);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> p0 = RandomValues(&rng, N * N);
      const std::vector<double> b = RandomValues(&rng, 3 * N);

      std::vector<double> p = p0, expected = p0;
      k.subtract_outer(p.data(), b.data());
      for (int c = 0; c < N; ++c) {
        for (int r = 0; r < N; ++r) expected[c * N + r] = p0[c * N + r] - b[r] * b[c];
      }
      EXPECT_TRUE(SameBits(p, expected)) << "subtract_outer";

      for (int m = 0; m <= 3; ++m) {
        p = p0;
        k.subtract_outers(p.data(), b.data(), m);
        for (int c = 0; c < N; ++c) {
          for (int r = 0; r < N; ++r) {
            double e = p0[c * N + r];
            for (int j = 0; j < m; ++j) e = e - b[j * N + r] * b[j * N + c];
            expected[c * N + r] = e;
          }
        }
        EXPECT_TRUE(SameBits(p, expected)) << "subtract_outers, m = " << m;
      }

      std::uniform_int_distribution<int> column(0, N - 1);
      std::uniform_int_distribution<int> terms(1, N);
      const int count = terms(rng);
      std::vector<int> idx(static_cast<std::size_t>(count));
      for (int& i : idx) i = column(rng);
      const std::vector<double> w = RandomValues(&rng, count);
      std::vector<double> out(N, 0.0), sum(N, 0.0);
      k.combine_columns(out.data(), p0.data(), idx.data(), w.data(), count);
      for (int r = 0; r < N; ++r) {
        double s = p0[idx[0] * N + r] * w[0];
        for (int j = 1; j < count; ++j) s = s + p0[idx[j] * N + r] * w[j];
        sum[r] = s;
      }
      EXPECT_TRUE(SameBits(out, sum)) << "combine_columns, " << count << " columns";
    }
  }
}

TEST(CovarianceKernels, EveryBuildMatchesPlainLoopsBitForBit) {
  CheckKernels<12>();
  CheckKernels<13>();
  CheckKernels<14>();
  CheckKernels<15>();
  CheckKernels<16>();
  CheckKernels<17>();
}

TEST(CovarianceKernels, ANameAndSupportForEachBuild) {
  EXPECT_STREQ(IsaName(Isa::kGeneric), "generic");
  EXPECT_STREQ(IsaName(Isa::kAvx2), "avx2");
  EXPECT_TRUE(IsaSupported(Isa::kGeneric));
  const Isa before = ActiveIsa();
  if (IsaSupported(Isa::kAvx2)) {
    SetIsa(Isa::kAvx2);
    EXPECT_EQ(ActiveIsa(), Isa::kAvx2);
  } else {
    EXPECT_THROW(SetIsa(Isa::kAvx2), std::invalid_argument);
  }
  SetIsa(Isa::kGeneric);
  EXPECT_EQ(ActiveIsa(), Isa::kGeneric);
  SetIsa(before);
}

void ExpectSameSeries(const EstimateSeries& a, const EstimateSeries& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_GT(a.t.size(), 1000u);
  EXPECT_TRUE(SameBits(a.t, b.t));
  EXPECT_TRUE(SameBits(a.wn, b.wn));
  EXPECT_TRUE(SameBits(a.we, b.we));
  EXPECT_TRUE(SameBits(a.wd, b.wd));
  EXPECT_TRUE(SameBits(a.airspeed, b.airspeed));
  EXPECT_TRUE(SameBits(a.alpha, b.alpha));
  EXPECT_TRUE(SameBits(a.beta, b.beta));
}

void ExpectSameDiagnostics(const EkfDiagnostics& a, const EkfDiagnostics& b,
                           const std::string& what) {
  SCOPED_TRACE(what);
  using Series = std::vector<double> EkfDiagnostics::*;
  for (Series member : {&EkfDiagnostics::u, &EkfDiagnostics::q, &EkfDiagnostics::theta,
                        &EkfDiagnostics::sigma_wn, &EkfDiagnostics::sigma_wd}) {
    EXPECT_TRUE(SameBits(a.*member, b.*member));
  }
  for (int s = 0; s < kNumEkfSensors; ++s) {
    EXPECT_TRUE(SameBits(a.nis[static_cast<std::size_t>(s)], b.nis[static_cast<std::size_t>(s)]))
        << EkfSensorName(static_cast<EkfSensor>(s));
  }
}

// The plain filter (N = 12) and the offsets filter with all five offsets (N = 17: a packet tail of
// one element in the avx2 build, of one in the generic) over the 90 s steady flight with each build.
TEST(CovarianceKernels, TheFilterGivesTheSameEstimatesBitForBitWithEitherBuild) {
  if (!IsaSupported(Isa::kAvx2)) {
    // Only one build exists on this processor; the kernel test above covers it.
    EXPECT_THROW(SetIsa(Isa::kAvx2), std::invalid_argument);
    return;
  }
  const Scenario scenario =
      LoadScenario(std::string(AEROSENS_SOURCE_DIR) + "/configs/scenarios/steady.yaml");
  const FlightLog log = Simulate(scenario, 1);
  EstimatorOptions options;
  if (!scenario.estimator_config.empty()) {
    options = LoadEstimatorOptions(scenario.estimator_config);
  }
  for (auto& c : options.offsets.coefficients) {
    c.estimated = true;
    if (!(c.process_noise_per_sqrt_s > 0.0)) c.process_noise_per_sqrt_s = 1e-5;
  }
  const Isa before = ActiveIsa();
  SetIsa(Isa::kGeneric);
  const Estimates generic = RunEstimators(log, scenario.truth_aircraft, options);
  SetIsa(Isa::kAvx2);
  const Estimates avx2 = RunEstimators(log, scenario.truth_aircraft, options);
  SetIsa(before);
  ExpectSameSeries(generic.ekf, avx2.ekf, "ekf");
  ExpectSameSeries(generic.ekf_offsets, avx2.ekf_offsets, "ekf_offsets");
  ExpectSameDiagnostics(generic.ekf_diagnostics, avx2.ekf_diagnostics, "ekf");
  ExpectSameDiagnostics(generic.ekf_offsets_diagnostics, avx2.ekf_offsets_diagnostics,
                        "ekf_offsets");
  ASSERT_EQ(generic.offsets.size(), 5u);
  for (std::size_t i = 0; i < generic.offsets.size(); ++i) {
    EXPECT_TRUE(SameBits(generic.offsets[i].value, avx2.offsets[i].value))
        << generic.offsets[i].name;
    EXPECT_TRUE(SameBits(generic.offsets[i].sigma, avx2.offsets[i].sigma))
        << generic.offsets[i].name;
  }
}

}  // namespace
}  // namespace aerosens::covariance
