// Airborne segments (core/flight_log/flight_segments.h): the default threshold against the
// level-flight formula worked by hand, segments of synthetic logs whose flights and landings are
// known by construction, the refusal text, and the slicing of every stream.
#include "core/flight_log/flight_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/estimation/default_configs.h"

namespace aerosens {
namespace {

// Airspeed, INS, GNSS and controls at 10 Hz for t in [0, duration]; airspeed(t) from `v`.
template <typename F>
FlightLog SyntheticLog(double duration_s, F v) {
  FlightLog log;
  const int n = static_cast<int>(std::lround(duration_s * 10.0));
  for (int k = 0; k <= n; ++k) {
    const double t = 0.1 * k;
    log.airspeed.t.push_back(t);
    log.airspeed.v.push_back(v(t));
    log.ins.t.push_back(t);
    for (auto* c : {&log.ins.p, &log.ins.q, &log.ins.r, &log.ins.psi, &log.ins.theta, &log.ins.phi,
                    &log.ins.ax, &log.ins.ay, &log.ins.az})
      c->push_back(t);
    log.gnss.t.push_back(t);
    for (auto* c : {&log.gnss.vn, &log.gnss.ve, &log.gnss.vd}) c->push_back(t);
    log.controls.t.push_back(t + 0.05);
    for (auto* c : {&log.controls.delta_a, &log.controls.delta_e, &log.controls.delta_p})
      c->push_back(t + 0.05);
  }
  return log;
}

SegmentOptions Options(double min_duration_s = 30.0) {
  SegmentOptions o;
  o.min_duration_s = min_duration_s;
  return o;
}

TEST(DefaultAirborneAirspeed, IsTheLevelFlightSpeedAtFifteenDegrees) {
  // study_flying_wing: m = 4.00 kg, S = 0.75 m^2, CL0 = 0.0867, CLalpha = 4.02 /rad:
  // CL(15 deg) = 0.0867 + 4.02 * 0.261799 = 1.139134; V = sqrt(2 * 4 * 9.80665 / (1.225 * 0.75 *
  // 1.139134)) = 8.6580 m/s.
  EXPECT_NEAR(DefaultAirborneAirspeed(DefaultEstimatorAircraft()), 8.6580, 5e-4);
  Aircraft no_lift = DefaultEstimatorAircraft();
  no_lift.params[kCL0] = -2.0;
  EXPECT_THROW(DefaultAirborneAirspeed(no_lift), InputError);
}

TEST(FindAirborneSegments, TwoFlightsSeparatedByALanding) {
  // On the ground 0..10 s, flying 10..60 s, landed 60..80 s, flying 80..130 s, a 5 s hop at
  // 140..145 s, then on the ground.
  const FlightLog log = SyntheticLog(160.0, [](double t) {
    const bool flying = (t >= 10.0 - 1e-9 && t <= 60.0 + 1e-9) ||
                        (t >= 80.0 - 1e-9 && t <= 130.0 + 1e-9) ||
                        (t >= 140.0 - 1e-9 && t <= 145.0 + 1e-9);
    return flying ? 18.0 : 1.5;
  });
  const AirborneSegments s = FindAirborneSegments(log, Options(), 9.0);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_NEAR(s.segments[0].begin_s, 10.0, 1e-9);
  EXPECT_NEAR(s.segments[0].end_s, 60.0, 1e-9);
  EXPECT_NEAR(s.segments[1].begin_s, 80.0, 1e-9);
  EXPECT_NEAR(s.segments[1].end_s, 130.0, 1e-9);
  ASSERT_EQ(s.too_short.size(), 1u);
  EXPECT_NEAR(s.too_short[0].duration_s(), 5.0, 1e-9);
  EXPECT_NEAR(s.airborne_s, 50.0 + 50.0 + s.too_short[0].duration_s(), 1e-9);
  EXPECT_FALSE(s.used_landed_state);
  EXPECT_EQ(s.Describe(), "10.00..60.00 s (50.0 s), 80.00..130.00 s (50.0 s)");
}

TEST(FindAirborneSegments, AGroundLogHasNoneAndSaysHowLongItWasAbove) {
  // Wind over the pitot on the ground: 4.6 s above the threshold in all.
  const FlightLog log =
      SyntheticLog(60.0, [](double t) { return (t > 19.95 && t < 24.65) ? 12.0 : 2.0; });
  const AirborneSegments s = FindAirborneSegments(log, Options(), 10.0);
  EXPECT_TRUE(s.segments.empty());
  EXPECT_EQ(s.NoSegmentReason(),
            "no airborne segment of at least 30 s: airspeed at or above 10.00 m/s for 4.6 s in all "
            "(1 run(s), longest 4.6 s)");
  EXPECT_THROW(
      {
        AirborneSegments seg;
        std::size_t k = 0;
        SelectAirborneFlight(log, DefaultEstimatorAircraft(), Options(), "longest", &seg, &k);
      },
      InputError);
}

TEST(FindAirborneSegments, LandedStateAndGapsEndASegment) {
  FlightLog log = SyntheticLog(100.0, [](double) { return 18.0; });
  // The autopilot reports landed from 40 to 45 s (a touch-and-go the airspeed does not show).
  log.flight_state.t = {0.0, 40.0, 45.0};
  log.flight_state.landed = {0.0, 1.0, 0.0};
  AirborneSegments s = FindAirborneSegments(log, Options(), 9.0);
  ASSERT_EQ(s.segments.size(), 2u);
  EXPECT_TRUE(s.used_landed_state);
  EXPECT_NEAR(s.segments[0].end_s, 39.9, 1e-9);
  EXPECT_NEAR(s.segments[1].begin_s, 45.0, 1e-9);

  // An airspeed dropout longer than max_gap_s ends a segment too.
  FlightLog gap = SyntheticLog(100.0, [](double) { return 18.0; });
  std::vector<double> t, v;
  for (std::size_t i = 0; i < gap.airspeed.size(); ++i) {
    if (gap.airspeed.t[i] > 50.0 && gap.airspeed.t[i] < 53.0) continue;
    t.push_back(gap.airspeed.t[i]);
    v.push_back(gap.airspeed.v[i]);
  }
  gap.airspeed.t = t;
  gap.airspeed.v = v;
  s = FindAirborneSegments(gap, Options(), 9.0);
  EXPECT_EQ(s.segments.size(), 2u);
  SegmentOptions tolerant = Options();
  tolerant.max_gap_s = 5.0;
  EXPECT_EQ(FindAirborneSegments(gap, tolerant, 9.0).segments.size(), 1u);
}

TEST(FindAirborneSegments, RefusesBadOptions) {
  const FlightLog log = SyntheticLog(10.0, [](double) { return 18.0; });
  EXPECT_THROW(FindAirborneSegments(log, Options(), -1.0), InputError);
  EXPECT_THROW(FindAirborneSegments(log, Options(-1.0), 9.0), InputError);
  SegmentOptions o = Options();
  o.max_gap_s = 0.0;
  EXPECT_THROW(FindAirborneSegments(log, o, 9.0), InputError);
}

TEST(SelectAirborneFlight, ChoosesTheLongestOrTheNumberedSegment) {
  const FlightLog log = SyntheticLog(200.0, [](double t) {
    return (t >= 10.0 && t <= 50.0) || (t >= 70.0 && t <= 160.0) ? 18.0 : 0.0;
  });
  AirborneSegments seg;
  std::size_t k = 9;
  FlightLog f =
      SelectAirborneFlight(log, DefaultEstimatorAircraft(), Options(), "longest", &seg, &k);
  EXPECT_EQ(k, 1u);
  EXPECT_NEAR(seg.threshold_m_s, 8.658, 1e-3);
  ASSERT_GT(f.ins.size(), 0u);
  EXPECT_NEAR(f.ins.t.front(), 70.0, 1e-9);
  EXPECT_NEAR(f.ins.t.back(), 160.0, 1e-9);
  EXPECT_EQ(f.ins.size(), 901u);
  EXPECT_EQ(f.ins.az.size(), 901u);
  EXPECT_EQ(f.gnss.size(), 901u);
  // Controls keep the sample held at the start (69.95 s).
  EXPECT_NEAR(f.controls.t.front(), 69.95, 1e-9);
  EXPECT_NEAR(f.controls.delta_e.front(), 69.95, 1e-9);
  EXPECT_NEAR(f.controls.t.back(), 159.95, 1e-9);

  f = SelectAirborneFlight(log, DefaultEstimatorAircraft(), Options(), "1", &seg, &k);
  EXPECT_EQ(k, 0u);
  EXPECT_NEAR(f.airspeed.t.front(), 10.0, 1e-9);
  for (const char* bad : {"3", "0", "x", "1.5", ""}) {
    EXPECT_THROW(SelectAirborneFlight(log, DefaultEstimatorAircraft(), Options(), bad, &seg, &k),
                 InputError)
        << bad;
  }
}

}  // namespace
}  // namespace aerosens
