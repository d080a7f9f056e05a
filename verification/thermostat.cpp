// Cases thermostat and diffusion (paper VI; model.md §7, §10): a fully periodic box of the usual
// fluid (pressure, viscosity, cohesion) plus noise, no gravity, no walls.
//
// Preparation ("started from a settled state"): the fcc block is metastable; started cold it
// releases lattice energy in bursts for hundreds of time units (measured in a trial of
// scenes/thermostat-box.toml: T_kin/T* = 1.2-2.2 at 40-150 t), which is not the thermostat's error. So each run first
// anneals: kT* ramps down from 100 T* to T* over `anneal` steps (the liquid melts, then cools slowly), then runs
// `transient` steps (at least 5 friction times tau = n0/(2 mu 18.0), so the kinetic energy has relaxed to e^-10 of any
// excess), then the measured plateau. Equilibrium is checked, not assumed: the first and second halves of the plateau
// must agree (a gate).
//
// Kinetic temperature: T_kin = 2 E_kin / (3 (N - 1)) (total momentum is conserved, 3 degrees of
// freedom fewer), its error from block means. D from the origin-averaged MSD of unwrapped positions
// (centre-of-mass drift removed), 6 D t fitted over lags from 2 friction times to half the plateau;
// D's error from 4 groups of particles.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/drop_shape.hpp"
#include "core/structure.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

struct NoiseBoxRun {
  double kT = 0, dt = 0, mu = 0, box = 0;
  bool paper = false;
  std::size_t n = 0;
  std::vector<double> time, ratio;          // plateau samples: T_kin / T*
  std::vector<double> all_time, all_ratio;  // every sample from the start (the paper's Fig. 7)
  BlockMean T, first_half, second_half;
  double tau_int = 0;            // integrated autocorrelation time of T_kin (model time)
  std::vector<double> lag, msd;  // origin-averaged over the whole plateau
  DiffusionRun diffusion;
};

struct NoiseBoxRuns {
  bool quick = false;
  std::vector<NoiseBoxRun> runs;
  double bias = 0.0;
  std::string bias_derivation;
};

