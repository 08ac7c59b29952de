// Files of the sweep tests: the scratch directory of one test process (<tmp>/<prefix><pid>, removed
// with everything in it when the process exits, so that test runs leave nothing behind), and
// results.csv read for comparison without its wall_ms column (the only one that depends on timing).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "sweeps/result_store.h"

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

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every record of a results.csv with its fields joined by '|', the wall_ms column (found by name in
// the header) left out.
inline std::string WithoutWallMs(const std::filesystem::path& results) {
  std::istringstream in(ReadFile(results));
  std::string line, out;
  std::vector<std::string> fields;
  std::size_t wall = 0;
  bool header = true;
  while (std::getline(in, line)) {
    EXPECT_TRUE(SplitCsvLine(line, &fields)) << line;
    if (header) {
      while (wall < fields.size() && fields[wall] != "wall_ms") ++wall;
      EXPECT_LT(wall, fields.size()) << results << " has no wall_ms column";
      header = false;
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i != wall) out += fields[i] + "|";
    }
    out += "\n";
  }
  return out;
}

}  // namespace aerosens::sweeps::testing
