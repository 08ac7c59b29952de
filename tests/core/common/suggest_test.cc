// Tests of core/common/suggest.h: the edit distance in half steps, the nearest names and the
// "did you mean" text.
#include "core/common/suggest.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace aerosens {
namespace {

TEST(EditDistance, CountsEditsInHalfSteps) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("abc", "abc"), 0);
  EXPECT_EQ(EditDistance("", "abc"), 6);            // three insertions
  EXPECT_EQ(EditDistance("kitten", "sitting"), 6);  // k->s, e->i, +g
  EXPECT_EQ(EditDistance("mass_kg", "mas_kg"), 2);  // one deletion
  // Look-alike and case-only substitutions cost half.
  EXPECT_EQ(EditDistance("CLO", "CL0"), 1);
  EXPECT_EQ(EditDistance("Cl0", "CL0"), 1);
  EXPECT_EQ(EditDistance("CLq", "CL0"), 2);
  EXPECT_EQ(EditDistance("ab", "ba"), 4);  // no transpositions: two substitutions
}

TEST(NearestNames, TheClosestWithinAThirdOfTheLength) {
  const std::vector<std::string> names = {"CL0", "CLq", "CLalpha", "CD0"};
  EXPECT_EQ(NearestNames("CLO", names), (std::vector<std::string>{"CL0"}));
  EXPECT_EQ(NearestNames("CLalfa", names), (std::vector<std::string>{"CLalpha"}));
  EXPECT_TRUE(NearestNames("mass_kg", names).empty());
  EXPECT_TRUE(NearestNames("CL0", names).empty());  // a valid name needs no suggestion
  // Ties are all given, in the candidates' order.
  EXPECT_EQ(NearestNames("CX0", names), (std::vector<std::string>{"CL0", "CD0"}));
}

TEST(DidYouMean, Text) {
  EXPECT_EQ(DidYouMean("CLO", {"CL0", "CLq"}), " (did you mean 'CL0'?)");
  EXPECT_EQ(DidYouMean("CX0", {"CL0", "CD0"}), " (did you mean 'CL0' or 'CD0'?)");
  EXPECT_EQ(DidYouMean("zzz", {"CL0", "CD0"}), "");
}

}  // namespace
}  // namespace aerosens
