// Case critical-angle (paper IV and VI Fig. 10; model.md §10, §11): drops on a plate whose
// inclination rises by 1 degree every 500 steps (g: see protocol()), after a damped placement at
// alpha = 0 (as scenes/critical-angle.toml). At the onset of motion the advancing and receding
// angles theta_A, theta_R give theta_R/theta_A, compared with the ElSherbini-Jacobi fit
// 0.01 Bo'^2 - 0.155 Bo' + 0.97 (eq. 10). Two measures (issue 17): sphere fits to the front and rear
// half-domes (core/drop_shape.hpp; the mechanism check and a report) and the local angles at the front
// and rear of the contact line (core/contact_line.hpp; the gate of the full mode, within 0.05 plus 3
// standard errors). And what holds the drop (core/wall_force.hpp): the walls' force on it, every 50
// steps, must hold the weight's downhill component at rest (the gated force balance), and its share
// within 1 h of the contact line and Furmidge's k sigma w (cos theta_R - cos theta_A) are reported.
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

#include "core/contact_line.hpp"
#include "core/drop_shape.hpp"
#include "core/observables.hpp"
#include "core/wall_force.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

namespace {

constexpr double kSff = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)
constexpr std::uint64_t kPerDegree = 500, kEvery = 50;

/// The wall under the drop (issue 17 item 3): the fcc plate at the fluid's spacing (the default), a plate
/// whose sites are jittered (particles.plate.jitter), or a coarser lattice (spacing = factor x the fluid's).
/// Variants other than the default run with the backstop (wall_repulsion = plane): a rough or coarse wall
/// opens gaps between its sites that the pair terms alone do not close; the coarse wall has the mirrored
/// wall pressure (see scene()).
struct Wall {
  double jitter = 0.0, spacing = 1.0;
  bool plain() const { return jitter == 0.0 && spacing == 1.0; }
  std::string label() const {
    if (plain()) return "";
    return jitter > 0.0 ? ", wall jittered by " + fmt(jitter) + " d" : ", wall spacing " + fmt(spacing) + " a";
  }
};

struct Protocol {
  std::vector<double> radii, ratios, noise_radii;
  double noise_ratio, kT, alpha_max;
  std::uint64_t settle;
  double g;
  /// the liquid (issue 17 item 3): the fluid-state case's liquid window, T* = 1e-3, where dry drops slide
  /// steadily (docs/reports/prewetted-drops.md), with the backstop that noisy drops on plates need there
  std::vector<double> liquid_radii = {}, liquid_ratios = {};
  double liquid_kT = 1e-3;
  /// weakly wetting drops (issue 17 item 4: static angles up to 110 degrees), T* = 0: (R, s_sf/s_ff)
  std::vector<std::pair<double, double>> weak = {};
  /// the walls of issue 17 item 3, at R = wall_radius, s_sf/s_ff = wall_ratio, T* = 0
  std::vector<Wall> walls = {};
  double wall_radius = 3.0, wall_ratio = 0.5;
  /// issue 17 item 3: the paper's g = 1.64e-4 (section IV) on its largest drop, T* = 0: (R, s_sf/s_ff), run up to
  /// paper_alpha_max degrees
  std::vector<std::pair<double, double>> paper = {};
  double paper_g = 1.64e-4, paper_alpha_max = 75.0;
};

