// pfsph-lammps: LAMMPS (Debian's liblammps) with the pfsph model's pair style and integrator fix
// registered before the input is read. The Debian library has no PLUGIN package, so the styles are
// inserted into LAMMPS's own style maps (force->pair_map, modify->fix_map), as LAMMPS's style_*.h
// registration does for built-in styles.
//
//   pfsph-lammps -in in.lammps [any LAMMPS command-line option]
//   mpirun -np N pfsph-lammps -in in.lammps
#include <force.h>
#include <input.h>
#include <lammps.h>
#include <modify.h>
#include <mpi.h>

#include <cstdio>
#include <exception>

#include "lammps/fix_pfsph_verlet.hpp"
#include "lammps/pair_pfsph.hpp"

namespace {

LAMMPS_NS::Pair* make_pair(LAMMPS_NS::LAMMPS* lmp) { return new pfsph::lammps::PairPfsph(lmp); }
LAMMPS_NS::Fix* make_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new pfsph::lammps::FixPfsphVerlet(lmp, narg, arg);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rc = 0;
  try {
    auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    (*lmp->force->pair_map)["pfsph"] = &make_pair;
    (*lmp->modify->fix_map)["pfsph/verlet"] = &make_fix;
    lmp->input->file();
    delete lmp;
  } catch (const std::exception& e) {  // LAMMPS reports its own errors and stops; this is anything else
    std::fprintf(stderr, "pfsph-lammps: %s\n", e.what());
    rc = 1;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return rc;
}
