// Designs: the Sobol' sequence against published points and structural properties, LHS
// stratification, Morris trajectories, Saltelli layout, and deterministic enumeration.
#include "sweeps/designs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/common/error.h"
#include "sweeps/sobol_sequence.h"

namespace aerosens::sweeps {
namespace {

// The first ten 3-D points printed by Joe & Kuo's reference generator (sobol.cc, Gray-code order).
TEST(SobolSequence, FirstPointsMatchPublishedValues) {
  const double expected[10][3] = {{0, 0, 0},
                                  {0.5, 0.5, 0.5},
                                  {0.75, 0.25, 0.25},
                                  {0.25, 0.75, 0.75},
                                  {0.375, 0.375, 0.625},
                                  {0.875, 0.875, 0.125},
                                  {0.625, 0.125, 0.875},
                                  {0.125, 0.625, 0.375},
                                  {0.1875, 0.3125, 0.9375},
                                  {0.6875, 0.8125, 0.4375}};
  SobolSequence s(3);
  for (const auto& e : expected) {
    const std::vector<double> p = s.Next();
    for (int d = 0; d < 3; ++d) EXPECT_EQ(p[static_cast<std::size_t>(d)], e[d]);
  }
}

// GF(2) polynomial arithmetic for the primitivity check: bit k is the coefficient of x^k.
std::uint64_t MulMod(std::uint64_t a, std::uint64_t b, std::uint64_t poly, int degree) {
  std::uint64_t r = 0;
  while (b) {
    if (b & 1) r ^= a;
    b >>= 1;
    a <<= 1;
    if (a >> degree & 1) a ^= poly;
  }
  return r;
}
std::uint64_t PowMod(std::uint64_t e, std::uint64_t poly, int degree) {
  std::uint64_t result = 1, base = 2;  // x
  while (e) {
    if (e & 1) result = MulMod(result, base, poly, degree);
    base = MulMod(base, base, poly, degree);
    e >>= 1;
  }
  return result;
}

// Every published (s, a) is a primitive polynomial of degree s over GF(2) (x has order 2^s - 1),
// the polynomials of one degree are distinct and in increasing order, and every m_k is odd and <
// 2^k.
TEST(SobolSequence, DirectionNumbersAreStructurallyValid) {
  int prev_s = 0;
  std::uint32_t prev_a = 0;
  for (int d = 2; d <= SobolSequence::kMaxDimensions; ++d) {
    const int s = SobolSequence::Degree(d);
    const std::uint32_t a = SobolSequence::PolynomialCoefficients(d);
    ASSERT_GE(s, prev_s);
    if (s == prev_s) {
      EXPECT_GT(a, prev_a) << "dimension " << d;
    }
    prev_s = s;
    prev_a = a;
    const std::uint64_t poly = (1ull << s) | (static_cast<std::uint64_t>(a) << 1) | 1ull;
    const std::uint64_t order = (1ull << s) - 1;
    EXPECT_EQ(PowMod(order, poly, s), 1u) << "dimension " << d;
    std::uint64_t n = order;
    for (std::uint64_t q = 2; q * q <= n; ++q) {
      if (n % q) continue;
      while (n % q == 0) n /= q;
      EXPECT_NE(PowMod(order / q, poly, s), 1u) << "dimension " << d << " factor " << q;
    }
    if (n > 1 && n != order) {
      EXPECT_NE(PowMod(order / n, poly, s), 1u) << "dimension " << d;
    }
    const auto m = SobolSequence::InitialDirectionNumbers(d);
    ASSERT_EQ(static_cast<int>(m.size()), s);
    for (int k = 1; k <= s; ++k) {
      EXPECT_EQ(m[static_cast<std::size_t>(k - 1)] % 2, 1u);
      EXPECT_LT(m[static_cast<std::size_t>(k - 1)], 1u << k);
    }
  }
  // Number of primitive polynomials of degree 1..9 is phi(2^s - 1) / s: 1 1 2 2 6 6 18 16 48, i.e.
  // the table ends exactly after degree 9 at dimension 1 + 100.
  EXPECT_EQ(SobolSequence::Degree(SobolSequence::kMaxDimensions), 9);
  EXPECT_EQ(SobolSequence::Degree(53), 8);
  EXPECT_EQ(SobolSequence::Degree(54), 9);
}

// The first 2^k points put exactly one point in each dyadic interval of every dimension, and dims
// 1-2 form a (0, k, 2)-net: one point in each of the 2^k elementary boxes 2^-i x 2^-(k-i).
TEST(SobolSequence, StratificationProperties) {
  const int k = 10;
  const int n = 1 << k;
  SobolSequence s(SobolSequence::kMaxDimensions);
  std::vector<std::vector<double>> pts;
  for (int i = 0; i < n; ++i) pts.push_back(s.Next());
  for (int d = 0; d < SobolSequence::kMaxDimensions; ++d) {
    std::set<int> cells;
    for (const auto& p : pts) cells.insert(static_cast<int>(p[static_cast<std::size_t>(d)] * n));
    EXPECT_EQ(static_cast<int>(cells.size()), n) << "dimension " << d + 1;
  }
  for (int i = 0; i <= k; ++i) {
    std::set<std::pair<int, int>> boxes;
    for (const auto& p : pts)
      boxes.insert({static_cast<int>(p[0] * (1 << i)), static_cast<int>(p[1] * (1 << (k - i)))});
    EXPECT_EQ(static_cast<int>(boxes.size()), n);
  }
  EXPECT_THROW(SobolSequence(SobolSequence::kMaxDimensions + 1), InputError);
}

TEST(Lhs, OnePointPerStratumInEveryDimension) {
  const int n = 37;
  const auto u = LatinHypercubeUnit(n, 5, 42);
  ASSERT_EQ(static_cast<int>(u.size()), n);
  for (int d = 0; d < 5; ++d) {
    std::vector<int> count(static_cast<std::size_t>(n), 0);
    for (const auto& p : u) {
      const double x = p[static_cast<std::size_t>(d)];
      ASSERT_GE(x, 0.0);
      ASSERT_LT(x, 1.0);
      ++count[static_cast<std::size_t>(x * n)];
    }
    for (int c : count) EXPECT_EQ(c, 1);
  }
  // The mapped design keeps the strata of the distribution: uniform(-2, 3).
  Distribution uni;
  uni.min = -2;
  uni.max = 3;
  const Design design = MakeLhsDesign(n, {uni, uni}, 42);
  for (std::size_t i = 0; i < design.size(); ++i) {
    EXPECT_DOUBLE_EQ(design.values[i][0], -2 + 5 * u[i][0]);
  }
  // Seeded: same seed, same design; another seed, another design.
  EXPECT_EQ(LatinHypercubeUnit(n, 5, 42), u);
  EXPECT_NE(LatinHypercubeUnit(n, 5, 43), u);
}

TEST(Lhs, NormalAndTruncatedNormalMarginals) {
  Distribution normal;
  normal.kind = Distribution::Kind::kNormal;
  normal.mean = 1.0;
  normal.sd = 2.0;
  Distribution trunc = normal;
  trunc.kind = Distribution::Kind::kTruncatedNormal;
  trunc.min = 0.0;
  trunc.max = 1.5;
  const Design design = MakeLhsDesign(4000, {normal, trunc}, 7);
  double sum = 0, sum2 = 0;
  for (const auto& p : design.values) {
    sum += p[0];
    sum2 += p[0] * p[0];
    EXPECT_GE(p[1], 0.0);
    EXPECT_LE(p[1], 1.5);
  }
  const double mean = sum / 4000.0;
  EXPECT_NEAR(mean, 1.0, 0.01);  // stratified: far tighter than the 2/sqrt(4000) of plain sampling
  EXPECT_NEAR(std::sqrt(sum2 / 4000.0 - mean * mean), 2.0, 0.02);
}

TEST(Oat, NominalPointThenEachFactorThroughItsLevels) {
  const Design d = MakeOatDesign({{-1, 0, 1}, {5, 10}}, {0, 10});
  // nominal, then factor 0 at -1 and 1 (0 is the nominal point), factor 1 at 5.
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d.values[0], (std::vector<double>{0, 10}));
  EXPECT_EQ(d.tags[0].block, "nominal");
  EXPECT_EQ(d.values[1], (std::vector<double>{-1, 10}));
  EXPECT_EQ(d.values[2], (std::vector<double>{1, 10}));
  EXPECT_EQ(d.tags[2].row, 2);
  EXPECT_EQ(d.values[3], (std::vector<double>{0, 5}));
  EXPECT_EQ(d.tags[3].factor, 1);
}

TEST(Oat, AcrossFactorRepeatsTheBlockAtEachOfItsLevels) {
  // Factor 1 (a scenario choice 0, 1) is crossed: the one-at-a-time block over factor 0 is
  // repeated in each scenario, its nominal point first; the block index is the tag's step.
  const Design d = MakeOatDesign({{-1, 0, 1}, {0, 1}}, {0, 0}, {false, true});
  ASSERT_EQ(d.size(), 6u);
  const std::vector<std::vector<double>> expected = {{0, 0}, {-1, 0}, {1, 0},
                                                     {0, 1}, {-1, 1}, {1, 1}};
  EXPECT_EQ(d.values, expected);
  for (std::size_t p = 0; p < 6; ++p) {
    EXPECT_EQ(d.tags[p].block, p % 3 == 0 ? "nominal" : "oat") << p;
    EXPECT_EQ(d.tags[p].step, static_cast<int>(p / 3)) << p;
    EXPECT_EQ(d.tags[p].factor, p % 3 == 0 ? -1 : 0) << p;
  }
  // Two across factors: their full grid (first slowest) times the block of the third.
  const Design g = MakeOatDesign({{1, 2}, {5}, {10, 20, 30}}, {1, 5, 10}, {true, false, true});
  ASSERT_EQ(g.size(), 6u);  // 2 x 3 blocks, factor 1 has no level besides its nominal
  EXPECT_EQ(g.values[1], (std::vector<double>{1, 5, 20}));
  EXPECT_EQ(g.values[3], (std::vector<double>{2, 5, 10}));
  EXPECT_EQ(g.tags[5].step, 5);
  // Without across flags (or all false) the design is the plain one.
  EXPECT_EQ(MakeOatDesign({{-1, 0, 1}, {5, 10}}, {0, 10}, {false, false}).values,
            MakeOatDesign({{-1, 0, 1}, {5, 10}}, {0, 10}).values);
  EXPECT_THROW(MakeOatDesign({{-1, 0, 1}}, {0}, {true, false}), InputError);
}

TEST(Grid, FullFactorialFirstFactorSlowest) {
  const Design d = MakeGridDesign({{1, 2}, {10, 20, 30}});
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d.values[0], (std::vector<double>{1, 10}));
  EXPECT_EQ(d.values[1], (std::vector<double>{1, 20}));
  EXPECT_EQ(d.values[3], (std::vector<double>{2, 10}));
  EXPECT_EQ(d.values[5], (std::vector<double>{2, 30}));
}

