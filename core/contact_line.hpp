// Local contact angles along the contact line of a sessile or sliding drop (issue 17, item 1): the
// angle the liquid makes with the wall at each azimuth, where a sphere fitted to a half-dome
// (core/drop_shape.hpp, DropPart::front/rear) averages a whole side and reads about half of a lean.
//
// Method (lengths in h, densities as number densities in 1/h^3 unless stated, angles in degrees):
//
//  1. The interface is the iso-surface n(x) = f n_bulk of the kernel-summed fluid number density
//       n(x) = sum_{j fluid} W(|x - x_j|) + sum_{j fluid, z_j < h} W(|x - x_j'|)   (model/kernel.hpp)
//     on a grid of spacing g (default 0.1 h) in the drop's frame: x, y relative to the fluid's centre of
//     mass (minimum image, drop_centre_of_mass), z = height above the wall surface z_w (model.md §8);
//     x_j' is x_j mirrored in the wall plane (`mirror`, default on). n_bulk = rho_bulk / m, rho_bulk the
//     90th percentile of the fluid densities (bulk_density) or given. Solids are left out: n is the
//     liquid's own indicator, smoothed by W; the mirror images fill the kernel's mass the wall cuts off.
//  2. Around the base centre c, Q = N m rays (N sectors of `rays_per_sector` = m rays each; sector k
//     centred at phi_k = 360 k / N degrees, counted counter-clockwise about +z from `downhill`); at every
//     grid level z from band_lo to the top of the shape band, the outermost radius r(phi, z) where n falls
//     through the iso-level (bilinear in the level, linear between samples g/2 apart).
//  3. At each level, r's azimuthal Fourier series, orders 0..M (`harmonics`, default 7) without the
//     multiples of `lattice_order` (4: the fcc lattice's own anisotropy about the wall normal, which on
//     raw sectors put +-15 degrees into the angles of lattice caps). The mean profile r0(z) (order 0) is
//     fitted by a circle c(z) over the shape band [band_lo, shape_hi] (Pratt's algebraic fit: exact on
//     circles, a straight profile its limit; shape_hi default band_hi + h/2, at most the drop's top).
//     Each sector's deviation from the mean, d_k(z) = (orders >= 1 at phi_k), is fitted over the band
//     [band_lo, band_hi] by (`deviation`) gamma c(z) + b z (scaled, default: the sector is the mean
//     profile scaled by 1 + gamma, plus a lean b z), a + b z (line), or a + b z + gamma c(z)
//     (line_curvature). The contact-line radius R_k = (1 + gamma) c(0) + a and the profile's slope at the
//     wall R_z = (1 + gamma) c'(0) + b. With M < 0 each sector's own rays are pooled and fitted by a
//     circle over the band (the raw measure; on lattice caps its errors reach 15-30 degrees).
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
//  - mirror images and band from 0.3 h: without the images, n falls short near the wall by the kernel's
//    mass below the wall plane (14 % of W's mass lies beyond 0.25 h on one side, 1.3 % beyond 0.5 h), which
//    moves the iso-surface inward by a height-dependent amount the extrapolation turns into degrees; the
//    band had to start at 0.5 h. With them, n is exact at a contact angle of 90 degrees and, at other
//    angles, the wedge between the interface and its image rounds the iso-surface within about
//    sigma_1 / |cos theta| of the wall: with the band [0.2, 1.2] h the fine 120-degree cap reads 2.3 degrees
//    low, with [0.3, 1.3] h 0.6 (tested).
//  - band up to 1.3 h, shape band to 1.8 h: a band of 1 h holds 11 levels and about 4 of the lattice's
//    0.234 h layers. The shape band tied to the band (not to the drop's top, as before 2026-12-24) keeps
//    the mean circle local: a cap whose angle varies around the drop has a mean profile that is no circle
//    far above the wall (the linear cap's rear half ends at 2.1 h, its front at 4.3 h).
//  - scaled deviation: on an ellipsoidal cap every sector's profile is the mean profile scaled,
//    r(phi, z) = rho(phi) S(z); a line a + b z misses the curvature of (rho - mean) S(z) and read its
//    sides 10 degrees off; a + b z + gamma c(z) is ill-conditioned over a 1 h band (c nearly straight
//    there, so single lattice fills read far worse). gamma c + b z is neither: gamma is fixed by the
//    radius at the wall, b by the lean (a sheared cap is c(z) + s z cos phi to first order).
//  - grid 0.1 h: the field rises through the interface over about 2 sigma_1 = 0.46 h, so the grid
//    resolves it with about 5 nodes; the iso-surface is placed by interpolation, not snapped to nodes.
//
// Accuracy (tests/test_contact_line.cpp), two fills of each shape:
//  - near-continuum fills (the fluid lattice 3 times finer): every sector within 3 degrees: spherical
//    caps of 60, 90, 120 degrees (R = 3-4 h) within 0.6, a hemisphere sheared by 20 degrees within 1.3
//    (front 110.0, rear 71.1 for 110, 70; the half-dome fit reads 0.44 of the lean), an ellipsoidal cap
//    (61.5-71.3 degrees, top 2 h) within 2.7, a cap with theta falling linearly from 110 to 70 within 2.7.
//    The critical-angle case's small drops, caps of 90 degrees at R = 2 h and 120 at 2.5 h, within 1.05.
//  - fills on the fluid's lattice: one fill is off by 5-11 degrees in its worst sector, wherever the
//    surface runs parallel to a lattice plane and falls between two layers (the smoothed surface moves by
//    up to half a layer spacing, 0.117 h); which sector depends on the lattice's offset. Over 16 random
//    offsets each sector's mean is within 3.1 degrees (the ellipsoid's worst, SE 0.3; the others 2.2;
//    instrumented builds run 4 offsets of the ellipsoid, 3.7 with SE 0.26).
//    So a single frame's local angle carries that scatter; a sweep averages frames (the critical-angle
//    case takes the frames' standard error), and a lattice-like solid drop, whose frames do not
//    decorrelate, keeps the error of its one fill.
//  - the measure before 2026-12-24 (line, no mirror, band 0.5-1.5 h, shape band to the top less h/2)
//    read the near-continuum ellipsoid 10 degrees and the linear cap 6 degrees off (tested); its
//    spherical-cap figures (1.5 degrees) held at the tests' one lattice offset, not at others.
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

