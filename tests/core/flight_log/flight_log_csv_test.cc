// Tests of the flight-log CSV: bit-exact round trips of assorted logs, the text of a small
// hand-checked log, tolerant reading (column order, x_ extras, no truth/vanes) and one InputError
// per bad input, each naming the file, line and column.
#include "core/flight_log/flight_log_csv.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/common/error.h"
#include "core/math/random.h"
#include "tests/testing/error_of.h"

namespace aerosens {
namespace {

using ::aerosens::testing::ErrorOf;

FlightLog Read(const std::string& text) {
  std::istringstream in(text);
  return ReadFlightLogCsv(in, "test.csv");
}

std::string Write(const FlightLog& log) {
  std::ostringstream out;
  WriteFlightLogCsv(log, out);
  return out.str();
}

// Bit-for-bit comparison of two vectors (distinguishes -0 from 0 and compares NaN bits).
void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b,
                    const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i])) {
      ASSERT_TRUE(std::isnan(b[i])) << what << "[" << i << "]";
      continue;
    }
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]))
        << what << "[" << i << "]: " << a[i] << " vs " << b[i];
  }
}

// Every vector of every stream, by name, for exhaustive comparisons.
std::vector<std::pair<std::string, const std::vector<double>*>> AllVectors(const FlightLog& l) {
  std::vector<std::pair<std::string, const std::vector<double>*>> v = {
      {"ins.t", &l.ins.t},
      {"ins.p", &l.ins.p},
      {"ins.q", &l.ins.q},
      {"ins.r", &l.ins.r},
      {"ins.psi", &l.ins.psi},
      {"ins.theta", &l.ins.theta},
      {"ins.phi", &l.ins.phi},
      {"ins.ax", &l.ins.ax},
      {"ins.ay", &l.ins.ay},
      {"ins.az", &l.ins.az},
      {"gnss.t", &l.gnss.t},
      {"gnss.vn", &l.gnss.vn},
      {"gnss.ve", &l.gnss.ve},
      {"gnss.vd", &l.gnss.vd},
      {"airspeed.t", &l.airspeed.t},
      {"airspeed.v", &l.airspeed.v},
      {"controls.t", &l.controls.t},
      {"controls.da", &l.controls.delta_a},
      {"controls.de", &l.controls.delta_e},
      {"controls.dp", &l.controls.delta_p},
      {"vanes.t", &l.vanes.t},
      {"vanes.alpha", &l.vanes.alpha},
      {"vanes.beta", &l.vanes.beta}};
  const TruthStream& t = l.truth;
  const std::vector<std::pair<std::string, const std::vector<double>*>> truth = {
      {"truth.t", &t.t},
      {"pn", &t.pn},
      {"pe", &t.pe},
      {"pd", &t.pd},
      {"vn", &t.vn},
      {"ve", &t.ve},
      {"vd", &t.vd},
      {"u", &t.u},
      {"v", &t.v},
      {"w", &t.w},
      {"p", &t.p},
      {"q", &t.q},
      {"r", &t.r},
      {"psi", &t.psi},
      {"theta", &t.theta},
      {"phi", &t.phi},
      {"ax", &t.ax},
      {"ay", &t.ay},
      {"az", &t.az},
      {"wn", &t.wn},
      {"we", &t.we},
      {"wd", &t.wd},
      {"wn_p", &t.wn_profile},
      {"we_p", &t.we_profile},
      {"wd_p", &t.wd_profile},
      {"airspeed", &t.airspeed},
      {"alpha", &t.alpha},
      {"beta", &t.beta},
      {"ap.t", &l.autopilot_wind.t},
      {"ap.wn", &l.autopilot_wind.wn},
      {"ap.we", &l.autopilot_wind.we},
      {"ap.wd", &l.autopilot_wind.wd},
      {"state.t", &l.flight_state.t},
      {"state.landed", &l.flight_state.landed},
      {"cl", &t.cl},
      {"cd", &t.cd}};
  v.insert(v.end(), truth.begin(), truth.end());
  return v;
}

