#include "core/evaluation/evaluate.h"
#include "core/sim/simulator.h"

namespace aerosens {

RunResult RunScenario(const Scenario& scenario, const Aircraft& estimator_aircraft,
                      const EstimatorOptions& estimator_options, std::uint64_t seed,
                      const MetricsOptions& metrics_options, FlightLog* log_out,
                      Estimates* estimates) {
  FlightLog local;
  FlightLog& log = log_out ? *log_out : local;
  log = Simulate(scenario, seed);
  RunResult result =
      EvaluateLog(log, estimator_aircraft, estimator_options, metrics_options, estimates);
  if (result.scenario.empty()) result.scenario = scenario.name;
  result.seed = seed;
  return result;
}

}  // namespace aerosens