/// How a sector's profile departs from the mean profile's circle c(z) over the band (file comment, step 3).
enum class Deviation {
  scaled,          ///< d_k = gamma c(z) + b z: the sector is the mean profile scaled, plus a lean (default)
  line,            ///< d_k = a + b z: the mean profile's curvature everywhere (the measure until 2026-12-24)
  line_curvature,  ///< d_k = a + b z + gamma c(z): both (ill-conditioned over a 1 h band; kept to compare)
};

struct LocalAngleOptions {
  double wall_surface = 0.0;  ///< z_w, height of the wall surface (model.md §8), fluid above it
  int sectors = 16;           ///< N, even, >= 4 (front phi = 0 and rear phi = 180 are sector centres)
  int rays_per_sector = 3;    ///< rays spread over each sector
  int harmonics = 7;          ///< M, azimuthal orders kept in the profiles; < 0: each sector's rays alone
  int lattice_order = 4;      ///< orders that are multiples of it are dropped (the fcc lattice's); 0: none
  double shape_hi = 0.0;      ///< top of the mean profile's band (h); 0: band_hi + h/2 (at most the drop's top)
  double band_lo = 0.3;       ///< band of the profile fit above the wall surface (h)
  double band_hi = 1.3;       ///< (h)
  double band_shift = 0.25;   ///< s of the band uncertainty (h); 0: the main band only
  double grid = 0.1;          ///< g, grid spacing (h)
  bool mirror = true;         ///< n(x) also sums the fluid's mirror images in the wall plane (no wall deficit)
  Deviation deviation = Deviation::scaled;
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
