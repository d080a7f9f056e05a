// Observables of structure and dynamics (core/structure.hpp) on lattices, an ideal gas and synthetic
// random walks / Ornstein-Uhlenbeck series whose answers are known in closed form. Every tolerance is
// derived in the comment beside it; every comparison is also shown to reject a wrong answer.
#define BOOST_TEST_MODULE structure
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/structure.hpp"

using namespace pfsph;

namespace {

#ifdef PFSPH_INSTRUMENTED  // -O0 coverage and sanitizer builds (tests/CMakeLists.txt): smaller sets
constexpr std::size_t kGas = 1500, kWalkers = 1000, kOu = 300;
#else
constexpr std::size_t kGas = 4000, kWalkers = 4000, kOu = 2000;
#endif

model::Box periodic_box(const Vec3& L) {
  model::Box b;
  b.lo = Vec3::Zero();
  b.hi = L;
  b.periodic = {true, true, true};
  return b;
}

/// Sites of a lattice: `basis` (in cell units) repeated over n cells of edge `cell` per axis.
std::vector<Vec3> lattice(const std::vector<Vec3>& basis, const Vec3& cell, const Eigen::Vector3i& n) {
  std::vector<Vec3> x;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        for (const Vec3& b : basis) x.push_back((Vec3(i, j, k) + b).cwiseProduct(cell));
  return x;
}

const std::vector<Vec3> kFcc = {{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}};
const std::vector<Vec3> kBcc = {{0, 0, 0}, {.5, .5, .5}};
const std::vector<Vec3> kSc = {{0, 0, 0}};
// hcp in its orthorhombic cell (a, sqrt3 a, c), c/a = sqrt(8/3) (ideal: all 12 neighbours at a):
// A layer (0,0,0), (1/2,1/2,0); B layer above the triangle centroids, (1/2,1/6,1/2), (0,2/3,1/2).
const std::vector<Vec3> kHcp = {{0, 0, 0}, {.5, .5, 0}, {.5, 1.0 / 6.0, .5}, {0, 2.0 / 3.0, .5}};
const Vec3 kHcpCell(1.0, std::sqrt(3.0), std::sqrt(8.0 / 3.0));

struct Crystal {
  std::vector<Vec3> x;
  model::Box box;
};
Crystal make(const std::vector<Vec3>& basis, const Vec3& cell, const Eigen::Vector3i& n) {
  return {lattice(basis, cell, n), periodic_box(cell.cwiseProduct(n.cast<double>()))};
}

double q_global(const Crystal& c, int l, std::size_t nearest) {
  return steinhardt(c.x, c.box, l, NeighbourRule{nearest, 0.0}).global;
}

std::vector<Vec3> uniform_gas(std::size_t n, double L, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, L);
  std::vector<Vec3> x(n);
  for (auto& p : x) p = Vec3(u(rng), u(rng), u(rng));
  return x;
}

}  // namespace

// --- Steinhardt order on lattices -------------------------------------------------------------
// Literature values (Steinhardt, Nelson & Ronchetti 1983, Table I; the 5-digit values as tabulated by
// Mickel et al., J. Chem. Phys. 138, 044501 (2013)), quoted to 5 decimals, so the tolerance is 1e-4
// (rounding 5e-6 plus headroom; the lattice computation itself is exact to ~1e-15). They were checked
// independently of GSL (mpmath's spherharm on the ideal neighbour shells): fcc Q4 0.190941 Q6 0.574524,
// hcp 0.097222 / 0.484762, bcc(8) Q6 0.628539, bcc(14) Q6 0.510688, sc Q6 0.353553 (= sqrt(2)/4).
constexpr double kTol = 1e-4;

