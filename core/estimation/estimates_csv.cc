#include "core/estimation/estimates_csv.h"

#include <array>
#include <limits>
#include <ostream>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/csv.h"
#include "core/estimation/nis_consistency.h"

namespace aerosens {
namespace {

const char* const kSeriesColumns[] = {"wn_m_s",    "we_m_s",   "wd_m_s", "airspeed_m_s",
                                      "alpha_rad", "beta_rad", "cl",     "cd"};
const char* const kEkfStateColumns[] = {"u_m_s",   "v_m_s",        "w_m_s",        "p_rad_s",
                                        "q_rad_s", "r_rad_s",      "psi_rad",      "theta_rad",
                                        "phi_rad", "sigma_wn_m_s", "sigma_we_m_s", "sigma_wd_m_s"};

void SeriesCells(const EstimateSeries& s, std::size_t i, CsvWriter* w) {
  for (const std::vector<double>* v :
       {&s.wn, &s.we, &s.wd, &s.airspeed, &s.alpha, &s.beta, &s.cl, &s.cd}) {
    w->Cell((*v)[i]);
  }
}

void EmptyCells(std::size_t n, CsvWriter* w) {
  for (std::size_t k = 0; k < n; ++k) w->EmptyCell();
}

}  // namespace

std::vector<std::string> EstimatesCsvColumns(const Estimates& estimates) {
  std::vector<std::string> c;
  for (const char* name : kSeriesColumns) c.push_back(std::string("ekf_") + name);
  for (const char* name : kEkfStateColumns) c.push_back(std::string("ekf_") + name);
  for (int s = 0; s < kNumEkfSensors; ++s)
    c.push_back(std::string("ekf_nis_") + EkfSensorName(static_cast<EkfSensor>(s)));
  for (int s = 0; s < kNumEkfSensors; ++s)
    c.push_back(std::string("ekf_nis_ratio_") + EkfSensorName(static_cast<EkfSensor>(s)));
  for (const char* name : kSeriesColumns) c.push_back(std::string("ekf_amae_") + name);
  for (const char* name : kSeriesColumns) c.push_back(std::string("direct_") + name);
  for (const char* name : kSeriesColumns) c.push_back(std::string("ekf_offsets_") + name);
  for (const OffsetSeries& o : estimates.offsets) {
    c.push_back("ekf_offsets_d" + o.name);
    c.push_back("ekf_offsets_d" + o.name + "_sigma");
  }
  if (!estimates.offsets.empty()) {
    for (int s = 0; s < kNumEkfSensors; ++s)
      c.push_back(std::string("ekf_offsets_nis_ratio_") + EkfSensorName(static_cast<EkfSensor>(s)));
  }
  for (const char* name : kSeriesColumns) c.push_back(std::string("ekf_offsets_amae_") + name);
  return c;
}

void WriteEstimatesCsv(const Estimates& e, std::ostream& out) {
  CsvWriter w(&out);
  const EkfDiagnostics& d = e.ekf_diagnostics;
  w.Comment("aerosens estimates");
  w.Comment("format_version: " + std::to_string(kEstimatesFormatVersion));
  w.Comment("rho_kg_m3: " + FormatDouble(d.rho_kg_m3));
  w.Comment("rho_source: " + d.rho_source);
  for (const auto& [name, s] : {std::pair<const char*, const EstimateSeries*>{"ekf", &e.ekf},
                                {"ekf_amae", &e.ekf_amae},
                                {"direct", &e.direct},
                                {"ekf_offsets", &e.ekf_offsets},
                                {"ekf_offsets_amae", &e.ekf_offsets_amae}}) {
    w.Comment(std::string(name) + "_status: " + s->status);
    if (!s->reason.empty()) w.Comment(std::string(name) + "_reason: " + s->reason);
  }
  const EkfDiagnostics& od = e.ekf_offsets_diagnostics;
  const bool has_offsets = e.ekf_offsets.status != "unavailable";
  for (const auto& [prefix, diag] :
       {std::pair<const char*, const EkfDiagnostics*>{"ekf", &d}, {"ekf_offsets", &od}}) {
    if (diag == &od && !has_offsets) continue;
    const std::string p = prefix;
    w.Comment(p + "_steps: " + std::to_string(diag->steps));
    for (int s = 0; s < kNumEkfSensors; ++s) {
      const std::string sensor = EkfSensorName(static_cast<EkfSensor>(s));
      const auto i = static_cast<std::size_t>(s);
      w.Comment(p + "_mean_nis_" + sensor + ": " + FormatDouble(diag->mean_nis[i]));
      w.Comment(p + "_fusions_" + sensor + ": " + std::to_string(diag->fusions[i]));
      w.Comment(p + "_skipped_rows_" + sensor + ": " + std::to_string(diag->skipped_rows[i]));
    }
    w.Comment(p + "_skipped_ins_samples: " + std::to_string(diag->skipped_ins_samples));
    w.Comment(p + "_held_controls: " + std::to_string(diag->held_controls));
  }
  for (const OffsetSeries& o : e.offsets)
    w.Comment("ekf_offsets_d" + o.name + "_prior_sigma: " + FormatDouble(o.prior_sigma));
  // The windowed NIS ratios (core/estimation/nis_consistency.h) of both filters.
  const double window_s = NisConsistencyOptions{}.window_s;
  w.Comment("nis_ratio_window_s: " + FormatDouble(window_s));
  std::array<std::vector<double>, kNumEkfSensors> ratio, offsets_ratio;
  for (int s = 0; s < kNumEkfSensors; ++s) {
    const auto i = static_cast<std::size_t>(s);
    WindowedNisRatio(e.ekf.t, d.nis[i], kEkfSensorRows[i], window_s, &ratio[i]);
    if (!e.offsets.empty()) {
      WindowedNisRatio(e.ekf_offsets.t, od.nis[i], kEkfSensorRows[i], window_s, &offsets_ratio[i]);
    }
  }

  w.Cell("t_s");
  for (const std::string& c : EstimatesCsvColumns(e)) w.Cell(c);
  w.EndRow();

  constexpr std::size_t kSeries = std::size(kSeriesColumns);
  constexpr std::size_t kEkfExtra = std::size(kEkfStateColumns) + 2 * kNumEkfSensors;
  const std::size_t offset_columns =
      2 * e.offsets.size() + (e.offsets.empty() ? 0 : kNumEkfSensors);
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t ie = 0, ia = 0, id = 0, io = 0, ioa = 0;
  const EstimateSeries& ekf = e.ekf;
  const EstimateSeries& amae = e.ekf_amae;
  const EstimateSeries& direct = e.direct;
  const EstimateSeries& offsets = e.ekf_offsets;
  const EstimateSeries& offsets_amae = e.ekf_offsets_amae;
  while (ie < ekf.size() || ia < amae.size() || id < direct.size() || io < offsets.size() ||
         ioa < offsets_amae.size()) {
    const double te = ie < ekf.size() ? ekf.t[ie] : inf;
    const double ta = ia < amae.size() ? amae.t[ia] : inf;
    const double td = id < direct.size() ? direct.t[id] : inf;
    const double to = io < offsets.size() ? offsets.t[io] : inf;
    const double toa = ioa < offsets_amae.size() ? offsets_amae.t[ioa] : inf;
    const double t = std::min({te, ta, td, to, toa});
    w.Cell(t);
    if (te == t) {
      SeriesCells(ekf, ie, &w);
      for (const std::vector<double>* v : {&d.u, &d.v, &d.w, &d.p, &d.q, &d.r, &d.psi, &d.theta,
                                           &d.phi, &d.sigma_wn, &d.sigma_we, &d.sigma_wd}) {
        w.Cell((*v)[ie]);
      }
      for (const auto& nis : d.nis) w.Cell(nis[ie]);
      for (const auto& r : ratio) w.Cell(r[ie]);
      ++ie;
    } else {
      EmptyCells(kSeries + kEkfExtra, &w);
    }
    if (ta == t) {
      SeriesCells(amae, ia++, &w);
    } else {
      EmptyCells(kSeries, &w);
    }
    if (td == t) {
      SeriesCells(direct, id++, &w);
    } else {
      EmptyCells(kSeries, &w);
    }
    if (to == t) {
      SeriesCells(offsets, io, &w);
      for (const OffsetSeries& o : e.offsets) {
        w.Cell(o.value[io]);
        w.Cell(o.sigma[io]);
      }
      if (!e.offsets.empty()) {
        for (const auto& r : offsets_ratio) w.Cell(r[io]);
      }
      ++io;
    } else {
      EmptyCells(kSeries + offset_columns, &w);
    }
    if (toa == t) {
      SeriesCells(offsets_amae, ioa++, &w);
    } else {
      EmptyCells(kSeries, &w);
    }
    w.EndRow();
  }
}

void WriteEstimatesCsv(const Estimates& estimates, const std::filesystem::path& path) {
  AtomicFile file(path);
  WriteEstimatesCsv(estimates, file.stream());
  file.Commit();
}

}  // namespace aerosens
