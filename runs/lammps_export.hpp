// `pfsph export-lammps SCENE DIR`: a scene as a LAMMPS run of the same model (issue 20), for the program
// pfsph-lammps (lammps/: pair style pfsph, fix pfsph/verlet; docs/cluster.md).
//
// The scene is first opened and initialised as `pfsph run` would (runs::open, Simulation::initialize on
// the optimised backend): everything pfsph refuses at the start is refused here too, with pfsph's message
// (periodic axes shorter than 2 h, effects and their needs, particles at one position, densities outside
// the EOS's range, a dt beyond the stability bound unless integrator.force). DIR then receives
//   scene.toml    the resolved scene (io::resolved_toml): the pair style reads its physics from it, so no
//                 parameter is written twice;
//   data.lammps   the particles: atom tag = pfsph id + 1, type 1 fluid, type 2 solid, positions and
//                 velocities to 17 digits (with wall_velocity = morris, a Depths section: each wall atom's
//                 signed depth behind its plate, core/simulation.hpp wall_depths), the box (periodic axes
//                 p, open axes m: LAMMPS's box follows the particles as pfsph's open axes do), mass per type;
//   in.lammps     the input script: units lj, atom_style atomic, newton off (no ghost force is written, so
//                 no reverse communication), comm_modify vel yes, pair_style pfsph scene.toml, the
//                 neighbour skin (0.1 h, as the optimised backend's), solid-solid pairs excluded (unless
//                 wall_pressure = summed needs the walls' densities), fix pfsph/verlet, the fixed dt, thermo
//                 with the fluid's kinetic temperature, the run's steps (pfsph's own stopping rule), and a
//                 final dump (final.dump: id type x y z vx vy vz fx fy fz rho, 17 digits, sorted by id).
// What LAMMPS cannot run as pfsph does is refused by name (lammps_export_problems).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/run_config.hpp"
#include "core/simulation.hpp"
#include "io/scene.hpp"

namespace pfsph::runs {

/// Why `run` cannot be run by pfsph-lammps as pfsph runs it, one sentence each naming the key (empty: it
/// can): schedules, settling, an adaptive dt, lambda other than 1/2, wall_repulsion = plane. The pair style
/// checks the same list when it reads the scene.
std::vector<std::string> lammps_export_problems(const RunConfig& run);

/// Throws std::invalid_argument naming every problem of lammps_export_problems.
void check_lammps_export(const RunConfig& run, const std::string& what);

/// Writes DIR/scene.toml, DIR/data.lammps and DIR/in.lammps for the scene; each file atomically, DIR
/// created, then DIR/export.toml (each file's digest and the resolved scene). The folder is treated as
/// pfsph run treats its output folder: held by a lock (DIR/export.lock; a second export into it is
/// refused), and files pfsph did not write there, files changed since it wrote them (a user's edited
/// in.lammps) and another scene's export are refused unless `force`; other files are left alone.
/// `threads`: the optimised backend's threads for pfsph's start-up checks (0: OMP_NUM_THREADS, else every
/// core). Returns the number of steps written into in.lammps: the scene's run.steps, or the steps after
/// which pfsph's Simulation::done_at stops a run of run.end_time (its summed clock). Throws
/// (std::invalid_argument) before writing anything when the scene cannot be carried over or pfsph would
/// refuse it. `log` receives the scene's warnings.
std::uint64_t export_lammps(io::Scene scene, const std::filesystem::path& dir,
                            const std::function<void(const std::string&)>& log = {}, bool force = false,
                            int threads = 0);

/// Most steps an exported run may have: LAMMPS's run command takes at most 2^31 - 1.
inline constexpr std::uint64_t kMaxLammpsSteps = 2147483647ull;

/// The steps of the exported run: run.steps, or with run.end_time the steps after which `done_at`
/// (Simulation::done_at, pfsph's stopping rule) stops a run on pfsph's summed clock at the fixed dt. Refused
/// (std::invalid_argument naming the key) beyond kMaxLammpsSteps, from the closed form ceil(end_time / dt)
/// before the clock is summed.
std::uint64_t lammps_steps(const RunConfig& run, const std::function<bool(const RunState&)>& done_at);

}  // namespace pfsph::runs