void ExpectSameLog(const FlightLog& a, const FlightLog& b) {
  EXPECT_EQ(a.metadata, b.metadata);
  const auto va = AllVectors(a);
  const auto vb = AllVectors(b);
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t i = 0; i < va.size(); ++i)
    ExpectSameBits(*va[i].second, *vb[i].second, va[i].first);
}

// A value with random sign, magnitude over many decades and all 52 mantissa bits in use.
// A random value of random magnitude (2^-25 to 2^15), below `bound` in magnitude when one is given
// (the column's physical bound: the reader refuses a value beyond it).
double RandomValue(Rng* rng, double bound = 0.0) {
  const double mantissa = 1.0 + rng->Uniform();
  const int top = bound > 0.0 ? static_cast<int>(std::floor(std::log2(bound))) - 1 : 14;
  const int exponent = static_cast<int>(rng->Uniform() * (top + 26)) - 25;
  const double v = std::ldexp(mantissa, exponent);
  return rng->Uniform() < 0.5 ? -v : v;
}

void Push(std::vector<double>* v, double x) { v->push_back(x); }

// A log at 100 Hz INS/airspeed/controls (times k * 0.01 as the simulator stamps them: k * 10 *
// 0.001), GNSS at irregular times with gaps, optional vanes at 50 Hz and optional truth at 100 Hz.
FlightLog RandomLog(std::uint64_t seed, bool vanes, bool truth, int n = 400,
                    bool autopilot = false) {
  Rng rng(seed, "flight_log_csv_test");
  FlightLog log;
  log.metadata["scenario"] = "steady wind, seed " + std::to_string(seed);
  log.metadata["density_kg_m3"] = "1.2191";
  log.metadata["note"] = "  leading spaces, a: colon, and trailing  ";
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k * 10) * 0.001;
    Push(&log.ins.t, t);
    // Within the physical bounds of docs/file-formats.md (35 rad/s, 2 pi rad, 50 g).
    for (auto* v : {&log.ins.p, &log.ins.q, &log.ins.r}) Push(v, RandomValue(&rng, 35.0));
    for (auto* v : {&log.ins.psi, &log.ins.theta, &log.ins.phi}) Push(v, RandomValue(&rng, 6.28));
    for (auto* v : {&log.ins.ax, &log.ins.ay, &log.ins.az}) Push(v, RandomValue(&rng, 490.0));
    Push(&log.airspeed.t, t);
    Push(&log.airspeed.v, 16.8 + rng.Gaussian());
    Push(&log.controls.t, t);
    Push(&log.controls.delta_a, RandomValue(&rng, 1.57));
    Push(&log.controls.delta_e, RandomValue(&rng, 1.57));
    Push(&log.controls.delta_p, rng.Uniform());
    if (vanes && k % 2 == 0) {
      Push(&log.vanes.t, t);
      Push(&log.vanes.alpha, RandomValue(&rng, 3.14));
      Push(&log.vanes.beta, RandomValue(&rng, 3.14));
    }
    if (truth) {
      TruthStream& tr = log.truth;
      Push(&tr.t, t);
      for (auto* v :
           {&tr.pn,       &tr.pe,    &tr.pd,   &tr.vn,         &tr.ve,         &tr.vd,
            &tr.u,        &tr.v,     &tr.w,    &tr.p,          &tr.q,          &tr.r,
            &tr.psi,      &tr.theta, &tr.phi,  &tr.ax,         &tr.ay,         &tr.az,
            &tr.wn,       &tr.we,    &tr.wd,   &tr.wn_profile, &tr.we_profile, &tr.wd_profile,
            &tr.airspeed, &tr.alpha, &tr.beta, &tr.cl,         &tr.cd}) {
        Push(v, RandomValue(&rng));
      }
    }
  }
  // GNSS: 5 Hz nominal with jittered times that fall between INS samples, and a 1.4 s gap.
  double t = 0.0;
  while (t < static_cast<double>(n) * 0.01) {
    if (!(t > 1.0 && t < 2.4)) {
      Push(&log.gnss.t, t);
      Push(&log.gnss.vn, RandomValue(&rng, 500.0));
      Push(&log.gnss.ve, RandomValue(&rng, 500.0));
      Push(&log.gnss.vd, RandomValue(&rng, 500.0));
    }
    t += 0.2 + 0.013 * rng.Uniform();
  }
  // The autopilot's horizontal-only wind estimate (down component NaN) at its own irregular times.
  for (double ta = 0.005; autopilot && ta < static_cast<double>(n) * 0.01;
       ta += 0.7 + 0.1 * rng.Uniform()) {
    Push(&log.autopilot_wind.t, ta);
    Push(&log.autopilot_wind.wn, RandomValue(&rng));
    Push(&log.autopilot_wind.we, RandomValue(&rng));
    Push(&log.autopilot_wind.wd, std::numeric_limits<double>::quiet_NaN());
  }
  // With the autopilot's data, its landed flag on changes only (landed, flying, landed).
  for (double ts : {0.0035, 1.2345, 3.5}) {
    if (!autopilot || ts >= static_cast<double>(n) * 0.01) continue;
    Push(&log.flight_state.t, ts);
    Push(&log.flight_state.landed, ts > 1.0 && ts < 3.0 ? 0.0 : 1.0);
  }
  return log;
}

