// Case contact-angle (paper III.B; model.md §6, §8, §10): sessile drops at Bo = 1 on a flat plate,
// the wettability s_sf/s_ff swept, at one (quick) or three (full) resolutions R/h.
//
// Placement, from both sides: each point is two drops, each placed already spread as a spherical cap
// (particles.cap, on the plate's lattice) of the drop's volume, one at an angle above the expected one
// and one below (expected_angle() +- kStartOffset), at the target s_sf and g. A short damped settling
// takes out the lattice start's sound, then each runs undamped; the angle is sampled over the second
// half of the released run, whose length grows with R (spreading is slow: the contact line's speed
// does not grow with the drop). The point's angle is the mean of the two sides; their gap is what the
// equilibrium is known to (a gap that stays open is hysteresis, or a drop still moving).
// Why both sides: the earlier protocol spread a sphere under 3000 damped steps whatever R, and from
// R = 3 h the drops were released far from their shape, overshot and were measured where they
// stopped (verification/trials/contact-angle-settling/README.md): the angle read the history.
// Equilibrium gates: per drop, the mean of the last quarter equals the third quarter's; per point, the
// two sides agree.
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
constexpr double kResolutionTarget = 3.0;           // degrees: issue 18's radii "within 3 degrees of each other"
constexpr double kStartOffset = 10.0;               // degrees above and below the expected angle
constexpr double kLowestStart = 20.0;               // degrees: at R = 2 h a flatter cap is under 0.9 h tall, and
                                                    // the sphere fit (surface particles 0.5 h above the wall) fails

/// Where each side is placed from: the calibration of the earlier protocol (R = 2 h, where it did not
/// depend on the settling) rounded, and below its range (s_sf/s_ff > 0.95) extended by its last slope.
/// Only a starting point: each side then moves to where the model holds it.
double expected_angle(double ratio) {
  static const double q[] = {0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 1.1, 1.25};
  static const double t[] = {115.0, 100.0, 84.0, 66.0, 48.0, 36.0, 24.0, 14.0};
  const std::size_t n = std::size(q);
  if (ratio <= q[0]) return t[0];
  for (std::size_t k = 1; k < n; ++k)
    if (ratio <= q[k]) return t[k - 1] + (t[k] - t[k - 1]) * (ratio - q[k - 1]) / (q[k] - q[k - 1]);
  return t[n - 1];
}
double start_above(double ratio) { return std::min(170.0, expected_angle(ratio) + kStartOffset); }
double start_below(double ratio) { return std::max(kLowestStart, expected_angle(ratio) - kStartOffset); }

struct Protocol {
  std::vector<double> radii, ratios;
  /// radii added at the strongly wetting end only (the ratios listed): the resolution there costs the most
  std::vector<double> wetting_radii = {}, wetting_ratios = {};
  std::uint64_t settle_per_h;             ///< damped steps after placement per h of drop radius
  std::uint64_t run_per_h;                ///< released steps per h of drop radius
  std::uint64_t every;                    ///< sampling interval (steps)
  double kT = 0.0;                        ///< > 0: thermal noise on (the liquid series; study noise-distribution)
  std::string distribution = "gaussian";  ///< physics.noise_distribution
  std::uint64_t run(double R) const { return per_h(run_per_h, R); }
  std::uint64_t settle(double R) const { return per_h(settle_per_h, R); }
  static std::uint64_t per_h(std::uint64_t n, double R) {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(n) * R / 100.0)) * 100;
  }
};

Protocol protocol(bool quick) {
  if (quick) return {{2.0}, {0.2, 0.35}, {}, {}, 750, 1500, 50};
  return {{2.0, 3.0}, {0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 1.1}, {4.0}, {0.8, 0.95, 1.1}, 750, 2000, 50};
}

/// The liquid series (full mode): the same two-sided points with thermal noise at kLiquidT, inside the
/// fluid-state case's liquid window (the lattice start melts between T* = 1e-4 and 3e-4; T* = 0, as above,
/// leaves the drop the fcc crystal it was cut from, which holds a shape by its yield stress).
constexpr double kLiquidT = 1e-3;
struct LiquidPoint {
  double R, ratio;
};
const std::vector<LiquidPoint> kLiquidPoints = {{2.0, 0.35}, {2.0, 0.8}, {2.0, 0.95}, {3.0, 0.8}, {3.0, 0.95}};

