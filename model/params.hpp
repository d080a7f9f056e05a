// The resolved physical parameters of a run (model.md §13 gives the defaults). Units are model units:
// length h, mass m (particle mass 1), model time (see docs/units.md for what they mean in SI).
#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/effects.hpp"
#include "model/eos.hpp"
#include "model/interaction.hpp"
#include "model/kernel.hpp"
#include "model/vec.hpp"

namespace pfsph::model {

enum class NoiseVariant { consistent, paper };

inline NoiseVariant parse_noise_variant(const std::string& s) {
  if (s == "consistent") return NoiseVariant::consistent;
  if (s == "paper") return NoiseVariant::paper;
  throw std::invalid_argument("unknown noise variant '" + s + "' (expected 'consistent' or 'paper')");
}
inline const char* to_string(NoiseVariant v) { return v == NoiseVariant::consistent ? "consistent" : "paper"; }

/// How a wall particle enters the pressure term of a fluid-solid pair (model.md §8).
///  mirror:       P_j/rho_j^2 := P_i/rho_i^2 (the specification's default: the wall pushes back with
///                the fluid's own pressure, twice the gradient of the fluid's internal energy);
///  conservative: P_j/rho_j^2 := 0, i.e. exactly minus the gradient of sum_i m u(rho_i) with the
///                walls counted in rho_i: fluid-wall pressure forces then conserve energy;
///  summed:       the wall particle has its own density, the kernel sum over its fluid and solid
///                neighbours (eq. 4), and pressure P_j = P(rho_j) from the EOS: the pair term is the
///                ordinary symmetric one, the gradient of sum over fluid AND wall particles of
///                m u(rho): energy-conserving with the wall's internal energy counted, and a wall
///                that pushes back where fluid crowds into it.
enum class WallPressure { mirror, conservative, summed };

inline WallPressure parse_wall_pressure(const std::string& s) {
  if (s == "mirror") return WallPressure::mirror;
  if (s == "conservative") return WallPressure::conservative;
  if (s == "summed") return WallPressure::summed;
  throw std::invalid_argument("unknown wall pressure '" + s + "' (expected 'mirror', 'conservative' or 'summed')");
}
inline const char* to_string(WallPressure w) {
  return w == WallPressure::mirror ? "mirror" : w == WallPressure::conservative ? "conservative" : "summed";
}

/// What a wall particle's velocity is in the viscous (and noise) term of a fluid-wall pair (model.md §8;
/// docs/paper-departures.md E7):
///  wall:     v_j = the wall's velocity (model.md §8, the default).
///  mirrored: v_j = 2 v_wall - v_i, the fluid particle's velocity reflected about the wall's, as if the
///            wall were filled with fluid in antisymmetric motion (the no-slip mirror of Adami et al.,
///            2012, with the fluid particle's own velocity): the fluid-wall friction doubles. The
///            noise on fluid-wall pairs grows by sqrt(2) with it, so the pair still satisfies the
///            fluctuation-dissipation balance. Measured (docs/manufactured.md, poiseuille and couette):
///            with `wall` the fluid slips, the no-slip plane lies inside the wall.
enum class WallVelocity { wall, mirrored };

inline WallVelocity parse_wall_velocity(const std::string& s) {
  if (s == "wall") return WallVelocity::wall;
  if (s == "mirrored") return WallVelocity::mirrored;
  throw std::invalid_argument("unknown wall velocity '" + s + "' (expected 'wall' or 'mirrored')");
}
inline const char* to_string(WallVelocity w) { return w == WallVelocity::wall ? "wall" : "mirrored"; }
/// The factor on the fluid-wall friction (v_i - v_j = beta (v_i - v_wall)).
inline double wall_friction(WallVelocity w) { return w == WallVelocity::wall ? 1.0 : 2.0; }

struct ModelParams {
  double h = 1.0;     ///< kernel support (fixed at 1 in this model, §1)
  double mass = 1.0;  ///< particle mass (1; operator tests scale it as n0 dx^3)
  double n0 = 39.2;   ///< reference density, mass/h^3 (number density n0/mass)
  KernelConstant kernel_constant = KernelConstant::exact;
  EosParams eos;  ///< eos.rho0 is resolved by resolve_rho0() unless rho0_explicit
  bool rho0_explicit = false;
  double s_ff = 0.18;      ///< fluid-fluid interaction strength (eq. 3)
  double s_sf = 0.0;       ///< fluid-solid interaction strength (eq. 3)
  double mu = 0.1;         ///< dynamic viscosity (eq. 2), mass/(h time)
  double g = 0.0;          ///< gravity magnitude, h/time^2
  double alpha_deg = 0.0;  ///< plate inclination against the horizontal, degrees (§8)
  NoiseVariant noise = NoiseVariant::consistent;
  double kT = 0.0;         ///< thermal energy kT* of the noise (eq. 16), mass h^2/time^2
  InteractionShape shape;  ///< A, h1, B, h2 of eq. (3)
  WallPressure wall_pressure = WallPressure::mirror;
  WallVelocity wall_velocity = WallVelocity::wall;
};

/// g = |g| (sin a, 0, -cos a): the plate stays in the x-y plane and gravity turns (+x is downhill).
inline Vec3 gravity_vector(double g, double alpha_deg) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  return Vec3(g * std::sin(a), 0.0, -g * std::cos(a));
}

/// Noise balances the viscous friction (model.md §7): it needs the viscosity effect and mu > 0.
/// Returns what is wrong, or an empty string.
inline std::string noise_viscosity_problem(const EffectSet& e, double mu) {
  if (!e.noise()) return "";
  if (!e.viscosity()) return "'noise' needs 'viscosity' (the random force balances the viscous friction, model.md §7)";
  if (!(mu > 0.0)) return "'noise' needs a viscosity > 0 (the random force balances the viscous friction, model.md §7)";
  return "";
}

/// rho0 of model.md §4: with cohesion, the liquid settles with its cohesive (negative) pair pressure
/// balanced by the EOS: rho0 = n0 + P_pair(n0/m) s_ff / c0^2 (P_pair ~ -8.05 at n = 39.2).
inline double default_rho0(const ModelParams& p, const EffectSet& e) {
  if (!e.cohesion()) return p.n0;
  // The van der Waals option uses the same rho0 as the linear law (its rho_s is derived from rho0).
  return p.n0 + pair_pressure_coefficient(p.n0 / p.mass, p.shape) * p.s_ff / p.eos.c0_sq;
}

}  // namespace pfsph::model
