#include "identification/fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>

#include "core/aircraft/parameters.h"
#include "core/common/error.h"
#include "identification/covariance.h"
#include "identification/fit_problem.h"
#include "identification/identifiability.h"

namespace aerosens::identification {

void WindKnots::Locate(double t, std::size_t* index, double* weight) const {
  *index = 0;
  *weight = 0.0;
  if (t_s.size() < 2) return;
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  std::size_t j = it == t_s.begin() ? 0 : static_cast<std::size_t>(it - t_s.begin()) - 1;
  j = std::min(j, t_s.size() - 2);
  *index = j;
  *weight = std::clamp((t - t_s[j]) / (t_s[j + 1] - t_s[j]), 0.0, 1.0);
}

Vec3d WindKnots::At(double t) const {
  if (wind_ned.empty()) return fixed_ned;
  if (wind_ned.size() == 1) return wind_ned[0];
  std::size_t j = 0;
  double w = 0.0;
  Locate(t, &j, &w);
  return (1.0 - w) * wind_ned[j] + w * wind_ned[j + 1];
}

WindKnots MakeWindKnots(const WindFitOptions& o, double t_begin, double t_end) {
  WindKnots k;
  k.fixed_ned = o.fixed_ned;
  if (o.model == WindModel::kFixed) return k;
  if (o.model == WindModel::kConstant || !(t_end > t_begin)) {
    k.t_s = {t_begin};
    k.wind_ned = {Vec3d::Zero()};
    return k;
  }
  const int segments =
      std::max(1, static_cast<int>(std::ceil((t_end - t_begin) / o.segment_s - 1e-9)));
  for (int j = 0; j <= segments; ++j) {
    k.t_s.push_back(t_begin +
                    (t_end - t_begin) * static_cast<double>(j) / static_cast<double>(segments));
    k.wind_ned.push_back(Vec3d::Zero());
  }
  return k;
}

const EstimatedQuantity* FitResult::Find(const std::string& name) const {
  for (const auto& q : quantities) {
    if (q.name == name) return &q;
  }
  return nullptr;
}

ResidualSeries EvaluateSeries(const FitData& data, const Aircraft& aircraft, const WindKnots& wind,
                              const Vec3d& accel_bias, double airspeed_scale) {
  ResidualSeries s;
  const MassProperties mp(aircraft.mass_kg, aircraft.Inertia());
  s.t_s.reserve(data.samples.size());
  for (auto& v : s.measured) v.reserve(data.samples.size());
  for (auto& v : s.predicted) v.reserve(data.samples.size());
  for (const FitSample& sample : data.samples) {
    std::array<double, kNumFitChannels> pred;
    PredictChannels(aircraft, aircraft.params, sample, data.density_kg_m3, wind.At(sample.t_s),
                    accel_bias, airspeed_scale, &pred);
    s.t_s.push_back(sample.t_s);
    for (int c = 0; c < kNumFitChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      s.predicted[i].push_back(pred[i]);
      s.measured[i].push_back(MeasuredChannel(sample, mp, c));
    }
  }
  return s;
}

std::vector<ChannelStats> ComputeChannelStats(const ResidualSeries& series,
                                              const ChannelSet& channels) {
  std::vector<ChannelStats> out;
  for (int c : channels.Active()) {
    const auto& y = series.measured[static_cast<std::size_t>(c)];
    const auto& yp = series.predicted[static_cast<std::size_t>(c)];
    ChannelStats st;
    st.channel = c;
    st.n = y.size();
    if (y.empty()) {
      out.push_back(st);
      continue;
    }
    double mean = 0.0;
    for (double v : y) mean += v;
    mean /= static_cast<double>(y.size());
    double ss_res = 0.0, ss_tot = 0.0, ss_y = 0.0, ss_p = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      ss_res += (yp[i] - y[i]) * (yp[i] - y[i]);
      ss_tot += (y[i] - mean) * (y[i] - mean);
      ss_y += y[i] * y[i];
      ss_p += yp[i] * yp[i];
    }
    const double n = static_cast<double>(y.size());
    st.rms_residual = std::sqrt(ss_res / n);
    st.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : kNaN;
    const double denom = std::sqrt(ss_y / n) + std::sqrt(ss_p / n);
    st.theil_u = denom > 0.0 ? st.rms_residual / denom : kNaN;
    out.push_back(st);
  }
  return out;
}

