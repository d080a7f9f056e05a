// Checkpoints: everything a restart needs to continue bit for bit (model.md §9): step, time, dt,
// the settling state, the seed (the noise key is (seed, step, ids)), and every particle field in
// storage order, and the positions the backend's neighbour lists were built from (so that a restart
// rebuilds the same lists and sums every pair in the same order). Binary, little-endian, with a magic, a format
// version, the particle count and an FNV-1a checksum over the whole content: a truncated or corrupted file is refused
// with a message. Written atomically, so an interrupted write never replaces a good checkpoint.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/simulation.hpp"

namespace pfsph::io {

struct Checkpoint {
  RunState state;
  std::uint64_t seed = 0;
  std::string scene;              ///< resolved scene text of the run that wrote it (provenance)
  std::vector<Vec3> list_anchor;  ///< the backend's neighbour-list positions (format 2; may be empty)
};

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
/// Throws std::runtime_error naming the file and what is wrong (missing, not a checkpoint, truncated,
/// checksum mismatch, unsupported version).
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace pfsph::io
