#include "core/common/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/common/error.h"
#include "core/common/host_name.h"

namespace aerosens {
namespace {

// What the holder recorded ("pid 1234 on host node07"), or a fallback when the file is empty (the
// holder is a reader, or has locked but not yet written).
std::string DescribeHolder(int fd) {
  char buf[512] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  std::string pid, host;
  if (n > 0) {
    const std::string text(buf, static_cast<std::size_t>(n));
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(pos, end - pos);
      if (line.rfind("pid=", 0) == 0) pid = line.substr(4);
      if (line.rfind("host=", 0) == 0) host = line.substr(5);
      pos = end + 1;
    }
  }
  if (pid.empty()) return "another process (it recorded no pid: a reader such as aerosens merge)";
  return "pid " + pid + (host.empty() ? std::string() : " on host " + host);
}

}  // namespace

DirectoryLock::DirectoryLock(const std::filesystem::path& dir, Mode mode)
    : DirectoryLock(dir, dir / kFileName, mode) {}

DirectoryLock::DirectoryLock(const std::filesystem::path& dir,
                             const std::filesystem::path& lock_file, Mode mode)
    : dir_(dir), lock_file_(lock_file), mode_(mode) {
  // O_CLOEXEC: a program this process starts (an MPI launcher, a plotting script) must not inherit
  // the lock and keep it after this process has exited.
  fd_ = ::open(lock_file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 && mode_ == Mode::kShared) {
    // A reader of a directory it may not write (a read-only copy of a shard): flock works on a
    // read-only descriptor; without a lock file no sweep of this version is writing there.
    fd_ = ::open(lock_file_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0 && errno == ENOENT && std::filesystem::is_directory(dir_)) return;
  }
  if (fd_ < 0) {
    throw JobError(dir_.string() + ": cannot create the lock file " + lock_file_.string() + ": " +
                   std::strerror(errno));
  }
  const int op = (mode_ == Mode::kExclusive ? LOCK_EX : LOCK_SH) | LOCK_NB;
  int rc;
  do {
    rc = ::flock(fd_, op);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    std::string message;
    if (err == EWOULDBLOCK) {
      message = dir_.string() + " is in use by " + DescribeHolder(fd_) + " (lock file " +
                lock_file_.string() +
                "); wait for that process to finish or stop it, then run again (nothing was "
                "changed)";
    } else {
      message = dir_.string() + ": cannot lock " + lock_file_.string() + ": " + std::strerror(err);
    }
    ::close(fd_);
    fd_ = -1;
    throw InputError(message);
  }
  if (mode_ == Mode::kExclusive) {
    // Best effort: the lock itself is what excludes; the text only names the holder.
    const std::string text = "pid=" + std::to_string(::getpid()) + "\nhost=" + HostName() + "\n";
    if (::ftruncate(fd_, 0) == 0) {
      [[maybe_unused]] const ssize_t n = ::pwrite(fd_, text.data(), text.size(), 0);
    }
  }
}

DirectoryLock::~DirectoryLock() { Release(); }

void DirectoryLock::Release() {
  if (fd_ < 0) return;
  // Clear the holder so that a reader failing against a later holder never names this pid.
  if (mode_ == Mode::kExclusive) {
    [[maybe_unused]] const int rc = ::ftruncate(fd_, 0);
  }
  ::close(fd_);  // drops the lock
  fd_ = -1;
}

void DirectoryLock::RemoveFileAndRelease() {
  if (fd_ < 0) return;
  std::error_code ec;
  std::filesystem::remove(lock_file_, ec);
  Release();
}

}  // namespace aerosens
