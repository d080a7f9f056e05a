// Thermal noise (eq. 15-16, model.md §7): the counter-based stream (same key, same numbers; moments;
// independence across steps and pairs), the covariance of both variants, and the friction-noise
// balance of two particles.
#define BOOST_TEST_MODULE noise
#include <boost/test/unit_test.hpp>

#include <numeric>

#include "model/noise.hpp"
#include "model/pair.hpp"
#include "reference/reference_backend.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

BOOST_AUTO_TEST_CASE(same_key_same_numbers_and_order_free) {
  const PairRandom a(42, 1000), b(42, 1000);
  BOOST_TEST((a.normals4(3, 17) == b.normals4(3, 17)));
  BOOST_TEST((a.normals4(3, 17) == a.normals4(17, 3)));  // keyed by (min id, max id)
  BOOST_TEST((a.normals4(3, 17) != PairRandom(42, 1001).normals4(3, 17)));
  BOOST_TEST((a.normals4(3, 17) != PairRandom(43, 1000).normals4(3, 17)));
  BOOST_TEST((a.normals4(3, 17) != a.normals4(3, 18)));
  BOOST_TEST((a.normals4(3, 17, 0) != a.normals4(3, 17, 1)));
}

BOOST_AUTO_TEST_CASE(moments_of_the_stream) {
  // 4e5 normals: mean within 5 sigma of 0 (sigma = 1/sqrt(n)), variance within 5 sigma of 1
  // (sigma = sqrt(2/n)), fourth moment within 5 sigma of 3 (sigma = sqrt(96/n)).
  const std::size_t pairs = 100000;
  double s1 = 0, s2 = 0, s4 = 0;
  const PairRandom r(7, 3);
  for (std::uint32_t k = 0; k < pairs; ++k)
    for (double x : r.normals4(k, k + 1 + k % 7)) {
      s1 += x;
      s2 += x * x;
      s4 += x * x * x * x;
    }
  const double n = 4.0 * pairs;
  BOOST_TEST(std::abs(s1 / n) < 5.0 / std::sqrt(n));
  BOOST_TEST(std::abs(s2 / n - 1.0) < 5.0 * std::sqrt(2.0 / n));
  BOOST_TEST(std::abs(s4 / n - 3.0) < 5.0 * std::sqrt(96.0 / n));
}

BOOST_AUTO_TEST_CASE(independence_across_steps_pairs_and_components) {
  // Correlation coefficients between consecutive steps, neighbouring pairs and the components of
  // one draw: each within 5/sqrt(n) of zero.
  const std::size_t n = 100000;
  double cs = 0, cp = 0, cc = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto a = PairRandom(9, k).normals4(1, 2);
    const auto b = PairRandom(9, k + 1).normals4(1, 2);
    const auto c = PairRandom(9, 5).normals4(k, k + 1);
    const auto d = PairRandom(9, 5).normals4(k + 1, k + 2);
    cs += a[0] * b[0];
    cp += c[0] * d[0];
    cc += a[0] * a[1] + a[2] * a[3] + a[1] * a[2];
  }
  BOOST_TEST(std::abs(cs / n) < 5.0 / std::sqrt(n));
  BOOST_TEST(std::abs(cp / n) < 5.0 / std::sqrt(n));
  BOOST_TEST(std::abs(cc / (3.0 * n)) < 5.0 / std::sqrt(3.0 * n));
}

namespace {

/// Covariance of the noise acceleration of one pair over many steps, divided by the consistent
/// variant's per-component variance 4 kT mu W'(-1)/(rho^2 r dt).
Eigen::Matrix3d noise_covariance(NoiseVariant v, const Vec3& rij, std::size_t samples) {
  PairContext c;
  c.kT = 1.0;
  c.mu = 1.0;
  c.noise = v;
  c.inv_sqrt_dt = 1.0;
  const double r = rij.norm();
  const Vec3 zero = Vec3::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const EffectSet e = EffectSet{}.with(Effect::noise);
  for (std::size_t s = 0; s < samples; ++s) {
    c.random = PairRandom(1, s);
    const Vec3 a = pair_acceleration(e, c, rij, r, PairSide{zero, 1.0, 0.0, 0}, PairSide{zero, 1.0, 0.0, 1}, false);
    cov += a * a.transpose();
  }
  const double expected = 4.0 * (-c.kernel.dW(r)) / r;
  return cov / (static_cast<double>(samples) * expected);
}

}  // namespace