BOOST_AUTO_TEST_CASE(steinhardt_q6_q4_of_perfect_lattices) {
  const Crystal fcc = make(kFcc, Vec3::Ones(), {4, 4, 4});
  const Crystal hcp = make(kHcp, kHcpCell, {4, 3, 3});
  const Crystal bcc = make(kBcc, Vec3::Ones(), {4, 4, 4});
  const Crystal sc = make(kSc, Vec3::Ones(), {6, 6, 6});
  const double fcc6 = q_global(fcc, 6, 12), hcp6 = q_global(hcp, 6, 12);
  const double bcc8 = q_global(bcc, 6, 8), bcc14 = q_global(bcc, 6, 14), sc6 = q_global(sc, 6, 6);
  const double fcc4 = q_global(fcc, 4, 12), hcp4 = q_global(hcp, 4, 12);
  BOOST_TEST(std::abs(fcc6 - 0.57452) < kTol, "fcc Q6 " << fcc6);
  BOOST_TEST(std::abs(hcp6 - 0.48476) < kTol, "hcp Q6 " << hcp6);
  BOOST_TEST(std::abs(bcc8 - 0.62854) < kTol, "bcc(8) Q6 " << bcc8);
  BOOST_TEST(std::abs(bcc14 - 0.51069) < kTol, "bcc(14) Q6 " << bcc14);
  BOOST_TEST(std::abs(sc6 - 0.35355) < kTol, "sc Q6 " << sc6);
  BOOST_TEST(std::abs(fcc4 - 0.19094) < kTol, "fcc Q4 " << fcc4);
  BOOST_TEST(std::abs(hcp4 - 0.09722) < kTol, "hcp Q4 " << hcp4);
  // The checks reject a wrong lattice: hcp is not fcc, bcc(14) not bcc(8), Q4 not Q6.
  BOOST_TEST(std::abs(hcp6 - 0.57452) > 10 * kTol);
  BOOST_TEST(std::abs(bcc14 - 0.62854) > 10 * kTol);
  BOOST_TEST(std::abs(fcc4 - 0.57452) > 10 * kTol);
  // In a perfect crystal every site has the same environment (hcp's two sites are related by
  // inversion, which leaves even-l harmonics unchanged): local q_l = global Q_l, no spread.
  const BondOrder h = steinhardt(hcp.x, hcp.box, 6, NeighbourRule{});
  BOOST_TEST(std::abs(h.local_mean - hcp6) < 1e-12);
  BOOST_TEST(h.local_std < 1e-12);
  BOOST_TEST(h.bonds == 12 * hcp.x.size());
  // The cutoff rule between the first (a/sqrt2) and second (a) fcc shells finds the same 12 bonds.
  const BondOrder fc = steinhardt(fcc.x, fcc.box, 6, NeighbourRule{0, 0.85});
  BOOST_TEST(std::abs(fc.global - fcc6) < 1e-12);
  for (std::size_t nb : fc.neighbours) BOOST_TEST(nb == 12u);
}

BOOST_AUTO_TEST_CASE(steinhardt_jittered_fcc_stays_crystalline) {
  // Gaussian jitter of 0.02 a per axis: the bonds (length 0.71 a) tilt by ~0.04 rad, which lowers
  // Q6 by a few per cent only; a liquid has Q6 ~ 1/sqrt(bonds) (next test), so > 0.5 separates them.
  Crystal fcc = make(kFcc, Vec3::Ones(), {4, 4, 4});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 0.02);
  for (auto& p : fcc.x) p += Vec3(n(rng), n(rng), n(rng));
  const BondOrder b = steinhardt(fcc.x, fcc.box, 6, NeighbourRule{});
  BOOST_TEST(b.global > 0.5, "jittered fcc Q6 " << b.global);
  BOOST_TEST(b.global < 0.57452);
  BOOST_TEST(b.local_mean > 0.5);
  BOOST_TEST(b.local_std > 0.0);
}

