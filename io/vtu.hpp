// ParaView-readable particle files: VTK XML UnstructuredGrid (.vtu), binary appended raw data with
// UInt64 block headers, one vertex cell per particle; and the PVD collection that indexes frames by
// time. Static walls are written once and listed beside every frame.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace pfsph::io {

/// Writes the particles whose slot is in `slots` (fields: id, kind, velocity, acceleration,
/// density, pressure; points = positions). `comment` (provenance) goes into an XML comment.
void write_vtu(const std::filesystem::path& path, const ParticleSet& p, const std::vector<std::size_t>& slots,
               const std::string& comment);

struct PvdEntry {
  double time;
  int part;
  std::string file;  ///< relative to the PVD file
};
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

}  // namespace pfsph::io
