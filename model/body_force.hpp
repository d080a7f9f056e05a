// Body forces: the per-particle terms of eq. (1), added to every fluid particle's acceleration after
// the pair sums. Both backends call body_acceleration(); it is the one definition.
//
//   gravity     a = g = |g| (sin alpha, 0, -cos alpha)                     [h/t^2], model.md §8
//   kolmogorov  a_x = A sin(2 pi (z - lo_z) / L_z)                         [h/t^2], docs/model.md §5a
//
// The Kolmogorov forcing drives a fully periodic box into the steady shear flow
// u_x(z) = U sin(2 pi (z - lo_z)/L_z), U = A rho L_z^2 / (4 pi^2 mu) for a Newtonian liquid of
// viscosity mu and mass density rho (the steady Stokes balance mu u'' + rho a = 0 with m = 1 per
// particle, so rho is the number density): a viscometer without walls. Its wavelength is the box's
// L_z, so it needs periodic x and z (checked where the run is assembled).
#pragma once
#include <cmath>
#include <numbers>
#include <string>

#include "model/box.hpp"
#include "model/effects.hpp"
#include "model/vec.hpp"

namespace pfsph::model {

struct BodyForce {
  Vec3 gravity = Vec3::Zero();  ///< used when the effect set has gravity
  double kolmogorov = 0.0;      ///< amplitude A [h/t^2], used when the effect set has kolmogorov
  double z0 = 0.0;              ///< phase origin: the box's lo_z
  double wavenumber = 0.0;      ///< 2 pi / L_z [1/h]

  BodyForce() = default;
  /// Gravity alone (the common case; lets callers pass g where a BodyForce is expected).
  BodyForce(const Vec3& g) : gravity(g) {}  // NOLINT(google-explicit-constructor)
  BodyForce(const Vec3& g, double amplitude, double lo_z, double length_z)
      : gravity(g), kolmogorov(amplitude), z0(lo_z), wavenumber(2.0 * std::numbers::pi / length_z) {}
};

/// The body acceleration of a fluid particle at x: the sum of the enabled body forces. `Effects` is
/// an EffectSet or a StaticEffects<> type (model/effects.hpp); a disabled force is not evaluated.
template <class Effects>
inline Vec3 body_acceleration(const Effects& e, const BodyForce& b, const Vec3& x) {
  Vec3 a = Vec3::Zero();
  if (e.gravity()) a += b.gravity;
  if (e.kolmogorov()) a.x() += b.kolmogorov * std::sin(b.wavenumber * (x.z() - b.z0));
  return a;
}

/// Why the box cannot carry the Kolmogorov forcing (empty: it can, or the effect is off): the
/// forcing is periodic in z with the box's length and drives x, so both axes must be periodic.
inline std::string kolmogorov_box_problem(const EffectSet& e, const Box& box) {
  if (!e.kolmogorov()) return {};
  if (!box.periodic[0] || !box.periodic[2])
    return "'kolmogorov' needs periodic x and z axes (the forcing drives x with the box's L_z as wavelength)";
  return {};
}

/// U = A rho L_z^2 / (4 pi^2 mu): the steady amplitude of u_x for a Newtonian liquid (above).
inline double kolmogorov_amplitude_newtonian(double A, double rho, double length_z, double mu) {
  return A * rho * length_z * length_z / (4.0 * std::numbers::pi * std::numbers::pi * mu);
}

}  // namespace pfsph::model
