#include "identification/fit_data.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <utility>
#include <vector>

#include "core/aircraft/parameters.h"
#include "core/atmosphere/isa.h"
#include "core/common/error.h"
#include "core/flight_log/flight_log_csv.h"
#include "core/flight_log/log_air_density.h"
#include "core/math/rotations.h"
#include "identification/flight_path_reconstruction.h"

namespace aerosens::identification {
namespace {

std::string Fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string GroupColumns(FlightLogGroup group) {
  std::string list;
  for (const FlightLogColumn& c : FlightLogColumns()) {
    if (c.group != group) continue;
    if (!list.empty()) list += ", ";
    list += c.name;
  }
  return list;
}

void CheckLengths(std::span<const std::vector<double>* const> cols, std::size_t n,
                  FlightLogGroup group) {
  for (const auto* c : cols) {
    if (c->size() != n) {
      throw InputError("flight log stream '" + std::string(FlightLogGroupName(group)) +
                       "' is inconsistent: " + std::to_string(c->size()) +
                       " values in one column and " + std::to_string(n) + " timestamps (columns " +
                       GroupColumns(group) + ")");
    }
  }
}

void RequireNonEmpty(std::size_t n, FlightLogGroup group, const std::string& why) {
  if (n == 0) {
    throw InputError("flight log has no '" + std::string(FlightLogGroupName(group)) +
                     "' samples (columns " + GroupColumns(group) + " are missing or empty); " +
                     why);
  }
}

// Keeps the rows whose every value is finite; returns the number dropped.
std::size_t KeepFinite(std::span<std::vector<double>* const> cols) {
  const std::size_t n = cols.front()->size();
  std::vector<bool> keep(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto* c : cols) {
      if (!std::isfinite((*c)[i])) {
        keep[i] = false;
        break;
      }
    }
  }
  std::size_t dropped = 0;
  for (auto* c : cols) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (keep[i]) (*c)[w++] = (*c)[i];
    }
    c->resize(w);
    dropped = n - w;
  }
  return dropped;
}

// Linear interpolation of y(t) at tq; NaN outside [t.front(), t.back()] or across a gap > max_gap.
// `hint` is advanced monotonically for increasing tq.
double Interp(const std::vector<double>& t, const std::vector<double>& y, double tq, double max_gap,
              std::size_t* hint) {
  if (t.empty() || tq < t.front() || tq > t.back()) return std::nan("");
  std::size_t i = *hint;
  if (i >= t.size() || t[i] > tq) i = 0;
  while (i + 1 < t.size() && t[i + 1] <= tq) ++i;
  *hint = i;
  if (i + 1 >= t.size()) return y[i];
  const double dt = t[i + 1] - t[i];
  if (dt > max_gap) return std::nan("");
  const double w = (tq - t[i]) / dt;
  return (1.0 - w) * y[i] + w * y[i + 1];
}

double MedianStep(const std::vector<double>& t) {
  if (t.size() < 2) return 1.0;
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d[i] = t[i + 1] - t[i];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

double StdDev(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

// Standard deviation of the means of consecutive bins of `bin_s` seconds (white sensor noise
// averages out).
double BinnedStdDev(const std::vector<double>& t, const std::vector<double>& x, double bin_s) {
  std::vector<double> means;
  double sum = 0.0;
  std::size_t count = 0;
  double bin_start = t.empty() ? 0.0 : t.front();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (t[i] >= bin_start + bin_s && count > 0) {
      means.push_back(sum / static_cast<double>(count));
      sum = 0.0;
      count = 0;
      bin_start = t[i];
    }
    sum += x[i];
    ++count;
  }
  if (count > 0) means.push_back(sum / static_cast<double>(count));
  return StdDev(means);
}

// "skipped 2 INS rows with non-finite or out-of-bounds values", one per stream with skipped rows.
std::vector<std::string> SkippedRowWarnings(const FitDataReport& rep) {
  std::vector<std::string> w;
  for (const auto& [n, what] : {std::pair<std::size_t, const char*>{rep.skipped_ins_rows, "INS"},
                                {rep.skipped_gnss_rows, "GNSS"},
                                {rep.skipped_airspeed_rows, "airspeed"},
                                {rep.skipped_control_rows, "control"},
                                {rep.skipped_vane_rows, "vane"}}) {
    if (n > 0)
      w.push_back("skipped " + std::to_string(n) + " " + what +
                  " rows with non-finite or out-of-bounds values");
  }
  return w;
}

}  // namespace

