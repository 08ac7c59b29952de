// Designs of experiments over the factors of a study: which factor values each design point takes.
//
//   oat     one factor at a time: a nominal point, then each factor through its levels with all
//           others nominal (a level equal to the nominal value is the nominal point itself);
//           optionally repeated across the levels of chosen factors (`across:`);
//   grid    full factorial over the levels (the first factor varies slowest);
//   lhs     Latin hypercube (McKay, Beckman & Conover 1979): per factor an independent seeded
//           random permutation of the n strata, u = (pi(i) + U) / n, mapped by the factor's
//           distribution;
//   morris  r trajectories of d + 1 points on a p-level grid, step Delta = p / (2 (p - 1))
//           (Morris 1991), each trajectory moving every factor once, in a random order and
//           direction;
//   sobol   Saltelli scheme (Saltelli 2002, 2010): base samples A, B (N x d each, from the Sobol'
//           sequence of dimension 2d or from uniform random numbers), then for each row j the
//           points A_j, AB_j^(1..d) (A_j with column i taken from B_j) and B_j: N (d + 2) points;
//   table   the points of an external design matrix (a CSV made by SALib, OpenTURNS, Dakota...;
//           read by the study spec), in the file's row order.
//
// Every random choice comes from an aerosens::Rng seeded from (study seed, "design.<type>"), so a
// design is a pure function of the spec: the same points in the same order on every machine.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sweeps/distributions.h"

namespace aerosens::sweeps {

enum class DesignType { kOat, kGrid, kLhs, kMorris, kSobol, kTable };

// "oat", "grid", "lhs", "morris", "sobol", "table".
std::string DesignTypeName(DesignType type);
std::optional<DesignType> DesignTypeFromName(const std::string& name);

// What a design point is within the design's structure (written to design.csv, read by the
// analysis).
struct PointTag {
  // oat: "nominal" or "oat"; grid: "grid"; lhs: "lhs"; morris: "morris"; sobol: "A", "AB" or "B";
  // table: "table".
  std::string block;
  int row = 0;  // oat: level index; grid, lhs, table: point index; morris: trajectory; sobol: row j
  int step = 0;  // morris: position 0..d in the trajectory; oat: the block (context); otherwise 0
  int factor = -1;  // oat: the factor varied; morris: the factor moved to reach this point (-1 for
                    // the start); sobol AB: the column i taken from B; otherwise -1
};

struct Design {
  int num_factors = 0;
  std::vector<std::vector<double>> values;  // [point][factor], factor units
  std::vector<PointTag> tags;               // one per point
  std::size_t size() const { return values.size(); }
};

// levels[f]: the levels of factor f (non-empty); nominal[f]: its nominal value. across[f] (empty:
// none): factor f is not moved one at a time but crossed with the others: the one-at-a-time block
// (its own nominal point first, tag step = the block's index) is repeated at every combination of
// the across factors' levels (first factor slowest). Without across factors: one block, step 0.
Design MakeOatDesign(const std::vector<std::vector<double>>& levels,
                     const std::vector<double>& nominal, const std::vector<bool>& across = {});
Design MakeGridDesign(const std::vector<std::vector<double>>& levels);
Design MakeLhsDesign(int samples, const std::vector<Distribution>& distributions,
                     std::uint64_t seed);
// levels = p (even, >= 2). Values are Distribution::Quantile of the grid levels j / (p - 1).
Design MakeMorrisDesign(int trajectories, int levels,
                        const std::vector<Distribution>& distributions, std::uint64_t seed);
// Morris step in the unit hypercube, Delta = p / (2 (p - 1)).
double MorrisDelta(int levels);

enum class SaltelliBase { kSobolSequence, kRandom };
// The Sobol'-sequence base skips point 0 (the origin) and uses points 1..N of dimension 2d.
Design MakeSaltelliDesign(int base_samples, const std::vector<Distribution>& distributions,
                          SaltelliBase base, std::uint64_t seed);

// points[i][f]: the value of factor f at point i, as read from the design table.
Design MakeTableDesign(const std::vector<std::vector<double>>& points, int num_factors);

// Unit-hypercube Latin hypercube sample [sample][dimension] (the core of MakeLhsDesign).
std::vector<std::vector<double>> LatinHypercubeUnit(int samples, int dimensions,
                                                    std::uint64_t seed);

}  // namespace aerosens::sweeps
