// The message of the InputError that `f` throws, or "no InputError" when it throws none: tests then
// check that the message names the file, line, key or column.
#pragma once

#include <functional>
#include <string>

#include "core/common/error.h"

namespace aerosens::testing {

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

}  // namespace aerosens::testing
