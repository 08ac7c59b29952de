#include "core/estimation/direct.h"

#include <cmath>

#include "core/aircraft/aero_model.h"
#include "core/math/rotations.h"

namespace aerosens {
namespace {

constexpr double kTimeTolerance_s = 1e-9;

}  // namespace

EstimateSeries RunDirect(const FlightLog& log, const Aircraft& ac, const DirectOptions& options) {
  EstimateSeries out;
  RunDirectInto(log, ac, options, &out);
  return out;
}

void RunDirectInto(const FlightLog& log, const Aircraft& ac, const DirectOptions& options,
                   EstimateSeries* out_series) {
  EstimateSeries& out = *out_series;
  out.Clear();
  out.status = "ok";
  out.reason.clear();
  if (!options.enabled) {
    out.status = "unavailable";
    out.reason = "direct calculation disabled in the estimator config";
    return;
  }
  if (!log.has_vanes()) {
    out.status = "unavailable";
    out.reason = "the log has no vane stream (alpha, beta); the direct calculation needs vanes";
    return;
  }
  const InsStream& ins = log.ins;
  const GnssStream& gnss = log.gnss;
  const AirspeedStream& air = log.airspeed;
  const VaneStream& vanes = log.vanes;
  const ControlStream& ctl = log.controls;
  out.Reserve(ins.size());

  std::size_t ia = 0, iv = 0, ig = 0, ic = 0;
  bool have_air = false, have_vane = false, have_gnss = false, have_ctl = false;
  for (std::size_t i = 0; i < ins.size(); ++i) {
    const double t = ins.t[i];
    if (!std::isfinite(t)) continue;
    for (; ia < air.size() && air.t[ia] <= t + kTimeTolerance_s; ++ia) have_air = true;
    for (; iv < vanes.size() && vanes.t[iv] <= t + kTimeTolerance_s; ++iv) have_vane = true;
    for (; ig < gnss.size() && gnss.t[ig] <= t + kTimeTolerance_s; ++ig) have_gnss = true;
    for (; ic < ctl.size() && ctl.t[ic] <= t + kTimeTolerance_s; ++ic) have_ctl = true;
    if (!have_air || !have_vane || !have_gnss) continue;
    // Latest samples at or before t are at index - 1.
    const double v = air.v[ia - 1];
    const double alpha = vanes.alpha[iv - 1];
    const double beta = vanes.beta[iv - 1];
    const std::size_t g0 = ig - 1;
    Vec3d v_ground(gnss.vn[g0], gnss.ve[g0], gnss.vd[g0]);
    if (options.gnss_alignment == GnssAlignment::kInterpolate && ig < gnss.size()) {
      const double t0 = gnss.t[g0], t1 = gnss.t[ig];
      const Vec3d v1(gnss.vn[ig], gnss.ve[ig], gnss.vd[ig]);
      const double s = (t - t0) / (t1 - t0);
      v_ground += s * (v1 - v_ground);
    }
    const Vec3d euler(ins.psi[i], ins.theta[i], ins.phi[i]);
    if (!std::isfinite(v) || !std::isfinite(alpha) || !std::isfinite(beta) ||
        !v_ground.allFinite() || !euler.allFinite()) {
      continue;
    }
    const Vec3d v_air_body = AirVelocityBody(v, alpha, beta);
    const Vec3d wind = v_ground - RotationNedFromBody(euler(0), euler(1), euler(2)) * v_air_body;
    out.t.push_back(t);
    out.wn.push_back(wind(0));
    out.we.push_back(wind(1));
    out.wd.push_back(wind(2));
    out.airspeed.push_back(v);
    out.alpha.push_back(alpha);
    out.beta.push_back(beta);
    Controls<double> u;
    if (have_ctl)
      u = Controls<double>{ctl.delta_a[ic - 1], ctl.delta_e[ic - 1], ctl.delta_p[ic - 1]};
    const AirData<double> air_data{v, alpha, beta};
    const AeroCoefficientsAt<double> c =
        EvaluateCoefficients(ac, ac.params, air_data, Vec3d(ins.p[i], ins.q[i], ins.r[i]), u);
    out.cl.push_back(c.CL);
    out.cd.push_back(c.CD);
  }
  if (out.size() == 0) {
    out.status = "unavailable";
    out.reason = "no INS time has airspeed, vane and GNSS samples at or before it";
  }
}

}  // namespace aerosens