Protocol protocol(bool quick) {
  // g: the paper's 1.64e-4 gives these drops (R <= 3.5 h) Bo' < 0.5 even at 60 degrees, and with
  // summed walls an R = 2 h drop at s_sf/s_ff = 0.5 did not move up to 60 degrees (30,000 steps).
  // Bo' = rho g (2R)^2 sin(alpha) / sigma is the similarity parameter of eq. 10, so the case runs
  // g = 8e-4 (4.9x): Bo' up to 1.4-4.3 at 45 degrees over R = 2-3.5 h, the fit's range, at a cost
  // this machine allows (the paper's radii up to 5.85 h would be ~10x the particles).
  if (quick) return {{3.0}, {0.5}, {}, 0.5, 3e-6, 45.0, 2500, kCriticalAngleGravity};
  // the paper's noise (Fig. 10) on two drops, at Bo' about 1.0 and 1.5 (the T* = 0 drops of 2.5 and 3.5 h)
  Protocol full{{2.0, 2.5, 3.0, 3.5}, {0.5, 0.7}, {2.5, 3.5}, 0.5, 3e-6, 60.0, 2500, kCriticalAngleGravity};
  // about 109 degrees (between 0.2 and 0.35 in data/contact-angle-calibration.csv); R = 2 h for Bo' below
  // the 0.48 of R = 2.5 h (eq. 10's range starts at 0.3)
  full.weak = {{2.0, 0.25}, {2.5, 0.25}, {3.5, 0.25}};
  full.liquid_radii = {3.0};
  full.liquid_ratios = {0.5, 0.7};
  full.walls = {Wall{0.1, 1.0}, Wall{0.3, 1.0}, Wall{0.0, 1.5}};
  // R = 5.85 h at g = 1.64e-4, the paper's largest drop (it depinned after 25 degrees in the full run of
  // a9398da; paper_alpha_max bounds the run if it does not)
  full.paper = {{5.85, 0.5}};
  return full;
}

std::string scene(double R, double ratio, double kT, const Protocol& p, const Wall& wall) {
  const double a = fcc_cell();
  // plate: R + 2.5 h uphill of the drop centre, 2.5 R + 8 h downhill, R + 3 h to each side, in whole cells
  // of the wall's lattice when it is coarser (the periodic cell must hold whole cells of both lattices)
  const int unit = wall.spacing == 1.0 ? 1 : 2;  // spacing 1.5 a: 2 wall cells = 3 fluid cells
  auto cells = [&](double length) {
    const int n = static_cast<int>(std::ceil(length / a));
    return unit == 1 ? n : 3 * ((n + 2) / 3);
  };
  const int up = cells(R + 2.5), down = cells(2.5 * R + 8.0), side = cells(R + 3.0);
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
  // a coarser wall has fewer sites in each h^3, so a wall pressure summed from its own density would be the EOS's
  // tension (a wall that pulls the fluid in): it answers with the fluid's own pressure (mirror) instead
  s.set_string("wall_pressure", wall.spacing == 1.0 ? kWallPressure : "mirror");
  if (kT > 0) s.set("kT", kT);
  // the plates' backstop (docs/paper-departures.md E10) in the liquid: without it noisy drops at T* = 1e-3
  // lost a particle into the plate in all ten runs of the prewetted sweep's first batch
  if (kT >= p.liquid_kT || !wall.plain()) s.set_string("wall_repulsion", "plane");
  s.settle = p.settle;
  s.damping = 0.002;
  s.steps = tilt_steps;
  s.schedules = ramp("g", 0, ramp_end, 3 * p.g, p.g) + ramp("s_sf", 0, ramp_end, std::min(ssf, 0.35 * kSff), ssf) +
                stepped("alpha", p.settle, kPerDegree, 0.0, 1.0, 90.0);
  std::string plate_text = plate(0.0);
  if (wall.jitter > 0.0) plate_text += "jitter = " + fmt(wall.jitter) + "\n";
  if (wall.spacing != 1.0) plate_text += "spacing = " + fmt(wall.spacing * a) + "\n";
  s.particles = plate_text + drop(Vec3(0.0, 0.0, R + 0.12), R);
  return s.str();
}

struct Step {
  double alpha = 0, dx = 0;
  double v_start = 0, v_end = 0;          // the fluid's mean downhill velocity at the inclination's first and last step
  std::vector<double> ta, tr;             // half-dome sphere fits
  std::vector<double> la, lr;             // local angles at the front and rear sectors (NaN: not measured)
  std::vector<double> hold, line, width;  // -F_walls . downhill (total, contact-line part), footprint width
};

