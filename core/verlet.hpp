// The time integrator's per-particle updates (model.md §9), written once: Simulation::step applies them,
// and so does the LAMMPS fix pfsph/verlet (lammps/), so that both codes integrate the same equations.
//
//   kick + drift:  v_half = v + dt/2 a;  x += dt v_half;  v~ = v + lambda dt a   (fluid)
//                  x += dt v,  v~ = v                                             (solid: prescribed velocity)
//   forces at (x, v~), then
//   kick:          v = v_half + dt/2 a
#pragma once
#include "model/vec.hpp"

namespace pfsph {

/// The first half of a step for a fluid particle: v becomes v_half, x moves by dt v_half; returns v~.
inline Vec3 verlet_kick_drift(Vec3& x, Vec3& v, const Vec3& a, double dt, double lambda) {
  const Vec3 v_half = v + 0.5 * dt * a;
  const Vec3 v_pred = v + lambda * dt * a;
  v = v_half;
  x += dt * v;
  return v_pred;
}

/// A wall particle moves rigidly with its prescribed velocity.
inline void verlet_drift_rigid(Vec3& x, const Vec3& v, double dt) { x += dt * v; }

/// The second half: v = v_half + dt/2 a(x, v~).
inline void verlet_kick(Vec3& v, const Vec3& a, double dt) { v += 0.5 * dt * a; }

}  // namespace pfsph