namespace {

struct Protocol {
  int cells;
  double mu;
  std::uint64_t anneal, transient, plateau, every, origin_every;
  std::vector<double> kTs;
  std::string distribution = "gaussian";  ///< physics.noise_distribution
};

Protocol protocol(bool quick) {
  // quick: a 5-cell box (2.34 h >= 2 h, 500 particles) and mu = 0.5 (tau = 2.2 t = 54 steps), one T*;
  // full: a 6-cell box (2.80 h, 864 particles) at the paper's mu = 0.1 (tau = 10.9 t = 272 steps).
  // The paper's 4 h box (8 cells, 2048 particles) would cost 2.4x per step, and the runs must be
  // long: the transient after the anneal is what the quenched liquid needs to stop releasing
  // structural energy (trial runs: still 3-8 % hot 120-200 t after the anneal at mu = 0.1, about
  // 2 % at 60 t with mu = 0.5), far longer than the friction time. The plateau-drift gate shows
  // what is left; the Yeh-Hummer report shows what the smaller box costs D.
  // The quick T* is 1e-3, above the paper's range: at T* <= 4e-6 the box is a glass on these time
  // scales (the full mode: MSD exponent 0.2-0.4, caged; at 1e-4 and mu = 0.5 still 0.24), which a
  // quick diffusion check cannot use; at 1e-3 it flows, so the quick run checks the mechanism
  // (equipartition, MSD ~ t) with the strongest signal. At that T* the anneal starts at T* itself.
  // origin_every must be a multiple of every (frames are taken at samples).
  if (quick) return {5, 0.5, 1000, 3000, 2500, 10, 50, {1e-3}};
  return {6, 0.1, 1500, 5000, 5000, 10, 50, {1e-6, 2e-6, 3e-6, 4e-6, 5e-6}};
}

/// The anneal starts at 100 T*, at most 5e-4 (v_rms = 0.04, Mach 0.04: hot enough to melt the lattice,
/// cool enough for the weakly compressible model).
double anneal_from(double kT) { return std::max(kT, std::min(100.0 * kT, 5e-4)); }

std::string box_scene(const Protocol& p, double kT, bool paper, double dt) {
  const double L = p.cells * fcc_cell();
  const double f = 0.04 / dt;  // steps scale with 1/dt so every phase lasts the same time
  const auto st = [&](std::uint64_t s) { return static_cast<std::uint64_t>(std::llround(s * f)); };
  SceneText s;
  s.name = "noise-box";
  s.seed = 6;
  s.domain(Vec3::Zero(), Vec3::Constant(L), {true, true, true});
  s.effects = {"pressure", "viscosity", "cohesion", "noise"};
  s.set("s_ff", model::ModelParams{}.s_ff).set("viscosity", p.mu).set("kT", kT);
  s.set_string("noise", paper ? "paper" : "consistent");
  s.set_string("noise_distribution", p.distribution);
  s.dt = dt;
  s.damping = std::nullopt;  // no settling
  s.steps = st(p.anneal + p.transient + p.plateau);
  s.schedules = ramp("kT", 0, st(p.anneal), anneal_from(kT), kT);
  s.particles = block(Vec3::Zero(), Vec3::Constant(L));
  return s.str();
}

NoiseBoxRun run_box(const Context& ctx, const Protocol& p, double kT, bool paper, double dt) {
  Run run = start_run(box_scene(p, kT, paper, dt), "noise box", ctx);
  Simulation& sim = *run.sim;
  NoiseBoxRun b;
  b.kT = kT;
  b.dt = dt;
  b.mu = p.mu;
  b.paper = paper;
  b.box = p.cells * fcc_cell();
  b.n = sim.particles().count(Kind::fluid);
  const double f = 0.04 / dt;
  const auto every = static_cast<std::uint64_t>(std::llround(p.every * f));
  const auto origin_every = static_cast<std::uint64_t>(std::llround(p.origin_every * f));
  if (origin_every % every != 0) throw std::logic_error("noise box: MSD frames must fall on samples");
  const auto plateau_start = static_cast<std::uint64_t>(std::llround((p.anneal + p.transient) * f));
  std::vector<std::vector<Vec3>> frames;
  const double dof = 3.0 * (static_cast<double>(b.n) - 1.0);
  run_sampling(sim, every, [&](const Simulation& s) {
    const double T = 2.0 * s.observe().kinetic / dof;
    b.all_time.push_back(s.time());
    b.all_ratio.push_back(T / kT);
    if (s.step_index() <= plateau_start) return;
    b.time.push_back(s.time());
    b.ratio.push_back(T / kT);
    if (s.step_index() % origin_every == 0) frames.push_back(unwrapped_positions(s.particles(), s.config().box));
  });
  b.T = block_mean(b.ratio, 10);
  const std::size_t half = b.ratio.size() / 2;
  b.first_half = block_mean(std::span<const double>(b.ratio).first(half), 5);
  b.second_half = block_mean(std::span<const double>(b.ratio).subspan(half), 5);
  // MSD window: lags from 2 friction times tau = n0 / (2 mu 18.0) (past the ballistic and caged
  // short-time part) to half the window. D's error combines two estimates: 4 groups of particles
  // (slot mod 4: the spread between particles) and the two halves of the plateau, each with its
  // own lags up to a quarter of the plateau (the spread in time, which the groups share).
  const double frame_dt = static_cast<double>(origin_every) * dt;
  const double tau = 39.2 / (2.0 * p.mu * 18.0);
  const std::size_t max_lag = frames.size() / 2;
  std::vector<double> Ds, ex;
  for (std::size_t g = 0; g < 4; ++g) {
    std::vector<std::vector<Vec3>> sub(frames.size());
    for (std::size_t f2 = 0; f2 < frames.size(); ++f2)
      for (std::size_t i = g; i < frames[f2].size(); i += 4) sub[f2].push_back(frames[f2][i]);
    const MsdFit fit = fit_msd(origin_msd(sub, frame_dt, max_lag), 2.0 * tau);
    Ds.push_back(fit.D);
    ex.push_back(fit.exponent);
  }
  std::vector<double> Dh, eh;
  for (int k = 0; k < 2; ++k) {
    const std::size_t n2 = frames.size() / 2;
    std::vector<std::vector<Vec3>> seg(frames.begin() + k * n2, frames.begin() + (k + 1) * n2);
    const MsdFit fit = fit_msd(origin_msd(seg, frame_dt, n2 / 2), 2.0 * tau);
    Dh.push_back(fit.D);
    eh.push_back(fit.exponent);
  }
  MsdSeries series = origin_msd(frames, frame_dt, max_lag);
  const MsdFit fit = fit_msd(series, 2.0 * tau);
  b.lag = std::move(series.lag);
  b.msd = std::move(series.msd);
  auto& d = b.diffusion;
  d.kT = kT;
  d.D = fit.D;
  d.r2 = fit.r2;
  d.D_err = std::hypot(block_mean(Ds, 4).error, 0.5 * std::abs(Dh[0] - Dh[1]));
  d.exponent = fit.exponent;
  d.q6 = steinhardt(sim.particles().x, sim.config().box, 6, NeighbourRule{}).global;
  d.exponent_err = std::hypot(block_mean(ex, 4).error, 0.5 * std::abs(eh[0] - eh[1]));
  b.tau_int = autocorrelation_time(b.ratio) * static_cast<double>(every) * dt;
  ctx.say("  noise box kT* = " + fmt(kT) + (paper ? " (paper)" : " (consistent)") + " dt = " + fmt(dt) +
          ": T_kin/T* = " + fmt(b.T.mean) + " +- " + fmt(b.T.error) + ", D = " + fmt(d.D) + " +- " + fmt(d.D_err));
  return b;
}

const NoiseBoxRuns& noise_runs(const Context& ctx) {
  if (ctx.noise_box && ctx.noise_box->quick == ctx.quick) return *ctx.noise_box;
  auto all = std::make_shared<NoiseBoxRuns>();
  all->quick = ctx.quick;
  const Protocol p = protocol(ctx.quick);
  for (double kT : p.kTs) all->runs.push_back(run_box(ctx, p, kT, false, 0.04));
  const double kmid = p.kTs[p.kTs.size() / 2];
  all->runs.push_back(run_box(ctx, p, kmid, true, 0.04));
  if (ctx.quick) {
    // quick: no dt/2 run; the first-order bias of a velocity-Verlet Langevin-type scheme,
    // T_kin/T* - 1 ~ gamma dt / 2, with gamma = 2 mu 18.0 / n0 the friction rate of model.md §10
    const double gamma = 2.0 * p.mu * 18.0 / 39.2;
    all->bias = 0.5 * gamma * 0.04;
    all->bias_derivation = "integrator bias bound gamma dt / 2 = " + fmt(all->bias) +
                           " (gamma = 2 mu 18.0 / n0, the friction rate; the full mode measures it by halving dt)";
  } else {
    all->runs.push_back(run_box(ctx, p, kmid, false, 0.02));
    const auto& a = all->runs[p.kTs.size() / 2];
    const auto& h = all->runs.back();
    // O(dt) bias: T(dt) - T* = b dt  =>  b dt = 2 (T(dt) - T(dt/2)); plus the error of that difference
    all->bias = 2.0 * std::abs(a.T.mean - h.T.mean) + 2.0 * std::hypot(a.T.error, h.T.error);
    all->bias_derivation = "integrator bias at dt = 0.04 from halving dt: first order, b dt = 2 |T(dt) - T(dt/2)| = " +
                           fmt(2.0 * std::abs(a.T.mean - h.T.mean)) +
                           ", plus one standard error of 2 (T(dt) - T(dt/2))";
  }
  ctx.noise_box = all;
  return *all;
}

}  // namespace

