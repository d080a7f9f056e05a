// Case hydrostatic: a fluid column at rest on a wall under gravity (model.md §4, §8), cohesion off
// (rho0 = 39.2), periodic in x and y, free surface on top. After a damped settling phase (§9) the run
// is released and measured: the EOS pressure of the bulk particles against height must fall with the
// slope -rho g (dP/dz = -rho g), and the particles must stay put.
#include <cmath>
#include <sstream>

#include "manufactured/analytic.hpp"
#include "manufactured/suite.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "suite/statistics.hpp"

namespace pfsph::manufactured {

using verify::make_check;
using verify::Relation;
using verify::toml;

namespace {

constexpr double kG = 1e-3;

std::string scene(double Hc, std::uint64_t settle, std::uint64_t steps) {
  const double L = 5 * verify::fcc_cell();
  verify::SceneText s;
  s.name = "hydrostatic";
  s.domain(Vec3(0.0, 0.0, -2.0), Vec3(L, L, Hc + 3.0), {true, true, false});
  s.effects = {"pressure", "viscosity", "gravity"};
  s.set("gravity", kG).set("viscosity", 0.1);
  s.settle = settle;
  s.damping = 0.02;
  s.steps = steps;
  s.particles = verify::plate(0.0) + verify::block(Vec3::Zero(), Vec3(L, L, Hc));
  return s.str();
}

struct Column {
  verify::LineFit fit;  // mean P against mean z of the bulk's lattice-constant bins, all samples pooled
  double rho_mean = 0, rho_min = 0, rho_max = 0, z_top = 0;
  double max_disp = 0, max_speed = 0;          // bulk particles (more than 1 h below the top)
  double max_disp_all = 0, max_speed_all = 0;  // every fluid particle, the free surface's included
  double odd_even = 0;                         // mean |P(layer 2k) - P(layer 2k+1)| in the bulk
  std::size_t bins = 0;
};

Column run_column(double Hc, std::uint64_t settle, std::uint64_t steps, const verify::Context& ctx, BackendKind b,
                  verify::Table& t) {
  verify::Run r = verify::start_run(scene(Hc, settle, steps), std::string("hydrostatic ") + to_string(b), ctx, b);
  Column c;
  const double a = verify::fcc_cell(), layer = 0.5 * a;
  const int nl = static_cast<int>(std::ceil((Hc + 1.0) / layer));
  std::vector<double> lz(nl, 0.0), lp(nl, 0.0), lr(nl, 0.0), ln(nl, 0.0);  // per fcc layer, pooled over samples
  std::vector<Vec3> x0;
  double top_sum = 0;
  int samples = 0;
  auto sample = [&](const Simulation& sim) {
    const auto& p = sim.particles();
    if (x0.empty()) x0 = p.x;
    double top = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i)) top = std::max(top, p.x[i].z());
    top_sum += top;
    ++samples;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      const double z = p.x[i].z(), d = sim.config().box.displacement(p.x[i], x0[i]).norm(), v = p.v[i].norm();
      c.max_disp_all = std::max(c.max_disp_all, d);
      c.max_speed_all = std::max(c.max_speed_all, v);
      if (z > top - 1.0) continue;  // the free surface's layer (P clamped at 0) is not the bulk
      c.max_disp = std::max(c.max_disp, d);
      c.max_speed = std::max(c.max_speed, v);
      const int k = std::clamp(static_cast<int>(std::floor(z / layer)), 0, nl - 1);
      lz[k] += z;
      lp[k] += p.P[i];
      lr[k] += p.rho[i];
      ln[k] += 1;
    }
  };
  // the first sample right after settling anchors the displacements
  verify::run_sampling(*r.sim, 1, [&](const Simulation& sim) {
    if (x0.empty() || sim.step_index() % 100 == 0) sample(sim);
  });
  c.z_top = top_sum / samples;
  // bins of one lattice constant (two fcc layers, A and B): the layers of the two stackings carry an
  // odd-even pressure mode (measured: it grows towards the free surface), which a bin over one period
  // of the lattice averages out
  std::vector<double> bz, bp;
  double rsum = 0, rn = 0, oe = 0;
  int pairs = 0;
  c.rho_min = 1e300;
  for (int k = 0; k + 1 < nl; k += 2) {
    if (ln[k] == 0 || ln[k + 1] == 0) continue;
    const double z = (lz[k] + lz[k + 1]) / (ln[k] + ln[k + 1]);
    if (z < 1.0 || z > c.z_top - 1.0) continue;  // one h from the wall and from the free surface
    bz.push_back(z);
    bp.push_back((lp[k] + lp[k + 1]) / (ln[k] + ln[k + 1]));
    const double rho = (lr[k] + lr[k + 1]) / (ln[k] + ln[k + 1]);
    c.rho_min = std::min(c.rho_min, rho);
    c.rho_max = std::max(c.rho_max, rho);
    rsum += lr[k] + lr[k + 1];
    rn += ln[k] + ln[k + 1];
    oe += std::abs(lp[k] / ln[k] - lp[k + 1] / ln[k + 1]);
    ++pairs;
  }
  if (bz.size() < 3)
    throw std::runtime_error("hydrostatic: fewer than 3 bulk bins (the column collapsed or is too short)");
  c.fit = verify::fit_line(bz, bp);
  c.rho_mean = rsum / rn;
  c.bins = bz.size();
  c.odd_even = oe / pairs;
  for (int k = 0; k < nl; ++k)
    if (ln[k] > 0) t.add({b == BackendKind::reference ? 1.0 : 0.0, lz[k] / ln[k], lp[k] / ln[k], lr[k] / ln[k]});
  return c;
}

}  // namespace