/// Box side: the base of a cap of the drop's volume at the flattest angle the point places (and at most
/// 20 degrees), plus 2 h of margin each side, in whole fcc cells (the plate's lattice closes across the
/// periodic x, y boundaries).
int box_cells(double R, double ratio) {
  const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double th = std::min(20.0, start_below(ratio)) * std::numbers::pi / 180.0;
  const double Rc = std::cbrt(3.0 * V / (std::numbers::pi * (2.0 - 3.0 * std::cos(th) + std::pow(std::cos(th), 3))));
  const double base = 2.0 * Rc * std::sin(th);
  return static_cast<int>(std::ceil((base + 4.0) / fcc_cell()));
}

double bond_gravity(double R) {
  const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  return kSigma / (39.2 * std::pow(V, 2.0 / 3.0));  // Bo = rho g V^(2/3) / sigma = 1
}

std::string scene(double R, double ratio, double start, const Protocol& p) {
  const int cells = box_cells(R, ratio);
  const double L = cells * fcc_cell(), g = bond_gravity(R), ssf = ratio * kSff;
  SceneText s;
  s.name = "contact-angle";
  s.seed = 2;
  s.domain(Vec3(0.0, 0.0, -1.5), Vec3(L, L, 2.0 * R + 3.0), {true, true, false});
  s.effects = {"pressure", "viscosity", "cohesion", "adhesion", "gravity"};
  s.set("s_ff", kSff).set("s_sf", ssf).set("viscosity", 0.1).set("gravity", g).set("alpha", 0.0);
  s.set_string("wall_pressure", kWallPressure);
  // the plates' backstop (docs/paper-departures.md E10): s_sf up to 1.1 s_ff pulls the first layer into the
  // wall; where no fluid comes behind the surface it changes nothing (bit-identical angles, 0352a90)
  s.set_string("wall_repulsion", "plane");
  if (p.kT > 0.0) {
    s.effects.push_back("noise");
    s.set("kT", p.kT);
    s.set_string("noise_distribution", p.distribution);
  }
  s.settle = p.settle(R);
  // v <- 0.998 v per step: a friction rate of 0.05/t; the l = 2 shape mode a placement 10 degrees off
  // excites (period ~ 2 pi sqrt(rho R^3 / (8 sigma)) = 80 t at R = 2 h, viscous decay time ~ R^2 / (5 nu)
  // = 300 t) is damped before the release
  s.damping = 0.002;
  s.steps = p.run(R);
  s.particles = plate(0.0) + cap(0.0, Vec3(L / 2, L / 2, 0.0), R, start);
  return s.str();
}

/// One drop placed at `start` degrees: its time means over the second half of the released run.
AnglePoint run_side(const Context& ctx, double R, double ratio, double start, const Protocol& p, Table& series) {
  const std::string what = "contact-angle R=" + fmt(R) + " s_sf/s_ff=" + fmt(ratio) + " from " + fmt(start) + " deg";
  Run run = start_run(scene(R, ratio, start, p), what, ctx);
  Simulation& sim = *run.sim;
  ContactAngleOptions o;
  o.wall_surface = 0.0;
  std::vector<double> th, cap, H, V;
  const std::uint64_t measure_from = p.settle(R) + p.run(R) / 2;
  std::size_t unmeasured = 0;
  run_sampling(sim, p.every, [&](const Simulation& s) {
    DropShape d;
    try {
      d = sessile_drop_shape(s.particles(), s.config().box, run.mass(), o);
    } catch (const std::invalid_argument&) {
      // a drop too flat for the sphere fit (fewer than 4 surface particles 0.5 h above the wall): the sample
      // is left out of the means and counted; a side with no sample left reads nan and fails its checks
      ++unmeasured;
      series.add({R, ratio, start, s.time(), NAN, NAN, NAN, NAN, s.observe().kinetic});
      return;
    }
    series.add({R, ratio, start, s.time(), d.theta_fit, d.theta_cap, d.height, d.sphere.radius, s.observe().kinetic});
    if (s.step_index() <= measure_from) return;
    th.push_back(d.theta_fit);
    cap.push_back(d.theta_cap);
    H.push_back(d.height);
    V.push_back(d.volume);
  });
  AnglePoint a;
  a.ratio = ratio;
  a.radius = R;
  if (th.size() < 16) {  // 4 blocks per quarter for the drift
    ctx.say("  " + what + ": " + std::to_string(th.size()) + " measured samples (" + std::to_string(unmeasured) +
            " too flat for the sphere fit): not measured");
    a.theta = a.theta_err = a.theta_cap = a.cap_tolerance = a.drift = a.drift_err = std::nan("");
    return a;
  }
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
  ctx.say("  " + what + ": theta = " + fmt(a.theta) + " +- " + fmt(a.theta_err) + " (cap " + fmt(a.theta_cap) +
          ", drift " + fmt(a.drift) +
          (unmeasured ? ", " + std::to_string(unmeasured) + " samples too flat to fit" : "") + ")");
  return a;
}

