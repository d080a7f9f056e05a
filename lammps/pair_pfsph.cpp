#include "lammps/pair_pfsph.hpp"

#include <atom.h>
#include <comm.h>
#include <error.h>
#include <force.h>
#include <memory.h>
#include <neigh_list.h>
#include <neigh_request.h>
#include <neighbor.h>
#include <update.h>

#include <cmath>
#include <sstream>

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "lammps/setup.hpp"
#include "runs/lammps_export.hpp"

namespace pfsph::lammps {

using namespace LAMMPS_NS;

PairPfsph::PairPfsph(LAMMPS* lmp) : Pair(lmp) {
  comm_forward = 2;  // rho, P
  single_enable = 0;
  restartinfo = 0;
  one_coeff = 1;
  manybody_flag = 1;  // the density pass couples every pair to its neighbours' neighbours
}

PairPfsph::~PairPfsph() {
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairPfsph::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) setflag[i][j] = 0;
}

void PairPfsph::settings(int narg, char** arg) {
  if (narg != 1) error->all(FLERR, "pair_style pfsph takes one argument, the pfsph scene file (pfsph export-lammps)");
  try {
    setup_ = std::make_unique<PairSetup>(make_setup(arg[0]));
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("pair_style pfsph: ") + e.what());
  }
}

void PairPfsph::coeff(int narg, char** arg) {
  if (narg != 2 || std::string(arg[0]) != "*" || std::string(arg[1]) != "*")
    error->all(FLERR, "pair_coeff for pfsph must be '* *' (the scene holds every parameter)");
  if (atom->ntypes != 2)
    error->all(FLERR,
               "pair_style pfsph needs exactly 2 atom types (1 fluid, 2 solid), found " + std::to_string(atom->ntypes));
  if (!allocated) allocate();
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) setflag[i][j] = 1;
}

void PairPfsph::init_style() {
  if (!setup_) error->all(FLERR, "pair_style pfsph: no scene read");
  if (atom->tag_enable == 0) error->all(FLERR, "pair_style pfsph needs atom IDs (the noise is keyed by them)");
  if (!comm->ghost_velocity)
    error->all(FLERR,
               "pair_style pfsph needs 'comm_modify vel yes': the viscous and noise terms read the ghosts' "
               "velocities");
  for (int t = 1; t <= atom->ntypes; ++t) {
    if (std::abs(atom->mass[t] - setup_->run.params.mass) > 1e-15 * setup_->run.params.mass) {
      std::ostringstream m;
      m << "pair_style pfsph: the mass of type " << t << " is " << atom->mass[t] << ", the scene's is "
        << setup_->run.params.mass;
      error->all(FLERR, m.str());
    }
  }
  const int irequest = neighbor->request(this, instance_me);  // a full list: the gather of the reference
  neighbor->requests[irequest]->half = 0;
  neighbor->requests[irequest]->full = 1;
}

double PairPfsph::init_one(int /*i*/, int /*j*/) { return setup_->kernel.h(); }

void PairPfsph::grow(int n) {
  if (static_cast<int>(rho_.size()) < n) {
    rho_.resize(n);
    P_.resize(n);
  }
}

