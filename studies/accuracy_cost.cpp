// The accuracy-cost cases (studies/suite.hpp). Each measurement is a run of the verification or
// manufactured suites' own protocol (the same scenes, settling and sampling), timed by wall clock.
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "manufactured/suite.hpp"
#include "model/params.hpp"
#include "studies/suite.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "suite/statistics.hpp"
#include "verification/cases.hpp"

namespace pfsph::study {

using verify::CaseResult;
using verify::Context;
using verify::fmt;
using verify::make_check;
using verify::Relation;

const Point* cheapest(const std::vector<Point>& points, double level) {
  const Point* best = nullptr;
  for (const auto& p : points)
    if (std::isfinite(p.error) && p.error + p.error_err <= level && (!best || p.seconds < best->seconds)) best = &p;
  return best;
}

std::string cheapest_text(const std::vector<Point>& points, double level) {
  if (const Point* p = cheapest(points, level)) return p->label + " (" + fmt(p->seconds) + " s)";
  const Point* low = nullptr;
  for (const auto& p : points)
    if (std::isfinite(p.error) && (!low || p.error < low->error)) low = &p;
  return low ? "not reached (best: " + fmt(100 * low->error) + " % at " + low->label + ", " + fmt(low->seconds) + " s)"
             : "not reached";
}

std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && model == "unknown CPU") model = line.substr(line.find(':') + 2);
    if (line.rfind("processor", 0) == 0) ++cores;
  }
  return model + ", " + std::to_string(cores) + " logical cores";
}

namespace {

constexpr double kSff = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)

template <class F>
double timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The points of a case: a CSV for the work-precision plot and the cheapest settings as reports.
class Points {
 public:
  explicit Points(CaseResult& r) : r_(r) {}
  void add(Point p) { points_.push_back(std::move(p)); }
  std::vector<Point> curve(const std::string& name) const {
    std::vector<Point> c;
    for (const auto& p : points_)
      if (p.curve == name) c.push_back(p);
    return c;
  }
  void levels(const std::string& curve, const std::string& observable) {
    const auto c = this->curve(curve);
    for (double level : {0.01, 0.05, 0.10})
      r_.reports.push_back({"cheapest setting for " + fmt(100 * level) + " % (" + observable + ")", level, 0.0,
                            cheapest_text(c, level)});
  }
  void write(const Context& ctx) {
    std::vector<std::string> names;
    verify::Table t{{"curve", "setting", "error", "error_err", "seconds"}, {}};
    for (const auto& p : points_) {
      auto it = std::find(names.begin(), names.end(), p.curve);
      if (it == names.end()) it = names.insert(names.end(), p.curve);
      t.add({static_cast<double>(it - names.begin()), p.setting, p.error, p.error_err, p.seconds});
    }
    std::string legend;
    for (std::size_t k = 0; k < names.size(); ++k) legend += (k ? "; " : "") + std::to_string(k) + " = " + names[k];
    t.write(ctx, r_, r_.name + "-points.csv", "curves: " + legend);
    r_.notes.push_back("measured on " + machine() + ", " +
                       (ctx.threads > 0 ? std::to_string(ctx.threads) : std::string("default")) + " threads");
  }

