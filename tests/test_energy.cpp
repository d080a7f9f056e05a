// Energy behaviour of the integrator for the conservative model (model.md §9): bounded error,
// no drift over 1e4 steps, second order, on both backends. A Release-only physics test (about a
// minute serial on the reference, seconds on the optimised backend).
#define BOOST_TEST_MODULE energy
#include <boost/test/unit_test.hpp>

#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

BOOST_AUTO_TEST_CASE_TEMPLATE(energy_is_bounded_for_the_conservative_model, B, test::Backends) {
  // Pressure + cohesion, no viscosity, no noise, no walls, periodic: a Hamiltonian system, and KDK
  // with lambda = 1/2 is symplectic for it (the predicted velocity is not used by any term). The
  // energy error then oscillates at O(dt^2) without secular drift. Gates:
  //  - over 1e4 steps the error band of the last 1000 steps stays within 3x the band of the first
  //    1000 (a drifting integrator grows linearly: ~10x over this run);
  //  - over the same physical window (the first 40 time units), halving dt shrinks the band by more
  //    than 2.5 (second order gives 4, first order 2).
  struct Bands {
    double first = 0.0, last = 0.0;
  };
  auto run = [](double dt, int steps, int window) {
    model::Box box;
    ParticleSet p = test::periodic_fluid(5, 0.1, 21, box);
    RunConfig cfg = test::config(box, test::effects({Effect::pressure, Effect::cohesion}));
    cfg.integrator.dt = dt;
    Simulation sim = test::make_on<B>(cfg, p);
    sim.initialize();
    const double e0 = sim.observe().total;
    Bands b;
    for (int s = 1; s <= steps; ++s) {
      sim.step();
      const double de = std::abs(sim.observe().total - e0);
      if (s <= window) b.first = std::max(b.first, de);
      if (s > steps - window) b.last = std::max(b.last, de);
    }
    return b;
  };
  const Bands coarse = run(0.04, 10000, 1000);
  const Bands fine = run(0.02, 2000, 2000);
  BOOST_TEST_MESSAGE(B::name << ": energy error band, dt = 0.04: steps 1-1000 " << coarse.first << ", steps 9001-10000 "
                             << coarse.last << "; dt = 0.02, same 40 time units: " << fine.first << " (ratio "
                             << coarse.first / fine.first << ")");
  BOOST_TEST(coarse.first > 0.0);
  BOOST_TEST(coarse.last < 3.0 * coarse.first);
  BOOST_TEST(coarse.first / fine.first > 2.5);
}
