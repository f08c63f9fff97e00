// A libFuzzer target (the `fuzz` preset): GDRAG_FUZZ_TARGET names its entry in fuzz_targets.hpp.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gdrag::fuzz::GDRAG_FUZZ_TARGET(data, size);
}
