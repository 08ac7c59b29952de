#include "identification/residuals.h"

namespace aerosens::identification {

ChannelSet SelectChannels(const FitOptions& o, const FitData& data) {
  ChannelSet c;
  const auto set = [&](int ch, bool on, double sigma) {
    c.on[static_cast<std::size_t>(ch)] = on;
    c.sigma[static_cast<std::size_t>(ch)] = sigma;
  };
  for (int i = 0; i < 3; ++i) set(kChAx + i, o.residuals.specific_force, o.sigmas.accel_m_s2);
  set(kChAirspeed, o.residuals.airspeed, o.sigmas.airspeed_m_s);
  const bool vanes = o.residuals.vanes != UseChannel::kNo && data.has_vanes;
  set(kChAlpha, vanes, o.sigmas.vane_rad);
  set(kChBeta, vanes, o.sigmas.vane_rad);
  for (int i = 0; i < 3; ++i)
    set(kChMomentL + i, o.residuals.moments && data.has_omega_dot, o.sigmas.moment_n_m);
  return c;
}

double MeasuredChannel(const FitSample& s, const MassProperties& mp, int channel) {
  switch (channel) {
    case kChAx:
      return s.specific_force_body(0);
    case kChAy:
      return s.specific_force_body(1);
    case kChAz:
      return s.specific_force_body(2);
    case kChAirspeed:
      return s.airspeed_m_s;
    case kChAlpha:
      return s.alpha_vane_rad;
    case kChBeta:
      return s.beta_vane_rad;
    default:
      return MeasuredMoment(s, mp)(channel - kChMomentL);
  }
}

}  // namespace aerosens::identification
