// Preparation of fit samples from a FlightLog (interpolation, non-finite rows, missing streams,
// density, window and stride, excitation warnings) and parsing of the fit options.
#include "identification/fit_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/aircraft/parameters.h"
#include "core/atmosphere/isa.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/flight_log/flight_log_csv.h"
#include "identification/fit_job.h"
#include "identification/fit_options.h"
#include "identification/identifiability.h"

namespace aerosens::identification {
namespace {

// Straight level flight: INS, airspeed and controls at 100 Hz, GNSS at 10 Hz with a ramp in north
// velocity (15 + 0.1 t m/s) so that interpolation can be checked.
FlightLog LevelLog(double duration_s = 20.0) {
  FlightLog log;
  log.metadata["density_kg_m3"] = "1.2";
  const int n = static_cast<int>(std::lround(duration_s * 100.0));
  for (int k = 0; k <= n; ++k) {
    const double t = 0.01 * k;
    log.ins.t.push_back(t);
    log.ins.p.push_back(0.0);
    log.ins.q.push_back(0.0);
    log.ins.r.push_back(0.0);
    log.ins.psi.push_back(0.3);
    log.ins.theta.push_back(0.05);
    log.ins.phi.push_back(0.0);
    log.ins.ax.push_back(0.2);
    log.ins.ay.push_back(0.0);
    log.ins.az.push_back(-9.8);
    log.airspeed.t.push_back(t);
    log.airspeed.v.push_back(16.8);
    log.controls.t.push_back(t);
    log.controls.delta_a.push_back(0.0);
    log.controls.delta_e.push_back(0.02);
    log.controls.delta_p.push_back(0.4);
    if (k % 10 == 0) {
      log.gnss.t.push_back(t);
      log.gnss.vn.push_back(15.0 + 0.1 * t);
      log.gnss.ve.push_back(5.0);
      log.gnss.vd.push_back(0.0);
    }
  }
  return log;
}

FitOptions NoReconstruction() {
  FitOptions o;
  o.free_params = {kCL0, kCLalpha, kCD0};
  o.reconstruction.enabled = false;
  return o;
}

TEST(PrepareFitData, InterpolatesGnssToTheInsTimes) {
  const FitData d = PrepareFitData(LevelLog(), NoReconstruction());
  ASSERT_EQ(d.samples.size(), 2001u);
  EXPECT_DOUBLE_EQ(d.density_kg_m3, 1.2);
  const FitSample& s = d.samples[1234];
  EXPECT_NEAR(s.t_s, 12.34, 1e-12);
  EXPECT_NEAR(s.v_ground_ned(0), 15.0 + 0.1 * 12.34, 1e-9);
  EXPECT_NEAR(s.v_ground_ned(1), 5.0, 1e-12);
  EXPECT_NEAR(s.controls.delta_p, 0.4, 1e-12);
  EXPECT_NEAR(s.airspeed_m_s, 16.8, 1e-12);
  // R_body_ned is the transpose of R_ned_body(psi, theta, phi).
  EXPECT_NEAR(s.r_body_ned(0, 0), std::cos(0.05) * std::cos(0.3), 1e-12);
}

TEST(PrepareFitData, SkipsAndCountsNonFiniteRows) {
  FlightLog log = LevelLog();
  log.ins.ax[50] = std::nan("");
  log.ins.psi[51] = std::numeric_limits<double>::infinity();
  log.gnss.vn[3] = std::nan("");
  log.airspeed.v[700] = std::nan("");
  const FitData d = PrepareFitData(log, NoReconstruction());
  EXPECT_EQ(d.report.skipped_ins_rows, 2u);
  EXPECT_EQ(d.report.skipped_gnss_rows, 1u);
  EXPECT_EQ(d.report.skipped_airspeed_rows, 1u);
  EXPECT_EQ(d.samples.size(), 2001u - 2u);
  bool found = false;
  for (const auto& w : d.report.warnings)
    found = found || w == "skipped 2 INS rows with non-finite or out-of-bounds values";
  EXPECT_TRUE(found);
  // The GNSS gap is bridged by interpolation between its neighbours.
  EXPECT_NEAR(d.samples[300].v_ground_ned(0), 15.0 + 0.1 * d.samples[300].t_s, 1e-9);
}

// A CSV log whose INS cells read "nan" on two rows: the strict reader (estimators) rejects it, naming
// the line and column; the fit job reads it and the fit skips and counts those rows.
TEST(PrepareFitData, CsvLogWithNanRowsIsReadByTheFitAndTheRowsCounted) {
  std::ostringstream csv;
  WriteFlightLogCsv(LevelLog(), csv);
  std::vector<std::string> lines;
  {
    std::istringstream in(csv.str());
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  std::size_t header = 0;
  while (lines[header].rfind("t_s,", 0) != 0) ++header;
  std::vector<std::string> columns;
  {
    std::istringstream in(lines[header]);
    for (std::string c; std::getline(in, c, ',');) columns.push_back(c);
  }
  const auto ax_col = static_cast<std::size_t>(
      std::find(columns.begin(), columns.end(), "ins_ax_m_s2") - columns.begin());
  ASSERT_LT(ax_col, columns.size());
  const auto set_cell = [&](std::size_t row, const std::string& value) {
    std::vector<std::string> cells;
    std::istringstream in(lines[header + 1 + row]);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    cells.resize(columns.size());
    cells[ax_col] = value;
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    lines[header + 1 + row] = joined;
  };
  set_cell(40, "nan");
  set_cell(41, "NaN");
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "aerosens_fit_nan_rows.csv";
  {
    std::ofstream out(path);
    for (const auto& line : lines) out << line << "\n";
  }
  const std::size_t bad_line = header + 1 + 40 + 1;  // 1-based line of row 40
  try {
    ReadFlightLogCsv(path);
    ADD_FAILURE() << "the strict reader accepted a nan in a required stream";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string() + ":" + std::to_string(bad_line)), std::string::npos) << what;
    EXPECT_NE(what.find("ins_ax_m_s2"), std::string::npos) << what;
  }
  FitJob job;
  job.log_file = path;
  std::string description;
  const FlightLog log = AcquireFitLog(job, &description, nullptr);
  ASSERT_EQ(log.ins.t.size(), 2001u);
  EXPECT_TRUE(std::isnan(log.ins.ax[40]));
  const FitData d = PrepareFitData(log, NoReconstruction());
  EXPECT_EQ(d.report.skipped_ins_rows, 2u);
  EXPECT_EQ(d.samples.size(), 2001u - 2u);
  bool found = false;
  for (const auto& w : d.report.warnings)
    found = found || w == "skipped 2 INS rows with non-finite or out-of-bounds values";
  EXPECT_TRUE(found);
  std::filesystem::remove(path);
}

TEST(PrepareFitData, NamesTheColumnsOfAMissingStream) {
  FlightLog log = LevelLog();
  log.gnss = GnssStream{};
  try {
    PrepareFitData(log, NoReconstruction());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gnss_vn_m_s"), std::string::npos) << e.what();
  }
  log = LevelLog();
  log.controls = ControlStream{};
  EXPECT_THROW(PrepareFitData(log, NoReconstruction()), InputError);
  log = LevelLog();
  log.ins.az.pop_back();
  EXPECT_THROW(PrepareFitData(log, NoReconstruction()), InputError);
  FitOptions o = NoReconstruction();
  o.residuals.vanes = UseChannel::kYes;
  EXPECT_THROW(PrepareFitData(LevelLog(), o), InputError);
}

TEST(PrepareFitData, DensityFromMetadataAltitudeOrConfig) {
  FlightLog log = LevelLog();
  log.metadata.clear();
  try {
    PrepareFitData(log, NoReconstruction());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("air.density_kg_m3"), std::string::npos) << e.what();
  }
  log.metadata["altitude_m"] = "50";
  EXPECT_NEAR(PrepareFitData(log, NoReconstruction()).density_kg_m3, IsaDensity(50.0), 1e-12);
  FitOptions o = NoReconstruction();
  o.density_kg_m3 = 1.1;
  EXPECT_DOUBLE_EQ(PrepareFitData(log, o).density_kg_m3, 1.1);
}