namespace {

std::string ParamName(int p) { return std::string(kParamNames[static_cast<std::size_t>(p)]); }

// The parameter's unit for the fit's tables, "-" when dimensionless.
std::string ParamUnit(int p) {
  const std::string_view unit = kParamUnits[static_cast<std::size_t>(p)];
  return unit.empty() ? "-" : std::string(unit);
}

void CheckSolve(const ceres::Solver::Summary& summary, const std::string& what) {
  if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
    throw JobError(what + " failed (Ceres " +
                   std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                   summary.message + ")\n" + summary.FullReport());
  }
}

struct CovarianceOutcome {
  Eigen::MatrixXd c;  // (J^T J)^-1 over all unknowns (pseudo-inverse when rank deficient)
  std::string method;
  bool ceres_rank_deficient = false;
};

CovarianceOutcome CeresCovariance(FitProblem* fp, const FitOptions& options) {
  CovarianceOutcome out;
  const auto& blocks = fp->blocks();
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  const std::vector<const double*> cblocks(blocks.begin(), blocks.end());
  const int n = fp->num_unknowns();
  out.c = Eigen::MatrixXd::Zero(n, n);
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = options.solver.threads;
    co.apply_loss_function = true;
    ceres::Covariance cov(co);
    if (cov.Compute(pairs, &fp->problem())) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(n, n);
      if (cov.GetCovarianceMatrix(cblocks, m.data())) {
        out.c = m;
        out.method = "SPARSE_QR";
        return out;
      }
    }
  }
  out.ceres_rank_deficient = true;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = options.covariance.min_reciprocal_condition;
  co.num_threads = options.solver.threads;
  co.apply_loss_function = true;
  ceres::Covariance cov(co);
  if (!cov.Compute(pairs, &fp->problem()))
    throw JobError("ceres::Covariance failed with both SPARSE_QR and DENSE_SVD");
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(n, n);
  if (!cov.GetCovarianceMatrix(cblocks, m.data()))
    throw JobError("ceres::Covariance could not return the covariance matrix");
  out.c = m;
  out.method = "DENSE_SVD (rank-deficient fallback, null-space tolerance " +
               std::to_string(options.covariance.min_reciprocal_condition) + ")";
  return out;
}

double MedianSpacing(const FitData& d) {
  if (d.samples.size() < 2) return 1.0;
  std::vector<double> dt(d.samples.size() - 1);
  for (std::size_t i = 0; i + 1 < d.samples.size(); ++i)
    dt[i] = d.samples[i + 1].t_s - d.samples[i].t_s;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return std::max(dt[dt.size() / 2], 1e-6);
}

void CheckFreeParams(const Aircraft& prior, const FitOptions& options) {
  for (int p : options.free_params) {
    if (p < kNumAeroCoefficients && !ParamUsedInForm(p, prior.form)) {
      throw InputError("free coefficient '" + ParamName(p) +
                       "' is not used by the prior's model_form 'linear'; valid names: " + [&] {
                         std::string s;
                         for (const auto& n : AeroCoefficientNames(prior.form))
                           s += (s.empty() ? "" : ", ") + n;
                         return s + ", T_p";
                       }());
    }
    if (p == kTp && prior.propulsion != PropulsionModel::kLinear) {
      throw InputError(
          "free parameter 'T_p' is not used by the prior's propulsion model 'aerosonde'");
    }
  }
}

}  // namespace

