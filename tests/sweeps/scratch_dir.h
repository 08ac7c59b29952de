// The scratch directory of one sweep test process: <tmp>/<prefix><pid>, removed (with everything
// in it) when the process exits, so that test runs leave nothing behind in the temporary directory.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace aerosens::sweeps::testing {

class ScratchRoot {
 public:
  explicit ScratchRoot(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
  ~ScratchRoot() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchRoot(const ScratchRoot&) = delete;
  ScratchRoot& operator=(const ScratchRoot&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// <tmp>/<prefix><pid>/<name>, emptied; its parent exists.
inline std::filesystem::path ScratchPath(const std::string& prefix, const std::string& name) {
  static const ScratchRoot root(prefix);
  const std::filesystem::path dir = root.path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(root.path());
  return dir;
}

}  // namespace aerosens::sweeps::testing
