// Observables of structure and dynamics (issue 16): the radial distribution function g(r) and its
// coordination number, Steinhardt bond-orientational order q_l / Q_l, the origin-averaged mean-square
// displacement with its fits, and the velocity autocorrelation with the Green-Kubo diffusion
// coefficient. Plain functions of positions / velocities: no particle set, no state, no global
// mutable state. Units are those of the inputs (lengths of x, times of frame_dt). Every refusal is a
// std::invalid_argument naming the function and what was wrong. tests/test_structure.cpp checks each
// on lattices, an ideal gas and synthetic random walks / Ornstein-Uhlenbeck series with known answers.
#pragma once
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "model/box.hpp"
#include "model/vec.hpp"

namespace pfsph {

// --- radial distribution ------------------------------------------------------------------------

/// g(r) in `bins` bins of width dr = r_max / bins over [0, r_max); r holds the bin centres.
struct RadialDistribution {
  double dr = 0;
  std::vector<double> r, g;
  std::size_t particles = 0;  ///< N of the set g was measured on
  double volume = 0;          ///< V of the box
};

/// g(r) of the points x in a box periodic on every axis, all pairs with minimum-image distances
/// (O(N^2)):
///   g_k = 2 n_k / (N rho V_k),  rho = N / V,  V_k = 4 pi / 3 (r_{k+1}^3 - r_k^3) (the exact shell volume),
/// n_k = the number of unordered pairs with r_k <= |r_ij| < r_{k+1}. The normaliser is the ideal-gas
/// count N/V V_k, as usual, so N uniform random points have E[g_k] = (N - 1) / N exactly (not 1).
/// Refused (std::invalid_argument): an open axis (the shell volume near an open face is not that
/// of a sphere; the message names the axis), r_max <= 0 or r_max > half the shortest box length (the
/// minimum image would miss or double pairs), bins == 0, fewer than 2 points, a non-finite point.
RadialDistribution radial_distribution(std::span<const Vec3> x, const model::Box& box, double r_max, std::size_t bins);

/// Mean number of neighbours within r_max: n(r_max) = 4 pi rho int_0^r_max r^2 g(r) dr, with g taken
/// constant within each bin (the histogram's own integral: sum_k rho V_k g_k over whole bins, plus
/// the covered fraction 4 pi/3 (r_max^3 - r_k^3) of a partial last bin). With density = N/V of the
/// measured set this is exactly (pairs within the whole bins) * 2 / N. Refused: density <= 0,
/// r_max < 0 or beyond the last bin edge, an empty g.
double coordination_number(const RadialDistribution& g, double density, double r_max);

// --- bond-orientational order -------------------------------------------------------------------

/// Who the neighbours (bonds) of a particle are. cutoff > 0: every other particle with minimum-image
/// distance |r_ij| < cutoff. Otherwise the `nearest` nearest others (ties in distance broken by the
/// lower index, so the result is deterministic; in a lattice whose shell is cut by `nearest` the
/// choice is then arbitrary but reproducible).
struct NeighbourRule {
  std::size_t nearest = 12;
  double cutoff = 0.0;
};

struct BondOrder {
  int l = 6;
  double global = 0;                    ///< Q_l of the whole set
  std::vector<double> local;            ///< q_l(i); NaN for a particle without bonds
  double local_mean = 0;                ///< mean of q_l(i) over particles with bonds
  double local_std = 0;                 ///< its standard deviation (divisor n - 1; 0 for n = 1)
  std::vector<std::size_t> neighbours;  ///< the number of bonds N_b(i) of each particle
  std::size_t bonds = 0;                ///< sum of N_b(i) (each bond counted from both of its ends when symmetric)
};

/// Steinhardt, Nelson & Ronchetti, Phys. Rev. B 28, 784 (1983), with the bond r_ij = x_j - x_i
/// (minimum image) of every neighbour j of i (NeighbourRule):
///   q_lm(i) = (1/N_b(i)) sum_j Y_lm(r_ij),   q_l(i) = sqrt(4 pi / (2l+1) sum_{m=-l..l} |q_lm(i)|^2),
///   Q_lm = sum_i sum_j Y_lm(r_ij) / sum_i N_b(i) (over ALL bonds),  Q_l = sqrt(4 pi / (2l+1) sum_m |Q_lm|^2).
/// Y_lm from GSL's normalised associated Legendre functions (gsl_sf_legendre_sphPlm, Condon-Shortley
/// phase) times e^{i m phi}; |q_l,-m| = |q_lm|, so only m >= 0 are evaluated. Dimensionless,
/// rotation-invariant. Known values (12 nearest): fcc Q6 = 0.57452, hcp 0.48476.
/// Open axes are allowed (plain differences there). All pairs are examined (O(N^2)).
/// Refused: l < 0, no rule (nearest == 0 and cutoff <= 0), a non-finite cutoff, fewer than
/// nearest + 1 points, a neighbour distance (the cutoff, or the farthest of the `nearest`) above
/// half the shortest periodic length (the minimum image would then miss or double neighbours), a
/// non-finite point, and a set in which no particle has a bond.
BondOrder steinhardt(std::span<const Vec3> x, const model::Box& box, int l, const NeighbourRule& rule);

// --- mean-square displacement -------------------------------------------------------------------

struct MsdSeries {
  std::vector<double> lag, msd;
};

/// MSD(k frame_dt) for k = 1 .. min(max_lag, frames - 1), averaged over all origins o and particles i:
///   MSD(k) = < |d_i - <d>|^2 >,  d_i = x_i(o + k) - x_i(o),  <d> = the mean displacement of that pair of
/// frames (the centre-of-mass drift, removed per pair of frames). frames: unwrapped positions, all of
/// one length, at equal spacing frame_dt. N independent walkers of diffusion coefficient D give
/// E[MSD(t)] = 6 D t (1 - 1/N) (the drift removal takes one walker's worth). Refused: frames of
/// different lengths or empty, frame_dt <= 0.
MsdSeries origin_msd(const std::vector<std::vector<Vec3>>& frames, double frame_dt, std::size_t max_lag);

struct MsdFit {
  double D = 0;         ///< slope / 6 of the least-squares line MSD = a + 6 D t (with intercept)
  double r2 = 0;        ///< that line's coefficient of determination
  double exponent = 0;  ///< slope of log MSD against log t (lags with MSD > 0)
  double plateau = 0;   ///< mean MSD over the lags
  std::size_t points = 0;
};

/// Fits over the lags t with t_min <= t <= t_max (gsl_fit_linear, unweighted). D in length^2/time.
/// A random walk gives exponent 1; a caged set (bounded displacements) exponent 0 and plateau
/// 2 * 3 s^2 for independent jitter of variance s^2 per axis. Refused: fewer than 2 lags in the window
/// (or fewer than 2 with MSD > 0 for the exponent), lag and msd of different lengths.
MsdFit fit_msd(const MsdSeries& s, double t_min, double t_max = std::numeric_limits<double>::infinity());

// --- velocity autocorrelation -------------------------------------------------------------------

struct Vacf {
  std::vector<double> lag, c;
};

/// c(k frame_dt) = < (v_i(o) - V(o)) . (v_i(o + k) - V(o + k)) > / 3 for k = 0 .. min(max_lag, frames - 1),
/// averaged over particles i and origins o, V(o) = the mean velocity of frame o (the centre-of-mass
/// velocity, removed per frame). Units velocity^2; c(0) = kT/m per axis for an equilibrium fluid.
/// Refused: frames of different lengths or empty, frame_dt <= 0.
Vacf velocity_autocorrelation(const std::vector<std::vector<Vec3>>& velocities, double frame_dt, std::size_t max_lag);

/// D = int_0^t_max c(t) dt by the trapezoid rule over the lags t <= t_max (so up to the last lag not
/// beyond t_max, with a relative slack of 1e-9 for rounding; length^2/time). For c = c0 e^{-g t} sampled at h the rule
/// gives c0 (1 - e^{-g t_max}) / g * (g h / 2) coth(g h / 2), i.e. a relative excess (g h)^2 / 12 + O(h^4). Refused:
/// t_max < 0, a series whose first lag is not 0, lag and c of different lengths.
double green_kubo_d(const Vacf& c, double t_max);

}  // namespace pfsph
