// Energy behaviour of the integrator for the conservative model (model.md §9): bounded error,
// no drift over 1e4 steps, second order. A Release-only physics test (about a minute serial).
#define BOOST_TEST_MODULE energy
#include <boost/test/unit_test.hpp>

#include "reference/reference_backend.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

namespace {
Simulation make(const RunConfig& cfg, const ParticleSet& p) {
  return Simulation(cfg, p, std::make_unique<ReferenceBackend>());
}
}  // namespace

BOOST_AUTO_TEST_CASE(energy_is_bounded_for_the_conservative_model) {
  // Pressure + cohesion, no viscosity, no noise, no walls, periodic: a Hamiltonian system, and KDK
  // with lambda = 1/2 is symplectic for it (the predicted velocity is not used by any term). The
  // energy error then oscillates at O(dt^2) without secular drift. Gate: over 1e4 steps the error
  // band of the last 1000 steps stays within 3x the band of the first 1000 (a drifting integrator
  // grows linearly: 10x over this run), and halving dt shrinks the band by ~4 (second order).
  auto band = [](double dt, int steps, double* late) {
    model::Box box;
    ParticleSet p = test::periodic_fluid(5, 0.1, 21, box);
    RunConfig cfg = test::config(box, test::effects({Effect::pressure, Effect::cohesion}));
    cfg.integrator.dt = dt;
    Simulation sim = make(cfg, p);
    sim.initialize();
    const double e0 = sim.observe().total;
    double early = 0, lat = 0;
    for (int s = 1; s <= steps; ++s) {
      sim.step();
      const double de = std::abs(sim.observe().total - e0);
      if (s <= steps / 10) early = std::max(early, de);
      if (s > steps - steps / 10) lat = std::max(lat, de);
    }
    if (late) *late = lat;
    return early;
  };
  double late = 0.0;
  const double early = band(0.04, 10000, &late);
  BOOST_TEST_MESSAGE("energy error band: first 1000 steps " << early << ", last 1000 " << late);
  BOOST_TEST(early > 0.0);
  BOOST_TEST(late < 3.0 * early);
  double late2 = 0.0;
  const double early2 = band(0.02, 2000, &late2);
  BOOST_TEST_MESSAGE("dt/2: first 200 steps " << early2 << " (ratio " << early / early2 << ")");
  BOOST_TEST(early / early2 > 2.5);  // ~4 for second order; first order would give 2
}
