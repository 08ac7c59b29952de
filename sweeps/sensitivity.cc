#include "sweeps/sensitivity.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.h"
#include "core/math/random.h"
#include "sweeps/distributions.h"

namespace aerosens::sweeps {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? kNaN : s / static_cast<double>(v.size());
}

double SampleSd(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Linear-interpolation percentile (q in [0, 1]) of a sorted vector.
double Percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double w = pos - static_cast<double>(lo);
  return sorted[lo] * (1.0 - w) + sorted[hi] * w;
}

struct Interval {
  double half_width, low, high;
};

Interval BootstrapInterval(std::vector<double> estimates, double confidence) {
  if (estimates.empty()) return {kNaN, kNaN, kNaN};
  const double z = NormalQuantile(0.5 * (1.0 + confidence));
  const double half = z * SampleSd(estimates);
  std::sort(estimates.begin(), estimates.end());
  return {half, Percentile(estimates, 0.5 * (1.0 - confidence)),
          Percentile(estimates, 0.5 * (1.0 + confidence))};
}

std::size_t Draw(Rng* rng, std::size_t n) {
  return static_cast<std::size_t>(rng->Uniform() * static_cast<double>(n)) % n;
}

}  // namespace

SampleSummary Summarize(const std::vector<double>& values, double confidence) {
  SampleSummary s;
  s.n = static_cast<int>(values.size());
  s.mean = Mean(values);
  s.sd = SampleSd(values);
  if (values.size() >= 2) {
    const double t =
        StudentTQuantile(0.5 * (1.0 + confidence), static_cast<double>(values.size() - 1));
    const double half = t * s.sd / std::sqrt(static_cast<double>(values.size()));
    s.ci_low = s.mean - half;
    s.ci_high = s.mean + half;
  } else {
    s.ci_low = s.ci_high = kNaN;
  }
  return s;
}

std::vector<std::vector<double>> MorrisElementaryEffects(
    const std::vector<PointTag>& tags, const std::vector<std::vector<double>>& values,
    const std::vector<double>& y, int num_factors, double delta) {
  if (tags.size() != values.size() || y.size() != values.size()) {
    throw JobError("MorrisElementaryEffects: tags, values and outputs differ in length");
  }
  std::vector<std::vector<double>> effects(static_cast<std::size_t>(num_factors));
  for (std::size_t k = 1; k < tags.size(); ++k) {
    const PointTag& tag = tags[k];
    if (tag.block != "morris" || tag.step == 0 || tag.factor < 0 || tag.factor >= num_factors)
      continue;
    const PointTag& prev = tags[k - 1];
    if (prev.block != "morris" || prev.row != tag.row || prev.step != tag.step - 1) continue;
    if (!std::isfinite(y[k]) || !std::isfinite(y[k - 1])) continue;
    const auto f = static_cast<std::size_t>(tag.factor);
    const double dv = values[k][f] - values[k - 1][f];
    const double step = dv >= 0 ? delta : -delta;
    effects[f].push_back((y[k] - y[k - 1]) / step);
  }
  return effects;
}

MorrisIndices MorrisFromEffects(const std::vector<double>& effects, int bootstrap_samples,
                                double confidence, std::uint64_t seed) {
  MorrisIndices m;
  m.num_effects = static_cast<int>(effects.size());
  std::vector<double> abs_effects(effects.size());
  for (std::size_t i = 0; i < effects.size(); ++i) abs_effects[i] = std::fabs(effects[i]);
  m.mu = Mean(effects);
  m.mu_star = Mean(abs_effects);
  m.sigma = SampleSd(effects);
  m.mu_star_conf = kNaN;
  if (effects.size() >= 2 && bootstrap_samples > 0) {
    Rng rng(seed, "analysis.morris.bootstrap");
    std::vector<double> estimates(static_cast<std::size_t>(bootstrap_samples));
    for (double& e : estimates) {
      double s = 0;
      for (std::size_t k = 0; k < abs_effects.size(); ++k)
        s += abs_effects[Draw(&rng, abs_effects.size())];
      e = s / static_cast<double>(abs_effects.size());
    }
    m.mu_star_conf = BootstrapInterval(std::move(estimates), confidence).half_width;
  }
  return m;
}