 private:
  CaseResult& r_;
  std::vector<Point> points_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
CaseResult run_sigma_resolution(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "sigma-resolution");
  Points pts(r);
  verify::BlockMean slab;
  const double slab_s = timed([&] { slab = verify::slab_sigma(ctx, kSff); });
  r.reports.push_back({"sigma of the flat slab (the R -> infinity limit), s_ff = " + fmt(kSff), slab.mean, slab.error,
                       fmt(slab_s) + " s"});
  const std::vector<double> radii =
      ctx.quick ? std::vector<double>{1.77, 2.5} : std::vector<double>{1.77, 2.5, 3.5, 4.5, 5.85};
  std::vector<double> err, err_e;
  for (double R : radii) {
    verify::SigmaDrop d;
    const double s = timed([&] { d = verify::young_laplace_drop(ctx, R); });
    const double e = std::abs(d.sigma - slab.mean) / slab.mean;
    const double ee = std::hypot(d.error, slab.error) / slab.mean;
    pts.add({"drop radius, sigma_R", R, e, ee, s, "R = " + fmt(R) + " h (" + std::to_string(d.n) + " particles)"});
    err.push_back(e);
    err_e.push_back(ee);
    r.reports.push_back({"R = " + fmt(R) + " h: |sigma_R - sigma_slab| / sigma_slab", e, ee,
                         fmt(s) + " s, " + std::to_string(d.n) + " particles, sigma_R = " + fmt(d.sigma)});
  }
  r.checks.push_back(make_check(
      "error of the largest drop minus error of the smallest", err.back() - err.front(),
      std::hypot(err_e.back(), err_e.front()), 0.0, 2.0 * std::hypot(err_e.back(), err_e.front()), Relation::at_most,
      "the drop's sigma_R tends to the slab's as the interface's curvature (h/R) falls: the most resolved drop must "
      "not be further from it than the least (2 combined standard errors)"));
  pts.levels("drop radius, sigma_R", "surface tension from the Young-Laplace drop");
  r.notes.push_back(
      "sigma_R = R_eq P0 / 2 (virial pressure, the young-laplace case's protocol: settling at the l = 2 mode's "
      "critical damping, then sampling); error against the slab's sigma, the flat interface, so it contains the "
      "curvature correction (the Tolman length the young-laplace case measures, docs/reports/verification.md) "
      "besides the discretisation");
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_angle_resolution(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "angle-resolution");
  Points pts(r);
  const double ratio = 0.5;
  const std::vector<double> radii = ctx.quick ? std::vector<double>{1.5, 2.0} : std::vector<double>{1.5, 2.0, 3.0, 4.0};
  std::vector<verify::AnglePoint> a;
  std::vector<double> secs;
  for (double R : radii) {
    verify::AnglePoint p;
    // the case's released run already grows as R (its run_per_h); the slowest shape mode's time grows as
    // R^(3/2) (capillary: omega^2 ~ sigma / (rho R^3)), so drops above 3 h get the remaining (R/3)^(1/2)
    const double scale = R > 3.0 ? std::sqrt(R / 3.0) : 1.0;
    secs.push_back(timed([&] { p = verify::contact_angle_point(ctx, R, ratio, scale); }));
    a.push_back(p);
  }
  // the reference: the largest drop that passed the contact-angle case's drift gate (3 standard errors
  // plus the 1 degree asked of the calibration); a larger one that still moves is reported, not used
  auto settled = [](const verify::AnglePoint& p) { return std::abs(p.drift) <= 3.0 * p.drift_err + 1.0; };
  std::size_t ir = a.size() - 1;
  while (ir > 0 && !settled(a[ir])) --ir;
  const auto& ref = a[ir];
  for (std::size_t k = ir + 1; k < a.size(); ++k)
    r.reports.push_back({"R = " + fmt(a[k].radius) + " h: still drifting, not used as the reference (drift, deg)",
                         a[k].drift, a[k].drift_err,
                         "theta = " + fmt(a[k].theta) + " +- " + fmt(a[k].theta_err) + " deg after " + fmt(secs[k]) +
                             " s; its protocol was scaled by (R/3)^1.5"});
  for (std::size_t k = 0; k < ir; ++k) {
    const double e = std::abs(a[k].theta - ref.theta) / ref.theta;
    const double ee = std::hypot(a[k].theta_err, ref.theta_err) / ref.theta;
    pts.add({"drop radius, theta", a[k].radius, e, ee, secs[k], "R = " + fmt(a[k].radius) + " h"});
    r.reports.push_back({"R = " + fmt(a[k].radius) + " h: |theta_R - theta_ref| / theta_ref", e, ee,
                         "theta = " + fmt(a[k].theta) + " +- " + fmt(a[k].theta_err) + " deg, " + fmt(secs[k]) + " s"});
  }
  r.reports.push_back({"theta at the reference R = " + fmt(ref.radius) + " h (the largest settled drop)", ref.theta,
                       ref.theta_err, fmt(secs[ir]) + " s"});
  // the reference is the truth here by construction: it is reported with its cost, not offered as a setting
  r.checks.push_back(make_check(
      "reference drop (R = " + fmt(ref.radius) + " h) equilibrated: angle drift, last minus third quarter [deg]",
      ref.drift, ref.drift_err, 0.0, 3.0 * ref.drift_err + 1.0, Relation::within,
      "the contact-angle case's drift gate (3 standard errors + the 1 degree asked of the "
      "calibration): a reference that still moves is no reference"));
  r.checks.push_back(make_check("settled drops available as a reference and a setting", static_cast<double>(ir), 0.0,
                                1.0, 0.0, Relation::at_least,
                                "at least one drop below the reference: otherwise there is nothing to compare"));
  for (std::size_t k = 0; k < a.size(); ++k)
    r.checks.push_back(make_check("R = " + fmt(a[k].radius) + " h: theta finite and in (0, 180)",
                                  std::isfinite(a[k].theta) && a[k].theta > 0 && a[k].theta < 180 ? 1.0 : 0.0, 0.0, 1.0,
                                  0.0, Relation::within, "a sessile drop at s_sf = 0.5 s_ff (~84 degrees)"));
  pts.levels("drop radius, theta", "static contact angle at s_sf = 0.5 s_ff");
  r.notes.push_back(
      "error against the most resolved settled drop (the largest that passes the drift gate), sphere-fit angle of the "
      "contact-angle case's protocol; below the reference's own statistical error (" +
      fmt(ref.theta_err) + " deg) differences are not resolved");
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_poiseuille_dt(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "poiseuille-dt");
  Points pts(r);
  const int cells = ctx.quick ? 6 : 9;
  const double frac = ctx.quick ? 0.5 : 1.0;
  const double bound = 0.25 / 3.0;  // sound-speed bound 0.25 h_M / c, c0 = 1 (no cohesion)
  const int n = ctx.quick ? 3 : 4;
  std::vector<double> l2;
  for (int k = 0; k < n; ++k) {
    const double dt = 0.9 * bound / std::pow(2.0, k);
    double e = 0;
    const double s =
        timed([&] { e = manufactured::poiseuille_startup_l2(ctx, cells, dt, frac, BackendKind::optimized); });
    l2.push_back(e);
    pts.add({"time step, Poiseuille L2", dt, e, 0.0, s,
             "dt = " + fmt(dt) + " (" + fmt(0.9 / std::pow(2.0, k)) + " of the bound)"});
    r.reports.push_back(
        {"dt = " + fmt(dt) + ": start-up L2 over [tau/4, " + fmt(frac) + " tau]", e, 0.0, fmt(s) + " s"});
  }
  r.checks.push_back(make_check(
      "L2 at the smallest dt minus L2 at the largest", l2.back() - l2.front(), 0.0, 0.0, 1e-4, Relation::at_most,
      "a smaller step removes time-discretisation error and adds none; 1e-4 allows for the profile's sampling "
      "times, which differ by up to a step between the runs"));
  r.reports.push_back({"tau = H^2/(pi^2 nu)", manufactured::poiseuille_tau(cells), 0.0,
                       "H = " + fmt(cells * verify::fcc_cell()) + " h, mu = 1"});
  pts.levels("time step, Poiseuille L2", "Poiseuille start-up profile, H = " + fmt(cells * verify::fcc_cell()) + " h");
  r.notes.push_back(
      "the same channel as `pfsph manufactured poiseuille` (mirrored wall velocity); the error that is "
      "left at small dt is the spatial one (the wall treatment, docs/reports/manufactured.md), so halving dt "
      "below the bound buys nothing here");
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_thermostat_dt(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "thermostat-dt");
  Points pts(r);
  verify::NoiseBoxSpec spec;  // 5-cell box, mu = 0.5, T* = 1e-3: it flows (the verification quick protocol)
  if (ctx.quick) {
    spec.anneal = 500;
    spec.transient = 1000;
    spec.plateau = 1000;
  }
  // dt = 0.08 (0.96 of the sound bound 0.25 h_M / c0 = 0.0833), halved: the protocol's sampling
  // cadences (multiples of 0.04-steps) stay whole numbers of steps
  const int n = ctx.quick ? 2 : 4;
  std::vector<double> bias, bias_e;
  for (int k = 0; k < n; ++k) {
    spec.dt = 0.08 / std::pow(2.0, k);
    verify::NoiseBoxSummary b;
    const double s = timed([&] { b = verify::noise_box(ctx, spec); });
    const double e = std::abs(b.T.mean - 1.0), ee = b.T.error;
    bias.push_back(b.T.mean - 1.0);
    bias_e.push_back(ee);
    pts.add({"time step, T_kin / T* - 1", spec.dt, e, ee, s, "dt = " + fmt(spec.dt)});
    r.reports.push_back({"dt = " + fmt(spec.dt) + ": T_kin / T* - 1", b.T.mean - 1.0, ee, fmt(s) + " s"});
  }
  r.checks.push_back(make_check(
      "|bias| at the smallest dt minus |bias| at the largest", std::abs(bias.back()) - std::abs(bias.front()),
      std::hypot(bias_e.back(), bias_e.front()), 0.0, 2.0 * std::hypot(bias_e.back(), bias_e.front()),
      Relation::at_most,
      "the consistent noise satisfies fluctuation-dissipation for dt -> 0; its integrator bias grows with dt (the "
      "verification thermostat measured 1.008 at dt/2 against 1.032 at dt, T* = 5e-6), so the smallest dt must not "
      "be further from T* than the largest (2 combined standard errors)"));
  pts.levels("time step, T_kin / T* - 1", "kinetic temperature, T* = 1e-3, mu = 0.5");
  r.notes.push_back(
      "the thermostat case's protocol (anneal from 100 T*, transient, plateau; T_kin = 2 E_kin/(3(N-1))), "
      "500 particles; cost grows as 1/dt (the protocol's times are fixed)");
  pts.write(ctx);
  return r;
}
// ---------------------------------------------------------------------------------------------
CaseResult run_kernel(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "kernel");
  Points pts(r);
  // densities of one lattice with the two constants: rho scales with the constant, exactly
  double rho[2] = {0, 0};
  const char* kinds[2] = {"exact", "literature"};
  for (int k = 0; k < 2; ++k) {
    const double L = 5 * verify::fcc_cell();
    verify::SceneText s;
    s.name = "kernel";
    s.domain(Vec3::Zero(), Vec3::Constant(L), {true, true, true});
    s.effects = {"pressure"};
    s.set_string("kernel", kinds[k]);
    s.damping = std::nullopt;  // no settling
    s.steps = 1;
    s.particles = verify::block(Vec3::Zero(), Vec3::Constant(L));
    verify::Run run = verify::start_run(s.str(), std::string("kernel ") + kinds[k], ctx);
    rho[k] = run.sim->particles().rho[0];
  }
  const double expect = (81.0 / 359.0) / (9.0 / 40.0);
  r.checks.push_back(make_check("lattice density, literature / exact constant", rho[1] / rho[0], 0.0, expect, 1e-12,
                                Relation::within,
                                "rho = m sum W and W is proportional to its constant: 81/(359 pi) / (9/(40 pi)) = "
                                "3240/3231 exactly (model.md §2); 1e-12 for round-off"));
  verify::BlockMean s[2];
  double secs[2];
  for (int k = 0; k < 2; ++k) secs[k] = timed([&] { s[k] = verify::slab_sigma(ctx, kSff, kinds[k]); });
  const double e = std::abs(s[1].mean - s[0].mean) / s[0].mean;
  const double ee = std::hypot(s[0].error, s[1].error) / s[0].mean;
  r.reports.push_back({"slab sigma, exact constant", s[0].mean, s[0].error, fmt(secs[0]) + " s"});
  r.reports.push_back({"slab sigma, literature constant", s[1].mean, s[1].error, fmt(secs[1]) + " s"});
  r.reports.push_back({"|sigma_lit - sigma_exact| / sigma_exact", e, ee,
                       "the literature constant normalises the kernel to 1.0028: densities 0.28 % high, so the linear "
                       "EOS (rho0 unchanged) sits at P = c0^2 x 0.0028 rho0 = 0.1 above its rest state"});
  pts.add({"kernel constant, sigma", 0, 0.0, s[0].error / s[0].mean, secs[0], "exact 9/(40 pi)"});
  pts.add({"kernel constant, sigma", 1, e, ee, secs[1], "literature 81/(359 pi)"});
  r.reports.push_back({"wall time, literature / exact", secs[1] / secs[0], 0.0,
                       "the constant is one multiply either way: the same cost up to the machine's noise"});
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_backend(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "backend");
  Points pts(r);
  const int cells = ctx.quick ? 5 : 9;
  const double frac = ctx.quick ? 0.25 : 0.5;
  double e[2] = {0, 0}, secs[2] = {0, 0};
  const BackendKind kinds[2] = {BackendKind::reference, BackendKind::optimized};
  for (int k = 0; k < 2; ++k)
    secs[k] = timed([&] { e[k] = manufactured::poiseuille_startup_l2(ctx, cells, 0.04, frac, kinds[k]); });
  for (int k = 0; k < 2; ++k) {
    pts.add({"backend, Poiseuille L2", static_cast<double>(k), e[k], 0.0, secs[k], to_string(kinds[k])});
    r.reports.push_back({std::string(to_string(kinds[k])) + ": start-up L2, wall time (s)", e[k], 0.0, fmt(secs[k])});
  }
  r.checks.push_back(make_check("|L2_reference - L2_optimized|", std::abs(e[0] - e[1]), 0.0, 0.0, 1e-9,
                                Relation::at_most,
                                "the two backends compute the same pair terms (model/pair.hpp) and differ in the "
                                "summation order only: round-off, which a laminar flow does not amplify; 1e-9 of an "
                                "error of ~1e-2"));
  r.reports.push_back({"wall time, reference / optimized, at equal error", secs[0] / secs[1], 0.0,
                       "H = " + fmt(cells * verify::fcc_cell()) + " h channel, " + fmt(frac) + " tau"});
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_statistics(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "statistics");
  Points pts(r);
  verify::NoiseBoxSpec spec;
  if (ctx.quick) {
    spec.anneal = 500;
    spec.transient = 1000;
  }
  const std::vector<std::uint64_t> plateaus =
      ctx.quick ? std::vector<std::uint64_t>{1000, 2000} : std::vector<std::uint64_t>{1250, 2500, 5000, 10000};
  std::vector<double> lx, lT, lD;
  for (auto L : plateaus) {
    spec.plateau = L;
    verify::NoiseBoxSummary b;
    const double s = timed([&] { b = verify::noise_box(ctx, spec); });
    const double eT = b.T.error / b.T.mean, eD = b.D > 0 ? b.D_err / b.D : std::nan("");
    pts.add({"run length, T_kin error bar", static_cast<double>(L), eT, 0.0, s, std::to_string(L) + " plateau steps"});
    pts.add({"run length, D error bar", static_cast<double>(L), eD, 0.0, s, std::to_string(L) + " plateau steps"});
    r.reports.push_back({std::to_string(L) + " plateau steps: relative error bar of T_kin", eT, 0.0,
                         "T_kin/T* = " + fmt(b.T.mean) + ", " + fmt(s) + " s"});
    r.reports.push_back({std::to_string(L) + " plateau steps: relative error bar of D", eD, 0.0,
                         "D = " + fmt(b.D) + " +- " + fmt(b.D_err)});
    lx.push_back(std::log(static_cast<double>(L)));
    lT.push_back(std::log(eT));
    lD.push_back(std::isfinite(eD) && eD > 0 ? std::log(eD) : std::nan(""));
  }
  // D's error bar needs enough MSD frames; lengths where it could not be fitted are left out of its fit
  std::vector<double> lxD, lDf;
  for (std::size_t k = 0; k < lx.size(); ++k)
    if (std::isfinite(lD[k])) {
      lxD.push_back(lx[k]);
      lDf.push_back(lD[k]);
    }
  // a priori: an error bar from 10 blocks is itself uncertain by 1/sqrt(2 x 9) = 24 % (log: 0.24); the
  // slope of 0.24-uncertain points over these run lengths
  double sxx = 0, mx = 0;
  for (double x : lx) mx += x / static_cast<double>(lx.size());
  for (double x : lx) sxx += (x - mx) * (x - mx);
  const double slope_err = 0.24 / std::sqrt(sxx);
  const auto fT = verify::fit_line(lx, lT);
  r.checks.push_back(make_check("T_kin: slope of log(error bar) against log(run length)", fT.slope, slope_err, -0.5,
                                3.0 * slope_err, Relation::within,
                                "independent blocks: error ~ L^(-1/2); each error bar from 10 blocks is itself "
                                "uncertain by 24 %, which gives the slope's a-priori error " +
                                    fmt(slope_err) + " (3 of them)"));
  verify::LineFit fD;
  fD.slope = std::nan("");
  if (lxD.size() >= 2) fD = verify::fit_line(lxD, lDf);
  r.reports.push_back({"D: slope of log(error bar) against log(run length)", fD.slope, 0.0,
                       "D's error bar comes from 4 particle groups and 2 halves: L^(-1/2) expected, noisier (" +
                           std::to_string(lxD.size()) + " run lengths with a fitted D)"});
  // run length for each level from the fit, error = exp(a) L^b
  for (double level : {0.01, 0.05, 0.10}) {
    const double LT = std::exp((std::log(level) - fT.intercept) / fT.slope);
    r.reports.push_back({"plateau steps for a " + fmt(100 * level) + " % error bar of T_kin (from the fit)", LT, 0.0,
                         "T* = 1e-3, 500 particles"});
    const double LD = std::exp((std::log(level) - fD.intercept) / fD.slope);
    r.reports.push_back({"plateau steps for a " + fmt(100 * level) + " % error bar of D (from the fit)", LD, 0.0, ""});
  }
  pts.levels("run length, T_kin error bar", "kinetic temperature's statistical error");
  pts.levels("run length, D error bar", "diffusion coefficient's statistical error");
  pts.write(ctx);
  return r;
}

