// Walls and energy (model.md §8). A drop on a plate without viscosity, noise or gravity: every force
// is conservative except, possibly, the fluid-wall pressure term.
//  - wall_pressure = conservative: the energy error is a discretisation error: it shrinks ~4x when
//    dt is halved over the same 4 time units (second order), like the bulk test in test_energy.cpp.
//  - wall_pressure = summed: the walls carry their own density and pressure; with their internal
//    energy counted, the error is again second order.
//  - wall_pressure = mirror (the specification's default): the wall answers with the fluid's own
//    pressure, twice the gradient of the fluid's internal energy, and injects energy that does not
//    shrink with dt. The test records this as a measured property of the specified model.
// Each case runs on both backends (test::Backends): the wall treatments are pair functions of
// model/pair.hpp, but each backend finds and sums the fluid-wall pairs itself.
#define BOOST_TEST_MODULE walls
#include <boost/test/unit_test.hpp>

#include <map>

#include "io/scene.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;

namespace {

template <class B>
double energy_error_uncached(const std::string& variant, double dt, int steps);

/// Each (backend, variant, dt) run is made once per test process (the test cases share runs).
template <class B>
double energy_error(const std::string& variant, double dt, int steps) {
  static std::map<std::string, double> cache;
  const std::string key = variant + "/" + std::to_string(dt) + "/" + std::to_string(steps);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, energy_error_uncached<B>(variant, dt, steps)).first;
  return it->second;
}

