// Dryden turbulence against independent references: the published low-altitude length scales and
// intensities (MIL-F-8785C), the variance sigma^2, the Dryden correlation functions at coarse
// steps (exact discretisation), and a Welch estimate of the sample PSD against |H(j omega)|^2
// written here from the transfer functions.
#include "core/wind/dryden.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/config/config_node.h"

namespace aerosens {
namespace {

constexpr double kPiTest = 3.14159265358979323846;
constexpr double kKnot = 1852.0 / 3600.0;   // m/s
constexpr double kLightW20 = 15.0 * kKnot;  // MIL-F-8785C "light": W20 = 15 kt
constexpr double kAirspeed = 16.8;          // m/s (docs/method.md §4)
constexpr double kAltitude = 50.0;          // m

DrydenOptions Light(DrydenSpec spec = DrydenSpec::kMilF8785C) {
  DrydenOptions o;
  o.spec = spec;
  o.w20_m_s = kLightW20;
  return o;
}

// |H(j omega)|^2 of the Dryden shaping filters, evaluated from the complex transfer functions.
double HuSquared(double sigma, double length, double v, double omega) {
  const std::complex<double> s(0.0, omega);
  const std::complex<double> h =
      sigma * std::sqrt(2.0 * length / (kPiTest * v)) / (1.0 + (length / v) * s);
  return std::norm(h);
}
// MIL-F-8785C transverse form; MIL-HDBK-1797 uses the same with 2 L inside and sqrt(2 L / (pi V))
// in front.
double HTransverseSquared(double sigma, double length, double v, double omega) {
  const std::complex<double> s(0.0, omega);
  const std::complex<double> h = sigma * std::sqrt(length / (kPiTest * v)) *
                                 (1.0 + std::sqrt(3.0) * (length / v) * s) /
                                 std::pow(1.0 + (length / v) * s, 2);
  return std::norm(h);
}
double H1797TransverseSquared(double sigma, double length, double v, double omega) {
  const std::complex<double> s(0.0, omega);
  const std::complex<double> h = sigma * std::sqrt(2.0 * length / (kPiTest * v)) *
                                 (1.0 + 2.0 * std::sqrt(3.0) * (length / v) * s) /
                                 std::pow(1.0 + 2.0 * (length / v) * s, 2);
  return std::norm(h);
}

std::vector<Vec3d> Generate(const DrydenOptions& o, double dt, std::int64_t n, std::uint64_t seed,
                            double airspeed = kAirspeed, double altitude = kAltitude) {
  DrydenTurbulence d(o, airspeed, altitude, dt, seed);
  std::vector<Vec3d> out(static_cast<std::size_t>(n));
  for (auto& g : out) g = d.Step();
  return out;
}

double Variance(const std::vector<Vec3d>& x, int c) {
  double sum = 0.0, sum2 = 0.0;
  for (const auto& g : x) {
    sum += g[c];
    sum2 += g[c] * g[c];
  }
  const double n = static_cast<double>(x.size());
  return sum2 / n - (sum / n) * (sum / n);
}

double LagCorrelation(const std::vector<Vec3d>& x, int c) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) num += x[k][c] * x[k + 1][c];
  for (const auto& g : x) den += g[c] * g[c];
  return num / den;
}