namespace {

// S1 and ST of factor i over the rows `rows` (indices into the N base rows). `center` is
// subtracted from f_B in the first-order numerator (the mean of every output of the design, as the
// reference implementation SALib does by standardising the outputs): the raw product f_B (f_ABi -
// f_A) carries the term f0 mean(f_ABi - f_A), whose noise is not part of the index.
void SobolEstimate(const std::vector<double>& y_a, const std::vector<double>& y_b,
                   const std::vector<double>& y_abi, const std::vector<std::size_t>& rows,
                   double center, double* s1, double* st) {
  const double n = static_cast<double>(rows.size());
  double sum = 0;
  for (std::size_t j : rows) sum += y_a[j] + y_b[j];
  const double mean = sum / (2 * n);
  double var = 0;
  for (std::size_t j : rows) {
    var += (y_a[j] - mean) * (y_a[j] - mean) + (y_b[j] - mean) * (y_b[j] - mean);
  }
  var /= 2 * n;
  double first = 0, total = 0;
  for (std::size_t j : rows) {
    first += (y_b[j] - center) * (y_abi[j] - y_a[j]);
    total += (y_a[j] - y_abi[j]) * (y_a[j] - y_abi[j]);
  }
  *s1 = first / n / var;
  *st = total / n / (2 * var);
}

}  // namespace

SobolResult AnalyzeSobol(const std::vector<double>& y_a, const std::vector<double>& y_b,
                         const std::vector<std::vector<double>>& y_ab, int bootstrap_samples,
                         double confidence, std::uint64_t seed) {
  const std::size_t n = y_a.size();
  if (y_b.size() != n) throw JobError("AnalyzeSobol: A and B differ in length");
  for (const auto& v : y_ab) {
    if (v.size() != n) throw JobError("AnalyzeSobol: AB and A differ in length");
  }
  SobolResult result;
  result.num_rows = static_cast<int>(n);
  result.factors.resize(y_ab.size());
  std::vector<std::size_t> rows(n);
  for (std::size_t j = 0; j < n; ++j) rows[j] = j;
  double sum = 0, sum_all = 0;
  for (std::size_t j = 0; j < n; ++j) sum += y_a[j] + y_b[j];
  sum_all = sum;
  for (const auto& v : y_ab) {
    for (double y : v) sum_all += y;
  }
  const double center = sum_all / static_cast<double>(n * (2 + y_ab.size()));
  result.mean = n > 0 ? sum / (2.0 * static_cast<double>(n)) : kNaN;
  double var = 0;
  for (std::size_t j = 0; j < n; ++j) {
    var += (y_a[j] - result.mean) * (y_a[j] - result.mean) +
           (y_b[j] - result.mean) * (y_b[j] - result.mean);
  }
  result.variance = n > 0 ? var / (2.0 * static_cast<double>(n)) : kNaN;
  // An output that does not vary (beyond rounding: sd below 1e-9 of its magnitude) has no
  // variance to apportion: its indices are undefined, not 0.
  result.zero_variance =
      n > 0 && !(std::sqrt(result.variance) > 1e-9 * std::max(std::fabs(result.mean), 1e-300));
  const bool defined = n >= 2 && !result.zero_variance;
  for (std::size_t i = 0; i < y_ab.size(); ++i) {
    auto& f = result.factors[i];
    if (!defined) {
      f.s1 = f.st = f.s1_conf = f.st_conf = f.s1_low = f.s1_high = f.st_low = f.st_high = kNaN;
      continue;
    }
    SobolEstimate(y_a, y_b, y_ab[i], rows, center, &f.s1, &f.st);
  }
  if (defined && bootstrap_samples > 0) {
    Rng rng(seed, "analysis.sobol.bootstrap");
    std::vector<std::vector<double>> s1_boot(y_ab.size()), st_boot(y_ab.size());
    std::vector<std::size_t> resample(n);
    for (int b = 0; b < bootstrap_samples; ++b) {
      for (auto& r : resample) r = Draw(&rng, n);
      for (std::size_t i = 0; i < y_ab.size(); ++i) {
        double s1, st;
        SobolEstimate(y_a, y_b, y_ab[i], resample, center, &s1, &st);
        s1_boot[i].push_back(s1);
        st_boot[i].push_back(st);
      }
    }
    for (std::size_t i = 0; i < y_ab.size(); ++i) {
      const Interval a = BootstrapInterval(std::move(s1_boot[i]), confidence);
      const Interval t = BootstrapInterval(std::move(st_boot[i]), confidence);
      auto& f = result.factors[i];
      f.s1_conf = a.half_width;
      f.s1_low = a.low;
      f.s1_high = a.high;
      f.st_conf = t.half_width;
      f.st_low = t.low;
      f.st_high = t.high;
    }
  } else {
    for (auto& f : result.factors)
      f.s1_conf = f.st_conf = f.s1_low = f.s1_high = f.st_low = f.st_high = kNaN;
  }
  return result;
}