BOOST_AUTO_TEST_CASE(steinhardt_of_an_ideal_gas) {
  // Uniform random points, the cutoff rule. Given x_i, the other points are iid uniform, so the ones
  // within the cutoff are (given their number N_b) iid uniform in the ball: their bond directions
  // u_b are independent and isotropic. Then, by the addition theorem
  //   sum_m Y_lm(u) Y_lm*(u') = (2l+1)/(4 pi) P_l(u.u'),
  //   sum_m |q_lm|^2 = (2l+1)/(4 pi N_b^2) sum_{b,b'} P_l(u_b.u_b')  and  E[P_l(u_b.u_b')] = delta_bb',
  // so E[sum_m |q_lm|^2] = (2l+1)/(4 pi N_b), i.e. E[N_b q_l^2] = 1 exactly, particle by particle.
  // Its variance: N_b q_l^2 - 1 = (2/N_b) sum_{b<b'} P_l(u_b.u_b'), terms uncorrelated, E[P_l^2] =
  // 1/(2l+1), so Var = 2 (N_b - 1)/(N_b (2l+1)) < 2/(2l+1). Particles are correlated only when within
  // 2 r_c of each other (they share points), about 8 <N_b> others; Cauchy-Schwarz bounds each
  // covariance by the variance, so Var(mean) <= (1 + 8 <N_b>) 2/(2l+1) / N — generous, derived.
  const double L = 10.0;
  const auto x = uniform_gas(kGas, L, 7);
  const model::Box box = periodic_box(Vec3::Constant(L));
  const double rho = static_cast<double>(kGas) / (L * L * L);
  const double rc = std::cbrt(12.0 * 3.0 / (4.0 * std::numbers::pi * rho));  // <N_b> = 12
  const int l = 6;
  const BondOrder b = steinhardt(x, box, l, NeighbourRule{0, rc});
  double mean = 0.0, with = 0.0, nb_mean = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    nb_mean += static_cast<double>(b.neighbours[i]);
    if (b.neighbours[i] == 0) continue;
    mean += static_cast<double>(b.neighbours[i]) * b.local[i] * b.local[i];
    with += 1.0;
  }
  mean /= with;
  nb_mean /= static_cast<double>(x.size());
  const double sd = std::sqrt((1.0 + 8.0 * nb_mean) * 2.0 / (2.0 * l + 1.0) / with);
  BOOST_TEST(std::abs(mean - 1.0) < 4.0 * sd, "E[N_b q6^2] = " << mean << ", bound 4 sd = " << 4.0 * sd);
  // Global Q6: the bonds are pairwise uncorrelated in the same way (E[Y_lm] = 0; pairs sharing a point
  // are independent given it), each unordered bond counted from both ends (Y_lm(-u) = Y_lm(u) for even l):
  // E[Q_l^2] = 2 / bonds. The brief's bound 5/sqrt(bonds) is Q^2 bonds/2 < 12.5, i.e. chi^2_13 < 162.
  const double qmax = 5.0 / std::sqrt(static_cast<double>(b.bonds));
  BOOST_TEST(b.global < qmax, "gas Q6 " << b.global << " bound " << qmax);
  // The same checks reject a crystal: fcc with the same rule has N_b q6^2 = 12 * 0.33 = 3.96, Q6 = 0.57.
  const Crystal fcc = make(kFcc, Vec3::Ones(), {4, 4, 4});
  const BondOrder c = steinhardt(fcc.x, fcc.box, l, NeighbourRule{0, 0.85});
  BOOST_TEST(std::abs(12.0 * c.local[0] * c.local[0] - 1.0) > 4.0 * sd);
  BOOST_TEST(c.global > 5.0 / std::sqrt(static_cast<double>(c.bonds)));
}

BOOST_AUTO_TEST_CASE(steinhardt_refuses) {
  const Crystal fcc = make(kFcc, Vec3::Ones(), {2, 2, 2});  // L = 2: half = 1
  BOOST_CHECK_THROW(steinhardt(fcc.x, fcc.box, 6, NeighbourRule{0, 1.2}), std::invalid_argument);
  BOOST_CHECK_THROW(steinhardt(fcc.x, fcc.box, 6, NeighbourRule{0, 0.0}), std::invalid_argument);
  BOOST_CHECK_THROW(steinhardt(fcc.x, fcc.box, -1, NeighbourRule{}), std::invalid_argument);
  BOOST_CHECK_THROW(steinhardt(fcc.x, fcc.box, 6, NeighbourRule{40, 0.0}), std::invalid_argument);  // 32 points
  BOOST_CHECK_THROW(steinhardt(fcc.x, fcc.box, 6, NeighbourRule{0, 0.1}), std::invalid_argument);   // no bonds
  BOOST_CHECK_NO_THROW(steinhardt(fcc.x, fcc.box, 6, NeighbourRule{}));
}

// --- g(r) and coordination --------------------------------------------------------------------