TEST(Dryden, LowAltitudeParametersMatchPublishedValues) {
  const DrydenParameters p = ComputeDrydenParameters(Light(), kAltitude);
  EXPECT_NEAR(p.length_u_m, 202.3, 0.05);
  EXPECT_NEAR(p.length_v_m, 202.3, 0.05);
  EXPECT_NEAR(p.length_w_m, 50.0, 1e-12);
  EXPECT_NEAR(p.sigma_w_m_s, 0.772, 0.0005);
  // 1.229 is quoted to three digits (0.772 / 0.6276 = 1.2296): allow one unit in the last digit.
  EXPECT_NEAR(p.sigma_u_m_s, 1.229, 0.001);
  EXPECT_NEAR(p.sigma_v_m_s, 1.229, 0.001);

  // Moderate: W20 = 30 kt, sigma_w = 0.1 W20 (intensities scale linearly with W20).
  DrydenOptions moderate = Light();
  moderate.w20_m_s = 30.0 * kKnot;
  EXPECT_NEAR(ComputeDrydenParameters(moderate, kAltitude).sigma_w_m_s, 1.5433, 0.0001);

  const DrydenParameters q = ComputeDrydenParameters(Light(DrydenSpec::kMilHdbk1797), kAltitude);
  EXPECT_NEAR(q.length_u_m, 202.3, 0.05);
  EXPECT_NEAR(q.length_v_m, q.length_u_m / 2.0, 1e-12);
  EXPECT_NEAR(q.length_w_m, kAltitude / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(q.sigma_u_m_s, p.sigma_u_m_s);
  EXPECT_DOUBLE_EQ(q.sigma_w_m_s, p.sigma_w_m_s);
}

TEST(Dryden, DirectValuesOverrideAltitudeFormulas) {
  DrydenOptions o;
  o.sigma_u_m_s = 0.3;
  o.sigma_v_m_s = 0.2;
  o.sigma_w_m_s = 0.1;
  o.length_u_m = 500.0;
  o.length_v_m = 400.0;
  o.length_w_m = 300.0;
  // Out of the low-altitude range: fine when nothing is derived from altitude.
  const DrydenParameters p = ComputeDrydenParameters(o, 2000.0);
  EXPECT_EQ(p.sigma_u_m_s, 0.3);
  EXPECT_EQ(p.sigma_v_m_s, 0.2);
  EXPECT_EQ(p.sigma_w_m_s, 0.1);
  EXPECT_EQ(p.length_u_m, 500.0);
  EXPECT_EQ(p.length_v_m, 400.0);
  EXPECT_EQ(p.length_w_m, 300.0);
  EXPECT_THROW(ComputeDrydenParameters(DrydenOptions{}, 2000.0), InputError);
  EXPECT_THROW(ComputeDrydenParameters(DrydenOptions{}, 1.0), InputError);
  DrydenOptions partial;
  partial.sigma_u_m_s = 0.3;
  EXPECT_THROW(ComputeDrydenParameters(partial, kAltitude), InputError);
  EXPECT_THROW(DrydenTurbulence(DrydenOptions{}, 0.0, kAltitude, 0.01, 1), InputError);
  EXPECT_THROW(DrydenTurbulence(DrydenOptions{}, kAirspeed, kAltitude, 0.0, 1), InputError);
}

TEST(Dryden, PsdFunctionsAreTheTransferFunctionMagnitudes) {
  const DrydenTurbulence d(Light(), kAirspeed, kAltitude, 0.01, 1);
  const DrydenTurbulence d1797(Light(DrydenSpec::kMilHdbk1797), kAirspeed, kAltitude, 0.01, 1);
  const DrydenParameters& p = d.parameters();
  const DrydenParameters& q = d1797.parameters();
  for (double omega : {0.0, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 60.0}) {
    const double hu = HuSquared(p.sigma_u_m_s, p.length_u_m, kAirspeed, omega);
    const double hv = HTransverseSquared(p.sigma_v_m_s, p.length_v_m, kAirspeed, omega);
    const double hw = HTransverseSquared(p.sigma_w_m_s, p.length_w_m, kAirspeed, omega);
    EXPECT_NEAR(d.Psd(0, omega), hu, 1e-12 * hu);
    EXPECT_NEAR(d.Psd(1, omega), hv, 1e-12 * hv);
    EXPECT_NEAR(d.Psd(2, omega), hw, 1e-12 * hw);
    // 1797 with its halved scales gives the 8785C spectra at the same altitude.
    EXPECT_NEAR(d1797.Psd(1, omega),
                H1797TransverseSquared(q.sigma_v_m_s, q.length_v_m, kAirspeed, omega), 1e-12 * hv);
    EXPECT_NEAR(d1797.Psd(2, omega),
                H1797TransverseSquared(q.sigma_w_m_s, q.length_w_m, kAirspeed, omega), 1e-12 * hw);
    EXPECT_NEAR(d1797.Psd(1, omega), hv, 1e-9 * hv);
    EXPECT_NEAR(d1797.Psd(2, omega), hw, 1e-9 * hw);
  }
  // The one-sided PSD integrates to sigma^2 (midpoint rule in x = atan(omega L / V)).
  for (int axis = 0; axis < 3; ++axis) {
    const double length = axis == 0 ? p.length_u_m : (axis == 1 ? p.length_v_m : p.length_w_m);
    double integral = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * (kPiTest / 2.0) / n;
      const double omega = std::tan(x) * kAirspeed / length;
      const double domega_dx = kAirspeed / length / (std::cos(x) * std::cos(x));
      integral += d.Psd(axis, omega) * domega_dx * (kPiTest / 2.0) / n;
    }
    EXPECT_NEAR(integral, std::pow(d.Sigma(axis), 2), 1e-6) << "axis " << axis;
  }
}

