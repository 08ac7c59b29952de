// An advisory lock on a directory that one process writes (a sweep's study directory, a shard
// directory, a merge's output), so that a second aerosens process cannot interleave its rows or
// files with the first one's.
//
// The lock is flock(2) on a lock file, by default DIR/.lock, which records the holder's pid and
// host for the error message. flock locks belong to the open file and the kernel drops them when
// the process dies however it dies (kill -9 included), so a stale lock file never blocks a later
// --resume: only a live holder does. The lock file itself is left in place (removing it would race
// with a process that has just opened it); its content is cleared on release.
#pragma once

#include <filesystem>
#include <string>

namespace aerosens {

class DirectoryLock {
 public:
  // kExclusive for a writer; kShared for a reader that must not read while a writer is at work
  // (several readers may hold it together).
  enum class Mode { kExclusive, kShared };
  // The lock file's name inside a locked directory.
  static constexpr const char* kFileName = ".lock";

  // Locks `dir` (which must exist) through DIR/.lock without waiting. InputError naming `dir` and
  // the holder's pid and host when another process (or another lock in this process) holds it;
  // JobError when the lock file cannot be created (a read-only directory).
  explicit DirectoryLock(const std::filesystem::path& dir, Mode mode = Mode::kExclusive);
  // Locks `dir` through `lock_file` (for a directory that does not exist yet, e.g. a merge output,
  // locked through a file beside it).
  DirectoryLock(const std::filesystem::path& dir, const std::filesystem::path& lock_file,
                Mode mode);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  const std::filesystem::path& lock_file() const { return lock_file_; }
  // Removes the lock file and then releases the lock (for a lock file beside its directory, which
  // would otherwise be left behind). A process that opened the file before the removal and locks it
  // after must re-check what it came to check (merge re-checks that OUT does not exist yet).
  void RemoveFileAndRelease();

 private:
  void Release();
  std::filesystem::path dir_;
  std::filesystem::path lock_file_;
  Mode mode_;
  int fd_ = -1;
};

}  // namespace aerosens