std::vector<Check> evaluate_thermostat(const std::vector<TemperatureRun>& runs, double bias,
                                       const std::string& bias_derivation) {
  std::vector<Check> c;
  for (const auto& r : runs) {
    if (r.dt != 0.04) continue;
    const double target = r.paper ? 10.0 / 9.0 : 1.0;
    const double extra = r.paper ? kPaperEstimateError : 0.0;
    c.push_back(
        make_check(std::string("T_kin / T* at T* = ") + fmt(r.kT) + (r.paper ? ", paper noise" : ", consistent noise"),
                   r.ratio.mean, r.ratio.error, target, 3.0 * r.ratio.error + bias + extra, Relation::within,
                   std::string(r.paper ? "the isotropic-pair estimate 10/9 (model.md §7) with its stated error 1/27; "
                                       : "equipartition (model.md §7); ") +
                       "3 standard errors of the block mean, plus the " + bias_derivation));
  }
  // paper / consistent at equal T* and dt: the integrator bias cancels to first order
  for (const auto& p : runs) {
    if (!p.paper) continue;
    for (const auto& q : runs) {
      if (q.paper || q.kT != p.kT || q.dt != p.dt) continue;
      const double r = p.ratio.mean / q.ratio.mean;
      const double e = r * std::hypot(p.ratio.error / p.ratio.mean, q.ratio.error / q.ratio.mean);
      c.push_back(make_check("T_kin(paper) / T_kin(consistent) at T* = " + fmt(p.kT), r, e, 10.0 / 9.0,
                             3.0 * e + kPaperEstimateError, Relation::within,
                             "the noise covariance (I + e e^T / 3) against I: the isotropic-pair estimate 10/9 with "
                             "its stated error 1/27, plus 3 combined standard errors; the integrator bias cancels in "
                             "the ratio"));
    }
  }
  return c;
}