namespace {

// The null directions of the information matrix `info` (n x n) scaled to unit diagonal: the
// eigenvectors whose eigenvalue is below rank_tolerance times the largest. Eigenvalues first
// (cheap); eigenvectors only when some are null.
std::vector<Eigen::VectorXd> NullVectors(const Eigen::MatrixXd& info, double rank_tolerance) {
  const Eigen::Index n = info.rows();
  Eigen::VectorXd dscale(n);
  for (Eigen::Index i = 0; i < n; ++i)
    dscale(i) = info(i, i) > 0.0 ? 1.0 / std::sqrt(info(i, i)) : 1.0;
  const Eigen::MatrixXd info_scaled = dscale.asDiagonal() * info * dscale.asDiagonal();
  std::vector<Eigen::VectorXd> null_vectors;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(info_scaled, Eigen::EigenvaluesOnly);
  const double lambda_max = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  const double tol = rank_tolerance * lambda_max;
  if (eig.eigenvalues().minCoeff() < tol) {
    eig.compute(info_scaled, Eigen::ComputeEigenvectors);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (eig.eigenvalues()(i) < tol) null_vectors.push_back(eig.eigenvectors().col(i));
    }
  }
  return null_vectors;
}

// The null directions expressed on the reported quantities `q` (in the layout's order; a wind
// component collects its knots' shares).
std::vector<NullDirection> NullDirectionsOf(const std::vector<Eigen::VectorXd>& null_vectors,
                                            const ResidualLayout& layout,
                                            const std::vector<EstimatedQuantity>& q,
                                            std::size_t num_knots) {
  std::vector<NullDirection> null_dirs;
  for (const Eigen::VectorXd& v : null_vectors) {
    NullDirection dir;
    const auto share = [&](int column) { return v(column) * v(column); };
    for (std::size_t i = 0; i < layout.free_params.size(); ++i)
      dir.emplace_back(q[i].name, share(layout.CoefficientColumn(i)));
    std::size_t qi = layout.free_params.size();
    for (int i = 0; i < 3; ++i) {
      if (layout.accel_axes[static_cast<std::size_t>(i)])
        dir.emplace_back(q[qi++].name, share(layout.AccelBiasColumn(i)));
    }
    if (layout.airspeed_scale) dir.emplace_back(q[qi++].name, share(layout.AirspeedScaleColumn()));
    if (num_knots > 0) {
      for (int axis = 0; axis < 3; ++axis) {
        double s = 0.0;
        for (std::size_t j = 0; j < num_knots; ++j) {
          const double x = v(layout.WindColumn(j, axis));
          s += x * x;
        }
        dir.emplace_back(q[qi + static_cast<std::size_t>(axis)].name, s);
      }
    }
    null_dirs.push_back(dir);
  }
  return null_dirs;
}

// Validation: the coefficients and biases frozen at the fit's, the wind of the held-out window
// re-fitted; fills the validation series and channel statistics of *res.
void Validate(const FitData& validation, const ResidualLayout& layout, const FitProblem& fp,
              const FitOptions& options, std::ostream* progress, FitResult* res) {
  if (validation.samples.size() < 10) {
    res->warnings.push_back("validation skipped: only " +
                            std::to_string(validation.samples.size()) + " held-out samples");
  } else {
    ResidualLayout vl = layout;
    vl.free_params.clear();
    vl.accel_axes = {false, false, false};
    vl.airspeed_scale = false;
    vl.fixed_accel_bias = fp.accel_bias();
    vl.fixed_airspeed_scale = fp.airspeed_scale();
    res->validation_samples = validation.samples.size();
    if (vl.wind_knots == 0) {
      WindKnots fixed;
      fixed.fixed_ned = options.wind.fixed_ned;
      res->validation_wind = fixed;
    } else {
      FitOptions vo = options;
      vo.free_params.clear();
      FitProblem vp(validation, res->fitted, vo, res->channels, vl, &res->warnings);
      const ceres::Solver::Summary vs = vp.Solve(progress, "validation (wind only):");
      CheckSolve(vs, "the validation wind re-fit");
      res->validation_wind = vp.wind();
    }
    res->validation_series = EvaluateSeries(validation, res->fitted, res->validation_wind,
                                            fp.accel_bias(), fp.airspeed_scale());
    res->validation_stats = ComputeChannelStats(res->validation_series, res->channels);
  }
}

