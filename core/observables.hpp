// Measurements of a state (model.md §10). Each is tested on synthetic particle sets with a known answer.
#pragma once
#include <span>
#include <vector>

#include "core/backend.hpp"
#include "core/particles.hpp"
#include "model/body_force.hpp"
#include "model/box.hpp"
#include "model/eos.hpp"

namespace pfsph {

/// One row of the time series.
struct Observables {
  double kinetic = 0.0;        ///< sum over fluid of m v^2 / 2
  double internal = 0.0;       ///< sum over fluid (and walls with their own density) of m u(rho) (EOS internal energy)
  double interaction = 0.0;    ///< pair potential of the interaction force, s Phi(r) per pair
  double gravitational = 0.0;  ///< -sum m g . x (unwrapped); 0 without gravity
  double wall = 0.0;           ///< the plates' backstop, sum m (K/m) p^2 / 2 (wall_repulsion = plane; else 0)
  double total = 0.0;          ///< the sum of the five
  Vec3 momentum = Vec3::Zero();
  Vec3 com = Vec3::Zero();  ///< fluid centre of mass (unwrapped positions)
  double front = 0.0;       ///< largest unwrapped fluid coordinate along the downhill direction
  double rho_min = 0.0, rho_max = 0.0;
  double max_speed = 0.0, mach = 0.0;
  std::size_t fluid = 0;
};

/// downhill: unit vector of the plate's downhill direction (x) — the front is measured along it.
Observables measure(const ParticleSet& p, const ForceOutput& f, const model::Box& box, const model::Eos& eos,
                    double mass, const Vec3& gravity, bool gravity_on, double sound_speed,
                    const Vec3& downhill = Vec3::UnitX());

/// Adds the backstop energy of wall_repulsion = plane (model/body_force.hpp plate_potential) over the fluid
/// to o.wall and o.total; nothing without plates in `body`.
void add_plate_energy(Observables& o, const ParticleSet& p, const model::BodyForce& body, double mass);

/// Virial pressure of eq. (7), corrected (model.md §10):
///   P0 = (1/(3V)) [ sum_{i in V} m v_i^2 + 1/2 sum_{i in V} sum_j r_ij . f_ij ],  V = 4/3 pi r_v^3,
/// over fluid particles within r_v of `centre` (unwrapped minimum image through the box).
double virial_pressure(const ParticleSet& p, std::span<const Vec3> virial, const model::Box& box, const Vec3& centre,
                       double r_v, double mass);

/// Equivalent radius of a drop from its particle count: R_eq = (3 N m / (4 pi rho_bulk))^(1/3).
double equivalent_radius(std::size_t n, double mass, double rho_bulk);

}  // namespace pfsph
