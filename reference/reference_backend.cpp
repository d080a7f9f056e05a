#include "reference/reference_backend.hpp"

#include <sstream>
#include <stdexcept>

namespace pfsph {

void ReferenceBackend::compute(const ForceInput& in, ForceOutput& out) {
  const std::size_t n = in.x.size();
  const double h = in.pair.kernel.h();
  const double h2 = h * h;
  const double m = in.pair.mass;
  check_wall_input(in);
  out.resize(n);

  // Density, eq. (4): rho_i = sum_j m W(r_ij), self and solid neighbours included. Wall particles
  // get one too when the wall pressure is summed from their own neighbours (model/pair_options.hpp, WallPressure).
  const bool solid_density = in.pair.wall_pressure == model::WallPressure::summed;
  for (std::size_t i = 0; i < n; ++i) {
    if (in.kind[i] != Kind::fluid && !solid_density) {
      out.rho[i] = out.P[i] = 0.0;
      continue;
    }
    double rho = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3 rij = in.box.displacement(in.x[i], in.x[j]);
      const double r2 = rij.squaredNorm();
      if (r2 >= h2) continue;
      if (r2 == 0.0 && j != i) {
        std::ostringstream msg;
        msg << "particles " << in.id[i] << " and " << in.id[j] << " are at the same position (" << in.x[i].transpose()
            << "): a pair at r = 0 has no direction";
        throw std::runtime_error(msg.str());
      }
      rho += m * in.pair.kernel.W(std::sqrt(r2));
    }
    out.rho[i] = rho;
    out.P[i] = in.eos.pressure(rho);  // eq. (5)
  }

  // Forces, eq. (1): each fluid i sums the pair terms over every j != i with r < h.
  for (std::size_t i = 0; i < n; ++i) {
    if (in.kind[i] != Kind::fluid) continue;
    const model::PairSide si{in.v[i], out.rho[i], out.P[i], in.id[i]};
    Vec3 acc = Vec3::Zero();
    Vec3 vir = Vec3::Zero();
    Vec3 wall = Vec3::Zero();
    double epot = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 rij = in.box.displacement(in.x[i], in.x[j]);
      const double r2 = rij.squaredNorm();
      if (r2 >= h2) continue;
      const double r = std::sqrt(r2);
      const bool j_solid = in.kind[j] != Kind::fluid;
      const double depth = in.wall_depth.empty() ? 0.0 : in.wall_depth[j];  // wall_velocity = morris
      const model::PairSide sj{in.v[j], out.rho[j], out.P[j], in.id[j], depth};
      const Vec3 aij = model::pair_acceleration(in.effects, in.pair, rij, r, si, sj, j_solid);
      acc += aij;
      if (j_solid) wall += aij;
      vir += rij.cwiseProduct(m * aij);
      // A fluid-fluid pair is visited from both sides: each keeps half of its energy.
      epot += (j_solid ? 1.0 : 0.5) * model::pair_potential(in.effects, in.pair, r, j_solid);
      ++out.pairs;
      out.solid_pairs += j_solid;
    }
    acc += model::body_acceleration(in.effects, in.body, in.x[i]);
    out.a[i] = acc;
    out.virial[i] = vir;
    out.epot[i] = epot;
    out.a_wall[i] = wall;
  }
  out.has_diagnostics = true;  // the reference always computes them
}

}  // namespace pfsph
