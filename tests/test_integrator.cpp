// Time integration and guards (model.md §9): exact restarts, the stability bounds, invariant
// violations (reported and rolled back), schedules, refusal of identical positions, settling. Every
// test that runs a Simulation runs on both backends (test::Backends): the time loop and its guards
// are the backends' common code, and each backend must give them what they check.
#define BOOST_TEST_MODULE integrator
#include <boost/test/unit_test.hpp>

#include <filesystem>

#include "io/checkpoint.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

namespace {

bool same_state(const ParticleSet& a, const ParticleSet& b) {
  return a.x == b.x && a.v == b.v && a.a == b.a && a.rho == b.rho && a.image == b.image && a.id == b.id;
}

class Recorder final : public Observer {
 public:
  void on_step(const Simulation& s) override { steps.push_back(s.step_index()); }
  void on_abort(const Simulation& s, const std::string& why) override {
    aborted_at = s.step_index();
    reason = why;
    state = s.particles();
  }
  std::vector<std::uint64_t> steps;
  std::uint64_t aborted_at = 0;
  std::string reason;
  ParticleSet state;
};

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(restart_is_bit_identical, B, test::Backends) {
  // 2n steps in one go equal n steps, checkpoint to disk, restore, n steps: every field, bit for
  // bit, with noise on (the RNG key is (seed, step, ids)) and a moving wall.
  model::Box box;
  ParticleSet p = test::periodic_fluid(5, 0.05, 4, box);
  RunConfig cfg =
      test::config(box, test::effects({Effect::pressure, Effect::viscosity, Effect::cohesion, Effect::noise}));
  cfg.params.kT = 1e-5;
  cfg.seed = 99;
#ifdef PFSPH_INSTRUMENTED
  // -O0 builds: the O(N^2) reference with noise costs ~1 s a step under gcov, more under ASan
  // (the restart is still split in the middle: 2 steps, checkpoint, 2 steps, against 4 in one go)
  cfg.steps = 4;
#else
  cfg.steps = 20;
#endif
  Simulation a = test::make_on<B>(cfg, p);
  a.run({});
  Simulation b = test::make_on<B>(cfg, p);
  b.initialize();
  for (std::uint64_t s = 0; s < cfg.steps / 2; ++s) b.step();
  const auto path = std::filesystem::temp_directory_path() / (std::string("pfsph_test_restart_") + B::name + ".pfc");
  io::Checkpoint c;
  c.state = b.state();
  c.seed = cfg.seed;
  c.list_anchor = b.backend().list_anchor();
  io::write_checkpoint(path, c);
  Simulation r = test::make_on<B>(cfg, p);
  io::Checkpoint back = io::read_checkpoint(path);
  r.restore(back.state, back.list_anchor);
  r.run({});
  BOOST_TEST(r.step_index() == cfg.steps);
  BOOST_TEST(r.time() == a.time());
  BOOST_TEST(same_state(a.particles(), r.particles()));
  // and the comparison is sharp: one more step differs
  r.step();
  BOOST_TEST(!same_state(a.particles(), r.particles()));
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(dt_beyond_the_bound_is_refused_unless_forced, B, test::Backends) {
  model::Box box;
  ParticleSet p = test::periodic_fluid(5, 0.0, 1, box);
  RunConfig cfg = test::config(box, test::effects({Effect::pressure, Effect::viscosity}));
  cfg.integrator.dt = 0.1;  // sound bound 0.0833
  Simulation s = test::make_on<B>(cfg, p);
  try {
    s.initialize();
    BOOST_FAIL("dt = 0.1 was accepted");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("sound-speed bound") != std::string::npos);
    BOOST_TEST(m.find("integrator.force") != std::string::npos);
  }
  cfg.integrator.force = true;
  Simulation f = test::make_on<B>(cfg, p);
  BOOST_CHECK_NO_THROW(f.initialize());
  cfg.integrator.force = false;
  cfg.integrator.adaptive = true;
  Simulation ad = test::make_on<B>(cfg, p);
  ad.initialize();
  BOOST_TEST(ad.dt() <= 0.0834);
  BOOST_TEST(ad.dt() > 0.08);
}

BOOST_AUTO_TEST_CASE(bounds_formulas) {
  const DtBounds b = compute_dt_bounds(1.0, 1.0, 39.2, 0.1, 1.0);
  BOOST_TEST(std::abs(b.sound - 0.25 / 3.0) < 1e-15);
  BOOST_TEST(std::abs(b.viscous - 0.125 / 9.0 * 39.2 / 0.1) < 1e-12);
  BOOST_TEST(std::abs(b.acceleration - 0.25 * std::sqrt(1.0 / 3.0)) < 1e-15);
  BOOST_TEST(b.min() == b.sound);
  BOOST_TEST(b.limiting().find("sound") != std::string::npos);
  BOOST_TEST(compute_dt_bounds(1.0, 1.0, 39.2, 10.0, 0.0).limiting().find("viscous") != std::string::npos);
  BOOST_TEST(compute_dt_bounds(1.0, 1.0, 39.2, 0.1, 1e3).limiting().find("acceleration") != std::string::npos);
  // wall_repulsion = plane: 0.25/sqrt(K/m), absent without it
  BOOST_TEST(!std::isfinite(b.wall));
  const DtBounds w = compute_dt_bounds(1.0, 1.0, 39.2, 0.1, 1.0, 36.0);
  BOOST_TEST(std::abs(w.wall - 0.25 / 6.0) < 1e-15);
  BOOST_TEST(w.min() == w.wall);  // the default K/m: 0.0417, half the sound bound 0.0833
  const DtBounds stiff = compute_dt_bounds(1.0, 1.0, 39.2, 0.1, 1.0, 1e4);
  BOOST_TEST(stiff.min() == stiff.wall);
  BOOST_TEST(stiff.limiting().find("wall-repulsion bound") != std::string::npos, stiff.limiting());
  BOOST_TEST(stiff.describe().find("wall repulsion 0.0025") != std::string::npos, stiff.describe());
}

BOOST_AUTO_TEST_CASE_TEMPLATE(divergence_is_caught_reported_and_rolled_back, B, test::Backends) {
  // A forced dt far beyond the bound blows up: the guard stops with the step, the particle and the
  // quantity; the observers receive the last good state (finite), which is restartable.
  model::Box box;
  ParticleSet p = test::periodic_fluid(5, 0.2, 8, box);
  RunConfig cfg = test::config(box, test::effects({Effect::pressure, Effect::cohesion}));
  cfg.integrator.dt = 3.0;
  cfg.integrator.force = true;
  cfg.steps = 1000;
  Simulation s = test::make_on<B>(cfg, p);
  Recorder rec;
  try {
    s.run({&rec});
    BOOST_FAIL("the divergent run finished");
  } catch (const InvariantViolation& e) {
    const std::string m = e.what();
    BOOST_TEST_MESSAGE(m);
    BOOST_TEST(m.find("step ") != std::string::npos);
    BOOST_TEST(m.find("particle ") != std::string::npos);
    BOOST_TEST(m.find("Mach") != std::string::npos);
    BOOST_TEST(m.find("stability bound") != std::string::npos);
    BOOST_TEST(rec.aborted_at + 1 == e.step());
    BOOST_TEST(s.step_index() == rec.aborted_at);
  }
  for (std::size_t i = 0; i < rec.state.size(); ++i) {
    BOOST_TEST_REQUIRE(rec.state.x[i].allFinite());
    BOOST_TEST_REQUIRE(rec.state.rho[i] > 0.0);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(fluid_entering_a_wall_is_caught, B, test::Backends) {
  model::Box box;
  box.hi = Vec3(3, 3, 6);
  box.periodic = {true, true, false};
  ParticleSet p;
  p.add(Kind::fluid, Vec3(1.5, 1.5, 1.0), Vec3(0, 0, -0.5));  // heading into the wall (Mach 0.5)
  RunConfig cfg = test::config(box, test::effects({Effect::gravity}));
  WallRegion w;
  w.name = "floor";
  w.z_lo = -1.0;
  w.z_hi = 0.0;
  cfg.walls.push_back(w);
  cfg.integrator.dt = 0.04;
  cfg.steps = 100;
  Simulation s = test::make_on<B>(cfg, p);
  try {
    s.run({});
    BOOST_FAIL("wall penetration not caught");
  } catch (const InvariantViolation& e) {
    BOOST_TEST(std::string(e.what()).find("entered wall 'floor'") != std::string::npos);
    BOOST_TEST(e.particle() == 0u);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(identical_positions_are_refused_close_pairs_allowed, B, test::Backends) {
  model::Box box;
  box.hi = Vec3::Constant(4.0);
  ParticleSet p;
  p.add(Kind::fluid, Vec3(1, 1, 1));
  p.add(Kind::fluid, Vec3(2, 2, 2));
  p.add(Kind::fluid, Vec3(1, 1, 1));
  RunConfig cfg = test::config(box, test::effects({Effect::pressure, Effect::cohesion}));
  Simulation s = test::make_on<B>(cfg, p);
  try {
    s.initialize();
    BOOST_FAIL("identical positions accepted");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("particles 0 and 2") != std::string::npos);
    BOOST_TEST(m.find("same position") != std::string::npos);
  }
  ParticleSet q;
  q.add(Kind::fluid, Vec3(1, 1, 1));
  q.add(Kind::fluid, Vec3(1.01, 1, 1));  // 0.01 h apart: allowed
  cfg.integrator.adaptive = true;
  Simulation t = test::make_on<B>(cfg, q);
  BOOST_CHECK_NO_THROW(t.initialize());
}

BOOST_AUTO_TEST_CASE_TEMPLATE(noise_without_viscosity_is_refused, B, test::Backends) {
  model::Box box;
  box.hi = Vec3::Constant(4.0);
  ParticleSet p;
  p.add(Kind::fluid, Vec3(1, 1, 1));
  RunConfig cfg = test::config(box, test::effects({Effect::noise}));
  BOOST_CHECK_THROW(test::make_on<B>(cfg, p), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(schedules_ramp_and_step) {
  Schedule ramp;
  ramp.param = ScheduledParam::g;
  ramp.start = 100;
  ramp.end = 200;
  ramp.from = 1e-3;
  ramp.to = 1e-4;
  Schedule steps;
  steps.param = ScheduledParam::alpha;
  steps.kind = Schedule::Kind::steps;
  steps.start = 0;
  steps.every = 500;
  steps.from = 0.0;
  steps.by = 1.0;
  steps.limit = 3.0;
  const std::vector<Schedule> all{ramp, steps};
  BOOST_TEST(scheduled_value(all, ScheduledParam::g, 5e-4, 50, 0) == 5e-4);  // before start: base
  BOOST_TEST(std::abs(scheduled_value(all, ScheduledParam::g, 5e-4, 150, 0) - 5.5e-4) < 1e-15);
  BOOST_TEST(scheduled_value(all, ScheduledParam::g, 5e-4, 1000, 0) == 1e-4);  // held after end
  BOOST_TEST(scheduled_value(all, ScheduledParam::alpha, 0, 499, 0) == 0.0);
  BOOST_TEST(scheduled_value(all, ScheduledParam::alpha, 0, 500, 0) == 1.0);
  BOOST_TEST(scheduled_value(all, ScheduledParam::alpha, 0, 1999, 0) == 3.0);
  BOOST_TEST(scheduled_value(all, ScheduledParam::alpha, 0, 100000, 0) == 3.0);  // limit
  BOOST_TEST(scheduled_value(all, ScheduledParam::kT, 2e-6, 100000, 0) == 2e-6);
  Schedule timed = ramp;
  timed.clock = Schedule::Clock::time;
  BOOST_TEST(std::abs(scheduled_value({timed}, ScheduledParam::g, 0, 0, 150.0) - 5.5e-4) < 1e-15);
  BOOST_CHECK_THROW(parse_scheduled_param("mu"), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(settling_damps_then_releases, B, test::Backends) {
  // A falling particle: damped during settling (velocity shrinks each step), free afterwards; the
  // end of settling is recorded.
  model::Box box;
  box.hi = Vec3::Constant(100.0);
  ParticleSet p;
  p.add(Kind::fluid, Vec3(50, 50, 50));
  RunConfig cfg = test::config(box, test::effects({Effect::gravity}));
  cfg.params.g = 1e-2;
  cfg.settle.steps = 50;
  cfg.settle.damping = 0.5;
  cfg.steps = 50;
  Simulation s = test::make_on<B>(cfg, p);
  s.initialize();
  for (int k = 0; k < 50; ++k) s.step();
  const double v_settled = s.particles().v[0].norm();
  BOOST_TEST(v_settled < 1e-2 * 0.04);  // bounded by g dt / damping
  BOOST_TEST(s.settle_end_time() == s.time());
  BOOST_TEST(!s.settling());
  for (int k = 0; k < 50; ++k) s.step();
  BOOST_TEST(std::abs(s.particles().v[0][2] - (-v_settled - 1e-2 * 0.04 * 50)) < 1e-12);
  BOOST_TEST(s.done());
}

BOOST_AUTO_TEST_CASE_TEMPLATE(interrupt_flag_stops_the_run, B, test::Backends) {
  model::Box box;
  box.hi = Vec3::Constant(10.0);
  ParticleSet p;
  p.add(Kind::fluid, Vec3(5, 5, 5));
  RunConfig cfg = test::config(box, test::effects({}));
  cfg.steps = 100;
  Simulation s = test::make_on<B>(cfg, p);
  std::atomic<bool> stop{true};
  Recorder rec;
  BOOST_TEST((s.run({&rec}, &stop) == Simulation::Outcome::interrupted));
  BOOST_TEST(rec.reason == "interrupted by a signal");
  BOOST_TEST(s.step_index() == 0u);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(scheduled_values_belong_to_the_new_step, B, test::Backends) {
  // The forces that end step n -> n+1 use the parameters of step n+1 (no one-step lag).
  model::Box box;
  box.hi = Vec3::Constant(10.0);
  ParticleSet p;
  p.add(Kind::fluid, Vec3(5, 5, 5));
  RunConfig cfg = test::config(box, test::effects({Effect::gravity}));
  Schedule ramp;
  ramp.param = ScheduledParam::g;
  ramp.start = 0;
  ramp.end = 10;
  ramp.from = 0.0;
  ramp.to = 1e-2;
  cfg.schedules.push_back(ramp);
  cfg.steps = 10;
  Simulation s = test::make_on<B>(cfg, p);
  s.initialize();
  BOOST_TEST(s.particles().a[0][2] == 0.0);
  s.step();
  BOOST_TEST(std::abs(s.particles().a[0][2] - (-1e-3)) < 1e-18);
  BOOST_TEST(std::abs(s.g() - 1e-3) < 1e-18);
}
