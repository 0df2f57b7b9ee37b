// The libFuzzer entry points of one target; BESTPICK_FUZZ_TARGET and BESTPICK_FUZZ_EXTENSION come from targets.txt.
#include <cstddef>
#include <cstdint>

#include "fuzz_loaders.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  bestpick::fuzz::Initialize(BESTPICK_FUZZ_TARGET);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bestpick::fuzz::CheckLoader(BESTPICK_FUZZ_TARGET, BESTPICK_FUZZ_EXTENSION, data, size);
  return 0;
}
