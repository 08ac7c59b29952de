// The ULog writer (core/ulog/ulog_writer.h), PX4's message layout (px4_messages.h) and the
// FlightLog written as a PX4 log (flight_log_ulog.h), read back through the project's reader and
// converter: every value comes back to float32 precision (float64 for the truth), timestamps exactly.
#include "core/ulog/flight_log_ulog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/flight_log/flight_segments.h"
#include "core/ulog/px4_messages.h"
#include "core/ulog/ulog_convert.h"
#include "core/ulog/ulog_map.h"
#include "core/ulog/ulog_reader.h"

namespace aerosens {
namespace {

// PX4's layout, computed by hand from the v1.14 msg files: fields by element size, largest first,
// msg-file order among equal sizes, padded to a multiple of 8 bytes.
TEST(Px4Messages, LayoutFollowsPx4Generator) {
  const UlogWriterFormat att = Px4TopicFormat("vehicle_attitude");
  EXPECT_EQ(att.Definition(),
            "vehicle_attitude:uint64_t timestamp;uint64_t timestamp_sample;float[4] q;"
            "float[4] delta_q_reset;uint8_t quat_reset_counter;uint8_t[7] _padding0;");
  EXPECT_EQ(att.size, 56u);
  EXPECT_EQ(att.trailing_padding, 7u);

  // AirspeedValidated: 8 + 5 * 4 + 1 + 1 = 30 bytes, padded to 32.
  const UlogWriterFormat asv = Px4TopicFormat("airspeed_validated");
  EXPECT_EQ(asv.size, 32u);
  EXPECT_EQ(asv.fields.back().name, "_padding0");
  EXPECT_EQ(asv.fields[asv.fields.size() - 2].name, "selected_airspeed_index");

  // A message whose msg file interleaves sizes: the uint64 and float64 fields move to the front.
  const UlogWriterFormat lp = Px4TopicFormat("vehicle_local_position");
  ASSERT_GE(lp.fields.size(), 6u);
  EXPECT_EQ(lp.fields[0].name, "timestamp");
  EXPECT_EQ(lp.fields[1].name, "timestamp_sample");
  EXPECT_EQ(lp.fields[2].name, "ref_timestamp");
  EXPECT_EQ(lp.fields[3].name, "ref_lat");
  EXPECT_EQ(lp.fields[4].name, "ref_lon");
  EXPECT_EQ(lp.fields[5].name, "x");
  EXPECT_EQ(lp.size % 8, 0u);

  // sensor_gps and vehicle_gps_position share SensorGps.msg.
  EXPECT_EQ(Px4TopicFormat("sensor_gps").size, Px4TopicFormat("vehicle_gps_position").size);
}

TEST(UlogWriter, RecordsPackLittleEndianAndDropTrailingPadding) {
  const UlogWriterFormat f = MakeUlogWriterFormat(
      "t", {{"uint64_t", "timestamp", 0}, {"int16_t", "a", 2}, {"uint8_t", "_padding0", 4}});
  EXPECT_EQ(f.size, 16u);
  UlogRecord r(f);
  r.SetU64("timestamp", 0x0102030405060708ull).Set("a", -2.0, 1).Set("a", 1e9, 0);
  const std::vector<std::uint8_t> expected = {8,    7,    6,    5,    4, 3, 2, 1,
                                              0xFF, 0x7F, 0xFE, 0xFF, 0, 0, 0, 0};
  EXPECT_EQ(r.bytes(), expected);  // 1e9 saturates at 32767; -2 in two's complement

  UlogFileWriter w(123);
  w.AddFormat(f);
  const std::uint16_t id = w.AddLogged("t");
  w.AddData(id, r);
  const UlogFile file = UlogFile::Parse(w.bytes(), "memory");
  EXPECT_EQ(file.header_timestamp_us(), 123u);
  const UlogTopic* topic = file.FindTopic("t");
  ASSERT_NE(topic, nullptr);
  ASSERT_EQ(topic->size(), 1u);
  EXPECT_EQ(topic->sizes[0], 12u);  // the 4 padding bytes are not written
  EXPECT_EQ(file.Column(*topic, "a[1]")[0], -2.0);
}

// A hand-made flight: 2 s of INS at 100 Hz with large angles (yaw through +-180 deg), GNSS at 10
// Hz, airspeed, controls, vanes and truth.
FlightLog TestFlight() {
  FlightLog log;
  log.metadata["scenario"] = "unit";
  log.metadata["density_kg_m3"] = "1.19";
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k;
    log.ins.t.push_back(t);
    log.ins.p.push_back(0.3 * std::sin(t));
    log.ins.q.push_back(-0.2 + 0.01 * k);
    log.ins.r.push_back(0.123456789);
    log.ins.psi.push_back(std::remainder(3.0 + 0.5 * t, 2.0 * M_PI));
    log.ins.theta.push_back(0.6 * std::cos(2.0 * t));
    log.ins.phi.push_back(-1.0 + t);
    log.ins.ax.push_back(0.5);
    log.ins.ay.push_back(-0.1 * t);
    log.ins.az.push_back(-9.80665 + 0.3 * std::sin(5.0 * t));
    log.airspeed.t.push_back(t);
    log.airspeed.v.push_back(16.8 + 0.1 * std::sin(3.0 * t));
    log.controls.t.push_back(t);
    log.controls.delta_a.push_back(0.05 * std::sin(t));
    log.controls.delta_e.push_back(-0.03 + 0.02 * t);
    log.controls.delta_p.push_back(0.4 + 0.1 * t);
    log.vanes.t.push_back(t);
    log.vanes.alpha.push_back(0.05 + 0.001 * k);
    log.vanes.beta.push_back(-0.01);
    auto cols = log.truth.Columns();
    cols[0]->push_back(t);
    for (std::size_t c = 1; c < cols.size(); ++c)
      cols[c]->push_back(0.1 * static_cast<double>(c) + 1e-3 * k + 1.0 / 3.0);
    log.truth.pd.back() = -50.0 - 0.1 * t;
    if (k % 10 == 0) {
      log.gnss.t.push_back(t);
      log.gnss.vn.push_back(16.0 + t);
      log.gnss.ve.push_back(-3.3);
      log.gnss.vd.push_back(0.7 * t);
    }
  }
  return log;
}

float F(double v) { return static_cast<float>(v); }

TEST(FlightLogUlog, ReadsBackToFloat32Precision) {
  const FlightLog in = TestFlight();
  FlightLogUlogOptions options;
  options.elevon_max_rad = 30.0 * M_PI / 180.0;  // the default mapping's full throw
  const UlogFile ulog = UlogFile::Parse(BuildFlightLogUlog(in, options).bytes(), "memory");
  EXPECT_TRUE(ulog.warnings().empty());
  EXPECT_EQ(ulog.InfoString("sys_name"), "PX4");
  EXPECT_EQ(ulog.header_timestamp_us(), options.logging_start_us);

  // Timestamps: microseconds on the flight controller's clock, exact.
  const UlogTopic* rates = ulog.FindTopic("vehicle_angular_velocity");
  ASSERT_NE(rates, nullptr);
  ASSERT_EQ(rates->size(), 200u);
  for (std::size_t k = 0; k < 200; ++k)
    EXPECT_EQ(rates->timestamps_us[k], options.logging_start_us + 500'000 + 10'000 * k);
  // The quaternion [w, x, y, z] rotates FRD body axes into NED (Hamilton): at sample 0 the body x
  // axis points where psi, theta give.
  const double w = ulog.Column(*ulog.FindTopic("vehicle_attitude"), "q[0]")[0];
  const double x = ulog.Column(*ulog.FindTopic("vehicle_attitude"), "q[1]")[0];
  const double y = ulog.Column(*ulog.FindTopic("vehicle_attitude"), "q[2]")[0];
  const double z = ulog.Column(*ulog.FindTopic("vehicle_attitude"), "q[3]")[0];
  const double body_x_north = 1.0 - 2.0 * (y * y + z * z);
  const double body_x_down = 2.0 * (x * z - w * y);
  EXPECT_NEAR(body_x_north, std::cos(in.ins.theta[0]) * std::cos(in.ins.psi[0]), 1e-6);
  EXPECT_NEAR(body_x_down, -std::sin(in.ins.theta[0]), 1e-6);

  std::vector<std::string> notes;
  const FlightLog out = ConvertUlogToFlightLog(ulog, DefaultUlogMap(), &notes);
  ASSERT_EQ(out.ins.size(), in.ins.size());
  for (std::size_t i = 0; i < in.ins.size(); ++i) {
    EXPECT_NEAR(out.ins.t[i], in.ins.t[i], 1e-12);
    EXPECT_EQ(out.ins.p[i], F(in.ins.p[i]));
    EXPECT_EQ(out.ins.q[i], F(in.ins.q[i]));
    EXPECT_EQ(out.ins.r[i], F(in.ins.r[i]));
    EXPECT_EQ(out.ins.ax[i], F(in.ins.ax[i]));
    EXPECT_EQ(out.ins.ay[i], F(in.ins.ay[i]));
    EXPECT_EQ(out.ins.az[i], F(in.ins.az[i]));
    // Through a float32 quaternion: about 1e-7 rad.
    EXPECT_NEAR(std::remainder(out.ins.psi[i] - in.ins.psi[i], 2.0 * M_PI), 0.0, 2e-6);
    EXPECT_NEAR(out.ins.theta[i], in.ins.theta[i], 2e-6);
    EXPECT_NEAR(out.ins.phi[i], in.ins.phi[i], 2e-6);
  }
  ASSERT_EQ(out.gnss.size(), in.gnss.size());
  for (std::size_t i = 0; i < in.gnss.size(); ++i) {
    EXPECT_NEAR(out.gnss.t[i], in.gnss.t[i], 1e-12);
    EXPECT_EQ(out.gnss.vn[i], F(in.gnss.vn[i]));
    EXPECT_EQ(out.gnss.ve[i], F(in.gnss.ve[i]));
    EXPECT_EQ(out.gnss.vd[i], F(in.gnss.vd[i]));
  }
  // The 100 Hz airspeed topic, not the 10 Hz airspeed_validated listed first: the densest.
  ASSERT_EQ(out.airspeed.size(), in.airspeed.size());
  for (std::size_t i = 0; i < in.airspeed.size(); ++i)
    EXPECT_EQ(out.airspeed.v[i], F(in.airspeed.v[i]));
  bool took_note = false;
  for (const std::string& n : notes)
    took_note |= n.find("took airspeed[0]") != std::string::npos &&
                 n.find("over airspeed_validated[0]") != std::string::npos;
  EXPECT_TRUE(took_note);
  ASSERT_EQ(out.controls.size(), in.controls.size());
  for (std::size_t i = 0; i < in.controls.size(); ++i) {
    EXPECT_NEAR(out.controls.delta_a[i], in.controls.delta_a[i], 1e-7);
    EXPECT_NEAR(out.controls.delta_e[i], in.controls.delta_e[i], 1e-7);
    EXPECT_EQ(out.controls.delta_p[i], F(in.controls.delta_p[i]));
  }
  ASSERT_EQ(out.vanes.size(), in.vanes.size());
  for (std::size_t i = 0; i < in.vanes.size(); ++i) {
    EXPECT_EQ(out.vanes.alpha[i], F(in.vanes.alpha[i]));
    EXPECT_EQ(out.vanes.beta[i], F(in.vanes.beta[i]));
  }
  ASSERT_EQ(out.truth.size(), in.truth.size());
  FlightLog in_copy = in, out_copy = out;
  const auto a = in_copy.truth.Columns();
  const auto b = out_copy.truth.Columns();
  for (std::size_t c = 1; c < a.size(); ++c) EXPECT_EQ(*a[c], *b[c]) << "truth column " << c;
  EXPECT_NEAR(std::stod(out.metadata.at("density_kg_m3")), 1.19, 1e-6);
}

// A landing in the log (flying, landed from 0.8 to 1.2 s, flying) is written as PX4's land detector
// publishes it, read back into the flight state by the default mapping, and splits the flight into
// two airborne segments.
TEST(FlightLogUlog, LandDetectorRoundTripSplitsTheFlight) {
  FlightLog in = TestFlight();
  in.flight_state.t = {0.0, 0.8, 1.2};
  in.flight_state.landed = {0.0, 1.0, 0.0};
  const UlogFile ulog = UlogFile::Parse(BuildFlightLogUlog(in, {}).bytes(), "memory");
  ASSERT_NE(ulog.FindTopic("vehicle_land_detected"), nullptr);
  EXPECT_EQ(ulog.FindTopic("vehicle_land_detected")->size(), 3u);
  const FlightLog out = ConvertUlogToFlightLog(ulog, DefaultUlogMap());
  ASSERT_TRUE(out.has_flight_state());
  // The logger's copies start at logging start; conversion times count from the first sample.
  ASSERT_EQ(out.flight_state.landed, (std::vector<double>{0.0, 1.0, 0.0}));
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(out.flight_state.t[i] - out.flight_state.t[0], in.flight_state.t[i], 1e-6);
  SegmentOptions o;
  o.min_duration_s = 0.5;
  const AirborneSegments s = FindAirborneSegments(out, o, 1.0);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_TRUE(s.used_landed_state);
  EXPECT_LT(s.segments[0].end_s, out.flight_state.t[1]);
  EXPECT_GE(s.segments[1].begin_s, out.flight_state.t[2]);
}

TEST(FlightLogUlog, ControlsFollowPx4ElevonConvention) {
  // Nose-up command (delta_e < 0 in the aero model): both elevons trailing edge up, positive
  // commands. Right-roll command (delta_a > 0): left elevon (CS0) down, right (CS1) up.
  FlightLog log = TestFlight();
  log.controls.delta_a.assign(log.controls.size(), 0.0);
  log.controls.delta_e.assign(log.controls.size(), -0.1);
  log.controls.delta_a[1] = 0.1;
  log.controls.delta_e[1] = 0.0;
  const UlogFile ulog = UlogFile::Parse(BuildFlightLogUlog(log).bytes(), "memory");
  const UlogTopic* servos = ulog.FindTopic("actuator_servos");
  ASSERT_NE(servos, nullptr);
  const std::vector<double> cs0 = ulog.Column(*servos, "control[0]");
  const std::vector<double> cs1 = ulog.Column(*servos, "control[1]");
  EXPECT_GT(cs0[0], 0.0);
  EXPECT_GT(cs1[0], 0.0);
  EXPECT_LT(cs0[1], 0.0);
  EXPECT_GT(cs1[1], 0.0);
}

TEST(FlightLogUlog, NegativeAirspeedsAreDroppedAndCounted) {
  FlightLog log = TestFlight();
  log.airspeed.v[3] = -0.5;
  log.airspeed.v[150] = -2.0;
  FlightLogUlogOptions options;
  options.omit_topics = {"airspeed_validated"};
  const UlogFile ulog = UlogFile::Parse(BuildFlightLogUlog(log, options).bytes(), "memory");
  std::vector<std::string> notes;
  const FlightLog out = ConvertUlogToFlightLog(ulog, DefaultUlogMap(), &notes);
  EXPECT_EQ(out.airspeed.size(), log.airspeed.size() - 2);
  bool counted = false;
  for (const std::string& n : notes)
    counted |= n.find("(2 negative true airspeeds)") != std::string::npos;
  EXPECT_TRUE(counted);
}

std::string ConversionError(const FlightLogUlogOptions& options) {
  const UlogFile ulog = UlogFile::Parse(BuildFlightLogUlog(TestFlight(), options).bytes(), "f.ulg");
  try {
    ConvertUlogToFlightLog(ulog, DefaultUlogMap());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FlightLogUlog, MissingStreamNamesTopicsAndMappingKey) {
  FlightLogUlogOptions no_airspeed;
  no_airspeed.omit_topics = {"airspeed", "airspeed_validated"};
  const std::string a = ConversionError(no_airspeed);
  EXPECT_NE(a.find("stream 'airspeed'"), std::string::npos) << a;
  EXPECT_NE(a.find("topic 'airspeed_validated' (multi id 0) is not in the log"), std::string::npos);
  EXPECT_NE(a.find("mapping key 'airspeed.sources'"), std::string::npos) << a;

  FlightLogUlogOptions no_servos;
  no_servos.omit_topics = {"actuator_servos"};
  const std::string c = ConversionError(no_servos);
  EXPECT_NE(c.find("stream 'controls'"), std::string::npos) << c;
  EXPECT_NE(c.find("topic 'actuator_servos' (multi id 0) is not in the log"), std::string::npos);
  EXPECT_NE(c.find("mapping key 'controls.sources'"), std::string::npos) << c;
}

}  // namespace
}  // namespace aerosens
