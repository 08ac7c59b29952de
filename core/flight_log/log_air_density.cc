#include "core/flight_log/log_air_density.h"

#include <cmath>
#include <string>

#include "core/common/csv.h"
#include "core/common/error.h"

namespace aerosens {
namespace {

// The metadata value of `key` as a number, nullopt when absent; a value that is not a finite number
// accepted by `valid` is an InputError.
std::optional<double> MetadataNumber(const FlightLog& log, const char* key, const char* expected,
                                     bool (*valid)(double)) {
  const auto it = log.metadata.find(key);
  if (it == log.metadata.end()) return std::nullopt;
  const std::optional<double> v = ParseDouble(it->second);
  if (!v || !std::isfinite(*v) || !valid(*v)) {
    throw InputError(std::string("flight log metadata '") + key + "': expected " + expected +
                     ", got '" + it->second + "'");
  }
  return v;
}

}  // namespace

std::optional<double> MetadataDensity(const FlightLog& log) {
  return MetadataNumber(log, "density_kg_m3", "a positive number",
                        [](double v) { return v > 0.0; });
}

std::optional<double> MetadataAltitude(const FlightLog& log) {
  return MetadataNumber(log, "altitude_m", "an altitude below 11000 m",
                        [](double v) { return v < 11000.0; });
}

}  // namespace aerosens
