// A large study: configs/sweeps/sobol_all_coefficients.yaml (Sobol indices of all 27 aerodynamic
// coefficients of the study aircraft, Saltelli scheme, N (d + 2) = 29 N runs) run by the aerosens
// program itself (`aerosens sweep STUDY -o DIR --threads 2`) as a child process, at N = 35 (1,015
// runs) and N = 345 (the shipped 10,005 runs). One iteration each, one repetition (the large one
// takes minutes): the time is the child's wall-clock time, items are runs, so items_per_second is
// runs per second; the counters give the child's peak resident memory (wait4's ru_maxrss, which
// belongs to the child alone, unlike the benchmark process's own), its CPU time, and the size of
// the results.csv it wrote, so that the memory can be compared with the results themselves: the
// peak must not grow with the number of runs beyond them.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "core/common/error.h"

extern char** environ;

namespace aerosens::bench {
namespace {

namespace fs = std::filesystem;

// The shipped study with its base sample count replaced and its scenario path made absolute, so
// that the copy can live in a scratch directory.
std::string StudyWithBaseSamples(int base_samples) {
  const fs::path sweeps = fs::path(AEROSENS_SOURCE_DIR) / "configs" / "sweeps";
  const fs::path file = sweeps / "sobol_all_coefficients.yaml";
  std::ifstream in(file);
  if (!in) throw JobError("bench: cannot read " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = yaml.find(from);
    if (at == std::string::npos)
      throw JobError("bench: " + file.string() + " has no '" + from + "'");
    yaml.replace(at, from.size(), to);
  };
  replace("base_samples: 345", "base_samples: " + std::to_string(base_samples));
  replace("scenario: ../scenarios/steady.yaml",
          "scenario: " + (sweeps.parent_path() / "scenarios" / "steady.yaml").string());
  return yaml;
}

struct ChildResult {
  int exit_code = -1;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double max_rss_mb = 0.0;
};

// Runs `argv` with its standard output and error sent to `log_path`, and waits for it.
ChildResult RunChild(const std::vector<std::string>& argv, const fs::path& log_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw JobError("bench: cannot start " + argv[0]);
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) throw JobError("bench: wait4 failed");
  ChildResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  r.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
  return r;
}

void BM_SobolStudy(benchmark::State& state) {
  const int base_samples = static_cast<int>(state.range(0));
  const std::int64_t runs = 29 * static_cast<std::int64_t>(base_samples);
  std::string tmpl = (fs::temp_directory_path() / "aerosens_bench_sobol_XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw JobError("bench: cannot create " + tmpl);
  const fs::path scratch = tmpl;
  const fs::path study = scratch / "sobol_all_coefficients.yaml";
  std::ofstream(study) << StudyWithBaseSamples(base_samples);
  ChildResult last;
  std::uintmax_t results_bytes = 0;
  for (auto _ : state) {
    const fs::path out = scratch / "out";
    last =
        RunChild({AEROSENS_PROGRAM, "sweep", study.string(), "-o", out.string(), "--threads", "2"},
                 scratch / "sweep.log");
    state.SetIterationTime(last.wall_s);
    if (last.exit_code != 0) {
      state.SkipWithError(("aerosens sweep exited with " + std::to_string(last.exit_code) +
                           "; see " + (scratch / "sweep.log").string())
                              .c_str());
      return;  // the scratch directory is kept for the log
    }
    std::error_code ec;
    results_bytes = fs::file_size(out / "results.csv", ec);
  }
  state.SetItemsProcessed(runs * static_cast<std::int64_t>(state.iterations()));
  state.counters["runs"] = static_cast<double>(runs);
  state.counters["peak_rss_MB"] = last.max_rss_mb;
  state.counters["cpu_s"] = last.cpu_s;
  state.counters["results_csv_MB"] = static_cast<double>(results_bytes) / (1024.0 * 1024.0);
  std::error_code ec;
  fs::remove_all(scratch, ec);
}
BENCHMARK(BM_SobolStudy)
    ->ArgName("base_samples")
    ->Arg(35)
    ->Arg(345)
    ->Unit(benchmark::kSecond)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(1);

}  // namespace
}  // namespace aerosens::bench
