// The air density a flight log states in its metadata, read in one place for the estimators and
// the fit: `density_kg_m3` (written by the simulator and by the ULog conversion when known), and
// `altitude_m` (for the ISA density). Each caller decides what to do when the log states neither
// (the estimators use their configured altitude, the fit asks for air.density_kg_m3).
#pragma once

#include <optional>

#include "core/flight_log/flight_log.h"

namespace aerosens {

// How a density taken from MetadataDensity is described in diagnostics and reports.
inline constexpr const char* kMetadataDensitySource = "log metadata density_kg_m3";

// The metadata's density_kg_m3 in kg/m^3; nullopt when the key is absent. A value that is not a
// positive finite number is an InputError naming the key and the value (never silently replaced).
std::optional<double> MetadataDensity(const FlightLog& log);

// The metadata's altitude_m in m; nullopt when absent. A value that is not a finite number below
// 11,000 m (the troposphere of the ISA model) is an InputError naming the key and the value.
std::optional<double> MetadataAltitude(const FlightLog& log);

}  // namespace aerosens
