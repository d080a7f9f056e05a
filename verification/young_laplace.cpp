// Case young-laplace (paper III.A; model.md §6, §10): the surface tension by two independent routes.
//
//   1. Free drops at no gravity: the virial pressure P0 inside r_v = R - h (eq. 7 corrected) and
//      Young-Laplace, sigma_R = R_eq P0 / 2. With an O(h/R) (Tolman) correction,
//      sigma_R = sigma_inf (1 - 2 delta / R), so sigma_R is fitted as a line in 1/R: the intercept is
//      the flat-interface sigma_inf, the slope -2 sigma_inf delta.
//   2. A flat periodic slab: sigma = integral of (P_N - P_T) dz over both interfaces (no curvature).
//
// Gates: (a) the ΔP-against-1/R line passes through the origin within the curvature allowance;
// (b) each drop's sigma_R lies within the Tolman allowance of the slab's sigma, and (three radii
// or more) sigma_inf from the drops equals the slab's sigma; (c) the Tolman length is at most h
// (the interface is about h wide); (d) full mode: sigma increases with s_ff over the calibration
// sweep; (e) equilibrium: the kinetic part of every virial pressure is below 1 % of it.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/drop_shape.hpp"
#include "core/observables.hpp"
#include "model/params.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "suite/statistics.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

