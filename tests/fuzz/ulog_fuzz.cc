// libFuzzer target for the ULog reader (core/ulog/ulog_reader.h): every input must either parse or
// be refused with an InputError, and every field of what parsed must decode, without any
// out-of-bounds access (built with AddressSanitizer and UndefinedBehaviorSanitizer). Build and run:
// docs/ulog.md.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tests/core/ulog/parse_and_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aerosens::testing_support::ParseAndDecodeEverything(std::vector<std::uint8_t>(data, data + size));
  return 0;
}
