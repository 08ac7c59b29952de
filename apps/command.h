// The subcommand interface of the `aerosens` program. Each subcommand lives in its own file
// (apps/cmd_<name>.cc) and registers itself with one Add<Name>Command function declared here; main.cc
// calls them all. A command's run function returns an exit code; it may throw InputError (exit 2) or
// JobError (exit 1), which main.cc reports.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace aerosens::cli {

struct Command {
  CLI::App* app = nullptr;   // the subcommand, owned by the root app
  std::function<int()> run;  // called when this subcommand was given
};

using Commands = std::vector<Command>;

// The check of every --seed option: a non-negative integer written in decimal digits. CLI11 would
// otherwise read -1 into an unsigned seed as 2^64-1, and `fit` took a negative seed for "not given".
inline CLI::Validator NonNegativeSeed() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "expected a non-negative integer seed, got '" + text + "'";
        }
        return "";
      },
      "SEED>=0", "NonNegativeSeed");
}

// One per subcommand file (apps/cmd_*.cc), called in this order by main.cc.
void AddSimulateCommand(CLI::App& root, Commands& commands);
void AddEstimateCommand(CLI::App& root, Commands& commands);
void AddRunCommand(CLI::App& root, Commands& commands);
void AddSweepCommand(CLI::App& root, Commands& commands);
void AddLogCommand(CLI::App& root, Commands& commands);
void AddFitCommand(CLI::App& root, Commands& commands);
void AddReportCommand(CLI::App& root, Commands& commands);
void AddMergeCommand(CLI::App& root, Commands& commands);
void AddPlotCommand(CLI::App& root, Commands& commands);

}  // namespace aerosens::cli