TEST(Morris, TrajectoriesMoveEachFactorOnceByDelta) {
  Distribution u01;
  const int p = 4, r = 20, k = 5;
  const Design d = MakeMorrisDesign(r, p, std::vector<Distribution>(k, u01), 11);
  ASSERT_EQ(static_cast<int>(d.size()), r * (k + 1));
  const double delta = MorrisDelta(p);
  EXPECT_DOUBLE_EQ(delta, 2.0 / 3.0);
  for (int t = 0; t < r; ++t) {
    std::set<int> moved;
    for (int s = 1; s <= k; ++s) {
      const std::size_t i = static_cast<std::size_t>(t * (k + 1) + s);
      const int f = d.tags[i].factor;
      moved.insert(f);
      for (int g = 0; g < k; ++g) {
        const double change =
            d.values[i][static_cast<std::size_t>(g)] - d.values[i - 1][static_cast<std::size_t>(g)];
        EXPECT_NEAR(std::fabs(change), g == f ? delta : 0.0, 1e-15);
      }
      for (double v : d.values[i]) {
        const double level = v * (p - 1);
        EXPECT_NEAR(level, std::round(level), 1e-12);
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
      }
    }
    EXPECT_EQ(static_cast<int>(moved.size()), k);
  }
  EXPECT_THROW(MakeMorrisDesign(r, 3, std::vector<Distribution>(k, u01), 11), InputError);
}

