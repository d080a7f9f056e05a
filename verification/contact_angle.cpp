// Case contact-angle (paper III.B; model.md §6, §8, §10): sessile drops at Bo = 1 on a flat plate,
// the wettability s_sf/s_ff swept, at one (quick) or two (full) resolutions R/h.
//
// Placement: during a damped settling phase g ramps down from 3x its target and s_sf up from
// 0.35 s_ff to its target (over the first 70 %), held for the rest; then the drop is released and
// runs undamped. The angle is sampled over the second half of the released run.
// Equilibrium: the mean of the last quarter equals the third quarter's (a gate per point).
// Both methods of §10: the sphere fit to the surface particles (rho < 0.9 rho_bulk, > 0.5 h above
// the wall surface) and the spherical cap of the drop's height and volume.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/drop_shape.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

namespace {

constexpr double kSff = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)
constexpr double kSigma = 0.25;                     // g for Bo = 1 uses the paper's sigma = 0.25 (eq. 8)
constexpr double kAngleResolution = 1.0;            // degrees: the resolution asked of the calibration
// Placement: s_sf ramps UP from 0.35 s_ff (theta ~ 110 degrees) to its target while the drop is
// damped, so a wetting drop spreads slowly (an advancing approach). Lowering s_sf from 1.25x, as
// scenes/sessile-drop.toml does, drove the strongly wetting drops (s_sf >= 0.8 s_ff) to Mach 0.2
// and, with the mirror wall, a fluid particle into the wall's top layer in a trial. The walls are
// `summed` (runner.hpp).
constexpr double kStartRatio = 0.35;

struct Protocol {
  std::vector<double> radii, ratios;
  std::uint64_t settle, run, every;
  double kT = 0.0;                        ///< > 0: thermal noise on (accuracy-cost study noise-distribution)
  std::string distribution = "gaussian";  ///< physics.noise_distribution
  std::string wall_repulsion = "none";    ///< physics.wall_repulsion (model/body_force.hpp)
  /// ratios rerun at every radius with wall_repulsion = plane: what the plates' backstop changes in the
  /// angle (docs/paper-departures.md E10); reported, not part of the calibration or its checks
  std::vector<double> backstop_ratios = {};
};

Protocol protocol(bool quick) {
  if (quick) return {{2.0}, {0.35, 0.8}, 2000, 2000, 50};
  Protocol p{{2.0, 3.0}, {0.2, 0.35, 0.5, 0.65, 0.8, 0.95}, 3000, 5000, 50};
  p.backstop_ratios = {0.65, 0.8, 0.95};  // where fluid sits in the top layer's hollows
  return p;
}

/// Box side: the base of a 20-degree cap of the drop's volume, plus 2 h of margin each side, in
/// whole fcc cells (the plate's lattice closes across the periodic x, y boundaries).
int box_cells(double R) {
  const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double th = 20.0 * std::numbers::pi / 180.0;
  const double Rc = std::cbrt(3.0 * V / (std::numbers::pi * (2.0 - 3.0 * std::cos(th) + std::pow(std::cos(th), 3))));
  const double base = 2.0 * Rc * std::sin(th);
  return static_cast<int>(std::ceil((base + 4.0) / fcc_cell()));
}

double bond_gravity(double R) {
  const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  return kSigma / (39.2 * std::pow(V, 2.0 / 3.0));  // Bo = rho g V^(2/3) / sigma = 1
}

std::string scene(double R, double ratio, const Protocol& p) {
  const int cells = box_cells(R);
  const double L = cells * fcc_cell(), g = bond_gravity(R), ssf = ratio * kSff;
  const auto ramp_end = static_cast<std::uint64_t>(0.7 * static_cast<double>(p.settle));
  SceneText s;
  s.name = "contact-angle";
  s.seed = 2;
  s.domain(Vec3(0.0, 0.0, -1.5), Vec3(L, L, 2.0 * R + 3.0), {true, true, false});
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  s.set("s_ff", kSff).set("s_sf", ssf).set("viscosity", 0.1).set("gravity", g).set("alpha", 0.0);
  s.set_string("wall_pressure", kWallPressure);
  s.set_string("wall_repulsion", p.wall_repulsion);
  if (p.kT > 0.0) {
    s.effects.push_back("noise");
    s.set("kT", p.kT);
    s.set_string("noise_distribution", p.distribution);
  }
  s.settle = p.settle;
  s.damping = 0.002;
  s.steps = p.run;
  s.schedules = ramp("g", 0, ramp_end, 3 * g, g) + ramp("s_sf", 0, ramp_end, std::min(ssf, kStartRatio * kSff), ssf);
  s.particles = plate(0.0) + drop(Vec3(L / 2, L / 2, R + 0.12), R);
  return s.str();
}

