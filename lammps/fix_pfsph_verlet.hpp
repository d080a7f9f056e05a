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
// setup:             LAMMPS starts every `run` (and a run after read_restart) with a force pass of its own,
//                    which reads the full-step velocity v where pfsph's force of that step read v~ (issue 33:
//                    `run 20` + `run 20` drifted by 5.8e-7 h). The fix keeps each atom's force of the last
//                    step it integrated (with that step's number; it moves with the atom and is written into
//                    restart files) and puts it back after that pass, so a run continued across `run`
//                    commands or write_restart/read_restart goes on as one run. An atom without the force of
//                    the current step (a changed step number, a new atom) keeps LAMMPS's force, and the fix
//                    warns once that the run departs from pfsph's there.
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
  void setup(int vflag) override;
  ~FixPfsphVerlet() override;

  // the kept forces: per atom fx, fy, fz and the step they belong to, moved with the atom and restarted
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int i) override;
  int maxsize_restart() override;
  double memory_usage() override;

 private:
  static constexpr int kKept = 4;  ///< fx, fy, fz, step
  double** kept_ = nullptr;
  int kept_nmax_ = 0;
  double dt_ = 0.0;
  double lambda_ = 0.5;
  double sound_speed_ = 1.0, mach_limit_ = 1.0, mach_warning_ = 0.1;
  bool warned_ = false;
};

}  // namespace pfsph::lammps
