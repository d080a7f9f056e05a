// pfsph-lammps: LAMMPS (Debian's liblammps) with the pfsph model's pair style and integrator fix
// registered before the input is read. The Debian library has no PLUGIN package, so the styles are
// inserted into LAMMPS's own style maps (force->pair_map, modify->fix_map), as LAMMPS's style_*.h
// registration does for built-in styles.
//
//   pfsph-lammps -in in.lammps [any LAMMPS command-line option]
//   mpirun -np N pfsph-lammps -in in.lammps
// With PFSPH_LAMMPS_MEMORY set, rank 0 prints each rank's peak resident memory at the end.
#include <force.h>
#include <input.h>
#include <lammps.h>
#include <modify.h>
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "lammps/fix_pfsph_verlet.hpp"
#include "lammps/pair_pfsph.hpp"

namespace {

/// Rank 0 prints every rank's peak RSS (scripts/lammps-scaling reads this line).
void report_memory() {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const double mine = pfsph::io::peak_rss_bytes();
  std::vector<double> all(static_cast<std::size_t>(size));
  MPI_Gather(&mine, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank != 0) return;
  std::printf("pfsph-lammps: peak RSS per rank (MiB):");
  for (double b : all) std::printf(" %.1f", b / (1024.0 * 1024.0));
  std::printf("\n");
}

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
    if (std::getenv("PFSPH_LAMMPS_MEMORY")) report_memory();
  } catch (const std::exception& e) {  // LAMMPS reports its own errors and stops; this is anything else
    std::fprintf(stderr, "pfsph-lammps: %s\n", e.what());
    rc = 1;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return rc;
}
