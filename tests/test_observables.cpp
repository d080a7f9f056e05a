// Observables (model.md §10) on synthetic particle sets with known answers.
#define BOOST_TEST_MODULE observables
#include <boost/test/unit_test.hpp>

#include <numbers>

#include "core/observables.hpp"
#include "reference/reference_backend.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

BOOST_AUTO_TEST_CASE(virial_pressure_of_a_moving_ideal_gas) {
  // No pair forces: P0 = sum m v^2 / (3 V) exactly, over the particles inside r_v.
  model::Box box;
  box.hi = Vec3::Constant(10.0);
  ParticleSet p;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  double kin = 0.0;
  const Vec3 c(5, 5, 5);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 x(u(rng), u(rng), u(rng)), v(u(rng) - 5, u(rng) - 5, u(rng) - 5);
    p.add(Kind::fluid, x, v);
    if ((x - c).norm() < 3.0) kin += v.squaredNorm();
  }
  const std::vector<Vec3> virial(p.size(), Vec3::Zero());
  const double V = 4.0 / 3.0 * std::numbers::pi * 27.0;
  BOOST_TEST(std::abs(virial_pressure(p, virial, box, c, 3.0, 1.0) - kin / (3.0 * V)) < 1e-12 * kin / V);
  // a wrong normalisation (the paper's 1/(8 r^3), no pi) is distinguishable
  BOOST_TEST(std::abs(kin / (8.0 * 27.0) - kin / (3.0 * V)) > 0.05 * kin / (3.0 * V));
}

BOOST_AUTO_TEST_CASE(virial_pressure_of_a_uniform_bulk_equals_the_eos_pressure) {
  // For a uniform lattice the SPH pressure term's virial is sum_j r W'(r) ~ -3 n (by parts), so the
  // virial pressure equals the EOS pressure. Error budget: the sphere holds N_in sites instead of
  // n V (the estimator scales with N_in/(n V)), plus the lattice-sum error of sum r W' (< 1 %).
  model::Box box;
  ParticleSet p = test::periodic_fluid(7, 0.0, 1, box);
  RunConfig cfg = test::config(box, test::effects({Effect::pressure}));
  cfg.params.eos.rho0 = 38.0;
  cfg.params.rho0_explicit = true;
  Simulation sim(cfg, p, std::make_unique<ReferenceBackend>());
  sim.initialize();
  const Vec3 c = 0.5 * box.hi + Vec3::Constant(0.01);
  const double rv = 1.3;  // inside half the 3.27 h box
  const double P = sim.particles().P[0];
  const double P0 = virial_pressure(sim.particles(), sim.forces().virial, box, c, rv, 1.0);
  std::size_t inside = 0;
  for (const auto& x : sim.particles().x) inside += (box.displacement(x, c).norm() < rv);
  const double count_error = std::abs(inside / (4.0 / 3.0 * std::numbers::pi * rv * rv * rv * 39.2) - 1.0);
  BOOST_TEST_MESSAGE("EOS P " << P << ", virial P0 " << P0 << ", count error " << count_error);
  BOOST_TEST(P > 1.0);
  BOOST_TEST(std::abs(P0 / P - 1.0) < count_error + 0.01);
}

BOOST_AUTO_TEST_CASE(equivalent_radius_inverts_the_sphere_volume) {
  const double R = 3.0, rho = 39.2;
  const auto n = static_cast<std::size_t>(std::llround(4.0 / 3.0 * std::numbers::pi * R * R * R * rho));
  BOOST_TEST(std::abs(equivalent_radius(n, 1.0, rho) - R) < 1e-3);
}

BOOST_AUTO_TEST_CASE(measure_known_state) {
  model::Box box;
  box.hi = Vec3(4, 4, 4);
  box.periodic = {true, false, false};
  ParticleSet p;
  p.add(Kind::fluid, Vec3(1, 1, 1), Vec3(1, 0, 0));
  p.add(Kind::fluid, Vec3(3, 1, 1), Vec3(0, 2, 0));
  p.add(Kind::solid, Vec3(2, 2, 0), Vec3(5, 5, 5));  // solids never count
  p.image[1] = {1, 0, 0};                            // crossed x once: unwrapped x = 7
  p.rho = {39.0, 40.0, 0.0};
  ForceOutput f;
  f.resize(3);
  f.epot = {0.25, 0.5, 0.0};
  EosParams ep;
  ep.rho0 = 39.0;
  const Eos eos(ep);
  const Vec3 g = gravity_vector(0.1, 90.0);  // along +x
  const Observables o = measure(p, f, box, eos, 2.0, g, true, 1.0);
  BOOST_TEST(o.fluid == 2u);
  BOOST_TEST(std::abs(o.kinetic - (0.5 * 2 * 1 + 0.5 * 2 * 4)) < 1e-14);
  BOOST_TEST((o.momentum - Vec3(2, 4, 0)).norm() < 1e-14);
  BOOST_TEST((o.com - Vec3(4, 1, 1)).norm() < 1e-14);
  BOOST_TEST(o.front == 7.0);
  BOOST_TEST(o.rho_min == 39.0);
  BOOST_TEST(o.rho_max == 40.0);
  BOOST_TEST(o.max_speed == 2.0);
  BOOST_TEST(o.mach == 2.0);
  BOOST_TEST(std::abs(o.interaction - 0.75) < 1e-15);
  BOOST_TEST(std::abs(o.gravitational - (-2.0 * 0.1 * (1.0 + 7.0))) < 1e-12);
  BOOST_TEST(std::abs(o.internal - 2.0 * eos.internal_energy(40.0)) < 1e-15);
  BOOST_TEST(std::abs(o.total - (o.kinetic + o.internal + o.interaction + o.gravitational)) < 1e-14);
}

BOOST_AUTO_TEST_CASE(gravity_turns_with_the_plate) {
  BOOST_TEST((gravity_vector(1.0, 0.0) - Vec3(0, 0, -1)).norm() < 1e-15);
  BOOST_TEST((gravity_vector(2.0, 90.0) - Vec3(2, 0, 0)).norm() < 1e-15);
  BOOST_TEST((gravity_vector(1.0, 30.0) - Vec3(0.5, 0, -std::sqrt(3.0) / 2)).norm() < 1e-15);
}
