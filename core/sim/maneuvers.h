// Excitation maneuvers for system identification and heading changes for turns and orbits.
//
// Surface excitations (delta_a, delta_e, rad) and throttle excitations (fraction of full throttle)
// are offsets added to the autopilot output (autopilot.h); heading maneuvers shift the autopilot's
// heading command. With A the amplitude, t0 the start and w the pulse width:
//   doublet   +A on [t0, t0 + w), -A on [t0 + w, t0 + 2w)
//   3-2-1-1   +A for 3w, -A for 2w, +A for w, -A for w (Koehler's multistep; Klein & Morelli,
//             "Aircraft System Identification", 2006, ch. 9)
//   sweep     A sin(phase(tau)), tau = t - t0 in [0, T): linear, f(tau) = f0 + (f1 - f0) tau / T,
//   or
//             logarithmic, f(tau) = f0 (f1 / f0)^(tau / T); phase = 2 pi int_0^tau f
//   multisine sum over harmonics k of the base frequency 1/P of sin(2 pi k tau / P + phi_k) for
//             tau in [0, cycles P). The harmonics k_min..k_max (k_min = ceil(f_min P), k_max =
//             floor(f_max P)) are dealt round-robin to the listed channels, so different channels
//             share no frequency and are orthogonal over each period; each channel uses Schroeder
//             phases phi_m = -pi m (m - 1) / M over its own M harmonics (Schroeder, IEEE Trans.
//             Inf. Theory 16, 1970; Morelli, "Multiple input design for real-time parameter
//             estimation", 2003) and is scaled so its peak over one period is A.
//   turn      heading command changes by Delta at rate r: offset sign(Delta) r tau until |Delta|
//   orbit     heading command turns at rate r for duration T (r T of heading, any number of
//   circles)
// Outside its time window a maneuver contributes nothing (turns keep their final heading offset).
#pragma once

#include <string>
#include <vector>

#include "core/aircraft/aero_model.h"

namespace aerosens {

class ConfigNode;

enum class ManeuverType { kDoublet, k3211, kSweep, kMultisine, kTurn, kOrbit };
enum class ManeuverChannel { kAileron, kElevator, kThrottle };
enum class SweepSpacing { kLinear, kLogarithmic };

std::string ManeuverTypeName(
    ManeuverType type);  // "doublet", "3211", "sweep", "multisine", "turn", "orbit"
std::string ManeuverChannelName(ManeuverChannel channel);  // "aileron", "elevator", "throttle"

struct MultisineChannel {
  ManeuverChannel channel = ManeuverChannel::kElevator;
  double amplitude = 0.0;  // rad (surfaces) or throttle fraction; peak of the channel's signal
};

struct Maneuver {
  ManeuverType type = ManeuverType::kDoublet;
  double start_s = 0.0;  // s
  // doublet, 3211, sweep
  ManeuverChannel channel = ManeuverChannel::kElevator;
  double amplitude =
      0.0;  // rad (surfaces, config key amplitude_deg) or throttle fraction (amplitude)
  double pulse_width_s = 0.5;  // s, w of the doublet and 3-2-1-1
  // sweep
  double duration_s = 20.0;  // s, T of the sweep and of the orbit
  double f_start_hz = 0.1;   // Hz, f0
  double f_end_hz = 2.0;     // Hz, f1
  SweepSpacing spacing = SweepSpacing::kLinear;
  // multisine
  double period_s = 10.0;  // s, P
  int cycles = 2;          // number of periods played
  double f_min_hz = 0.0;   // Hz, lowest frequency (0: the base frequency 1/P)
  double f_max_hz = 2.0;   // Hz, highest frequency
  std::vector<MultisineChannel> channels;
  // turn and orbit
  double heading_change_rad = 0.0;            // rad, Delta of a turn (signed; + is to the right)
  double turn_rate_rad_s = 10.0 * kDegToRad;  // rad/s, r (signed for orbits; magnitude for turns)
};

struct ManeuverOptions {
  std::vector<Maneuver> items;
};

// Reads the optional `maneuvers:` list of a scenario. Each item is a mapping with `type` and the
// keys of that type (docs/simulator.md):
//   doublet / 3211: start_s, channel, amplitude_deg (surfaces) or amplitude (throttle),
//   pulse_width_s sweep:     start_s, channel, amplitude_deg | amplitude, duration_s, f_start_hz,
//   f_end_hz, spacing multisine: start_s, period_s, cycles, f_min_hz, f_max_hz, channels:
//   [{channel, amplitude_deg | amplitude}] turn:      start_s, heading_change_deg, rate_deg_s
//   orbit:     start_s, duration_s, rate_deg_s
ManeuverOptions ParseManeuverOptions(const ConfigNode& list_node);

// Throws InputError (prefixed by `context`) if an option is out of range (for options built in
// code).
void ValidateManeuverOptions(const ManeuverOptions& options, const std::string& context);

// Evaluates the maneuvers of a scenario. Multisine harmonics are precomputed; evaluation allocates
// nothing.
class ManeuverSchedule {
 public:
  ManeuverSchedule() = default;
  explicit ManeuverSchedule(const ManeuverOptions& options);

  // Sum of the control offsets at time t_s (rad, rad, throttle fraction).
  Controls<double> Excitation(double t_s) const;
  // Sum of the heading-command offsets (rad) and their rate (rad/s) at time t_s.
  void HeadingOffset(double t_s, double* offset_rad, double* rate_rad_s) const;

  // Signal of one multisine channel (index into Maneuver::channels) of item `item` at time t_s.
  double MultisineValue(std::size_t item, std::size_t channel, double t_s) const;

  const ManeuverOptions& options() const { return options_; }

 private:
  // A channel's harmonics have the frequencies omega_first + j omega_step, j = 0..M-1, and the phases
  // phi_j (stored as cos, sin), so a sum needs two sincos and a complex recurrence, not M sines.
  struct PhaseRotor {
    double cos_phase;
    double sin_phase;
  };
  struct MultisineSignal {
    ManeuverChannel channel;
    double scale;        // per-harmonic amplitude that makes the peak equal the channel amplitude
    double omega_first;  // rad/s
    double omega_step;   // rad/s
    std::vector<PhaseRotor> phases;
  };

  double ChannelSignal(const Maneuver& m, double tau) const;
  // sum_j sin((omega_first + j omega_step) tau + phi_j), tau in [0, period).
  static double SumHarmonics(const MultisineSignal& s, double tau);

  ManeuverOptions options_;
  std::vector<std::vector<MultisineSignal>> multisines_;  // per item (empty for other types)
};

}  // namespace aerosens
