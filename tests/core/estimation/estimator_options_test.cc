// The estimator config: the shipped default.yaml, the built-in copy and the in-class defaults
// agree; bad keys and values (including those of the offsets section) are InputErrors naming file,
// line and key.
#include "core/estimation/estimator_options.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/estimation/default_configs.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

void ExpectSame(const EstimatorOptions& a, const EstimatorOptions& b) {
  const EkfOptions& x = a.ekf;
  const EkfOptions& y = b.ekf;
  EXPECT_TRUE(x.sigma_gnss_velocity_m_s.isApprox(y.sigma_gnss_velocity_m_s, 1e-15));
  EXPECT_TRUE(x.sigma_rate_rad_s.isApprox(y.sigma_rate_rad_s, 1e-15));
  EXPECT_TRUE(x.sigma_attitude_rad.isApprox(y.sigma_attitude_rad, 1e-15));
  EXPECT_TRUE(x.sigma_accel_m_s2.isApprox(y.sigma_accel_m_s2, 1e-15));
  EXPECT_DOUBLE_EQ(x.sigma_airspeed_m_s, y.sigma_airspeed_m_s);
  EXPECT_TRUE(x.q_air_velocity_m_s2.isApprox(y.q_air_velocity_m_s2, 1e-15));
  EXPECT_TRUE(x.q_rate_rad_s2.isApprox(y.q_rate_rad_s2, 1e-15));
  EXPECT_TRUE(x.q_attitude_rad_s.isApprox(y.q_attitude_rad_s, 1e-15));
  EXPECT_TRUE(x.q_wind_m_s2.isApprox(y.q_wind_m_s2, 1e-15));
  EXPECT_EQ(x.wind_couples_air_velocity, y.wind_couples_air_velocity);
  EXPECT_TRUE(x.p0_air_velocity_m_s.isApprox(y.p0_air_velocity_m_s, 1e-15));
  EXPECT_TRUE(x.p0_rate_rad_s.isApprox(y.p0_rate_rad_s, 1e-15));
  EXPECT_TRUE(x.p0_attitude_rad.isApprox(y.p0_attitude_rad, 1e-15));
  EXPECT_TRUE(x.p0_wind_m_s.isApprox(y.p0_wind_m_s, 1e-15));
  EXPECT_EQ(x.initial_alpha_from_lift, y.initial_alpha_from_lift);
  EXPECT_DOUBLE_EQ(x.altitude_m, y.altitude_m);
  EXPECT_EQ(x.pd_check_interval_steps, y.pd_check_interval_steps);
  EXPECT_DOUBLE_EQ(x.max_prediction_step_s, y.max_prediction_step_s);
  EXPECT_EQ(a.amae.enabled, b.amae.enabled);
  EXPECT_DOUBLE_EQ(a.amae.long_window_s, b.amae.long_window_s);
  EXPECT_DOUBLE_EQ(a.amae.short_window_s, b.amae.short_window_s);
  EXPECT_DOUBLE_EQ(a.amae.threshold_m_s, b.amae.threshold_m_s);
  EXPECT_DOUBLE_EQ(a.amae.gain_per_m_s, b.amae.gain_per_m_s);
  EXPECT_DOUBLE_EQ(a.amae.weight_long, b.amae.weight_long);
  EXPECT_DOUBLE_EQ(a.amae.weight_short, b.amae.weight_short);
  EXPECT_DOUBLE_EQ(a.amae.weight_raw, b.amae.weight_raw);
  EXPECT_EQ(a.direct.enabled, b.direct.enabled);
  EXPECT_EQ(a.direct.gnss_alignment, b.direct.gnss_alignment);
  EXPECT_EQ(a.offsets.enabled, b.offsets.enabled);
  EXPECT_EQ(a.offsets.state_integration, b.offsets.state_integration);
  EXPECT_DOUBLE_EQ(a.offsets.max_prediction_step_s, b.offsets.max_prediction_step_s);
  for (int i = 0; i < kNumOffsetCoefficients; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const OffsetCoefficientOptions& p = a.offsets.coefficients[k];
    const OffsetCoefficientOptions& q = b.offsets.coefficients[k];
    EXPECT_EQ(p.estimated, q.estimated) << OffsetCoefficientName(i);
    if (!p.estimated || !q.estimated) continue;
    EXPECT_DOUBLE_EQ(p.process_noise_per_sqrt_s, q.process_noise_per_sqrt_s);
    EXPECT_DOUBLE_EQ(p.initial_sigma, q.initial_sigma);
  }
}

