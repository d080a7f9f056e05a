// Body forces: the per-particle terms of eq. (1), added to every fluid particle's acceleration after
// the pair sums. Both backends call body_acceleration(); it is the one definition.
//
//   gravity     a = g = |g| (sin alpha, 0, -cos alpha)                     [h/t^2], model.md §8
//   kolmogorov  a_x = A sin(2 pi (z - lo_z) / L_z)                         [h/t^2], docs/model.md §5a
//
//   plate       a_z = n (K/m) p   for 0 < p <= depth,  p = n (surface - z)  [h/t^2], docs/paper-departures.md E10
//               (physics.wall_repulsion = plane: the wall the fluid cannot enter; below)
//
// The Kolmogorov forcing drives a fully periodic box into the steady shear flow
// u_x(z) = U sin(2 pi (z - lo_z)/L_z), U = A rho L_z^2 / (4 pi^2 mu) for a Newtonian liquid of
// viscosity mu and mass density rho (the steady Stokes balance mu u'' + rho a = 0 with m = 1 per
// particle, so rho is the number density): a viscometer without walls. Its wavelength is the box's
// L_z, so it needs periodic x and z (checked where the run is assembled).
#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/box.hpp"
#include "model/effects.hpp"
#include "model/vec.hpp"

namespace pfsph::model {

/// physics.wall_repulsion (docs/paper-departures.md E10): whether a fluid particle behind a plate's surface
/// (model.md §8) is pushed back out by a force of the plate itself.
///  none:  no such force (the default, model.md §8): the wall holds the fluid by the pair terms alone (the
///         pressure mirror, the interaction force's repulsive core), which leave the hollows between the top
///         layer's particles open: a drop landing unsettled at strong adhesion pushes a particle into one
///         (docs/reports/hard-cases.md, strong-adhesion).
///  plane: a harmonic backstop on the distance behind the surface, the same for every point of the plate,
///         so it has no gaps whatever the wall's lattice (coarse, jittered): for p = n (surface - z) > 0,
///         the penetration behind the surface along the plate's normal n (+1 with the fluid above),
///           a = n (K/m) p e_z,   U = (K/2) p^2   (K/m = physics.wall_repulsion_stiffness [1/t^2]).
///         Zero in front of the surface: a fluid that stays in front of the surface does not feel it. The
///         force is conservative and its energy is counted (core/observables.hpp, `wall`), and the
///         harmonic stiffness gives an explicit time-step bound, dt <= 0.25 / sqrt(K/m) (core/timestep.hpp).
///         It acts only inside the plate's x-y extent and up to the plate's far side (p <= depth), so the
///         fluid on the other side of a plate is not pulled through it.
enum class WallRepulsion { none, plane };

inline WallRepulsion parse_wall_repulsion(const std::string& s) {
  if (s == "none") return WallRepulsion::none;
  if (s == "plane") return WallRepulsion::plane;
  throw std::invalid_argument("unknown wall repulsion '" + s + "' (expected 'none' or 'plane')");
}
inline const char* to_string(WallRepulsion w) { return w == WallRepulsion::none ? "none" : "plane"; }

/// The default K/m of wall_repulsion = plane: 4 c0^2 / h_M^2 with c0^2 = 1 and h_M = h/3 (model.md §9):
/// omega = sqrt(K/m) = 2 c0/h_M, and its bound 0.25/omega = 0.125 h_M/c0 = 0.0417 is half the sound-speed
/// bound, above the default dt = 0.04 (omega dt = 0.24 there). At the top layer's centres (p = a/4 =
/// 0.117 h on the fcc lattice of n0 = 39.2), where the wall guard stops a run, the backstop's energy is
/// (K/m) p^2/2 = 0.246 (h/t)^2, the kinetic energy of a particle at 0.70 c: with no other force it stops a
/// particle arriving at up to Mach 0.7 (the guards stop a run at Mach 1). There it pushes with 4.2 h/t^2,
/// forty times the interaction force of one wall particle at the distance a/2 of a hollow site
/// (s_sf phi(a/2) = 0.096 at s_sf = 0.18). Measured: K/m = 9 (the sound-speed bound's stiffness) held a
/// drop landing at 0.2 c on a conservative wall at s_sf = s_ff but not one at 0.3 c; 36 held both
/// (tests/test_walls.cpp).
inline constexpr double kWallRepulsionStiffness = 36.0;

/// One plate as the backstop sees it at this step (built from core's WallRegion).
struct RepulsivePlate {
  double surface = 0.0;  ///< z of the fluid-side surface (model.md §8), at this step's time
  double normal = 1.0;   ///< +1: the fluid lies above (a floor); -1: below (a ceiling)
  double depth = 0.0;    ///< from the surface to the far side (the far layer's centre plus half a layer) [h]
  double x_lo = -1e300, x_hi = 1e300, y_lo = -1e300, y_hi = 1e300;  ///< x-y extent
};

/// The penetration p = n (surface - z) of x behind the plate's surface, with the z difference taken by
/// minimum image when z is periodic (period_z > 0): > 0 behind the surface, 0 outside the plate's x-y
/// extent, in front of the surface, or beyond its far side (p > depth).
inline double plate_penetration(const RepulsivePlate& w, const Vec3& x, double period_z) {
  if (!(x.x() >= w.x_lo && x.x() < w.x_hi && x.y() >= w.y_lo && x.y() < w.y_hi)) return 0.0;
  double dz = w.surface - x.z();
  if (period_z > 0.0) dz -= period_z * std::nearbyint(dz / period_z);
  const double p = w.normal * dz;
  return p > 0.0 && p <= w.depth ? p : 0.0;
}

struct BodyForce {
  Vec3 gravity = Vec3::Zero();  ///< used when the effect set has gravity
  double kolmogorov = 0.0;      ///< amplitude A [h/t^2], used when the effect set has kolmogorov
  double z0 = 0.0;              ///< phase origin: the box's lo_z
  double wavenumber = 0.0;      ///< 2 pi / L_z [1/h]
  /// wall_repulsion = plane: the plates and K/m [1/t^2]; empty with none, so that nothing is evaluated
  std::vector<RepulsivePlate> plates;
  double plate_stiffness = 0.0;
  double period_z = 0.0;  ///< L_z when z is periodic, else 0 (plate_penetration)