// Over T = 50000 s (4000 correlation times of u) the relative standard error of the sample variance
// is about sqrt(2 L_u / (V T)) = 2.2%; 10% is a 4.5-sigma bound. The coarse-step run checks that
// the exact discretisation keeps sigma^2 at any dt.
TEST(Dryden, SampleVarianceIsSigmaSquaredForBothSpecsAndAnyStep) {
  struct Case {
    DrydenSpec spec;
    double dt;
    std::int64_t n;
  };
  for (const Case& c :
       {Case{DrydenSpec::kMilF8785C, 0.02, 2500000}, Case{DrydenSpec::kMilHdbk1797, 0.02, 2500000},
        Case{DrydenSpec::kMilF8785C, 2.0, 300000}}) {
    const DrydenOptions o = Light(c.spec);
    const std::vector<Vec3d> x = Generate(o, c.dt, c.n, 11);
    const DrydenParameters p = ComputeDrydenParameters(o, kAltitude);
    const double sigma[3] = {p.sigma_u_m_s, p.sigma_v_m_s, p.sigma_w_m_s};
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(Variance(x, axis), sigma[axis] * sigma[axis], 0.10 * sigma[axis] * sigma[axis])
          << DrydenSpecName(c.spec) << " dt " << c.dt << " axis " << axis;
    }
  }
}

// The Dryden correlation functions (Hoblit, Gust Loads on Aircraft, 1988): longitudinal
// R(xi) = sigma^2 exp(-xi / L), transverse R(xi) = sigma^2 exp(-xi / L) (1 - xi / (2 L)), xi = V
// tau. At steps of several seconds a first-order-accurate discretisation would miss these badly.
TEST(Dryden, LagCorrelationAtCoarseStepsMatchesDrydenCorrelationFunctions) {
  const DrydenOptions o = Light();
  const DrydenParameters p = ComputeDrydenParameters(o, kAltitude);
  const double dt = 4.0;
  const std::vector<Vec3d> x = Generate(o, dt, 400000, 5);
  const double xi_u = kAirspeed * dt / p.length_u_m;
  const double xi_v = kAirspeed * dt / p.length_v_m;
  const double xi_w = kAirspeed * dt / p.length_w_m;
  EXPECT_NEAR(LagCorrelation(x, 0), std::exp(-xi_u), 0.01);
  EXPECT_NEAR(LagCorrelation(x, 1), std::exp(-xi_v) * (1.0 - xi_v / 2.0), 0.01);
  EXPECT_NEAR(LagCorrelation(x, 2), std::exp(-xi_w) * (1.0 - xi_w / 2.0), 0.01);
}

// ---- Welch PSD ----

void Fft(std::vector<std::complex<double>>* data) {
  std::vector<std::complex<double>>& a = *data;
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * kPiTest / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

// One-sided PSD per rad/s at bins k = 0..n/2 (frequency k / (n dt) Hz): Hann window, 50% overlap.
std::vector<double> WelchPsd(const std::vector<Vec3d>& x, int axis, std::size_t n, double dt,
                             int* segments) {
  std::vector<double> window(n);
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    window[i] =
        0.5 - 0.5 * std::cos(2.0 * kPiTest * static_cast<double>(i) / static_cast<double>(n));
    window_power += window[i] * window[i];
  }
  std::vector<double> psd(n / 2 + 1, 0.0);
  std::vector<std::complex<double>> buffer(n);
  int count = 0;
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2, ++count) {
    for (std::size_t i = 0; i < n; ++i) buffer[i] = window[i] * x[start + i][axis];
    Fft(&buffer);
    for (std::size_t k = 0; k <= n / 2; ++k) psd[k] += std::norm(buffer[k]);
  }
  for (double& v : psd) v *= 2.0 * dt / (window_power * count) / (2.0 * kPiTest);
  *segments = count;
  return psd;
}