AnglePoint run_point(const Context& ctx, double R, double ratio, const Protocol& p, Table& series) {
  const std::string backstop = p.wall_repulsion == "none" ? "" : ", wall_repulsion = " + p.wall_repulsion;
  Run run = start_run(scene(R, ratio, p), "contact-angle R=" + fmt(R) + " s_sf/s_ff=" + fmt(ratio) + backstop, ctx);
  Simulation& sim = *run.sim;
  ContactAngleOptions o;
  o.wall_surface = 0.0;
  std::vector<double> th, cap, H, V;
  const std::uint64_t measure_from = p.settle + p.run / 2;
  run_sampling(sim, p.every, [&](const Simulation& s) {
    const DropShape d = sessile_drop_shape(s.particles(), s.config().box, run.mass(), o);
    series.add({R, ratio, s.time(), d.theta_fit, d.theta_cap, d.height, d.sphere.radius, s.observe().kinetic});
    if (s.step_index() <= measure_from) return;
    th.push_back(d.theta_fit);
    cap.push_back(d.theta_cap);
    H.push_back(d.height);
    V.push_back(d.volume);
  });
  AnglePoint a;
  a.ratio = ratio;
  a.radius = R;
  const BlockMean b = block_mean(th, 4);
  a.theta = b.mean;
  a.theta_err = b.error;
  // the cap: finite samples only (a drop taller than a cap of its volume has none)
  double cs = 0, hs = 0, vs = 0, n = 0;
  for (std::size_t k = 0; k < cap.size(); ++k) {
    if (!std::isfinite(cap[k])) continue;
    cs += cap[k];
    hs += H[k];
    vs += V[k];
    n += 1;
  }
  a.theta_cap = n > 0 ? cs / n : std::nan("");
  // the cap's own uncertainty: the height is known to half a mean spacing (the top particle stands
  // for the fluid up to about half a spacing above its centre)
  const double dH = 0.5 * std::cbrt(1.0 / 39.2), Hm = n > 0 ? hs / n : 0.0, Vm = n > 0 ? vs / n : 0.0;
  try {
    a.cap_tolerance = 0.5 * std::abs(cap_angle(Hm + dH, Vm) - cap_angle(Hm - dH, Vm));
  } catch (const std::invalid_argument&) {
    a.cap_tolerance = std::nan("");
  }
  const std::size_t q = th.size() / 4;
  // 4 blocks per quarter (3 degrees of freedom each), so that 3 standard errors mean what they say
  const BlockMean third = block_mean(std::span<const double>(th).subspan(2 * q, q), 4);
  const BlockMean last = block_mean(std::span<const double>(th).subspan(3 * q, q), 4);
  a.drift = last.mean - third.mean;
  a.drift_err = std::hypot(third.error, last.error);
  ctx.say("  contact angle R = " + fmt(R) + ", s_sf/s_ff = " + fmt(ratio) + backstop + ": theta = " + fmt(a.theta) +
          " +- " + fmt(a.theta_err) + " (cap " + fmt(a.theta_cap) + ")");
  return a;
}

}  // namespace

