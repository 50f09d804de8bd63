// libFuzzer target: hrad::fuzz::SceneParameters (tests/fuzz/fuzz_entries.h). Run with scripts/fuzz scene_parameters.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hrad::fuzz::SceneParameters(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