BOOST_AUTO_TEST_CASE(consistent_variant_is_isotropic_with_the_fdt_variance) {
  const std::size_t n = 200000;
  const Eigen::Matrix3d cov = noise_covariance(NoiseVariant::consistent, Vec3(0.3, 0.1, -0.2), n);
  // each diagonal entry: sample variance of a unit normal, sigma = sqrt(2/n); off-diagonal 1/sqrt(n)
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) BOOST_TEST(std::abs(cov(a, b) - (a == b ? 1.0 : 0.0)) < 5.0 * std::sqrt(2.0 / n));
}

BOOST_AUTO_TEST_CASE(paper_variant_has_covariance_I_plus_eeT_over_3) {
  // model.md §7: eq. 15-16 give (I + e e^T/3) times the required covariance, so the trace is 10/3
  // instead of 3 (the kinetic temperature settles near 10/9 T*).
  const std::size_t n = 200000;
  const Vec3 rij(0.3, 0.1, -0.2);
  const Vec3 e = rij.normalized();
  const Eigen::Matrix3d cov = noise_covariance(NoiseVariant::paper, rij, n);
  const Eigen::Matrix3d expect = Eigen::Matrix3d::Identity() + e * e.transpose() / 3.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) BOOST_TEST(std::abs(cov(a, b) - expect(a, b)) < 5.0 * std::sqrt(2.0 * 1.34 / n));
  BOOST_TEST(std::abs(cov.trace() / 3.0 - 10.0 / 9.0) < 0.01);
}

BOOST_AUTO_TEST_CASE(two_particle_friction_noise_balance) {
  // Two particles with only viscosity and noise: their relative velocity is an Ornstein-Uhlenbeck
  // process whose stationary variance per component is kT/(m/2) = 2 kT/m (equipartition of the
  // relative coordinate, reduced mass m/2).
  // Friction rate of the relative velocity: 2 gamma/m, gamma = -2 mu m^2 W'/(rho^2 r) ~ 7.3 at
  // mu = 10, r = 0.5, rho ~ 5.3: rate ~ 14.5, correlation time ~ 0.07. With dt = 0.002 the
  // discretisation bias of the variance is of order rate * dt / 2 ~ 1.5 % (first-order in dt for a
  // velocity-Verlet OU step); statistical error from 40 blocks of the 3 components.
  model::Box box;
  box.hi = Vec3::Constant(3.0);
  box.periodic = {true, true, true};
  ParticleSet p;
  p.add(Kind::fluid, Vec3(1.25, 1.5, 1.5));
  p.add(Kind::fluid, Vec3(1.75, 1.5, 1.5));
  RunConfig cfg = test::config(box, test::effects({Effect::viscosity, Effect::noise}));
  cfg.params.mu = 10.0;
  cfg.params.kT = 1e-4;
  cfg.integrator.dt = 0.002;
  cfg.seed = 2024;
  Simulation sim(cfg, p, std::make_unique<ReferenceBackend>());
  sim.initialize();
  const int burn = 2000, steps = 200000, blocks = 40;
  for (int s = 0; s < burn; ++s) sim.step();
  std::vector<double> block(blocks, 0.0);
  double rmax = 0.0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const Vec3 dv = sim.particles().v[0] - sim.particles().v[1];
    block[static_cast<std::size_t>(s / (steps / blocks))] += dv.squaredNorm() / 3.0;
    rmax = std::max(rmax, box.displacement(sim.particles().x[0], sim.particles().x[1]).norm());
  }
  for (auto& b : block) b /= steps / blocks;
  const double mean = std::accumulate(block.begin(), block.end(), 0.0) / blocks;
  double var = 0.0;
  for (double b : block) var += (b - mean) * (b - mean);
  const double sem = std::sqrt(var / (blocks - 1) / blocks);
  const double target = 2.0 * 1e-4 / 1.0;
  BOOST_TEST_MESSAGE("relative-velocity variance " << mean << " +- " << sem << ", target " << target << ", max r "
                                                   << rmax);
  BOOST_TEST(rmax < 1.0);  // the pair stayed in range (otherwise the test measured nothing)
  BOOST_TEST(std::abs(mean - target) < 4.0 * sem + 0.03 * target);
  // The same check rejects a noise amplitude off by 10/9 (the paper variant's heating):
  BOOST_TEST(std::abs(mean * 10.0 / 9.0 - target) > 4.0 * sem + 0.03 * target);
}
