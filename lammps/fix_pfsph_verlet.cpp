#include "lammps/fix_pfsph_verlet.hpp"

#include <atom.h>
#include <error.h>
#include <force.h>
#include <update.h>

#include <Eigen/Core>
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
