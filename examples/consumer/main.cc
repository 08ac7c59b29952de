// aerosens_consumer SCENARIO.yaml [--duration S] [--seed N] [--json]: simulates the scenario with
// the installed aerosens library, runs the wind estimators on the flight log and prints their
// metrics, one line per estimator (or, with --json, the run JSON of `aerosens run --json`).
// --duration shortens (or lengthens) the simulated flight. Exit 0 on success, 1 when the EKF
// diverged or the job failed, 2 on bad input (the message names the file, line or key).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/common/version.h"
#include "core/estimation/default_configs.h"
#include "core/estimation/estimator_options.h"
#include "core/estimation/estimator_table.h"
#include "core/evaluation/evaluate.h"
#include "core/metrics/metric_table.h"
#include "core/sim/scenario.h"

namespace {

struct Args {
  std::string scenario;
  double duration_s = 0.0;  // 0: the scenario's own
  std::uint64_t seed = 1;
  bool json = false;
};

int Usage() {
  std::fprintf(stderr,
               "usage: aerosens_consumer SCENARIO.yaml [--duration S] [--seed N] [--json]\n");
  return aerosens::kExitBadInput;
}

// Parses a number that must use the whole argument.
bool ParseNumber(const char* text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*value);
}

// Parses a non-negative decimal integer that must use the whole argument.
bool ParseSeed(std::string_view text, std::uint64_t* seed) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *seed);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

// The run's metrics as `aerosens run` computes them (core/evaluation/evaluate.h): the scenario's
// estimator config if it names one, else the built-in default; the truth model as estimator model.
aerosens::RunResult Run(const Args& args) {
  aerosens::Scenario scenario = aerosens::LoadScenario(args.scenario);
  if (args.duration_s > 0.0) {
    scenario.sim.duration_s = args.duration_s;
    aerosens::ValidateSimOptions(scenario.sim, "--duration");
  }
  const aerosens::EstimatorOptions options =
      scenario.estimator_config.empty() ? aerosens::DefaultEstimatorOptions()
                                        : aerosens::LoadEstimatorOptions(scenario.estimator_config);
  return aerosens::RunScenario(scenario, scenario.truth_aircraft, options, args.seed);
}

void PrintMetrics(const aerosens::RunResult& result) {
  std::printf("aerosens %s: scenario %s, seed %llu\n", aerosens::Version(), result.scenario.c_str(),
              static_cast<unsigned long long>(result.seed));
  for (const aerosens::EstimatorInfo& estimator : aerosens::kEstimators) {
    const auto it = result.estimators.find(std::string(estimator.name));
    if (it == result.estimators.end()) continue;
    std::printf("%s: status %s", it->first.c_str(), it->second.status.c_str());
    for (const std::string_view name :
         {"rmse_hspeed", "rmse_hdir_deg", "rmse_vertical", "rmse_wind_vector"}) {
      const aerosens::MetricInfo& info = *aerosens::FindMetric(name);
      std::printf(" %s=%.*f", std::string(name).c_str(), info.digits, it->second.*info.field);
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    double value = 0.0;
    if (arg == "--json") {
      args.json = true;
    } else if (arg == "--duration" && i + 1 < argc && ParseNumber(argv[i + 1], &value) &&
               value > 0.0) {
      args.duration_s = value;
      ++i;
    } else if (arg == "--seed" && i + 1 < argc && ParseSeed(argv[i + 1], &args.seed)) {
      ++i;
    } else if (args.scenario.empty() && !arg.starts_with("-")) {
      args.scenario = arg;
    } else {
      return Usage();
    }
  }
  if (args.scenario.empty()) return Usage();
  try {
    const aerosens::RunResult result = Run(args);
    if (args.json) {
      std::fputs(aerosens::RunResultToJson(result).c_str(), stdout);
    } else {
      PrintMetrics(result);
    }
    return result.estimators.at("ekf").status == "diverged" ? aerosens::kExitJobFailed
                                                            : aerosens::kExitOk;
  } catch (const aerosens::InputError& e) {
    std::fprintf(stderr, "aerosens_consumer: %s\n", e.what());
    return aerosens::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerosens_consumer: %s\n", e.what());
    return aerosens::kExitJobFailed;
  }
}
