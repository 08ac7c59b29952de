// HostName (core/common/host_name.h): the machine's name as gethostname() reports it.
#include "core/common/host_name.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace aerosens {
namespace {

TEST(HostName, IsTheNameGethostnameReports) {
  char buf[256] = {};
  ASSERT_EQ(::gethostname(buf, sizeof(buf) - 1), 0);
  const std::string name = HostName();
  EXPECT_FALSE(name.empty());
  EXPECT_EQ(name, std::string(buf));
}

}  // namespace
}  // namespace aerosens