// The reported quantities (the free coefficients, the estimated biases, the mean wind over the fit
// samples), each with its row of A over the n unknowns (quantity = A x, columns in the layout's
// order). Also keeps the true wind at the fit samples in res->truth_wind_fit when the data have it.
void ReportedQuantities(const FitProblem& fp, const ResidualLayout& layout, const FitData& fit,
                        const Aircraft& prior, const Aircraft* truth, const FitOptions& options,
                        int n, FitResult* res, std::vector<EstimatedQuantity>* q,
                        std::vector<Eigen::VectorXd>* rows) {
  for (std::size_t i = 0; i < layout.free_params.size(); ++i) {
    const int p = layout.free_params[i];
    EstimatedQuantity e;
    e.name = ParamName(p);
    e.unit = ParamUnit(p);
    e.prior = prior.params[p];
    e.estimate = fp.coeffs()[i];
    if (truth != nullptr) e.truth = truth->params[p];
    const Bound b = EffectiveBound(options, p);
    e.at_bound = (std::isfinite(b.lower) &&
                  std::abs(e.estimate - b.lower) <= 1e-9 * std::max(1.0, std::abs(b.lower))) ||
                 (std::isfinite(b.upper) &&
                  std::abs(e.estimate - b.upper) <= 1e-9 * std::max(1.0, std::abs(b.upper)));
    q->push_back(e);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    a(layout.CoefficientColumn(i)) = 1.0;
    rows->push_back(a);
  }
  const char* axis_names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (!layout.accel_axes[static_cast<std::size_t>(i)]) continue;
    EstimatedQuantity e;
    e.name = std::string("accel_bias_") + axis_names[i];
    e.unit = "m/s^2";
    e.prior = 0.0;
    e.estimate = fp.accel_bias()(i);
    q->push_back(e);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    a(layout.AccelBiasColumn(i)) = 1.0;
    rows->push_back(a);
  }
  if (layout.airspeed_scale) {
    EstimatedQuantity e;
    e.name = "airspeed_scale";
    e.unit = "-";
    e.prior = 1.0;
    e.estimate = fp.airspeed_scale();
    q->push_back(e);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    a(layout.AirspeedScaleColumn()) = 1.0;
    rows->push_back(a);
  }
  const std::size_t num_knots = res->wind.wind_ned.size();
  if (num_knots > 0) {
    // Mean wind over the fit samples = sum_j c_j W_j with c_j the mean interpolation weight.
    std::vector<double> c(num_knots, 0.0);
    for (const FitSample& s : fit.samples) {
      std::size_t j = 0;
      double w = 0.0;
      res->wind.Locate(s.t_s, &j, &w);
      c[j] += 1.0 - w;
      if (j + 1 < num_knots) c[j + 1] += w;
    }
    for (double& v : c) v /= static_cast<double>(fit.samples.size());
    Vec3d truth_mean = Vec3d::Constant(kNaN);
    if (fit.truth_wind_ned.size() == fit.samples.size()) {
      truth_mean.setZero();
      for (const Vec3d& w : fit.truth_wind_ned) truth_mean += w;
      truth_mean /= static_cast<double>(fit.truth_wind_ned.size());
      res->truth_wind_fit = fit.truth_wind_ned;
    }
    const Vec3d mean_fit = [&] {
      Vec3d s = Vec3d::Zero();
      for (std::size_t j = 0; j < num_knots; ++j) s += c[j] * res->wind.wind_ned[j];
      return s;
    }();
    const char* wind_names[3] = {"wind_n", "wind_e", "wind_d"};
    for (int axis = 0; axis < 3; ++axis) {
      EstimatedQuantity e;
      e.name = wind_names[axis];
      e.unit = "m/s";
      e.estimate = mean_fit(axis);
      e.truth = truth_mean(axis);
      q->push_back(e);
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
      for (std::size_t j = 0; j < num_knots; ++j) a(layout.WindColumn(j, axis)) = c[j];
      rows->push_back(a);
    }
  }
}

}  // namespace