std::vector<Check> evaluate_diffusion(const std::vector<DiffusionRun>& runs) {
  std::vector<Check> c;
  for (const auto& r : runs)
    c.push_back(make_check("MSD growth exponent at T* = " + fmt(r.kT), r.exponent, r.exponent_err, 1.0,
                           0.1 + 3.0 * r.exponent_err, Relation::within,
                           "diffusive motion: MSD ~ t^1 (ballistic 2, caged < 1) over lags from 2 friction times; 3 "
                           "standard errors (particle groups and plateau halves) plus 0.1 for the finite window's "
                           "residual short-time curvature"));
  if (runs.size() >= 3) {
    std::vector<double> T, D, E;
    for (const auto& r : runs) {
      T.push_back(r.kT);
      D.push_back(r.D);
      E.push_back(std::max(r.D_err, 1e-30));
    }
    const LineFit f = fit_line(T, D, E);
    c.push_back(make_check("intercept of D against T* [h^2/t]", f.intercept, f.intercept_error, 0.0,
                           3.0 * f.intercept_error, Relation::within,
                           "D proportional to T* (Stokes-Einstein at fixed viscosity): the line passes through the "
                           "origin within 3 standard errors of its intercept"));
  }
  return c;
}

CaseResult run_thermostat(const Context& ctx) {
  CaseResult r = start_case(ctx, "thermostat");
  const auto& all = noise_runs(ctx);
  std::vector<TemperatureRun> tr;
  Table series{{"run", "kT", "paper", "dt", "time", "T_over_Tstar"}, {}};
  Table summary{{"kT", "paper", "dt", "T_over_Tstar", "err", "first_half", "second_half", "N"}, {}};
  for (std::size_t k = 0; k < all.runs.size(); ++k) {
    const auto& b = all.runs[k];
    tr.push_back({b.kT, b.dt, b.paper, b.T});
    for (std::size_t i = 0; i < b.all_time.size(); ++i)
      series.add({static_cast<double>(k), b.kT, b.paper ? 1.0 : 0.0, b.dt, b.all_time[i], b.all_ratio[i]});
    summary.add({b.kT, b.paper ? 1.0 : 0.0, b.dt, b.T.mean, b.T.error, b.first_half.mean, b.second_half.mean,
                 static_cast<double>(b.n)});
    r.reports.push_back(
        {"block length / autocorrelation time of T_kin, T* = " + fmt(b.kT) + (b.paper ? " paper" : "") +
             ", dt = " + fmt(b.dt),
         (b.time.back() - b.time.front()) / 10.0 / b.tau_int, 0.0,
         "blocks much longer than tau_int make the block means independent (tau_int = " + fmt(b.tau_int) + " t)"});
    const double d = b.second_half.mean - b.first_half.mean;
    const double e = std::hypot(b.first_half.error, b.second_half.error);
    r.checks.push_back(
        make_check("plateau drift (second - first half of T_kin/T*), T* = " + fmt(b.kT) + (b.paper ? " paper" : "") +
                       ", dt = " + fmt(b.dt),
                   d, e, 0.0, 3.0 * e, Relation::within,
                   "equilibrium: the two halves of the plateau agree within 3 combined standard errors"));
  }
  series.write(ctx, r, "thermostat-series.csv", "kinetic temperature over time, from the start of the anneal");
  summary.write(ctx, r, "thermostat-summary.csv", "plateau means of 10 blocks");
  auto checks = evaluate_thermostat(tr, all.bias, all.bias_derivation);
  r.checks.insert(r.checks.end(), checks.begin(), checks.end());
  const auto& half = all.runs.back();
  if (half.dt != 0.04)
    r.reports.push_back({"T_kin / T* at dt = 0.02 (the halving run)", half.T.mean, half.T.error, ""});
  r.reports.push_back({"integrator bias allowance at dt = 0.04", all.bias, 0.0, all.bias_derivation});
  const Protocol p = protocol(ctx.quick);
  std::ostringstream note;
  note << "Box: " << p.cells << "^3 fcc cells (" << fmt(p.cells * fcc_cell()) << " h, " << all.runs.front().n
       << " particles), periodic, mu = " << p.mu << ", dt = 0.04. Anneal " << p.anneal
       << " steps (kT* from 100 T*, at most 5e-4, down to T*; none when T* is above that), " << p.transient
       << " transient steps (tau = n0/(2 mu 18.0) = " << fmt(39.2 / (2 * p.mu * 18.0)) << " t), plateau " << p.plateau
       << " steps sampled every " << p.every << "; 10 blocks. The paper variant at the middle T*"
       << (ctx.quick ? "; the integrator bias is the stated bound gamma dt / 2"
                     : ", and a dt/2 run for the integrator bias")
       << ". Equilibrium: the plateau-drift checks.";
  r.notes.push_back(note.str());
  return r;
}