// ---------------------------------------------------------------------------------------------
CaseResult run_noise_distribution(const Context& ctx) {
  CaseResult r = verify::start_case(ctx, "noise-distribution");
  Points pts(r);
  verify::NoiseBoxSpec spec;  // the thermostat-dt box: 5 cells, mu = 0.5, T* = 1e-3, dt = 0.04 (it flows)
  if (ctx.quick) {
    spec.anneal = 500;
    spec.transient = 1000;
    spec.plateau = 1000;
  }
  constexpr double kDropT = 1e-4;  // the sessile drop's T*: 25x the paper's largest, so the noise is felt
  const char* names[2] = {"gaussian", "uniform"};
  verify::NoiseBoxSummary box[2];
  verify::AnglePoint drop[2];
  double box_s[2], drop_s[2];
  for (int k = 0; k < 2; ++k) {
    spec.distribution = names[k];
    box_s[k] = timed([&] { box[k] = verify::noise_box(ctx, spec); });
    drop_s[k] = timed([&] { drop[k] = verify::contact_angle_point(ctx, 2.0, 0.5, 1.0, kDropT, names[k]); });
    const std::string n = names[k];
    r.reports.push_back({n + ": T_kin / T*", box[k].T.mean, box[k].T.error, fmt(box_s[k]) + " s (noise box)"});
    r.reports.push_back({n + ": D [h^2/t]", box[k].D, box[k].D_err, ""});
    r.reports.push_back({n + ": sessile angle at s_sf = 0.5 s_ff, T* = 1e-4 (deg)", drop[k].theta, drop[k].theta_err,
                         fmt(drop_s[k]) + " s (drop)"});
    pts.add({"noise variates, |T_kin/T* - 1|", static_cast<double>(k), std::abs(box[k].T.mean - 1.0), box[k].T.error,
             box_s[k], n});
  }
  // Both have zero mean and unit variance, all that fluctuation-dissipation asks (model.md §7); the
  // velocity-Verlet bias at finite dt is a second-moment effect too. So the two must agree within
  // their statistical errors: 3 combined standard errors each (false alarm 0.27 % per check).
  auto agree = [&](const std::string& what, double a, double ea, double b, double eb, const std::string& why) {
    const double e = std::hypot(ea, eb);
    r.checks.push_back(make_check(what + ": gaussian - uniform", a - b, e, 0.0, 3.0 * e, Relation::within, why));
  };
  agree("T_kin / T*", box[0].T.mean, box[0].T.error, box[1].T.mean, box[1].T.error,
        "both variates have zero mean and unit variance: the same kinetic temperature within 3 combined standard "
        "errors");
  if (box[0].D > 0 && box[1].D > 0)
    agree("D", box[0].D, box[0].D_err, box[1].D, box[1].D_err,
          "the friction and the noise's second moment set D: the same within 3 combined standard errors");
  agree("sessile angle", drop[0].theta, drop[0].theta_err, drop[1].theta, drop[1].theta_err,
        "the noise's distribution beyond its variance does not reach a static angle: 3 combined standard errors");
  r.reports.push_back({"wall time, uniform / gaussian (noise box)", box_s[1] / box_s[0], 0.0,
                       fmt(static_cast<double>(box[0].n)) +
                           " particles: small, so the step's fixed costs weigh; "
                           "docs/reports/performance.md times the noise term at N ~ 1e5"});
  r.reports.push_back({"wall time, uniform / gaussian (sessile drop)", drop_s[1] / drop_s[0], 0.0, ""});
  r.notes.push_back(
      "the thermostat-dt box (anneal from 100 T*, transient, plateau; T_kin = 2 E_kin/(3(N-1)); D from the "
      "origin-averaged MSD) and the contact-angle case's drop (R = 2 h, sphere-fit angle) with noise at T* = 1e-4, "
      "run once with each physics.noise_distribution; same seeds, so the difference is the variates' only");
  pts.write(ctx);
  return r;
}

}  // namespace pfsph::study