// Compares band averages of the Welch estimate with band averages of |H(j omega)|^2 over 0.02..2 Hz
// (two decades, five log-spaced bands per decade). The reference includes the aliased copies
// sum_m |H(j (omega + m 2 pi / dt))|^2, the exact spectrum of the sampled process (at dt = 0.05 s
// they add about 2% at 2 Hz). Tolerance per band: 4 standard errors plus 2% for window leakage. The
// standard error of a Welch average of K Hann segments with 50% overlap is sqrt(1.056 / K) per bin
// (Welch, 1967); averaging n_b adjacent bins, whose Hann periodograms are correlated (|rho|^2 = 4/9
// for neighbours, 1/36 for the next), divides the variance by n_b / 1.94.
void CheckWelchAgainstReference(const std::vector<Vec3d>& x, int axis, double dt,
                                double (*h_squared)(double, double, double, double), double sigma,
                                double length, const std::string& label) {
  const std::size_t n = 8192;
  int segments = 0;
  const std::vector<double> psd = WelchPsd(x, axis, n, dt, &segments);
  const double df = 1.0 / (static_cast<double>(n) * dt);
  const double omega_s = 2.0 * kPiTest / dt;
  const double f_low = 0.02;
  const int bands = 10;
  for (int b = 0; b < bands; ++b) {
    const double f0 = f_low * std::pow(10.0, b / 5.0);
    const double f1 = f_low * std::pow(10.0, (b + 1) / 5.0);
    double estimate = 0.0, reference = 0.0;
    int bins = 0;
    for (std::size_t k = 1; k < n / 2; ++k) {
      const double f = static_cast<double>(k) * df;
      if (f < f0 || f >= f1) continue;
      const double omega = 2.0 * kPiTest * f;
      double ref = 0.0;
      for (int m = -2000; m <= 2000; ++m)
        ref += h_squared(sigma, length, kAirspeed, omega + m * omega_s);
      estimate += psd[k];
      reference += ref;
      ++bins;
    }
    ASSERT_GE(bins, 4);
    const double standard_error = std::sqrt(1.056 / segments) * std::sqrt(1.94 / bins);
    const double tolerance = 0.02 + 4.0 * standard_error;
    EXPECT_NEAR(estimate / reference, 1.0, tolerance)
        << label << " band " << f0 << ".." << f1 << " Hz, " << bins << " bins, tolerance "
        << tolerance;
  }
}

TEST(Dryden, SamplePsdMatchesTransferFunctions8785C) {
  const DrydenOptions o = Light();
  const DrydenParameters p = ComputeDrydenParameters(o, kAltitude);
  const double dt = 0.05;
  const std::vector<Vec3d> x = Generate(o, dt, 4096 * 301, 21);  // 300 segments of 409.6 s
  CheckWelchAgainstReference(x, 0, dt, HuSquared, p.sigma_u_m_s, p.length_u_m, "8785C u");
  CheckWelchAgainstReference(x, 1, dt, HTransverseSquared, p.sigma_v_m_s, p.length_v_m, "8785C v");
  CheckWelchAgainstReference(x, 2, dt, HTransverseSquared, p.sigma_w_m_s, p.length_w_m, "8785C w");
}

TEST(Dryden, SamplePsdMatchesTransferFunction1797Vertical) {
  const DrydenOptions o = Light(DrydenSpec::kMilHdbk1797);
  const DrydenParameters p = ComputeDrydenParameters(o, kAltitude);
  const double dt = 0.05;
  const std::vector<Vec3d> x = Generate(o, dt, 4096 * 301, 22);
  CheckWelchAgainstReference(x, 2, dt, H1797TransverseSquared, p.sigma_w_m_s, p.length_w_m,
                             "1797 w");
}

TEST(Dryden, DefaultIntensityReproducesStudyDisturbance) {
  // Study (docs/method.md §5): mean absolute gust about 0.5 m/s, peaks rarely above 1 m/s, at 16.8 m/s,
  // 50 m.
  const DrydenOptions o;
  const double dt = 0.01;
  const int seeds = 40;
  const int steps = 9000;  // 90 s
  double mean_sum = 0.0;
  std::int64_t above = 0;
  for (int s = 0; s < seeds; ++s) {
    DrydenTurbulence d(o, kAirspeed, kAltitude, dt, 100 + s);
    double sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double magnitude = d.Step().norm();
      sum += magnitude;
      above += magnitude > 1.0 ? 1 : 0;
    }
    mean_sum += sum / steps;
  }
  EXPECT_NEAR(mean_sum / seeds, 0.5, 0.05);
  EXPECT_LT(static_cast<double>(above) / (seeds * steps), 0.05);
}

TEST(Dryden, DeterministicPerSeedAndIndependentStreams) {
  const DrydenOptions o = Light();
  const std::vector<Vec3d> a = Generate(o, 0.01, 2000, 42);
  const std::vector<Vec3d> b = Generate(o, 0.01, 2000, 42);
  const std::vector<Vec3d> c = Generate(o, 0.01, 2000, 43);
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(a[k][i], b[k][i]);
      differ += a[k][i] != c[k][i] ? 1 : 0;
    }
  }
  EXPECT_EQ(differ, 3 * static_cast<int>(a.size()));

  // One stream per component: silencing v leaves u and w bit-identical.
  DrydenOptions quiet_v;
  const DrydenParameters p = ComputeDrydenParameters(o, kAltitude);
  quiet_v.sigma_u_m_s = p.sigma_u_m_s;
  quiet_v.sigma_v_m_s = 0.0;
  quiet_v.sigma_w_m_s = p.sigma_w_m_s;
  const std::vector<Vec3d> q = Generate(quiet_v, 0.01, 2000, 42);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(q[k][0], a[k][0]);
    EXPECT_EQ(q[k][1], 0.0);
    EXPECT_EQ(q[k][2], a[k][2]);
  }
}

