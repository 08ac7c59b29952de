#include "core/common/read_file.h"

#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace aerosens {

std::string ReadFileText(const std::filesystem::path& path) {
  // An ifstream opens a directory and then reads nothing (or throws from underflow).
  if (std::filesystem::is_directory(path)) {
    throw InputError(path.string() + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace aerosens
