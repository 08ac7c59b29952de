// Writes a file atomically: content goes to a temporary file in the same directory, which is renamed
// over the target only when Commit() is called. If the writer is destroyed without Commit() (an
// exception, an early return), the temporary file is removed and the target is left untouched, so a
// partial result never looks complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace aerosens {

class AtomicFile {
 public:
  // Opens "<path>.tmp.<pid>" for writing. Throws JobError (an environment failure, exit code 1)
  // if the directory does not exist or is not writable.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, checks the stream for errors (a full disk shows here) and renames onto the target.
  // JobError when that fails; the target is then left as it was.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Convenience: writes the whole string atomically.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace aerosens