void CheckFitLog(const FlightLog& log, const FitOptions& options) {
  CheckLengths(ConstColumns(log.ins), log.ins.size(), FlightLogGroup::kIns);
  CheckLengths(ConstColumns(log.gnss), log.gnss.size(), FlightLogGroup::kGnss);
  CheckLengths(ConstColumns(log.airspeed), log.airspeed.size(), FlightLogGroup::kAirspeed);
  CheckLengths(ConstColumns(log.controls), log.controls.size(), FlightLogGroup::kControls);
  CheckLengths(ConstColumns(log.vanes), log.vanes.size(), FlightLogGroup::kVanes);
  RequireNonEmpty(log.ins.size(), FlightLogGroup::kIns,
                  "the fit needs rates, attitude and specific force");
  RequireNonEmpty(log.gnss.size(), FlightLogGroup::kGnss, "the fit needs the ground velocity");
  RequireNonEmpty(log.controls.size(), FlightLogGroup::kControls,
                  "the fit needs the control inputs");
  if (options.residuals.airspeed) {
    RequireNonEmpty(log.airspeed.size(), FlightLogGroup::kAirspeed,
                    "the airspeed residual needs it (or set residuals.airspeed: false)");
  }
}

FitData PrepareFitData(const FlightLog& log, const FitOptions& options,
                       const std::vector<TimeRange>& windows) {
  std::vector<FitData> pieces;
  std::size_t longest = 0;
  for (const TimeRange& w : windows) {
    FitOptions o = options;
    o.t_start_s = std::max(options.t_start_s, w.begin_s);
    o.t_end_s = std::min(options.t_end_s, w.end_s);
    if (!(o.t_end_s - o.t_start_s >= options.segments.min_duration_s) || !(o.t_end_s > o.t_start_s))
      continue;
    // Each window prepares its own slice of the log, so no piece copies or scans the whole log.
    pieces.push_back(PrepareFitData(SliceFlightLog(log, {o.t_start_s, o.t_end_s}), o));
    if (pieces.back().t_end() - pieces.back().t_begin() >
        pieces[longest].t_end() - pieces[longest].t_begin())
      longest = pieces.size() - 1;
  }
  if (pieces.empty()) {
    throw InputError("no airborne segment of at least " + Fmt(options.segments.min_duration_s) +
                     " s within the fitted window [" + Fmt(options.t_start_s) + ", " +
                     Fmt(options.t_end_s) + "] s");
  }
  FitData all = pieces[longest];  // density, flags, the reconstruction's biases
  all.samples.clear();
  all.truth_wind_ned.clear();
  FitDataReport& rep = all.report;
  std::vector<std::string> other_warnings;
  rep.ins_rows = log.ins.size();
  rep.samples = 0;
  rep.skipped_ins_rows = rep.skipped_gnss_rows = rep.skipped_airspeed_rows = 0;
  rep.skipped_control_rows = rep.skipped_vane_rows = 0;
  std::size_t inside = 0;
  bool truth = true;
  for (const FitData& p : pieces) truth = truth && p.truth_wind_ned.size() == p.samples.size();
  for (const FitData& p : pieces) {
    all.samples.insert(all.samples.end(), p.samples.begin(), p.samples.end());
    if (truth)
      all.truth_wind_ned.insert(all.truth_wind_ned.end(), p.truth_wind_ned.begin(),
                                p.truth_wind_ned.end());
    inside += p.report.ins_rows - p.report.outside_window;
    rep.skipped_ins_rows += p.report.skipped_ins_rows;
    rep.skipped_gnss_rows += p.report.skipped_gnss_rows;
    rep.skipped_airspeed_rows += p.report.skipped_airspeed_rows;
    rep.skipped_control_rows += p.report.skipped_control_rows;
    rep.skipped_vane_rows += p.report.skipped_vane_rows;
    const std::vector<std::string> skipped = SkippedRowWarnings(p.report);
    for (const std::string& w : p.report.warnings) {
      if (std::find(skipped.begin(), skipped.end(), w) == skipped.end() &&
          std::find(other_warnings.begin(), other_warnings.end(), w) == other_warnings.end())
        other_warnings.push_back(w);
    }
  }
  rep.warnings = SkippedRowWarnings(rep);  // the totals over the windows
  rep.warnings.insert(rep.warnings.end(), other_warnings.begin(), other_warnings.end());
  rep.samples = all.samples.size();
  rep.outside_window = rep.ins_rows - inside;
  return all;
}

