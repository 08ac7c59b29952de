// Flight-path reconstruction (data compatibility): the kinematic equations driven by the inertial
// sensors, corrected by the attitude and GNSS measurements, smoothed forward and backward (Klein &
// Morelli, "Aircraft System Identification", 2006, ch. 10; Mulder et al., "Non-linear aircraft
// flight path reconstruction review", Prog. Aerosp. Sci. 35, 1999). It gives the fit clean
// regressors: the white noise of the INS attitude (1 deg) and GNSS velocity (0.3 m/s) would
// otherwise corrupt the computed angle of attack by about 1.4 deg per sample and bias the lift
// slope towards zero.
//
// Two extended Kalman filters with Rauch-Tung-Striebel smoothing, run in sequence:
//  1. attitude x = [psi, theta, phi, b_p, b_q, b_r]: deta/dt = T(eta) (omega_meas - b) (Euler-rate
//     matrix, docs/method.md §2), midpoint integration between INS epochs; measured eta (yaw innovation
//     wrapped); b a random walk.
//  2. velocity x = [v_n, v_e, v_d, b_x, b_y, b_z]: dv/dt = R_ned_body (a_meas - b) + [0, 0, g] with
//  the
//     smoothed attitude; GNSS velocity applied at the first INS epoch at or after its timestamp
//     (extrapolated over the gap with the current acceleration); b a random walk.
// Units: rad, rad/s, m/s, m/s^2; NED and body axes as in docs/method.md §1.
#pragma once

#include <vector>

#include "core/flight_log/flight_log.h"
#include "core/math/types.h"
#include "identification/fit_options.h"

namespace aerosens::identification {

struct ReconstructedPath {
  std::vector<Vec3d> euler;  // rad, [psi, theta, phi] at each INS epoch; psi continuous (unwrapped)
  std::vector<Vec3d> v_ground_ned;        // m/s at each INS epoch
  std::vector<Vec3d> omega_body;          // rad/s, gyro rates minus the smoothed gyro bias
  Vec3d gyro_bias_rad_s = Vec3d::Zero();  // smoothed estimate at the first epoch
  Vec3d accel_bias_m_s2 = Vec3d::Zero();  // smoothed estimate at the first epoch
};

// `ins` and `gnss` must hold finite values and strictly increasing times, with at least two samples
// each (PrepareFitData ensures it). The GNSS samples before the first INS epoch are ignored.
ReconstructedPath ReconstructFlightPath(const InsStream& ins, const GnssStream& gnss,
                                        const ReconstructionOptions& options);

}  // namespace aerosens::identification
