// `aerosens sweep STUDY.yaml -o DIR [--threads N] [--resume] [--no-crn]`: runs a study's
// model-error sweep in parallel (sweeps/engine.h), writes DIR/results.csv, study.json and
// design.csv, then the analysis files (sweeps/analysis.h). Progress goes to stderr: a bar on a
// terminal, plain lines otherwise.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.h"
#include "core/common/error.h"
#include "sweeps/analysis.h"
#include "sweeps/engine.h"
#include "sweeps/study_model.h"

namespace aerosens::cli {
namespace {

struct SweepArgs {
  std::string study;
  std::string output;
  int threads = 0;
  bool resume = false;
  bool no_crn = false;
  double progress_interval_s = 5.0;
};

int RunSweepCommand(const SweepArgs& args) {
  sweeps::StudyModel model(sweeps::LoadStudySpec(args.study));
  const sweeps::StudyPlan plan = model.BuildPlan();
  sweeps::EngineOptions options;
  options.threads = args.threads;
  options.resume = args.resume;
  options.common_random_numbers = !args.no_crn;
  options.progress = &std::cerr;
  options.progress_terminal = ::isatty(STDERR_FILENO) != 0;
  options.progress_interval_s = args.progress_interval_s;
  const std::filesystem::path dir(args.output);
  const std::string threads =
      args.threads > 0 ? std::to_string(args.threads) + " threads" : "all cores";
  std::fprintf(stderr, "sweep: study '%s': %zu design points x %zu seeds = %llu runs on %s%s\n",
               plan.study_name.c_str(), plan.num_points(), plan.replications(),
               static_cast<unsigned long long>(plan.num_runs()), threads.c_str(),
               args.no_crn ? ", common random numbers off" : "");
  const sweeps::SweepSummary s =
      sweeps::RunSweep(plan, model.Functions(), model.Provenance(), options, dir);
  const sweeps::AnalysisSummary a = sweeps::AnalyzeStudy(dir);
  std::printf("study         %s\n", plan.study_name.c_str());
  std::printf(
      "runs          %llu total: %llu run now, %llu kept from before; %llu failed (%llu rows)\n",
      static_cast<unsigned long long>(s.runs_total),
      static_cast<unsigned long long>(s.runs_executed),
      static_cast<unsigned long long>(s.runs_resumed),
      static_cast<unsigned long long>(s.runs_failed),
      static_cast<unsigned long long>(s.rows_failed));
  std::printf(
      "time          %.2f s wall on %d thread(s) (%llu truth flights simulated, %.2f s; estimators "
      "%.2f s, "
      "thread-seconds)\n",
      s.wall_s, s.threads, static_cast<unsigned long long>(s.simulations), s.simulate_thread_s,
      s.evaluate_thread_s);
  std::printf("results       %s\n", (dir / "results.csv").string().c_str());
  std::printf("analysis      ");
  for (std::size_t i = 0; i < a.files.size(); ++i)
    std::printf("%s%s", i ? ", " : "", a.files[i].c_str());
  std::printf(" (%zu of %zu design points with failed runs)\n", a.points_with_failures, a.points);
  return kExitOk;
}

}  // namespace

void AddSweepCommand(CLI::App& root, Commands& commands) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* app = root.add_subcommand(
      "sweep",
      "Run a study (configs/sweeps/*.yaml): every design point x seed through the simulator and "
      "the\n"
      "estimators in parallel; write DIR/results.csv, study.json, design.csv and the analysis\n"
      "(summary.csv and oat/tornado, grid, morris or sobol tables). Resumable after an "
      "interruption.");
  app->add_option("study", args->study, "Study YAML file")->required()->check(CLI::ExistingFile);
  app->add_option("-o,--output", args->output, "Results directory")->required();
  app->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  app->add_flag("--resume", args->resume,
                "Continue an interrupted sweep in DIR: keep its completed runs, redo the rest");
  app->add_flag("--no-crn", args->no_crn,
                "Simulate the truth flight for every run instead of once per (scenario, seed)");
  app->add_option("--progress-interval", args->progress_interval_s,
                  "Seconds between progress lines when stderr is not a terminal")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  commands.push_back({app, [args] { return RunSweepCommand(*args); }});
}

}  // namespace aerosens::cli