namespace {

// The log's streams with every row that has a non-finite value dropped (and counted in `rep`).
struct FiniteStreams {
  InsStream ins;
  GnssStream gnss;
  AirspeedStream air;
  ControlStream ctl;
  VaneStream vanes;
};

FiniteStreams KeepFiniteRows(const FlightLog& log, FitDataReport* rep) {
  FiniteStreams s{log.ins, log.gnss, log.airspeed, log.controls, log.vanes};
  rep->ins_rows = s.ins.size();
  rep->skipped_ins_rows = KeepFinite(s.ins.Columns());
  rep->skipped_gnss_rows = KeepFinite(s.gnss.Columns());
  if (s.air.size() > 0) rep->skipped_airspeed_rows = KeepFinite(s.air.Columns());
  rep->skipped_control_rows = KeepFinite(s.ctl.Columns());
  if (s.vanes.size() > 0) rep->skipped_vane_rows = KeepFinite(s.vanes.Columns());
  rep->warnings = SkippedRowWarnings(*rep);
  if (s.gnss.size() < 2)
    throw InputError(
        "flight log has fewer than 2 finite GNSS samples; the fit needs the ground velocity");
  if (s.ctl.size() < 1) throw InputError("flight log has no finite control samples");
  return s;
}

// The INS rows within the fitted window and covered by the GNSS (and airspeed) records; the rows
// left out are counted in rep->outside_window.
InsStream InsWithinWindow(const FiniteStreams& s, const FitOptions& options, FitDataReport* rep) {
  double t_lo = std::max(options.t_start_s, s.gnss.t.front());
  double t_hi = std::min(options.t_end_s, s.gnss.t.back());
  if (options.residuals.airspeed && s.air.size() > 0) {
    t_lo = std::max(t_lo, s.air.t.front());
    t_hi = std::min(t_hi, s.air.t.back());
  }
  const InsStream& ins = s.ins;
  InsStream win;
  for (std::size_t i = 0; i < ins.size(); ++i) {
    if (ins.t[i] < t_lo || ins.t[i] > t_hi) {
      ++rep->outside_window;
      continue;
    }
    win.t.push_back(ins.t[i]);
    win.p.push_back(ins.p[i]);
    win.q.push_back(ins.q[i]);
    win.r.push_back(ins.r[i]);
    win.psi.push_back(ins.psi[i]);
    win.theta.push_back(ins.theta[i]);
    win.phi.push_back(ins.phi[i]);
    win.ax.push_back(ins.ax[i]);
    win.ay.push_back(ins.ay[i]);
    win.az.push_back(ins.az[i]);
  }
  if (win.size() < 10) {
    throw InputError("only " + std::to_string(win.size()) +
                     " usable INS samples in the fitted window [" + Fmt(t_lo) + ", " + Fmt(t_hi) +
                     "] s (GNSS and airspeed must cover it); the fit needs at least 10");
  }
  return win;
}

// Attitude, ground velocity and body rates at every windowed INS row: from the flight-path
// reconstruction when enabled, else the INS values with the GNSS velocity interpolated.
struct Kinematics {
  std::vector<Vec3d> euler, v_ground, omega;
};

Kinematics AttitudeAndGroundVelocity(const InsStream& win, const GnssStream& gnss,
                                     const FitOptions& options, FitDataReport* rep) {
  Kinematics k{std::vector<Vec3d>(win.size()), std::vector<Vec3d>(win.size()),
               std::vector<Vec3d>(win.size())};
  if (options.reconstruction.enabled && win.size() >= 2) {
    const ReconstructedPath path = ReconstructFlightPath(win, gnss, options.reconstruction);
    k.euler = path.euler;
    k.v_ground = path.v_ground_ned;
    k.omega = path.omega_body;
    rep->reconstructed_gyro_bias_rad_s = path.gyro_bias_rad_s;
    rep->reconstructed_accel_bias_m_s2 = path.accel_bias_m_s2;
    return k;
  }
  const double gnss_gap = std::max(1.0, 5.0 * MedianStep(gnss.t));
  std::size_t h = 0;
  for (std::size_t i = 0; i < win.size(); ++i) {
    k.euler[i] = Vec3d(win.psi[i], win.theta[i], win.phi[i]);
    k.omega[i] = Vec3d(win.p[i], win.q[i], win.r[i]);
    std::size_t h1 = h, h2 = h;
    k.v_ground[i] = Vec3d(Interp(gnss.t, gnss.vn, win.t[i], gnss_gap, &h),
                          Interp(gnss.t, gnss.ve, win.t[i], gnss_gap, &h1),
                          Interp(gnss.t, gnss.vd, win.t[i], gnss_gap, &h2));
  }
  return k;
}

// Angular acceleration: the least-squares slope of the rates over a centred window of `window_s`
// (Savitzky-Golay, degree 1). ok[i] is false where the window does not fit in the data or holds
// fewer than 3 samples.
void AngularAccelerations(const std::vector<double>& t, const std::vector<Vec3d>& omega,
                          double window_s, std::vector<Vec3d>* omega_dot, std::vector<bool>* ok) {
  const double half = 0.5 * window_s;
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ti = t[i];
    if (ti - half < t.front() || ti + half > t.back()) {
      (*ok)[i] = false;
      continue;
    }
    while (t[lo] < ti - half) ++lo;
    while (hi + 1 < t.size() && t[hi + 1] <= ti + half) ++hi;
    if (hi - lo < 2) {
      (*ok)[i] = false;
      continue;
    }
    double tm = 0.0;
    Vec3d wm = Vec3d::Zero();
    for (std::size_t k = lo; k <= hi; ++k) {
      tm += t[k];
      wm += omega[k];
    }
    const double cnt = static_cast<double>(hi - lo + 1);
    tm /= cnt;
    wm /= cnt;
    double stt = 0.0;
    Vec3d stw = Vec3d::Zero();
    for (std::size_t k = lo; k <= hi; ++k) {
      stt += (t[k] - tm) * (t[k] - tm);
      stw += (t[k] - tm) * (omega[k] - wm);
    }
    (*omega_dot)[i] = stw / stt;
  }
}

