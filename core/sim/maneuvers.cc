#include "core/sim/maneuvers.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"

namespace aerosens {
namespace {

constexpr double kMaxThrottleAmplitude = 1.0;
constexpr double kMaxSurfaceAmplitudeRad = 30.0 * kDegToRad;
constexpr int kMaxHarmonics = 10000;

ManeuverChannel ParseChannel(const ConfigNode& node) {
  std::string name = "elevator";
  node.ReadChoice("channel", &name, {"aileron", "elevator", "throttle"});
  if (name == "aileron") return ManeuverChannel::kAileron;
  if (name == "throttle") return ManeuverChannel::kThrottle;
  return ManeuverChannel::kElevator;
}

// Surfaces take `amplitude_deg`, the throttle takes `amplitude` (a fraction of full throttle).
double ParseAmplitude(const ConfigNode& node, ManeuverChannel channel) {
  if (channel == ManeuverChannel::kThrottle) {
    if (node.Has("amplitude_deg"))
      node.Fail("amplitude_deg",
                "the throttle channel takes 'amplitude' (a fraction), not degrees");
    if (!node.Has("amplitude"))
      node.Fail("", "missing required key '" +
                        (node.key_path().empty() ? std::string() : node.key_path() + ".") +
                        "amplitude'");
    double a = 0.0;
    node.Read("amplitude", &a);
    return a;
  }
  if (node.Has("amplitude")) node.Fail("amplitude", "surface channels take 'amplitude_deg'");
  if (!node.Has("amplitude_deg"))
    node.Fail("", "missing required key '" +
                      (node.key_path().empty() ? std::string() : node.key_path() + ".") +
                      "amplitude_deg'");
  double a = 0.0;
  node.ReadAngleDeg("amplitude_deg", &a);
  return a;
}

double SignOf(double v) { return v < 0.0 ? -1.0 : 1.0; }

void AddTo(Controls<double>* u, ManeuverChannel channel, double value) {
  switch (channel) {
    case ManeuverChannel::kAileron:
      u->delta_a += value;
      break;
    case ManeuverChannel::kElevator:
      u->delta_e += value;
      break;
    case ManeuverChannel::kThrottle:
      u->delta_p += value;
      break;
  }
}

int HarmonicMin(const Maneuver& m) {
  return std::max(1, static_cast<int>(std::ceil(m.f_min_hz * m.period_s - 1e-9)));
}
int HarmonicMax(const Maneuver& m) {
  return static_cast<int>(std::floor(m.f_max_hz * m.period_s + 1e-9));
}

}  // namespace

std::string ManeuverTypeName(ManeuverType type) {
  switch (type) {
    case ManeuverType::kDoublet:
      return "doublet";
    case ManeuverType::k3211:
      return "3211";
    case ManeuverType::kSweep:
      return "sweep";
    case ManeuverType::kMultisine:
      return "multisine";
    case ManeuverType::kTurn:
      return "turn";
    case ManeuverType::kOrbit:
      return "orbit";
  }
  return "unknown";
}

std::string ManeuverChannelName(ManeuverChannel channel) {
  switch (channel) {
    case ManeuverChannel::kAileron:
      return "aileron";
    case ManeuverChannel::kElevator:
      return "elevator";
    case ManeuverChannel::kThrottle:
      return "throttle";
  }
  return "unknown";
}

namespace {

// The ranges of one maneuver, named by the key of its item ("pulse_width_s"; "channels" for a
// multisine's channel list): the first value outside its range, if any. The parser reports it at
// the key's line, ValidateManeuverOptions for maneuvers built in code.
std::optional<OptionProblem> ManeuverProblem(const Maneuver& m) {
  const auto amplitude_problem = [](ManeuverChannel c, double a) -> std::optional<OptionProblem> {
    if (c == ManeuverChannel::kThrottle) {
      if (!(std::isfinite(a) && std::abs(a) <= kMaxThrottleAmplitude))
        return OptionProblem{"amplitude", ValueText(a) + " must be in [-1, 1]"};
    } else if (!(std::isfinite(a) && std::abs(a) <= kMaxSurfaceAmplitudeRad)) {
      return OptionProblem{"amplitude_deg", "must be within +-30 deg"};
    }
    return std::nullopt;
  };
  if (!(m.start_s >= 0.0) || !std::isfinite(m.start_s))
    return OptionProblem{"start_s", "must be >= 0"};
  switch (m.type) {
    case ManeuverType::kDoublet:
    case ManeuverType::k3211:
      if (auto p = PositiveProblem("pulse_width_s", m.pulse_width_s)) return p;
      return amplitude_problem(m.channel, m.amplitude);
    case ManeuverType::kSweep:
      for (const auto& [key, v] : {std::pair<const char*, double>{"duration_s", m.duration_s},
                                   {"f_start_hz", m.f_start_hz},
                                   {"f_end_hz", m.f_end_hz}}) {
        if (auto p = PositiveProblem(key, v)) return p;
      }
      return amplitude_problem(m.channel, m.amplitude);
    case ManeuverType::kMultisine: {
      if (auto p = PositiveProblem("period_s", m.period_s)) return p;
      if (m.cycles < 1 || m.cycles > 1000) return OptionProblem{"cycles", "must be in [1, 1000]"};
      if (!(m.f_min_hz >= 0.0 && m.f_min_hz <= 1e6))
        return OptionProblem{"f_min_hz", "must be in [0, 1e6] Hz"};
      if (auto p = PositiveProblem("f_max_hz", m.f_max_hz)) return p;
      if (m.channels.empty())
        return OptionProblem{"channels", "a multisine needs at least one channel"};
      std::set<ManeuverChannel> seen;
      for (const MultisineChannel& c : m.channels) {
        if (!seen.insert(c.channel).second)
          return OptionProblem{"channels", "channel listed twice in one multisine"};
        if (auto p = amplitude_problem(c.channel, c.amplitude))
          return OptionProblem{"channels", p->key + " " + p->what};
      }
      const int n = HarmonicMax(m) - HarmonicMin(m) + 1;
      if (n < static_cast<int>(m.channels.size())) {
        return OptionProblem{"f_max_hz", "only " + std::to_string(std::max(n, 0)) +
                                             " harmonics of 1/period_s lie in [f_min_hz, f_max_hz] "
                                             "for " +
                                             std::to_string(m.channels.size()) +
                                             " channels; raise f_max_hz or period_s"};
      }
      if (n > kMaxHarmonics)
        return OptionProblem{"f_max_hz", "more than 10000 harmonics; lower f_max_hz or period_s"};
      return std::nullopt;
    }
    case ManeuverType::kTurn:
      if (!std::isfinite(m.heading_change_rad))
        return OptionProblem{"heading_change_deg", "must be finite"};
      if (!(m.turn_rate_rad_s > 0.0) || !std::isfinite(m.turn_rate_rad_s))
        return OptionProblem{"rate_deg_s", "must be > 0"};
      return std::nullopt;
    case ManeuverType::kOrbit:
      if (auto p = PositiveProblem("duration_s", m.duration_s)) return p;
      if (m.turn_rate_rad_s == 0.0 || !std::isfinite(m.turn_rate_rad_s))
        return OptionProblem{"rate_deg_s", "must be non-zero (+ turns right, - left)"};
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

ManeuverOptions ParseManeuverOptions(const ConfigNode& list_node) {
  ManeuverOptions options;
  for (const ConfigNode& item : list_node.Items()) {
    if (!item.IsMap()) item.Fail("", "expected a mapping with a 'type' key");
    Maneuver m;
    std::string type = item.RequireString("type");
    item.ReadChoice("type", &type, {"doublet", "3211", "sweep", "multisine", "turn", "orbit"});
    item.Read("start_s", &m.start_s);
    if (type == "doublet" || type == "3211") {
      m.type = type == "doublet" ? ManeuverType::kDoublet : ManeuverType::k3211;
      m.channel = ParseChannel(item);
      m.amplitude = ParseAmplitude(item, m.channel);
      item.Read("pulse_width_s", &m.pulse_width_s);
    } else if (type == "sweep") {
      m.type = ManeuverType::kSweep;
      m.channel = ParseChannel(item);
      m.amplitude = ParseAmplitude(item, m.channel);
      item.Read("duration_s", &m.duration_s);
      item.Read("f_start_hz", &m.f_start_hz);
      item.Read("f_end_hz", &m.f_end_hz);
      std::string spacing = "linear";
      item.ReadChoice("spacing", &spacing, {"linear", "log"});
      m.spacing = spacing == "log" ? SweepSpacing::kLogarithmic : SweepSpacing::kLinear;
    } else if (type == "multisine") {
      m.type = ManeuverType::kMultisine;
      item.Read("period_s", &m.period_s);
      item.Read("cycles", &m.cycles);
      item.Read("f_min_hz", &m.f_min_hz);
      item.Read("f_max_hz", &m.f_max_hz);
      const ConfigNode channels = item.Child("channels");
      std::set<ManeuverChannel> seen;
      for (const ConfigNode& c : channels.Items()) {
        if (!c.IsMap()) c.Fail("", "expected a mapping {channel, amplitude_deg | amplitude}");
        MultisineChannel mc;
        if (!c.Has("channel")) c.Fail("", "missing required key '" + c.key_path() + ".channel'");
        mc.channel = ParseChannel(c);
        if (!seen.insert(mc.channel).second)  // at the repeated item's own line
          c.Fail("channel", "channel listed twice in one multisine");
        mc.amplitude = ParseAmplitude(c, mc.channel);
        c.CheckNoUnknownKeys();
        m.channels.push_back(mc);
      }
      if (m.channels.empty()) channels.Fail("", "a multisine needs at least one channel");
    } else if (type == "turn") {
      m.type = ManeuverType::kTurn;
      if (!item.Has("heading_change_deg"))
        item.Fail("", "missing required key '" + item.key_path() + ".heading_change_deg'");
      item.ReadAngleDeg("heading_change_deg", &m.heading_change_rad);
      if (item.Has("rate_deg_s")) m.turn_rate_rad_s = item.RequireDouble("rate_deg_s") * kDegToRad;
    } else {
      m.type = ManeuverType::kOrbit;
      item.Read("duration_s", &m.duration_s);
      if (item.Has("rate_deg_s")) m.turn_rate_rad_s = item.RequireDouble("rate_deg_s") * kDegToRad;
    }
    item.CheckNoUnknownKeys();
    if (const std::optional<OptionProblem> problem = ManeuverProblem(m))
      item.FailAtPath(problem->key, problem->what);
    options.items.push_back(m);
  }
  return options;
}

void ValidateManeuverOptions(const ManeuverOptions& options, const std::string& context) {
  for (std::size_t i = 0; i < options.items.size(); ++i) {
    const Maneuver& m = options.items[i];
    if (const std::optional<OptionProblem> problem = ManeuverProblem(m)) {
      throw InputError(context + ": maneuver " + std::to_string(i) + " (" +
                       ManeuverTypeName(m.type) + "): " + problem->Describe());
    }
  }
}

ManeuverSchedule::ManeuverSchedule(const ManeuverOptions& options) : options_(options) {
  ValidateManeuverOptions(options_, "maneuvers");
  multisines_.resize(options_.items.size());
  for (std::size_t i = 0; i < options_.items.size(); ++i) {
    const Maneuver& m = options_.items[i];
    if (m.type != ManeuverType::kMultisine) continue;
    const int k_min = HarmonicMin(m), k_max = HarmonicMax(m);
    const std::size_t n_channels = m.channels.size();
    std::vector<MultisineSignal>& signals = multisines_[i];
    signals.resize(n_channels);
    const double omega_base = 2.0 * kPi / m.period_s;
    for (std::size_t c = 0; c < n_channels; ++c) {
      MultisineSignal& s = signals[c];
      s.channel = m.channels[c].channel;
      // Round-robin: channel c holds harmonics k_min + c, k_min + c + n_channels, ...
      const int k_first = k_min + static_cast<int>(c);
      const int count = (k_max - k_first) / static_cast<int>(n_channels) + 1;
      s.omega_first = omega_base * k_first;
      s.omega_step = omega_base * static_cast<double>(n_channels);
      const double big_m = static_cast<double>(count);
      for (int j = 0; j < count; ++j) {
        const double mm = static_cast<double>(j + 1);
        const double phase = std::remainder(-kPi * mm * (mm - 1.0) / big_m, 2.0 * kPi);
        s.phases.push_back({std::cos(phase), std::sin(phase)});
      }
      const int samples = std::max(4096, 64 * k_max);
      double peak = 0.0;
      for (int n = 0; n < samples; ++n) {
        peak = std::max(peak, std::abs(SumHarmonics(s, m.period_s * n / samples)));
      }
      s.scale = peak > 0.0 ? m.channels[c].amplitude / peak : 0.0;
    }
  }
}

double ManeuverSchedule::SumHarmonics(const MultisineSignal& s, double tau) {
  // z = exp(i omega_first tau), advanced by exp(i omega_step tau) per harmonic; each term is
  // Im(z exp(i phi_j)).
  double zr = std::cos(s.omega_first * tau), zi = std::sin(s.omega_first * tau);
  const double cr = std::cos(s.omega_step * tau), ci = std::sin(s.omega_step * tau);
  double sum = 0.0;
  for (const PhaseRotor& p : s.phases) {
    sum += zr * p.sin_phase + zi * p.cos_phase;
    const double next_r = zr * cr - zi * ci;
    zi = zr * ci + zi * cr;
    zr = next_r;
  }
  return sum;
}

double ManeuverSchedule::ChannelSignal(const Maneuver& m, double tau) const {
  const double a = m.amplitude;
  const double w = m.pulse_width_s;
  switch (m.type) {
    case ManeuverType::kDoublet:
      if (tau < 0.0 || tau >= 2.0 * w) return 0.0;
      return tau < w ? a : -a;
    case ManeuverType::k3211:
      if (tau < 0.0 || tau >= 7.0 * w) return 0.0;
      if (tau < 3.0 * w) return a;
      if (tau < 5.0 * w) return -a;
      if (tau < 6.0 * w) return a;
      return -a;
    case ManeuverType::kSweep: {
      if (tau < 0.0 || tau >= m.duration_s) return 0.0;
      double phase;
      if (m.spacing == SweepSpacing::kLinear || m.f_end_hz == m.f_start_hz) {
        phase = 2.0 * kPi *
                (m.f_start_hz * tau + 0.5 * (m.f_end_hz - m.f_start_hz) * tau * tau / m.duration_s);
      } else {
        const double k = std::log(m.f_end_hz / m.f_start_hz) / m.duration_s;
        phase = 2.0 * kPi * m.f_start_hz * std::expm1(k * tau) / k;
      }
      return a * std::sin(phase);
    }
    default:
      return 0.0;
  }
}

double ManeuverSchedule::MultisineValue(std::size_t item, std::size_t channel, double t_s) const {
  const Maneuver& m = options_.items[item];
  if (m.type != ManeuverType::kMultisine) return 0.0;
  const double tau = t_s - m.start_s;
  if (tau < 0.0 || tau >= m.cycles * m.period_s) return 0.0;
  const MultisineSignal& s = multisines_[item][channel];
  return s.scale * SumHarmonics(s, std::fmod(tau, m.period_s));
}

Controls<double> ManeuverSchedule::Excitation(double t_s) const {
  Controls<double> u;
  for (std::size_t i = 0; i < options_.items.size(); ++i) {
    const Maneuver& m = options_.items[i];
    const double tau = t_s - m.start_s;
    switch (m.type) {
      case ManeuverType::kDoublet:
      case ManeuverType::k3211:
      case ManeuverType::kSweep:
        AddTo(&u, m.channel, ChannelSignal(m, tau));
        break;
      case ManeuverType::kMultisine:
        if (tau < 0.0 || tau >= m.cycles * m.period_s) break;
        for (std::size_t c = 0; c < m.channels.size(); ++c)
          AddTo(&u, m.channels[c].channel, MultisineValue(i, c, t_s));
        break;
      case ManeuverType::kTurn:
      case ManeuverType::kOrbit:
        break;
    }
  }
  return u;
}

void ManeuverSchedule::HeadingOffset(double t_s, double* offset_rad, double* rate_rad_s) const {
  double offset = 0.0, rate = 0.0;
  for (const Maneuver& m : options_.items) {
    const double tau = t_s - m.start_s;
    if (tau < 0.0) continue;
    if (m.type == ManeuverType::kTurn) {
      const double r = SignOf(m.heading_change_rad) * std::abs(m.turn_rate_rad_s);
      const double duration = std::abs(m.heading_change_rad) / std::abs(m.turn_rate_rad_s);
      if (tau < duration) {
        offset += r * tau;
        rate += r;
      } else {
        offset += m.heading_change_rad;
      }
    } else if (m.type == ManeuverType::kOrbit) {
      if (tau < m.duration_s) {
        offset += m.turn_rate_rad_s * tau;
        rate += m.turn_rate_rad_s;
      } else {
        offset += m.turn_rate_rad_s * m.duration_s;
      }
    }
  }
  *offset_rad = offset;
  *rate_rad_s = rate;
}

}  // namespace aerosens