  BodyForce() = default;
  /// Gravity alone (the common case; lets callers pass g where a BodyForce is expected).
  BodyForce(const Vec3& g) : gravity(g) {}  // NOLINT(google-explicit-constructor)
  BodyForce(const Vec3& g, double amplitude, double lo_z, double length_z)
      : gravity(g), kolmogorov(amplitude), z0(lo_z), wavenumber(2.0 * std::numbers::pi / length_z) {}
};

/// The backstop's acceleration a_z at x (wall_repulsion = plane; 0 without plates): sum over plates of
/// n (K/m) p. Part of body_acceleration, and the walls' own push in core/wall_force.hpp.
inline double plate_acceleration(const BodyForce& b, const Vec3& x) {
  double az = 0.0;
  for (const auto& w : b.plates) az += w.normal * b.plate_stiffness * plate_penetration(w, x, b.period_z);
  return az;
}

/// The body acceleration of a fluid particle at x: the sum of the enabled body forces. `Effects` is
/// an EffectSet or a StaticEffects<> type (model/effects.hpp); a disabled force is not evaluated.
template <class Effects>
inline Vec3 body_acceleration(const Effects& e, const BodyForce& b, const Vec3& x) {
  Vec3 a = Vec3::Zero();
  if (e.gravity()) a += b.gravity;
  if (e.kolmogorov()) a.x() += b.kolmogorov * std::sin(b.wavenumber * (x.z() - b.z0));
  if (!b.plates.empty()) a.z() += plate_acceleration(b, x);
  return a;
}

/// The backstop's energy per unit mass at x, sum over plates of (K/m) p^2 / 2 (0 without plates).
inline double plate_potential(const BodyForce& b, const Vec3& x) {
  double u = 0.0;
  for (const auto& w : b.plates) {
    const double p = plate_penetration(w, x, b.period_z);
    u += 0.5 * b.plate_stiffness * p * p;
  }
  return u;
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