TEST(EstimatorOptions, DefaultYamlBuiltInCopyAndInClassDefaultsAgree) {
  const EstimatorOptions file = LoadEstimatorOptions(Config("estimators/default.yaml"));
  ExpectSame(file, EstimatorOptions{});
  ExpectSame(DefaultEstimatorOptions(), file);
  EXPECT_NO_THROW(ValidateEstimatorOptions(file, "default.yaml"));
  // R defaults are the docs/method.md §3 sensor sigmas.
  EXPECT_DOUBLE_EQ(file.ekf.sigma_rate_rad_s(1), 0.5 * kDegToRad);
  EXPECT_DOUBLE_EQ(file.ekf.sigma_attitude_rad(0), 1.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(file.ekf.sigma_gnss_velocity_m_s(2), 0.3);
  EXPECT_DOUBLE_EQ(file.ekf.sigma_airspeed_m_s, 1.0);
  EXPECT_DOUBLE_EQ(file.ekf.sigma_accel_m_s2(0), 0.1);
}

TEST(EstimatorOptions, DefaultOffsetsAreCL0AndCD0) {
  const EstimatorOptions o = LoadEstimatorOptions(Config("estimators/default.yaml"));
  EXPECT_TRUE(o.offsets.enabled);
  EXPECT_EQ(o.offsets.Count(), 2);
  EXPECT_TRUE(o.offsets.coefficients[0].estimated);  // CL0
  EXPECT_TRUE(o.offsets.coefficients[1].estimated);  // CD0
  EXPECT_EQ(o.offsets.state_integration, OffsetOptions::StateIntegration::kTaylor);
  EXPECT_EQ(o.offsets.max_prediction_step_s, 0.005);
  const auto euler = ParseEstimatorOptions(ConfigNode::LoadString(
      "offsets: {state_integration: euler, max_prediction_step_s: 0.001}\n", "test.yaml"));
  EXPECT_EQ(euler.offsets.state_integration, OffsetOptions::StateIntegration::kEuler);
  EXPECT_EQ(euler.offsets.max_prediction_step_s, 0.001);
  EXPECT_STREQ(StateIntegrationName(euler.offsets.state_integration), "euler");
  EXPECT_STREQ(StateIntegrationName(o.offsets.state_integration), "taylor");
  EXPECT_EQ(OffsetCoefficientName(0), "CL0");
  EXPECT_EQ(OffsetCoefficientName(4), "CYbeta");
}

TEST(EstimatorOptions, OffsetCoefficientsReplaceTheDefaultSetInCanonicalOrder) {
  const auto o = ParseEstimatorOptions(
      ConfigNode::LoadString("offsets:\n"
                             "  coefficients:\n"
                             "    CYbeta: {process_noise_per_sqrt_s: 0.0, initial_sigma: 0.05}\n"
                             "    Cm0: {process_noise_per_sqrt_s: 1.0e-5, initial_sigma: 0.01}\n",
                             "test.yaml"));
  EXPECT_TRUE(o.offsets.enabled);
  EXPECT_EQ(o.offsets.Count(), 2);
  EXPECT_FALSE(o.offsets.coefficients[0].estimated);  // CL0 is no longer estimated
  EXPECT_TRUE(o.offsets.coefficients[3].estimated);   // Cm0
  EXPECT_DOUBLE_EQ(o.offsets.coefficients[3].process_noise_per_sqrt_s, 1.0e-5);
  EXPECT_DOUBLE_EQ(o.offsets.coefficients[4].initial_sigma, 0.05);
  EXPECT_NO_THROW(ValidateEstimatorOptions(o, "offsets"));
  const auto off =
      ParseEstimatorOptions(ConfigNode::LoadString("offsets: {enabled: false}\n", "t"));
  EXPECT_EQ(off.offsets.Count(), 0);
}

TEST(EstimatorOptions, BuiltInAircraftIsTheStudyFlyingWing) {
  const Aircraft a = DefaultEstimatorAircraft();
  const Aircraft b = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  EXPECT_EQ(a.name, b.name);
  for (int i = 0; i < kNumParams; ++i)
    EXPECT_EQ(a.params[i], b.params[i]) << kParamNames[static_cast<std::size_t>(i)];
  EXPECT_EQ(a.mass_kg, b.mass_kg);
}

TEST(EstimatorOptions, ReadsEveryEntryInItsUnit) {
  const auto o = ParseEstimatorOptions(ConfigNode::LoadString(
      "ekf:\n"
      "  measurement_noise: {theta_deg: 2.0, r_deg_s: 0.25, ay_m_s2: 0.3}\n"
      "  process_noise: {wind_d_m_s2: 0.7, q_rad_s2: 0.05, wind_couples_air_velocity: false}\n"
      "  initial_sigma: {phi_deg: 4.0}\n"
      "amae: {long_window_s: 20, short_window_s: 3, weight_long: 0.5, weight_short: 0.3, "
      "weight_raw: 0.2}\n"
      "direct: {gnss_alignment: hold}\n",
      "test.yaml"));
  EXPECT_DOUBLE_EQ(o.ekf.sigma_attitude_rad(1), 2.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(o.ekf.sigma_attitude_rad(0), 1.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(o.ekf.sigma_rate_rad_s(2), 0.25 * kDegToRad);
  EXPECT_DOUBLE_EQ(o.ekf.sigma_accel_m_s2(1), 0.3);
  EXPECT_DOUBLE_EQ(o.ekf.q_wind_m_s2(2), 0.7);
  EXPECT_DOUBLE_EQ(o.ekf.q_rate_rad_s2(1), 0.05);
  EXPECT_FALSE(o.ekf.wind_couples_air_velocity);
  EXPECT_DOUBLE_EQ(o.ekf.p0_attitude_rad(2), 4.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(o.amae.long_window_s, 20.0);
  EXPECT_EQ(o.direct.gnss_alignment, GnssAlignment::kHold);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseEstimatorOptions(ConfigNode::LoadString(yaml, "est.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EstimatorOptions, BadInputNamesFileLineAndKey) {
  const std::string unknown = ErrorOf("ekf:\n  process_noise:\n    wind_x_m_s2: 0.1\n");
  EXPECT_NE(unknown.find("est.yaml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("wind_x_m_s2"), std::string::npos) << unknown;
  const std::string negative = ErrorOf("ekf:\n  measurement_noise:\n    airspeed_m_s: -1\n");
  EXPECT_NE(negative.find("airspeed_m_s"), std::string::npos) << negative;
  const std::string wrong_type = ErrorOf("amae:\n  long_window_s: long\n");
  EXPECT_NE(wrong_type.find("long_window_s"), std::string::npos) << wrong_type;
  const std::string weights =
      ErrorOf("amae: {weight_long: 0.5, weight_short: 0.5, weight_raw: 0.2}\n");
  EXPECT_NE(weights.find("sum"), std::string::npos) << weights;
  const std::string windows = ErrorOf("amae: {long_window_s: 1, short_window_s: 2}\n");
  EXPECT_NE(windows.find("greater"), std::string::npos) << windows;
  const std::string choice = ErrorOf("direct: {gnss_alignment: nearest}\n");
  EXPECT_NE(choice.find("interpolate"), std::string::npos) << choice;
  const std::string version = ErrorOf("format_version: 2\n");
  EXPECT_NE(version.find("format_version"), std::string::npos) << version;
}

TEST(EstimatorOptions, BadOffsetsNameFileLineAndKey) {
  const std::string unsupported = ErrorOf(
      "offsets:\n  coefficients:\n    CL0: {process_noise_per_sqrt_s: 1e-4, initial_sigma: 0.1}\n"
      "    CLq: {process_noise_per_sqrt_s: 1e-4, initial_sigma: 0.1}\n");
  EXPECT_NE(unsupported.find("est.yaml:4"), std::string::npos) << unsupported;
  EXPECT_NE(unsupported.find("offsets.coefficients.CLq"), std::string::npos) << unsupported;
  EXPECT_NE(unsupported.find("CL0, CD0, CLalpha, Cm0, CYbeta"), std::string::npos) << unsupported;
  const std::string negative_sigma = ErrorOf(
      "offsets:\n  coefficients:\n    CD0:\n      process_noise_per_sqrt_s: 2e-5\n"
      "      initial_sigma: -0.01\n");
  EXPECT_NE(negative_sigma.find("est.yaml:5"), std::string::npos) << negative_sigma;
  EXPECT_NE(negative_sigma.find("offsets.coefficients.CD0.initial_sigma"), std::string::npos)
      << negative_sigma;
  const std::string negative_noise = ErrorOf(
      "offsets:\n  coefficients:\n    CD0:\n      process_noise_per_sqrt_s: -2e-5\n"
      "      initial_sigma: 0.01\n");
  EXPECT_NE(negative_noise.find("est.yaml:4"), std::string::npos) << negative_noise;
  EXPECT_NE(negative_noise.find("offsets.coefficients.CD0.process_noise_per_sqrt_s"),
            std::string::npos)
      << negative_noise;
  EXPECT_NE(negative_noise.find(">= 0"), std::string::npos) << negative_noise;
  const std::string wrong_type = ErrorOf(
      "offsets:\n  coefficients:\n    CL0: {process_noise_per_sqrt_s: small, "
      "initial_sigma: 0.1}\n");
  EXPECT_NE(wrong_type.find("est.yaml:3"), std::string::npos) << wrong_type;
  EXPECT_NE(wrong_type.find("process_noise_per_sqrt_s"), std::string::npos) << wrong_type;
  const std::string missing = ErrorOf("offsets:\n  coefficients:\n    CL0: {initial_sigma: 0.1}\n");
  EXPECT_NE(missing.find("process_noise_per_sqrt_s"), std::string::npos) << missing;
  const std::string unknown = ErrorOf(
      "offsets:\n  coefficients:\n    CL0: {process_noise_per_sqrt_s: 1e-4, initial_sigma: 0.1, "
      "bias: 1}\n");
  EXPECT_NE(unknown.find("bias"), std::string::npos) << unknown;
  const std::string unknown_top = ErrorOf("offsets:\n  enabled: true\n  noise: 1\n");
  EXPECT_NE(unknown_top.find("est.yaml:3"), std::string::npos) << unknown_top;
  EXPECT_NE(unknown_top.find("offsets.noise"), std::string::npos) << unknown_top;
  const std::string not_bool = ErrorOf("offsets:\n  enabled: maybe\n");
  EXPECT_NE(not_bool.find("offsets.enabled"), std::string::npos) << not_bool;
  const std::string none = ErrorOf("offsets:\n  enabled: true\n  coefficients: {}\n");
  EXPECT_NE(none.find("no coefficient"), std::string::npos) << none;
  const std::string not_map = ErrorOf("offsets:\n  coefficients:\n    CL0: 0.1\n");
  EXPECT_NE(not_map.find("offsets.coefficients.CL0"), std::string::npos) << not_map;
  const std::string integration = ErrorOf("offsets:\n  enabled: true\n  state_integration: rk4\n");
  EXPECT_NE(integration.find("est.yaml:3"), std::string::npos) << integration;
  EXPECT_NE(integration.find("offsets.state_integration"), std::string::npos) << integration;
  EXPECT_NE(integration.find("taylor"), std::string::npos) << integration;
}

// One validator owns the ranges: the parser reports its problem at the key's line, and options
// built in code get the same key from ValidateEstimatorOptions.
TEST(EstimatorOptions, OneValidatorForFileAndCode) {
  const std::string altitude = ErrorOf("ekf:\n  altitude_m: 20000\n");
  EXPECT_NE(altitude.find("est.yaml:2"), std::string::npos) << altitude;
  EXPECT_NE(altitude.find("key 'ekf.altitude_m'"), std::string::npos) << altitude;
  EXPECT_NE(altitude.find("[-500, 10000]"), std::string::npos) << altitude;
  const std::string axis = ErrorOf("ekf:\n  measurement_noise:\n    q_deg_s: 0\n");
  EXPECT_NE(axis.find("est.yaml:3"), std::string::npos) << axis;
  EXPECT_NE(axis.find("key 'ekf.measurement_noise.q_deg_s'"), std::string::npos) << axis;
  const std::string weight = ErrorOf("amae:\n  weight_short: -0.1\n");
  EXPECT_NE(weight.find("est.yaml:2"), std::string::npos) << weight;
  EXPECT_NE(weight.find("amae.weight_short"), std::string::npos) << weight;

  EstimatorOptions o;
  o.ekf.altitude_m = 20000.0;
  try {
    ValidateEstimatorOptions(o, "in code");
    ADD_FAILURE() << "altitude 20000 m accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in code: ekf.altitude_m: must be in [-500, 10000] m");
  }
  o = EstimatorOptions{};
  o.ekf.sigma_rate_rad_s(1) = 0.0;
  try {
    ValidateEstimatorOptions(o, "in code");
    ADD_FAILURE() << "a zero rate noise accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in code: ekf.measurement_noise.q_deg_s: must be > 0");
  }
}

TEST(EstimatorOptions, ValidatorChecksOffsetsBuiltInCode) {
  // The InputError message of the validator, "" when it accepts the options.
  const auto problem = [](const EstimatorOptions& o) {
    try {
      ValidateEstimatorOptions(o, "in code");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EstimatorOptions o;
  EXPECT_EQ(problem(o), "");
  o.offsets.coefficients[1].initial_sigma = 0.0;
  EXPECT_EQ(problem(o).rfind("in code: offsets.coefficients.CD0.initial_sigma", 0), 0u)
      << problem(o);
  o = EstimatorOptions{};
  o.offsets.coefficients[0].process_noise_per_sqrt_s = -1.0;
  EXPECT_NE(problem(o).find("offsets.coefficients.CL0.process_noise"), std::string::npos);
  o = EstimatorOptions{};
  for (auto& c : o.offsets.coefficients) c.estimated = false;
  EXPECT_NE(problem(o).find("offsets.enabled"), std::string::npos);
  o.offsets.enabled = false;
  EXPECT_EQ(problem(o), "");
  o.ekf.sigma_airspeed_m_s = 0.0;
  EXPECT_EQ(problem(o), "in code: ekf.measurement_noise.airspeed_m_s: must be > 0");
}

}  // namespace
}  // namespace aerosens
