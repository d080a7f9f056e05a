// The resolved physical parameters of a run (model.md §13 gives the defaults). Units are model units:
// length h, mass m (particle mass 1), model time (see docs/units.md for what they mean in SI).
#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/body_force.hpp"
#include "model/effects.hpp"
#include "model/eos.hpp"
#include "model/interaction.hpp"
#include "model/kernel.hpp"
#include "model/pair.hpp"
#include "model/vec.hpp"

namespace pfsph::model {

/// Every parameter of a run: the pair terms' (PairParams, model/pair.hpp, with their defaults) and
/// the rest.
struct ModelParams : PairParams {
  double h = 1.0;    ///< kernel support (fixed at 1 in this model, §1)
  double n0 = 39.2;  ///< reference density, mass/h^3 (number density n0/mass)
  KernelConstant kernel_constant = KernelConstant::exact;
  EosParams eos;  ///< eos.rho0 is resolved by resolve_rho0() unless rho0_explicit
  bool rho0_explicit = false;
  double g = 0.0;                                      ///< gravity magnitude, h/time^2
  double alpha_deg = 0.0;                              ///< plate inclination against the horizontal, degrees (§8)
  double kolmogorov_amplitude = 0.0;                   ///< A of the Kolmogorov forcing, h/time^2 (model/body_force.hpp)
  WallRepulsion wall_repulsion = WallRepulsion::none;  ///< the plates' backstop (model/body_force.hpp)
  double wall_repulsion_stiffness = kWallRepulsionStiffness;  ///< its K/m, 1/time^2
};

/// g = |g| (sin a, 0, -cos a): the plate stays in the x-y plane and gravity turns (+x is downhill).
inline Vec3 gravity_vector(double g, double alpha_deg) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  return Vec3(g * std::sin(a), 0.0, -g * std::cos(a));
}

/// rho0 of model.md §4: with cohesion, the liquid settles with its cohesive (negative) pair pressure
/// balanced by the EOS: rho0 = n0 + P_pair(n0/m) s_ff / c0^2 (P_pair ~ -8.05 at n = 39.2).
inline double default_rho0(const ModelParams& p, const EffectSet& e) {
  if (!e.cohesion()) return p.n0;
  // The van der Waals option uses the same rho0 as the linear law (its rho_s is derived from rho0).
  return p.n0 + pair_pressure_coefficient(p.n0 / p.mass, p.shape) * p.s_ff / p.eos.c0_sq;
}

}  // namespace pfsph::model
