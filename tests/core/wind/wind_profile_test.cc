// Wind profiles against the docs/method.md §5 formulas, written out again here independently of the
// code, plus the table profile and the strict config parser.
#include "core/wind/wind_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/common/error.h"
#include "core/config/config_node.h"

namespace aerosens {
namespace {

constexpr double kTol = 1e-12;

void ExpectVecNear(const Vec3d& a, double n, double e, double d, double tol = kTol) {
  EXPECT_NEAR(a.x(), n, tol);
  EXPECT_NEAR(a.y(), e, tol);
  EXPECT_NEAR(a.z(), d, tol);
}

WindProfileOptions Parse(const std::string& yaml) {
  return ParseWindProfileOptions(ConfigNode::LoadString(yaml, "profile.yaml"));
}

// Message of the InputError thrown by parsing `yaml` ("" if none).
std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const double kTimes[] = {0.0, 10.0, 29.5, 30.0, 31.7, 35.0, 42.25, 59.9, 60.0, 60.1, 75.0, 90.0};

TEST(WindProfile, SteadyMatchesMethod) {
  const WindProfileOptions o = Parse("type: steady\n");
  for (double t : kTimes) ExpectVecNear(EvaluateWindProfile(o, t), 5.0, 5.0, -1.0);
}

TEST(WindProfile, LinearMatchesMethod) {
  const WindProfileOptions o = Parse("type: linear\n");
  for (double t : kTimes) {
    double wx, wy, wz;
    if (t < 30.0) {
      wx = 2.0, wy = 2.0, wz = -1.0;
    } else if (t <= 60.0) {
      wx = 2.0 + 0.2 * (t - 30.0), wy = 2.0 + 0.1 * (t - 30.0), wz = -1.0 - 0.05 * (t - 30.0);
    } else {
      wx = 8.0, wy = 5.0, wz = -2.5;
    }
    ExpectVecNear(EvaluateWindProfile(o, t), wx, wy, wz);
  }
}

TEST(WindProfile, AbruptMatchesMethod) {
  const WindProfileOptions o = Parse("type: abrupt\n");
  for (double t : kTimes) {
    const double s = 1.0 / (1.0 + std::exp(-0.7 * (t - 35.0)));
    ExpectVecNear(EvaluateWindProfile(o, t), 2.0 + 5.0 * s, 2.0 + 5.0 * s, -1.0 - s);
  }
  // docs/method.md: within 3% of the end values outside 30..60 s.
  EXPECT_NEAR(EvaluateWindProfile(o, 30.0).x(), 2.0, 0.03 * 5.0);
  EXPECT_NEAR(EvaluateWindProfile(o, 60.0).x(), 7.0, 0.03 * 5.0);
}

TEST(WindProfile, SinusoidalMatchesMethodWithDefaultAndGivenPhase) {
  const WindProfileOptions o0 = Parse("type: sinusoidal\n");
  const WindProfileOptions o30 = Parse("type: sinusoidal\nphase_deg: 30\n");
  const double phi30 = 30.0 * 3.14159265358979323846 / 180.0;
  for (double t : kTimes) {
    ExpectVecNear(EvaluateWindProfile(o0, t), 5.0 + 2.0 * std::sin(0.1 * t),
                  5.0 + 2.0 * std::cos(0.1 * t), -1.0 + 0.5 * std::sin(0.1 * t));
    ExpectVecNear(EvaluateWindProfile(o30, t), 5.0 + 2.0 * std::sin(0.1 * t + phi30),
                  5.0 + 2.0 * std::cos(0.1 * t + phi30), -1.0 + 0.5 * std::sin(0.1 * t + phi30));
  }
}

TEST(WindProfile, EveryNumberIsConfigurable) {
  ExpectVecNear(EvaluateWindProfile(Parse("type: steady\nwind_ned_m_s: [1, -2, 0.5]\n"), 3.0), 1.0,
                -2.0, 0.5);

  const WindProfileOptions lin = Parse(
      "type: linear\nt_start_s: 10\nt_end_s: 20\nstart_ned_m_s: [1, 0, 0]\nrate_ned_m_s2: [0.5, "
      "-1, 0.1]\n");
  ExpectVecNear(EvaluateWindProfile(lin, 5.0), 1.0, 0.0, 0.0);
  ExpectVecNear(EvaluateWindProfile(lin, 14.0), 1.0 + 0.5 * 4.0, -4.0, 0.4);
  ExpectVecNear(EvaluateWindProfile(lin, 30.0), 1.0 + 0.5 * 10.0, -10.0, 1.0);

  const WindProfileOptions ab = Parse(
      "type: abrupt\nt_center_s: 50\nsteepness_1_s: 2\nstart_ned_m_s: [0, 1, 0]\nstep_ned_m_s: [3, "
      "0, -2]\n");
  const double s = 1.0 / (1.0 + std::exp(-2.0 * (51.0 - 50.0)));
  ExpectVecNear(EvaluateWindProfile(ab, 51.0), 3.0 * s, 1.0, -2.0 * s);

  const WindProfileOptions sn = Parse(
      "type: sinusoidal\nmean_ned_m_s: [1, 2, 3]\namplitude_ned_m_s: [0.1, 0.2, 0.3]\nomega_rad_s: "
      "0.5\nphase_deg: -90\n");
  const double a = 0.5 * 7.0 - 3.14159265358979323846 / 2.0;
  ExpectVecNear(EvaluateWindProfile(sn, 7.0), 1.0 + 0.1 * std::sin(a), 2.0 + 0.2 * std::cos(a),
                3.0 + 0.3 * std::sin(a));
}

TEST(WindProfile, DefaultOptionsAreSteadyMethodValues) {
  const WindProfileOptions o;
  EXPECT_EQ(o.type, WindProfileType::kSteady);
  ExpectVecNear(EvaluateWindProfile(o, 12.0), 5.0, 5.0, -1.0);
}

TEST(WindProfile, TableInterpolatesAndIsConstantOutside) {
  const WindProfileOptions o = Parse(
      "type: table\n"
      "points:\n"
      "  - [10, 1, 2, -1]\n"
      "  - [20, 3, 2, 0]\n"
      "  - [40, 3, -2, 1]\n");
  ExpectVecNear(EvaluateWindProfile(o, 0.0), 1.0, 2.0, -1.0);
  ExpectVecNear(EvaluateWindProfile(o, 10.0), 1.0, 2.0, -1.0);
  ExpectVecNear(EvaluateWindProfile(o, 12.5), 1.5, 2.0, -0.75);
  ExpectVecNear(EvaluateWindProfile(o, 20.0), 3.0, 2.0, 0.0);
  ExpectVecNear(EvaluateWindProfile(o, 35.0), 3.0, -1.0, 0.75);
  ExpectVecNear(EvaluateWindProfile(o, 40.0), 3.0, -2.0, 1.0);
  ExpectVecNear(EvaluateWindProfile(o, 90.0), 3.0, -2.0, 1.0);

  const WindProfileOptions one = Parse("type: table\npoints: [[5, 1, 1, 1]]\n");
  ExpectVecNear(EvaluateWindProfile(one, 0.0), 1.0, 1.0, 1.0);
  ExpectVecNear(EvaluateWindProfile(one, 50.0), 1.0, 1.0, 1.0);
}

TEST(WindProfile, BadTablesAreRejected) {
  EXPECT_NE(
      ParseError("type: table\npoints: [[0, 1, 1, 1], [0, 2, 2, 2]]\n").find("strictly increasing"),
      std::string::npos);
  EXPECT_NE(
      ParseError("type: table\npoints: [[5, 1, 1, 1], [4, 2, 2, 2]]\n").find("strictly increasing"),
      std::string::npos);
  EXPECT_NE(ParseError("type: table\npoints: [[0, 1, 1]]\n").find("4 numbers"), std::string::npos);
  EXPECT_NE(ParseError("type: table\npoints: [[0, 1, 1, x]]\n").find("expected a number"),
            std::string::npos);
  EXPECT_NE(ParseError("type: table\npoints: []\n").find("at least one point"), std::string::npos);
  EXPECT_NE(ParseError("type: table\n").find("points"), std::string::npos);

  WindProfileOptions o;
  o.type = WindProfileType::kTable;
  o.table = {{0.0, Vec3d::Zero()}, {0.0, Vec3d::Ones()}};
  EXPECT_THROW(ValidateWindProfileOptions(o, "test"), InputError);
}

// The ramp's and the gust's consistency have one owner: the parser reports it at the key's line,
// options built in code get the same key.
TEST(WindProfile, OneValidatorForFileAndCode) {
  EXPECT_EQ(ParseError("type: linear\nt_start_s: 10\nt_end_s: 5\n"),
            "profile.yaml:3: key 't_end_s': the ramp needs t_end_s > t_start_s");
  EXPECT_EQ(ParseError("type: abrupt\nsteepness_1_s: 0\n"),
            "profile.yaml:2: key 'steepness_1_s': value 0 must be > 0");
  WindProfileOptions o;
  o.type = WindProfileType::kAbrupt;
  o.abrupt_steepness_1_s = -1.0;
  try {
    ValidateWindProfileOptions(o, "in code");
    ADD_FAILURE() << "a negative steepness accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in code: steepness_1_s: value -1 must be > 0");
  }
}

TEST(WindProfile, ConfigErrorsNameFileLineAndKey) {
  const std::string unknown = ParseError("type: steady\nphase_deg: 10\n");
  EXPECT_NE(unknown.find("phase_deg"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("profile.yaml"), std::string::npos) << unknown;

  const std::string bad_type = ParseError("type: linear\nt_start_s: soon\n");
  EXPECT_NE(bad_type.find("profile.yaml:2"), std::string::npos) << bad_type;
  EXPECT_NE(bad_type.find("t_start_s"), std::string::npos) << bad_type;

  EXPECT_NE(ParseError("type: gusty\n").find("gusty"), std::string::npos);
  EXPECT_NE(ParseError("wind_ned_m_s: [1, 2, 3]\n").find("type"), std::string::npos);
  EXPECT_NE(ParseError("type: steady\nwind_ned_m_s: [1, 2]\n").find("wind_ned_m_s"),
            std::string::npos);
  EXPECT_NE(ParseError("type: linear\nt_start_s: 60\nt_end_s: 30\n").find("t_end_s"),
            std::string::npos);
  EXPECT_NE(ParseError("type: abrupt\nsteepness_1_s: 0\n").find("steepness_1_s"),
            std::string::npos);
}

}  // namespace
}  // namespace aerosens
