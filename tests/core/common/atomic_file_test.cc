// Tests of core/common/atomic_file.h (the target changes only on Commit, no temporary file is left
// behind, an unwritable place is a JobError) and of ExitCodeOf in core/common/error.h.
#include "core/common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/common/error.h"

namespace aerosens {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerosens_atomic_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Every file name in the directory.
  std::string Listing() const {
    std::string names;
    for (const auto& e : fs::directory_iterator(dir_)) names += e.path().filename().string() + ";";
    return names;
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, CommitReplacesTheTargetAndLeavesNoTemporaryFile) {
  const fs::path target = dir_ / "out.csv";
  WriteFileAtomically(target, "old\n");
  {
    AtomicFile f(target);
    f.stream() << "new,1\n";
    // Before the commit the target still holds the old content.
    EXPECT_EQ(Read(target), "old\n");
    f.Commit();
  }
  EXPECT_EQ(Read(target), "new,1\n");
  EXPECT_EQ(Listing(), "out.csv;");
}

TEST_F(AtomicFileTest, WithoutCommitTheTargetIsUntouchedAndTheTemporaryFileRemoved) {
  const fs::path target = dir_ / "study.json";
  WriteFileAtomically(target, "complete");
  try {
    AtomicFile f(target);
    f.stream() << "partial";
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Read(target), "complete");
  EXPECT_EQ(Listing(), "study.json;");
  // A new target never written completely does not appear at all.
  {
    AtomicFile f(dir_ / "never.csv");
    f.stream() << "x";
  }
  EXPECT_FALSE(fs::exists(dir_ / "never.csv"));
  EXPECT_EQ(Listing(), "study.json;");
}

TEST_F(AtomicFileTest, MissingDirectoryIsAJobErrorNamingThePath) {
  // An environment failure (exit code 1), the same in every command.
  const fs::path target = dir_ / "no_such_dir" / "out.csv";
  try {
    AtomicFile f(target);
    FAIL() << "no error";
  } catch (const JobError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

TEST_F(AtomicFileTest, AFailedWriteLeavesTheTargetAsItWasAndSaysSo) {
  // A directory where the file goes: the rename fails (also as root), the target stays.
  const fs::path target = dir_ / "summary.csv";
  fs::create_directory(target);
  try {
    WriteFileAtomically(target, "text");
    FAIL() << "no error";
  } catch (const JobError& e) {
    EXPECT_NE(std::string(e.what()).find("left as it was"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(Listing(), "summary.csv;");
}

TEST(ExitCodeOf, InputErrorIsTwoEverythingElseIsOne) {
  auto code = [](auto thrown) {
    try {
      throw thrown;
    } catch (...) {
      return ExitCodeOf(std::current_exception());
    }
  };
  EXPECT_EQ(code(InputError("bad key")), 2);
  EXPECT_EQ(code(InputError("bad key")), kExitBadInput);
  EXPECT_EQ(code(JobError("solver failed")), 1);
  EXPECT_EQ(code(std::runtime_error("other")), 1);
  EXPECT_EQ(code(42), 1);
}

}  // namespace
}  // namespace aerosens
