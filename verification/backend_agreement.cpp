// Case backend-agreement: the same small physics measured with the reference (all pairs, serial)
// and the optimised backend (cell lists, OpenMP): a sessile drop's contact angle and a free drop's
// Young-Laplace sigma_R. The backends agree on every pair term to round-off (tests/test_agreement),
// but trajectories separate once round-off differences grow, so the gate is statistical: the two
// time means agree within 3 combined standard errors (plus the sub-degree floor of round-off-level
// determinism, when both runs stay bit-close and their errors vanish).
#include <cmath>
#include <sstream>

#include "core/drop_shape.hpp"
#include "core/observables.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

namespace {

std::string sessile_scene(std::uint64_t settle, std::uint64_t run) {
  // R = 1.5 h drop on a finite 13 x 13-cell plate (6.07 h) in an open domain, s_sf/s_ff = 0.5, Bo = 1
  const double a = fcc_cell(), half = 6.5 * a, R = 1.5;
  const double V = 4.0 / 3.0 * 3.14159265358979 * R * R * R, g = 0.25 / (39.2 * std::pow(V, 2.0 / 3.0));
  const double sff = model::ModelParams{}.s_ff;
  SceneText s;
  s.name = "agreement-sessile";
  s.seed = 4;
  s.domain(Vec3(-half, -half, -1.5), Vec3(half, half, 5.0));
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  s.set("s_ff", sff).set("s_sf_ratio", 0.5).set("viscosity", 0.1).set_string("wall_pressure", kWallPressure);
  s.set("gravity", g);
  s.settle = settle;
  s.damping = 0.002;
  s.steps = run;
  // the placement of contact_angle.cpp: g from 3x down, s_sf up from 0.35 s_ff, over 70 % of settling
  s.schedules = ramp("g", 0, settle * 7 / 10, 3 * g, g) + ramp("s_sf", 0, settle * 7 / 10, 0.35 * sff, 0.5 * sff);
  s.particles = plate(0.0) + drop(Vec3(0.0, 0.0, 1.62), R);
  return s.str();
}

std::string drop_scene(std::uint64_t settle, std::uint64_t run) {
  SceneText s;
  s.name = "agreement-drop";
  s.seed = 4;
  s.domain(Vec3::Constant(-4.0), Vec3::Constant(4.0));
  s.set("s_ff", model::ModelParams{}.s_ff).set("viscosity", 0.1);
  s.settle = settle;
  s.damping = 0.004;
  s.steps = run;
  s.particles = drop(Vec3::Zero(), 2.0);
  return s.str();
}

struct Measured {
  BlockMean theta, sigma;
};

Measured measure(const Context& ctx, BackendKind b, std::uint64_t settle, std::uint64_t run, Table& series) {
  Measured m;
  {
    Run r = start_run(sessile_scene(settle, run), std::string("agreement sessile ") + to_string(b), ctx, b);
    std::vector<double> th;
    ContactAngleOptions o;
    run_sampling(*r.sim, 25, [&](const Simulation& s) {
      if (s.step_index() <= settle + run / 2) return;
      const double t = sessile_drop_shape(s.particles(), s.config().box, r.mass(), o).theta_fit;
      th.push_back(t);
      series.add({b == BackendKind::reference ? 0.0 : 1.0, 0.0, s.time(), t});
    });
    m.theta = block_mean(th, 4);
  }
  {
    Run r = start_run(drop_scene(settle, run), std::string("agreement drop ") + to_string(b), ctx, b);
    const std::size_t n = r.sim->particles().count(Kind::fluid);
    std::vector<double> sg;
    run_sampling(*r.sim, 10, [&](const Simulation& s) {
      const auto& ps = s.particles();
      Vec3 c = Vec3::Zero();
      for (const auto& x : ps.x) c += x;
      c /= static_cast<double>(ps.size());
      const double Req = equivalent_radius(n, r.mass(), 39.2);
      const double P0 = virial_pressure(ps, s.forces().virial, s.config().box, c, Req - 1.0, r.mass());
      sg.push_back(Req * P0 / 2.0);
      series.add({b == BackendKind::reference ? 0.0 : 1.0, 1.0, s.time(), Req * P0 / 2.0});
    });
    m.sigma = block_mean(sg, 8);
  }
  ctx.say(std::string("  ") + to_string(b) + ": theta = " + fmt(m.theta.mean) + " +- " + fmt(m.theta.error) +
          ", sigma_R = " + fmt(m.sigma.mean) + " +- " + fmt(m.sigma.error));
  return m;
}

}  // namespace

CaseResult run_backend_agreement(const Context& ctx) {
  CaseResult r = start_case(ctx, "backend-agreement");
  const std::uint64_t settle = ctx.quick ? 1500 : 3000, run = ctx.quick ? 1500 : 4000;
  Table series{{"backend", "quantity", "time", "value"}, {}};
  const Measured a = measure(ctx, BackendKind::reference, settle, run, series);
  const Measured b = measure(ctx, BackendKind::optimized, settle, run, series);
  series.write(ctx, r, "backend-agreement-series.csv", "backend 0 reference, 1 optimized; quantity 0 theta, 1 sigma_R");
  const double et = std::hypot(a.theta.error, b.theta.error), es = std::hypot(a.sigma.error, b.sigma.error);
  r.checks.push_back(make_check("θ(optimized) - θ(reference) [deg], R = 1.5 h sessile drop",
                                b.theta.mean - a.theta.mean, et, 0.0, 3.0 * et + 1e-6, Relation::within,
                                "same physics: 3 combined standard errors of the time means (1e-6 degree floor for "
                                "runs that stay bit-close)"));
  r.checks.push_back(make_check("σ_R(optimized) - σ_R(reference) [m/t^2], R = 2 h free drop",
                                b.sigma.mean - a.sigma.mean, es, 0.0, 3.0 * es + 1e-9 * std::abs(a.sigma.mean),
                                Relation::within,
                                "same physics: 3 combined standard errors of the block means (relative 1e-9 floor)"));
  r.reports.push_back({"θ reference [deg]", a.theta.mean, a.theta.error, ""});
  r.reports.push_back({"θ optimized [deg]", b.theta.mean, b.theta.error, ""});
  r.reports.push_back({"σ_R reference", a.sigma.mean, a.sigma.error, ""});
  r.reports.push_back({"σ_R optimized", b.sigma.mean, b.sigma.error, ""});
  r.notes.push_back(
      "Sessile drop R = 1.5 h, s_sf/s_ff = 0.5 (placement ramps as contact-angle), finite 6.07 h plate, " +
      std::to_string(settle) + " damped + " + std::to_string(run) +
      " released steps; free drop R = 2 h, same step counts.");
  return r;
}

}  // namespace pfsph::verify
