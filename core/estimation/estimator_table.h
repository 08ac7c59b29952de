// The estimator table: the one list of the wind estimators whose metrics aerosens reports, in
// reporting order. The run JSON, `aerosens run`'s table, the sweep's estimator set and the reports
// read it.
#pragma once

#include <array>
#include <string_view>

namespace aerosens {

struct EstimatorInfo {
  std::string_view name;   // key in the run JSON, value of results.csv's estimator column
  std::string_view label;  // for tables and figures
  // False for an estimator whose output does not depend on the aerodynamic model (the direct
  // calculation with vanes): a model-error factor cannot reach it.
  bool uses_model;
};

inline constexpr std::array<EstimatorInfo, 5> kEstimators = {{
    {"direct", "direct", false},
    {"ekf", "EKF", true},
    {"ekf_amae", "EKF+AMAE", true},
    {"ekf_offsets", "EKF+offsets", true},
    {"ekf_offsets_amae", "EKF+offsets+AMAE", true},
}};

// The row of an estimator; nullptr for a name that is not one.
constexpr const EstimatorInfo* FindEstimator(std::string_view name) {
  for (const EstimatorInfo& e : kEstimators) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace aerosens
