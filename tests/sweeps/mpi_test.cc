// The MPI backend under mpirun (helper program sweeps_mpi_child, the fake study): the results of
// 2 and 3 ranks equal a single-process run, study.json records what each rank produced, and a
// rank that dies either has its runs taken over by the others (mpirun --enable-recovery) or
// leaves a study that says which runs are missing and that --resume completes.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sweeps/result_store.h"
#include "tests/sweeps/fake_study.h"
#include "tests/sweeps/run_command.h"
#include "tests/sweeps/test_files.h"

namespace aerosens::sweeps {
namespace {

namespace fs = std::filesystem;
using ::aerosens::sweeps::testing::WithoutWallMs;
using aerosens::testing::MpirunPrefix;
using aerosens::testing::RunCommand;

fs::path TempDir(const std::string& name) {
  return ::aerosens::sweeps::testing::ScratchPath("aerosens_mpi_test_", name);
}

const StudyPlan& Plan() {
  static const StudyPlan plan = fake::FakePlan(8);
  return plan;
}

// The single-process reference.
const fs::path& Reference() {
  static const fs::path dir = [] {
    const fs::path d = TempDir("reference");
    fake::FakeCounters counters;
    EngineOptions options;
    options.threads = 2;
    RunSweep(Plan(), fake::FakeFunctions(Plan(), &counters), fake::FakeProvenance(), options, d);
    return d;
  }();
  return dir;
}

aerosens::testing::CommandResult RunMpi(int ranks, const fs::path& dir, int kill_rank,
                                        int kill_after, bool recovery, double timeout_s = 30) {
  std::vector<std::string> argv = MpirunPrefix(AEROSENS_MPIEXEC, ranks);
  if (recovery) argv.insert(argv.begin() + 1, "--enable-recovery");
  for (const std::string& a :
       {std::string(AEROSENS_MPI_CHILD), dir.string(), std::string("1"), std::to_string(kill_rank),
        std::to_string(kill_after), std::to_string(timeout_s)})
    argv.push_back(a);
  return RunCommand(argv, dir.string() + ".log");
}

YAML::Node StudyJson(const fs::path& dir) { return YAML::LoadFile((dir / "study.json").string()); }

TEST(Mpi, TwoAndThreeRanksEqualOneProcess) {
  for (int ranks : {2, 3}) {
    const fs::path dir = TempDir("ranks" + std::to_string(ranks));
    const auto r = RunMpi(ranks, dir, -1, 0, false);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(WithoutWallMs(dir / "results.csv"), WithoutWallMs(Reference() / "results.csv"));
    const YAML::Node s = StudyJson(dir);
    EXPECT_EQ(s["status"].as<std::string>(), "complete");
    EXPECT_EQ(s["counts"]["runs_done"].as<std::uint64_t>(), Plan().num_runs());
    ASSERT_EQ(s["mpi"]["ranks"].as<int>(), ranks);
    std::uint64_t runs = 0, groups = 0;
    for (const auto& rank : s["mpi"]["per_rank"]) {
      runs += rank["runs"].as<std::uint64_t>();
      groups += rank["groups"].as<std::uint64_t>();
      EXPECT_FALSE(rank["lost"].as<bool>());
      EXPECT_GT(rank["runs"].as<std::uint64_t>(), 0u) << "rank " << rank["rank"].as<int>();
    }
    EXPECT_EQ(runs, Plan().num_runs());
    // 5 truth variants x 8 seeds: each group evaluated once.
    EXPECT_EQ(groups, 40u);
    EXPECT_EQ(s["timing"]["simulations"].as<std::uint64_t>(), 40u);
  }
}

// mpirun --enable-recovery keeps the job alive when rank 1 dies: rank 0 notices the silence and
// gives its unfinished groups to the others; the study completes.
TEST(Mpi, LostRankRunsGoToTheOthersUnderEnableRecovery) {
  const fs::path dir = TempDir("recovery");
  const auto r = RunMpi(3, dir, 1, 5, true, 3.0);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("treated as lost"), std::string::npos) << r.output;
  EXPECT_EQ(WithoutWallMs(dir / "results.csv"), WithoutWallMs(Reference() / "results.csv"));
  const YAML::Node s = StudyJson(dir);
  EXPECT_EQ(s["status"].as<std::string>(), "complete");
  EXPECT_TRUE(s["mpi"]["per_rank"][1]["lost"].as<bool>());
  EXPECT_FALSE(s["mpi"]["per_rank"][2]["lost"].as<bool>());
}

// Without --enable-recovery Open MPI aborts the job when a rank dies (SIGTERM to the others):
// rank 0 records which runs are missing, and --resume in one process completes the study.
TEST(Mpi, AbortedJobSaysWhatIsMissingAndResumeCompletesIt) {
  const fs::path dir = TempDir("aborted");
  const auto r = RunMpi(2, dir, 1, 5, false);
  ASSERT_NE(r.exit_code, 0) << r.output;
  const YAML::Node s = StudyJson(dir);
  EXPECT_EQ(s["status"].as<std::string>(), "interrupted") << r.output;
  const auto missing = s["counts"]["runs_missing"].as<std::uint64_t>();
  EXPECT_GT(missing, 0u);
  EXPECT_EQ(s["counts"]["runs_done"].as<std::uint64_t>() + missing, Plan().num_runs());
  EXPECT_FALSE(s["missing_runs"].as<std::string>().empty());
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;
  fake::FakeCounters counters;
  EngineOptions options;
  options.threads = 2;
  options.resume = true;
  const SweepSummary sum = RunSweep(Plan(), fake::FakeFunctions(Plan(), &counters),
                                    fake::FakeProvenance(), options, dir);
  EXPECT_EQ(sum.runs_executed, missing);
  EXPECT_EQ(WithoutWallMs(dir / "results.csv"), WithoutWallMs(Reference() / "results.csv"));
}

}  // namespace
}  // namespace aerosens::sweeps
