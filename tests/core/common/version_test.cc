// The generated version macros (core/common/version_number.h) agree with the linked library.
#include "core/common/version.h"

#include <gtest/gtest.h>

#include <string>

namespace aerosens {
namespace {

TEST(Version, MacrosMatchTheLibrary) {
  EXPECT_EQ(std::string(AEROSENS_VERSION_STRING), Version());
  const std::string composed = std::to_string(AEROSENS_VERSION_MAJOR) + "." +
                               std::to_string(AEROSENS_VERSION_MINOR) + "." +
                               std::to_string(AEROSENS_VERSION_PATCH);
  EXPECT_EQ(composed, Version());
}

TEST(Version, GitRevisionIsNotEmpty) { EXPECT_NE(std::string(GitRevision()), ""); }

}  // namespace
}  // namespace aerosens