TEST(FlightLogCsvTest, RoundTripIsBitExactWithTruthAndVanes) {
  const FlightLog log = RandomLog(1, true, true, 400, true);
  ASSERT_TRUE(CheckFlightLog(log).empty()) << CheckFlightLog(log);
  const FlightLog back = Read(Write(log));
  ASSERT_TRUE(back.has_truth());
  ASSERT_TRUE(back.has_vanes());
  ASSERT_TRUE(back.has_autopilot_wind());
  ASSERT_TRUE(back.has_flight_state());
  ExpectSameLog(log, back);
}

TEST(FlightLogCsvTest, RoundTripWithoutTruthOrVanes) {
  const FlightLog log = RandomLog(2, false, false);
  const std::string text = Write(log);
  EXPECT_EQ(text.find("true_"), std::string::npos);
  EXPECT_EQ(text.find("vane_"), std::string::npos);
  EXPECT_EQ(text.find("ap_"), std::string::npos);
  const FlightLog back = Read(text);
  EXPECT_FALSE(back.has_truth());
  EXPECT_FALSE(back.has_vanes());
  ExpectSameLog(log, back);
}

TEST(FlightLogCsvTest, RoundTripOfExtremeValuesAndEmptyStreams) {
  FlightLog log = RandomLog(3, true, true, 8);
  // In a truth column, which has no physical bounds.
  log.truth.p = {0.0,
                 -0.0,
                 std::numeric_limits<double>::denorm_min(),
                 -std::numeric_limits<double>::max(),
                 std::numeric_limits<double>::min(),
                 1e300,
                 0.1 + 0.2,
                 1.0 / 3.0};
  log.truth.cl[3] = std::numeric_limits<double>::quiet_NaN();  // truth may hold non-finite values
  log.truth.cd[4] = -std::numeric_limits<double>::infinity();
  log.gnss = GnssStream{};  // a log with no GNSS sample at all
  ExpectSameLog(log, Read(Write(log)));
  ExpectSameLog(FlightLog{}, Read(Write(FlightLog{})));
}

TEST(FlightLogCsvTest, RoundTripThroughAFile) {
  const FlightLog log = RandomLog(4, true, true, 50);
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "aerosens_flight_log_csv_test.csv";
  WriteFlightLogCsv(log, path);
  ExpectSameLog(log, ReadFlightLogCsv(path));
  std::filesystem::remove(path);
  EXPECT_EQ(ErrorOf([&] { ReadFlightLogCsv(path); }), path.string() + ": file not found");
}

