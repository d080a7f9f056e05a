// `pfsph export-lammps SCENE DIR`: a scene as a LAMMPS run of the same model (issue 20), for the program
// pfsph-lammps (lammps/: pair style pfsph, fix pfsph/verlet).
//
// DIR receives
//   scene.toml    the resolved scene (io::resolved_toml): the pair style reads its physics from it, so no
//                 parameter is written twice;
//   data.lammps   the particles: atom tag = pfsph id + 1, type 1 fluid, type 2 solid, positions and
//                 velocities to 17 digits (with wall_velocity = morris, a Depths section: each wall atom's
//                 signed depth behind its plate, core/simulation.hpp wall_depths), the box (periodic axes p, open axes
//                 m: LAMMPS's box follows the particles as pfsph's open axes do), mass per type;
//   in.lammps     the input script: units lj, atom_style atomic, comm_modify vel yes, newton off (no
//                 ghost force is written, so no reverse communication), pair_style pfsph
//                 scene.toml, the neighbour skin (0.1 h, as the optimised backend's), solid-solid pairs
//                 excluded (unless wall_pressure = summed needs the walls' densities), fix pfsph/verlet,
//                 the fixed dt, thermo with the fluid's kinetic temperature, and a final dump (final.dump:
//                 id type x y z vx vy vz fx fy fz rho, 17 digits, sorted by id).
// What LAMMPS cannot reproduce is refused by name (lammps_export_problems): schedules, settling, an
// adaptive dt, lambda other than 1/2.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/scene.hpp"

namespace pfsph::io {

/// Why `run` cannot be run by pfsph-lammps as pfsph runs it, one sentence each (empty: it can). The pair
/// style and the fix check the same list when they read the scene.
std::vector<std::string> lammps_export_problems(const RunConfig& run);

/// Throws std::invalid_argument naming every problem of lammps_export_problems.
void check_lammps_export(const RunConfig& run, const std::string& what);

/// The number of steps pfsph runs for `run` (its steps, or end_time / dt rounded up).
std::uint64_t lammps_run_steps(const RunConfig& run);

/// Writes DIR/scene.toml, DIR/data.lammps, DIR/in.lammps for the scene (particles built by its
/// generators). Each file is written atomically; DIR is created. Throws (std::invalid_argument) when the
/// scene cannot be carried over.
void export_lammps(Scene& scene, const std::filesystem::path& dir);

}  // namespace pfsph::io
