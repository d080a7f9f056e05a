// Local contact angles along the contact line of a sessile or sliding drop (issue 17, item 1): the
// angle the liquid makes with the wall at each azimuth, where a sphere fitted to a half-dome
// (core/drop_shape.hpp, DropPart::front/rear) averages a whole side and reads about half of a lean.
//
// Method (lengths in h, densities as number densities in 1/h^3 unless stated, angles in degrees):
//
//  1. The interface is the iso-surface n(x) = f n_bulk of the kernel-summed fluid number density
//       n(x) = sum_{j fluid} W(|x - x_j|)          (model/kernel.hpp, the scene's h and kernel constant)
//     on a grid of spacing g (default 0.1 h) in the drop's frame: x, y relative to the fluid's centre of
//     mass (minimum image, drop_centre_of_mass), z = height above the wall surface z_w (model.md §8).
//     n_bulk = rho_bulk / m, rho_bulk the 90th percentile of the fluid densities (bulk_density) or given.
//     Solids are left out: n is the liquid's own indicator, smoothed by W.
//  2. Around the base centre c, Q = N m rays (N sectors of `rays_per_sector` = m rays each; sector k
//     centred at phi_k = 360 k / N degrees, counted counter-clockwise about +z from `downhill`); at every
//     grid level z from band_lo to the top of the shape band, the outermost radius r(phi, z) where n falls
//     through the iso-level (bilinear in the level, linear between samples g/2 apart).
//  3. At each level, r's azimuthal Fourier series, orders 0..M (`harmonics`, default 7) without the
//     multiples of `lattice_order` (4: the fcc lattice's own anisotropy about the wall normal, which on
//     raw sectors put +-15 degrees into the angles of lattice caps). The mean profile r0(z) (order 0) is
//     fitted by a circle c(z) over the shape band [band_lo, shape_hi] (Pratt's algebraic fit: exact on
//     circles, a straight profile its limit; shape_hi default: half an h below the drop's top, so the
//     mean angle rests on as many lattice layers as the drop has). Each sector's deviation from the mean,
//     d_k(z) = (orders >= 1 at phi_k), is fitted by a + b z over the band [band_lo, band_hi] (with
//     `deviation_curvature`, by a + b z + gamma c(z)). The contact-line radius R_k = c(0) + a and the
//     profile's slope at the wall R_z = c'(0) + b. With M < 0 each sector's own rays are pooled and
//     fitted by a circle over the band (the raw measure; on lattice caps its errors reach 15-30 degrees).
//  4. The local angle, measured inside the liquid between the wall and the interface's tangent plane at
//     the contact line, from the outward normal of the surface r = R(phi, z), n ∝ e_r - (R_phi/R) e_phi - R_z e_z:
//       cos theta = -R_z / sqrt(1 + (R_phi / R)^2 + R_z^2),
//     R_phi by central differences of the sectors' R_k (the correction for a ray that is not normal to the
//     contact line, as on an elliptic footprint). theta = 90 + atan(R_z) when R_phi = 0; theta > 90 for an
//     overhang (r growing with z). The base centre is iterated: c <- the mean of the N contact points
//     (three passes, starting from the centroid of the fluid below band_lo), so the rays start at the
//     contact line's own centre and not at the centre of mass a sliding drop shifts downhill.
//  5. The band uncertainty: the same with the band narrowed to [band_lo, band_hi - s] and shifted to
//     [band_lo + s, band_hi + s] (s = band_shift, default 0.25 h; a band reaching above the drop's top is
//     skipped); the spread is the largest |theta(band) - theta(main band)|.
//
// Why these choices:
//  - iso-level 0.5 n_bulk: a flat interface smoothed by a symmetric kernel passes half its bulk value at
//    the interface itself, whatever the kernel's width; on a sphere of radius R the level moves inward
//    by about sigma_1^2 / R (sigma_1 = 0.228 h, the kernel's one-dimensional standard deviation), 0.02 h
//    at R = 3 h, the same at every height, which leaves the angle alone. (drop_shape's 0.9 n_bulk picks
//    surface particles, a layer inside the interface.)
//  - band from 0.5 h: n counts no solid, so near the wall the liquid's own density falls short by the
//    kernel's mass below the wall plane: 14 % of W's mass lies beyond 0.25 h on one side, 1.3 % beyond
//    0.5 h, which moves the 0.5 level by 0.5 x 0.013 / m(0) = 0.004 h at z = 0.5 h (m(0) = 1.71 / h the
//    kernel's one-dimensional marginal at 0), against 0.04 h at 0.25 h. Up to 1.5 h: a band of 1 h holds
//    11 levels and about 4 of the lattice's 0.234 h layers, and a drop of radius 2-4 h and angle >= 60
//    degrees reaches above it; a wider band moves the fit away from the contact line, a narrower one
//    magnifies the lattice's roughness by the extrapolation to the wall (0.5 h below the band).
//  - grid 0.1 h: the field rises through the interface over about 2 sigma_1 = 0.46 h, so the grid
//    resolves it with about 5 nodes; the iso-surface is placed by interpolation, not snapped to nodes.
//
// Accuracy measured on lattice caps (tests/test_contact_line.cpp): spherical caps of 60, 90, 120 degrees
// (R = 3-4 h) within 1.5 degrees in every sector; a hemisphere sheared by 20 degrees: front 109.8 and rear
// 69.6 (110, 70) where the half-dome fit reads 99.1 and 82.9, other sectors up to 4.8 degrees off; an
// ellipsoidal cap up to about 8 degrees off and a linear theta(phi) cap's front 101 for 110: the issue's
// 3 degrees are not reached on those. What limits it: the lattice-filled surface departs from the exact one by
// 0.015-0.06 h varying over 1 h of height, and a tangent extrapolated 0.5 h to the wall magnifies that
// (about 2 degrees per 0.005 h); the mean angle (order 0) carries most of it. Hemispheres of other radii
// through `pfsph contact-angles` (lattice caps on a plate, one step): 82.2 degrees at R = 2.5 h (8 low),
// 88.75 at 3 h, 88.4 at 3.5 h, 91.9 at 4 h: the 1.5 degrees hold only for the radii tested, and drops
// below 3 h (the critical-angle case's R = 2-2.5 h) are read several degrees off. Not yet the measure
// issue 17 asks for; the sphere and cap angles of core/drop_shape.hpp stay the shipped ones.
//
// Errors are std::invalid_argument with what and where: fewer than 50 fluid particles, densities that
// are not positive, a band above the drop's top (the iso-surface's height on the vertical through the
// base centre), a sector and height with no crossing, a fitted profile that does not reach the wall.
// Tested on lattice caps of known local angle (tests/test_contact_line.cpp).
#pragma once
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "model/box.hpp"
#include "model/kernel.hpp"