TEST(PrepareFitData, WindowStrideAndSplit) {
  FitOptions o = NoReconstruction();
  o.t_start_s = 5.0;
  o.t_end_s = 15.0;
  o.sample_stride = 4;
  const FitData d = PrepareFitData(LevelLog(), o);
  EXPECT_NEAR(d.t_begin(), 5.0, 1e-9);
  EXPECT_LE(d.t_end(), 15.0);
  EXPECT_EQ(d.samples.size(), 251u);
  FitData fit, val;
  SplitFitData(d, 0.2, &fit, &val);
  EXPECT_EQ(fit.samples.size() + val.samples.size(), d.samples.size());
  EXPECT_NEAR(static_cast<double>(val.samples.size()) / d.samples.size(), 0.2, 0.01);
  EXPECT_LT(fit.t_end(), val.t_begin());
}

TEST(PrepareFitData, TooFewSamplesIsAnInputError) {
  FitOptions o = NoReconstruction();
  o.t_start_s = 5.0;
  o.t_end_s = 5.05;
  EXPECT_THROW(PrepareFitData(LevelLog(), o), InputError);
}

TEST(DataVolumeWarnings, ShortLogWarns) {
  const FitData d = PrepareFitData(LevelLog(), NoReconstruction());
  const std::vector<std::string> w = DataVolumeWarnings(d, NoReconstruction());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("log too short: 20 s"), std::string::npos) << w[0];
  EXPECT_TRUE(
      DataVolumeWarnings(PrepareFitData(LevelLog(40.0), NoReconstruction()), NoReconstruction())
          .empty());
}

