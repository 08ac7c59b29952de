// Tests of core/common/directory_lock.h: a second lock on the same directory fails naming the
// directory and the holder's pid, whether it comes from another open of the lock file in this
// process or from another process; the kernel drops the lock when its holder dies (kill -9), and
// shared locks coexist but exclude a writer.
#include "core/common/directory_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/common/error.h"

namespace aerosens {
namespace {

namespace fs = std::filesystem;

class DirectoryLockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("aerosens_directory_lock_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the InputError a second exclusive lock throws, or "" when it succeeds.
  std::string SecondLockError(DirectoryLock::Mode mode = DirectoryLock::Mode::kExclusive) {
    try {
      DirectoryLock second(dir_, mode);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }

  fs::path dir_;
};

TEST_F(DirectoryLockTest, SecondLockInTheSameProcessFailsNamingTheHolder) {
  DirectoryLock first(dir_);
  EXPECT_TRUE(fs::exists(dir_ / ".lock"));
  const std::string error = SecondLockError();
  EXPECT_NE(error.find(dir_.string() + " is in use by pid " + std::to_string(::getpid())),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("on host "), std::string::npos) << error;
}

TEST_F(DirectoryLockTest, ReleasedOnDestructionSoTheNextLockSucceeds) {
  { DirectoryLock first(dir_); }
  EXPECT_EQ(SecondLockError(), "");
  EXPECT_TRUE(fs::exists(dir_ / ".lock"));  // left in place, empty
  EXPECT_EQ(fs::file_size(dir_ / ".lock"), 0u);
}

TEST_F(DirectoryLockTest, LockHeldByAnotherProcessFailsWithItsPidAndIsDroppedWhenItIsKilled) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      DirectoryLock held(dir_);
      const char ok = 1;
      [[maybe_unused]] const ssize_t n = ::write(ready[1], &ok, 1);
      ::pause();  // until killed
    } catch (...) {
    }
    ::_exit(3);
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);
  ::close(ready[0]);
  const std::string error = SecondLockError();
  EXPECT_NE(error.find("is in use by pid " + std::to_string(child)), std::string::npos) << error;
  // A reader is refused too while the writer is alive.
  EXPECT_NE(SecondLockError(DirectoryLock::Mode::kShared).find(std::to_string(child)),
            std::string::npos);

  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  // The lock file is still there with the dead holder's pid, but the lock went with the process.
  EXPECT_EQ(SecondLockError(), "");
}

TEST_F(DirectoryLockTest, SharedLocksCoexistButExcludeAWriter) {
  DirectoryLock reader1(dir_, DirectoryLock::Mode::kShared);
  EXPECT_EQ(SecondLockError(DirectoryLock::Mode::kShared), "");
  const std::string error = SecondLockError(DirectoryLock::Mode::kExclusive);
  EXPECT_NE(error.find(dir_.string() + " is in use by another process"), std::string::npos)
      << error;
}

TEST_F(DirectoryLockTest, LockFileBesideADirectoryIsRemovedOnRequest) {
  const fs::path out = dir_ / "merged";
  const fs::path lock_file = dir_ / ".merged.lock";
  DirectoryLock lock(out, lock_file, DirectoryLock::Mode::kExclusive);
  try {
    DirectoryLock second(out, lock_file, DirectoryLock::Mode::kExclusive);
    ADD_FAILURE() << "second lock succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string() + " is in use by pid"), std::string::npos)
        << e.what();
  }
  lock.RemoveFileAndRelease();
  EXPECT_FALSE(fs::exists(lock_file));
}

TEST_F(DirectoryLockTest, MissingDirectoryIsAJobError) {
  // No lock file can be made there: an environment failure (exit code 1), as for any output.
  EXPECT_THROW(DirectoryLock(dir_ / "no_such_dir"), JobError);
}

}  // namespace
}  // namespace aerosens
