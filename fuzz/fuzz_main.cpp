// libFuzzer driver (clang -fsanitize=fuzzer): one executable per target, chosen at compile time by
// PFSPH_FUZZ_TARGET (scene, scene_set, restart, csv, checkpoint, sweep, lammps_export, lammps_input). Built and run by
// scripts/fuzz; see fuzz/README.md.
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // refusals are fine; crashes, sanitizer reports and refusals without a message are not
  const auto o = pfsph::fuzz::PFSPH_FUZZ_TARGET(data, size);
  if (o.empty_message || !o.bug.empty()) __builtin_trap();
  return 0;
}
