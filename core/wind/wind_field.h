// The wind a simulated aircraft flies through: a deterministic profile plus optional Dryden
// turbulence, W(t) = W_profile(t) + [u_g, v_g, w_g] in NED, m/s (docs/method.md §5). Sampled on the
// simulator's fixed step grid t = k dt.
#pragma once

#include <cstdint>

#include "core/math/types.h"
#include "core/wind/dryden.h"
#include "core/wind/wind_profile.h"

namespace aerosens {

class ConfigNode;

struct WindOptions {
  WindProfileOptions profile;
  DrydenOptions turbulence;
};

// Reads a `wind:` mapping: `profile:` (required, see ParseWindProfileOptions) and `turbulence:`
// (optional; absent means the default DrydenOptions, i.e. the study's default turbulence).
WindOptions ParseWindOptions(const ConfigNode& node);

class WindField {
 public:
  // airspeed_m_s and altitude_m set the Dryden filters (frozen turbulence at the nominal flight
  // condition); dt_s is the simulation step; seed feeds the turbulence streams.
  WindField(const WindOptions& options, double airspeed_m_s, double altitude_m, double dt_s,
            std::uint64_t seed);

  // Total and profile wind (NED, m/s) at step k, t = k dt. Must be called once per step, k = 0, 1,
  // 2, ... in order (a violated order is a programming error: std::logic_error).
  void Step(std::int64_t k, Vec3d* total_ned, Vec3d* profile_ned);

  const DrydenTurbulence& turbulence() const { return turbulence_; }

 private:
  WindProfileOptions profile_;
  DrydenTurbulence turbulence_;
  double dt_s_;
  std::int64_t next_k_ = 0;
};

}  // namespace aerosens
