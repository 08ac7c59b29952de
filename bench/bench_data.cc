#include "bench/bench_data.h"

#include <sys/resource.h>

#include <cstdint>
#include <memory>
#include <string>

#include "core/common/error.h"
#include "core/estimation/run_estimators.h"
#include "core/sim/simulator.h"

namespace aerosens::bench {
namespace {

constexpr double kTimeTolerance_s = 1e-9;  // as in RunEkf
constexpr std::uint64_t kSeed = 1;

std::unique_ptr<PreparedFlight> Build() {
  auto p = std::make_unique<PreparedFlight>();
  p->scenario = LoadScenario(SteadyScenarioPath());
  p->log = Simulate(p->scenario, kSeed);
  p->estimator_aircraft = p->scenario.truth_aircraft;
  if (!p->scenario.estimator_config.empty())
    p->options = LoadEstimatorOptions(p->scenario.estimator_config);
  p->rho_kg_m3 = EstimatorAirDensity(p->log, p->options.ekf);

  const FlightLog& log = p->log;
  const InsStream& ins = log.ins;
  if (!log.has_truth() || log.truth.size() != ins.size()) {
    throw JobError("bench: the prepared log must have truth at every INS sample");
  }
  std::size_t ig = 0, ia = 0, ic = 0;
  Controls<double> u_prev;
  Vec3d gnss_held = Vec3d::Zero();
  p->steps.reserve(ins.size());
  for (std::size_t i = 0; i < ins.size(); ++i) {
    const double t = ins.t[i];
    EkfStepInput s;
    s.dt_s = i == 0 ? 0.0 : t - ins.t[i - 1];
    while (ic < log.controls.size() && log.controls.t[ic] <= t + kTimeTolerance_s) ++ic;
    if (ic == 0) throw JobError("bench: no control sample at the first INS time");
    s.u = Controls<double>{log.controls.delta_a[ic - 1], log.controls.delta_e[ic - 1],
                           log.controls.delta_p[ic - 1]};
    s.u_prev = i == 0 ? s.u : u_prev;
    u_prev = s.u;
    s.rates_rad_s = Vec3d(ins.p[i], ins.q[i], ins.r[i]);
    s.euler_rad = Vec3d(ins.psi[i], ins.theta[i], ins.phi[i]);
    s.specific_force_m_s2 = Vec3d(ins.ax[i], ins.ay[i], ins.az[i]);
    for (; ia < log.airspeed.size() && log.airspeed.t[ia] <= t + kTimeTolerance_s; ++ia) {
      s.has_airspeed = true;
      s.airspeed_m_s = log.airspeed.v[ia];
    }
    for (; ig < log.gnss.size() && log.gnss.t[ig] <= t + kTimeTolerance_s; ++ig) {
      s.has_gnss = true;
      gnss_held = Vec3d(log.gnss.vn[ig], log.gnss.ve[ig], log.gnss.vd[ig]);
    }
    s.gnss_ned_m_s = gnss_held;
    p->steps.push_back(s);
  }

  const TruthStream& tr = log.truth;
  p->x0 << tr.u[0], tr.v[0], tr.w[0], tr.p[0], tr.q[0], tr.r[0], tr.psi[0], tr.theta[0], tr.phi[0],
      tr.wn[0], tr.we[0], tr.wd[0];
  p->warm_ekf =
      std::make_unique<Ekf>(EkfModelConstants(p->estimator_aircraft, p->rho_kg_m3), p->options.ekf);
  p->warm_ekf->Initialize(p->x0);
  if (p->steps.size() < 2 * kWarmupSteps) throw JobError("bench: the prepared log is too short");
  const OffsetOptions offsets;  // CL0 and CD0
  p->warm_offsets_ekf = std::make_unique<EkfT<2>>(
      EkfModelConstants(p->estimator_aircraft, p->rho_kg_m3), p->options.ekf, offsets);
  StateVectorOf<2> x0_offsets = StateVectorOf<2>::Zero();
  x0_offsets.head<State::kSize>() = p->x0;
  p->warm_offsets_ekf->Initialize(x0_offsets);
  for (std::size_t k = 1; k <= kWarmupSteps; ++k) {
    if (!EkfFullStep(p->steps[k], p->warm_ekf.get())) {
      throw JobError("bench: the filter diverged during warm-up: " + p->warm_ekf->reason());
    }
    if (!EkfFullStep(p->steps[k], p->warm_offsets_ekf.get())) {
      throw JobError("bench: the offsets filter diverged during warm-up: " +
                     p->warm_offsets_ekf->reason());
    }
  }
  return p;
}

}  // namespace

std::int64_t MinorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

std::string SteadyScenarioPath() {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/scenarios/steady.yaml";
}

const PreparedFlight& Prepared() {
  static const std::unique_ptr<PreparedFlight> prepared = Build();
  return *prepared;
}

}  // namespace aerosens::bench
