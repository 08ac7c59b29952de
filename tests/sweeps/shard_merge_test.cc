// Shards and merge with the fake study: --shard K/N parsing, the round-robin assignment over
// truth-flight groups (checked against a direct enumeration), three shards merged equal a
// single-process run, and every refusal of the merge (missing, incomplete, duplicate or foreign
// shards, other builds), each naming the directory and the field.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/common/directory_lock.h"
#include "core/common/error.h"
#include "sweeps/analysis.h"
#include "sweeps/merge.h"
#include "sweeps/result_store.h"
#include "sweeps/shard.h"
#include "tests/sweeps/fake_study.h"
#include "tests/sweeps/test_files.h"

namespace aerosens::sweeps {
namespace {

namespace fs = std::filesystem;
using ::aerosens::sweeps::testing::ReadFile;
using ::aerosens::sweeps::testing::WithoutWallMs;

fs::path TempDir(const std::string& name) {
  return ::aerosens::sweeps::testing::ScratchPath("aerosens_shard_test_", name);
}

void RunFakeSweep(const StudyPlan& plan, const fs::path& dir, ShardSpec shard = {},
                  bool resume = false) {
  fake::FakeCounters counters;
  EngineOptions options;
  options.threads = 2;
  options.shard = shard;
  options.resume = resume;
  RunSweep(plan, fake::FakeFunctions(plan, &counters), fake::FakeProvenance(), options, dir);
}

ShardSpec Shard(int k, int n) { return ParseShard(std::to_string(k) + "/" + std::to_string(n)); }

std::string MergeError(const std::vector<fs::path>& dirs, const fs::path& out) {
  try {
    MergeShards(dirs, out);
  } catch (const InputError& e) {
    EXPECT_FALSE(fs::exists(out)) << "a refused merge must not leave " << out;
    return e.what();
  }
  ADD_FAILURE() << "the merge was expected to fail";
  return "";
}

TEST(Shard, ParsesKOverNAndRejectsTheRest) {
  const ShardSpec s = ParseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(ParseShard("1/1").count, 1);
  for (const char* bad : {"4/3", "0/3", "1/0", "-1/3", "a/b", "3", "1/2/3", "", "/3", "2/"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    }
  }
  try {
    ParseShard("4/3");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("K must not exceed N"), std::string::npos) << e.what();
  }
}

// Independent enumeration: group g = the g-th distinct (truth variant, replication) in run order;
// shard of a run = g mod N + 1.
TEST(Shard, RoundRobinOverTruthFlightGroups) {
  const StudyPlan plan = fake::FakePlan();
  std::map<std::pair<std::size_t, int>, int> group_of;
  std::vector<int> expected;
  for (std::uint64_t id = 0; id < plan.num_runs(); ++id) {
    const std::size_t p = id / plan.replications();
    const int r = static_cast<int>(id % plan.replications());
    const auto key = std::make_pair(plan.point_truth[p], r);
    if (!group_of.count(key)) group_of[key] = static_cast<int>(group_of.size());
    expected.push_back(group_of[key] % 3 + 1);
  }
  const std::vector<int> got = ShardOfRuns(TruthFlightGroups(plan), plan.num_runs(), 3);
  EXPECT_EQ(got, expected);
  // 5 x-levels x 4 seeds = 20 groups: 7, 7, 6 per shard.
  EXPECT_EQ(group_of.size(), 20u);
  EXPECT_EQ(FormatRunRanges({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
}

TEST(Merge, ThreeShardsEqualOneProcess) {
  const StudyPlan plan = fake::FakePlan();
  const fs::path single = TempDir("single");
  RunFakeSweep(plan, single);
  AnalyzeStudy(single);  // as `aerosens sweep` does
  std::vector<fs::path> shards;
  std::set<std::uint64_t> seen;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(TempDir("shard" + std::to_string(k)));
    RunFakeSweep(plan, shards.back(), Shard(k, 3));
    const YAML::Node s = YAML::LoadFile((shards.back() / "study.json").string());
    EXPECT_EQ(s["status"].as<std::string>(), "complete");
    EXPECT_EQ(s["shard"]["index"].as<int>(), k);
    EXPECT_EQ(s["shard"]["count"].as<int>(), 3);
    EXPECT_EQ(s["identity"]["shard"].as<std::string>(), std::to_string(k) + "/3");
    EXPECT_FALSE(s["identity_hash"].as<std::string>().empty());
    EXPECT_FALSE(s["git_revision"].as<std::string>().empty());
    EXPECT_LT(s["counts"]["runs_total"].as<std::uint64_t>(), plan.num_runs());
    std::istringstream in(ReadFile(shards.back() / "results.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) seen.insert(std::stoull(line.substr(0, line.find(','))));
  }
  EXPECT_EQ(seen.size(), plan.num_runs());  // together the shards hold every run
  const fs::path merged = TempDir("merged");
  // Order of the arguments does not matter.
  const MergeSummary m = MergeShards({shards[2], shards[0], shards[1]}, merged);
  EXPECT_EQ(m.runs_total, plan.num_runs());
  EXPECT_EQ(m.shards, 3);
  EXPECT_EQ(WithoutWallMs(merged / "results.csv"), WithoutWallMs(single / "results.csv"));
  EXPECT_EQ(ReadFile(merged / "design.csv"), ReadFile(single / "design.csv"));
  EXPECT_EQ(ReadFile(merged / "oat.csv"), ReadFile(single / "oat.csv"));
  const YAML::Node a = YAML::LoadFile((single / "study.json").string());
  const YAML::Node b = YAML::LoadFile((merged / "study.json").string());
  EXPECT_EQ(b["status"].as<std::string>(), "complete");
  EXPECT_FALSE(b["shard"]);
  EXPECT_FALSE(b["identity"]["shard"]);
  for (const char* key : {"runs_total", "runs_done", "runs_failed", "rows_failed"})
    EXPECT_EQ(b["counts"][key].as<std::uint64_t>(), a["counts"][key].as<std::uint64_t>()) << key;
  EXPECT_EQ(b["identity_hash"].as<std::string>(), a["identity_hash"].as<std::string>());
  EXPECT_EQ(b["seeds"].size(), a["seeds"].size());
  EXPECT_EQ(b["merged_from"]["shards"].as<int>(), 3);
  ASSERT_EQ(b["merged_from"]["per_shard"].size(), 3u);
  EXPECT_EQ(b["merged_from"]["per_shard"][0]["shard"].as<std::string>(), "1/3");
  // The merged directory is a complete study: resuming it runs nothing.
  fake::FakeCounters counters;
  EngineOptions options;
  options.resume = true;
  EXPECT_EQ(
      RunSweep(plan, fake::FakeFunctions(plan, &counters), fake::FakeProvenance(), options, merged)
          .runs_executed,
      0u);
}

class MergeRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int k = 1; k <= 3; ++k) {
      shards_.push_back(TempDir("r" + std::to_string(k)));
      RunFakeSweep(plan_, shards_.back(), Shard(k, 3));
    }
  }
  const StudyPlan plan_ = fake::FakePlan();
  std::vector<fs::path> shards_;
  const fs::path out_ = TempDir("refused");
};

TEST_F(MergeRefusal, MissingShardIsNamedWithTheCommandThatRunsIt) {
  const std::string e = MergeError({shards_[0], shards_[2]}, out_);
  EXPECT_NE(e.find("shard 2/3 not given"), std::string::npos) << e;
  EXPECT_NE(e.find("--shard 2/3"), std::string::npos) << e;
}

TEST_F(MergeRefusal, IncompleteShardIsNamedAndResumeCompletesIt) {
  // Keep the header and the first run of shard 2 only (as after a kill).
  std::istringstream in(ReadFile(shards_[1] / "results.csv"));
  std::string line, kept;
  for (int i = 0; i < 1 + 3 && std::getline(in, line); ++i) kept += line + "\n";
  std::ofstream(shards_[1] / "results.csv", std::ios::trunc) << kept;
  const std::string e = MergeError(shards_, out_);
  EXPECT_NE(e.find("shard 2/3 (" + shards_[1].string() + ") is incomplete"), std::string::npos)
      << e;
  EXPECT_NE(e.find("--resume"), std::string::npos) << e;
  // Resuming the shard alone reruns only its missing runs; then the merge succeeds.
  fake::FakeCounters counters;
  EngineOptions options;
  options.shard = Shard(2, 3);
  options.resume = true;
  const SweepSummary s = RunSweep(plan_, fake::FakeFunctions(plan_, &counters),
                                  fake::FakeProvenance(), options, shards_[1]);
  EXPECT_EQ(s.runs_resumed, 1u);
  EXPECT_EQ(s.runs_executed, s.runs_total - 1);
  EXPECT_EQ(MergeShards(shards_, out_).runs_total, plan_.num_runs());
}

TEST_F(MergeRefusal, ShardOfAnotherStudyOrBuildOrSplit) {
  const fs::path other = TempDir("other");
  RunFakeSweep(fake::FakePlan(4, 8), other, Shard(2, 3));  // other seeds
  std::string e = MergeError({shards_[0], other, shards_[2]}, out_);
  EXPECT_NE(e.find(other.string() + " is not a shard of the study in " + shards_[0].string()),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("its identity.seeds is"), std::string::npos) << e;
  // Another split of the same study.
  const fs::path four = TempDir("four");
  RunFakeSweep(plan_, four, Shard(2, 4));
  e = MergeError({shards_[0], four, shards_[2]}, out_);
  EXPECT_NE(e.find("shard count is 4"), std::string::npos) << e;
  // Another build: the git revision differs.
  std::string json = ReadFile(shards_[1] / "study.json");
  const std::string key = "\"git_revision\": \"";
  const std::size_t at = json.find(key);
  ASSERT_NE(at, std::string::npos);
  json.insert(at + key.size(), "0ther");
  std::ofstream(shards_[1] / "study.json", std::ios::trunc) << json;
  e = MergeError(shards_, out_);
  EXPECT_NE(e.find(shards_[1].string()), std::string::npos) << e;
  EXPECT_NE(e.find("git_revision"), std::string::npos) << e;
}

TEST_F(MergeRefusal, DuplicatesAndDirectoriesThatAreNotShards) {
  std::string e = MergeError({shards_[0], shards_[1], shards_[1], shards_[2]}, out_);
  EXPECT_NE(e.find("are both shard 2/3"), std::string::npos) << e;
  // A whole-study directory is not a shard.
  const fs::path single = TempDir("whole");
  RunFakeSweep(plan_, single);
  e = MergeError({shards_[0], single}, out_);
  EXPECT_NE(e.find(single.string() + ": not a shard directory"), std::string::npos) << e;
  // A run copied into the wrong shard.
  std::istringstream in(ReadFile(shards_[0] / "results.csv"));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::ofstream(shards_[1] / "results.csv", std::ios::app) << row << "\n";
  e = MergeError(shards_, out_);
  EXPECT_NE(e.find("belongs to shard 1/3"), std::string::npos) << e;
}

TEST_F(MergeRefusal, DuplicateRunsInOneShardAndAnExistingOutput) {
  // The same run appended twice to shard 1 (e.g. two processes ran the same shard).
  std::istringstream in(ReadFile(shards_[0] / "results.csv"));
  std::string header, rows, line;
  std::getline(in, header);
  for (int i = 0; i < 3 && std::getline(in, line); ++i) rows += line + "\n";
  std::ofstream(shards_[0] / "results.csv", std::ios::app) << rows;
  std::string e = MergeError(shards_, out_);
  EXPECT_NE(e.find("duplicate runs"), std::string::npos) << e;
  fs::create_directories(out_);
  try {
    MergeShards(shards_, out_);
    ADD_FAILURE() << "an existing output directory must be refused";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("already exists"), std::string::npos) << err.what();
  }
}

TEST_F(MergeRefusal, ShardOrOutputInUseByAnotherProcess) {
  const std::string pid = std::to_string(::getpid());
  {
    // As while `aerosens sweep --shard 2/3` is still writing shard 2.
    DirectoryLock writer(shards_[1]);
    const std::string e = MergeError(shards_, out_);
    EXPECT_NE(e.find(shards_[1].string() + " is in use by pid " + pid), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(out_));
  }
  {
    // As while another merge writes the same output.
    const fs::path lock_file = out_.parent_path() / ("." + out_.filename().string() + ".lock");
    DirectoryLock other_merge(out_, lock_file, DirectoryLock::Mode::kExclusive);
    const std::string e = MergeError(shards_, out_);
    EXPECT_NE(e.find(out_.string() + " is in use by pid " + pid), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(out_));
  }
  // Free again: the merge succeeds, leaves no lock file beside OUT and none in it, and the shards'
  // lock files do not disturb it.
  EXPECT_EQ(MergeShards(shards_, out_).runs_total, plan_.num_runs());
  EXPECT_FALSE(fs::exists(out_.parent_path() / ("." + out_.filename().string() + ".lock")));
  EXPECT_FALSE(fs::exists(out_ / ".lock"));
  EXPECT_TRUE(fs::exists(shards_[0] / ".lock"));
}

TEST_F(MergeRefusal, ResumingAShardNeedsItsOwnShardOption) {
  fake::FakeCounters counters;
  EngineOptions options;
  options.resume = true;
  const std::string before = ReadFile(shards_[0] / "results.csv");
  try {
    RunSweep(plan_, fake::FakeFunctions(plan_, &counters), fake::FakeProvenance(), options,
             shards_[0]);
    ADD_FAILURE() << "resume without --shard into a shard directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard 1/3"), std::string::npos) << e.what();
  }
  options.shard = Shard(2, 3);
  try {
    RunSweep(plan_, fake::FakeFunctions(plan_, &counters), fake::FakeProvenance(), options,
             shards_[0]);
    ADD_FAILURE() << "resume with another shard";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard is '1/3' but '2/3'"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadFile(shards_[0] / "results.csv"), before);
}

}  // namespace
}  // namespace aerosens::sweeps