// The fit's samples: every `sample_stride`-th windowed INS row with the controls, airspeed and vanes
// interpolated to it; a row whose interpolation falls in a gap (or lacks its angular acceleration)
// is left out and counted in rep.outside_window. The true wind too when the log has it.
void InterpolateSamples(const FiniteStreams& s, const InsStream& win, const Kinematics& k,
                        const std::vector<Vec3d>& omega_dot, const std::vector<bool>& omega_dot_ok,
                        const FlightLog& log, const FitOptions& options, FitData* data) {
  const AirspeedStream& air = s.air;
  const ControlStream& ctl = s.ctl;
  const VaneStream& vanes = s.vanes;
  const double air_gap = air.size() > 1 ? std::max(0.05, 5.0 * MedianStep(air.t)) : 1.0;
  const double ctl_gap = ctl.size() > 1 ? std::max(0.05, 5.0 * MedianStep(ctl.t)) : 1.0;
  const double vane_gap = vanes.size() > 1 ? std::max(0.05, 5.0 * MedianStep(vanes.t)) : 1.0;
  std::size_t ha = 0, hc0 = 0, hc1 = 0, hc2 = 0, hv0 = 0, hv1 = 0, ht0 = 0, ht1 = 0, ht2 = 0;
  const bool truth = log.has_truth() && log.truth.wn.size() == log.truth.size() &&
                     log.truth.we.size() == log.truth.size() &&
                     log.truth.wd.size() == log.truth.size();
  for (std::size_t i = 0; i < win.size(); i += static_cast<std::size_t>(options.sample_stride)) {
    const double t = win.t[i];
    FitSample smp;
    smp.t_s = t;
    smp.euler = k.euler[i];
    smp.r_body_ned = RotationNedFromBody(k.euler[i](0), k.euler[i](1), k.euler[i](2)).transpose();
    smp.v_ground_ned = k.v_ground[i];
    smp.omega_body = k.omega[i];
    smp.omega_dot_body = omega_dot[i];
    smp.specific_force_body = Vec3d(win.ax[i], win.ay[i], win.az[i]);
    if (ctl.size() == 1) {
      smp.controls = {ctl.delta_a[0], ctl.delta_e[0], ctl.delta_p[0]};
    } else {
      smp.controls.delta_a = Interp(ctl.t, ctl.delta_a, t, ctl_gap, &hc0);
      smp.controls.delta_e = Interp(ctl.t, ctl.delta_e, t, ctl_gap, &hc1);
      smp.controls.delta_p = Interp(ctl.t, ctl.delta_p, t, ctl_gap, &hc2);
    }
    smp.airspeed_m_s = air.size() > 0 ? Interp(air.t, air.v, t, air_gap, &ha) : 0.0;
    if (data->has_vanes) {
      smp.alpha_vane_rad = Interp(vanes.t, vanes.alpha, t, vane_gap, &hv0);
      smp.beta_vane_rad = Interp(vanes.t, vanes.beta, t, vane_gap, &hv1);
    }
    const bool ok = omega_dot_ok[i] && smp.v_ground_ned.allFinite() &&
                    std::isfinite(smp.controls.delta_a) && std::isfinite(smp.controls.delta_e) &&
                    std::isfinite(smp.controls.delta_p) &&
                    (!options.residuals.airspeed || std::isfinite(smp.airspeed_m_s)) &&
                    (!data->has_vanes ||
                     (std::isfinite(smp.alpha_vane_rad) && std::isfinite(smp.beta_vane_rad)));
    if (!ok) {
      ++data->report.outside_window;
      continue;
    }
    data->samples.push_back(smp);
    if (truth) {
      data->truth_wind_ned.emplace_back(Interp(log.truth.t, log.truth.wn, t, 1.0, &ht0),
                                        Interp(log.truth.t, log.truth.we, t, 1.0, &ht1),
                                        Interp(log.truth.t, log.truth.wd, t, 1.0, &ht2));
    }
  }
  data->report.samples = data->samples.size();
  if (data->samples.size() < 10) {
    throw InputError("only " + std::to_string(data->samples.size()) +
                     " usable samples after interpolation (gaps in the GNSS, airspeed or control "
                     "records); the fit needs at least 10");
  }
}