namespace {
/// Bins of g outside expected +- 4 sd, sd from the binomial count (see the test below).
std::size_t bins_outside(const RadialDistribution& g, double shell_scale_error_at_first_bin = 0.0) {
  const double n = static_cast<double>(g.particles), V = g.volume;
  const double M = n * (n - 1.0) / 2.0;
  std::size_t bad = 0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double r0 = k * g.dr, r1 = (k + 1) * g.dr;
    const double shell = 4.0 / 3.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0);
    const double p = shell / V;
    const double norm = 2.0 * V / (n * n * shell);  // g_k = norm n_k
    const double expected = norm * M * p, sd = norm * std::sqrt(M * p * (1.0 - p));
    double gk = g.g[k];
    if (shell_scale_error_at_first_bin != 0.0) {  // g normalised with the midpoint shell 4 pi r^2 dr instead
      const double rc = 0.5 * (r0 + r1);
      gk *= shell / (4.0 * std::numbers::pi * rc * rc * g.dr);
    }
    if (std::abs(gk - expected) > 4.0 * sd) ++bad;
  }
  return bad;
}
}  // namespace

BOOST_AUTO_TEST_CASE(radial_distribution_of_an_ideal_gas) {
  // N uniform points on the torus: for r_max <= L/2 the minimum-image displacement of a pair is
  // uniform on the cube [-L/2, L/2)^3, so a pair lands in bin k with probability p_k = V_k / V exactly.
  // The M = N(N-1)/2 pair indicators are pairwise independent (pairs sharing a point are independent
  // given it), so the count n_k has the binomial variance M p_k (1 - p_k) exactly, and g_k = 2 n_k
  // V/(N^2 V_k) has mean (N-1)/N and sd 2 V sqrt(M p_k (1-p_k))/(N^2 V_k). Every bin within 4 sd.
  const double L = 10.0;
  const auto x = uniform_gas(kGas, L, 3);
  const model::Box box = periodic_box(Vec3::Constant(L));
  const RadialDistribution g = radial_distribution(x, box, 5.0, 25);
  BOOST_TEST(g.g.size() == 25u);
  BOOST_TEST(std::abs(g.r[0] - 0.1) < 1e-15);
  BOOST_TEST(bins_outside(g) == 0u);
  // The check rejects the common midpoint-shell normalisation (4 pi r_c^2 dr: 33 % off in bin 0).
  BOOST_TEST(bins_outside(g, 1.0) > 0u);
  // Coordination of the gas: 4 pi rho int r^2 g = (pairs within r) 2 / N, mean rho 4/3 pi r^3 (N-1)/N,
  // binomial sd as above; at r = 2: 134 neighbours, sd 0.2.
  const double n = static_cast<double>(kGas), rho = n / (L * L * L);
  const double p = 4.0 / 3.0 * std::numbers::pi * 8.0 / (L * L * L), M = n * (n - 1.0) / 2.0;
  const double z = coordination_number(g, rho, 2.0);
  BOOST_TEST(std::abs(z - 2.0 * M * p / n) < 4.0 * 2.0 * std::sqrt(M * p * (1 - p)) / n, "z(2) = " << z);
}

BOOST_AUTO_TEST_CASE(radial_distribution_of_fcc_counts_its_shells) {
  // fcc, a = 1: 12 neighbours at a/sqrt2 = 0.707, 6 at a, 24 at 1.225. Whole bins of 0.01: the
  // coordination number is the exact neighbour count, to rounding.
  const Crystal fcc = make(kFcc, Vec3::Ones(), {4, 4, 4});
  const RadialDistribution g = radial_distribution(fcc.x, fcc.box, 2.0, 200);
  const double rho = 4.0;
  BOOST_TEST(std::abs(coordination_number(g, rho, 0.85) - 12.0) < 1e-9);
  BOOST_TEST(std::abs(coordination_number(g, rho, 1.1) - 18.0) < 1e-9);
  BOOST_TEST(std::abs(coordination_number(g, rho, 0.6)) < 1e-12);  // nothing inside the first shell
  // g is zero between the shells and the first shell sits in the bin holding 0.7071
  BOOST_TEST(g.g[75] == 0.0);
  BOOST_TEST(g.g[70] > 0.0);
  // wrong answers rejected: 12 is not 18 (the second shell is counted)
  BOOST_TEST(std::abs(coordination_number(g, rho, 1.1) - 12.0) > 1.0);
}

