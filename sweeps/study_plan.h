// The run list of a study: a deterministic, enumerable function of the spec, so that a
// sweep can be resumed, split into shards and merged.
//
// Design points are numbered point_id = 0..P-1 in design order; replications r = 0..R-1; the run
// run_id = point_id * R + r uses the simulation seed seeds[r]. The seed depends on the replication
// only (seeds[r] = 53 bits of Rng(study seed, "replication/<r>")), not on the point: every design
// point of a replication sees the same truth flight and sensor noise (common random numbers), so
// differences between points are the factors' effect, not noise.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sweeps/designs.h"

namespace aerosens::sweeps {

struct RunSpec {
  std::uint64_t run_id = 0;
  std::size_t point_id = 0;
  int replication = 0;
  std::uint64_t seed = 0;
};

struct StudyPlan {
  std::string study_name;
  Design design;
  std::vector<std::string> factor_names;    // one per design factor
  std::vector<bool> factor_is_column;       // false for the categorical scenario factor
  std::vector<std::uint64_t> seeds;         // one per replication
  std::vector<std::string> point_scenario;  // scenario name of each point (results.csv `scenario`)
  std::vector<std::size_t> point_truth;  // truth variant of each point: points with the same value
                                         // share the truth flight of a seed (CRN)
  std::vector<std::string> estimators;   // estimator rows kept per run
  std::vector<std::string> metrics;      // metric columns kept
  // What identifies the study for --resume: name -> value (hashes of the design, seeds, configs,
  // ...).
  std::map<std::string, std::string> identity;

  std::size_t num_points() const { return design.size(); }
  std::size_t replications() const { return seeds.size(); }
  std::uint64_t num_runs() const {
    return static_cast<std::uint64_t>(design.size()) * seeds.size();
  }
  RunSpec Run(std::uint64_t run_id) const;
};

// The derived seed of replication r.
std::uint64_t ReplicationSeed(std::uint64_t study_seed, int replication);

// 64-bit FNV-1a of a text as 16 hex digits.
std::string HashHex(const std::string& text);

// Fills identity["design"], ["seeds"], ["factors"], ["estimators"], ["metrics"], ["study"] from the
// plan's contents (callers add config hashes).
void AddPlanIdentity(StudyPlan* plan);

}  // namespace aerosens::sweeps
