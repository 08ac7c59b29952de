// Work units and shards of a study's run list (docs/cluster.md).
//
// A truth-flight group is the set of runs that share one simulated truth flight under common random
// numbers: the runs of one (truth variant, replication), numbered g = 0, 1, ... in the order of their
// first run_id. Groups are the unit of work of every backend (threads, MPI ranks, shards), so common
// random numbers hold across machines.
//
// Shards: shard K of N (K = 1..N, as Slurm's `--array=1-N` numbers its tasks) holds the groups with
// g mod N = K - 1: round-robin, so each shard gets a share of every scenario and replication and the
// cost spreads evenly. The assignment depends only on the plan, never on --no-crn or --resume.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sweeps/study_plan.h"

namespace aerosens::sweeps {

struct WorkGroup {
  std::uint64_t index = 0;  // g: the group's number in the plan
  std::size_t truth = 0;
  int replication = 0;
  std::vector<std::uint64_t> runs;  // increasing run_id
};

// Every truth-flight group of the plan, in order of g.
std::vector<WorkGroup> TruthFlightGroups(const StudyPlan& plan);
// The same from the truth variant of each design point and the replication count (run_id =
// point_id * replications + r), for readers of a results directory (design.csv).
std::vector<WorkGroup> TruthFlightGroups(const std::vector<std::size_t>& point_truth,
                                         std::size_t replications);

struct ShardSpec {
  int index = 0;  // K, 1..count
  int count = 0;  // N; 0: no sharding (the whole study)
  bool enabled() const { return count > 0; }
  bool Holds(std::uint64_t group_index) const {
    return !enabled() ||
           static_cast<int>(group_index % static_cast<std::uint64_t>(count)) == index - 1;
  }
  std::string ToString() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// Parses "K/N" (K = 1..N, N >= 1). InputError naming `option` and the rule otherwise.
ShardSpec ParseShard(const std::string& text, const std::string& option = "--shard");

// shard_of_run[run_id] = the shard K (1..count) holding the run, for `count` shards.
std::vector<int> ShardOfRuns(const std::vector<WorkGroup>& groups, std::uint64_t num_runs,
                             int count);

// Sorted run ids as compact ranges, "0-15,32,40-41" ("" for none).
std::string FormatRunRanges(const std::vector<std::uint64_t>& sorted_runs);

}  // namespace aerosens::sweeps
