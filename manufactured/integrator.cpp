// Case integrator: the order of model.md §9's velocity Verlet on smooth conservative problems,
// through the full time loop (Simulation::step) and both backends, at dt, dt/2 and dt/4.
//
// 1. A pair in the well of the interaction force (eq. 3): two particles, cohesion only, released at
//    rest at r0 = 0.40 h, oscillate about phi's zero r_e = 0.4529 h. The relative coordinate obeys
//    r'' = 2 s phi(r) / m, integrated independently to 1e-13 by GSL (rk8pd): the exact answer.
// 2. A periodic fcc box under pressure alone (rho0 = 30, so P ~ 9 > 0 everywhere and the lattice is
//    stable) with a small velocity wave: many-body, no exact solution; the error at dt is measured
//    against a run at dt/16 (whose own error is 1/256 of the dt run's at second order).
// Expected order 2 for positions and velocities in both.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>

#include "manufactured/analytic.hpp"
#include "manufactured/suite.hpp"
#include "model/interaction.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"

namespace pfsph::manufactured {

using verify::make_check;
using verify::Relation;
using verify::toml;

namespace {

constexpr double kS = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)
constexpr double kR0 = 0.40;

struct PairState {
  double r = 0, rdot = 0;
};

/// r'' = 2 s phi(r) / m (m = 1) from (r0, 0) to time T, GSL rk8pd at 1e-13 absolute and relative.
PairState exact_pair(double T) {
  auto rhs = [](double, const double y[], double f[], void*) -> int {
    f[0] = y[1];
    f[1] = 2.0 * kS * model::phi(y[0], model::InteractionShape{});
    return GSL_SUCCESS;
  };
  struct HandlerOff {  // errors come back as return codes; the old handler is restored
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    ~HandlerOff() { gsl_set_error_handler(old); }
  } handler;
  gsl_odeiv2_system sys{rhs, nullptr, 2, nullptr};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-13, 1e-13);
  double t = 0, y[2] = {kR0, 0.0};
  const int rc = gsl_odeiv2_driver_apply(d, &t, T, y);
  gsl_odeiv2_driver_free(d);
  if (rc != GSL_SUCCESS)
    throw std::runtime_error("integrator: the reference ODE solve failed (GSL code " + std::to_string(rc) + ")");
  return {y[0], y[1]};
}

std::string pair_scene(double dt, std::uint64_t steps) {
  verify::SceneText s;
  s.name = "integrator-pair";
  s.domain(Vec3::Constant(-2.0), Vec3::Constant(2.0));
  s.effects = {"cohesion"};
  s.set("s_ff", kS);
  s.dt = dt;
  s.damping = std::nullopt;  // no settling
  s.steps = steps;
  s.particles = verify::block(Vec3::Zero(), Vec3::Constant(0.5));
  return s.str();
}

std::string wave_scene(double dt, std::uint64_t steps) {
  const double L = 5 * verify::fcc_cell();
  verify::SceneText s;
  s.name = "integrator-wave";
  s.domain(Vec3::Zero(), Vec3::Constant(L), {true, true, true});
  s.effects = {"pressure"};
  s.set_eos("rho0", 30.0);
  s.dt = dt;
  s.damping = std::nullopt;  // no settling
  s.steps = steps;
  s.particles = verify::block(Vec3::Zero(), Vec3::Constant(L));
  return s.str();
}

struct Final {
  std::vector<Vec3> x, v;
};

Final run_to_end(const std::string& scene, const std::string& name, const verify::Context& ctx, BackendKind b,
                 const std::function<void(ParticleSet&)>& edit) {
  verify::Run r = verify::start_run(scene, name, ctx, b, edit);
  while (!r.sim->done()) r.sim->step();
  Final f;
  const auto& p = r.sim->particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.x.push_back(r.sim->config().box.unwrapped(p.x[i], p.image[i]));
    f.v.push_back(p.v[i]);
  }
  return f;
}

}  // namespace