namespace {

constexpr double kSff = model::ModelParams{}.s_ff;  // the model's default (model::PairParams, model/pair.hpp)
constexpr std::size_t kBlocks = 8;

struct Protocol {
  std::uint64_t settle, measure, every;
  double damping;
};

Protocol protocol(bool quick) {
  // the slab's protocol (flat: no slow shape mode); drops get their own settling (drop_protocol)
  return quick ? Protocol{1000, 800, 10, 0.004} : Protocol{2000, 2000, 10, 0.004};
}

/// Settling of a drop: the slowest mode is the l = 2 shape oscillation, omega^2 = 8 sigma/(rho R^3)
/// (Rayleigh, sigma = 0.25 nominal). Damping at critical for it (gamma = 2 omega, per step
/// gamma dt) for 5/omega: the mode's amplitude falls to (1 + 5) e^-5 = 4 % of its start. Faster
/// modes (l = 4, the breathing mode) are overdamped and gone sooner.
Protocol drop_protocol(double R, bool quick) {
  const double omega = std::sqrt(8.0 * 0.25 / (39.2 * R * R * R));
  Protocol p = protocol(quick);
  p.damping = 2.0 * omega * 0.04;
  p.settle = static_cast<std::uint64_t>(std::ceil(5.0 / omega / 0.04 / 100.0)) * 100;
  return p;
}

std::string drop_scene(double R, const Protocol& p, double s_ff) {
  // the box's half side at 6 significant digits, as these scenes have always been written
  const double L = std::stod(fmt(R + 2.0));
  SceneText s;
  s.name = "yl-drop";
  s.domain(Vec3::Constant(-L), Vec3::Constant(L));
  s.set("s_ff", s_ff).set("viscosity", 0.1);
  s.settle = p.settle;
  s.damping = p.damping;
  s.steps = p.measure;
  s.particles = drop(Vec3::Zero(), R);
  return s.str();
}

std::string slab_scene(int cells_xy, int cells_z, const Protocol& p, double s_ff, const std::string& kernel) {
  const double a = fcc_cell(), Lxy = cells_xy * a, T = cells_z * a;
  SceneText s;
  s.name = "yl-slab";
  s.domain(Vec3(0.0, 0.0, -3.0), Vec3(Lxy, Lxy, T + 3.0), {true, true, false});
  s.set("s_ff", s_ff).set_string("kernel", kernel).set("viscosity", 0.1);
  s.settle = p.settle;
  s.damping = p.damping;
  s.steps = p.measure;
  s.particles = block(Vec3::Zero(), Vec3(Lxy, Lxy, T));
  return s.str();
}

struct DropResult {
  double R_nominal = 0, R_eq = 0, rho_bulk = 0;
  std::size_t n = 0;
  BlockMean P0, sigma;
  double kinetic_fraction = 0;  // max over samples of the kinetic part / P0
};

DropResult run_drop(const Context& ctx, double R, const Protocol& p, Table& series) {
  Run run = start_run(drop_scene(R, p, kSff), "young-laplace drop R=" + fmt(R), ctx);
  Simulation& sim = *run.sim;
  const double m = run.mass();
  DropResult d;
  d.R_nominal = R;
  d.n = run.sim->particles().count(Kind::fluid);
  std::vector<double> P, sig;
  double rho_sum = 0.0;
  std::size_t rho_n = 0;
  run_sampling(sim, p.every, [&](const Simulation& s) {
    const auto& ps = s.particles();
    const auto& f = s.forces();
    // centre: the fluid's centre of mass (open axes: no images); r_v = R_eq - h
    Vec3 c = Vec3::Zero();
    for (std::size_t i = 0; i < ps.size(); ++i) c += ps.x[i];
    c /= static_cast<double>(ps.size());
    // bulk density inside r_v of the nominal radius first, then R_eq from it
    double rs = 0.0, kin = 0.0;
    std::size_t rn = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if ((ps.x[i] - c).norm() < R - 1.0) {
        rs += ps.rho[i];
        ++rn;
      }
    const double rho_b = rs / static_cast<double>(std::max<std::size_t>(rn, 1));
    const double Req = equivalent_radius(d.n, m, rho_b);
    const double rv = Req - 1.0;
    const double P0 = virial_pressure(ps, f.virial, s.config().box, c, rv, m);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if ((ps.x[i] - c).norm() < rv) kin += m * ps.v[i].squaredNorm();
    kin /= 3.0 * (4.0 / 3.0 * std::numbers::pi * rv * rv * rv);
    d.kinetic_fraction = std::max(d.kinetic_fraction, std::abs(kin / P0));
    P.push_back(P0);
    sig.push_back(Req * P0 / 2.0);
    rho_sum += rho_b;
    ++rho_n;
    series.add({R, s.time(), P0, Req * P0 / 2.0, Req, s.observe().kinetic});
  });
  d.P0 = block_mean(P, kBlocks);
  d.sigma = block_mean(sig, kBlocks);
  d.rho_bulk = rho_sum / static_cast<double>(rho_n);
  d.R_eq = equivalent_radius(d.n, m, d.rho_bulk);
  ctx.say("  drop R = " + fmt(R) + ": N = " + std::to_string(d.n) + ", R_eq = " + fmt(d.R_eq) +
          ", P0 = " + fmt(d.P0.mean) + " +- " + fmt(d.P0.error) + ", sigma = " + fmt(d.sigma.mean));
  return d;
}

BlockMean run_slab(const Context& ctx, double s_ff, const Protocol& p, Table* series,
                   const std::string& kernel = "exact") {
  const int cxy = 8, cz = 12;  // 3.74 h x 3.74 h periodic, 5.6 h thick: a bulk region between two interfaces
  Run run = start_run(slab_scene(cxy, cz, p, s_ff, kernel), "young-laplace slab s_ff=" + fmt(s_ff), ctx);
  const double A = std::pow(cxy * fcc_cell(), 2);
  std::vector<double> sig, raw, aniso;
  run_sampling(*run.sim, p.every, [&](const Simulation& s) {
    const SlabStress v = slab_stress(s.particles(), s.forces().virial, run.mass(), A);
    sig.push_back(v.corrected);
    raw.push_back(v.raw);
    aniso.push_back(v.bulk_anisotropy);
    if (series) series->add({s_ff, s.time(), v.corrected, v.raw, v.bulk_anisotropy});
  });
  const auto b = block_mean(sig, kBlocks);
  ctx.say("  slab s_ff = " + fmt(s_ff) + ": sigma = " + fmt(b.mean) + " +- " + fmt(b.error) + " (uncorrected " +
          fmt(block_mean(raw, kBlocks).mean) + ", bulk P_N - P_T = " + fmt(block_mean(aniso, kBlocks).mean) + ")");
  return b;
}

}  // namespace

