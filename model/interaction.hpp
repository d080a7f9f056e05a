// Pairwise interaction force of the paper's eq. (3) (model.md §6). Units: force in model units
// (mass h / time^2) per unit strength s.
//
//   F_ij = s_ij phi(r) e_ij  for r < h,   phi(r) = A w(r/h1) + B w(r/h2),  A = 2, h1 = 0.8, B = -1, h2 = 1
//   w(q) = 1 - 6q^2 + 6q^3 (q < 1/2);  2 (1-q)^3 (1/2 <= q < 1);  0 (q >= 1)
//
// w is the cubic spline WITHOUT volume normalisation (w(0) = 1): with the normalised spline the net
// effect is repulsive and the surface tension is negative (docs/paper-departures.md).
// phi > 0 pushes i away from j. phi(0) = 1, phi = 0 at r ~ 0.4529, attractive beyond, phi(h) = 0.
//
// Also here: the pair potential Phi(r) = integral_r^h phi (energy of a pair per unit s) and the
// sharp-interface (Kirkwood-Buff) integrals that give rho0's cohesive correction and the sigma estimate.
#pragma once

namespace pfsph::model {

struct InteractionShape {
  double A = 2.0, h1 = 0.8, B = -1.0, h2 = 1.0;
};

/// Unnormalised cubic spline w(q). Both pieces are evaluated and one is selected (no branch, so
/// pair loops vectorise); the outer piece is clamped at q >= 1, where it is exactly 0.
inline double spline_w(double q) {
  const double t = 1.0 - q > 0.0 ? 1.0 - q : 0.0;
  const double outer = 2.0 * t * t * t;
  const double inner = 1.0 - 6.0 * q * q + 6.0 * q * q * q;
  return q < 0.5 ? inner : outer;
}

/// Integral of w from q to 1 (in units of q), for the pair potential.
inline double spline_w_tail_integral(double q) {
  if (q >= 1.0) return 0.0;
  // integral_0^1/2 w = 1/2 - 1/4 + 3/32 = 11/32; integral_1/2^1 w = 2 (1/2)^4/4 = 1/32
  if (q >= 0.5) {
    const double t = 1.0 - q;
    return 0.5 * t * t * t * t;
  }
  const double head = q - 2.0 * q * q * q + 1.5 * q * q * q * q;  // integral_0^q w
  return 12.0 / 32.0 - head;
}

/// phi(r) for the default shape (eq. 3 without s). Written r * (1/h1): the reciprocals do not depend
/// on the pair, so a pair loop computes them once and multiplies (a division per pair costs as much
/// as ~16 multiplications); the value differs from r / h1 by at most one rounding.
inline double phi(double r, const InteractionShape& p = {}) {
  return p.A * spline_w(r * (1.0 / p.h1)) + p.B * spline_w(r * (1.0 / p.h2));
}

/// Phi(r) = integral_r^inf phi(r') dr': the pair's potential energy per unit s (Phi(h) = 0, -dPhi/dr = phi).
inline double phi_potential(double r, const InteractionShape& p = {}) {
  return p.A * p.h1 * spline_w_tail_integral(r * (1.0 / p.h1)) + p.B * p.h2 * spline_w_tail_integral(r * (1.0 / p.h2));
}

/// Pairwise-force pressure per unit s at number density n, from the virial integral
/// P = (n^2/6) integral r phi(r) 4 pi r^2 dr (uniform pair distribution). About -8.05 at n = 39.2.
double pair_pressure_coefficient(double n, const InteractionShape& p = {});

/// Kirkwood-Buff sharp-interface surface tension per unit s:
/// sigma = -(pi n^2 / 8) integral r^4 phi(r) dr. About 1.46 at n = 39.2.
double kirkwood_buff_sigma_coefficient(double n, const InteractionShape& p = {});

/// The root of phi in (0, h) (about 0.4529), found by bisection.
double phi_zero(const InteractionShape& p = {});

}  // namespace pfsph::model