TEST(Dryden, DisabledGivesZeroGusts) {
  DrydenOptions o;
  o.enabled = false;
  DrydenTurbulence d(o, kAirspeed, 5000.0, 0.01, 1);  // altitude is not checked when disabled
  for (int k = 0; k < 100; ++k) EXPECT_EQ(d.Step(), Vec3d::Zero());
}

DrydenOptions Parse(const std::string& yaml) {
  return ParseDrydenOptions(ConfigNode::LoadString(yaml, "turbulence.yaml"));
}
std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Dryden, ParsesOptions) {
  const DrydenOptions d = Parse("enabled: true\n");
  EXPECT_TRUE(d.enabled);
  EXPECT_EQ(d.spec, DrydenSpec::kMilF8785C);
  EXPECT_EQ(d.w20_m_s, kDefaultDrydenW20MetresPerSecond);
  EXPECT_FALSE(d.sigma_u_m_s.has_value());

  const DrydenOptions o = Parse(
      "enabled: false\nspec: mil_hdbk_1797\nsigma_u_m_s: 0.4\nsigma_v_m_s: 0.3\nsigma_w_m_s: 0\n"
      "length_u_m: 200\nlength_v_m: 100\nlength_w_m: 25\n");
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.spec, DrydenSpec::kMilHdbk1797);
  EXPECT_EQ(*o.sigma_u_m_s, 0.4);
  EXPECT_EQ(*o.sigma_v_m_s, 0.3);
  EXPECT_EQ(*o.sigma_w_m_s, 0.0);
  EXPECT_EQ(*o.length_u_m, 200.0);
  EXPECT_EQ(*o.length_v_m, 100.0);
  EXPECT_EQ(*o.length_w_m, 25.0);
  EXPECT_EQ(Parse("w20_m_s: 7.5\n").w20_m_s, 7.5);
}

TEST(Dryden, ConfigErrorsNameFileLineAndKey) {
  const std::string unknown = ParseError("w20_m_s: 2\nsigma_u: 0.3\n");
  EXPECT_NE(unknown.find("sigma_u"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("turbulence.yaml"), std::string::npos) << unknown;
  const std::string bad_type = ParseError("enabled: true\nw20_m_s: strong\n");
  EXPECT_NE(bad_type.find("turbulence.yaml:2"), std::string::npos) << bad_type;
  EXPECT_NE(bad_type.find("w20_m_s"), std::string::npos) << bad_type;
  EXPECT_NE(ParseError("enabled: maybe\n").find("enabled"), std::string::npos);
  EXPECT_NE(ParseError("spec: von_karman\n").find("von_karman"), std::string::npos);
  EXPECT_NE(ParseError("w20_m_s: -1\n").find("w20_m_s"), std::string::npos);
  EXPECT_NE(ParseError("sigma_u_m_s: 1\nsigma_v_m_s: 1\n").find("sigma_w_m_s"), std::string::npos);
  EXPECT_NE(
      ParseError("w20_m_s: 3\nsigma_u_m_s: 1\nsigma_v_m_s: 1\nsigma_w_m_s: 1\n").find("not both"),
      std::string::npos);
  EXPECT_NE(ParseError("length_u_m: 100\n").find("length_v_m"), std::string::npos);
  EXPECT_NE(ParseError("length_u_m: 0\nlength_v_m: 1\nlength_w_m: 1\n").find("length_u_m"),
            std::string::npos);
  // One validator for the file and for options set in code (a sweep factor on the turbulence).
  EXPECT_EQ(ParseError("enabled: true\nlength_u_m: 100\nlength_v_m: -5\nlength_w_m: 50\n"),
            "turbulence.yaml:3: key 'length_v_m': value -5 must be > 0");
  DrydenOptions o;
  o.sigma_u_m_s = o.sigma_v_m_s = o.sigma_w_m_s = 1.0;
  o.sigma_w_m_s = -0.5;
  try {
    DrydenTurbulence(o, 16.8, 50.0, 0.001, 1);
    ADD_FAILURE() << "a negative sigma accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "wind.turbulence: sigma_w_m_s: value -0.5 must be >= 0");
  }
}

}  // namespace
}  // namespace aerosens