verify::CaseResult run_integrator(const verify::Context& ctx) {
  verify::CaseResult r = verify::start_case(ctx, "integrator");
  verify::Table t{{"problem", "backend", "dt", "x_err", "v_err"}, {}};
  const double dt0 = 0.04;
  const std::vector<double> dts{dt0, dt0 / 2, dt0 / 4};

  // --- 1. the pair, against the exact solution --------------------------------------------------
  const double T = 12.0;  // about two periods of the well (omega^2 = 2 s |phi'(r_e)|)
  const PairState ex = exact_pair(T);
  auto place_pair = [](ParticleSet& ps) {
    ParticleSet q;
    q.add(Kind::fluid, Vec3(-kR0 / 2, 0, 0));
    q.add(Kind::fluid, Vec3(kR0 / 2, 0, 0));
    q.resize_fields();
    ps = q;
  };
  for (BackendKind b : {BackendKind::reference, BackendKind::optimized}) {
    std::vector<double> ex_x, ev;
    for (double dt : dts) {
      const auto steps = static_cast<std::uint64_t>(std::llround(T / dt));
      const Final f = run_to_end(pair_scene(dt, steps), "integrator pair", ctx, b, place_pair);
      const double rr = f.x[1].x() - f.x[0].x(), rd = f.v[1].x() - f.v[0].x();
      ex_x.push_back(std::abs(rr - ex.r));
      ev.push_back(std::abs(rd - ex.rdot));
      t.add({0, b == BackendKind::reference ? 0.0 : 1.0, dt, ex_x.back(), ev.back()});
    }
    const std::string bn = to_string(b);
    const std::string why =
        "expected 2 (velocity Verlet, model.md §9, for forces independent of v); band 0.15: the next term of the "
        "error expansion is O((ω dt)^2) relative (<= 0.3 % at ω dt <= 0.05), and φ's third derivative jumps at "
        "r = 0.4 h and 0.5 h (a C^2 force: O(dt^3) local errors at each crossing, which leave the global order 2 "
        "but add a small non-asymptotic term); reference solution GSL rk8pd at 1e-13";
    r.checks.push_back(order_check("pair in the well, position: order in dt (" + bn + ")", observed_order(dts, ex_x),
                                   2.0, 0.15, false, why));
    r.checks.push_back(order_check("pair in the well, velocity: order in dt (" + bn + ")", observed_order(dts, ev), 2.0,
                                   0.15, false, why));
    r.reports.push_back({"pair position error at dt = 0.04 (" + bn + ")", ex_x[0], 0, "h, at t = 12"});
  }

  // --- 2. the lattice wave, against dt/16 ----------------------------------------------------------
  const double Tw = ctx.quick ? 4.0 : 8.0, U = 0.01;
  auto wave = [U](ParticleSet& ps) {
    const double L = 5 * verify::fcc_cell(), k = 2.0 * std::numbers::pi / L;
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.v[i] = U * Vec3(std::sin(k * ps.x[i].y()), std::sin(k * ps.x[i].z()), std::sin(k * ps.x[i].x()));
  };
  for (BackendKind b : {BackendKind::reference, BackendKind::optimized}) {
    const double fine = dt0 / 16;
    const Final ref = run_to_end(wave_scene(fine, static_cast<std::uint64_t>(std::llround(Tw / fine))),
                                 "integrator wave", ctx, b, wave);
    std::vector<double> ex_x, ev;
    for (double dt : dts) {
      const Final f = run_to_end(wave_scene(dt, static_cast<std::uint64_t>(std::llround(Tw / dt))), "integrator wave",
                                 ctx, b, wave);
      double dxm = 0, dvm = 0;
      for (std::size_t i = 0; i < f.x.size(); ++i) {
        dxm = std::max(dxm, (f.x[i] - ref.x[i]).norm());
        dvm = std::max(dvm, (f.v[i] - ref.v[i]).norm());
      }
      ex_x.push_back(dxm);
      ev.push_back(dvm);
      t.add({1, b == BackendKind::reference ? 0.0 : 1.0, dt, dxm, dvm});
    }
    const std::string bn = to_string(b);
    const std::string why =
        "expected 2; band 0.15: the dt/16 reference carries 1/256 of the dt run's error (a slope shift <= 0.01), "
        "and the O((c k dt)^2) next term of the expansion is below 1 % at these dt";
    r.checks.push_back(order_check("lattice wave, position: order in dt (" + bn + ")", observed_order(dts, ex_x), 2.0,
                                   0.15, false, why));
    r.checks.push_back(order_check("lattice wave, velocity: order in dt (" + bn + ")", observed_order(dts, ev), 2.0,
                                   0.15, false, why));
  }
  t.write(ctx, r, "integrator.csv", "problem 0: pair in the well (exact: GSL), 1: lattice wave (against dt/16)");
  std::ostringstream md;
  md << "Errors at the end (maxima over particles):\n\n| problem | backend | dt | position error [h] | velocity error "
        "[h/t] |\n|---|---|---|---|---|\n";
  for (const auto& row : t.rows)
    md << "| " << (row[0] == 0 ? "pair in the well" : "lattice wave") << " | "
       << (row[1] == 0 ? "reference" : "optimized") << " | " << verify::fmt(row[2]) << " | " << verify::fmt(row[3])
       << " | " << verify::fmt(row[4]) << " |\n";
  r.notes.push_back(md.str());
  r.notes.push_back("Pair: s = " + verify::fmt(kS) + ", m = 1, r0 = 0.40 h at rest, t = 12 (" + verify::fmt(ex.r) +
                    " h at the end, exact). Wave: 500-particle periodic fcc box (5 cells, 2.34 h), pressure only "
                    "with rho0 = 30 (c0^2 = 1), v = 0.01 (sin ky, sin kz, sin kx), k = 2π/L, to t = " +
                    verify::fmt(Tw) + ". Errors are the maxima over particles at the end.");
  return r;
}

}  // namespace pfsph::manufactured