// The text of a two-stream-rate log, checked by hand against the format of docs/file-formats.md.
TEST(FlightLogCsvTest, WritesTheDocumentedText) {
  FlightLog log;
  log.metadata = {{"seed", "7"}, {"scenario", "steady"}};
  log.ins = InsStream{{0.0, 0.01}, {1, 2}, {0, 0},     {0, 0}, {-3.5, 3},
                      {0, 0},      {0, 0}, {0.5, 0.5}, {0, 0}, {-9.8, -9.75}};
  log.gnss = GnssStream{{0.0, 0.015}, {16, 16.25}, {0.1, 0}, {-0.5, 0}};
  log.airspeed = AirspeedStream{{0.01}, {17}};
  log.controls = ControlStream{{0.0, 0.01}, {0, 0}, {0.03, 0.04}, {0.5, 0.5}};
  const std::string expected =
      "# aerosens flight log\n"
      "# format_version: 1\n"
      "# scenario: steady\n"
      "# seed: 7\n"
      "t_s,ins_p_rad_s,ins_q_rad_s,ins_r_rad_s,ins_psi_rad,ins_theta_rad,ins_phi_rad,ins_ax_m_s2,"
      "ins_ay_m_s2,"
      "ins_az_m_s2,gnss_vn_m_s,gnss_ve_m_s,gnss_vd_m_s,tas_m_s,ctrl_delta_a_rad,ctrl_delta_e_rad,"
      "ctrl_delta_p\n"
      "0,1,0,0,-3.5,0,0,0.5,0,-9.8,16,0.1,-0.5,,0,0.03,0.5\n"
      "0.01,2,0,0,3,0,0,0.5,0,-9.75,,,,17,0,0.04,0.5\n"
      "0.015,,,,,,,,,,16.25,0,0,,,,\n";
  EXPECT_EQ(Write(log), expected);
}

const char kHeader[] = "# aerosens flight log\n# format_version: 1\n";
const char kColumns[] =
    "t_s,ins_p_rad_s,ins_q_rad_s,ins_r_rad_s,ins_psi_rad,ins_theta_rad,ins_phi_rad,ins_ax_m_s2,ins_"
    "ay_m_s2,"
    "ins_az_m_s2,gnss_vn_m_s,gnss_ve_m_s,gnss_vd_m_s,tas_m_s,ctrl_delta_a_rad,ctrl_delta_e_rad,"
    "ctrl_delta_p\n";
const char kRow0[] = "0,1,0,0,0,0,0,0,0,-9.8,16,0,0,17,0,0.03,0.5\n";

TEST(FlightLogCsvTest, ReadsAnyColumnOrderAndIgnoresUserColumns) {
  const std::string text =
      std::string(kHeader) +
      "# vehicle: x8\n"
      "tas_m_s,x_battery_v,gnss_vd_m_s,gnss_ve_m_s,gnss_vn_m_s,t_s,ctrl_delta_p,ctrl_delta_e_rad,"
      "ctrl_delta_a_rad,ins_az_m_s2,ins_ay_m_s2,ins_ax_m_s2,ins_phi_rad,ins_theta_rad,ins_psi_rad,"
      "ins_r_rad_s,ins_q_rad_s,ins_p_rad_s\n"
      "17,12.1,-0.5,0.25,16,0,0.5,0.03,0,-9.8,0,0,0,0.02,1.5,0,0,0.001\n"
      "17.5,12.0,,,,0.2,0.5,0.03,0,-9.8,0,0,0,0.02,1.5,0,0,0.002\n";
  const FlightLog log = Read(text);
  EXPECT_EQ(log.metadata.at("vehicle"), "x8");
  ASSERT_EQ(log.ins.size(), 2u);
  ASSERT_EQ(log.gnss.size(), 1u);
  EXPECT_EQ(log.gnss.vn[0], 16.0);
  EXPECT_EQ(log.gnss.ve[0], 0.25);
  EXPECT_EQ(log.airspeed.v[1], 17.5);
  EXPECT_EQ(log.ins.p[1], 0.002);
  EXPECT_EQ(log.ins.psi[0], 1.5);
  EXPECT_EQ(log.ins.t[1], 0.2);
  EXPECT_FALSE(log.has_truth());
  EXPECT_FALSE(log.has_vanes());
}