// Air density: the fit config's, else the log's (its density, else ISA at its altitude).
void SetAirDensity(const FlightLog& log, const FitOptions& options, FitData* data) {
  if (options.density_kg_m3 > 0.0) {
    data->density_kg_m3 = options.density_kg_m3;
    data->report.density_source = "fit config air.density_kg_m3";
    return;
  }
  if (const std::optional<double> rho = MetadataDensity(log)) {
    data->density_kg_m3 = *rho;
    data->report.density_source = kMetadataDensitySource;
  } else if (const std::optional<double> h = MetadataAltitude(log)) {
    data->density_kg_m3 = IsaDensity(*h);
    data->report.density_source = "ISA at the log metadata altitude_m = " + Fmt(*h, 6) + " m";
  } else {
    throw InputError(
        "the flight log has no 'density_kg_m3' or 'altitude_m' metadata; set air.density_kg_m3 in "
        "the fit config");
  }
}

}  // namespace

FitData PrepareFitData(const FlightLog& log, const FitOptions& options) {
  CheckFitLog(log, options);
  FitData data;
  const FiniteStreams s = KeepFiniteRows(log, &data.report);
  if (options.residuals.vanes == UseChannel::kYes && s.vanes.size() == 0) {
    throw InputError("residuals.vanes is 'yes' but the flight log has no vane samples (columns " +
                     GroupColumns(FlightLogGroup::kVanes) + ")");
  }
  data.has_vanes = options.residuals.vanes != UseChannel::kNo && s.vanes.size() > 0;
  const InsStream win = InsWithinWindow(s, options, &data.report);
  const Kinematics k = AttitudeAndGroundVelocity(win, s.gnss, options, &data.report);
  std::vector<Vec3d> omega_dot(win.size(), Vec3d::Zero());
  std::vector<bool> omega_dot_ok(win.size(), true);
  data.has_omega_dot = options.residuals.moments;
  if (options.residuals.moments) {
    AngularAccelerations(win.t, k.omega, options.residuals.angular_accel_window_s, &omega_dot,
                         &omega_dot_ok);
  }
  InterpolateSamples(s, win, k, omega_dot, omega_dot_ok, log, options, &data);
  SetAirDensity(log, options, &data);
  return data;
}

