// The convention of every options struct (Ceres-style): one validator owns all of the struct's
// ranges and returns the first problem as an OptionProblem; the config parser only converts, then
// reports that problem at its key's line (ConfigNode::FailAtPath), and a program that builds the
// options in code gets the same key and text from the struct's Validate function.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace aerosens {

// An option outside its range: its config key path ("validation.fraction",
// "ekf.measurement_noise.p_deg_s") and what is wrong with it ("must be in [0, 0.9]").
struct OptionProblem {
  std::string key;
  std::string what;

  // "key: what", the text a validator's InputError gives after its context.
  std::string Describe() const { return key + ": " + what; }
};

// The checks every validator makes, with one wording: "value V must be > 0" (positive and finite)
// and "value V must be >= 0" (non-negative and finite) at `key`; nothing when the value is fine, and
// then nothing is allocated (validators run once per simulation or estimator run).
std::optional<OptionProblem> PositiveProblem(std::string_view key, double v);
std::optional<OptionProblem> NonNegativeProblem(std::string_view key, double v);
// "value V", V written as the config would write it (FormatDouble), for other range messages.
std::string ValueText(double v);

}  // namespace aerosens
