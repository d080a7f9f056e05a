// The walls' force on a drop (issue 17, item 2): what holds a drop on an incline, split into the part
// that acts near the contact line and the part under the interior of its base.
//
// Units: lengths in h, forces in m h/t^2 (the particle mass m times an acceleration), angles in degrees.
//
// What is summed (per frame, the state's last force pass, Simulation::forces()):
//   F_i = m a_wall,i + m a_plate,i e_z
// for every fluid particle i: a_wall,i the sum of its fluid-solid pair terms of eq. (1) (pressure, viscosity,
// adhesion, noise; ForceOutput::a_wall, both backends) and a_plate,i the wall_repulsion = plane backstop
// (model::plate_acceleration; 0 with wall_repulsion = none). The fluid-fluid terms are antisymmetric and
// cancel in the drop's total, so
//   sum_i m a_i = F_total + M g                                                (the bookkeeping identity)
// holds at every step to round-off (tests/test_wall_force.cpp, both backends); a drop at rest on an incline
// of angle alpha has F_total . e_downhill = -M |g| sin alpha on average (the gated check of the
// critical-angle case, verification/critical_angle.cpp).
//
// The split. The footprint is the fluid within `footprint_height` of the wall surface (default 0.5 h: the
// first two fcc layers, whose centres are 0.117 h and 0.35 h above it); its centroid is the base centre c,
// and in each of `sectors` azimuthal sectors (counted counter-clockwise about +z from `downhill`) the
// contact-line radius R_k is the largest in-plane distance from c of a footprint particle. R(phi) is
// linear between sector centres (a sector without footprint particles takes its neighbours'
// interpolation). A fluid particle at in-plane distance rho from c, azimuth phi and height z above the
// surface is in the contact-line part when
//   d = sqrt((rho - R(phi))^2 + z^2) < band          (default band = 1 h, the "within one h")
// (d the distance to the nearest point of the line, with the line's curvature in the plane neglected: R >= 2 h
// here, so a particle 1 h inside the line is placed within 0.25 h of its true distance), and in the interior
// part otherwise. Every particle belongs to exactly one part, so the parts sum to the total exactly.
//
// Compared with (ElSherbini & Jacobi 2006; the paper's eq. 9 family, Furmidge's balance):
//   F_CL = k sigma w (cos theta_R - cos theta_A),   k = 24 / pi^3,
// w the footprint's full width across the slope (the largest minus the smallest footprint y relative to c,
// plus the mean spacing (m / rho_bulk)^(1/3), bulk_density, for the particles' own extent). furmidge_retention() gives
// it; the caller supplies sigma and the angles (core/contact_line.hpp, core/drop_shape.hpp).
//
// Errors are std::invalid_argument: fewer than 4 footprint particles (a drop that has no base), a_wall
// not sized like the particles, a band or footprint height that is not positive, fewer than 4 sectors.
#pragma once
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "model/body_force.hpp"
#include "model/box.hpp"

namespace pfsph {

struct WallForceOptions {
  double wall_surface = 0.0;      ///< z_w (model.md §8), the fluid above it
  double band = 1.0;              ///< contact-line part: within this distance of the line (h)
  double footprint_height = 0.5;  ///< fluid within this height of the surface makes the footprint (h)
  int sectors = 32;               ///< azimuthal sectors of the contact line
  Vec3 downhill = Vec3::UnitX();  ///< the in-plane direction of the tangential component (its x-y part)
  double mass = 1.0;              ///< m, the fluid particle mass
};

/// One part of the walls' force on the drop, in the wall's frame.
struct WallForcePart {
  Vec3 force = Vec3::Zero();  ///< sum of m (a_wall + a_plate e_z) (m h/t^2)
  double downhill = 0.0;      ///< its component along the downhill direction
  double across = 0.0;        ///< along e_z x downhill (the other in-plane direction)
  double normal = 0.0;        ///< along +z, away from the wall
  std::size_t particles = 0;  ///< fluid particles in the part with a nonzero wall force
};

struct WallForce {
  WallForcePart total, contact_line, interior;
  double backstop_normal = 0.0;  ///< the wall_repulsion backstop's share of total.normal
  Vec3 base_centre = Vec3::Zero();
  std::vector<double> line_radius;  ///< R_k per sector (h)
  double width = 0.0;               ///< footprint's full width across the slope (h), as w of F_CL
  double length = 0.0;              ///< along the slope (h)
  std::size_t footprint = 0;        ///< footprint particles
};

/// See the file comment. `a_wall` is ForceOutput::a_wall of the state `p` (Simulation::forces()), `body` the
/// run's body forces (Simulation::body_force(), for the backstop; its gravity is not used).
WallForce wall_force_on_drop(const ParticleSet& p, std::span<const Vec3> a_wall, const model::BodyForce& body,
                             const model::Box& box, const WallForceOptions& o);

/// k sigma w (cos theta_R - cos theta_A), k = 24/pi^3 (m h/t^2 for sigma in m/t^2, w in h; angles in degrees).
double furmidge_retention(double sigma, double width, double theta_r, double theta_a);

}  // namespace pfsph
