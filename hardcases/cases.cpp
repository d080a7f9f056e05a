// The hard cases (hardcases/suite.hpp). Sizes: smoke (the sanitizer build), quick (the test command's
// Release run), full (`pfsph hard-cases`, docs/reports/hard-cases.md).
#include <cmath>
#include <random>
#include <sstream>

#include "hardcases/probe.hpp"
#include "hardcases/suite.hpp"
#include "suite/scene_text.hpp"

namespace pfsph::hard {

using verify::block;
using verify::CaseResult;
using verify::Context;
using verify::drop;
using verify::fmt;
using verify::make_check;
using verify::plate_scene;
using verify::Relation;
using verify::SceneText;
using verify::toml;

namespace {

template <class T>
T pick(const Context& ctx, T smoke, T quick, T full) {
  return ctx.smoke ? smoke : ctx.quick ? quick : full;
}

const char* kGuards =
    "Simulation checks after every step: finite x, v, a; density > 0 and in the EOS's range; no fluid particle "
    "inside a wall; max|v|/c below run.mach_limit = 1. 1 = the run reached its last step";
const char* kEnergy =
    "total energy (kinetic + EOS internal + interaction + gravitational, + the plates' backstop when on) cannot "
    "grow in a scene without noise, "
    "driving or moving walls (viscosity and damping only remove it); measured: the largest gain over the lowest "
    "energy sampled before, max_t [E(t) - min_{s<=t} E(s)], samples every 50 steps, in units of N m (0.01 c)^2 / 2, "
    "the energy of every particle at Mach 0.01 (a divergent run "
    "reaches ~10^4 of these)";
const char* kMomentum =
    "pair forces are antisymmetric, so the fluid's momentum is conserved in a closed periodic or open scene up "
    "to round-off; bound: 8 eps x steps x max over samples of dt sum_i m |a_i| (linear accumulation of a few ulps "
    "per particle and step); measured |P(t) - P(0)| / bound";

/// One case's runs: the guards' verdicts, gates, margins and one time series for the plot.
class Runs {
 public:
  Runs(const Context& ctx, const char* name) : ctx_(ctx), r(verify::start_case(ctx, name)) {
    series_.columns = {"run", "step", "t", "e_rise", "mach", "rho_min", "rho_max", "ke"};
  }

  Probe run(const SceneText& s, const std::string& label, ProbeOptions o = {}) {
    const double k = static_cast<double>(labels_.size());
    labels_.push_back(label);
    auto user = o.on_sample;
    o.on_sample = [this, k, user](const Simulation& sim, const Observables& ob, const Probe& pr) {
      const double scale = pr.energy_tolerance();
      series_.add({k, static_cast<double>(sim.step_index()), sim.time(), scale > 0 ? (ob.total - pr.e0) / scale : 0.0,
                   ob.mach, ob.fluid ? ob.rho_min / pr.rho0 : 1.0, ob.fluid ? ob.rho_max / pr.rho0 : 1.0, ob.kinetic});
      if (user) user(sim, ob, pr);
    };
    ctx_.say("-- " + label);
    Probe p = probe(s.str(), r.name + " " + label, ctx_, o);
    std::ostringstream m;
    m << label << ": " << p.steps << " steps of dt = " << fmt(p.dt) << " (" << fmt(p.dt / p.bounds.min())
      << " of the bound, " << p.bounds.limiting() << "), " << p.fluid << " fluid particles, " << fmt(p.seconds) << " s";
    if (!p.failure.empty()) m << "; stopped by the guards: " << p.failure;
    for (const auto& w : p.warnings) m << "; monitor: " << w;
    r.notes.push_back(m.str());
    return p;
  }

  void finished(const Probe& p, const std::string& label) {
    r.checks.push_back(make_check(label + ": ran to its last step (guards held)", p.finished() ? 1.0 : 0.0, 0.0, 1.0,
                                  0.0, Relation::within, kGuards));
  }
  void energy(const Probe& p, const std::string& label) {
    const double tol = p.energy_tolerance();
    r.checks.push_back(make_check(label + ": total-energy rise / N m (0.01 c)^2/2", tol > 0 ? p.e_rise / tol : 0.0, 0.0,
                                  0.0, 1.0, Relation::at_most, kEnergy));
  }
  void momentum(const Probe& p, const std::string& label) {
    const double bound = std::max(p.p_roundoff, std::numeric_limits<double>::min());
    r.checks.push_back(make_check(label + ": momentum drift / round-off bound", p.p_drift / bound, 0.0, 0.0, 1.0,
                                  Relation::at_most, kMomentum));
    r.reports.push_back(
        {label + ": momentum drift |P(t) - P(0)| (m h/t)", p.p_drift, 0.0, "round-off bound " + fmt(p.p_roundoff)});
  }
  void margins(const Probe& p, const std::string& label, bool wall) {
    if (p.fluid) {
      r.reports.push_back(
          {label + ": density range rho/rho0 (min)", p.rho_min / p.rho0, 0.0,
           "max " + fmt(p.rho_max / p.rho0) + " over samples; the guards require rho in the EOS range"});
      r.reports.push_back({label + ": max Mach number", p.mach_max, 0.0, "warning at 0.1, stop at 1"});
    }
    if (wall && p.fluid)
      r.reports.push_back({label + ": lowest fluid z (wall surface at z = 0)", p.z_min, 0.0,
                           "the guards stop a run whose fluid enters the solid (z < surface - layer)"});
  }
  /// A refusal: `what` ran and should have thrown a message containing `expect`.
  void refused(const std::string& label, const std::function<void()>& what, const std::string& expect) {
    std::string msg;
    try {
      what();
    } catch (const std::exception& e) {
      msg = e.what();
    }
    const bool ok = !msg.empty() && msg.find(expect) != std::string::npos;
    r.checks.push_back(make_check(label + ": refused with a message naming the problem", ok ? 1.0 : 0.0, 0.0, 1.0, 0.0,
                                  Relation::within, "1 = an exception whose message contains \"" + expect + "\""));
    r.notes.push_back(label + ": " + (msg.empty() ? std::string("NOT refused") : "refused: \"" + msg + "\""));
  }
  CaseResult done() {
    std::string legend;
    for (std::size_t k = 0; k < labels_.size(); ++k) legend += (k ? "; " : "") + std::to_string(k) + " = " + labels_[k];
    series_.write(ctx_, r, r.name + "-series.csv", "runs: " + legend);
    return std::move(r);
  }
  const Context& ctx() const { return ctx_; }