double mean_downhill_velocity(const ParticleSet& p) {
  double v = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) v += p.v[i].x(), ++n;
  return v / static_cast<double>(n);
}

/// Mean and block error of the finite entries (NaN mean when fewer than `blocks` are finite).
BlockMean finite_mean(const std::vector<double>& x, std::size_t blocks) {
  std::vector<double> f;
  for (double v : x)
    if (std::isfinite(v)) f.push_back(v);
  if (f.size() < blocks) return {std::nan(""), std::nan("")};
  return block_mean(f, blocks);
}

/// The force balance and the local angles of the critical inclination `c` (issue 17 item 2), into `o`:
/// the walls' hold -F . e_downhill in units of M g sin(alpha), the drift allowance |dV/dt| / (g sin alpha)
/// from the fluid's mean velocity at the inclination's ends, the share held within 1 h of the contact line,
/// and Furmidge's k sigma w (cos theta_R - cos theta_A) for the local and the half-dome angles, in the same
/// units. The hold leaves out the inclination's first frame: it is taken one step after alpha rose, while
/// the drop still has the shape that balanced alpha - 1 degree (a bias of about cot(alpha) pi/180 / 10 on
/// the mean of 10 frames, 0.01 at 10 degrees); the other 9 frames make 3 blocks of 150 steps (6 t, about
/// the time sound crosses the drop twice).
void critical_forces(const Step& c, OnsetPoint& o, double M, double g, double sigma, double dt) {
  const double weight = M * g * std::sin(c.alpha * std::numbers::pi / 180.0);
  if (!(weight > 0.0)) return;  // alpha = 0: nothing to hold
  const std::vector<double> held(c.hold.begin() + (c.hold.empty() ? 0 : 1), c.hold.end());
  const std::vector<double> at_line(c.line.begin() + (c.line.empty() ? 0 : 1), c.line.end());
  const BlockMean hold = finite_mean(held, 3), line = finite_mean(at_line, 3), width = finite_mean(c.width, 2);
  o.hold = hold.mean / weight;
  o.hold_err = hold.error / weight;
  const double T = static_cast<double>(kPerDegree) * dt;  // v_start at its first step, v_end at the next one's
  o.hold_drift = std::abs(c.v_end - c.v_start) / T * M / weight;
  o.line_share = line.mean / hold.mean;
  o.line_share_err = line.error / std::abs(hold.mean);
  const BlockMean LA = finite_mean(c.la, 2), LR = finite_mean(c.lr, 2);
  o.theta_a_local = LA.mean;
  o.theta_r_local = LR.mean;
  const double q = LR.mean / LA.mean;
  o.ratio_local_err = q * std::hypot(LA.error / LA.mean, LR.error / LR.mean);
  o.furmidge_local = furmidge_retention(sigma, width.mean, LR.mean, LA.mean) / weight;
  o.furmidge_dome = furmidge_retention(sigma, width.mean, o.theta_r, o.theta_a) / weight;
  o.width = width.mean;
}

/// " at R = .., s_sf/s_ff = ..[, T* = ..][, wall ..][, g = ..]": the state a check or report belongs to
std::string state_of(const OnsetPoint& o) {
  return " at R = " + fmt(o.radius) + ", s_sf/s_ff = " + fmt(o.ratio) + (o.kT > 0 ? ", T* = " + fmt(o.kT) : "") +
         Wall{o.wall_jitter, o.wall_spacing}.label() +
         (o.gravity != kCriticalAngleGravity ? ", g = " + fmt(o.gravity) : "");
}