BOOST_AUTO_TEST_CASE(radial_distribution_refuses) {
  const Crystal fcc = make(kFcc, Vec3::Ones(), {4, 4, 4});
  model::Box open = fcc.box;
  open.periodic[1] = false;
  try {
    radial_distribution(fcc.x, open, 1.0, 10);
    BOOST_FAIL("an open axis must be refused");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("axis y") != std::string::npos, e.what());
  }
  BOOST_CHECK_THROW(radial_distribution(fcc.x, fcc.box, 2.01, 10), std::invalid_argument);
  BOOST_CHECK_THROW(radial_distribution(fcc.x, fcc.box, 1.0, 0), std::invalid_argument);
  BOOST_CHECK_THROW(radial_distribution(std::span(fcc.x).first(1), fcc.box, 1.0, 10), std::invalid_argument);
  const RadialDistribution g = radial_distribution(fcc.x, fcc.box, 1.0, 10);
  BOOST_CHECK_THROW(coordination_number(g, 4.0, 1.5), std::invalid_argument);
  BOOST_CHECK_THROW(coordination_number(g, 0.0, 0.5), std::invalid_argument);
}

// --- MSD ---------------------------------------------------------------------------------------

namespace {
// A generous but derived bound on the fit's statistical error: the fitted slope is a linear combination
// sum_k w_k MSD_k of the lags used (w_k = (t_k - tbar)/S_tt), so sd(slope) <= sum_k |w_k| sd(MSD_k)
// (Cauchy-Schwarz: full correlation between lags, the worst case). For Gaussian displacements of
// variance s_k^2 per axis, |d|^2 = s_k^2 chi^2_3 has sd/mean = sqrt(6)/3; averaged over N independent
// particles (and over origins, which can only lower it) sd(MSD_k) <= r MSD_k with r = sqrt(6)/(3 sqrt N).
// The O(1/N) correlation that the drift removal puts between particles is neglected.
struct Bound {
  double slope = 0, exponent = 0;
};
Bound fit_bound(const MsdSeries& expected, double t_min, double t_max, std::size_t n) {
  const double r = std::sqrt(6.0) / (3.0 * std::sqrt(static_cast<double>(n)));
  std::vector<double> t, m, lt;
  for (std::size_t k = 0; k < expected.lag.size(); ++k)
    if (expected.lag[k] >= t_min && expected.lag[k] <= t_max) {
      t.push_back(expected.lag[k]);
      m.push_back(expected.msd[k]);
      lt.push_back(std::log(expected.lag[k]));
    }
  const auto weights_bound = [&](const std::vector<double>& x, bool relative) {
    double xb = 0.0;
    for (double v : x) xb += v;
    xb /= static_cast<double>(x.size());
    double sxx = 0.0;
    for (double v : x) sxx += (v - xb) * (v - xb);
    double s = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) s += std::abs((x[k] - xb) / sxx) * r * (relative ? 1.0 : m[k]);
    return s;
  };
  return {weights_bound(t, false), weights_bound(lt, true)};  // d log MSD = dMSD / MSD (first order)
}
}  // namespace