TEST(FlightLogCsvTest, EachBadInputIsAnInputErrorNamingLineAndColumn) {
  const std::string ok = std::string(kHeader) + kColumns + kRow0;
  ASSERT_EQ(Read(ok).ins.size(), 1u);

  // Missing required column: named, at the header line.
  {
    std::string cols = kColumns;
    cols.replace(cols.find("gnss_ve_m_s"), 11, "x_unused");
    EXPECT_EQ(ErrorOf([&] { Read(std::string(kHeader) + cols + kRow0); }),
              "test.csv:3: missing required column 'gnss_ve_m_s' (gnss stream)");
  }
  EXPECT_EQ(ErrorOf([&] { Read(std::string(kHeader) + "ins_p_rad_s\n1\n"); }),
            "test.csv:3: missing required column 't_s'");
  // NaN and inf in a required column.
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.01,nan,0,0,0,0,0,0,0,-9.8,,,,17,0,0.03,0.5\n"); }),
            "test.csv:5: column 'ins_p_rad_s': expected a finite number, got 'nan'");
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.01,0,0,0,0,0,0,0,0,-9.8,,,,-inf,0,0.03,0.5\n"); }),
            "test.csv:5: column 'tas_m_s': expected a finite number, got '-inf'");
  // Duplicate and decreasing time.
  EXPECT_EQ(ErrorOf([&] { Read(ok + kRow0); }),
            "test.csv:5: column 't_s': duplicate time 0 (each row needs a new time)");
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.02,,,,,,,,,,1,2,3,,,,\n0.01,,,,,,,,,,1,2,3,,,,\n"); }),
            "test.csv:6: column 't_s': time 0.01 is earlier than the previous row's 0.02 (time "
            "must increase)");
  EXPECT_EQ(ErrorOf([&] { Read(ok + "inf,,,,,,,,,,1,2,3,,,,\n"); }),
            "test.csv:5: column 't_s': expected a finite number, got 'inf'");
  // Partly filled stream group.
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.1,,,,,,,,,,1,,3,,,,\n"); }),
            "test.csv:5: column 'gnss_ve_m_s': the gnss stream is partly filled: this cell is "
            "empty but column "
            "'gnss_vd_m_s' is not (a stream's cells are all filled or all empty)");
  // A bad number.
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.1,,,,,,,,,,1,2,3x,,,,\n"); }),
            "test.csv:5: column 'gnss_vd_m_s': expected a number, got '3x'");
  // Wrong number of fields.
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.1,,,\n"); }),
            "test.csv:5: expected 17 fields as in the header row (line 3), got 4");
  // Unsupported or missing format version, wrong first line, bad header line, duplicate key.
  EXPECT_EQ(ErrorOf([&] {
              Read(std::string("# aerosens flight log\n# format_version: 2\n") + kColumns + kRow0);
            }),
            "test.csv:2: unsupported format_version '2' (this aerosens reads 1)");
  EXPECT_EQ(ErrorOf([&] { Read(std::string("# aerosens flight log\n") + kColumns + kRow0); }),
            "test.csv:1: missing '# format_version: N' header line");
  EXPECT_EQ(
      ErrorOf([&] { Read(std::string("# my log\n# format_version: 1\n") + kColumns + kRow0); }),
      "test.csv:1: not an aerosens flight log: the first line must be '# aerosens flight log'");
  EXPECT_EQ(
      ErrorOf([&] { Read(std::string(kColumns) + kRow0); }),
      "test.csv:1: not an aerosens flight log: the first line must be '# aerosens flight log'");
  EXPECT_EQ(ErrorOf([&] { Read(std::string(kHeader) + "# just a remark\n" + kColumns + kRow0); }),
            "test.csv:3: expected a '# key: value' header line, got '# just a remark'");
  EXPECT_EQ(
      ErrorOf([&] { Read(std::string(kHeader) + "# seed: 1\n# seed: 2\n" + kColumns + kRow0); }),
      "test.csv:4: duplicate header key 'seed'");
  // Unknown column, partial optional group.
  {
    std::string cols = kColumns;
    cols.replace(cols.find("tas_m_s"), 7, "tas_kts");
    const std::string message = ErrorOf([&] { Read(std::string(kHeader) + cols + kRow0); });
    EXPECT_TRUE(message.starts_with("test.csv:3: unknown column 'tas_kts' (")) << message;
  }
  {
    std::string cols = kColumns;
    cols.back() = ',';
    cols += "vane_alpha_rad\n";
    EXPECT_EQ(ErrorOf([&] { Read(std::string(kHeader) + cols); }),
              "test.csv:3: missing column 'vane_beta_rad' of the optional vanes stream (column "
              "'vane_alpha_rad' is present; give all of the stream's columns or none)");
  }
}