OnsetPoint run_point(const Context& ctx, double R, double ratio, double kT, double sigma, const Protocol& p,
                     const Wall& wall, Table& series) {
  Run run = start_run(scene(R, ratio, kT, p, wall),
                      "critical-angle R=" + fmt(R) + " s_sf/s_ff=" + fmt(ratio) + (kT > 0 ? " kT=" + fmt(kT) : "") +
                          wall.label() + (p.g != kCriticalAngleGravity ? " g=" + fmt(p.g) : ""),
                      ctx);
  Simulation& sim = *run.sim;
  const double threshold = 0.5 * std::cbrt(1.0 / 39.2);
  ContactAngleOptions front, rear;
  front.part = DropPart::front;
  rear.part = DropPart::rear;
  LocalAngleOptions local;  // core/contact_line.hpp's defaults; the plate's surface at z = 0, downhill +x
  local.h = sim.config().params.h;
  local.kernel = sim.config().params.kernel_constant;
  local.band_shift = 0.0;     // the main band only: the frames' scatter is the uncertainty used here
  WallForceOptions wall_opt;  // core/wall_force.hpp's defaults: the contact-line part within 1 h of the line
  wall_opt.mass = run.mass();
  OnsetPoint o;
  o.radius = R;
  o.ratio = ratio;
  o.kT = kT;
  o.wall_jitter = wall.jitter;
  o.wall_spacing = wall.spacing;
  o.gravity = p.g;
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
    double la = std::nan(""), lr = std::nan("");
    try {
      const LocalAngles l = local_contact_angles(sim.particles(), sim.config().box, run.mass(), local);
      la = l.theta_front;
      lr = l.theta_rear;
    } catch (const std::invalid_argument&) {  // NaN: a frame the local measure cannot read (counted below)
    }
    WallForce wf;  // NaN parts: a frame without a base (fewer than 4 fluid particles at the wall)
    wf.total.downhill = wf.contact_line.downhill = wf.width = std::nan("");
    try {
      wf = wall_force_on_drop(sim.particles(), sim.forces().a_wall, sim.body_force(), sim.config().box, wall_opt);
    } catch (const std::invalid_argument&) {
    }
    const double vx = mean_downhill_velocity(sim.particles());
    series.add({R, ratio, kT, wall.jitter, wall.spacing, p.g, sim.time(), sim.alpha_deg(), ob.com[0], ob.front,
                f.theta_fit, b.theta_fit, la, lr, -wf.total.downhill, -wf.contact_line.downhill, wf.width});
    if (k % kPerDegree == 0) {
      if (k > 0) {  // the inclination that just ended
        cur.dx = ob.com[0] - x_start;
        cur.v_end = vx;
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
          critical_forces(c, o, run.mass() * static_cast<double>(nfluid), p.g, sigma, sim.dt());
          break;
        }
        prev = cur;
        have_prev = true;
      }
      cur = Step{};
      cur.alpha = sim.alpha_deg();
      cur.v_start = vx;
      x_start = ob.com[0];
    }
    cur.ta.push_back(f.theta_fit);
    cur.tr.push_back(b.theta_fit);
    cur.la.push_back(la);
    cur.lr.push_back(lr);
    cur.hold.push_back(-wf.total.downhill);
    cur.line.push_back(-wf.contact_line.downhill);
    cur.width.push_back(wf.width);
  }
  ctx.say("  critical angle" + state_of(o) + ": onset after alpha = " + fmt(o.alpha) +
          " deg, theta_A = " + fmt(o.theta_a) + ", theta_R = " + fmt(o.theta_r) + ", Bo' = " + fmt(o.bo_prime));
  return o;
}

}  // namespace

double elsherbini_jacobi(double b) { return 0.01 * b * b - 0.155 * b + 0.97; }