verify::CaseResult run_hydrostatic(const verify::Context& ctx) {
  verify::CaseResult r = verify::start_case(ctx, "hydrostatic");
  const double Hc = 12 * verify::fcc_cell();  // 24 layers, 5.61 h
  // the optimised run is cheap (1450 particles, seconds): quick and full modes run the same column; the
  // full mode adds the O(N^2) reference backend
  const std::uint64_t settle = 3000, steps = 2500;
  verify::Table t{{"backend", "z", "P", "rho"}, {}};
  std::vector<BackendKind> backends{ctx.backend};
  if (!ctx.quick) backends = {BackendKind::optimized, BackendKind::reference};
  for (BackendKind b : backends) {
    const Column c = run_column(Hc, settle, steps, ctx, b, t);
    const std::string bn = to_string(b);
    const double target = -c.rho_mean * kG;
    // tolerance: the fit's statistical error, the density variation over the column (the slope is
    // -rho(z) g, compared with the mean rho), and the pressure-gradient operator's discretisation
    const double spread = (c.rho_max - c.rho_min) / c.rho_mean;
    const double tol = 3.0 * c.fit.slope_error + (0.5 * spread + 0.01) * std::abs(target);
    r.checks.push_back(make_check(
        "dP/dz in the bulk (" + bn + ")", c.fit.slope, c.fit.slope_error, target, tol, Relation::within,
        "bins of one lattice constant (two fcc layers); target -ρ̄ g (ρ̄: the bulk's mean density); tolerance 3 "
        "standard errors of the fit + half the bulk's "
        "relative density spread (ρ varies with depth by ρ g H / c^2) + 1 % for the lattice error of the pressure "
        "gradient at the model spacing (case operators)"));
    const double layer = 0.5 * verify::fcc_cell();
    r.checks.push_back(make_check("max displacement after release / layer spacing, bulk (" + bn + ")",
                                  c.max_disp / layer, 0, 0, 0.1, Relation::at_most,
                                  "at rest: no particle below the free surface's layer moves a tenth of a layer "
                                  "spacing over the measured run"));
    r.checks.push_back(make_check("max speed after release, every fluid particle (" + bn + ") [h/t]", c.max_speed_all,
                                  0, 0, std::sqrt(2.0 * kG * 0.1 * layer), Relation::at_most,
                                  "the speed of a fall through a tenth of a layer spacing under g: sqrt(2 g 0.1 a/2)"));
    r.reports.push_back({"max displacement / layer spacing, the free surface's layer included (" + bn + ")",
                         c.max_disp_all / layer, 0, "P = 0 there (clamped): nothing holds it laterally"});
    r.reports.push_back({"odd-even pressure difference between the A and B layers, bulk mean (" + bn + ")", c.odd_even,
                         0, "relative to ρ g a = " + verify::fmt(c.rho_mean * kG * verify::fcc_cell())});
    const double z_s = c.fit.intercept / (c.rho_mean * kG);
    r.reports.push_back(
        {"apparent free surface P = 0 from the bulk fit (" + bn + ") [h]", z_s, 0,
         "top particle at " + verify::fmt(c.z_top) + " h; the initial column is " + verify::fmt(Hc) + " h"});
    r.reports.push_back({"bulk density range (" + bn + ")", c.rho_max - c.rho_min, 0,
                         "mean " + verify::fmt(c.rho_mean) + ", " + std::to_string(c.bins) + " bins"});
    ctx.say("  " + bn + ": dP/dz = " + verify::fmt(c.fit.slope) + " +- " + verify::fmt(c.fit.slope_error) + " vs " +
            verify::fmt(target) + ", max disp " + verify::fmt(c.max_disp) + ", max speed " + verify::fmt(c.max_speed));
  }
  t.write(ctx, r, "hydrostatic.csv", "final state: fluid particles' z, P, rho (backend 0 optimized, 1 reference)");
  r.notes.push_back("Column of 24 fcc layers (5.61 h) on a plate, 5 x 5 cells across, g = 1e-3, μ = 0.1, " +
                    std::to_string(settle) + " damped settling steps (v *= 0.98 per step), then " +
                    std::to_string(steps) +
                    " released steps, sampled every 100 steps. Bulk: more than 1 h from the wall and from the top "
                    "particle. Pressure is averaged over bins of one lattice constant (the A and B layers of the fcc "
                    "stacking together): single layers alternate in pressure, by an amount that grows towards the "
                    "free surface, where the clamped EOS leaves the top layer at P = 0 and free to rearrange. "
                    "Equilibrium is checked, not assumed: the released run must stay put.");
  return r;
}

}  // namespace pfsph::manufactured
