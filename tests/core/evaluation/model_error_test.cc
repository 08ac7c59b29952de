// Parsing and applying --error NAME=VALUE[%] model errors (estimator copy only).
#include "core/evaluation/model_error.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

TEST(ModelError, AbsoluteAndRelativeForms) {
  const CoefficientError a = ParseCoefficientError("CL0=+0.05");
  EXPECT_EQ(a.name, "CL0");
  EXPECT_DOUBLE_EQ(a.value, 0.05);
  EXPECT_FALSE(a.relative);
  const CoefficientError b = ParseCoefficientError("CD0=-10%");
  EXPECT_TRUE(b.relative);
  EXPECT_DOUBLE_EQ(b.value, -0.1);
  Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const double cl0 = ac.Get("CL0"), cd0 = ac.Get("CD0");
  ApplyCoefficientErrors({a, b, ParseCoefficientError("CLalpha=1")}, &ac);
  EXPECT_DOUBLE_EQ(ac.Get("CL0"), cl0 + 0.05);
  EXPECT_DOUBLE_EQ(ac.Get("CD0"), cd0 * 0.9);
  EXPECT_DOUBLE_EQ(ac.Get("CLalpha"), 4.02 + 1.0);
}

TEST(ModelError, BadFormsAreInputErrors) {
  for (const char* bad : {"CL0", "CL0=", "=0.1", "CL0=abc", "CL0=0.1x", "CLzero=0.1", "CL0=nan"}) {
    EXPECT_THROW(ParseCoefficientError(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace aerosens
