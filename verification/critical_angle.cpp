// Case critical-angle (paper IV and VI Fig. 10; model.md §10, §11): drops on a plate whose
// inclination rises by 1 degree every 500 steps (g: see protocol()), after a damped placement at
// alpha = 0 (as scenes/critical-angle.toml). At the onset of motion the advancing and receding
// angles theta_A, theta_R (sphere fits to the front and rear of the surface near the contact line)
// give theta_R/theta_A, compared with the ElSherbini-Jacobi fit 0.01 Bo'^2 - 0.155 Bo' + 0.97.
//
// Onset: the first inclination during whose 500 steps the drop's centre of mass moves downhill by
// more than half a mean particle spacing (0.147 h): a displacement that lattice-scale rearrangement
// of a pinned drop does not produce, while a drop that slides at the paper's velocities (Ca ~ 1e-3,
// v ~ 2.5e-3 h/t) covers 0.05 h per 20 t step within a few steps of depinning. The critical state is
// the last inclination before the onset: theta_A, theta_R and Bo' are taken there (the paper's
// "right before the onset of motion").
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/drop_shape.hpp"
#include "core/observables.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

namespace {

constexpr double kSff = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)
constexpr std::uint64_t kPerDegree = 500, kEvery = 50;

struct Protocol {
  std::vector<double> radii, ratios, noise_radii;
  double noise_ratio, kT, alpha_max;
  std::uint64_t settle;
  double g;
};

Protocol protocol(bool quick) {
  // g: the paper's 1.64e-4 gives these drops (R <= 3.5 h) Bo' < 0.5 even at 60 degrees, and with
  // summed walls an R = 2 h drop at s_sf/s_ff = 0.5 did not move up to 60 degrees (30,000 steps).
  // Bo' = rho g (2R)^2 sin(alpha) / sigma is the similarity parameter of eq. 10, so the case runs
  // g = 8e-4 (4.9x): Bo' up to 1.4-4.3 at 45 degrees over R = 2-3.5 h, the fit's range, at a cost
  // this machine allows (the paper's radii up to 5.85 h would be ~10x the particles).
  if (quick) return {{3.0}, {0.5}, {}, 0.5, 3e-6, 45.0, 2500, kCriticalAngleGravity};
  return {{2.0, 2.5, 3.0, 3.5}, {0.5, 0.7}, {2.5}, 0.5, 3e-6, 60.0, 2500, kCriticalAngleGravity};
}

std::string scene(double R, double ratio, double kT, const Protocol& p) {
  const double a = fcc_cell();
  // plate: R + 2.5 h uphill of the drop centre, 2.5 R + 8 h downhill, R + 3 h to each side
  const int up = static_cast<int>(std::ceil((R + 2.5) / a)), down = static_cast<int>(std::ceil((2.5 * R + 8.0) / a));
  const int side = static_cast<int>(std::ceil((R + 3.0) / a));
  const double ssf = ratio * kSff;
  const auto ramp_end = static_cast<std::uint64_t>(0.6 * static_cast<double>(p.settle));
  const auto tilt_steps = static_cast<std::uint64_t>(p.alpha_max) * kPerDegree;
  SceneText s;
  s.name = "critical-angle";
  s.seed = 3;
  s.domain(Vec3(-up * a, -side * a, -1.5), Vec3(down * a, side * a, 2 * R + 3));
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  if (kT > 0) s.effects.push_back("noise");
  s.set("s_ff", kSff).set("s_sf", ssf).set("viscosity", 0.1).set("gravity", p.g).set("alpha", 0.0);
  s.set_string("wall_pressure", kWallPressure);
  if (kT > 0) s.set("kT", kT);
  s.settle = p.settle;
  s.damping = 0.002;
  s.steps = tilt_steps;
  s.schedules = ramp("g", 0, ramp_end, 3 * p.g, p.g) + ramp("s_sf", 0, ramp_end, std::min(ssf, 0.35 * kSff), ssf) +
                stepped("alpha", p.settle, kPerDegree, 0.0, 1.0, 90.0);
  s.particles = plate(0.0) + drop(Vec3(0.0, 0.0, R + 0.12), R);
  return s.str();
}