BlockMean slab_sigma(const Context& ctx, double s_ff, const std::string& kernel) {
  return run_slab(ctx, s_ff, protocol(ctx.quick), nullptr, kernel);
}

SigmaDrop young_laplace_drop(const Context& ctx, double R) {
  Table series{{"R", "t", "P0", "sigma", "R_eq", "kinetic"}, {}};
  const DropResult d = run_drop(ctx, R, drop_protocol(R, ctx.quick), series);
  return {d.sigma.mean, d.sigma.error, d.R_eq, d.n};
}

namespace {
/// |intercept| of the weighted line that the fit would put through y = f(x) at the same x and
/// errors: how far a neglected term f moves the fitted intercept.
double intercept_shift(const std::vector<double>& x, const std::vector<double>& err, double (*f)(double, double),
                       double scale) {
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = f(x[i], scale);
  return std::abs(fit_line(x, y, err).intercept);
}
}  // namespace

YoungLaplaceEvaluation evaluate_young_laplace(const std::vector<double>& R, const std::vector<double>& P0,
                                              const std::vector<double>& P0_err, double sigma_slab,
                                              double sigma_slab_err) {
  YoungLaplaceEvaluation e;
  const std::size_t n = R.size();
  std::vector<double> x(n), sig(n), sig_err(n), perr(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 1.0 / R[i];
    sig[i] = R[i] * P0[i] / 2.0;
    sig_err[i] = std::max(R[i] * P0_err[i] / 2.0, 1e-12);
    perr[i] = std::max(P0_err[i], 1e-12);
  }
  e.pressure_line = fit_line(x, P0, perr);
  e.sigma_line = fit_line(x, sig, sig_err);
  // The block errors are each drop's statistical error; drops cut from the lattice also differ in
  // their frozen-in structure, which scatters sigma_R beyond them. When the points scatter more than
  // their errors (chi^2 per degree of freedom > 1), the fit's errors are scaled by sqrt(chi^2/dof)
  // (the Birge ratio), so the gates below see the observed scatter.
  for (LineFit* f : {&e.pressure_line, &e.sigma_line})
    if (f->chi2_dof > 1.0) {
      const double b = std::sqrt(f->chi2_dof);
      f->intercept_error *= b;
      f->slope_error *= b;
      f->covariance *= f->chi2_dof;
    }
  e.sigma_inf = e.sigma_line.intercept;
  e.sigma_inf_err = e.sigma_line.intercept_error;
  // delta = -b / (2 a) from sigma_R = a + b x: var = (var_b / 4 + delta^2 var_a + delta cov) / a^2
  const double a = e.sigma_inf;
  e.tolman = -e.sigma_line.slope / (2.0 * a);
  const double var = (e.sigma_line.slope_error * e.sigma_line.slope_error / 4.0 +
                      e.tolman * e.tolman * e.sigma_inf_err * e.sigma_inf_err + e.tolman * e.sigma_line.covariance) /
                     (a * a);
  e.tolman_err = std::sqrt(std::max(var, 0.0));
  const double s = sigma_slab;
  // the allowances: what a curvature term of the stated size does to the fitted intercept
  const double curvature = intercept_shift(
      x, perr, [](double v, double k) { return 4.0 * k * v * v; }, s);
  const double second = intercept_shift(
      x, sig_err, [](double v, double k) { return k * v * v; }, s);
  e.checks.push_back(make_check(
      "Young-Laplace line ΔP(1/R) intercept [m/(h t^2)]", e.pressure_line.intercept, e.pressure_line.intercept_error,
      0.0, curvature + 3.0 * e.pressure_line.intercept_error, Relation::within,
      "ΔP = 2σ/R (1 - 2δ/R): the curvature term 4σδ/R^2 with |δ| <= h moves the intercept of the weighted line fitted "
      "at these radii by up to " +
          fmt(curvature) + " (σ from the slab); plus 3 standard errors of the intercept"));
  // each drop against the flat slab: sigma_R = sigma (1 - 2 delta / R) with |delta| <= h
  for (std::size_t i = 0; i < n; ++i)
    e.checks.push_back(make_check("σ_R at R_eq = " + fmt(R[i]) + " h against the slab's σ [m/t^2]", sig[i], sig_err[i],
                                  s, 2.0 * s / R[i] + 3.0 * std::hypot(sig_err[i], sigma_slab_err), Relation::within,
                                  "σ_R = σ (1 - 2δ/R) with |δ| <= h: within 2σh/R of the slab's σ, plus 3 combined "
                                  "standard errors"));
  // the extrapolation needs three radii or more (two always fit a line exactly)
  if (n >= 3)
    e.checks.push_back(make_check(
        "σ from drops, extrapolated to 1/R = 0, against the slab's σ [m/t^2]", e.sigma_inf, e.sigma_inf_err, s,
        3.0 * std::hypot(e.sigma_inf_err, sigma_slab_err) + second, Relation::within,
        "two independent routes to the flat-interface σ; 3 combined standard errors (Birge-scaled), plus what a "
        "neglected second-order term c (h/R)^2 with |c| <= σ does to the extrapolated intercept at these radii (" +
            fmt(second) + ")"));
  e.checks.push_back(make_check("|Tolman length δ| [h]", std::abs(e.tolman), e.tolman_err, 1.0, 3.0 * e.tolman_err,
                                Relation::at_most,
                                "the O(h/R) correction: the interface is about h wide (the kernel support), so the "
                                "surface of tension lies within h of the equimolar surface; plus 3 standard errors"));
  return e;
}