std::vector<Check> evaluate_contact_angle(const std::vector<AnglePoint>& pts) {
  std::vector<Check> c;
  auto u = [](const AnglePoint& a) { return std::hypot(a.theta_err, 0.5 * std::abs(a.theta - a.theta_cap)); };
  for (const auto& a : pts) {
    const std::string at = " at R = " + fmt(a.radius) + ", s_sf/s_ff = " + fmt(a.ratio);
    c.push_back(make_check("angle drift, last minus third quarter [deg]" + at, a.drift, a.drift_err, 0.0,
                           3.0 * a.drift_err + kAngleResolution, Relation::within,
                           "equilibrium: 3 combined standard errors plus the 1-degree resolution of the calibration"));
    c.push_back(make_check("sphere fit minus spherical cap [deg]" + at, a.theta - a.theta_cap, a.theta_err, 0.0,
                           a.cap_tolerance + 3.0 * a.theta_err, Relation::within,
                           "the two methods of model.md §10: the cap's angle moves by its tolerance when the height "
                           "changes by half a mean spacing; plus 3 standard errors of the fit's mean"));
  }
  // monotonic in s_sf, per resolution
  std::vector<double> radii;
  for (const auto& a : pts)
    if (std::find(radii.begin(), radii.end(), a.radius) == radii.end()) radii.push_back(a.radius);
  for (double R : radii) {
    std::vector<AnglePoint> s;
    for (const auto& a : pts)
      if (a.radius == R) s.push_back(a);
    std::sort(s.begin(), s.end(), [](const AnglePoint& x, const AnglePoint& y) { return x.ratio < y.ratio; });
    if (s.size() < 2) continue;
    double worst = -1e300, werr = 0;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      const double d = s[k + 1].theta - s[k].theta;
      if (d > worst) {
        worst = d;
        werr = std::hypot(s[k].theta_err, s[k + 1].theta_err);
      }
    }
    c.push_back(
        make_check("largest rise of θ between successive s_sf at R = " + fmt(R) + " [deg]", worst, werr, 0.0,
                   3.0 * werr, Relation::at_most,
                   "θ decreases monotonically with s_sf (more adhesion wets more); 3 combined standard errors"));
  }
  // resolution independence: the same ratio at different radii
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      if (pts[i].ratio != pts[j].ratio || pts[i].radius == pts[j].radius) continue;
      const double e = std::hypot(u(pts[i]), u(pts[j]));
      c.push_back(make_check("θ(R = " + fmt(pts[j].radius) + ") - θ(R = " + fmt(pts[i].radius) +
                                 ") at s_sf/s_ff = " + fmt(pts[i].ratio) + " [deg]",
                             pts[j].theta - pts[i].theta, e, 0.0, 3.0 * e, Relation::within,
                             "resolution independence: 3 combined uncertainties (statistical, and half the difference "
                             "of the two methods as the measurement's systematic error)"));
    }
  return c;
}