// Level, straight, constant-throttle flight without vanes: each gap names exactly the estimated
// quantities it leaves undetermined (an intercept without its slope is determined; so is CD0 when
// the thrust is not estimated), and ExcitationIssues marks exactly those.
TEST(ExcitationGaps, LevelFlightNamesWhatItCannotDetermine) {
  const FitData d = PrepareFitData(LevelLog(), NoReconstruction());
  const std::vector<ExcitationGap> gaps =
      FindExcitationGaps(SummarizeExcitation(d), NoReconstruction(), d.has_vanes);
  std::map<std::string, std::vector<std::string>> by_kind;
  for (const ExcitationGap& g : gaps) by_kind[g.why.substr(0, g.why.find(" ("))] = g.quantities;
  using V = std::vector<std::string>;
  EXPECT_EQ(by_kind["no pitch excitation"], (V{"CL0", "CLalpha"}));
  EXPECT_EQ(by_kind["no heading change"], (V{"wind_n", "wind_e"}));
  EXPECT_EQ(by_kind["no banked flight"], (V{"wind_d", "CL0", "CLalpha"}));
  EXPECT_EQ(by_kind.count("no throttle excitation"), 0u);  // T_p is not estimated
  EXPECT_EQ(by_kind.count("no roll excitation"), 0u);      // nothing lateral is estimated
  EXPECT_EQ(gaps.size(), 3u);
  for (const ExcitationGap& g : gaps) {
    for (const auto& n : g.quantities) EXPECT_NE(g.Message().find(n), std::string::npos);
  }

  FitOptions with_thrust = NoReconstruction();
  with_thrust.free_params.push_back(kTp);
  bool throttle = false;
  for (const ExcitationGap& g : FindExcitationGaps(SummarizeExcitation(d), with_thrust, false)) {
    if (g.why.rfind("no throttle excitation", 0) == 0) {
      throttle = true;
      EXPECT_EQ(g.quantities, (V{"T_p", "CD0"}));
    }
  }
  EXPECT_TRUE(throttle);
  // With vanes the angle of attack is measured: no banked-flight gap.
  for (const ExcitationGap& g :
       FindExcitationGaps(SummarizeExcitation(d), NoReconstruction(), true))
    EXPECT_NE(g.why.rfind("no banked flight", 0), 0u);

  std::vector<EstimatedQuantity> q;
  for (const char* n : {"CL0", "CLalpha", "CD0", "wind_n", "wind_e", "wind_d"}) {
    q.emplace_back();
    q.back().name = n;
  }
  const std::vector<IdentifiabilityIssue> issues = ExcitationIssues(d, NoReconstruction(), &q);
  EXPECT_EQ(issues.size(), 3u);
  for (const EstimatedQuantity& x : q) EXPECT_EQ(x.identified, x.name == "CD0") << x.name;
}