struct Step {
  double alpha = 0, dx = 0;
  std::vector<double> ta, tr;
};

OnsetPoint run_point(const Context& ctx, double R, double ratio, double kT, double sigma, const Protocol& p,
                     Table& series) {
  Run run =
      start_run(scene(R, ratio, kT, p),
                "critical-angle R=" + fmt(R) + " s_sf/s_ff=" + fmt(ratio) + (kT > 0 ? " kT=" + fmt(kT) : ""), ctx);
  Simulation& sim = *run.sim;
  const double threshold = 0.5 * std::cbrt(1.0 / 39.2);
  ContactAngleOptions front, rear;
  front.part = DropPart::front;
  rear.part = DropPart::rear;
  OnsetPoint o;
  o.radius = R;
  o.ratio = ratio;
  o.kT = kT;
  o.alpha = std::nan("");
  const std::size_t nfluid = sim.particles().count(Kind::fluid);
  const double Req = equivalent_radius(nfluid, run.mass(), 39.2);
  // Inclination m covers steps k = 500 m .. 500 m + 499 after the tilt began (alpha changes at
  // multiples of 500); its samples are k = 500 m, 500 m + 50, ..., and its displacement is the
  // centre of mass at k = 500 (m + 1) minus that at k = 500 m.
  Step prev, cur;
  double x_start = 0;
  bool have_prev = false;
  while (!sim.done()) {
    sim.step();
    if (sim.settling()) continue;
    const std::uint64_t k = sim.step_index() - p.settle;  // steps since the tilt began
    if (k % kEvery != 0) continue;
    const Observables ob = sim.observe();
    const DropShape f = sessile_drop_shape(sim.particles(), sim.config().box, run.mass(), front);
    const DropShape b = sessile_drop_shape(sim.particles(), sim.config().box, run.mass(), rear);
    series.add({R, ratio, kT, sim.time(), sim.alpha_deg(), ob.com[0], ob.front, f.theta_fit, b.theta_fit});
    if (k % kPerDegree == 0) {
      if (k > 0) {  // the inclination that just ended
        cur.dx = ob.com[0] - x_start;
        if (cur.dx > threshold) {
          // the critical state: the last inclination at which the drop held (or, if it moved at
          // the very first one, that inclination itself)
          const Step& c = have_prev ? prev : cur;
          const BlockMean A = block_mean(c.ta, 2), Rr = block_mean(c.tr, 2);
          o.alpha = c.alpha;
          o.theta_a = A.mean;
          o.theta_r = Rr.mean;
          const double q = Rr.mean / A.mean;
          o.ratio_err = q * std::hypot(A.error / A.mean, Rr.error / Rr.mean);
          o.bo_prime = 39.2 * p.g * 4.0 * Req * Req * std::sin(o.alpha * std::numbers::pi / 180.0) / sigma;
          break;
        }
        prev = cur;
        have_prev = true;
      }
      cur = Step{};
      cur.alpha = sim.alpha_deg();
      x_start = ob.com[0];
    }
    cur.ta.push_back(f.theta_fit);
    cur.tr.push_back(b.theta_fit);
  }
  ctx.say("  critical angle R = " + fmt(R) + ", s_sf/s_ff = " + fmt(ratio) + (kT > 0 ? ", noise" : "") +
          ": onset after alpha = " + fmt(o.alpha) + " deg, theta_A = " + fmt(o.theta_a) +
          ", theta_R = " + fmt(o.theta_r) + ", Bo' = " + fmt(o.bo_prime));
  return o;
}

}  // namespace

double elsherbini_jacobi(double b) { return 0.01 * b * b - 0.155 * b + 0.97; }