CaseResult run_contact_angle(const Context& ctx) {
  CaseResult r = start_case(ctx, "contact-angle");
  const Protocol p = protocol(ctx.quick);
  Table series{{"R", "ratio", "time", "theta_fit", "theta_cap", "height", "R_fit", "E_kin"}, {}};
  std::vector<AnglePoint> pts;
  for (double R : p.radii)
    for (double q : p.ratios) pts.push_back(run_point(ctx, R, q, p, series));
  series.write(ctx, r, "contact-angle-series.csv", "drop shape after settling, every 50 steps");
  Table tab{{"R", "ratio", "theta", "theta_err", "theta_cap", "cap_tolerance", "drift", "u"}, {}};
  for (const auto& a : pts)
    tab.add({a.radius, a.ratio, a.theta, a.theta_err, a.theta_cap, a.cap_tolerance, a.drift,
             std::hypot(a.theta_err, 0.5 * std::abs(a.theta - a.theta_cap))});
  tab.write(ctx, r, "contact-angle-points.csv", "time means over the second half of the released run");
  // calibration table from the finest resolution: theta(s_sf/s_ff) with its combined uncertainty
  const double Rmax = p.radii.back();
  Table cal{{"s_sf_over_s_ff", "theta_deg", "u_deg"}, {}};
  std::vector<double> xr, yt, ue;
  for (const auto& a : pts)
    if (a.radius == Rmax) {
      const double u = std::hypot(a.theta_err, 0.5 * std::abs(a.theta - a.theta_cap));
      cal.add({a.ratio, a.theta, u});
      xr.push_back(a.ratio);
      yt.push_back(a.theta);
      ue.push_back(u);
    }
  cal.write(ctx, r, "contact-angle-calibration.csv",
            "static contact angle against s_sf/s_ff at R = " + fmt(Rmax) + " h, s_ff = " + fmt(kSff) + ", Bo = 1");
  r.checks = evaluate_contact_angle(pts);
  for (double target : {110.0, 90.0, 60.0, 25.0}) {
    double e = 0;
    const double x = inverse_interpolate(xr, yt, target, ue, &e);
    r.reports.push_back({"s_sf/s_ff giving θ = " + fmt(target) + "° (R = " + fmt(Rmax) + ")", x, e,
                         std::isnan(x) ? "outside the swept range" : "linear interpolation of the calibration table"});
  }
  // the plates' backstop (wall_repulsion = plane) at the strongly wetting end, against the same drops without
  if (!p.backstop_ratios.empty()) {
    Protocol b = p;
    b.wall_repulsion = "plane";
    Table bt{{"R", "ratio", "theta", "theta_err", "theta_cap", "theta_without", "u_without"}, {}};
    std::vector<AnglePoint> with;
    Table bseries{series.columns, {}};
    for (double R : p.radii)
      for (double q : p.backstop_ratios) {
        const AnglePoint a = run_point(ctx, R, q, b, bseries);
        with.push_back(a);
        const auto same =
            std::find_if(pts.begin(), pts.end(), [&](const AnglePoint& x) { return x.radius == R && x.ratio == q; });
        if (same == pts.end()) continue;
        const double u0 = std::hypot(same->theta_err, 0.5 * std::abs(same->theta - same->theta_cap));
        const double u1 = std::hypot(a.theta_err, 0.5 * std::abs(a.theta - a.theta_cap));
        bt.add({R, q, a.theta, a.theta_err, a.theta_cap, same->theta, u0});
        r.reports.push_back(
            {"θ with wall_repulsion = plane minus without [deg] at R = " + fmt(R) + ", s_sf/s_ff = " + fmt(q),
             a.theta - same->theta, std::hypot(u0, u1),
             "the same drop and protocol; ± combines both points' uncertainties (statistical, and "
             "half the difference of sphere fit and cap)"});
      }
    for (std::size_t i = 0; i < with.size(); ++i)
      for (std::size_t j = i + 1; j < with.size(); ++j) {
        if (with[i].ratio != with[j].ratio || with[i].radius == with[j].radius) continue;
        auto u = [](const AnglePoint& a) { return std::hypot(a.theta_err, 0.5 * std::abs(a.theta - a.theta_cap)); };
        r.reports.push_back({"θ(R = " + fmt(with[j].radius) + ") - θ(R = " + fmt(with[i].radius) +
                                 ") with wall_repulsion = plane at s_sf/s_ff = " + fmt(with[i].ratio) + " [deg]",
                             with[j].theta - with[i].theta, std::hypot(u(with[i]), u(with[j])),
                             "the resolution check above, with the plates' backstop"});
      }
    bseries.write(ctx, r, "contact-angle-backstop-series.csv", "the backstop's drops, as contact-angle-series.csv");
    bt.write(ctx, r, "contact-angle-backstop.csv",
             "drops rerun with wall_repulsion = plane (docs/paper-departures.md E10) beside the same drops without");
  }
  std::ostringstream note;
  note << "Drops of R = ";
  for (double R : p.radii) note << R << " ";
  note
      << "h, s_ff = " << fmt(kSff) << ", Bo = 1, wall_pressure = " << kWallPressure
      << " (g = sigma/(rho V^(2/3)) with the paper's sigma = 0.25), periodic plate; settle " << p.settle
      << " damped steps with the placement ramps (g from 3x down, s_sf up from 0.35 s_ff: an advancing approach), then "
      << p.run << " released steps; angles sampled every " << p.every << " steps over the second half (4 blocks).";
  r.notes.push_back(note.str());
  return r;
}

AnglePoint contact_angle_point(const Context& ctx, double R, double ratio, double time_scale, double kT,
                               const std::string& distribution) {
  Table series{{"R", "ratio", "t", "theta_fit", "theta_cap", "height", "sphere_R", "kinetic"}, {}};
  Protocol p = protocol(ctx.quick);
  p.settle = static_cast<std::uint64_t>(std::llround(static_cast<double>(p.settle) * time_scale / 100.0)) * 100;
  p.run = static_cast<std::uint64_t>(std::llround(static_cast<double>(p.run) * time_scale / 100.0)) * 100;
  p.kT = kT;
  p.distribution = distribution;
  return run_point(ctx, R, ratio, p, series);
}

}  // namespace pfsph::verify