TEST(FlightLogCsvTest, AValueOutsideThePhysicalBoundsIsRefusedNamingLineAndColumn) {
  const std::string ok = std::string(kHeader) + kColumns + kRow0;
  // Columns: t_s, ins p q r psi theta phi ax ay az, gnss vn ve vd, tas, controls a e p.
  EXPECT_EQ(ErrorOf([&] { Read(ok + "0.01,0,0,0,0,0,0,0,0,-9.8,,,,1e308,0,0.03,0.5\n"); }),
            "test.csv:5: column 'tas_m_s': value 1e308 is outside the physical bounds [0, 200] "
            "of column 'tas_m_s' (docs/file-formats.md, \"Physical bounds\")");
  EXPECT_NE(ErrorOf([&] {
              Read(ok + "0.01,0,0,0,0,0,0,0,0,-9.8,,,,-0.5,0,0.03,0.5\n");
            }).find("test.csv:5: column 'tas_m_s': value -0.5 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              Read(ok + "0.01,0,0,0,0,0,0,0,0,-500,,,,17,0,0.03,0.5\n");
            }).find("test.csv:5: column 'ins_az_m_s2': value -500 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              Read(ok + "0.01,36,0,0,0,0,0,0,0,-9.8,,,,17,0,0.03,0.5\n");
            }).find("column 'ins_p_rad_s': value 36 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              Read(ok + "0.1,,,,,,,,,,600,0,0,,,,\n");
            }).find("column 'gnss_vn_m_s': value 600 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              Read(ok + "0.01,0,0,0,0,0,0,0,0,-9.8,,,,17,0,0.03,1.5\n");
            }).find("column 'ctrl_delta_p': value 1.5 is outside"),
            std::string::npos);
  // At the bounds: accepted.
  EXPECT_EQ(Read(ok + "0.01,35,0,0,0,0,0,0,0,-9.8,,,,200,0,0.03,1\n").airspeed.v.back(), 200.0);
  // The fit's reader reads it as nan (skipped and counted there, as nan is).
  std::istringstream in(ok + "0.01,0,0,0,0,0,0,0,0,-9.8,,,,1e308,0,0.03,0.5\n");
  const FlightLog log =
      ReadFlightLogCsv(in, "test.csv", FlightLogReadOptions{.allow_non_finite_samples = true});
  ASSERT_EQ(log.airspeed.v.size(), 2u);
  EXPECT_TRUE(std::isnan(log.airspeed.v[1]));
}

