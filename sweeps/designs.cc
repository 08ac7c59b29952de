#include "sweeps/designs.h"

#include <numeric>

#include "core/common/error.h"
#include "core/math/random.h"
#include "sweeps/sobol_sequence.h"

namespace aerosens::sweeps {
namespace {

// Uniform integer in [0, n) from one 64-bit draw (n small, bias < 2^-40).
std::size_t UniformIndex(Rng* rng, std::size_t n) {
  return static_cast<std::size_t>(rng->Uniform() * static_cast<double>(n)) % n;
}

std::vector<std::size_t> Permutation(Rng* rng, std::size_t n) {
  std::vector<std::size_t> p(n);
  std::iota(p.begin(), p.end(), std::size_t{0});
  for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[UniformIndex(rng, i)]);
  return p;
}

}  // namespace

std::string DesignTypeName(DesignType type) {
  switch (type) {
    case DesignType::kOat:
      return "oat";
    case DesignType::kGrid:
      return "grid";
    case DesignType::kLhs:
      return "lhs";
    case DesignType::kMorris:
      return "morris";
    case DesignType::kSobol:
      return "sobol";
    case DesignType::kTable:
      return "table";
  }
  return "oat";
}

std::optional<DesignType> DesignTypeFromName(const std::string& name) {
  for (DesignType t : {DesignType::kOat, DesignType::kGrid, DesignType::kLhs, DesignType::kMorris,
                       DesignType::kSobol, DesignType::kTable}) {
    if (DesignTypeName(t) == name) return t;
  }
  return std::nullopt;
}

Design MakeOatDesign(const std::vector<std::vector<double>>& levels,
                     const std::vector<double>& nominal, const std::vector<bool>& across) {
  if (levels.size() != nominal.size())
    throw InputError("oat design: one nominal value per factor needed");
  if (!across.empty() && across.size() != levels.size())
    throw InputError("oat design: one 'across' flag per factor needed");
  auto is_across = [&](std::size_t f) { return !across.empty() && across[f]; };
  for (std::size_t f = 0; f < levels.size(); ++f) {
    if (levels[f].empty())
      throw InputError("oat design: factor " + std::to_string(f + 1) + " has no levels");
  }
  // The contexts: every combination of the levels of the across factors (the first slowest),
  // each one the nominal of its own one-at-a-time block.
  std::vector<std::vector<double>> across_levels;
  for (std::size_t f = 0; f < levels.size(); ++f) {
    across_levels.push_back(is_across(f) ? levels[f] : std::vector<double>{nominal[f]});
  }
  Design contexts = MakeGridDesign(across_levels);
  if (levels.empty()) contexts.values.assign(1, {});  // no factors: the nominal point alone
  Design design;
  design.num_factors = static_cast<int>(levels.size());
  for (std::size_t c = 0; c < contexts.size(); ++c) {
    const std::vector<double>& base = contexts.values[c];
    const int context = static_cast<int>(c);
    design.values.push_back(base);
    design.tags.push_back({"nominal", 0, context, -1});
    for (std::size_t f = 0; f < levels.size(); ++f) {
      if (is_across(f)) continue;
      for (std::size_t l = 0; l < levels[f].size(); ++l) {
        if (levels[f][l] == nominal[f]) continue;
        std::vector<double> point = base;
        point[f] = levels[f][l];
        design.values.push_back(std::move(point));
        design.tags.push_back({"oat", static_cast<int>(l), context, static_cast<int>(f)});
      }
    }
  }
  return design;
}

Design MakeGridDesign(const std::vector<std::vector<double>>& levels) {
  Design design;
  design.num_factors = static_cast<int>(levels.size());
  std::size_t total = 1;
  for (const auto& l : levels) {
    if (l.empty()) throw InputError("grid design: a factor has no levels");
    total *= l.size();
    if (total > 100000000) throw InputError("grid design: more than 10^8 points");
  }
  if (levels.empty()) total = 0;
  std::vector<std::size_t> index(levels.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    std::vector<double> point(levels.size());
    for (std::size_t f = 0; f < levels.size(); ++f) point[f] = levels[f][index[f]];
    design.values.push_back(std::move(point));
    design.tags.push_back({"grid", static_cast<int>(n), 0, -1});
    for (std::size_t f = levels.size(); f-- > 0;) {
      if (++index[f] < levels[f].size()) break;
      index[f] = 0;
    }
  }
  return design;
}

std::vector<std::vector<double>> LatinHypercubeUnit(int samples, int dimensions,
                                                    std::uint64_t seed) {
  if (samples < 1) throw InputError("lhs design: samples must be >= 1");
  Rng rng(seed, "design.lhs");
  const auto n = static_cast<std::size_t>(samples);
  std::vector<std::vector<double>> u(n, std::vector<double>(static_cast<std::size_t>(dimensions)));
  for (int d = 0; d < dimensions; ++d) {
    const std::vector<std::size_t> perm = Permutation(&rng, n);
    for (std::size_t i = 0; i < n; ++i) {
      u[i][static_cast<std::size_t>(d)] =
          (static_cast<double>(perm[i]) + rng.Uniform()) / static_cast<double>(n);
    }
  }
  return u;
}

