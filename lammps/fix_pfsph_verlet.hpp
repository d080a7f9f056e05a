// LAMMPS fix `pfsph/verlet`: pfsph's integrator (model.md §9, core/verlet.hpp) on LAMMPS atoms.
//
//   fix ID all pfsph/verlet
//
// initial_integrate: fluid atoms v_half = v + dt/2 a, x += dt v_half (core/verlet.hpp verlet_kick_drift);
//                    wall atoms x += dt v (verlet_drift_rigid). With lambda = 1/2 (the only value carried
//                    over, runs/lammps_export.hpp) the predicted velocity v~ = v + dt/2 a equals v_half, so
//                    the force pass that follows reads v~ in atom->v, for local atoms and (comm_modify vel
//                    yes) ghosts alike.
// final_integrate:   fluid atoms v = v_half + dt/2 a (verlet_kick).
// end_of_step:       pfsph's guards on this rank's atoms: the run stops with a non-finite position or velocity,
//                    or a fluid speed beyond run.mach_limit times the sound speed (core/simulation.hpp
//                    run_sound_speed), naming the particle (pfsph id) and the step; run.mach_warning warns
//                    once. The density guard is the pair style's. Not carried over: pfsph's guard against
//                    fluid inside a wall (it needs the plates' regions; docs/cluster.md).
// Needs pair_style pfsph (its scene gives dt and lambda; `timestep` must equal the scene's dt).
#pragma once
#include <fix.h>

namespace pfsph::lammps {

class FixPfsphVerlet : public LAMMPS_NS::Fix {
 public:
  FixPfsphVerlet(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  void initial_integrate(int vflag) override;
  void final_integrate() override;
  void end_of_step() override;

 private:
  double dt_ = 0.0;
  double lambda_ = 0.5;
  double sound_speed_ = 1.0, mach_limit_ = 1.0, mach_warning_ = 0.1;
  bool warned_ = false;
};

}  // namespace pfsph::lammps
