// Exact answers of the manufactured and analytic-solution cases (issue 5; docs/reports/manufactured.md), and
// the pure evaluation functions behind their gates. Everything here is independent of the particle
// code: it is the other side of each comparison (tested in tests/test_manufactured.cpp, including that
// every gate fails on a wrong answer).
#pragma once
#include <span>
#include <string>
#include <vector>

#include "model/interaction.hpp"
#include "model/kernel.hpp"
#include "model/vec.hpp"
#include "suite/case.hpp"

namespace pfsph::manufactured {

// --- kernel smoothing of a plane wave (model.md §2) ------------------------------------------------
// For a field f = sin(k.x + c) of wavenumber |k| = k, the continuum SPH operators (lattice sums
// replaced by integrals over n0 dV) give exact multiples of the exact operator:
//   density-weighted sum    int f(x') W(x - x') dV'          = W^(k) f(x)
//   pressure gradient       -(1/rho) int P(x') grad W dV'   = -(1/rho) W^(k) grad P
//   Morris viscous term     2 int (W'(s)/s) (u(x) - u(x+s)) dV = L(k) u(x),  L(k) -> -k^2
// so the kernel-smoothing error of each operator is a known function of k h: 1 - W^(k) for the
// gradient, 1 + L(k)/k^2 for the Laplacian, both O((k h)^2).

/// W^(k) = int_0^h W(r) sin(kr)/(kr) 4 pi r^2 dr (the kernel's Fourier transform; W^(0) = 1).
double kernel_transform(const model::QuinticKernel& W, double k);
/// L(k) = 2 int_0^h (W'(r)/r) (1 - sin(kr)/(kr)) 4 pi r^2 dr: the continuum Morris operator's
/// eigenvalue on a plane wave (the exact Laplacian's is -k^2).
double morris_eigenvalue(const model::QuinticKernel& W, double k);
/// F^(k) = int_0^h 2 (W'(r)/r) sin(kr)/(kr) 4 pi r^2 dr, the transform of the Morris pair weight
/// (L(k) = F^(0) - F^(k)).
double morris_transform(const model::QuinticKernel& W, double k);

// --- exact lattice sums (Poisson summation) -----------------------------------------------------------
// On a simple cubic lattice of spacing dx with m = n0 dx^3, a lattice sum of a radial function f over
// the lattice vectors R is sum_R dx^3 f(R) = sum_K f^(K) over the reciprocal lattice K = (2 pi/dx) n.
// For a plane wave commensurate with the lattice this gives each operator exactly, as its continuum
// value plus the aliased terms K != 0:
//   density            rho / n0 = sum_K W^(|K|)
//   pressure gradient  a_i = -(n0 / rho^2) S grad P(x_i),  S = sum_K (1 + K.q/q^2) W^(|q + K|)
//                      (for P a sum of modes (+-k, +-k, +-k): the aliased vector sums are parallel to q
//                      by the lattice's permutation symmetry, and the P_i sum_j grad W term vanishes)
//   Morris term        a_i = (mu n0 / rho^2) M u(x_i),  M = L(q) + sum_{K != 0} (F^(|K|) - F^(|q + K|))
//                      (for u a sum of modes (0, +-k, +-k) and permutations)
// The sums are truncated at |n_i| <= N; `truncation` bounds the remainder from the larger of the changes
// N-4 -> N-2 -> N (times N/(2p) for a remainder falling as N^-p: p = 2 for the kernel's sums, p = 1
// for the virial's). They converge as the transforms
// decay, ~K^-7 for the quintic spline (its fifth derivative jumps), more slowly for the C^2 phi.
struct LatticeSum {
  double value = 0.0, truncation = 0.0;
};
LatticeSum lattice_density(const model::QuinticKernel& W, double dx, int N = 16);
LatticeSum lattice_gradient_factor(const model::QuinticKernel& W, double dx, const Vec3& q, int N = 10);
/// The interaction's virial pair pressure on the lattice over its continuum value (n^2 s / 6) int phi r dV:
/// sum_K g^(|K|) / g^(0), g(r) = phi(r) r (phi is only C^2: this sum converges more slowly).
LatticeSum lattice_virial_factor(const model::InteractionShape& shape, double dx, int N = 32);
LatticeSum lattice_morris_factor(const model::QuinticKernel& W, double dx, const Vec3& q, int N = 10);

/// int_0^h phi(r) r 4 pi r^2 dr: the continuum virial integral of the interaction force (eq. 3); the
/// bulk pair pressure at number density n is (n^2 s / 6) times it (model.md §6: -8.05 s_ff at 39.2).
double interaction_virial_integral(const model::InteractionShape& shape, double h = 1.0);

// --- channel flows (model.md §8: z from the wall surface) ------------------------------------------
/// Start-up of body-force-driven Poiseuille flow between no-slip plates at z = 0 and z = H, from rest:
///   u(z,t) = (g/(2 nu)) z (H - z) - sum_{n odd} (4 g H^2 / (nu pi^3 n^3)) sin(n pi z/H) e^{-n^2 pi^2 nu t/H^2}
/// (nu = mu/rho). Terms are summed until they fall below 1e-16 of the steady maximum.
double poiseuille(double z, double t, double H, double g, double nu);
/// Start-up of plane Couette flow, lower plate at rest, upper plate at U from t = 0:
///   u(z,t) = U z/H - (2U/pi) sum_n ((-1)^(n+1)/n) sin(n pi z/H) e^{-n^2 pi^2 nu t/H^2}.
/// At t = 0 the series converges slowly (Gibbs); callers compare at t > 0.
double couette(double z, double t, double H, double U, double nu);

// --- convergence orders ------------------------------------------------------------------------------
/// Observed order: least-squares slope of log(error) against log(resolution parameter), with its
/// standard error. `x` is the small parameter (h/lambda, dx/h, h/H, dt): error ~ C x^p gives p.
struct Order {
  double p = 0.0, p_err = 0.0, r2 = 0.0;
};
Order observed_order(std::span<const double> x, std::span<const double> error);

/// Relative L2 error sqrt(sum (a - b)^2 / sum b^2) over paired samples.
double relative_l2(std::span<const double> measured, std::span<const double> exact);

/// The gate on an observed order: within [expected - band, expected + band] (or at least
/// expected - band when `lower_bound_only`: a lattice sum that converges faster than the stated
/// order passes). The derivation names where the expected order and the band come from.
verify::Check order_check(const std::string& quantity, const Order& o, double expected, double band,
                          bool lower_bound_only, const std::string& derivation);

}  // namespace pfsph::manufactured
