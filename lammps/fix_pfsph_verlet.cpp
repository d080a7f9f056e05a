#include "lammps/fix_pfsph_verlet.hpp"

#include <atom.h>
#include <error.h>
#include <force.h>
#include <memory.h>
#include <update.h>

#include <mpi.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/simulation.hpp"
#include "core/verlet.hpp"
#include "lammps/pair_pfsph.hpp"
#include "lammps/setup.hpp"

namespace pfsph::lammps {

using namespace LAMMPS_NS;

FixPfsphVerlet::FixPfsphVerlet(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, "fix pfsph/verlet takes no arguments: fix ID all pfsph/verlet");
  time_integrate = 1;
  restart_peratom = 1;
  maxexchange = kKept;
  FixPfsphVerlet::grow_arrays(atom->nmax);
  atom->add_callback(LAMMPS_NS::Atom::GROW);
  atom->add_callback(LAMMPS_NS::Atom::RESTART);
}

FixPfsphVerlet::~FixPfsphVerlet() {
  atom->delete_callback(id, LAMMPS_NS::Atom::GROW);
  atom->delete_callback(id, LAMMPS_NS::Atom::RESTART);
  memory->destroy(kept_);
}

void FixPfsphVerlet::grow_arrays(int nmax) {
  memory->grow(kept_, nmax, kKept, "pfsph/verlet:kept");
  for (int i = std::min(kept_nmax_, nmax); i < nmax; ++i) set_arrays(i);
  kept_nmax_ = nmax;
}

void FixPfsphVerlet::set_arrays(int i) {
  for (int k = 0; k < kKept; ++k) kept_[i][k] = k == 3 ? -1.0 : 0.0;  // no step: no kept force
}

void FixPfsphVerlet::copy_arrays(int i, int j, int /*delflag*/) {
  for (int k = 0; k < kKept; ++k) kept_[j][k] = kept_[i][k];
}

int FixPfsphVerlet::pack_exchange(int i, double* buf) {
  for (int k = 0; k < kKept; ++k) buf[k] = kept_[i][k];
  return kKept;
}

int FixPfsphVerlet::unpack_exchange(int nlocal, double* buf) {
  for (int k = 0; k < kKept; ++k) kept_[nlocal][k] = buf[k];
  return kKept;
}

int FixPfsphVerlet::pack_restart(int i, double* buf) {
  buf[0] = kKept + 1;  // LAMMPS's layout: each fix's count first (other fixes skip by it)
  for (int k = 0; k < kKept; ++k) buf[k + 1] = kept_[i][k];
  return kKept + 1;
}

void FixPfsphVerlet::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  ++m;
  for (int k = 0; k < kKept; ++k) kept_[nlocal][k] = extra[nlocal][m++];
}

int FixPfsphVerlet::size_restart(int /*i*/) { return kKept + 1; }
int FixPfsphVerlet::maxsize_restart() { return kKept + 1; }
double FixPfsphVerlet::memory_usage() { return static_cast<double>(atom->nmax) * kKept * sizeof(double); }

void FixPfsphVerlet::setup(int /*vflag*/) {
  // LAMMPS's set-up force pass read v, not v~: the forces the last step computed are put back
  double** f = atom->f;
  const auto step = static_cast<double>(update->ntimestep);
  int missing = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    if (kept_[i][3] == step)
      for (int d = 0; d < 3; ++d) f[i][d] = kept_[i][d];
    else
      ++missing;
  }
  int any = 0;
  MPI_Allreduce(&missing, &any, 1, MPI_INT, MPI_SUM, world);
  // at step 0 no step came before: LAMMPS's pass is pfsph's initial one (v~ = v)
  if (any > 0 && update->ntimestep != 0) {
    std::ostringstream m;
    m << "fix pfsph/verlet: " << any << " atoms have no force of step " << update->ntimestep
      << " kept by this fix (the step number was reset, atoms were added, or the restart file was written "
         "without fix pfsph/verlet): their forces are recomputed from the full-step velocity, and the run departs "
         "from pfsph's";
    error->warning(FLERR, m.str());
  }
}

int FixPfsphVerlet::setmask() {
  return FixConst::INITIAL_INTEGRATE | FixConst::FINAL_INTEGRATE | FixConst::END_OF_STEP;
}

