// Particle states as CSV (any tool can read them; a CSV state can be read back as a scene's
// particles, [[particles]] type = "csv") and the observables time series.
#pragma once
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace pfsph::io {

struct CsvParticle {
  Kind kind = Kind::fluid;
  bool kind_given = false;
  Vec3 x = Vec3::Zero(), v = Vec3::Zero();
};

/// Reads a particle CSV: a header row naming the columns (x, y, z required; kind, vx, vy, vz
/// optional; other columns such as id, ax, rho, P are ignored), '#' lines are comments.
/// Errors name the file, the line and the column.
std::vector<CsvParticle> read_particles_csv(const std::filesystem::path& file);
std::vector<CsvParticle> parse_particles_csv(std::istream& in, const std::string& name);

/// `text` as one CSV field (RFC 4180): as it is, or in double quotes (a quote doubled) when it holds a
/// comma, a quote, a newline or a carriage return, so that a reader splits the row where it was written.
std::string csv_field(const std::string& text);

/// Writes id, kind, x, y, z, vx, vy, vz, ax, ay, az, rho, P (one row per particle, by id order),
/// after '#' provenance lines.
void write_particles_csv(std::ostream& out, const ParticleSet& p, const std::string& provenance);

}  // namespace pfsph::io