namespace pfsph {

struct LocalAngleOptions {
  double wall_surface = 0.0;         ///< z_w, height of the wall surface (model.md §8), fluid above it
  int sectors = 16;                  ///< N, even, >= 4 (front phi = 0 and rear phi = 180 are sector centres)
  int rays_per_sector = 3;           ///< rays spread over each sector
  int harmonics = 7;                 ///< M, azimuthal orders kept in the profiles; < 0: each sector's rays alone
  int lattice_order = 4;             ///< orders that are multiples of it are dropped (the fcc lattice's); 0: none
  double shape_hi = 0.0;             ///< top of the mean profile's band (h); 0: the drop's top - h/2, >= band_hi
  double band_lo = 0.5;              ///< band of the profile fit above the wall surface (h)
  double band_hi = 1.5;              ///< (h)
  double band_shift = 0.25;          ///< s of the band uncertainty (h); 0: the main band only
  double grid = 0.1;                 ///< g, grid spacing (h)
  bool deviation_curvature = false;  ///< the sector's deviation from the mean profile: a + b z (+ gamma c(z))
  bool refine =
      false;  ///< crossings refined by bisection on the exact kernel sum (slower; the grid is within 0.1 degrees)
  double iso_fraction = 0.5;      ///< f, iso-level as a fraction of n_bulk
  double rho_bulk = 0.0;          ///< mass density as in p.rho; 0: the 90th percentile of the fluid's
  Vec3 downhill = Vec3::UnitX();  ///< phi = 0 (its x-y part)
  double h = 1.0;                 ///< kernel support
  model::KernelConstant kernel = model::KernelConstant::exact;
};

/// A circle (or line) fitted to a profile (r, z), z above the wall surface, followed to z = 0:
/// A (u^2 + v^2) + D u + E v + F = 0 in u = (r - mean_r) / scale, v = (z - mean_z) / scale.
struct ProfileFit {
  double radius = 0.0;  ///< r at z = 0 (h)
  double slope = 0.0;   ///< dr/dz at (radius, 0)
  double rms = 0.0;     ///< rms distance of the points from the circle (h)
  double A = 0.0, D = 1.0, E = 0.0, F = 0.0, mean_r = 0.0, mean_z = 0.0, scale = 1.0;
  double branch = 1.0;           ///< the side of the circle the profile is on
  double r(double z) const;      ///< r on the profile's branch at height z (NaN above or below the circle)
  double dr_dz(double z) const;  ///< its slope
};
ProfileFit fit_profile(std::span<const Eigen::Vector2d> rz);

struct SectorAngle {
  double phi = 0.0;     ///< sector centre, degrees from downhill, counter-clockwise about +z
  double theta = 0.0;   ///< local contact angle (degrees)
  double radius = 0.0;  ///< contact-line radius from the base centre (h)
  double slope = 0.0;   ///< R_z = dr/dz at the contact line
  double spread = 0.0;  ///< band uncertainty: largest |theta(band) - theta| (degrees)
  double rms = 0.0;     ///< rms residual of the profile fit (h)
  std::size_t points = 0;
};

struct LocalAngles {
  std::vector<SectorAngle> sectors;
  double theta_max = 0.0, theta_min = 0.0;     ///< over the sectors (degrees)
  double phi_max = 0.0, phi_min = 0.0;         ///< where (degrees)
  double theta_front = 0.0, theta_rear = 0.0;  ///< sectors at phi = 0 (downhill, advancing) and 180
  /// band uncertainty of each summary value: largest |value(band) - value(main band)| (degrees)
  double spread_max = 0.0, spread_min = 0.0, spread_front = 0.0, spread_rear = 0.0;
  int bands = 1;                    ///< bands used: the main one and the shifted ones below the top
  Vec3 com = Vec3::Zero();          ///< fluid centre of mass (drop_centre_of_mass)
  Vec3 base_centre = Vec3::Zero();  ///< contact line's centre (x, y; z = wall surface)
  double rho_bulk = 0.0;            ///< as p.rho
  double iso_level = 0.0;           ///< f n_bulk (1/h^3)
  double top = 0.0;  ///< height of the iso-surface above the wall on the vertical through the base centre
  std::size_t fluid = 0;
};

/// The drop is every fluid particle (one drop per scene, smaller than half the box on its periodic axes);
/// `mass` converts rho_bulk to a number density. See the file comment for the method.
LocalAngles local_contact_angles(const ParticleSet& p, const model::Box& box, double mass, const LocalAngleOptions& o);

}  // namespace pfsph
