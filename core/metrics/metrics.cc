#include "core/metrics/metrics.h"

#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/math/types.h"
#include "core/metrics/metric_table.h"

namespace aerosens {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Accumulator {
  double sum = 0.0;
  double sum_sq = 0.0;
  std::int64_t n = 0;
  void Add(double e) {
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  double Rms() const { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : kNaN; }
  double Mean() const { return n > 0 ? sum / static_cast<double>(n) : kNaN; }
};

// Errors of one estimate against one reference (total wind or profile).
struct WindErrors {
  Accumulator hspeed, hdir_deg, vertical, wn, we, wd, vector;
  void Add(double wn_est, double we_est, double wd_est, double wn_ref, double we_ref,
           double wd_ref) {
    hspeed.Add(std::hypot(wn_est, we_est) - std::hypot(wn_ref, we_ref));
    hdir_deg.Add(WrapDeg180((std::atan2(we_est, wn_est) - std::atan2(we_ref, wn_ref)) * kRadToDeg));
    vertical.Add(wd_est - wd_ref);
    wn.Add(wn_est - wn_ref);
    we.Add(we_est - we_ref);
    wd.Add(wd_est - wd_ref);
    vector.Add(std::sqrt((wn_est - wn_ref) * (wn_est - wn_ref) +
                         (we_est - we_ref) * (we_est - we_ref) +
                         (wd_est - wd_ref) * (wd_est - wd_ref)));
  }
};

void SetAllNaN(WindMetrics* m) {
  for (const MetricInfo& info : kMetrics) m->*info.field = kNaN;
}

}  // namespace

MetricsOptions ParseMetricsOptions(const ConfigNode& node) {
  MetricsOptions o;
  node.ReadInRange("settling_time_s", &o.settling_time_s, 0.0, 1e9);
  node.CheckNoUnknownKeys();
  return o;
}

void SetNisConsistency(const NisConsistency& c, WindMetrics* m) {
  if (m->status != "ok" && m->status != "no_data") return;
  m->nis_ratio_gnss = c.ratio[static_cast<std::size_t>(EkfSensor::kGnss)];
  m->nis_ratio_airspeed = c.ratio[static_cast<std::size_t>(EkfSensor::kAirspeed)];
  m->nis_ratio_rates = c.ratio[static_cast<std::size_t>(EkfSensor::kRates)];
  m->nis_ratio_attitude = c.ratio[static_cast<std::size_t>(EkfSensor::kAttitude)];
  m->nis_ratio_accel = c.ratio[static_cast<std::size_t>(EkfSensor::kAccel)];
  m->consistency = c.verdict;
  if (c.verdict == "no_data") return;
  m->nis_inconsistent = c.verdict == "ok" ? 0.0 : 1.0;
}

void SetOffsetMetrics(const std::vector<OffsetSummary>& offsets,
                      const std::array<double, kNumParams>& truth_params,
                      const Aircraft& estimator_aircraft, WindMetrics* m) {
  if (m->status != "ok" && m->status != "no_data") return;
  struct Fields {
    const char* name;
    double WindMetrics::*mean;
    double WindMetrics::*sigma;
    double WindMetrics::*ratio;
    double WindMetrics::*truth;
  };
  static constexpr Fields kFields[] = {
      {"CL0", &WindMetrics::offset_CL0, &WindMetrics::offset_CL0_sigma,
       &WindMetrics::offset_CL0_sigma_ratio, &WindMetrics::offset_CL0_true},
      {"CD0", &WindMetrics::offset_CD0, &WindMetrics::offset_CD0_sigma,
       &WindMetrics::offset_CD0_sigma_ratio, &WindMetrics::offset_CD0_true},
      {"CLalpha", &WindMetrics::offset_CLalpha, &WindMetrics::offset_CLalpha_sigma,
       &WindMetrics::offset_CLalpha_sigma_ratio, &WindMetrics::offset_CLalpha_true},
      {"Cm0", &WindMetrics::offset_Cm0, &WindMetrics::offset_Cm0_sigma,
       &WindMetrics::offset_Cm0_sigma_ratio, &WindMetrics::offset_Cm0_true},
      {"CYbeta", &WindMetrics::offset_CYbeta, &WindMetrics::offset_CYbeta_sigma,
       &WindMetrics::offset_CYbeta_sigma_ratio, &WindMetrics::offset_CYbeta_true},
  };
  for (const OffsetSummary& o : offsets) {
    for (const Fields& f : kFields) {
      if (o.name != f.name) continue;
      m->*f.mean = o.mean_after_settling;
      m->*f.sigma = o.final_sigma;
      m->*f.ratio = o.final_sigma / o.prior_sigma;
      const int p = ParamFromNameOrThrow(o.name, "offset");
      m->*f.truth = truth_params[static_cast<std::size_t>(p)] - estimator_aircraft.params[p];
    }
  }
}

void SetLiftErrorShare(const std::array<double, kNumParams>& truth_params,
                       const Aircraft& estimator_aircraft, WindMetrics* m) {
  const double cl0_error = estimator_aircraft.params[kCL0] - truth_params[kCL0];
  if (!std::isfinite(cl0_error) || std::abs(cl0_error) < 1e-9) return;
  const double d_alpha_rad = (m->mean_alpha_deg - m->true_mean_alpha_deg) * kDegToRad;
  m->lift_error_alpha_share = d_alpha_rad * estimator_aircraft.params[kCLalpha] / -cl0_error;
}

double WrapDeg180(double a) {
  a = std::remainder(a, 360.0);
  if (a <= -180.0) a += 360.0;
  return a;
}

double Rmse(const std::vector<double>& errors) {
  Accumulator acc;
  for (double e : errors) acc.Add(e);
  return acc.Rms();
}

WindMetrics ComputeWindMetrics(const EstimateSeries& est, const TruthStream& truth, double t0_s,
                               const MetricsOptions& options) {
  if (truth.size() == 0)
    throw InputError("metrics need a truth stream; the flight log has none (a real flight?)");
  WindMetrics m;
  m.status = est.status;
  m.reason = est.reason;
  SetAllNaN(&m);
  if (est.status != "ok") return m;

  WindErrors total_all, profile_all, total, profile;
  Accumulator alpha, cl, cd, true_alpha, true_cl, true_cd;
  const double t_settled = t0_s + options.settling_time_s - 1e-9;
  std::size_t j = 0;  // truth.t[j] <= t < truth.t[j + 1]
  const std::size_t nt = truth.size();
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double t = est.t[i];
    if (!std::isfinite(t) || !std::isfinite(est.wn[i]) || !std::isfinite(est.we[i]) ||
        !std::isfinite(est.wd[i])) {
      continue;
    }
    if (t < truth.t.front() - 1e-9 || t > truth.t.back() + 1e-9) continue;
    while (j + 1 < nt && truth.t[j + 1] <= t) ++j;
    double s = 0.0;
    std::size_t j1 = j;
    if (j + 1 < nt && t > truth.t[j]) {
      j1 = j + 1;
      s = (t - truth.t[j]) / (truth.t[j1] - truth.t[j]);
    }
    const auto at = [&](const std::vector<double>& v) { return v[j] + s * (v[j1] - v[j]); };
    const double wn = at(truth.wn), we = at(truth.we), wd = at(truth.wd);
    const double wn_p = at(truth.wn_profile), we_p = at(truth.we_profile),
                 wd_p = at(truth.wd_profile);
    total_all.Add(est.wn[i], est.we[i], est.wd[i], wn, we, wd);
    profile_all.Add(est.wn[i], est.we[i], est.wd[i], wn_p, we_p, wd_p);
    if (t < t_settled) continue;
    total.Add(est.wn[i], est.we[i], est.wd[i], wn, we, wd);
    profile.Add(est.wn[i], est.we[i], est.wd[i], wn_p, we_p, wd_p);
    if (i < est.alpha.size() && std::isfinite(est.alpha[i])) alpha.Add(est.alpha[i] * kRadToDeg);
    if (i < est.cl.size() && std::isfinite(est.cl[i])) cl.Add(est.cl[i]);
    if (i < est.cd.size() && std::isfinite(est.cd[i])) cd.Add(est.cd[i]);
    const double ta = at(truth.alpha), tcl = at(truth.cl), tcd = at(truth.cd);
    if (std::isfinite(ta)) true_alpha.Add(ta * kRadToDeg);
    if (std::isfinite(tcl)) true_cl.Add(tcl);
    if (std::isfinite(tcd)) true_cd.Add(tcd);
  }
  m.samples = total.hspeed.n;
  m.samples_all = total_all.hspeed.n;
  if (m.samples == 0) {
    m.status = "no_data";
    m.reason = "no finite estimate after the settling time of " +
               std::to_string(options.settling_time_s) + " s";
    return m;
  }
  m.rmse_hspeed = total.hspeed.Rms();
  m.rmse_hdir_deg = total.hdir_deg.Rms();
  m.rmse_vertical = total.vertical.Rms();
  m.rmse_profile_hspeed = profile.hspeed.Rms();
  m.rmse_profile_hdir_deg = profile.hdir_deg.Rms();
  m.rmse_profile_vertical = profile.vertical.Rms();
  m.rmse_hspeed_all = total_all.hspeed.Rms();
  m.rmse_hdir_deg_all = total_all.hdir_deg.Rms();
  m.rmse_vertical_all = total_all.vertical.Rms();
  m.rmse_profile_hspeed_all = profile_all.hspeed.Rms();
  m.rmse_profile_hdir_deg_all = profile_all.hdir_deg.Rms();
  m.rmse_profile_vertical_all = profile_all.vertical.Rms();
  m.mean_alpha_deg = alpha.Mean();
  m.mean_CL = cl.Mean();
  m.mean_CD = cd.Mean();
  m.true_mean_alpha_deg = true_alpha.Mean();
  m.true_mean_CL = true_cl.Mean();
  m.true_mean_CD = true_cd.Mean();
  m.bias_wn = total.wn.Mean();
  m.bias_we = total.we.Mean();
  m.bias_wd = total.wd.Mean();
  m.rmse_wind_vector = total.vector.Rms();
  m.rmse_profile_wind_vector = profile.vector.Rms();
  m.rmse_wind_vector_all = total_all.vector.Rms();
  m.rmse_profile_wind_vector_all = profile_all.vector.Rms();
  m.rmse_wn = total.wn.Rms();
  m.rmse_we = total.we.Rms();
  m.rmse_wd = total.wd.Rms();
  return m;
}

}  // namespace aerosens