/// The point: its two sides, above and below the expected angle, and their mean.
AnglePoint run_point(const Context& ctx, double R, double ratio, const Protocol& p, Table& series) {
  AnglePoint pt;
  pt.ratio = ratio;
  pt.radius = R;
  double th = 0, e2 = 0, cap = 0, tol = 0;
  for (const double start : {start_above(ratio), start_below(ratio)}) {
    const AnglePoint a = run_side(ctx, R, ratio, start, p, series);
    pt.sides.push_back({start, a.theta, a.theta_err, a.theta_cap, a.drift, a.drift_err});
    th += 0.5 * a.theta;
    e2 += 0.25 * a.theta_err * a.theta_err;
    cap += 0.5 * a.theta_cap;
    tol = std::max(tol, a.cap_tolerance);
    if (pt.sides.size() == 1 || std::abs(a.drift) - 3.0 * a.drift_err > std::abs(pt.drift) - 3.0 * pt.drift_err) {
      pt.drift = a.drift;  // the point's drift: its side's that moves the most beyond its errors
      pt.drift_err = a.drift_err;
    }
  }
  pt.theta = th;
  pt.theta_err = std::sqrt(e2);
  pt.theta_cap = cap;
  pt.cap_tolerance = tol;
  return pt;
}

/// The sphere-cap check's tolerance (model.md §10's two methods agree within it): the cap's angle moves by
/// cap_tolerance when the height changes by half a mean spacing, plus 3 standard errors of the fit's mean.
double measure_tolerance(const AnglePoint& a) { return a.cap_tolerance + 3.0 * a.theta_err; }

/// A row of contact-angle-points.csv: the point, then each side's start, angle, error and drift.
std::vector<double> point_row(const AnglePoint& a) {
  std::vector<double> row{a.radius,    a.ratio,         a.theta, a.theta_err,
                          a.theta_cap, a.cap_tolerance, a.drift, a.uncertainty()};
  for (const auto& d : a.sides)
    for (double v : {d.start, d.theta, d.theta_err, d.drift}) row.push_back(v);
  return row;
}

}  // namespace

double AnglePoint::uncertainty() const {
  return std::sqrt(theta_err * theta_err + 0.25 * std::pow(theta - theta_cap, 2) + 0.25 * gap() * gap());
}

