// LAMMPS pair style `pfsph`: the PF-SPH model of model.md computed by the project's own pair functions
// (model/pair.hpp, model/eos.hpp, model/body_force.hpp) inside LAMMPS's MPI domain decomposition.
//
//   pair_style pfsph SCENE.toml      the scene's physics (io::load_scene): h, kernel, EOS, s_ff, s_sf, mu,
//                                    kT, noise variant, wall options, effects, gravity, seed
//   pair_coeff * *
//
// Atom types: 1 = fluid, 2 = solid (frozen wall atoms moved only by their prescribed velocity); atom tag
// = pfsph id + 1, so the noise of pair (i, j) is keyed by the same ids and step as in pfsph (model/noise.hpp).
// Needs `atom_style atomic`, `comm_modify vel yes` (the viscous and noise terms read the ghosts'
// velocities) and `newton off` is not required: the force pass gathers over a full neighbour list, as the
// reference backend does, and writes only its own atoms' forces.
//
// compute(): (1) density, eq. (4), of every local fluid atom (and solid, with wall_pressure = summed),
// P from eq. (5); (2) forward communication of rho and P to the ghosts; (3) for each local fluid atom the
// sum of model::pair_acceleration over its neighbours within h plus model::body_acceleration, f = m a.
// With a per-atom property `d_rho` (fix property/atom d_rho) the densities are copied there for dumps.
// Energies and the virial are not tallied (thermo's pressure is not the model's; use pfsph observables).
#pragma once
#include <pair.h>

#include <memory>
#include <string>
#include <vector>

namespace pfsph::lammps {

struct PairSetup;  // the scene's physics (pair_pfsph.cpp)

class PairPfsph : public LAMMPS_NS::Pair {
 public:
  explicit PairPfsph(LAMMPS_NS::LAMMPS* lmp);
  ~PairPfsph() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;
  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;
  double memory_usage() override;

  /// The scene the fix pfsph/verlet reads (dt, lambda, the Mach guard).
  const PairSetup& setup() const { return *setup_; }

 private:
  void allocate();
  void grow(int n);
  std::unique_ptr<PairSetup> setup_;
  std::vector<double> rho_, P_;  ///< per local + ghost atom, this step
};

}  // namespace pfsph::lammps
