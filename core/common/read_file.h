// Reads a whole file into a string (binary, unchanged). Throws InputError naming the path when the
// file cannot be opened.
#pragma once

#include <filesystem>
#include <string>

namespace aerosens {

std::string ReadFileText(const std::filesystem::path& path);

}  // namespace aerosens