TEST(Saltelli, LayoutIsABlocksThenB) {
  Distribution u01;
  const Design d = MakeSaltelliDesign(8, {u01, u01, u01}, SaltelliBase::kSobolSequence, 1);
  ASSERT_EQ(d.size(), 8u * 5u);
  SobolSequence s(6);
  s.Next();
  for (int j = 0; j < 8; ++j) {
    const auto base = s.Next();
    const std::size_t i0 = static_cast<std::size_t>(j * 5);
    EXPECT_EQ(d.tags[i0].block, "A");
    EXPECT_EQ(d.tags[i0 + 4].block, "B");
    for (std::size_t f = 0; f < 3; ++f) {
      EXPECT_EQ(d.values[i0][f], base[f]);
      EXPECT_EQ(d.values[i0 + 4][f], base[3 + f]);
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(d.values[i0 + 1 + i][f], f == i ? base[3 + f] : base[f]);
      }
    }
  }
}

TEST(Designs, EnumerationIsDeterministic) {
  Distribution u01;
  const std::vector<Distribution> dists(4, u01);
  for (int rep = 0; rep < 2; ++rep) {
    EXPECT_EQ(MakeMorrisDesign(6, 4, dists, 99).values, MakeMorrisDesign(6, 4, dists, 99).values);
    EXPECT_EQ(MakeSaltelliDesign(16, dists, SaltelliBase::kRandom, 5).values,
              MakeSaltelliDesign(16, dists, SaltelliBase::kRandom, 5).values);
    EXPECT_EQ(MakeLhsDesign(10, dists, 3).values, MakeLhsDesign(10, dists, 3).values);
  }
  EXPECT_NE(MakeMorrisDesign(6, 4, dists, 99).values, MakeMorrisDesign(6, 4, dists, 98).values);
  EXPECT_EQ(DesignTypeFromName("morris"), DesignType::kMorris);
  EXPECT_FALSE(DesignTypeFromName("taguchi").has_value());
}

}  // namespace
}  // namespace aerosens::sweeps
