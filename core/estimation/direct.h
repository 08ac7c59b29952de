// The direct wind calculation with flow-angle vanes (docs/method.md §8), the baseline the EKF is
// compared with:
//   V_b = V [cos(alpha) cos(beta), sin(beta), sin(alpha) cos(beta)]
//   W   = V_g - R_ned_body(psi, theta, phi) V_b
// from the measured airspeed V, vanes alpha and beta and INS attitude, at each INS time. Airspeed
// and vanes are the latest samples at or before the INS time; the GNSS velocity is interpolated
// linearly between the samples around the INS time (default) or held (the latest sample at or
// before it). Interpolation looks one GNSS sample ahead, so it is an offline (non-causal) baseline;
// hold is causal. INS times before the first sample of any input, or where an input is non-finite,
// produce no output. C_L and C_D are those of the estimator's aerodynamic model at the measured air
// data, body rates and controls (the baseline has no force model of its own).
#pragma once

#include "core/aircraft/aircraft.h"
#include "core/estimation/estimator_options.h"
#include "core/estimation/run_estimators.h"
#include "core/flight_log/flight_log.h"

namespace aerosens {

// Status "unavailable" (with a reason) when the log has no vanes.
EstimateSeries RunDirect(const FlightLog& log, const Aircraft& estimator_aircraft,
                         const DirectOptions& options);
// The same into *out, reusing its buffers (repeated runs, e.g. in a sweep, then do not allocate).
void RunDirectInto(const FlightLog& log, const Aircraft& estimator_aircraft,
                   const DirectOptions& options, EstimateSeries* out);

}  // namespace aerosens
