// Airborne segments of a flight log: the time ranges in which the aircraft flies, so that the
// estimators and the identification fit never run on taxiing, a hand launch's run-up or a log
// recorded on the bench (docs/file-formats.md, "Airborne segments").
//
// A segment is a run of consecutive airspeed samples at or above the threshold, without a gap
// between samples longer than max_gap_s, lasting at least min_duration_s from its first to its last
// sample. When the log has a flight-state stream (a PX4 log's landed flag, core/ulog), samples the
// autopilot reports as landed count as below the threshold too.
#pragma once

#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/flight_log/flight_log.h"

namespace aerosens {

struct TimeRange {
  double begin_s = 0.0;
  double end_s = 0.0;
  double duration_s() const { return end_s - begin_s; }
};

struct SegmentOptions {
  // m/s; 0 = DefaultAirborneAirspeed of the aircraft the caller uses.
  double min_airspeed_m_s = 0.0;
  double min_duration_s = 30.0;  // s, shortest segment used
  double max_gap_s = 2.0;        // s, a longer gap between airspeed samples ends a segment
};

// Default airspeed threshold: the speed at which the aircraft's lift at 15 deg angle of attack
// (about the stall of small flying wings, and the end of a linear lift model's validity) carries
// its weight in sea-level air, sqrt(2 m g / (rho0 S CL(15 deg))). No steady flight is slower. The
// study flying wing: 8.7 m/s. InputError if the lift at 15 deg is not positive.
double DefaultAirborneAirspeed(const Aircraft& aircraft);

struct AirborneSegments {
  double threshold_m_s = 0.0;
  double min_duration_s = 0.0;
  std::vector<TimeRange> segments;   // airborne and at least min_duration_s, in time order
  std::vector<TimeRange> too_short;  // airborne but shorter
  double airborne_s = 0.0;           // time above the threshold in all runs, short ones included
  bool used_landed_state = false;    // the log's flight-state stream took part

  // Index of the longest segment; segments must not be empty.
  std::size_t Longest() const;
  // "12.00..250.30 s (238.3 s), 300.00..410.00 s (110.0 s)"
  std::string Describe() const;
  // "airspeed >= 8.66 m/s for >= 30 s" (", not landed" after the speed with a flight state)
  std::string Criteria() const;
  // Why no segment qualifies: "no airborne segment of at least 30 s: airspeed at or above 8.66 m/s
  // for 4.6 s in all (longest 4.6 s)".
  std::string NoSegmentReason() const;
};

// Validates the options (InputError naming the option) and finds the segments. A log without
// airspeed samples has none.
AirborneSegments FindAirborneSegments(const FlightLog& log, const SegmentOptions& options,
                                      double threshold_m_s);

// The flight an estimator runs on: the airborne segments of `log` (threshold: options, else the
// default of `aircraft`) and the one chosen by `which` ("longest", or the 1-based number of a
// segment in time order). InputError when no segment qualifies (the reason says how long the log
// was airborne) or `which` names none. *segments receives the detection, *chosen the index.
FlightLog SelectAirborneFlight(const FlightLog& log, const Aircraft& aircraft,
                               const SegmentOptions& options, const std::string& which,
                               AirborneSegments* segments, std::size_t* chosen);

// The samples of every stream within [range.begin_s, range.end_s], timestamps unchanged; controls
// also keep their last sample before the range (the value held at its start). Metadata is copied.
FlightLog SliceFlightLog(const FlightLog& log, const TimeRange& range);

}  // namespace aerosens