 private:
  const Context& ctx_;
  verify::Table series_;
  std::vector<std::string> labels_;

 public:
  CaseResult r;
};

SceneText free_drop(const std::string& name, double R) {
  SceneText s;
  s.name = name;
  s.particles = drop(Vec3::Zero(), R);
  return s;
}

double initial_bound(const SceneText& s, const Context& ctx) {
  SceneText t = s;
  t.dt = 1e-3;
  t.force = false;
  t.steps = 1;
  verify::Run r = verify::start_run(t.str(), s.name + " bounds", ctx);
  return r.sim->dt_bounds().min();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
CaseResult run_timestep(const Context& ctx) {
  Runs c(ctx, "timestep");
  const double R = pick(ctx, 1.0, 1.2, 2.5);
  SceneText s = free_drop("timestep", R);
  const double b = initial_bound(s, ctx);
  c.r.reports.push_back(
      {"stability bound min(model.md §9) at the start (t)", b, 0.0, "free drop R = " + fmt(R) + " h"});

  // 1. 0.9 of the bound for many steps
  s.dt = 0.9 * b;
  s.steps = pick<std::uint64_t>(ctx, 300, 2000, 10000);
  const Probe a = c.run(s, "dt = 0.9 bound");
  c.finished(a, "dt = 0.9 bound");
  c.energy(a, "dt = 0.9 bound");
  c.momentum(a, "dt = 0.9 bound");
  c.margins(a, "dt = 0.9 bound", false);

  // 2. the true limit, by bisection on a finite horizon
  verify::Table trials;
  trials.columns = {"dt_over_bound", "stable", "steps", "e_rise", "mach_max"};
  const std::uint64_t horizon = pick<std::uint64_t>(ctx, 100, 300, 2000);
  const int iterations = pick(ctx, 2, 4, 6);
  auto stable = [&](double f) {
    SceneText t = s;
    t.dt = f * b;
    t.force = f > 1.0;
    t.steps = horizon;
    ProbeOptions o;
    o.every = 10;
    verify::Context quiet = ctx;
    quiet.log = {};
    const Probe p = probe(t.str(), "timestep trial", quiet, o);
    const bool ok = p.finished() && p.e_rise <= p.energy_tolerance();
    trials.add({f, ok ? 1.0 : 0.0, static_cast<double>(p.steps), p.e_rise / p.energy_tolerance(), p.mach_max});
    ctx.say("  trial dt = " + fmt(f) + " bound: " + (ok ? "stable" : "unstable") + " (" + std::to_string(p.steps) +
            " steps)");
    return ok;
  };
  double lo = 1.0, hi = 8.0;
  const bool lo_ok = stable(lo);
  bool hi_ok = stable(hi);
  while (hi_ok && hi < 64.0) {
    lo = hi;
    hi *= 2.0;
    hi_ok = stable(hi);
  }
  if (hi_ok) lo = hi;  // stable up to the top of the search: no unstable dt found
  if (lo_ok && !hi_ok)
    for (int k = 0; k < iterations; ++k) {
      const double mid = std::sqrt(lo * hi);
      (stable(mid) ? lo : hi) = mid;
    }
  trials.write(ctx, c.r, "timestep-trials.csv", "stability trials of " + std::to_string(horizon) + " steps");
  c.r.checks.push_back(make_check(
      "largest stable dt found / model.md §9 bound", lo_ok ? lo : 0.0, 0.0, 1.0, 0.0, Relation::at_least,
      "the bounds are sufficient conditions, so the measured limit must lie at or above them; limit = largest dt "
      "that ran " +
          std::to_string(horizon) + " steps with the guards holding and the energy bounded (bisection in log dt, " +
          std::to_string(iterations) + " halvings; bracket [" + fmt(lo) + ", " + fmt(hi) + "])"));
  c.r.reports.push_back({"smallest unstable dt found / bound", hi_ok ? std::nan("") : hi, 0.0,
                         hi_ok ? "none up to the search's top (NaN)" : "the measured limit lies in [lo, hi]"});

  // 3. beyond the bound without force: refused
  c.refused(
      "dt = 1.1 bound, not forced",
      [&] {
        SceneText t = s;
        t.dt = 1.1 * b;
        verify::start_run(t.str(), "timestep refused", ctx);
      },
      "exceeds the");

  // 4. forced far beyond the limit: the guards stop it, the last good state is kept
  {
    SceneText t = s;
    t.dt = 2.0 * hi * b;
    t.force = true;
    t.steps = 4 * horizon;
    verify::Context quiet = ctx;
    quiet.log = {};
    verify::Run run = verify::start_run(t.str(), "timestep forced", quiet);
    std::string msg;
    try {
      run.sim->run({});
    } catch (const InvariantViolation& e) {
      msg = e.what();
    }
    // the state left must be the one before the failing step: the same scene stepped as far again
    // (the run is deterministic) gives it bit for bit
    verify::Run again = verify::start_run(t.str(), "timestep forced, again", quiet);
    while (again.sim->step_index() < run.sim->step_index()) again.sim->step();
    const auto &left = run.sim->particles(), &before = again.sim->particles();
    const bool good = left.x == before.x && left.v == before.v;
    c.r.checks.push_back(make_check(
        "dt = " + fmt(2.0 * hi) + " bound, forced: stopped by the guards", msg.empty() ? 0 : 1, 0.0, 1.0, 0.0,
        Relation::within,
        "1 = an InvariantViolation naming step, particle and quantity before " + std::to_string(t.steps) + " steps"));
    c.r.checks.push_back(make_check("forced run: the state left is the last good one", good ? 1 : 0, 0.0, 1.0, 0.0,
                                    Relation::within,
                                    "Simulation::run rolls back to the state before the failing step: 1 = positions "
                                    "and velocities equal bit for bit to a rerun stopped at that step"));
    c.r.notes.push_back("forced dt = " + fmt(2.0 * hi) + " bound: \"" + msg + "\"; left at step " +
                        std::to_string(run.sim->step_index()));
  }
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_high_reynolds(const Context& ctx) {
  Runs c(ctx, "high-reynolds");
  const double R = pick(ctx, 1.0, 1.2, 2.0), v0 = 0.05, mu = 0.01, sff = 0.24;
  SceneText s;
  s.name = "high-reynolds";
  s.set("viscosity", toml(mu)).set("s_ff", toml(sff));
  s.particles = drop(Vec3(-(R + 0.5), 0, 0), R, Vec3(v0, 0, 0)) + drop(Vec3(R + 0.5, 0, 0), R, Vec3(-v0, 0, 0));
  s.steps = pick<std::uint64_t>(ctx, 300, 1500, 4000);
  const Probe p = c.run(s, "two drops colliding");
  const double rho = p.rho0, V13 = std::cbrt(4.0 / 3.0 * M_PI * R * R * R);
  c.r.reports.push_back({"Re = rho v_rel V^(1/3) / mu (eq. 14)", rho * 2 * v0 * V13 / mu, 0.0,
                         "mu = 0.01 (the paper's lowest), s_ff = 0.24 (1.33x the paper's 0.18, the top of the "
                         "Young-Laplace sweep), v_rel = 0.1"});
  c.finished(p, "collision");
  c.energy(p, "collision");
  c.momentum(p, "collision");
  c.margins(p, "collision", false);
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_strong_adhesion(const Context& ctx) {
  Runs c(ctx, "strong-adhesion");
  const int n = pick(ctx, 10, 14, 24);
  const double R = pick(ctx, 1.0, 1.2, 2.5), a = verify::fcc_cell();
  auto scene = [&](std::uint64_t settle, bool backstop = false) {
    SceneText s = plate_scene("strong-adhesion", n, n, 2 * R + 3);
    s.set("s_ff", "0.18").set("s_sf_ratio", "1.0").set("viscosity", "0.03").set("gravity", "1.1e-4");
    s.set("alpha", "45.0");
    if (backstop) s.set_string("wall_repulsion", "plane");
    s.particles += drop(Vec3(0.5 * n * a, 0.5 * n * a, R + 0.12), R);
    s.settle = settle;
    s.steps = pick<std::uint64_t>(ctx, 300, 1500, 8000);
    return s;
  };
  double near_wall = 0.0;
  ProbeOptions o;
  o.on_sample = [&](const Simulation& sim, const Observables&, const Probe&) {
    const auto& q = sim.particles();
    std::size_t k = 0, nf = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.is_fluid(i)) {
        ++nf;
        k += q.x[i].z() < 0.5;
      }
    near_wall = nf ? static_cast<double>(k) / static_cast<double>(nf) : 0.0;
  };
  // the protocol of the paper's section V and of scenes/sliding-drop.toml: damped settling, then release
  const std::uint64_t settle = pick<std::uint64_t>(ctx, 200, 500, 1000);
  const Probe p = c.run(scene(settle), "s_sf = s_ff, alpha = 45, settled " + std::to_string(settle) + " steps", o);
  c.finished(p, "settled");
  c.energy(p, "settled");
  c.margins(p, "settled", true);
  c.r.reports.push_back({"settled: fraction of the fluid within 0.5 h of the wall at the end", near_wall, 0.0,
                         "s_sf = s_ff, beyond the calibration's 0.95 (31.5 degrees): the drop spreads into a film"});
  // the same drop dropped onto the plate unsettled: the landing is the hard part (reported, see the notes)
  const Probe q = c.run(scene(0), "s_sf = s_ff, alpha = 45, released unsettled", o);
  c.r.reports.push_back(
      {"unsettled landing: steps run before the guards stopped it (0: it ran to the end)",
       q.finished() ? 0.0 : static_cast<double>(q.steps), 0.0,
       "a drop cut from the lattice, released 0.12 h above the plate without settling; seen at the quick size (R = "
       "1.2 h, also at s_sf = 0.8 s_ff): the landing pushes one particle between the top solid layer's particles "
       "at step ~330 and the wall guard names it (docs/reports/hard-cases.md)"});
  c.r.checks.push_back(make_check(
      "unsettled landing: ran to the end, or stopped by the wall-entry guard",
      (q.finished() || q.failure.find("entered wall") != std::string::npos) ? 1.0 : 0.0, 0.0, 1.0, 0.0,
      Relation::within,
      "whatever the landing does, the run must not continue with a particle inside the solid: 1 = completed or "
      "stopped with the wall-entry message"));
  // the same landing with the plates' backstop (physics.wall_repulsion = plane, docs/paper-departures.md E10)
  const Probe w = c.run(scene(0, true), "s_sf = s_ff, alpha = 45, released unsettled, wall_repulsion = plane", o);
  c.finished(w, "unsettled landing, wall_repulsion = plane");
  c.energy(w, "unsettled landing, wall_repulsion = plane");
  c.margins(w, "unsettled landing, wall_repulsion = plane", true);
  c.r.reports.push_back({"unsettled landing, wall_repulsion = plane: fraction of the fluid within 0.5 h of the wall",
                         near_wall, 0.0, "the same drop and landing as above with the plates' backstop"});
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_noise(const Context& ctx) {
  Runs c(ctx, "noise");
  const double kT = 5e-6;  // the paper's largest T* (section VI: 1e-6 ... 5e-6)
  const double a = verify::fcc_cell();
  double tsum = 0.0;
  int tn = 0;
  std::uint64_t half = 0;
  ProbeOptions o;
  o.on_sample = [&](const Simulation& sim, const Observables& ob, const Probe&) {
    if (sim.step_index() >= half && ob.fluid) {
      tsum += ob.kinetic / (1.5 * static_cast<double>(ob.fluid) * kT);
      ++tn;
    }
  };
  {
    const int cells = pick(ctx, 5, 5, 8);
    SceneText s;
    s.name = "noise-box";
    s.lo = {0, 0, 0};
    s.hi = {cells * a, cells * a, cells * a};
    s.periodic = {true, true, true};
    s.effects = {"pressure", "viscosity", "cohesion", "noise"};
    s.set("kT", toml(kT)).set("noise", "\"consistent\"");
    s.particles = block(Vec3::Zero(), Vec3::Constant(cells * a));
    s.steps = pick<std::uint64_t>(ctx, 100, 1000, 5000);
    half = s.steps / 2;
    const Probe p = c.run(s, "periodic box, kT* = 5e-6", o);
    c.finished(p, "box");
    c.momentum(p, "box");
    c.margins(p, "box", false);
    const double T = tn ? tsum / tn : 0.0;
    if (ctx.smoke)  // 100 steps (4 t) from a cold lattice: still heating
      c.r.checks.push_back(make_check("box: mean T_kin / T* over the second half (smoke: heating)", T, 0.0, 0.775,
                                      0.725, Relation::within,
                                      "the smoke run is 4 t long, shorter than the rise to T*: the noise must have "
                                      "heated the box (T >= 0.05 T*) and not run away (T <= 1.5 T*)"));
    else
      c.r.checks.push_back(make_check(
          "box: mean T_kin / T* over the second half", T, 0.0, 1.0, 0.5, Relation::within,
          "a stability gate, not the equipartition check (that is `pfsph verify thermostat`, to 4 %): the kinetic "
          "temperature must neither run away nor die; from a cold lattice it rises to T* within ~10 t (friction time "
          "rho h^2 / (18 mu) ~ 0.2 t per pair)"));
  }
  {
    tsum = 0.0;
    tn = 0;
    const int n = pick(ctx, 10, 10, 14);
    const double R = pick(ctx, 1.0, 1.2, 2.0);
    SceneText s = plate_scene("noise-wall", n, n, 2 * R + 3);
    s.effects.push_back("noise");
    s.set("kT", toml(kT)).set("noise", "\"consistent\"").set("s_sf_ratio", "0.5");
    s.set("gravity", "0.0");
    s.particles += drop(Vec3(0.5 * n * a, 0.5 * n * a, R + 0.12), R);
    s.steps = pick<std::uint64_t>(ctx, 100, 800, 3000);
    half = s.steps / 2;
    const Probe p = c.run(s, "drop on a plate, kT* = 5e-6", o);
    c.finished(p, "wall");
    c.margins(p, "wall", true);
    c.r.reports.push_back({"wall: mean T_kin / T* over the second half", tn ? tsum / tn : 0.0, 0.0,
                           "the drop's relaxation from its lattice cut adds to the thermal energy"});
  }
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_slide_impact(const Context& ctx) {
  Runs c(ctx, "slide-impact");
  const int n = pick(ctx, 10, 14, 24);
  const double R = pick(ctx, 1.0, 1.2, 2.0), a = verify::fcc_cell();
  Vec3 com0 = Vec3::Zero(), com1 = Vec3::Zero();
  double t0 = 0, t1 = 0;
  ProbeOptions o;
  o.on_sample = [&](const Simulation& sim, const Observables& ob, const Probe& pr) {
    if (pr.steps == 0) {
      com0 = ob.com;
      t0 = sim.time();
    }
    com1 = ob.com;
    t1 = sim.time();
  };
  {
    SceneText s = plate_scene("slide-90", n, n, 2 * R + 3);
    s.set("s_sf_ratio", "0.5").set("viscosity", "0.1").set("gravity", "1.1e-4").set("alpha", "90.0");
    s.particles += drop(Vec3(0.5 * n * a, 0.5 * n * a, R + 0.12), R);
    s.steps = pick<std::uint64_t>(ctx, 300, 1500, 6000);
    const Probe p = c.run(s, "slide at alpha = 90", o);
    c.finished(p, "alpha = 90");
    c.energy(p, "alpha = 90");
    c.margins(p, "alpha = 90", true);
    const double v = t1 > t0 ? (com1.x() - com0.x()) / (t1 - t0) : 0.0;
    c.r.checks.push_back(
        make_check("alpha = 90: mean downhill speed of the centre of mass (h/t)", v, 0.0, 1e-4, 0.0, Relation::at_least,
                   "gravity along the plate (+x, g = 1.1e-4) moves the drop downhill: at least 1e-4 h/t (free "
                   "fall would reach 1.3e-3 h/t in the smoke run's 12 t)"));
    c.r.reports.push_back({"alpha = 90: centre of mass off the plate (z, h)", com1.z(), 0.0,
                           "the drop stays attached (s_sf = 0.5 s_ff); started at " + fmt(com0.z())});
  }
  {
    const double h0 = pick(ctx, 1.5, 1.5, 2.0), v0 = 0.05;
    SceneText s = plate_scene("impact", n, n, 2 * R + h0 + 3);
    s.set("s_sf_ratio", "0.5").set("viscosity", "0.1").set("gravity", "1.1e-4").set("alpha", "0.0");
    s.particles += drop(Vec3(0.5 * n * a, 0.5 * n * a, R + h0), R, Vec3(0, 0, -v0));
    s.steps = pick<std::uint64_t>(ctx, 400, 1500, 3000);
    double z_end = std::numeric_limits<double>::infinity();
    ProbeOptions oi = o;
    oi.on_sample = [&](const Simulation& sim, const Observables& ob, const Probe& pr) {
      o.on_sample(sim, ob, pr);
      z_end = std::numeric_limits<double>::infinity();
      const auto& q = sim.particles();
      for (std::size_t k = 0; k < q.size(); ++k)
        if (q.is_fluid(k)) z_end = std::min(z_end, q.x[k].z());
    };
    const Probe p = c.run(s, "impact at 0.05 h/t from " + fmt(h0) + " h", oi);
    c.finished(p, "impact");
    c.energy(p, "impact");
    c.margins(p, "impact", true);
    c.r.checks.push_back(make_check("impact: lowest fluid z at the end (h)", z_end, 0.0, 1.0, 0.0, Relation::at_most,
                                    "it starts " + fmt(h0) + " h above the surface and falls at 0.05 h/t (and g) for " +
                                        fmt(s.steps * s.dt) +
                                        " t: by the end it must be within the interaction range h of the wall"));
  }
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_close_pairs(const Context& ctx) {
  Runs c(ctx, "close-pairs");
  const double L = pick(ctx, 2.1, 2.5, 3.5);
  SceneText s;
  s.name = "close-pairs";
  s.lo = {0, 0, 0};
  s.hi = {L, L, L};
  s.periodic = {true, true, true};
  s.particles = block(Vec3::Zero(), Vec3::Constant(L));
  s.settle = pick<std::uint64_t>(ctx, 100, 1000, 2000);
  s.steps = pick<std::uint64_t>(ctx, 100, 1000, 2000);
  const int pairs = 5;
  const double close = 0.01;
  model::Box box;
  box.lo = Vec3::Zero();
  box.hi = Vec3::Constant(L);
  box.periodic = {true, true, true};
  double d_start = 0.0;
  auto randomise = [&](ParticleSet& p) {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0.0, L);
    std::normal_distribution<double> g;
    for (auto& x : p.x) x = Vec3(u(rng), u(rng), u(rng));
    for (int k = 0; k < pairs; ++k) {
      Vec3 d(g(rng), g(rng), g(rng));
      d *= close / d.norm();
      Vec3 y = p.x[2 * k] + d;
      std::array<int, 3> img{};
      box.wrap(y, img);
      p.x[2 * k + 1] = y;
    }
    d_start = min_pair_distance(p, box);
  };
  double d_end = 0.0;
  ProbeOptions o;
  o.edit = randomise;
  o.on_sample = [&](const Simulation& sim, const Observables&, const Probe& pr) {
    if (sim.done() || pr.steps + 50 > s.settle + s.steps) d_end = min_pair_distance(sim.particles(), box);
  };
  const Probe p = c.run(s, "random start with pairs at 0.01 h", o);
  c.finished(p, "random start");
  c.energy(p, "random start");
  c.momentum(p, "random start");
  c.margins(p, "random start", false);
  c.r.reports.push_back(
      {"closest pair at the start (h)", d_start, 0.0, std::to_string(pairs) + " pairs placed at 0.01 h"});
  c.r.checks.push_back(make_check(
      "closest pair at the end (h)", d_end, 0.0, 0.1, 0.0, Relation::at_least,
      "relaxed: the interaction's repulsive core (A W(r, 0.8 h)) and the pressure hold liquid pairs near the mean "
      "spacing n^(-1/3) = 0.29 h; a third of it, 0.1 h (10x the start), is the floor"));
  c.refused(
      "two particles at one position",
      [&] {
        verify::start_run(s.str(), "close-pairs identical", ctx, std::nullopt, [&](ParticleSet& q) {
          randomise(q);
          q.x[1] = q.x[0];
        });
      },
      "same position");
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_degenerate(const Context& ctx) {
  Runs c(ctx, "degenerate");
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const std::uint64_t steps = pick<std::uint64_t>(ctx, 100, 400, 2000);
  auto only = [](std::vector<std::pair<Vec3, Vec3>> xv) {
    return [xv](ParticleSet& p) {
      ParticleSet q;
      for (const auto& [x, v] : xv) q.add(Kind::fluid, x, v);
      q.resize_fields();
      p = std::move(q);
    };
  };
  // a. one particle under gravity: exact ballistic motion (kick-drift-kick integrates a constant force exactly)
  {
    SceneText s;
    s.name = "single";
    s.effects = {"pressure", "viscosity", "cohesion", "gravity"};
    s.set("gravity", "1e-3");
    s.particles = block(Vec3::Zero(), Vec3::Constant(0.4));
    s.steps = steps;
    const Vec3 x0(0.1, 0.2, 0.3), v0(0.01, -0.02, 0.0);
    Vec3 x1 = Vec3::Zero();
    double t1 = 0;
    ProbeOptions o;
    o.edit = only({{x0, v0}});
    o.on_sample = [&](const Simulation& sim, const Observables&, const Probe&) {
      x1 = sim.particles().x[0];
      t1 = sim.time();
    };
    const Probe p = c.run(s, "single particle, g = 1e-3", o);
    c.finished(p, "single particle");
    const Vec3 exact = x0 + v0 * t1 + 0.5 * Vec3(0, 0, -1e-3) * t1 * t1;
    const double tol = 16 * eps * static_cast<double>(steps) * std::max(1.0, exact.norm());
    c.r.checks.push_back(make_check("single particle: |x - (x0 + v0 t + g t^2/2)| (h)", (x1 - exact).norm(), 0.0, 0.0,
                                    tol, Relation::at_most,
                                    "exact for a constant force; round-off: 16 eps |x| per step, linear in steps"));
  }
  // b. two particles out of each other's range: no force at all, straight lines
  {
    SceneText s;
    s.name = "isolated";
    s.particles = block(Vec3::Zero(), Vec3::Constant(0.4));
    s.steps = steps;
    const Vec3 x0(0, 0, 0), x1(3, 0, 0), v0(0.01, 0.0, 0.0), v1(-0.001, 0.003, 0.0);
    double amax = 0.0, dev = 0.0;
    ProbeOptions o;
    o.edit = only({{x0, v0}, {x1, v1}});
    o.on_sample = [&](const Simulation& sim, const Observables&, const Probe&) {
      const auto& q = sim.particles();
      for (std::size_t i = 0; i < 2; ++i) amax = std::max(amax, q.a[i].norm());
      dev = std::max(dev, (q.x[0] - (x0 + v0 * sim.time())).norm());
      dev = std::max(dev, (q.x[1] - (x1 + v1 * sim.time())).norm());
    };
    const Probe p = c.run(s, "two particles 3 h apart", o);
    c.finished(p, "no neighbours");
    c.r.checks.push_back(make_check("no neighbours: max |a|", amax, 0.0, 0.0, 0.0, Relation::at_most,
                                    "no pair within the support h: every term is exactly zero"));
    c.r.checks.push_back(make_check("no neighbours: deviation from x0 + v t (h)", dev, 0.0, 0.0,
                                    4 * eps * static_cast<double>(steps) * 4.0, Relation::at_most,
                                    "round-off of x += v dt: 4 eps |x| per step, |x| <= 4 h"));
  }
  // c. no fluid at all: a plate alone
  {
    SceneText s = plate_scene("empty", 6, 6, 2.0);
    s.set("s_sf_ratio", "0.5").set("gravity", "1e-4");
    s.steps = steps / 4;
    const Probe p = c.run(s, "plate only, no fluid");
    c.finished(p, "no fluid");
    c.r.checks.push_back(make_check("no fluid: fluid particles", static_cast<double>(p.fluid), 0.0, 0.0, 0.0,
                                    Relation::within, "the scene has none; the run must still step (walls only)"));
  }
  // d. a drop across the periodic boundary: the same densities as the drop in the middle
  {
    const double L = 6.0, R = pick(ctx, 1.0, 1.2, 1.5);
    SceneText s;
    s.name = "boundary-drop";
    s.lo = {0, 0, 0};
    s.hi = {L, L, L};
    s.periodic = {true, true, true};
    s.particles = drop(Vec3::Constant(0.5 * L), R);
    s.steps = steps;
    verify::Run mid = verify::start_run(s.str(), "drop in the middle", ctx);
    auto shift = [L](ParticleSet& p) {
      for (auto& x : p.x)
        for (int k = 0; k < 3; ++k) {
          x[k] -= 0.5 * L;
          if (x[k] < 0) x[k] += L;
        }
    };
    verify::Run edge = verify::start_run(s.str(), "drop on the corner", ctx, std::nullopt, shift);
    double worst = 0.0;
    const auto &pm = mid.sim->particles(), &pe = edge.sim->particles();
    for (std::size_t i = 0; i < pm.size(); ++i) worst = std::max(worst, std::abs(pe.rho[i] / pm.rho[i] - 1.0));
    c.r.checks.push_back(make_check(
        "drop across the periodic corner: max |rho/rho_middle - 1| at the start", worst, 0.0, 0.0, 1e-12,
        Relation::at_most,
        "the same drop shifted by L/2 through the corner (8 periodic images meet in it): only the summation order "
        "and the shift's rounding (1e-15 h) differ; ~170 terms of relative error eps: 170 eps = 4e-14, with margin "
        "1e-12"));
    ProbeOptions o;
    o.edit = shift;
    const Probe p = c.run(s, "drop on the periodic corner", o);
    c.finished(p, "corner drop");
    c.energy(p, "corner drop");
    c.momentum(p, "corner drop");
  }
  // e. the smallest periodic box, 2 h: both backends, and 1.9 h refused
  {
    SceneText s;
    s.name = "box-2h";
    s.lo = {0, 0, 0};
    s.hi = {2, 2, 2};
    s.periodic = {true, true, true};
    s.particles = block(Vec3::Zero(), Vec3::Constant(2.0));
    s.steps = steps;
    verify::Run ref = verify::start_run(s.str(), "2 h box reference", ctx, BackendKind::reference);
    verify::Run opt = verify::start_run(s.str(), "2 h box optimized", ctx, BackendKind::optimized);
    double worst = 0.0;
    for (std::size_t i = 0; i < ref.sim->particles().size(); ++i)
      worst = std::max(worst, (ref.sim->particles().a[i] - opt.sim->particles().a[i]).norm());
    c.r.checks.push_back(make_check("2 h box: max |a_reference - a_optimized| at the start (h/t^2)", worst, 0.0, 0.0,
                                    1e-12, Relation::at_most,
                                    "the cell list has 2 cells per axis, each neighbour reached once (minimum image); "
                                    "round-off of ~200 terms of |a| <~ 0.1, with margin"));
    const Probe p = c.run(s, "2 h periodic box (lattice not commensurate)");
    c.finished(p, "2 h box");
    c.energy(p, "2 h box");
    c.momentum(p, "2 h box");
    c.margins(p, "2 h box", false);
    s.hi = {1.9, 2, 2};
    s.particles = block(Vec3::Zero(), Vec3(1.9, 2, 2));
    c.refused(
        "1.9 h periodic axis", [&] { verify::start_run(s.str(), "box 1.9 h", ctx); }, "must be at least 2h");
  }
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_mach(const Context& ctx) {
  Runs c(ctx, "mach");
  const int n = pick(ctx, 10, 14, 24);
  const double R = pick(ctx, 1.0, 1.2, 2.0), a = verify::fcc_cell();
  // the paper's g, then stronger gravity, to bring a sliding drop at the lowest viscosity towards Mach 1
  const std::vector<double> gs =
      ctx.smoke ? std::vector<double>{1.1e-4, 1e-2} : std::vector<double>{1.1e-4, 1e-3, 3e-3, 6e-3, 1e-2, 2e-2, 4e-2};
  auto scene = [&](double g, double v0) {
    SceneText s = plate_scene("mach", n, n, 2 * R + 3);
    s.set("s_sf_ratio", "0.5").set("viscosity", "0.01").set("gravity", toml(g)).set("alpha", "45.0");
    s.particles += drop(Vec3(0.5 * n * a, 0.5 * n * a, R + 0.12), R, Vec3(v0, 0, 0));
    s.settle = pick<std::uint64_t>(ctx, 100, 300, 500);
    s.steps = pick<std::uint64_t>(ctx, 200, 500, 1000);
    return s;
  };
  verify::Table t;
  t.columns = {"g", "mach_flow", "com_speed", "warned", "finished"};
  int mismatched = 0;
  double held = 0.0, broke = std::numeric_limits<double>::infinity();
  for (double g : gs) {
    double mach = 0.0, v = 0.0;  // after settling: top Mach; the drop's downhill speed at the end
    ProbeOptions o;
    o.on_sample = [&](const Simulation& sim, const Observables& ob, const Probe& pr) {
      if (sim.settling()) return;
      mach = std::max(mach, ob.mach);
      v = ob.fluid ? ob.momentum.x() / (pr.mass * static_cast<double>(ob.fluid)) : 0.0;  // downhill
    };
    const Probe p = c.run(scene(g, 0.0), "settled, then sliding under g = " + fmt(g) + ", mu = 0.01", o);
    const std::string label = "g = " + fmt(g);
    if (g == gs.front())
      c.finished(p, label + " (the paper's)");
    else
      c.r.checks.push_back(make_check(
          label + ": ran to the end, or stopped by a guard naming the cause",
          (p.finished() || p.failure.find("particle") != std::string::npos) ? 1.0 : 0.0, 0.0, 1.0, 0.0,
          Relation::within,
          "beyond the paper's g the drop may outrun what the model can hold; the run must then stop with a "
          "diagnosis (InvariantViolation naming step, particle and cause), never continue with a broken state"));
    bool warned = false;
    for (const auto& w : p.warnings) warned = warned || w.find("Mach") != std::string::npos;
    if (warned != (p.mach_max > 0.1)) ++mismatched;
    t.add({g, mach, v, warned ? 1.0 : 0.0, p.finished() ? 1.0 : 0.0});
    if (p.finished())
      held = std::max(held, mach);
    else
      broke = std::min(broke, p.mach_max);  // every step, settling included (the guard's own view)
  }
  t.write(ctx, c.r, "mach-speeds.csv",
          "drops settled on the 45 degree plate, then sliding at mu = 0.01; mach_flow: top max|v|/c after settling");
  c.r.checks.push_back(make_check("runs where the monitor's Mach warning and max Mach > 0.1 disagree", mismatched, 0.0,
                                  0.0, 0.0, Relation::at_most,
                                  "run.mach_warning = 0.1 (model.md §10): a warning exactly when max|v|/c exceeds it"));
  c.r.reports.push_back({"highest Mach number of a run that held to its end", held, 0.0,
                         "results are trustworthy below Ma = 0.1 (density error ~ Ma^2 = 1 %, model.md §10: the "
                         "monitor's warning); between 0.1 and this the runs hold but compress by up to Ma^2"});
  c.r.reports.push_back({"lowest Mach number at which a run was stopped by a guard", std::isfinite(broke) ? broke : 0.0,
                         0.0, "0: every run held; the guard's message is in the notes"});
  c.refused(
      "launched at 1.2 c",
      [&] {
        SceneText s = scene(1.1e-4, 1.2);
        s.settle = 0;
        verify::start_run(s.str(), "mach 1.2", ctx);
      },
      "mach_limit");
  return c.done();
}

// ---------------------------------------------------------------------------------------------
CaseResult run_long_run(const Context& ctx) {
  Runs c(ctx, "long-run");
  const double a = verify::fcc_cell(), L = 5 * a;
  SceneText s;
  s.name = "long-run";
  s.lo = {0, 0, 0};
  s.hi = {L, L, L};
  s.periodic = {true, true, true};
  s.particles = block(Vec3::Zero(), Vec3::Constant(L));
  s.steps = pick<std::uint64_t>(ctx, 500, 5000, 100000);
  ProbeOptions o;
  o.every = pick<std::uint64_t>(ctx, 50, 50, 500);
  o.edit = [](ParticleSet& p) {  // Maxwellian velocities at Mach 0.01 rms per component, zero total momentum
    std::mt19937_64 rng(777);
    std::normal_distribution<double> g(0.0, 0.01);
    Vec3 mean = Vec3::Zero();
    for (auto& v : p.v) {
      v = Vec3(g(rng), g(rng), g(rng));
      mean += v;
    }
    mean /= static_cast<double>(p.v.size());
    for (auto& v : p.v) v -= mean;
  };
  const Probe p = c.run(s, std::to_string(s.steps) + " steps of a periodic box", o);
  c.finished(p, "long run");
  c.energy(p, "long run");
  c.momentum(p, "long run");
  c.margins(p, "long run", false);
  c.r.checks.push_back(make_check("long run: final / initial kinetic energy", p.ke0 > 0 ? p.ke_last / p.ke0 : 1.0, 0.0,
                                  1.0, 0.0, Relation::at_most,
                                  "viscosity damps the initial motion and nothing drives it: KE(end) <= KE(0)"));
  return c.done();
}

}  // namespace pfsph::hard