std::vector<Check> evaluate_contact_angle(const std::vector<AnglePoint>& pts, const std::string& label) {
  std::vector<Check> c;
  auto make_check = [&](const std::string& q, auto... rest) { return verify::make_check(q + label, rest...); };
  const std::string drift_why =
      "equilibrium: 3 combined standard errors plus the 1-degree resolution of the calibration";
  for (const auto& a : pts) {
    const std::string at = " at R = " + fmt(a.radius) + ", s_sf/s_ff = " + fmt(a.ratio);
    if (a.sides.empty())
      c.push_back(make_check("angle drift, last minus third quarter [deg]" + at, a.drift, a.drift_err, 0.0,
                             3.0 * a.drift_err + kAngleResolution, Relation::within, drift_why));
    for (const auto& d : a.sides)
      c.push_back(make_check("angle drift, last minus third quarter [deg]" + at + ", placed at " + fmt(d.start) + "°",
                             d.drift, d.drift_err, 0.0, 3.0 * d.drift_err + kAngleResolution, Relation::within,
                             drift_why));
    if (a.sides.size() == 2) {
      const double e = std::hypot(a.sides[0].theta_err, a.sides[1].theta_err);
      c.push_back(make_check("θ placed above minus θ placed below [deg]" + at, a.gap(), e, 0.0,
                             3.0 * e + kAngleResolution, Relation::within,
                             "one equilibrium reached from both sides: 3 combined standard errors plus the 1-degree "
                             "resolution; a larger gap is hysteresis or a drop still moving"));
    }
    c.push_back(make_check("sphere fit minus spherical cap [deg]" + at, a.theta - a.theta_cap, a.theta_err, 0.0,
                           measure_tolerance(a), Relation::within,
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
      const double e = std::hypot(pts[i].theta_err, pts[j].theta_err);
      c.push_back(make_check("θ(R = " + fmt(pts[j].radius) + ") - θ(R = " + fmt(pts[i].radius) +
                                 ") at s_sf/s_ff = " + fmt(pts[i].ratio) + " [deg]",
                             pts[j].theta - pts[i].theta, std::hypot(pts[i].uncertainty(), pts[j].uncertainty()), 0.0,
                             kResolutionTarget + 3.0 * e, Relation::within,
                             "resolution independence: issue 18's 3 degrees plus 3 combined standard errors of the "
                             "means (± shows the combined uncertainty: statistics, half the sphere-cap difference, "
                             "half each point's gap between its sides)"));
    }
  return c;
}

CaseResult run_contact_angle(const Context& ctx) {
  CaseResult r = start_case(ctx, "contact-angle");
  const Protocol p = protocol(ctx.quick);
  Table series{{"R", "ratio", "start", "time", "theta_fit", "theta_cap", "height", "R_fit", "E_kin"}, {}};
  std::vector<AnglePoint> pts;
  for (double R : p.radii)
    for (double q : p.ratios) pts.push_back(run_point(ctx, R, q, p, series));
  for (double R : p.wetting_radii)
    for (double q : p.wetting_ratios) pts.push_back(run_point(ctx, R, q, p, series));
  series.write(ctx, r, "contact-angle-series.csv", "drop shape of every drop (start: placement angle), every 50 steps");
  Table tab{{"R", "ratio", "theta", "theta_err", "theta_cap", "cap_tolerance", "drift", "u", "start_above",
             "theta_above", "err_above", "drift_above", "start_below", "theta_below", "err_below", "drift_below"},
            {}};
  for (const auto& a : pts) tab.add(point_row(a));
  tab.write(ctx, r, "contact-angle-points.csv",
            "time means over the second half of the released runs; theta: the mean of the drop placed above and "
            "the drop placed below");
  // calibration table: at each ratio the largest radius measured there, theta with its combined uncertainty
  Table cal{{"s_sf_over_s_ff", "theta_deg", "u_deg"}, {}};
  std::vector<double> xr, yt, ue;
  std::vector<double> ratios = p.ratios;
  for (double q : p.wetting_ratios)
    if (std::find(ratios.begin(), ratios.end(), q) == ratios.end()) ratios.push_back(q);
  std::sort(ratios.begin(), ratios.end());
  std::ostringstream from;
  for (double q : ratios) {
    // the largest radius whose two measures agree (its sphere-cap check's tolerance): on a flat drop of a large
    // radius the sphere fit can fail while the cap does not (R = 4 h at s_sf/s_ff = 1.1 read 35 against 20)
    const AnglePoint* best = nullptr;
    for (const auto& a : pts) {
      const bool measured = std::abs(a.theta - a.theta_cap) <= measure_tolerance(a);
      if (a.ratio == q && measured && (!best || a.radius > best->radius)) best = &a;
    }
    if (!best) continue;
    cal.add({q, best->theta, best->uncertainty()});
    xr.push_back(q);
    yt.push_back(best->theta);
    ue.push_back(best->uncertainty());
    from << (from.tellp() > 0 ? ", " : "") << fmt(q) << ": R = " << fmt(best->radius) << " h";
  }
  cal.write(ctx, r, "contact-angle-calibration.csv",
            "static contact angle against s_sf/s_ff (" + from.str() +
                "; each the mean of a drop placed above and one "
                "below, u with half their gap), s_ff = " +
                fmt(kSff) + ", Bo = 1");
  r.checks = evaluate_contact_angle(pts);
  for (double target : {110.0, 90.0, 60.0, 25.0}) {
    double e = 0;
    const double x = inverse_interpolate(xr, yt, target, ue, &e);
    r.reports.push_back({"s_sf/s_ff giving θ = " + fmt(target) + "° (the calibration table)", x, e,
                         std::isnan(x) ? "outside the swept range" : "linear interpolation of the calibration table"});
  }
  // the liquid series: the same points with the fluid melted by the noise (full mode)
  if (!ctx.quick) {
    Protocol l = p;
    l.kT = kLiquidT;
    std::vector<AnglePoint> liq;
    Table lseries{series.columns, {}};
    for (const auto& lp : kLiquidPoints) liq.push_back(run_point(ctx, lp.R, lp.ratio, l, lseries));
    lseries.write(ctx, r, "contact-angle-liquid-series.csv", "the liquid series' drops, as contact-angle-series.csv");
    Table lt{tab.columns, {}};
    for (const auto& a : liq) {
      lt.add(point_row(a));
      const auto same = std::find_if(pts.begin(), pts.end(),
                                     [&](const AnglePoint& x) { return x.radius == a.radius && x.ratio == a.ratio; });
      if (same != pts.end())
        r.reports.push_back(
            {"θ in the liquid (T* = " + fmt(kLiquidT) + ") minus at T* = 0 [deg] at R = " + fmt(a.radius) +
                 ", s_sf/s_ff = " + fmt(a.ratio),
             a.theta - same->theta, std::hypot(a.uncertainty(), same->uncertainty()),
             "T* = 0 gap between its sides " + fmt(same->gap()) + " deg, in the liquid " + fmt(a.gap()) + " deg"});
    }
    lt.write(ctx, r, "contact-angle-liquid.csv",
             "the liquid series (thermal noise at T* = " + fmt(kLiquidT) + "), as contact-angle-points.csv");
    for (auto& c : evaluate_contact_angle(liq, " (liquid, T* = " + fmt(kLiquidT) + ")")) r.checks.push_back(c);
  }
  std::ostringstream note;
  note << "Drops of R = ";
  for (double R : p.radii) note << R << " ";
  note << "h";
  if (!p.wetting_radii.empty()) {
    note << " and, at s_sf/s_ff = ";
    for (double q : p.wetting_ratios) note << q << " ";
    note << "only, R = ";
    for (double R : p.wetting_radii) note << R << " ";
    note << "h";
  }
  note
      << ", s_ff = " << fmt(kSff) << ", Bo = 1, wall_pressure = " << kWallPressure
      << ", wall_repulsion = plane (g = sigma/(rho V^(2/3)) with the paper's sigma = 0.25), periodic plate. Each point "
         "is two drops placed as spherical caps "
      << fmt(kStartOffset) << " degrees above and below the expected angle (at least " << fmt(kLowestStart)
      << "), at the target s_sf and g; settle " << p.settle_per_h << " damped steps per h of R, then " << p.run_per_h
      << " released steps per h of R; angles sampled every " << p.every << " steps over the second half (4 blocks).";
  r.notes.push_back(note.str());
  return r;
}

AnglePoint contact_angle_point(const Context& ctx, double R, double ratio, double time_scale, double kT,
                               const std::string& distribution) {
  Table series{{"R", "ratio", "start", "t", "theta_fit", "theta_cap", "height", "sphere_R", "kinetic"}, {}};
  Protocol p = protocol(ctx.quick);
  p.settle_per_h = static_cast<std::uint64_t>(std::llround(static_cast<double>(p.settle_per_h) * time_scale));
  p.run_per_h = static_cast<std::uint64_t>(std::llround(static_cast<double>(p.run_per_h) * time_scale));
  p.kT = kT;
  p.distribution = distribution;
  return run_side(ctx, R, ratio, start_above(ratio), p, series);
}

}  // namespace pfsph::verify
