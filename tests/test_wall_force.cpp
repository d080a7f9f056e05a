// The walls' force on a drop (core/wall_force.hpp, issue 17 item 2).
//  - Bookkeeping: the fluid-fluid pair terms cancel in the drop's total, so sum_i m a_i = F_walls + M g at
//    every step, to round-off, on both backends, with every pair term a wall has (pressure, viscosity,
//    adhesion, noise) and the backstop; a_wall that left out a term (or counted a fluid pair) breaks it.
//  - The split: synthetic wall forces placed on a known ring or disc of a lattice footprint land in the
//    contact-line or the interior part as the geometry says, and the parts sum to the total exactly.
//  - Furmidge's retention at a known pair of angles; refused input named.
#define BOOST_TEST_MODULE wall_force
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "core/wall_force.hpp"
#include "io/scene.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;

namespace {

/// sum_i m a_i - (F_total + M g) over the fluid, and the sum of |m a_i| + |F_i| + |m g| (the scale of
/// round-off).
struct Balance {
  Vec3 residual = Vec3::Zero();
  double scale = 0.0;
  WallForce w;
};

Balance balance(const Simulation& sim, double mass) {
  const ParticleSet& p = sim.particles();
  const ForceOutput& f = sim.forces();
  WallForceOptions o;
  o.mass = mass;
  Balance b;
  b.w = wall_force_on_drop(p, f.a_wall, sim.body_force(), sim.config().box, o);
  Vec3 total = Vec3::Zero();
  const Vec3 g = sim.gravity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    total += mass * f.a[i];
    b.scale += mass * (f.a[i].norm() + f.a_wall[i].norm() + g.norm()) + 1e-300;
  }
  b.residual = total - b.w.total.force - mass * static_cast<double>(p.count(Kind::fluid)) * g;
  return b;
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(the_drops_total_force_is_the_walls_plus_gravity, B, test::Backends) {
  // wall-energy.toml's drop on a plate, tilted 30 degrees, with viscosity, noise, and each wall pressure
  // option; wall-backstop.toml's landing drop for the backstop, placed 0.12 h lower so that it reaches behind
  // the surface within the steps run. The balance is an identity of every step, so a few steps suffice: the
  // reference backend's O(N^2) passes (a second one for the diagnostics) at -O0 in the coverage build took
  // over 600 s at 60 steps (about 5 s a step).
  struct Case {
    std::string file;
    std::vector<std::string> sets;
    int steps;
  };
  const std::vector<Case> cases = {
      {"tests/data/wall-energy.toml",
       {R"(physics.effects=["pressure","viscosity","cohesion","adhesion","gravity","noise"])", "physics.gravity=0.01",
        "physics.alpha=30", "physics.kT=1e-3", "physics.wall_pressure=\"mirror\""},
       4},
      {"tests/data/wall-energy.toml",
       {R"(physics.effects=["pressure","viscosity","cohesion","adhesion","gravity","noise"])", "physics.gravity=0.01",
        "physics.alpha=30", "physics.kT=1e-3", "physics.wall_pressure=\"summed\""},
       4},
      {"tests/data/wall-backstop.toml",
       {R"(physics.effects=["pressure","cohesion","adhesion","gravity"])", "physics.gravity=0.01", "physics.alpha=10",
        "particles.1.centre=[1.87, 1.87, 1.2]"},
       8},
  };
  for (const auto& [file, sets, steps] : cases) {
    io::Scene s = io::load_scene(test::source_path(file), sets);
    ParticleSet p = io::build_particles(s);
    Simulation sim(s.run, p, B::make());
    sim.initialize();
    double worst = 0.0, backstop = 0.0, wall = 0.0;
    for (int k = 0; k < steps; ++k) {
      sim.step();
      const Balance b = balance(sim, s.run.params.mass);
      worst = std::max(worst, b.residual.cwiseAbs().maxCoeff() / b.scale);
      backstop = std::max(backstop, std::abs(b.w.backstop_normal));
      wall = std::max(wall, b.w.total.force.norm());
      BOOST_TEST(b.w.contact_line.particles + b.w.interior.particles == b.w.total.particles);
      BOOST_TEST((b.w.contact_line.force + b.w.interior.force - b.w.total.force).norm() <= 1e-12 * b.scale);
    }
    BOOST_TEST_MESSAGE(B::name << " " << file << ": largest |sum m a - F_walls - M g| / sum of magnitudes " << worst
                               << ", largest |F_walls| " << wall << ", largest backstop " << backstop);
    BOOST_TEST(worst <= 1e-13, file);
    BOOST_TEST(wall > 0.0);
    if (file.find("backstop") != std::string::npos) BOOST_TEST(backstop > 0.0);  // the backstop acted
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(a_wall_leaves_out_the_fluid_pairs_and_the_body_forces, B, test::Backends) {
  // a drop far above the plate (no fluid within h of a solid): every a_wall is zero though a is not
  io::Scene s = io::load_scene(test::source_path("tests/data/wall-energy.toml"),
                               {R"(physics.effects=["pressure","cohesion","adhesion","gravity"])",
                                "physics.gravity=0.01", "particles.1.centre=[1.87, 1.87, 2.6]"});
  ParticleSet p = io::build_particles(s);
  Simulation sim(s.run, p, B::make());
  sim.initialize();
  double a = 0.0, w = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    a = std::max(a, sim.forces().a[i].norm());
    w = std::max(w, sim.forces().a_wall[i].norm());
  }
  BOOST_TEST(a > 0.0);
  BOOST_TEST(w == 0.0);
}

namespace {

/// A one-layer disc of fluid on the fcc lattice's (001) plane at height 0.117 h, radius R about the
/// origin, and a second layer above it; a_wall set by `f` of the in-plane radius and height.
struct Disc {
  ParticleSet p;
  std::vector<Vec3> a_wall;
  model::Box box;
};

template <class F>
Disc disc(double R, F f) {
  Disc d;
  d.box.lo = Vec3(-10, -10, -2);
  d.box.hi = Vec3(10, 10, 10);
  d.box.periodic = {false, false, false};
  const double a = test::kFluidLattice;
  for (const Vec3& x :
       test::fcc_block(Vec3(-R - 1, -R - 1, 0.0), Eigen::Vector3i::Constant(static_cast<int>(2 * R / a) + 6))) {
    if (std::hypot(x.x(), x.y()) > R || x.z() > 0.6) continue;
    d.p.add(Kind::fluid, x);
  }
  d.p.resize_fields();
  for (std::size_t i = 0; i < d.p.size(); ++i) d.p.rho[i] = 39.2;
  for (std::size_t i = 0; i < d.p.size(); ++i)
    d.a_wall.push_back(f(std::hypot(d.p.x[i].x(), d.p.x[i].y()), d.p.x[i].z()));
  return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_split_puts_a_ring_at_the_contact_line_and_a_core_in_the_interior) {
  const double R = 4.0;
  // a force on the outer 0.5 h (all within 1 h of the line: d <= hypot(0.5 + one spacing, 0.6) < 1)
  Disc ring = disc(R, [&](double r, double) { return r > R - 0.5 ? Vec3(-1, 0, 0) : Vec3::Zero(); });
  WallForceOptions o;
  o.footprint_height = 0.7;
  WallForce w = wall_force_on_drop(ring.p, ring.a_wall, {}, ring.box, o);
  BOOST_TEST(w.footprint == ring.p.size());
  BOOST_TEST(w.total.particles > 20u);
  BOOST_TEST(w.interior.particles == 0u);
  BOOST_TEST(w.contact_line.downhill == w.total.downhill);
  BOOST_TEST(w.total.downhill == -static_cast<double>(w.total.particles), boost::test_tools::tolerance(1e-12));
  for (double r : w.line_radius) BOOST_TEST(std::abs(r - R) < 0.35);  // within one spacing of the disc's edge
  BOOST_TEST(std::abs(w.width - 2 * R) < 0.6);
  // a force only on the core, 1.5 h inside the edge: all interior
  Disc core = disc(R, [&](double r, double) { return r < R - 1.5 ? Vec3(0, 2, -1) : Vec3::Zero(); });
  w = wall_force_on_drop(core.p, core.a_wall, {}, core.box, o);
  BOOST_TEST(w.contact_line.particles == 0u);
  BOOST_TEST(w.interior.particles == w.total.particles);
  BOOST_TEST(w.interior.across == 2.0 * static_cast<double>(w.total.particles), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(w.interior.normal == -1.0 * static_cast<double>(w.total.particles), boost::test_tools::tolerance(1e-12));
  // the downhill direction turns the components: downhill = +y puts the core's force downhill
  o.downhill = Vec3::UnitY();
  w = wall_force_on_drop(core.p, core.a_wall, {}, core.box, o);
  BOOST_TEST(w.total.downhill == 2.0 * static_cast<double>(w.total.particles), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(furmidge_retention_and_refused_input) {
  // k sigma w (cos 60 - cos 120) = 24/pi^3 at sigma = w = 1
  BOOST_TEST(furmidge_retention(1.0, 1.0, 60.0, 120.0) == 24.0 / std::pow(std::numbers::pi, 3),
             boost::test_tools::tolerance(1e-14));
  BOOST_TEST(furmidge_retention(0.5, 4.0, 90.0, 90.0) == 0.0);
  Disc d = disc(3.0, [](double, double) { return Vec3::Zero(); });
  WallForceOptions o;
  std::vector<Vec3> short_list(d.p.size() - 1);
  auto refused = [&](const std::vector<Vec3>& a, const WallForceOptions& opt, const std::string& word) {
    try {
      wall_force_on_drop(d.p, a, {}, d.box, opt);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST(std::string(e.what()).find(word) != std::string::npos, e.what());
      return;
    }
    BOOST_ERROR("accepted: " + word);
  };
  refused(short_list, o, "diagnostics");
  WallForceOptions bad = o;
  bad.band = 0.0;
  refused(d.a_wall, bad, "positive");
  bad = o;
  bad.sectors = 3;
  refused(d.a_wall, bad, "sectors");
  bad = o;
  bad.wall_surface = -5.0;  // the fluid is 5 h above this surface: no footprint
  refused(d.a_wall, bad, "no base");
}
