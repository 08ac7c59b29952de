// Parses a ULog byte buffer and decodes every value of what parsed (every field of every sample,
// the info and multi-info values, the parameters); an InputError (a refused file) is swallowed.
// Shared by the reader's robustness test and the libFuzzer target (tests/fuzz): under
// AddressSanitizer it checks that the reader never reads outside its buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/ulog/ulog_reader.h"

namespace aerosens::testing_support {

inline void ParseAndDecodeEverything(const std::vector<std::uint8_t>& bytes) {
  try {
    const UlogFile f = UlogFile::Parse(bytes, "bytes");
    for (const UlogTopic& t : f.topics()) {
      for (const std::string& path : f.FieldPaths(t)) {
        const UlogFieldRef ref = f.ResolveField(t, path);
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (ref.string_size > 0) {
            f.StringValue(t, i, ref);
          } else {
            f.Value(t, i, ref);
          }
        }
      }
    }
    for (const auto& [key, value] : f.info()) value.ToString();
    for (const auto& [key, values] : f.multi_info()) {
      for (const UlogValue& v : values) v.ToString();
    }
    for (const auto& [key, value] : f.parameters()) value.AsNumber();
  } catch (const InputError&) {
  }
}

}  // namespace aerosens::testing_support