std::vector<Check> evaluate_critical_angle(const std::vector<OnsetPoint>& pts, double scatter, bool compare_fit) {
  std::vector<Check> c;
  for (const auto& o : pts) {
    const std::string at = " at R = " + fmt(o.radius) + ", s_sf/s_ff = " + fmt(o.ratio) + (o.kT > 0 ? ", noise" : "");
    c.push_back(make_check("onset found (the critical inclination, deg; NaN: none)" + at, o.alpha, 0.0, 90.0, 90.0,
                           Relation::at_most,
                           "a presence check: the drop must depin before the last inclination of the run"));
    if (std::isnan(o.alpha)) continue;
    const double q = o.theta_r / o.theta_a;
    const double qe = std::max(o.ratio_err, 1e-12);
    // the mechanism: a drop held against gravity has its front at least as steep as its rear
    c.push_back(make_check("θ_R/θ_A at the critical state" + at, q, qe, 1.0, 3.0 * qe, Relation::at_most,
                           "a drop held on an incline has θ_R <= θ_A (3 standard errors)"));
    if (!compare_fit) continue;
    c.push_back(make_check("θ_R/θ_A minus ElSherbini-Jacobi at Bo' = " + fmt(o.bo_prime) + at,
                           q - elsherbini_jacobi(o.bo_prime), o.ratio_err, 0.0, scatter + 3.0 * o.ratio_err,
                           Relation::within,
                           "eq. 10 with the laboratory data's scatter about the fit (stated: 0.1 in θ_R/θ_A, the "
                           "spread of ElSherbini-Jacobi's data about their curve) plus 3 standard errors"));
  }
  return c;
}

CaseResult run_critical_angle(const Context& ctx) {
  CaseResult r = start_case(ctx, "critical-angle");
  const Protocol p = protocol(ctx.quick);
  const BlockMean sigma = slab_sigma(ctx, kSff);
  Table series{{"R", "ratio", "kT", "time", "alpha", "com_x", "front", "theta_A", "theta_R"}, {}};
  std::vector<OnsetPoint> pts;
  for (double q : p.ratios)
    for (double R : p.radii) pts.push_back(run_point(ctx, R, q, 0.0, sigma.mean, p, series));
  for (double R : p.noise_radii) pts.push_back(run_point(ctx, R, p.noise_ratio, p.kT, sigma.mean, p, series));
  series.write(ctx, r, "critical-angle-series.csv", "after settling, every 50 steps");
  Table tab{{"R", "ratio", "kT", "alpha", "bo_prime", "theta_A", "theta_R", "ratio_RA", "ratio_err", "fit"}, {}};
  for (const auto& o : pts)
    tab.add({o.radius, o.ratio, o.kT, o.alpha, o.bo_prime, o.theta_a, o.theta_r, o.theta_r / o.theta_a, o.ratio_err,
             elsherbini_jacobi(o.bo_prime)});
  tab.write(ctx, r, "critical-angle-points.csv", "critical states (the inclination before the onset)");
  // the quick mode checks the mechanism (onset, theta_R <= theta_A); the comparison with the
  // laboratory fit is a curve-shape gate of the full mode
  r.checks = evaluate_critical_angle(pts, 0.1, !ctx.quick);
  r.reports.push_back({"σ used in Bo' (slab, s_ff = " + fmt(kSff) + ") [m/t^2]", sigma.mean, sigma.error, ""});
  for (const auto& o : pts)
    if (!std::isnan(o.alpha))
      r.reports.push_back({"residual θ_R/θ_A - fit at R = " + fmt(o.radius) + ", s_sf/s_ff = " + fmt(o.ratio) +
                               (o.kT > 0 ? ", T* = 3e-6" : ""),
                           o.theta_r / o.theta_a - elsherbini_jacobi(o.bo_prime), o.ratio_err,
                           "onset after α = " + fmt(o.alpha) + "°"});
  r.notes.push_back(
      "Protocol: placement at alpha = 0 (" + std::to_string(p.settle) +
      " damped steps, g from 3x down and s_sf up from 0.35 s_ff, as contact-angle), then +1 degree every 500 steps; "
      "theta_A, theta_R from sphere "
      "fits to the front and rear half-domes (split at the middle of the wetted base; a half-dome's sphere "
      "reads about half of the lean at the contact line, so theta_R/theta_A is biased towards 1), "
      "sampled every 50 steps; walls " +
      std::string(kWallPressure) +
      "; onset "
      "when the centre of mass moves > 0.147 h downhill within one inclination.");
  return r;
}

}  // namespace pfsph::verify