FitResult FitAerodynamicModel(const FitData& fit, const FitData* validation, const Aircraft& prior,
                              const FitOptions& options, const Aircraft* truth,
                              std::ostream* progress) {
  ValidateFitOptions(options, "fit options");
  CheckFreeParams(prior, options);
  if (fit.samples.size() < 10)
    throw InputError("only " + std::to_string(fit.samples.size()) +
                     " samples to fit; at least 10 are needed");
  FitResult res;
  res.data_report = fit.report;
  res.fit_samples = fit.samples.size();
  res.fit_t_begin_s = fit.t_begin();
  res.fit_t_end_s = fit.t_end();
  res.wind_model = options.wind.model;
  res.channels = SelectChannels(options, fit);
  if (res.channels.Count() == 0)
    throw InputError("no residual channel is available for this log and these options");
  const ResidualLayout layout = MakeLayout(options);
  if (layout.free_params.empty() && layout.wind_knots == 0 && !layout.airspeed_scale &&
      !(layout.accel_axes[0] || layout.accel_axes[1] || layout.accel_axes[2])) {
    throw InputError("nothing to fit: no free coefficient, no wind and no bias");
  }

  FitProblem fp(fit, prior, options, res.channels, layout, &res.warnings);
  const int nres_per_sample = res.channels.Count();
  if (progress != nullptr && options.solver.progress) {
    *progress << "fit: " << fit.samples.size() << " samples x " << nres_per_sample << " channels, "
              << fp.num_unknowns() << " unknowns (" << layout.free_params.size()
              << " coefficients, wind " << WindModelName(options.wind.model) << " with "
              << fp.wind().wind_ned.size() << " knot(s))\n";
  }
  const ceres::Solver::Summary summary = fp.Solve(progress, "fit:");
  CheckSolve(summary, "the aerodynamic fit");
  res.solver_brief = summary.BriefReport();
  res.termination = ceres::TerminationTypeToString(summary.termination_type);
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.initial_cost = summary.initial_cost;
  res.final_cost = summary.final_cost;
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    res.warnings.push_back("the solver stopped after " +
                           std::to_string(options.solver.max_iterations) +
                           " iterations without meeting its tolerances (" + summary.message + ")");
  }
  res.fitted = fp.Fitted();
  res.fitted.name = prior.name + "_fitted";
  res.wind = fp.wind();

  // Jacobian and residuals at the solution (loss-reweighted, as ceres::Covariance uses them).
  const int n = fp.num_unknowns();
  res.num_unknowns = n;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = fp.blocks();
  eo.residual_blocks = fp.all_blocks();
  eo.apply_loss_function = true;
  eo.num_threads = options.solver.threads;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  fp.problem().Evaluate(eo, &cost, &residuals, nullptr, &crs);
  const Eigen::Index m = static_cast<Eigen::Index>(residuals.size());
  res.num_residuals = residuals.size();
  const Eigen::Map<const RowSparseMatrix> jac(crs.num_rows, crs.num_cols,
                                              static_cast<Eigen::Index>(crs.values.size()),
                                              crs.rows.data(), crs.cols.data(), crs.values.data());
  const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(residuals.data(), m);
  const Eigen::Index sample_rows = static_cast<Eigen::Index>(fit.samples.size()) * nres_per_sample;
  const double ss_samples = r.head(sample_rows).squaredNorm();
  const double dof = static_cast<double>(std::max<Eigen::Index>(1, sample_rows - n));
  res.residual_variance = ss_samples / dof;

  // Rank of the information matrix scaled to unit diagonal, and its null directions.
  const std::vector<Eigen::VectorXd> null_vectors =
      NullVectors(Eigen::MatrixXd(jac.transpose() * jac), options.identifiability.rank_tolerance);
  res.rank = n - static_cast<int>(null_vectors.size());

  const CovarianceOutcome cov = CeresCovariance(&fp, options);
  res.covariance_method = cov.method;
  res.rank_deficient = !null_vectors.empty() || cov.ceres_rank_deficient;

  // Reported quantities as rows of A over the unknowns.
  std::vector<EstimatedQuantity> q;
  std::vector<Eigen::VectorXd> rows;
  ReportedQuantities(fp, layout, fit, prior, truth, options, n, &res, &q, &rows);
  const Eigen::Index nq = static_cast<Eigen::Index>(q.size());
  Eigen::MatrixXd amat(nq, n);
  for (Eigen::Index i = 0; i < nq; ++i) amat.row(i) = rows[static_cast<std::size_t>(i)].transpose();
  const Eigen::MatrixXd cov_crb = amat * cov.c * amat.transpose();
  Eigen::MatrixXd cov_reported = res.residual_variance * cov_crb;
  if (options.covariance.coloured_residuals && nq > 0) {
    const Eigen::MatrixXd z = jac * (cov.c * amat.transpose());
    const int max_lag =
        static_cast<int>(std::lround(options.covariance.max_lag_s / MedianSpacing(fit)));
    cov_reported = ColouredResidualCovariance(z, r, static_cast<int>(fit.samples.size()),
                                              nres_per_sample, max_lag);
  }
  for (Eigen::Index i = 0; i < nq; ++i) {
    auto& e = q[static_cast<std::size_t>(i)];
    e.std_error_crb = std::sqrt(std::max(0.0, cov_crb(i, i)));
    e.std_error_white = std::sqrt(std::max(0.0, res.residual_variance * cov_crb(i, i)));
    e.std_error = std::sqrt(std::max(0.0, cov_reported(i, i)));
  }
  res.correlation = Eigen::MatrixXd::Identity(nq, nq);
  for (Eigen::Index i = 0; i < nq; ++i) {
    for (Eigen::Index j = 0; j < nq; ++j) {
      const double d = std::sqrt(cov_reported(i, i) * cov_reported(j, j));
      if (i != j)
        res.correlation(i, j) = d > 0.0 ? std::clamp(cov_reported(i, j) / d, -1.0, 1.0) : 0.0;
    }
  }

  const std::vector<NullDirection> null_dirs =
      NullDirectionsOf(null_vectors, layout, q, res.wind.wind_ned.size());
  res.issues = AnalyzeIdentifiability(&q, res.correlation, null_dirs, options.identifiability);
  for (auto& issue : ExcitationIssues(fit, options, &q)) res.issues.push_back(issue);
  res.quantities = q;

  res.fit_series = EvaluateSeries(fit, res.fitted, res.wind, fp.accel_bias(), fp.airspeed_scale());
  res.fit_stats = ComputeChannelStats(res.fit_series, res.channels);

  if (validation != nullptr && !validation->samples.empty())
    Validate(*validation, layout, fp, options, progress, &res);
  return res;
}

