// What pfsph-lammps reads from a pfsph scene: the run's physics, built by the same functions pfsph's
// Simulation uses (core/simulation.hpp run_eos, run_kernel, run_pair_context, run_body_force).
#pragma once
#include <string>

#include "core/run_config.hpp"
#include "io/scene.hpp"
#include "model/eos.hpp"
#include "model/kernel.hpp"
#include "model/vec.hpp"

namespace pfsph::lammps {

inline constexpr int kFluidType = 1;  ///< atom type of fluid particles (pfsph export-lammps)
inline constexpr int kSolidType = 2;  ///< atom type of wall particles

struct PairSetup {
  RunConfig run;
  model::QuinticKernel kernel;
  model::Eos eos;
  Vec3 gravity = Vec3::Zero();  ///< the scene's g and alpha (schedules are refused)
};

/// Reads the scene file (io::load_scene) and refuses what LAMMPS cannot run as pfsph does
/// (runs::lammps_export_problems); throws std::exception naming the problem.
PairSetup make_setup(const std::string& scene_file);
/// The same for a scene already read (`what` names it in a refusal).
PairSetup make_setup(const io::Scene& scene, const std::string& what);

}  // namespace pfsph::lammps