std::vector<Check> evaluate_critical_angle(const std::vector<OnsetPoint>& pts, double scatter, bool compare_fit) {
  std::vector<Check> c;
  for (const auto& o : pts) {
    const std::string at = state_of(o);
    c.push_back(make_check("onset found (the critical inclination, deg; NaN: none)" + at, o.alpha, 0.0, 90.0, 90.0,
                           Relation::at_most,
                           "a presence check: the drop must depin before the last inclination of the run"));
    if (std::isnan(o.alpha)) continue;
    const double q = o.theta_r / o.theta_a;
    const double qe = std::max(o.ratio_err, 1e-12);
    // the mechanism: a drop held against gravity has its front at least as steep as its rear
    c.push_back(make_check("θ_R/θ_A at the critical state" + at, q, qe, 1.0, 3.0 * qe, Relation::at_most,
                           "a drop held on an incline has θ_R <= θ_A (3 standard errors)"));
    // the bookkeeping: a drop that holds is held by the walls with its weight's downhill component
    if (o.alpha > 0.0)
      c.push_back(make_check("wall force balance at rest: -F_walls·downhill / (M g sin α) at the critical state" + at,
                             o.hold, o.hold_err, 1.0, 3.0 * o.hold_err + o.hold_drift, Relation::within,
                             "the walls' force on the drop (core/wall_force.hpp) holds its weight's downhill "
                             "component: within 3 standard errors of the frames' mean plus the drift allowance "
                             "|M dV/dt| from the fluid's velocity at the inclination's ends"));
    if (!compare_fit) continue;
    const double ql = o.theta_r_local / o.theta_a_local;
    c.push_back(make_check("θ_R/θ_A (local angles) minus ElSherbini-Jacobi at Bo' = " + fmt(o.bo_prime) + at,
                           ql - elsherbini_jacobi(o.bo_prime), o.ratio_local_err, 0.0,
                           scatter + 3.0 * o.ratio_local_err, Relation::within,
                           "eq. 10 within the stated " + fmt(scatter) +
                               " (issue 17's gate) plus 3 standard errors of the frames; the local front and rear "
                               "angles of core/contact_line.hpp (NaN: not measured)"));
  }
  return c;
}