TEST(FlightLogCsvTest, AByteOrderMarkIsNamed) {
  const std::string ok = std::string(kHeader) + kColumns + kRow0;
  EXPECT_EQ(ErrorOf([&] { Read("\xEF\xBB\xBF" + ok); }),
            "test.csv:1: the file starts with a UTF-8 byte-order mark (bytes EF BB BF); save it "
            "as UTF-8 without a BOM (or remove the first three bytes)");
}

TEST(FlightLogCsvTest, WriterRejectsInconsistentLogs) {
  FlightLog log = RandomLog(5, false, false, 10);
  log.gnss.ve.pop_back();
  EXPECT_THROW(Write(log), JobError);
  log = RandomLog(5, false, false, 10);
  std::swap(log.ins.t[2], log.ins.t[3]);
  EXPECT_THROW(Write(log), JobError);
  log = RandomLog(5, false, false, 10);
  log.airspeed.v[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Write(log), JobError);
  log = RandomLog(5, false, false, 10);
  log.metadata["bad:key"] = "x";
  EXPECT_THROW(Write(log), JobError);
  log = RandomLog(5, false, false, 10);
  log.metadata["note"] = "two\nlines";
  EXPECT_THROW(Write(log), JobError);
}

TEST(FlightLogCsvTest, ColumnSchemaIsStable) {
  // The documented names (docs/file-formats.md); changing one breaks users' scripts.
  std::string names;
  for (const auto& c : FlightLogColumns()) names += std::string(c.name) + " ";
  EXPECT_EQ(
      names,
      "ins_p_rad_s ins_q_rad_s ins_r_rad_s ins_psi_rad ins_theta_rad ins_phi_rad ins_ax_m_s2 "
      "ins_ay_m_s2 "
      "ins_az_m_s2 gnss_vn_m_s gnss_ve_m_s gnss_vd_m_s tas_m_s ctrl_delta_a_rad ctrl_delta_e_rad "
      "ctrl_delta_p vane_alpha_rad vane_beta_rad true_pn_m true_pe_m true_pd_m true_vn_m_s "
      "true_ve_m_s "
      "true_vd_m_s true_u_m_s true_v_m_s true_w_m_s true_p_rad_s true_q_rad_s true_r_rad_s "
      "true_psi_rad "
      "true_theta_rad true_phi_rad true_ax_m_s2 true_ay_m_s2 true_az_m_s2 true_wn_m_s true_we_m_s "
      "true_wd_m_s true_wn_profile_m_s true_we_profile_m_s true_wd_profile_m_s true_airspeed_m_s "
      "true_alpha_rad true_beta_rad true_cl true_cd ap_wn_m_s ap_we_m_s ap_wd_m_s state_landed ");
}

// Columns() of every stream lists each of its vectors once (a member added without it would be
// left out of clearing, reserving and row dropping).
template <typename Stream>
void ExpectColumnsCoverTheStream(const char* name) {
  Stream s;
  const auto cols = s.Columns();
  EXPECT_EQ(cols.size() * sizeof(std::vector<double>), sizeof(Stream)) << name;
  EXPECT_EQ(cols.front(), &s.t) << name;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    for (std::size_t j = i + 1; j < cols.size(); ++j) EXPECT_NE(cols[i], cols[j]) << name;
  }
}

TEST(FlightLog, ColumnsListEveryVectorOfEachStream) {
  ExpectColumnsCoverTheStream<InsStream>("ins");
  ExpectColumnsCoverTheStream<GnssStream>("gnss");
  ExpectColumnsCoverTheStream<AirspeedStream>("airspeed");
  ExpectColumnsCoverTheStream<VaneStream>("vanes");
  ExpectColumnsCoverTheStream<ControlStream>("controls");
  ExpectColumnsCoverTheStream<TruthStream>("truth");
  ExpectColumnsCoverTheStream<AutopilotWindStream>("autopilot_wind");
  ExpectColumnsCoverTheStream<FlightStateStream>("flight_state");
}

}  // namespace
}  // namespace aerosens