template <class B>
double energy_error_uncached(const std::string& variant, double dt, int steps) {
  io::Scene s = io::load_scene(test::source_path("tests/data/wall-energy.toml"),
                               {"physics.wall_pressure=" + variant, "integrator.dt=" + std::to_string(dt)});
  ParticleSet p = io::build_particles(s);
  Simulation sim(s.run, p, B::make());
  sim.initialize();
  const double e0 = sim.observe().total;
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    worst = std::max(worst, std::abs(sim.observe().total - e0));
  }
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(conservative_wall_pressure_conserves_energy_to_second_order, B, test::Backends) {
  const double e1 = energy_error<B>("conservative", 0.04, 100), e2 = energy_error<B>("conservative", 0.02, 200);
  BOOST_TEST_MESSAGE(B::name << " conservative: |dE| " << e1 << " at dt 0.04, " << e2 << " at dt 0.02 (ratio "
                             << e1 / e2 << ")");
  BOOST_TEST(e1 / e2 > 2.5);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(summed_wall_pressure_conserves_energy_to_second_order, B, test::Backends) {
  // walls with their own density and EOS pressure: the pair term is the gradient of the internal
  // energy of fluid and wall particles together (observables count the walls' share)
  const double e1 = energy_error<B>("summed", 0.04, 100), e2 = energy_error<B>("summed", 0.02, 200);
  const double m2 = energy_error<B>("mirror", 0.02, 200);
  BOOST_TEST_MESSAGE(B::name << " summed: |dE| " << e1 << " at dt 0.04, " << e2 << " at dt 0.02 (ratio " << e1 / e2
                             << "); mirror at dt 0.02: " << m2);
  BOOST_TEST(e1 / e2 > 2.5);
  BOOST_TEST(m2 > 10.0 * e2);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(mirrored_wall_pressure_injects_energy, B, test::Backends) {
  const double m1 = energy_error<B>("mirror", 0.04, 100), m2 = energy_error<B>("mirror", 0.02, 200);
  const double c2 = energy_error<B>("conservative", 0.02, 200);
  BOOST_TEST_MESSAGE(B::name << " mirror: |dE| " << m1 << " at dt 0.04, " << m2
                             << " at dt 0.02; conservative at dt 0.02: " << c2);
  BOOST_TEST(m2 > 10.0 * c2);  // not a discretisation error ...
  BOOST_TEST(m1 / m2 < 2.0);   // ... and it does not shrink like one
}

// The plates' backstop, physics.wall_repulsion = plane (model/body_force.hpp; docs/paper-departures.md E10).

BOOST_AUTO_TEST_CASE(plate_backstop_is_minus_the_gradient_of_its_energy) {
  model::BodyForce b;
  b.plate_stiffness = 36.0;
  model::RepulsivePlate floor;  // surface z = 0, the fluid above, 1 h deep
  floor.surface = 0.0;
  floor.normal = 1.0;
  floor.depth = 1.0;
  floor.x_lo = 0.0, floor.x_hi = 2.0;
  b.plates = {floor};
  const model::EffectSet none;  // no gravity, no Kolmogorov forcing: the backstop alone
  const auto az = [&](double z, double x = 1.0) { return model::body_acceleration(none, b, Vec3(x, 0.5, z)).z(); };
  BOOST_TEST(az(0.3) == 0.0);                             // in front of the surface: nothing
  BOOST_TEST(az(0.0) == 0.0);                             // at the surface: nothing (p = 0)
  BOOST_TEST(std::abs(az(-0.05) - 36.0 * 0.05) < 1e-14);  // behind: (K/m) p, pushing out (+z)
  BOOST_TEST(az(-0.05, 2.5) == 0.0);                      // outside the plate's x extent
  BOOST_TEST(az(-1.2) == 0.0);                            // beyond its far side: the other side's fluid
  BOOST_TEST(std::abs(model::plate_potential(b, Vec3(1, 0.5, -0.05)) - 0.5 * 36.0 * 0.0025) < 1e-15);
  for (double z : {-0.02, -0.1, -0.5, -0.9}) {  // a = -dU/dz by central differences (U quadratic: exact)
    const double e = 1e-5,
                 dU = model::plate_potential(b, Vec3(1, 0.5, z + e)) - model::plate_potential(b, Vec3(1, 0.5, z - e));
    BOOST_TEST(std::abs(az(z) + dU / (2 * e)) < 1e-8, "z = " << z);
  }
  // a ceiling (fluid below, surface z = 2) pushes down; through a periodic z the difference is a minimum image
  model::RepulsivePlate ceiling = floor;
  ceiling.surface = 2.0;
  ceiling.normal = -1.0;
  b.plates = {ceiling};
  BOOST_TEST(std::abs(az(2.05) + 36.0 * 0.05) < 1e-13);
  BOOST_TEST(az(1.95) == 0.0);
  b.period_z = 10.0;
  BOOST_TEST(std::abs(az(2.05 - 10.0) + 36.0 * 0.05) < 1e-12);
}

BOOST_AUTO_TEST_CASE(without_the_backstop_no_plate_is_evaluated_and_in_front_it_contributes_nothing) {
  // wall_repulsion = none (the default): the body force carries no plate, so body_acceleration's loop runs
  // over nothing, the time-step bounds have no wall bound and the energy no wall part
  io::Scene s = io::load_scene(test::source_path("tests/data/wall-energy.toml"));
  ParticleSet p = io::build_particles(s);
  Simulation off(s.run, p, std::make_unique<ReferenceBackend>());
  off.initialize();
  BOOST_TEST(off.body_force().plates.empty());
  BOOST_TEST(!std::isfinite(off.dt_bounds().wall));
  BOOST_TEST(off.observe().wall == 0.0);
  // with it, on the same state with every fluid particle in front of the surface: bit for bit the same forces
  io::Scene t = io::load_scene(test::source_path("tests/data/wall-energy.toml"), {"physics.wall_repulsion=\"plane\""});
  ParticleSet q = io::build_particles(t);
  Simulation on(t.run, q, std::make_unique<ReferenceBackend>());
  on.initialize();
  BOOST_TEST_REQUIRE(on.body_force().plates.size() == 1u);
  BOOST_TEST(on.body_force().plates[0].depth > 0.9);  // the plate's 4 layers of a/2 = 0.234 h
  BOOST_TEST(std::abs(on.dt_bounds().wall - 0.25 / 6.0) < 1e-15);
  BOOST_TEST(on.observe().wall == 0.0);
  BOOST_TEST((on.particles().a == off.particles().a));
}

template <class B>
Simulation backstop_run(const std::vector<std::string>& sets) {
  io::Scene s = io::load_scene(test::source_path("tests/data/wall-backstop.toml"), sets);
  ParticleSet p = io::build_particles(s);
  Simulation sim(s.run, p, B::make());
  sim.initialize();
  return sim;
}

BOOST_AUTO_TEST_CASE_TEMPLATE(a_landing_drop_enters_the_wall_without_the_backstop_and_not_with_it, B, test::Backends) {
  Simulation without = backstop_run<B>({"physics.wall_repulsion=\"none\""});
  std::string msg;
  try {
    without.run({});
  } catch (const InvariantViolation& e) {
    msg = e.what();
  }
  BOOST_TEST(msg.find("entered wall") != std::string::npos, "without the backstop: '" << msg << "'");
  Simulation with = backstop_run<B>({});
  double most = 0.0, zmin = 1e300;
  while (!with.done()) {
    with.step();  // throws if the guard fires
    most = std::max(most, with.observe().wall);
  }
  for (std::size_t i = 0; i < with.particles().size(); ++i)
    if (with.particles().is_fluid(i)) zmin = std::min(zmin, with.particles().x[i].z());
  BOOST_TEST_MESSAGE(B::name << ": without the backstop '" << msg << "'; with it 200 steps, largest backstop energy "
                             << most << ", lowest fluid z at the end " << zmin);
  BOOST_TEST(most > 0.0);  // the backstop acted
}

BOOST_AUTO_TEST_CASE_TEMPLATE(the_backstop_conserves_energy_to_second_order, B, test::Backends) {
  // every force conservative (conservative wall pressure, no viscosity): the total energy with the backstop's
  // share is a discretisation error over the same 2 time units, ~4x smaller at half the step
  const auto error = [](double dt, int steps) {
    Simulation sim = backstop_run<B>({"integrator.dt=" + std::to_string(dt), "run.steps=" + std::to_string(steps)});
    const double e0 = sim.observe().total;
    double worst = 0.0, acted = 0.0;
    while (!sim.done()) {
      sim.step();
      const Observables o = sim.observe();
      worst = std::max(worst, std::abs(o.total - e0));
      acted = std::max(acted, o.wall);
    }
    BOOST_TEST(acted > 0.0);
    return worst;
  };
  const double e1 = error(0.04, 50), e2 = error(0.02, 100);
  BOOST_TEST_MESSAGE(B::name << " backstop: |dE| " << e1 << " at dt 0.04, " << e2 << " at dt 0.02 (ratio " << e1 / e2
                             << ")");
  BOOST_TEST(e1 / e2 > 2.5);
}

BOOST_AUTO_TEST_CASE(wall_depths_of_a_floor_and_a_ceiling) {
  // wall_velocity = morris: every solid particle's signed depth behind its own plate's surface
  // (core/simulation.hpp wall_depths): + under the floor (surface z = 0), - over the ceiling (surface
  // z = H = 1.869 h), the layer centres (k + 1/2) d behind the surface, d = a/2 the fcc layer spacing.
  io::Scene s = io::load_scene(test::source_path("tests/data/narrow-channel.toml"));
  const ParticleSet p = io::build_particles(s);
  const double H = 1.869180748679192, d = 0.5 * 0.467295187169798;
  const std::vector<double> depth = wall_depths(s.run.walls, p, s.run.box);
  BOOST_TEST_REQUIRE(depth.size() == p.size());
  std::size_t floor = 0, ceiling = 0, wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i)) {
      wrong += depth[i] != 0.0;
      continue;
    }
    const double z = p.x[i][2];
    const double want = z < 0.0 ? -z : -(z - H);    // + d_j under the floor, - d_j over the ceiling
    const double layer = std::abs(want) / d - 0.5;  // a whole number of layers
    wrong += std::abs(depth[i] - want) > 1e-12 || std::abs(layer - std::round(layer)) > 1e-9;
    (z < 0.0 ? floor : ceiling) += 1;
  }
  BOOST_TEST(wrong == 0u);
  BOOST_TEST(floor > 0u);
  BOOST_TEST(ceiling > 0u);
  // the same scene with wall_velocity = morris runs: Simulation hands the depths to the backends
  Simulation sim(s.run, p, std::make_unique<ReferenceBackend>());
  BOOST_TEST((sim.wall_depth() == depth));
  // a solid that belongs to no plate has no distance to a wall surface: refused, naming the particle
  io::Scene b = io::parse_scene(R"(
[domain]
lo = [0, 0, 0]
hi = [3, 3, 3]
[physics]
effects = ["pressure", "viscosity"]
wall_velocity = "morris"
[run]
steps = 1
[[particles]]
type = "block"
kind = "solid"
lo = [0, 0, 0]
hi = [3, 3, 0.6]
[[particles]]
type = "block"
kind = "fluid"
lo = [0, 0, 1]
hi = [3, 3, 2]
)",
                                "solid-block.toml");
  const ParticleSet q = io::build_particles(b);
  BOOST_CHECK_EXCEPTION(Simulation(b.run, q, std::make_unique<ReferenceBackend>()), std::invalid_argument,
                        [](const std::invalid_argument& e) {
                          return std::string(e.what()).find("belongs to no plate") != std::string::npos;
                        });
  // ... and runs with the other options
  b.run.params.wall_velocity = model::WallVelocity::mirrored;
  BOOST_CHECK_NO_THROW(Simulation(b.run, q, std::make_unique<ReferenceBackend>()));
}
