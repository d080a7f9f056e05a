// Stability bounds of the explicit integrator (model.md §9), with h_M = h/3:
//   sound:         dt <= 0.25 h_M / c           (c^2 = dP/drho, largest over the fluid's densities)
//   viscous:       dt <= 0.125 h_M^2 rho / mu   (rho: the smallest fluid density)
//   acceleration:  dt <= 0.25 sqrt(h_M / |a|_max)
//   wall:          dt <= 0.25 / sqrt(K/m)       (wall_repulsion = plane: the backstop's harmonic stiffness,
//                                              model/body_force.hpp; absent otherwise)
// They are conservative for this model (the default bulk is stable to about 0.7; the sound bound is
// 0.083 for c0^2 = 1).
#pragma once
#include <limits>
#include <string>

namespace pfsph {

struct DtBounds {
  double sound = std::numeric_limits<double>::infinity();
  double viscous = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  double wall = std::numeric_limits<double>::infinity();
  double c = 0.0, rho_min = 0.0, a_max = 0.0, mu = 0.0, wall_k = 0.0;  ///< the inputs, for messages

  double min() const;
  /// Name and formula of the smallest bound, e.g. "sound-speed bound 0.25 h_M/c = 0.0833 (c = 1)".
  std::string limiting() const;
  std::string describe() const;  ///< all of them, one line
};

/// h: kernel support; c_sq: largest dP/drho; rho_min: smallest fluid density; mu: viscosity (0: none);
/// a_max: largest fluid acceleration; wall_k: the plates' backstop stiffness K/m (0: none).
DtBounds compute_dt_bounds(double h, double c_sq, double rho_min, double mu, double a_max, double wall_k = 0.0);

}  // namespace pfsph