std::vector<std::string> UntrustworthyReasons(const FitResult& r) {
  std::vector<std::string> reasons;
  for (const EstimatedQuantity& q : r.quantities) {
    const bool coefficient =
        std::find(kParamNames.begin(), kParamNames.end(), q.name) != kParamNames.end();
    if (coefficient && !q.identified) reasons.push_back(q.name + " is NOT IDENTIFIED");
  }
  for (const ChannelStats& s : r.validation_stats) {
    if (s.r_squared < 0.0) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "validation R^2 of %s is %.2f",
                    kFitChannelNames[static_cast<std::size_t>(s.channel)], s.r_squared);
      reasons.push_back(buf);
    }
  }
  return reasons;
}

FitResult FitFlightLog(const FlightLog& log, const Aircraft& prior, const FitOptions& options,
                       const Aircraft* truth, std::ostream* progress) {
  ValidateFitOptions(options, "fit options");
  CheckFreeParams(prior, options);
  CheckFitLog(log, options);
  const double threshold = options.segments.min_airspeed_m_s > 0.0
                               ? options.segments.min_airspeed_m_s
                               : DefaultAirborneAirspeed(prior);
  const AirborneSegments segments = FindAirborneSegments(log, options.segments, threshold);
  if (segments.segments.empty()) throw InputError(segments.NoSegmentReason());
  const FitData all = PrepareFitData(log, options, segments.segments);
  FitData fit, validation;
  SplitFitData(all, options.validation_fraction, &fit, &validation);
  std::vector<std::string> warnings = all.report.warnings;
  for (const std::string& w : DataVolumeWarnings(fit, options)) warnings.push_back(w);
  FitResult res = FitAerodynamicModel(fit, &validation, prior, options, truth, progress);
  res.warnings.insert(res.warnings.begin(), warnings.begin(), warnings.end());
  res.data_report = all.report;
  res.segments = segments;
  return res;
}

}  // namespace aerosens::identification
