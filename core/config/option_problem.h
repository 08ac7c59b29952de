// The convention of every options struct (Ceres-style): one validator owns all of the struct's
// ranges and returns the first problem as an OptionProblem; the config parser only converts, then
// reports that problem at its key's line (ConfigNode::FailAtPath), and a program that builds the
// options in code gets the same key and text from the struct's Validate function.
#pragma once

#include <string>

namespace aerosens {

// An option outside its range: its config key path ("validation.fraction",
// "ekf.measurement_noise.p_deg_s") and what is wrong with it ("must be in [0, 0.9]").
struct OptionProblem {
  std::string key;
  std::string what;

  // "key: what", the text a validator's InputError gives after its context.
  std::string Describe() const { return key + ": " + what; }
};

}  // namespace aerosens
