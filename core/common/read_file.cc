#include "core/common/read_file.h"

#include <fstream>
#include <iterator>

#include "core/common/error.h"

namespace aerosens {

std::string ReadFileText(const std::filesystem::path& path) {
  // An ifstream opens a directory and then reads nothing (or throws from underflow).
  if (std::filesystem::is_directory(path)) {
    throw InputError(path.string() + ": is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read file");
  // Read into a string of the file's size: one copy of the file in memory (a stringstream grows by
  // doubling and then copies, about three times the file at its peak; results.csv can be 35 MB).
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), size);
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  // A file that grew while read (or a stream without a size, e.g. a pipe): the rest as it comes.
  if (in.good() || size <= 0) {
    in.clear();
    text.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return text;
}

}  // namespace aerosens
