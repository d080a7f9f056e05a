// libFuzzer driver (clang -fsanitize=fuzzer): one executable per target, chosen at compile time by
// PFSPH_FUZZ_TARGET (scene, csv, checkpoint). Built and run by scripts/fuzz; see fuzz/README.md.
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pfsph::fuzz::PFSPH_FUZZ_TARGET(data, size);  // refusals are fine; crashes and sanitizer reports are not
  return 0;
}