Design MakeLhsDesign(int samples, const std::vector<Distribution>& distributions,
                     std::uint64_t seed) {
  Design design;
  design.num_factors = static_cast<int>(distributions.size());
  const auto u = LatinHypercubeUnit(samples, design.num_factors, seed);
  for (std::size_t i = 0; i < u.size(); ++i) {
    std::vector<double> point(distributions.size());
    for (std::size_t f = 0; f < distributions.size(); ++f)
      point[f] = distributions[f].Quantile(u[i][f]);
    design.values.push_back(std::move(point));
    design.tags.push_back({"lhs", static_cast<int>(i), 0, -1});
  }
  return design;
}

double MorrisDelta(int levels) { return static_cast<double>(levels) / (2.0 * (levels - 1)); }

Design MakeMorrisDesign(int trajectories, int levels,
                        const std::vector<Distribution>& distributions, std::uint64_t seed) {
  if (trajectories < 1) throw InputError("morris design: trajectories must be >= 1");
  if (levels < 2 || levels % 2 != 0)
    throw InputError("morris design: levels must be even and >= 2");
  const std::size_t d = distributions.size();
  const int half = levels / 2;  // base levels 0..p/2-1 keep x + Delta on the grid
  const double grid = 1.0 / (levels - 1);
  const double delta = MorrisDelta(levels);
  Rng rng(seed, "design.morris");
  Design design;
  design.num_factors = static_cast<int>(d);
  for (int t = 0; t < trajectories; ++t) {
    std::vector<double> x(d);
    std::vector<double> direction(d);
    for (std::size_t f = 0; f < d; ++f) {
      const double base =
          grid * static_cast<double>(UniformIndex(&rng, static_cast<std::size_t>(half)));
      direction[f] = rng.Uniform() < 0.5 ? 1.0 : -1.0;
      x[f] = direction[f] > 0 ? base : base + delta;
    }
    const std::vector<std::size_t> order = Permutation(&rng, d);
    auto emit = [&](int step, int factor) {
      std::vector<double> point(d);
      for (std::size_t f = 0; f < d; ++f) point[f] = distributions[f].Quantile(x[f]);
      design.values.push_back(std::move(point));
      design.tags.push_back({"morris", t, step, factor});
    };
    emit(0, -1);
    for (std::size_t k = 0; k < d; ++k) {
      const std::size_t f = order[k];
      x[f] += direction[f] * delta;
      emit(static_cast<int>(k + 1), static_cast<int>(f));
    }
  }
  return design;
}

Design MakeSaltelliDesign(int base_samples, const std::vector<Distribution>& distributions,
                          SaltelliBase base, std::uint64_t seed) {
  if (base_samples < 2) throw InputError("sobol design: base_samples must be >= 2");
  const std::size_t d = distributions.size();
  if (d < 1) throw InputError("sobol design: no factors");
  Design design;
  design.num_factors = static_cast<int>(d);
  std::vector<double> row(2 * d);
  std::optional<SobolSequence> sequence;
  if (base == SaltelliBase::kSobolSequence) {
    if (2 * d > static_cast<std::size_t>(SobolSequence::kMaxDimensions)) {
      throw InputError("sobol design: " + std::to_string(d) +
                       " factors need a Sobol sequence of dimension " + std::to_string(2 * d) +
                       " (at most " + std::to_string(SobolSequence::kMaxDimensions) +
                       "); use `base: random`");
    }
    sequence.emplace(static_cast<int>(2 * d));
    sequence->Next(row.data());  // skip the origin
  }
  Rng rng(seed, "design.sobol");
  auto map = [&](const double* u) {
    std::vector<double> point(d);
    for (std::size_t f = 0; f < d; ++f) point[f] = distributions[f].Quantile(u[f]);
    return point;
  };
  for (int j = 0; j < base_samples; ++j) {
    if (sequence) {
      sequence->Next(row.data());
    } else {
      for (double& v : row) v = rng.Uniform();
    }
    const std::vector<double> a = map(row.data());
    const std::vector<double> b = map(row.data() + d);
    design.values.push_back(a);
    design.tags.push_back({"A", j, 0, -1});
    for (std::size_t i = 0; i < d; ++i) {
      std::vector<double> ab = a;
      ab[i] = b[i];
      design.values.push_back(std::move(ab));
      design.tags.push_back({"AB", j, 0, static_cast<int>(i)});
    }
    design.values.push_back(b);
    design.tags.push_back({"B", j, 0, -1});
  }
  return design;
}

Design MakeTableDesign(const std::vector<std::vector<double>>& points, int num_factors) {
  Design design;
  design.num_factors = num_factors;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != static_cast<std::size_t>(num_factors))
      throw InputError("design table: point " + std::to_string(i) + " has " +
                       std::to_string(points[i].size()) + " values, expected " +
                       std::to_string(num_factors));
    design.values.push_back(points[i]);
    design.tags.push_back({"table", static_cast<int>(i), 0, -1});
  }
  return design;
}

}  // namespace aerosens::sweeps