namespace {

// Average ranks (1-based) of v; ties share the mean of their ranks.
Eigen::VectorXd Ranks(const Eigen::VectorXd& v) {
  const auto n = static_cast<std::size_t>(v.size());
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return v[static_cast<Eigen::Index>(a)] < v[static_cast<Eigen::Index>(b)];
  });
  Eigen::VectorXd r(v.size());
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n &&
           v[static_cast<Eigen::Index>(order[j + 1])] == v[static_cast<Eigen::Index>(order[i])])
      ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[static_cast<Eigen::Index>(order[k])] = rank;
    i = j + 1;
  }
  return r;
}

// Columns centred and scaled to unit (population) standard deviation; false when one is constant.
bool Standardize(Eigen::MatrixXd* m) {
  for (Eigen::Index c = 0; c < m->cols(); ++c) {
    auto col = m->col(c);
    col.array() -= col.mean();
    const double sd = std::sqrt(col.squaredNorm() / static_cast<double>(col.size()));
    if (!(sd > 1e-300)) return false;
    col /= sd;
  }
  return true;
}

struct RegressionEstimate {
  std::vector<double> src, prcc;
  double r2 = kNaN, r2_rank = kNaN;
};

double RSquared(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Eigen::VectorXd* coef) {
  *coef = x.colPivHouseholderQr().solve(y);
  const double ss_res = (y - x * *coef).squaredNorm(), ss_tot = y.squaredNorm();
  return 1.0 - ss_res / ss_tot;
}

// x: n x k, y: n (finite).
RegressionEstimate EstimateRegression(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index n = x.rows(), k = x.cols();
  RegressionEstimate e;
  e.src.assign(static_cast<std::size_t>(k), kNaN);
  e.prcc.assign(static_cast<std::size_t>(k), kNaN);
  if (n < k + 2) return e;
  Eigen::MatrixXd xy(n, k + 1);
  xy << x, y;
  Eigen::MatrixXd ranks(n, k + 1);
  for (Eigen::Index c = 0; c <= k; ++c) ranks.col(c) = Ranks(xy.col(c));
  if (!Standardize(&xy) || !Standardize(&ranks)) return e;
  Eigen::VectorXd coef;
  e.r2 = RSquared(xy.leftCols(k), xy.col(k), &coef);
  for (Eigen::Index i = 0; i < k; ++i) e.src[static_cast<std::size_t>(i)] = coef[i];
  Eigen::VectorXd rank_coef;
  e.r2_rank = RSquared(ranks.leftCols(k), ranks.col(k), &rank_coef);
  // PRCC_i: the standardized ranks are centred, so the regressions need no intercept column.
  for (Eigen::Index i = 0; i < k; ++i) {
    Eigen::MatrixXd others(n, k - 1);
    for (Eigen::Index c = 0, o = 0; c < k; ++c) {
      if (c != i) others.col(o++) = ranks.col(c);
    }
    Eigen::VectorXd rx = ranks.col(i), ry = ranks.col(k);
    if (k > 1) {
      const auto qr = others.colPivHouseholderQr();
      rx -= others * qr.solve(rx);
      ry -= others * qr.solve(ry);
    }
    const double denominator = std::sqrt(rx.squaredNorm() * ry.squaredNorm());
    if (denominator > 1e-12 * static_cast<double>(n))
      e.prcc[static_cast<std::size_t>(i)] = rx.dot(ry) / denominator;
  }
  return e;
}

