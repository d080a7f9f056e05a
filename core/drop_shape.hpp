// Shape observables of drops (model.md §10): the least-squares sphere, the contact angle of a
// sessile drop by the sphere fit and by the spherical cap of its height and volume, the advancing
// and receding angles (the fit restricted to the front or the rear), and the surface tension of a
// flat slab by the mechanical route. Each is tested on synthetic lattice shapes of known geometry
// (tests/test_verification.cpp).
#pragma once
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "model/box.hpp"

namespace pfsph {

/// Algebraic least-squares sphere |x - c|^2 = R^2 (linear in c and R^2 - |c|^2; Eigen QR).
/// Throws std::invalid_argument for fewer than 4 points or a degenerate (coplanar) set.
struct Sphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
  double rms = 0.0;  ///< rms of |x - c| - R over the points
};
Sphere fit_sphere(std::span<const Vec3> points);

/// Which part of the surface the sphere is fitted to: all of it (the static angle), or the front or
/// rear half along `downhill`, split at the middle of the wetted base (the advancing and receding
/// angles). A half-dome's sphere averages the shape of that whole side: on a hemisphere sheared by
/// 20 degrees it reads about half of the lean at the contact line (tests/test_verification.cpp), so
/// theta_A - theta_R is underestimated. (A tangent fitted to the profile at the contact line was
/// tried: on lattice caps its error was 20-30 degrees, the lattice's steps over a 1 h band.)
enum class DropPart { whole, front, rear };

struct ContactAngleOptions {
  double wall_surface = 0.0;      ///< height of the wall surface (model.md §8), along +z
  double margin = 0.5;            ///< surface points must lie this far above the wall surface (h)
  double density_fraction = 0.9;  ///< surface particles: rho < fraction x rho_bulk
  double rho_bulk = 0.0;          ///< 0: the 90th percentile of the fluid densities
  Vec3 downhill = Vec3::UnitX();  ///< the plane of motion for front and rear (in the wall plane)
  DropPart part = DropPart::whole;
};

struct DropShape {
  double theta_fit = 0.0;   ///< degrees, cos theta = -z_c / R_fit (z_c above the wall surface)
  double theta_cap = 0.0;   ///< degrees, spherical cap of height H and volume V
  Sphere sphere;            ///< in coordinates relative to the drop's centre of mass (x, y) and the wall (z)
  Vec3 com = Vec3::Zero();  ///< fluid centre of mass (x, y wrapped, minimum image through the box)
  double height = 0.0;      ///< H: top fluid particle above the wall surface, plus half a mean spacing
  double volume = 0.0;      ///< V = N m / rho_bulk
  double rho_bulk = 0.0;
  std::size_t surface_points = 0;
};

/// What every drop measurement starts from (sessile_drop_shape, core/contact_line.hpp): the fluid
/// particles' slots; the drop's centre of mass, by minimum image about the first fluid particle (a drop
/// smaller than half the box on its periodic axes; the result is not wrapped); and the bulk density, the
/// 90th percentile of the fluid particles' densities (p.rho: the interior, free of the surface's
/// deficit). The last two throw std::invalid_argument for an empty `fluid`.
std::vector<std::size_t> fluid_slots(const ParticleSet& p);
Vec3 drop_centre_of_mass(const ParticleSet& p, const model::Box& box, std::span<const std::size_t> fluid);
double bulk_density(const ParticleSet& p, std::span<const std::size_t> fluid);

/// The drop is every fluid particle (one drop per scene); periodic x, y are handled by minimum image
/// about the drop's centre. Throws std::invalid_argument if fewer than 4 surface points qualify.
DropShape sessile_drop_shape(const ParticleSet& p, const model::Box& box, double mass, const ContactAngleOptions& o);

/// The contact angle (degrees) of a spherical cap of height H and volume V on a plane,
/// V = pi H (3 a^2 + H^2) / 6, tan(theta/2) = H / a. Throws unless V > pi H^3 / 6 (a^2 > 0) and H > 0.
double cap_angle(double height, double volume);

/// Surface tension of a slab normal to z with two flat interfaces, by the mechanical route:
///   sigma = 1/(2A) [ sum_i m (v_z^2 - (v_x^2 + v_y^2)/2) + 1/2 sum_i (W_zz - (W_xx + W_yy)/2) ],
/// i.e. the integral of P_N - P_T across both interfaces (W the per-particle virial of backend.hpp),
/// A the periodic cross-section. Fluid particles only.
double slab_tension(const ParticleSet& p, std::span<const Vec3> virial, double mass, double area);

/// The slab's tension with its bulk stress removed: a periodic box holds the slab at a fixed
/// lateral density, and a lattice (a zero-temperature SPH liquid keeps its particle arrangement)
/// can then carry a lateral bulk stress P_T,bulk != 0 that the integral of P_N - P_T would count as
/// tension in proportion to the slab's thickness. The bulk region is the middle half of the slab
/// (|z - z_mid| < thickness/4, from the fluid's z range); its anisotropy per particle, scaled to all
/// particles, is subtracted:
///   sigma = 1/(2A) [ sum_i d_i - (N / N_bulk) sum_{i in bulk} d_i ],  d_i = the summand of slab_tension.
struct SlabStress {
  double raw = 0.0;              ///< slab_tension
  double corrected = 0.0;        ///< bulk anisotropy removed
  double bulk_anisotropy = 0.0;  ///< (P_N - P_T) in the bulk region [m/(h t^2)]
};
SlabStress slab_stress(const ParticleSet& p, std::span<const Vec3> virial, double mass, double area);

/// Mean-square displacement of the fluid from reference unwrapped positions x0 (one per slot,
/// model.md §10), with the fluid's centre-of-mass drift removed.
double mean_square_displacement(const ParticleSet& p, const model::Box& box, std::span<const Vec3> x0);
/// Unwrapped positions of every slot (the MSD reference).
std::vector<Vec3> unwrapped_positions(const ParticleSet& p, const model::Box& box);

}  // namespace pfsph