void SplitFitData(const FitData& all, double validation_fraction, FitData* fit,
                  FitData* validation) {
  const double t0 = all.t_begin(), t1 = all.t_end();
  const double t_split = t1 - validation_fraction * (t1 - t0);
  *fit = FitData{};
  *validation = FitData{};
  for (FitData* d : {fit, validation}) {
    d->density_kg_m3 = all.density_kg_m3;
    d->has_vanes = all.has_vanes;
    d->has_omega_dot = all.has_omega_dot;
    d->report = all.report;
  }
  const bool truth = all.truth_wind_ned.size() == all.samples.size();
  for (std::size_t i = 0; i < all.samples.size(); ++i) {
    FitData* d = (validation_fraction > 0.0 && all.samples[i].t_s > t_split) ? validation : fit;
    d->samples.push_back(all.samples[i]);
    if (truth) d->truth_wind_ned.push_back(all.truth_wind_ned[i]);
  }
  fit->report.samples = fit->samples.size();
  validation->report.samples = validation->samples.size();
}

ExcitationSummary SummarizeExcitation(const FitData& data) {
  ExcitationSummary e;
  const std::size_t n = data.samples.size();
  if (n < 2) return e;
  e.duration_s = data.t_end() - data.t_begin();
  std::vector<double> t(n), de(n), da(n), dp(n), q(n), p(n), v(n);
  double unwrapped = data.samples[0].euler(0), lo = unwrapped, hi = unwrapped;
  for (std::size_t i = 0; i < n; ++i) {
    const FitSample& s = data.samples[i];
    t[i] = s.t_s;
    de[i] = s.controls.delta_e;
    da[i] = s.controls.delta_a;
    dp[i] = s.controls.delta_p;
    q[i] = s.omega_body(1);
    p[i] = s.omega_body(0);
    v[i] = s.airspeed_m_s;
    e.max_bank_deg = std::max(e.max_bank_deg, std::abs(s.euler(2)) * kRadToDeg);
    if (i > 0) {
      unwrapped += WrapPi(s.euler(0) - data.samples[i - 1].euler(0));
      lo = std::min(lo, unwrapped);
      hi = std::max(hi, unwrapped);
    }
  }
  e.heading_span_deg = (hi - lo) * kRadToDeg;
  e.elevator_std_deg = BinnedStdDev(t, de, 0.5) * kRadToDeg;
  e.pitch_rate_std_deg_s = BinnedStdDev(t, q, 0.5) * kRadToDeg;
  e.aileron_std_deg = BinnedStdDev(t, da, 0.5) * kRadToDeg;
  e.roll_rate_std_deg_s = BinnedStdDev(t, p, 0.5) * kRadToDeg;
  e.throttle_std = BinnedStdDev(t, dp, 0.5);
  e.airspeed_std_m_s = BinnedStdDev(t, v, 2.0);
  return e;
}

std::vector<std::string> DataVolumeWarnings(const FitData& data, const FitOptions& o) {
  std::vector<std::string> w;
  const std::size_t n = data.samples.size();
  if (n < 2) return {"fewer than 2 samples"};
  const ExcitationSummary e = SummarizeExcitation(data);
  using E = ExcitationSummary;
  if (e.duration_s < E::kMinDurationS) {
    w.push_back("log too short: " + Fmt(e.duration_s) +
                " s of usable data in the fitted window (at least " + Fmt(E::kMinDurationS) +
                " s recommended)");
  }
  std::size_t unknowns = o.free_params.size();
  if (o.wind.model == WindModel::kConstant) unknowns += 3;
  if (o.wind.model == WindModel::kPiecewiseLinear) {
    unknowns += 3 * (static_cast<std::size_t>(std::ceil(e.duration_s / o.wind.segment_s)) + 1);
  }
  for (bool b : o.biases.accel_axes) unknowns += b ? 1 : 0;
  unknowns += o.biases.airspeed_scale ? 1 : 0;
  std::size_t channels = (o.residuals.specific_force ? 3 : 0) + (o.residuals.airspeed ? 1 : 0) +
                         (o.residuals.moments ? 3 : 0);
  if (data.has_vanes && o.residuals.vanes != UseChannel::kNo) channels += 2;
  if (n * channels < 20 * unknowns) {
    w.push_back("few data: " + std::to_string(n) + " samples x " + std::to_string(channels) +
                " channels for " + std::to_string(unknowns) +
                " unknowns (at least 20 residuals per unknown recommended)");
  }
  return w;
}

}  // namespace aerosens::identification