void FixPfsphVerlet::init() {
  auto* pair = dynamic_cast<PairPfsph*>(force->pair);
  if (!pair) error->all(FLERR, "fix pfsph/verlet needs pair_style pfsph");
  const RunConfig& run = pair->setup().run;
  if (update->dt != run.integrator.dt) {
    std::ostringstream m;
    m.precision(17);
    m << "fix pfsph/verlet: timestep " << update->dt << " differs from the scene's integrator.dt " << run.integrator.dt;
    error->all(FLERR, m.str());
  }
  dt_ = update->dt;
  lambda_ = run.integrator.lambda;  // 1/2: the scene check refuses any other
  sound_speed_ = run_sound_speed(pair->setup().eos);
  mach_limit_ = run.mach_limit;
  mach_warning_ = run.mach_warning;
}

void FixPfsphVerlet::initial_integrate(int /*vflag*/) {
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  const int* type = atom->type;
  const int* mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    Vec3 xi(x[i][0], x[i][1], x[i][2]), vi(v[i][0], v[i][1], v[i][2]);
    if (type[i] == kFluidType) {
      const double m = atom->mass[type[i]];
      const Vec3 a(f[i][0] / m, f[i][1] / m, f[i][2] / m);
      verlet_kick_drift(xi, vi, a, dt_, lambda_);  // v~ == v_half at lambda = 1/2
    } else {
      verlet_drift_rigid(xi, vi, dt_);
    }
    for (int d = 0; d < 3; ++d) x[i][d] = xi[d], v[i][d] = vi[d];
  }
}

void FixPfsphVerlet::final_integrate() {
  double** v = atom->v;
  double** f = atom->f;
  const int* type = atom->type;
  const int* mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit) || type[i] != kFluidType) continue;
    const double m = atom->mass[type[i]];
    Vec3 vi(v[i][0], v[i][1], v[i][2]);
    verlet_kick(vi, Vec3(f[i][0] / m, f[i][1] / m, f[i][2] / m), dt_);
    for (int d = 0; d < 3; ++d) v[i][d] = vi[d];
  }
  // this step's forces (computed from v~), kept for the set-up pass of a following run
  const auto step = static_cast<double>(update->ntimestep);
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; ++d) kept_[i][d] = f[i][d];
    kept_[i][3] = step;
  }
}

void FixPfsphVerlet::end_of_step() {
  double** x = atom->x;
  double** v = atom->v;
  const int* type = atom->type;
  double vmax = 0.0;
  int fastest = -1;
  for (int i = 0; i < atom->nlocal; ++i) {
    const bool ok = std::isfinite(x[i][0]) && std::isfinite(x[i][1]) && std::isfinite(x[i][2]) &&
                    std::isfinite(v[i][0]) && std::isfinite(v[i][1]) && std::isfinite(v[i][2]);
    if (!ok) {
      std::ostringstream m;
      m << "fix pfsph/verlet: step " << update->ntimestep << ": particle " << atom->tag[i] - 1
        << " (pfsph id) has a non-finite position or velocity";
      error->one(FLERR, m.str());
    }
    if (type[i] != kFluidType) continue;
    const double s = std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    if (s > vmax) vmax = s, fastest = i;
  }
  // pfsph's Mach guard (run.mach_limit, run.mach_warning): beyond the limit the weakly compressible model
  // is meaningless and the run stops; the warning is given once
  const double mach = vmax / sound_speed_;
  if (mach > mach_limit_) {
    std::ostringstream m;
    m << "fix pfsph/verlet: step " << update->ntimestep << ": particle " << atom->tag[fastest] - 1
      << " (pfsph id) moves at Mach " << mach << ", beyond run.mach_limit = " << mach_limit_;
    error->one(FLERR, m.str());
  }
  if (mach > mach_warning_ && !warned_) {
    warned_ = true;
    std::ostringstream m;
    m << "fix pfsph/verlet: step " << update->ntimestep << ": Mach " << mach
      << " beyond run.mach_warning = " << mach_warning_;
    error->warning(FLERR, m.str());
  }
}

}  // namespace pfsph::lammps