TEST(FitOptions, ParsesAllSections) {
  const ConfigNode n = ConfigNode::LoadString(R"(
free: [CL0, CLalpha, CD0, T_p]
wind: {model: piecewise_linear, segment_s: 5, random_walk_m_s_per_sqrt_s: 0.5}
biases: {accelerometer: [x, z], airspeed_scale: true}
residuals: {vanes: no, moments: true, angular_accel_window_s: 0.1}
sigmas: {accel_m_s2: 0.2, vane_deg: 2}
reconstruction: {enabled: false, attitude_sigma_deg: 0.5}
loss: {type: huber, scale: 2}
bounds: {CLalpha: {lower: 1.0, upper: 8.0}}
air: {density_kg_m3: 1.15}
window: {start_s: 10, end_s: 100, sample_stride: 2}
validation: {fraction: 0.25}
covariance: {coloured_residuals: false, max_lag_s: 1}
identifiability: {correlation_threshold: 0.9}
solver: {max_iterations: 50, threads: 2, progress: false}
)",
                                              "fit.yaml");
  const FitOptions o = ParseFitOptions(n);
  n.CheckNoUnknownKeys();
  ASSERT_EQ(o.free_params.size(), 4u);
  EXPECT_EQ(o.free_params[3], kTp);
  EXPECT_EQ(o.wind.model, WindModel::kPiecewiseLinear);
  EXPECT_DOUBLE_EQ(o.wind.segment_s, 5.0);
  EXPECT_TRUE(o.biases.accel_axes[0]);
  EXPECT_FALSE(o.biases.accel_axes[1]);
  EXPECT_TRUE(o.biases.accel_axes[2]);
  EXPECT_TRUE(o.biases.airspeed_scale);
  EXPECT_EQ(o.residuals.vanes, UseChannel::kNo);
  EXPECT_TRUE(o.residuals.moments);
  EXPECT_NEAR(o.sigmas.vane_rad, 2.0 * kDegToRad, 1e-15);
  EXPECT_FALSE(o.reconstruction.enabled);
  EXPECT_EQ(o.loss.type, LossType::kHuber);
  EXPECT_DOUBLE_EQ(EffectiveBound(o, kCLalpha).lower, 1.0);
  EXPECT_DOUBLE_EQ(EffectiveBound(o, kCD0).lower, 0.0);  // default physics bound kept
  EXPECT_DOUBLE_EQ(o.density_kg_m3, 1.15);
  EXPECT_EQ(o.sample_stride, 2);
  EXPECT_DOUBLE_EQ(o.validation_fraction, 0.25);
  EXPECT_FALSE(o.covariance.coloured_residuals);
  EXPECT_EQ(o.solver.threads, 2);
}

TEST(FitOptions, UnknownCoefficientListsValidNames) {
  const ConfigNode n = ConfigNode::LoadString("free: [CL0, CLalfa]\n", "fit.yaml");
  try {
    ParseFitOptions(n);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fit.yaml:1"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown coefficient 'CLalfa'"), std::string::npos) << m;
    EXPECT_NE(m.find("valid names: CL0, CLalpha"), std::string::npos) << m;
  }
  EXPECT_THROW(ParseFreeList("CL0,CLalfa", "--free"), InputError);
  EXPECT_THROW(ParseFreeList("CL0,CL0", "--free"), InputError);
  const std::vector<int> ok = ParseFreeList(" CL0, CLalpha ,CD0", "--free");
  EXPECT_EQ(ok, (std::vector<int>{kCL0, kCLalpha, kCD0}));
}

TEST(FitOptions, BadValuesNameFileLineAndKey) {
  const auto fails_with = [](const std::string& yaml, const std::string& needle) {
    const ConfigNode n = ConfigNode::LoadString(yaml, "fit.yaml");
    try {
      ParseFitOptions(n);
      FAIL() << "expected InputError for " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails_with("wind: {model: gusty}\n", "wind.model");
  fails_with("wind: {segment_s: -1}\n", "wind.segment_s");
  fails_with("wind: {segmnt_s: 1}\n", "unknown key 'wind.segmnt_s'");
  fails_with("biases: {accelerometer: [w]}\n", "unknown accelerometer axis");
  fails_with("validation: {fraction: 1.5}\n", "validation.fraction");
  fails_with("bounds: {CLalpha: {lower: 5, upper: 1}}\n", "must be below upper");
  fails_with("bounds: {CLalfa: {lower: 5}}\n", "unknown coefficient 'CLalfa'");
  fails_with("loss: {type: huber, scale: 0}\n", "loss.scale");
}

}  // namespace
}  // namespace aerosens::identification