BOOST_AUTO_TEST_CASE(msd_of_a_random_walk) {
  // N walkers, Gaussian steps of variance 2 D dt per axis: E[MSD(t)] = 6 D t (1 - 1/N) (drift removal).
  const double D = 0.5, dt = 1.0;
  const std::size_t frames = 200, max_lag = 20;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> step(0.0, std::sqrt(2.0 * D * dt));
  std::vector<std::vector<Vec3>> x(frames, std::vector<Vec3>(kWalkers));
  for (std::size_t i = 0; i < kWalkers; ++i) x[0][i] = Vec3(step(rng), step(rng), step(rng));
  for (std::size_t f = 1; f < frames; ++f)
    for (std::size_t i = 0; i < kWalkers; ++i) x[f][i] = x[f - 1][i] + Vec3(step(rng), step(rng), step(rng));
  const MsdSeries s = origin_msd(x, dt, max_lag);
  BOOST_TEST(s.lag.size() == max_lag);
  BOOST_TEST(s.lag[0] == dt);
  const MsdFit fit = fit_msd(s, 1.0, 20.0);
  BOOST_TEST(fit.points == 20u);
  const double bias = 1.0 - 1.0 / static_cast<double>(kWalkers);
  MsdSeries expected = s;
  for (std::size_t k = 0; k < s.lag.size(); ++k) expected.msd[k] = 6.0 * D * s.lag[k] * bias;
  const Bound b = fit_bound(expected, 1.0, 20.0, kWalkers);
  const double D_sd = b.slope / 6.0;
  BOOST_TEST(std::abs(fit.D - D * bias) < 4.0 * D_sd, "D = " << fit.D << " bound 4 sd = " << 4.0 * D_sd);
  BOOST_TEST(std::abs(fit.exponent - 1.0) < 4.0 * b.exponent,
             "exponent " << fit.exponent << " bound " << 4.0 * b.exponent);
  BOOST_TEST(fit.r2 > 0.99);
  // rejected: a walk 15 % faster (4 sd is 7.7 % at N = 4000), or 10 sd faster where the instrumented
  // build's smaller N makes 15 % less than 8 sd; and a caged exponent
  const double faster = std::max(0.15, 10.0 * D_sd / (D * bias));
  BOOST_TEST(std::abs(fit.D - (1.0 + faster) * D * bias) > 4.0 * D_sd);
  BOOST_TEST(std::abs(fit.exponent - 0.0) > 4.0 * b.exponent);
  // the window selects lags: [5, 10] has 6 points
  BOOST_TEST(fit_msd(s, 5.0, 10.0).points == 6u);
  BOOST_CHECK_THROW(fit_msd(s, 30.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(msd_of_a_caged_set) {
  // Points jittered independently (every frame) around fixed sites, variance s^2 per axis: the
  // displacement between any two frames is Gaussian of variance 2 s^2 per axis, so MSD(k) =
  // 6 s^2 (1 - 1/N) for every k >= 1: exponent 0, plateau 6 s^2 (1 - 1/N); bounds as for the walk.
  const double s2 = 0.01;
  const std::size_t frames = 100, max_lag = 20;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> site(0.0, 10.0);
  std::normal_distribution<double> jit(0.0, std::sqrt(s2));
  std::vector<Vec3> sites(kWalkers);
  for (auto& p : sites) p = Vec3(site(rng), site(rng), site(rng));
  std::vector<std::vector<Vec3>> x(frames, std::vector<Vec3>(kWalkers));
  for (auto& fr : x)
    for (std::size_t i = 0; i < kWalkers; ++i) fr[i] = sites[i] + Vec3(jit(rng), jit(rng), jit(rng));
  const MsdSeries s = origin_msd(x, 1.0, max_lag);
  const MsdFit fit = fit_msd(s, 1.0);
  const double plateau = 6.0 * s2 * (1.0 - 1.0 / static_cast<double>(kWalkers));
  MsdSeries expected = s;
  for (double& m : expected.msd) m = plateau;
  const Bound b = fit_bound(expected, 1.0, 20.0, kWalkers);
  const double r = std::sqrt(6.0) / (3.0 * std::sqrt(static_cast<double>(kWalkers)));
  BOOST_TEST(std::abs(fit.exponent) < 4.0 * b.exponent, "exponent " << fit.exponent);
  BOOST_TEST(std::abs(fit.plateau - plateau) < 4.0 * r * plateau, "plateau " << fit.plateau);
  BOOST_TEST(std::abs(fit.D) < 4.0 * b.slope / 6.0);
  // rejected: a diffusive exponent, and the plateau of 3 s^2 (forgetting that both ends jitter)
  BOOST_TEST(std::abs(fit.exponent - 1.0) > 4.0 * b.exponent);
  BOOST_TEST(std::abs(fit.plateau - 0.5 * plateau) > 4.0 * r * plateau);
}

BOOST_AUTO_TEST_CASE(msd_and_vacf_refuse) {
  std::vector<std::vector<Vec3>> ragged = {std::vector<Vec3>(3, Vec3::Zero()), std::vector<Vec3>(2, Vec3::Zero())};
  BOOST_CHECK_THROW(origin_msd(ragged, 1.0, 1), std::invalid_argument);
  BOOST_CHECK_THROW(velocity_autocorrelation(ragged, 1.0, 1), std::invalid_argument);
  std::vector<std::vector<Vec3>> ok(3, std::vector<Vec3>(2, Vec3::Zero()));
  BOOST_CHECK_THROW(origin_msd(ok, 0.0, 1), std::invalid_argument);
  BOOST_CHECK_THROW(origin_msd({}, 1.0, 1), std::invalid_argument);
  BOOST_CHECK_THROW(green_kubo_d(Vacf{{1.0, 2.0}, {1.0, 1.0}}, 1.0), std::invalid_argument);
  BOOST_CHECK_THROW(green_kubo_d(Vacf{{0.0, 1.0}, {1.0, 1.0}}, -1.0), std::invalid_argument);
  BOOST_TEST(green_kubo_d(Vacf{{0.0, 1.0, 2.0}, {1.0, 1.0, 3.0}}, 1.5) == 1.0);  // stops at the last lag <= t_max
}

// --- VACF and Green-Kubo on an Ornstein-Uhlenbeck series ---------------------------------------

BOOST_AUTO_TEST_CASE(vacf_green_kubo_and_msd_of_an_ou_process) {
  // v_{n+1} = a v_n + sqrt(kT (1 - a^2)) xi, a = e^{-g h}, v_0 ~ N(0, kT): stationary, C(n) = kT a^|n|
  // per axis. With the centre-of-mass velocity removed, E[c(k h)] = kT a^k (1 - 1/N) exactly.
  const double kT = 1.0, g = 1.0, h = 0.1, a = std::exp(-g * h);
  const std::size_t F = 1000, K = 80;  // lags to t = 8 (a^K = 3.4e-4)
  std::mt19937_64 rng(13);
  std::normal_distribution<double> xi(0.0, 1.0);
  const double kick = std::sqrt(kT * (1.0 - a * a)), v0 = std::sqrt(kT);
  std::vector<std::vector<Vec3>> v(F, std::vector<Vec3>(kOu));
  for (auto& p : v[0]) p = v0 * Vec3(xi(rng), xi(rng), xi(rng));
  for (std::size_t f = 1; f < F; ++f)
    for (std::size_t i = 0; i < kOu; ++i) v[f][i] = a * v[f - 1][i] + kick * Vec3(xi(rng), xi(rng), xi(rng));
  const Vacf c = velocity_autocorrelation(v, h, K);
  BOOST_TEST(c.lag.size() == K + 1);
  BOOST_TEST(c.lag[0] == 0.0);
  const double n = static_cast<double>(kOu), bias = 1.0 - 1.0 / n;

  // The estimator's exact variance (Isserlis) for one particle and axis: for lags k, j
  //   Cov(c_k, c_j) = sum_{o,p} [C(p-o) C(p-o+j-k) + C(p-o+j) C(p-o-k)] / ((F-k)(F-j)),
  // grouped by d = p - o; then / (3 N) for 3 axes and N independent particles (drift removal: O(1/N)).
  std::vector<double> pw(2 * F + 2 * K + 2);
  for (std::size_t m = 0; m < pw.size(); ++m) pw[m] = kT * std::pow(a, static_cast<double>(m));
  const auto C = [&](long m) { return pw[static_cast<std::size_t>(std::labs(m))]; };
  const auto cov = [&](long k, long j) {
    const long f = static_cast<long>(F);
    double s = 0.0;
    for (long d = -(f - 1 - k); d <= f - 1 - j; ++d) {
      const long lo = std::max(0L, -d), hi = std::min(f - 1 - k, f - 1 - j - d);
      if (hi < lo) continue;
      s += static_cast<double>(hi - lo + 1) * (C(d) * C(d + j - k) + C(d + j) * C(d - k));
    }
    return s / (static_cast<double>(f - k) * static_cast<double>(f - j)) / (3.0 * n);
  };
  // c(0) and c(t) at a few lags, each within 4 sd
  for (long k : {0L, 5L, 10L, 20L}) {
    const double expected = kT * std::pow(a, static_cast<double>(k)) * bias, sd = std::sqrt(cov(k, k));
    BOOST_TEST(std::abs(c.c[static_cast<std::size_t>(k)] - expected) < 4.0 * sd,
               "c(" << k << ") = " << c.c[static_cast<std::size_t>(k)] << " expected " << expected);
  }
  BOOST_TEST(std::abs(c.c[0] - kT) < 0.05 * kT);  // c(0) = kT (the wrong 3 kT of a missing /3 fails)

  // Green-Kubo to T = K h: the trapezoid of kT a^k is kT (1 - a^K) (h/2) coth(g h/2) (closed form), i.e.
  // kT/g times (1 - e^{-g T}) (truncation, -3.4e-4) times (g h/2) coth(g h/2) = 1 + (g h)^2/12 + ...
  // (the trapezoid rule's excess, +8.3e-4 at g h = 0.1).
  const double T = static_cast<double>(K) * h;
  const double trap = kT * (1.0 - std::pow(a, static_cast<double>(K))) * (0.5 * h) * (1.0 + a) / (1.0 - a);
  BOOST_TEST(std::abs(trap - kT / g * (1.0 - std::exp(-g * T)) * (0.5 * g * h) / std::tanh(0.5 * g * h)) < 1e-12);
  double var = 0.0;  // Var(D_GK) = h^2 sum_kj w_k w_j Cov(c_k, c_j), trapezoid weights 1/2 at the ends
  for (long k = 0; k <= static_cast<long>(K); ++k)
    for (long j = 0; j <= static_cast<long>(K); ++j) {
      const double wk = (k == 0 || k == static_cast<long>(K)) ? 0.5 : 1.0;
      const double wj = (j == 0 || j == static_cast<long>(K)) ? 0.5 : 1.0;
      var += h * h * wk * wj * cov(k, j);
    }
  const double gk_sd = std::sqrt(var);
  const double D_gk = green_kubo_d(c, T);
  BOOST_TEST(std::abs(D_gk - trap * bias) < 4.0 * gk_sd,
             "D_GK " << D_gk << " expected " << trap * bias << " 4 sd " << 4.0 * gk_sd);
  // against kT/g itself: the known systematic (truncation, trapezoid, drift removal) plus 4 sd
  BOOST_TEST(std::abs(D_gk - kT / g) < std::abs(trap * bias - kT / g) + 4.0 * gk_sd);
  // rejected: a D 10 % off (the sd is about 1.7 % at N = 2000)
  BOOST_TEST(std::abs(D_gk - 1.1 * kT / g) > std::abs(trap * bias - kT / g) + 4.0 * gk_sd);

  // Positions integrated from the same velocities, x_{n+1} = x_n + h v_n, every 5th step a frame: the
  // MSD per axis is h^2 sum_{|m|<k} (k - |m|) C(m) (1 - 1/N) (exact, the drift removed), whose long-time
  // slope 2 kT (h/2)(1+a)/(1-a) is the trapezoid's D: both estimates of D share the same limit.
  const std::size_t every = 5, lag_max = 30;
  std::vector<std::vector<Vec3>> x;
  std::vector<Vec3> pos(kOu, Vec3::Zero());
  for (std::size_t f = 0; f < F; ++f) {
    if (f % every == 0) x.push_back(pos);
    for (std::size_t i = 0; i < kOu; ++i) pos[i] += h * v[f][i];
  }
  const double fdt = static_cast<double>(every) * h;
  const MsdSeries s = origin_msd(x, fdt, lag_max);
  MsdSeries expected = s;
  for (std::size_t q = 0; q < s.lag.size(); ++q) {
    const long k = static_cast<long>((q + 1) * every);
    double sum = 0.0;
    for (long m = -(k - 1); m <= k - 1; ++m) sum += static_cast<double>(k - std::labs(m)) * C(m);
    expected.msd[q] = 3.0 * h * h * sum * bias;
  }
  // from 5 relaxation times: the exact MSD is linear there but for 6 kT h^2 a^(k+1)/(1-a)^2 (0.04 at t = 5),
  // which tilts the fitted D by about 2e-4 kT/g
  const double t0 = 5.0, t1 = 15.0;
  const MsdFit fit = fit_msd(s, t0, t1);
  const MsdFit fit_expected = fit_msd(expected, t0, t1);  // the fit is linear in the MSD: its exact mean
  const double msd_sd = fit_bound(expected, t0, t1, kOu).slope / 6.0;
  BOOST_TEST(std::abs(fit.D - fit_expected.D) < 4.0 * msd_sd, "D_MSD " << fit.D << " expected " << fit_expected.D);
  BOOST_TEST(std::abs(fit_expected.D - trap * bias) < 1e-3 * kT / g);  // the two limits agree (to the window)
  // the two estimates of D agree within their errors (correlated: the sum of the sds bounds the difference's sd)
  BOOST_TEST(std::abs(fit.D - D_gk) < std::abs(fit_expected.D - trap * bias) + 4.0 * (msd_sd + gk_sd),
             "D_MSD " << fit.D << " D_GK " << D_gk);
  // the exponent over the window is that of the exact MSD (6 D t minus the ballistic offset: above 1)
  const double ex_sd = fit_bound(expected, t0, t1, kOu).exponent;
  BOOST_TEST(std::abs(fit.exponent - fit_expected.exponent) < 4.0 * ex_sd,
             "exponent " << fit.exponent << " expected " << fit_expected.exponent);
}