double PercentileOf(const std::vector<double>& v, double q) {
  std::vector<double> finite;
  for (double x : v) {
    if (std::isfinite(x)) finite.push_back(x);
  }
  std::sort(finite.begin(), finite.end());
  return Percentile(finite, q);
}

}  // namespace

RegressionResult AnalyzeRegression(const std::vector<std::vector<double>>& x,
                                   const std::vector<double>& y, int num_factors,
                                   int bootstrap_samples, double confidence, std::uint64_t seed) {
  if (x.size() != y.size()) throw JobError("AnalyzeRegression: x and y differ in length");
  for (const auto& row : x) {
    if (row.size() != static_cast<std::size_t>(num_factors))
      throw JobError("AnalyzeRegression: a point without one value per factor");
  }
  const auto n = static_cast<Eigen::Index>(y.size());
  const auto k = static_cast<Eigen::Index>(num_factors);
  Eigen::MatrixXd xm(n, k);
  Eigen::VectorXd ym(n);
  for (Eigen::Index p = 0; p < n; ++p) {
    for (Eigen::Index f = 0; f < k; ++f)
      xm(p, f) = x[static_cast<std::size_t>(p)][static_cast<std::size_t>(f)];
    ym[p] = y[static_cast<std::size_t>(p)];
  }
  const RegressionEstimate full = EstimateRegression(xm, ym);
  RegressionResult r;
  r.num_points = static_cast<int>(n);
  r.r2 = full.r2;
  r.r2_rank = full.r2_rank;
  r.factors.resize(static_cast<std::size_t>(k));
  std::vector<std::vector<double>> src_boot(r.factors.size()), prcc_boot(r.factors.size());
  if (bootstrap_samples > 0 && n >= k + 2) {
    Rng rng(seed, "analysis.regression.bootstrap");
    Eigen::MatrixXd xb(n, k);
    Eigen::VectorXd yb(n);
    for (int b = 0; b < bootstrap_samples; ++b) {
      for (Eigen::Index p = 0; p < n; ++p) {
        const auto q = static_cast<Eigen::Index>(Draw(&rng, static_cast<std::size_t>(n)));
        xb.row(p) = xm.row(q);
        yb[p] = ym[q];
      }
      const RegressionEstimate e = EstimateRegression(xb, yb);
      for (std::size_t f = 0; f < r.factors.size(); ++f) {
        src_boot[f].push_back(e.src[f]);
        prcc_boot[f].push_back(e.prcc[f]);
      }
    }
  }
  const double lo = 0.5 * (1.0 - confidence), hi = 0.5 * (1.0 + confidence);
  for (std::size_t f = 0; f < r.factors.size(); ++f) {
    RegressionIndices& ri = r.factors[f];
    ri.src = full.src[f];
    ri.prcc = full.prcc[f];
    ri.src_low = PercentileOf(src_boot[f], lo);
    ri.src_high = PercentileOf(src_boot[f], hi);
    ri.prcc_low = PercentileOf(prcc_boot[f], lo);
    ri.prcc_high = PercentileOf(prcc_boot[f], hi);
  }
  return r;
}

}  // namespace aerosens::sweeps