void PairPfsph::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  const PairSetup& s = *setup_;
  const double h = s.kernel.h();
  const double h2 = h * h;
  const double m = s.run.params.mass;
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  const int* type = atom->type;
  const tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  grow(nlocal + atom->nghost);
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  const std::uint64_t step = static_cast<std::uint64_t>(update->ntimestep);
  const model::PairContext ctx =
      run_pair_context(s.run, s.kernel, s.run.params.s_sf, s.run.params.kT, step, update->dt);
  const model::BodyForce body = run_body_force(s.run, s.gravity, static_cast<double>(step) * update->dt);

  // (1) Density, eq. (4), self and solid neighbours included; P from eq. (5).
  const bool solid_density = ctx.wall_pressure == model::WallPressure::summed;
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    if (type[i] != kFluidType && !solid_density) {
      rho_[i] = P_[i] = 0.0;
      continue;
    }
    double rho = m * s.kernel.W(0.0);
    const int* jl = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; ++jj) {
      const int j = jl[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= h2) continue;
      if (r2 == 0.0) {
        std::ostringstream msg;
        msg << "pair_style pfsph: step " << step << ": particles " << tag[i] - 1 << " and " << tag[j] - 1
            << " (pfsph ids) are at the same position: a pair at r = 0 has no direction";
        error->one(FLERR, msg.str());
      }
      rho += m * s.kernel.W(std::sqrt(r2));
    }
    if (type[i] == kFluidType && !s.eos.valid(rho)) {
      std::ostringstream msg;
      msg << "pair_style pfsph: step " << step << ": particle " << tag[i] - 1 << " has density " << rho
          << " outside the equation of state's range " << s.eos.valid_range();
      error->one(FLERR, msg.str());
    }
    rho_[i] = rho;
    P_[i] = s.eos.pressure(rho);
  }
  comm->forward_comm_pair(this);
  // wall_velocity = morris: the wall atoms' depths, a per-atom property (ghost yes) of the exported script
  const double* depth = nullptr;
  if (ctx.wall_velocity == model::WallVelocity::morris) {
    int dflag = 0, dcols = 0;
    const int d = atom->find_custom("depth", dflag, dcols);
    if (d < 0 || dflag != 1 || dcols != 0)
      error->all(FLERR,
                 "pair_style pfsph: wall_velocity = morris needs the per-atom property d_depth (fix "
                 "property/atom d_depth ghost yes, and the data file's Depths section: pfsph export-lammps)");
    depth = atom->dvector[d];
  }

  // (2) Forces, eq. (1): each local fluid atom sums the pair terms of its neighbours within h.
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    if (type[i] != kFluidType) continue;
    const Vec3 xi(x[i][0], x[i][1], x[i][2]);
    const Vec3 vi(v[i][0], v[i][1], v[i][2]);
    const model::PairSide si{vi, rho_[i], P_[i], static_cast<std::uint32_t>(tag[i] - 1)};
    Vec3 acc = Vec3::Zero();
    const int* jl = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; ++jj) {
      const int j = jl[jj] & NEIGHMASK;
      const Vec3 rij(xi[0] - x[j][0], xi[1] - x[j][1], xi[2] - x[j][2]);
      const double r2 = rij.squaredNorm();
      if (r2 >= h2) continue;
      const bool j_solid = type[j] != kFluidType;
      const Vec3 vj(v[j][0], v[j][1], v[j][2]);
      const model::PairSide sj{vj, rho_[j], P_[j], static_cast<std::uint32_t>(tag[j] - 1), depth ? depth[j] : 0.0};
      acc += model::pair_acceleration(s.run.effects, ctx, rij, std::sqrt(r2), si, sj, j_solid);
    }
    acc += model::body_acceleration(s.run.effects, body, xi);
    for (int d = 0; d < 3; ++d) f[i][d] += m * acc[d];
  }

  // Densities for dumps, when the input script declares the per-atom property d_rho.
  int flag = 0, cols = 0;
  const int index = atom->find_custom("rho", flag, cols);
  if (index >= 0 && flag == 1 && cols == 0)
    for (int i = 0; i < nlocal; ++i) atom->dvector[index][i] = rho_[i];
}

int PairPfsph::pack_forward_comm(int n, int* list_, double* buf, int /*pbc_flag*/, int* /*pbc*/) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    buf[k++] = rho_[list_[i]];
    buf[k++] = P_[list_[i]];
  }
  return k;
}

void PairPfsph::unpack_forward_comm(int n, int first, double* buf) {
  grow(first + n);
  int k = 0;
  for (int i = first; i < first + n; ++i) {
    rho_[i] = buf[k++];
    P_[i] = buf[k++];
  }
}

double PairPfsph::memory_usage() { return Pair::memory_usage() + 2.0 * sizeof(double) * rho_.capacity(); }

}  // namespace pfsph::lammps