CaseResult run_diffusion(const Context& ctx) {
  CaseResult r = start_case(ctx, "diffusion");
  const auto& all = noise_runs(ctx);
  std::vector<DiffusionRun> dr;
  Table msd{{"kT", "lag", "msd"}, {}};
  Table summary{
      {"kT", "D", "D_err", "exponent", "exponent_err", "r2", "D_meanfield", "D_yeh_hummer", "Sc", "Sc_paper", "Q6"},
      {}};
  for (const auto& b : all.runs) {
    if (b.paper || b.dt != 0.04) continue;
    dr.push_back(b.diffusion);
    for (std::size_t k = 0; k < b.lag.size(); ++k) msd.add({b.kT, b.lag[k], b.msd[k]});
    const auto& d = b.diffusion;
    const double Dmf = b.kT * 39.2 / (2.0 * b.mu * 18.0);
    // Yeh-Hummer: D_inf = D_pbc + xi kT / (6 pi mu L), xi = 2.837297 (cubic box)
    const double dyh = 2.837297 * b.kT / (6.0 * std::numbers::pi * b.mu * b.box);
    const double Sc = b.mu / (39.2 * d.D);
    const double Sc_paper = b.mu / (39.2 * 6.0 * d.D * b.dt);  // eq. 17: MSD per step, without the 6
    summary.add({b.kT, d.D, d.D_err, d.exponent, d.exponent_err, d.r2, Dmf, dyh, Sc, Sc_paper, d.q6});
    r.reports.push_back({"Q6 (global, 12 nearest) at T* = " + fmt(b.kT), d.q6, 0.0,
                         std::string("the box's order at the plateau's end: ") +
                             to_string(classify_phase(d.q6, d.exponent, d.exponent_err)) +
                             " by classify_phase (fluid-state case; fcc 0.575, isotropic ~0.02)"});
    r.reports.push_back({"D at T* = " + fmt(b.kT) + " [h^2/t]", d.D, d.D_err, "MSD linear fit R^2 = " + fmt(d.r2)});
    r.reports.push_back({"D / mean-field kT* n/(2 mu 18.0) at T* = " + fmt(b.kT), d.D / Dmf, d.D_err / Dmf, ""});
    r.reports.push_back({"Yeh-Hummer finite-box correction / D at T* = " + fmt(b.kT), dyh / d.D, 0.0,
                         "2.837 kT/(6 pi mu L) for L = " + fmt(b.box) + " h"});
    r.reports.push_back({"Schmidt number mu/(rho D) at T* = " + fmt(b.kT), Sc, Sc * d.D_err / d.D,
                         "per unit time; the paper's eq. 17 convention (MSD per step, no 6) gives " + fmt(Sc_paper)});
  }
  msd.write(ctx, r, "diffusion-msd.csv", "origin-averaged MSD over the plateau (centre-of-mass drift removed)");
  summary.write(ctx, r, "diffusion-summary.csv", "");
  r.checks = evaluate_diffusion(dr);
  if (dr.size() >= 2) {
    std::vector<double> T, D, E;
    for (const auto& d : dr) {
      T.push_back(d.kT);
      D.push_back(d.D);
      E.push_back(std::max(d.D_err, 1e-30));
    }
    const OriginFit f = fit_origin(T, D, E);
    const LineFit g = fit_line(T, D, E);
    r.reports.push_back({"slope dD/dT* [h^2/(t m h^2/t^2)]", f.slope, f.slope_error, "fit through the origin"});
    r.reports.push_back({"R^2 of D against T*", g.r2, 0.0, "ordinary line fit"});
  }
  r.notes.push_back(
      "The same runs as the thermostat case (one set per invocation; their time is counted there). D from 6 D t "
      "fitted to the origin-averaged MSD over lags from 2 friction times to half the plateau; the error combines "
      "the standard error of 4 particle groups (slot mod 4) with the spread of the plateau's two halves. The "
      "Yeh-Hummer correction assumes a liquid: where the box is caged it only shows the scale of the finite-box "
      "effect against a D that is not hydrodynamic.");
  return r;
}

NoiseBoxSummary noise_box(const Context& ctx, const NoiseBoxSpec& spec) {
  Protocol p = protocol(true);
  p.cells = spec.cells;
  p.mu = spec.mu;
  p.anneal = spec.anneal;
  p.transient = spec.transient;
  p.plateau = spec.plateau;
  p.kTs = {spec.kT};
  p.distribution = spec.distribution;
  const NoiseBoxRun b = run_box(ctx, p, spec.kT, false, spec.dt);
  return {b.T, b.diffusion.D, b.diffusion.D_err, b.n};
}

}  // namespace pfsph::verify