CaseResult run_young_laplace(const Context& ctx) {
  CaseResult r = start_case(ctx, "young-laplace");
  const Protocol p = protocol(ctx.quick);
  const std::vector<double> radii =
      ctx.quick ? std::vector<double>{2.5, 3.5} : std::vector<double>{2.5, 3.5, 4.5, 5.85};
  Table series{{"R", "time", "P0", "sigma_R", "R_eq", "E_kin"}, {}};
  std::vector<DropResult> drops;
  for (double R : radii) drops.push_back(run_drop(ctx, R, drop_protocol(R, ctx.quick), series));
  series.write(ctx, r, "young-laplace-series.csv", "virial pressure samples after settling, every 10 steps");

  Table slab_series{{"s_ff", "time", "sigma", "sigma_uncorrected", "bulk_anisotropy"}, {}};
  const BlockMean slab = run_slab(ctx, kSff, p, &slab_series);

  std::vector<double> Req, P0, P0e;
  Table drop_table{{"R", "N", "R_eq", "rho_bulk", "P0", "P0_err", "sigma_R", "sigma_R_err", "kinetic_fraction"}, {}};
  double kin_max = 0.0;
  for (const auto& d : drops) {
    Req.push_back(d.R_eq);
    P0.push_back(d.P0.mean);
    P0e.push_back(d.P0.error);
    kin_max = std::max(kin_max, d.kinetic_fraction);
    drop_table.add({d.R_nominal, static_cast<double>(d.n), d.R_eq, d.rho_bulk, d.P0.mean, d.P0.error,
                    d.R_eq * d.P0.mean / 2, d.R_eq * d.P0.error / 2, d.kinetic_fraction});
  }
  drop_table.write(ctx, r, "young-laplace-drops.csv", "one row per drop, block means of 8 blocks");
  auto e = evaluate_young_laplace(Req, P0, P0e, slab.mean, slab.error);
  r.checks = e.checks;
  r.checks.push_back(make_check("kinetic part of the virial pressure / P0 (largest sample)", kin_max, 0.0, 0.0, 0.01,
                                Relation::at_most,
                                "equilibrium after settling: residual motion must not carry more than 1 % of the "
                                "pressure that is measured"));

  // Calibration sweep sigma(s_ff) by the slab (full mode; the quick mode has the default s_ff only)
  std::vector<double> sff = ctx.quick ? std::vector<double>{kSff} : std::vector<double>{0.12, 0.15, 0.18, 0.21, 0.24};
  std::vector<double> sig, sige;
  for (double s : sff) {
    const BlockMean b = (s == kSff) ? slab : run_slab(ctx, s, p, &slab_series);
    sig.push_back(b.mean);
    sige.push_back(b.error);
  }
  slab_series.write(ctx, r, "young-laplace-slab-series.csv", "slab sigma samples after settling");
  Table calib{{"s_ff", "sigma", "sigma_err", "sigma_over_kb"}, {}};
  for (std::size_t k = 0; k < sff.size(); ++k) calib.add({sff[k], sig[k], sige[k], sig[k] / (1.46 * sff[k])});
  calib.write(ctx, r, "young-laplace-calibration.csv", "sigma(s_ff) from the flat slab; Kirkwood-Buff 1.46 s_ff");
  if (sff.size() > 1) {
    double worst = 1e300, worst_err = 0.0;
    for (std::size_t k = 0; k + 1 < sff.size(); ++k) {
      const double d = sig[k + 1] - sig[k];
      if (d < worst) {
        worst = d;
        worst_err = std::hypot(sige[k], sige[k + 1]);
      }
    }
    r.checks.push_back(make_check("smallest increase of σ between successive s_ff [m/t^2]", worst, worst_err, 0.0,
                                  3.0 * worst_err, Relation::at_least,
                                  "σ must grow with the cohesion strength; 3 combined standard errors"));
    double err = 0.0;
    const double s25 = inverse_interpolate(sff, sig, 0.25, sige, &err);
    r.reports.push_back({"s_ff giving the paper's σ = 0.25 (interpolated)", s25, err,
                         "model.md §6 expects 0.17-0.18 with the linear EOS"});
  }
  r.reports.push_back(
      {"σ slab at s_ff = " + fmt(kSff) + " [m/t^2]", slab.mean, slab.error, "flat interface, mechanical route"});
  r.reports.push_back({"σ slab / Kirkwood-Buff 1.46 s_ff", slab.mean / (1.46 * kSff), slab.error / (1.46 * kSff),
                       "the sharp-interface estimate assumes a step density profile; the SPH interface is about "
                       "h wide, which lowers the integral of the pair stress"});
  r.reports.push_back({"σ_inf from drops [m/t^2]", e.sigma_inf, e.sigma_inf_err, "intercept of σ_R against 1/R"});
  r.reports.push_back({"Tolman length δ [h]", e.tolman, e.tolman_err, "σ_R = σ_inf (1 - 2δ/R)"});
  r.reports.push_back({"slope of ΔP against 1/R / 2 [m/t^2]", e.pressure_line.slope / 2,
                       e.pressure_line.slope_error / 2,
                       "the Young-Laplace σ of a straight-line fit (includes the curvature correction)"});
  for (const auto& d : drops)
    r.reports.push_back({"σ_R = R_eq P0 / 2 at R = " + fmt(d.R_nominal) + " h", d.R_eq * d.P0.mean / 2,
                         d.R_eq * d.P0.error / 2, std::to_string(d.n) + " particles"});
  std::ostringstream note;
  note << "Protocol: drops of R = ";
  for (double R : radii) note << R << " ";
  note << "h cut from the fcc lattice (no gravity, open axes), damped settling at critical damping of the l = 2 shape "
          "mode for 5/omega (";
  for (double R : radii) note << drop_protocol(R, ctx.quick).settle << " ";
  note << "steps), then " << p.measure << " undamped steps sampled every " << p.every << "; statistical errors from "
       << kBlocks
       << " block means. Slab: 8 x 8 fcc cells periodic in x, y (3.74 h), 12 cells (5.6 h) thick, settled " +
              std::to_string(p.settle) +
              " steps at damping 0.004. "
              "Equilibrium is detected by the kinetic part of the virial pressure (check above).";
  r.notes.push_back(note.str());
  return r;
}

}  // namespace pfsph::verify