CaseResult run_critical_angle(const Context& ctx) {
  CaseResult r = start_case(ctx, "critical-angle");
  const Protocol p = protocol(ctx.quick);
  const BlockMean sigma = slab_sigma(ctx, kSff);
  Table series{{"R", "ratio", "kT", "wall_jitter", "wall_spacing", "g", "time", "alpha", "com_x", "front", "theta_A",
                "theta_R", "theta_A_local", "theta_R_local", "hold", "hold_line", "width"},
               {}};
  std::vector<OnsetPoint> pts;
  for (double q : p.ratios)
    for (double R : p.radii) pts.push_back(run_point(ctx, R, q, 0.0, sigma.mean, p, Wall{}, series));
  for (const auto& [R, q] : p.weak) pts.push_back(run_point(ctx, R, q, 0.0, sigma.mean, p, Wall{}, series));
  for (double R : p.noise_radii) pts.push_back(run_point(ctx, R, p.noise_ratio, p.kT, sigma.mean, p, Wall{}, series));
  for (double q : p.liquid_ratios)
    for (double R : p.liquid_radii) pts.push_back(run_point(ctx, R, q, p.liquid_kT, sigma.mean, p, Wall{}, series));
  for (const Wall& w : p.walls)
    pts.push_back(run_point(ctx, p.wall_radius, p.wall_ratio, 0.0, sigma.mean, p, w, series));
  Protocol paper = p;
  paper.g = p.paper_g;
  paper.alpha_max = p.paper_alpha_max;
  for (const auto& [R, q] : p.paper) pts.push_back(run_point(ctx, R, q, 0.0, sigma.mean, paper, Wall{}, series));
  series.write(ctx, r, "critical-angle-series.csv", "after settling, every 50 steps");
  Table tab{{"R",
             "ratio",
             "kT",
             "wall_jitter",
             "wall_spacing",
             "g",
             "alpha",
             "bo_prime",
             "theta_A",
             "theta_R",
             "ratio_RA",
             "ratio_err",
             "fit",
             "theta_A_local",
             "theta_R_local",
             "ratio_RA_local",
             "ratio_local_err",
             "hold",
             "hold_err",
             "hold_drift",
             "line_share",
             "line_share_err",
             "furmidge_local",
             "furmidge_dome",
             "width"},
            {}};
  for (const auto& o : pts)
    tab.add({o.radius,
             o.ratio,
             o.kT,
             o.wall_jitter,
             o.wall_spacing,
             o.gravity,
             o.alpha,
             o.bo_prime,
             o.theta_a,
             o.theta_r,
             o.theta_r / o.theta_a,
             o.ratio_err,
             elsherbini_jacobi(o.bo_prime),
             o.theta_a_local,
             o.theta_r_local,
             o.theta_r_local / o.theta_a_local,
             o.ratio_local_err,
             o.hold,
             o.hold_err,
             o.hold_drift,
             o.line_share,
             o.line_share_err,
             o.furmidge_local,
             o.furmidge_dome,
             o.width});
  tab.write(ctx, r, "critical-angle-points.csv", "critical states (the inclination before the onset)");
  // the quick mode checks the mechanism (onset, theta_R <= theta_A); the comparison with the
  // laboratory fit is a curve-shape gate of the full mode
  r.checks = evaluate_critical_angle(pts, 0.05, !ctx.quick);
  r.reports.push_back({"σ used in Bo' (slab, s_ff = " + fmt(kSff) + ") [m/t^2]", sigma.mean, sigma.error, ""});
  for (const auto& o : pts)
    if (!std::isnan(o.alpha)) {
      const std::string at = state_of(o);
      r.reports.push_back({"residual θ_R/θ_A (half-dome fits) - fit" + at,
                           o.theta_r / o.theta_a - elsherbini_jacobi(o.bo_prime), o.ratio_err,
                           "onset after α = " + fmt(o.alpha) + "°"});
      r.reports.push_back({"share of the hold within 1 h of the contact line" + at, o.line_share, o.line_share_err,
                           "the rest under the base's interior"});
      r.reports.push_back({"Furmidge k σ w (cos θ_R - cos θ_A) / (M g sin α), local angles" + at, o.furmidge_local,
                           std::nan(""), "w = " + fmt(o.width) + " h; half-dome angles: " + fmt(o.furmidge_dome)});
    }
  r.notes.push_back(
      "Protocol: placement at alpha = 0 (" + std::to_string(p.settle) +
      " damped steps, g from 3x down and s_sf up from 0.35 s_ff, as contact-angle), then +1 degree every 500 steps; g "
      "= " +
      fmt(p.g) + (p.paper.empty() ? "" : " (the paper's " + fmt(p.paper_g) + " for the states that name it)") +
      "; "
      "theta_A, theta_R from sphere "
      "fits to the front and rear half-domes (split at the middle of the wetted base; a half-dome's sphere "
      "reads about half of the lean at the contact line, so theta_R/theta_A is biased towards 1), "
      "sampled every 50 steps; walls " +
      std::string(kWallPressure) +
      "; onset "
      "when the centre of mass moves > 0.147 h downhill within one inclination.");
  r.notes.push_back(
      "Local angles (core/contact_line.hpp's defaults, the main band [0.3, 1.3] h only): the front (phi = 0, "
      "downhill) and rear sectors every 50 steps; within 3 degrees on near-continuum synthetic caps, one frame on a "
      "lattice-like fluid up to 5-11 degrees off in its worst sector, the frames' standard error the uncertainty. "
      "The walls' force (core/wall_force.hpp): the fluid-solid pair terms and the backstop summed over the drop "
      "every 50 steps, its downhill component split at 1 h from the contact line (the footprint's outline); the "
      "hold is its uphill total in units of the weight's downhill component M g sin(alpha), 1 for a drop at rest. "
      "Furmidge: k = 24/pi^3, w the footprint's width across the slope.");
  return r;
}

}  // namespace pfsph::verify
