// The air density a log states (core/flight_log/log_air_density.h): absent keys give nothing, valid
// values are returned as written, malformed ones are errors naming the key and the value.
#include "core/flight_log/log_air_density.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"

namespace aerosens {
namespace {

FlightLog WithMetadata(const std::string& key, const std::string& value) {
  FlightLog log;
  log.metadata[key] = value;
  return log;
}

std::string ErrorOf(const FlightLog& log, bool density) {
  try {
    if (density) {
      (void)MetadataDensity(log);
    } else {
      (void)MetadataAltitude(log);
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LogAirDensity, AbsentKeysGiveNothing) {
  const FlightLog log;
  EXPECT_FALSE(MetadataDensity(log).has_value());
  EXPECT_FALSE(MetadataAltitude(log).has_value());
}

TEST(LogAirDensity, ValidValuesAreReadAsWritten) {
  EXPECT_EQ(MetadataDensity(WithMetadata("density_kg_m3", "1.1116")).value(), 1.1116);
  EXPECT_EQ(MetadataAltitude(WithMetadata("altitude_m", "-20")).value(), -20.0);
  EXPECT_EQ(MetadataAltitude(WithMetadata("altitude_m", "10999.5")).value(), 10999.5);
}

TEST(LogAirDensity, MalformedValuesNameTheKeyAndValue) {
  for (const char* bad : {"abc", "0", "-1.2", "nan", "inf", ""}) {
    const std::string e = ErrorOf(WithMetadata("density_kg_m3", bad), true);
    EXPECT_NE(e.find("'density_kg_m3'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find(std::string("'") + bad + "'"), std::string::npos) << e;
  }
  for (const char* bad : {"high", "11000", "12000", "nan"}) {
    const std::string e = ErrorOf(WithMetadata("altitude_m", bad), false);
    EXPECT_NE(e.find("'altitude_m'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("below 11000 m"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace aerosens
