#include "core/estimation/default_configs.h"

#include <string>

#include "core/config/config_node.h"

namespace aerosens {

EstimatorOptions DefaultEstimatorOptions() {
  return ParseEstimatorOptions(ConfigNode::LoadString(
      std::string(DefaultEstimatorYaml()), "<built-in configs/estimators/default.yaml>"));
}

Aircraft DefaultEstimatorAircraft() {
  return ParseAircraft(ConfigNode::LoadString(
      std::string(DefaultAircraftYaml()), "<built-in configs/aircraft/study_flying_wing.yaml>"));
}

}  // namespace aerosens
