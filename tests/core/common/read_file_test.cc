// Tests of core/common/read_file.h: the bytes come back unchanged (binary: NUL, CR LF, no newline
// at the end), and a file that cannot be opened, or a directory, is an InputError naming it.
#include "core/common/read_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"

namespace aerosens {
namespace {

namespace fs = std::filesystem;

TEST(ReadFileText, ReturnsTheBytesUnchanged) {
  const fs::path p =
      fs::temp_directory_path() / ("aerosens_read_file_test_" + std::to_string(::getpid()));
  const std::string bytes = std::string("a,b\r\n1,2\n", 9) + std::string(1, '\0') + "tail";
  {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
  }
  EXPECT_EQ(ReadFileText(p), bytes);
  fs::remove(p);
}

TEST(ReadFileText, MissingFileIsAnInputErrorNamingIt) {
  const fs::path p = fs::temp_directory_path() / "aerosens_no_such_dir" / "results.csv";
  try {
    ReadFileText(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": cannot read file");
  }
}

TEST(ReadFileText, DirectoryIsAnInputErrorNamingIt) {
  // An ifstream opens a directory; reading it then threw "basic_filebuf::underflow" (exit 1).
  const fs::path dir = fs::temp_directory_path();
  try {
    ReadFileText(dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": is a directory, not a file");
  }
}

}  // namespace
}  // namespace aerosens
