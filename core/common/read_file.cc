#include "core/common/read_file.h"

#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace aerosens {

std::string ReadFileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace aerosens
