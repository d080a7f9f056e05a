// The collect step of a sweep: every run's result.json into results.csv, the Podgorski fits per plate
// and wettability (fits.csv), the prewetted/dry speed ratios, the flow-regime map, and the Markdown
// report with its figures (tools/sliding_plot.py).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/calibration.hpp"
#include "io/csv.hpp"
#include "io/run_output.hpp"
#include "sliding/dimensionless.hpp"
#include "sliding/measure.hpp"
#include "sliding/sweep.hpp"

namespace pfsph::sliding {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}
std::string pm(double v, double u, int prec = 3) { return num(v, prec) + " ± " + num(u, 2); }

struct Row {
  const RunSpec* spec = nullptr;
  RunStatus status;
  json r;  ///< result.json (done runs)
  bool done() const { return status.state == RunStage::done; }
  double d(const char* k) const { return r.contains(k) && r[k].is_number() ? r[k].get<double>() : NAN; }
  std::string s(const char* k) const { return r.contains(k) && r[k].is_string() ? r[k].get<std::string>() : ""; }
  bool b(const char* k) const { return r.contains(k) && r[k].is_boolean() && r[k].get<bool>(); }
  std::string surface() const { return d("film") > 0.0 ? "prewetted" : "dry"; }
  /// kT of the run's noise (0: none; runs measured before it was recorded had none)
  double kT() const { return std::isfinite(d("kT")) ? d("kT") : 0.0; }
  /// what the fits and regimes group by: the surface and, with noise, the temperature (another fluid state)
  std::string plate() const { return kT() > 0.0 ? surface() + " T*=" + num(kT()) : surface(); }
  /// the prewetting film's mean thickness as generated (runs measured before it was recorded: its layers)
  double film_mean() const { return std::isfinite(d("film_mean")) ? d("film_mean") : d("film"); }
  /// a film check (a film alone on the plate, sliding/sweep.cpp film_only): no drop, not in the fits
  bool film_check() const { return spec->film_check || s("kind") == "film"; }
  bool drop() const { return done() && !film_check(); }
  /// in the Podgorski fit: steady, moving, and not a rivulet (the scaling assumes a rounded or
  /// cornered drop, as the paper's Fig. 4)
  std::string excluded() const {
    if (film_check()) return "film check";
    if (b("spans_cell")) return "spans the cell";
    if (b("pinned")) return "pinned";
    if (!b("steady")) return s("verdict");
    if (s("shape") == "rivulet") return "rivulet";
    if (!(d("u_Ca_stat") > 0.0)) return "no uncertainty";
    return "";
  }
};

const char* kColumns[] = {"R",
                          "alpha",
                          "mu",
                          "g",
                          "s_ff",
                          "ratio",
                          "theta",
                          "u_theta",
                          "film",
                          "film_mean",
                          "kT",
                          "verdict",
                          "steady",
                          "pinned",
                          "t_start",
                          "t_end",
                          "v",
                          "u_v",
                          "v_com",
                          "v_early",
                          "shape",
                          "aspect",
                          "rear_width",
                          "tail",
                          "left_fraction",
                          "left_volume",
                          "left_thickness",
                          "coverage",
                          "sigma",
                          "u_sigma",
                          "V",
                          "Ca",
                          "u_Ca",
                          "Bo",
                          "u_Bo",
                          "Bo_sin",
                          "u_Bo_sin",
                          "Re",
                          "u_Re",
                          "steps",
                          "seconds"};

/// A dry run has left a trailing film when more than 2 % of its fluid lies outside the drop: 26
/// particles of a 1289-particle drop, a patch of about 2.5 h^2 at one lattice layer, where a few
/// particles shed at the release (seen: up to 0.4 %) are not a film. A definition, not fitted.
constexpr double kFilmFraction = 0.02;

struct FitKey {
  std::string plate;
  double ratio;
  double mu;  ///< NAN: every viscosity
  bool operator<(const FitKey& o) const {
    if (plate != o.plate) return plate < o.plate;
    if (std::abs(ratio - o.ratio) > 1e-9) return ratio < o.ratio;
    const double a = std::isnan(mu) ? -1.0 : mu, b = std::isnan(o.mu) ? -1.0 : o.mu;
    return a < b - 1e-12;
  }
};
struct FitOut {
  LineFit fit;
  std::vector<const Row*> rows;  ///< the fitted runs, in the fit's order
  std::string problem;
  std::size_t used = 0, excluded = 0;
  double theta = NAN, u_theta = NAN;
  double u_sigma_rel = 0.0;  ///< sigma's relative uncertainty: Delta_theta scales with 1/sigma
  double u_dtheta() const { return std::hypot(fit.u_intercept, fit.intercept * u_sigma_rel); }
};

}  // namespace

SweepSummary collect(const SweepSpec& s, const fs::path& out, const std::string& command, const fs::path& plot_script,
                     std::ostream& log) {
  check_run_folders(s, out);  // results of runs made by other settings are never collected
  SweepSummary sum;
  std::vector<Row> rows;
  for (const auto& r : s.runs) {
    Row row;
    row.spec = &r;
    row.status = read_status(out, r);
    ++sum.total;
    switch (row.status.state) {
      case RunStage::done: {
        ++sum.done;
        std::ifstream in(out / "runs" / r.id / "result.json");
        try {
          row.r = json::parse(in);
          // theta from the calibration table as shipped now: the fits and regimes then quote the angles of
          // the report's own data/contact-angle-calibration.csv (result.json keeps the value of the table the
          // run was measured with, here theta_measured); nothing else measured depends on it
          if (row.r.value("kind", std::string()) != "film" && row.r.contains("ratio") && row.r["ratio"].is_number()) {
            try {
              const auto th = io::angle_for_ratio(io::angle_calibration(), row.r.at("ratio").get<double>());
              if (row.r.contains("theta")) row.r["theta_measured"] = row.r["theta"];
              row.r["theta"] = th.theta;
              row.r["u_theta"] = th.u;
            } catch (const std::invalid_argument&) {  // outside the table: keep what the run recorded
            }
          }
        } catch (const std::exception& e) {
          row.status = {RunStage::failed, std::string("result.json unreadable: ") + e.what()};
          --sum.done;
          ++sum.failed;
          sum.failures.push_back(r.id + ": " + row.status.message);
        }
        break;
      }
      case RunStage::failed:
        ++sum.failed;
        sum.failures.push_back(r.id + ": " + row.status.message);
        break;
      case RunStage::interrupted:
        ++sum.interrupted;
        break;
      case RunStage::running:
        ++sum.running;
        break;
      default:
        ++sum.pending;
    }
    rows.push_back(std::move(row));
  }
  fs::create_directories(out);
  io::write_atomically(out / "results.csv", [&](std::ostream& o) {
    o << "id,group,status,excluded";
    for (const char* c : kColumns) o << ',' << c;
    o << "\n" << std::setprecision(10);
    for (const auto& row : rows) {
      o << io::csv_field(row.spec->id) << ',' << io::csv_field(row.spec->group) << ',' << to_string(row.status.state)
        << ',' << (row.done() ? io::csv_field(row.excluded()) : "");
      for (const char* c : kColumns) {
        o << ',';
        if (!row.done() || !row.r.contains(c)) continue;
        const auto& v = row.r[c];
        if (v.is_string())
          o << io::csv_field(v.get<std::string>());
        else if (v.is_boolean())
          o << (v.get<bool>() ? 1 : 0);
        else if (v.is_number())
          o << v.get<double>();
      }
      o << "\n";
    }
  });

  // Podgorski fits: per plate and wettability over every viscosity, and per viscosity
  std::map<FitKey, std::vector<const Row*>> members;
  for (const auto& row : rows) {
    if (!row.drop()) continue;
    members[{row.plate(), row.d("ratio"), NAN}].push_back(&row);
    members[{row.plate(), row.d("ratio"), row.d("mu")}].push_back(&row);
  }
  std::map<FitKey, FitOut> fits;
  for (const auto& [key, list] : members) {
    FitOut f;
    std::vector<double> x, y, u;
    for (const Row* r : list) {
      f.theta = r->d("theta");
      f.u_theta = r->d("u_theta");
      if (!r->excluded().empty()) {
        ++f.excluded;
        continue;
      }
      f.rows.push_back(r);
      x.push_back(r->d("Bo_sin"));
      y.push_back(r->d("Ca"));
      u.push_back(r->d("u_Ca_stat"));
      f.u_sigma_rel = r->d("u_sigma") / r->d("sigma");
    }
    f.used = x.size();
    try {
      f.fit = fit_line(x, y, u);
    } catch (const std::exception& e) {
      f.problem = e.what();
    }
    fits[key] = f;
  }
  io::write_atomically(out / "fits.csv", [&](std::ostream& o) {
    o << "plate,ratio,theta,u_theta,mu,used,excluded,gamma,u_gamma,dtheta,u_dtheta,r2,chi2_dof,threshold,problem\n"
      << std::setprecision(8);
    for (const auto& [k, f] : fits) {
      o << k.plate << ',' << k.ratio << ',' << f.theta << ',' << f.u_theta << ',';
      if (std::isnan(k.mu))
        o << "all";
      else
        o << k.mu;
      o << ',' << f.used << ',' << f.excluded << ',';
      if (f.problem.empty())
        o << f.fit.slope << ',' << f.fit.u_slope << ',' << -f.fit.intercept << ',' << f.u_dtheta() << ',' << f.fit.r2
          << ',' << f.fit.chi2_dof << ',' << -f.fit.intercept / f.fit.slope << ',';
      else
        o << ",,,,,,," << '"' << f.problem << '"';
      o << "\n";
    }
  });

  io::write_atomically(out / "residuals.csv", [&](std::ostream& o) {
    o << "plate,ratio,mu,id,Bo_sin,Ca,u_Ca_stat,fit,residual\n" << std::setprecision(8);
    for (const auto& [k, f] : fits) {
      if (!f.problem.empty()) continue;
      for (std::size_t i = 0; i < f.rows.size(); ++i) {
        const Row* r = f.rows[i];
        o << k.plate << ',' << k.ratio << ',';
        if (std::isnan(k.mu))
          o << "all";
        else
          o << k.mu;
        o << ',' << r->spec->id << ',' << r->d("Bo_sin") << ',' << r->d("Ca") << ',' << r->d("u_Ca_stat") << ','
          << r->d("Ca") - f.fit.residuals[i] << ',' << f.fit.residuals[i] << "\n";
      }
    }
  });

  // prewetted / dry speed ratios at equal R, alpha, mu and wettability
  struct Pair {
    const Row *dry, *wet;
    double ratio, u;
    bool steady;  ///< both runs steady (else: both moved downhill, one or both without a steady interval)
  };
  std::vector<Pair> pairs;
  for (const auto& w : rows) {
    // both must be drops that moved downhill; steady or not is kept with the pair
    if (!w.drop() || w.surface() != "prewetted" || w.b("pinned") || w.b("spans_cell") || !(w.d("v") > 0.0)) continue;
    for (const auto& d : rows) {
      if (!d.drop() || d.surface() != "dry" || d.kT() != w.kT()) continue;
      // a wet group names the dry group it is compared with (sweep file: compare_with); else any dry run
      if (!w.spec->compare_with.empty() && d.spec->group != w.spec->compare_with) continue;
      if (std::abs(d.d("R") - w.d("R")) > 1e-9 || std::abs(d.d("alpha") - w.d("alpha")) > 1e-9 ||
          std::abs(d.d("mu") - w.d("mu")) > 1e-12 || std::abs(d.d("ratio") - w.d("ratio")) > 1e-9)
        continue;
      if (d.b("pinned") || d.b("spans_cell") || !(d.d("v") > 0.0)) continue;
      const double q = w.d("v") / d.d("v");
      pairs.push_back(
          {&d, &w, q, q * std::hypot(w.d("u_v") / w.d("v"), d.d("u_v") / d.d("v")), d.b("steady") && w.b("steady")});
    }
  }
  io::write_atomically(out / "prewetted-ratio.csv", [&](std::ostream& o) {
    o << "dry,prewetted,R,alpha,mu,ratio_ssf,v_dry,u_v_dry,v_wet,u_v_wet,speed_ratio,u_speed_ratio,both_steady\n"
      << std::setprecision(8);
    for (const auto& p : pairs)
      o << p.dry->spec->id << ',' << p.wet->spec->id << ',' << p.dry->d("R") << ',' << p.dry->d("alpha") << ','
        << p.dry->d("mu") << ',' << p.dry->d("ratio") << ',' << p.dry->d("v") << ',' << p.dry->d("u_v") << ','
        << p.wet->d("v") << ',' << p.wet->d("u_v") << ',' << p.ratio << ',' << p.u << ',' << (p.steady ? 1 : 0) << "\n";
  });

  // flow-regime map: per plate and wettability, the largest Re and the regime seen there
  struct Regime {
    double re_max = -1.0, u_re = 0.0, theta = NAN, left_max = 0.0;
    std::string shape_at_max, id_at_max;
    std::map<std::string, int> shapes;
    int pinned = 0, runs = 0;
  };
  std::map<std::pair<std::string, double>, Regime> regimes;
  for (const auto& row : rows) {
    if (!row.drop()) continue;
    auto& g = regimes[{row.plate(), row.d("ratio")}];
    ++g.runs;
    g.theta = row.d("theta");
    if (row.b("pinned")) {
      ++g.pinned;
      continue;
    }
    ++g.shapes[row.s("shape")];
    if (row.surface() == "dry") g.left_max = std::max(g.left_max, row.d("left_fraction"));
    if (row.d("Re") > g.re_max) {
      g.re_max = row.d("Re");
      g.u_re = row.d("u_Re");
      g.shape_at_max = row.s("shape");
      g.id_at_max = row.spec->id;
    }
  }
  const auto regime_label = [](const Regime& g) {
    if (g.re_max < 0.0) return std::string("pinned");
    std::string l = g.shape_at_max;
    if (g.left_max > kFilmFraction) l += " + trailing film";  // no comma: the label is a CSV field
    return l;
  };
  io::write_atomically(out / "regimes.csv", [&](std::ostream& o) {
    o << "plate,ratio,theta,runs,pinned,re_max,u_re_max,regime,at,left_fraction_max\n" << std::setprecision(8);
    for (const auto& [k, g] : regimes)
      o << k.first << ',' << k.second << ',' << g.theta << ',' << g.runs << ',' << g.pinned << ','
        << (g.re_max >= 0 ? g.re_max : 0.0) << ',' << g.u_re << ',' << regime_label(g) << ',' << g.id_at_max << ','
        << g.left_max << "\n";
  });

  log << "sweep " << s.name << ": " << sum.done << " of " << sum.total << " runs done, " << sum.failed << " failed, "
      << sum.interrupted << " interrupted, " << sum.running << " running (or killed), " << sum.pending
      << " pending; results in " << (out / "results.csv").string() << "\n";
  for (const auto& f : sum.failures) log << "  failed: " << f << "\n";
  if (s.report.empty()) return sum;

  // ---- the report ----
  const fs::path assets = s.report.parent_path() / s.report.stem();
  fs::create_directories(assets);
  bool plotted = false;
  if (!plot_script.empty()) {
    const std::string cmd = "/usr/bin/python3 '" + plot_script.string() + "' '" + out.string() + "' '" +
                            assets.string() + "' > '" + (out / "plot.log").string() + "' 2>&1";
    plotted = std::system(cmd.c_str()) == 0;
    if (!plotted) log << "warning: the plots failed (see " << (out / "plot.log").string() << ")\n";
  }
  double seconds = 0.0, steps = 0.0;
  std::string first, last;  // UTC ISO times compare as strings
  bool span_known = true;   // runs made before the times were recorded have none
  for (const auto& row : rows)
    if (row.done()) {
      seconds += row.d("seconds");
      steps += row.d("steps");
      const std::string a = row.s("started"), b = row.s("finished");
      if (a.empty() || b.empty()) span_known = false;
      if (!a.empty() && (first.empty() || a < first)) first = a;
      if (!b.empty() && (last.empty() || b > last)) last = b;
    }
  const std::string rel = s.report.stem().string() + "/";
  std::ostringstream m;
  m << "# Sliding drops on dry and prewetted plates\n\n"
    << "Generated by `" << command << "` from the runs in `" << out.string()
    << "`; do not edit by hand. The paper's section V: drops sliding down an inclined plate, the Podgorski scaling "
       "Ca = γ Bo sin α − Δθ (eq. 13), trailing films, prewetted plates, flow regimes.\n\n"
    << "Sweep `" << s.file.filename().string() << "`: " << s.description << "\n\n"
    << "Reproduce: `build/release/pfsph sweep " << s.file.lexically_normal().string()
    << "` runs every run that is not done (resumable) and then writes this file; `--collect` only writes it; "
       "`--manifest` lists the runs for GNU Parallel or a Slurm array (sweeps/README.md).\n\n"
    << "**Size and cost:** " << sum.done << " of " << sum.total << " runs done (" << sum.failed << " failed, "
    << sum.interrupted + sum.pending << " not run), " << num(steps, 6) << " steps in " << num(seconds / 60.0, 3)
    << " min of run time (the sum of the runs' wall times, across interruptions)";
  if (span_known && !first.empty() && !last.empty())
    m << "; the runs started at " << first << " and the last finished at " << last
      << " (the wall-clock span, gaps between batches included)";
  std::set<std::string> measured_by;
  for (const auto& row : rows)
    if (row.done()) measured_by.insert(row.s("measured_by"));
  std::string by;
  for (const auto& v : measured_by) by += (by.empty() ? "" : ", ") + v;
  m << ". Provenance per run in `runs/ID/run.toml`; measured by " << by << "; collected by " << io::build_version()
    << ".\n\n";
  if (!s.notes.empty()) m << "## What the runs showed\n\n" << s.notes << "\n\n";
  m << "## How a run is measured\n\n"
       "- **Protocol.** The drop is settled on the level plate (damped steps), then the plate is tilted to α in one "
       "step and the drop is released. Gravity turns with the plate (model.md §8); x is downhill and periodic, so a "
       "long slide fits in a small cell.\n"
       "- **First lap only.** The run ends when the drop's front comes within 1 h (the interaction range) of where "
       "its rear was at the release, one periodic length on: a drop never runs over its own trailing film, so a dry "
       "plate stays dry ahead of it.\n"
       "- **Drop body and front.** The body is the fluid higher than 0.5 h above the plate (above the film on a "
       "prewetted plate), taken by minimum image about its own centre; the front is its largest downhill "
       "coordinate, sampled every `output.series_every` steps (`runs/ID/track.csv`).\n"
       "- **Steady interval.** For starts on a grid of 1/20 of the record, a quadratic is fitted to the body's "
       "centre from there to the end (the front is one particle and noisy at the lattice scale); the first start "
       "from which the velocity change across the interval, plus twice its fit error, is below 10 % of the "
       "velocity, and the front keeps pace with the centre to 10 % (plus twice its slope error: the shape is "
       "steady too), with at least a quarter of the record left, begins the steady interval. The velocity is a "
       "straight-line fit of the front over it (the paper's Δx/Δt); its uncertainty combines the spread of four block "
       "slopes with half the front-centre velocity difference (a shape still changing). A drop whose centre moved "
       "less than 0.05 h over the second half of the record is **pinned**; one without a steady interval is "
       "**accelerating**, or **not sliding** when its velocity there is not downhill; one whose body still "
       "shrinks by more than 10 % across the second half of the steady interval (without one, of the record's "
       "last quarter) is "
       "**spreading** (into a film of its own, or into the prewetting film). None of these enters the fit or a "
       "speed ratio. A drop that merges with the prewetting film and then slides as a lower bump of constant "
       "size is not spreading.\n"
       "- **Shape class** (final state): **rivulet** when the footprint is at least twice as long as wide; else "
       "**cornered** when its width a quarter of its length from the rear is below 0.7 of its largest width (an "
       "elliptic footprint has 0.87 there, a triangular rear 0.5); else **rounded**. Rivulets are excluded from the "
       "fit, as in the paper. A drop whose footprint reaches across the periodic cell (to within 0.5 h of its "
       "period) touches its own image: it **spans the cell**, a band whose shape and speed are the cell's, and is "
       "excluded too.\n"
       "- **Trailing film**: the fluid outside the drop (the body and its rim, fluid within 1 h of the body) at the "
       "end: its volume N m/ρ, its fraction of the fluid, its mean thickness over the 0.5 h columns it covers.\n"
       "- **Dimensionless groups** (eq. 8, 12, 14): Ca = μv/σ, Bo = ρgV^{2/3}/σ, Re = ρvV^{1/3}/μ with σ(s_ff) "
       "from `data/surface-tension-calibration.csv` (the slab of `pfsph verify young-laplace`; its uncertainty "
       "includes the slab-against-drops difference, 4.7 %) and θ(s_sf/s_ff) from "
       "`data/contact-angle-calibration.csv` as shipped when the report is collected (`theta_measured` in "
       "result.json: the table's value when the run was measured; θ enters no other measurement); ρ is the body's "
       "median density, V the drop's particles over ρ (its "
       "uncertainty |ρ − ρ0|/ρ). Uncertainties are propagated to first order.\n"
       "- **Fit** (GSL `gsl_fit_wlinear`): Ca against Bo sin α, per plate and wettability over every viscosity "
       "(the law has no viscosity in it) and per viscosity. Weights 1/u², u the velocity's part of u_Ca only: "
       "σ's uncertainty is one number for every run (one s_ff) and scales Ca and Bo alike, so γ does not depend "
       "on it and Δθ scales with 1/σ; it is added to Δθ's error. Parameter errors are scaled by √(χ²/dof) when "
       "that is above 1.\n\n";

  m << "## Podgorski fits\n\n";
  if (plotted) m << "![Ca against Bo sin α](" << rel << "ca-bo.png)\n\n";
  m << "| plate | s_sf/s_ff | θ (°) | μ | runs fitted | excluded | γ | Δθ | R² | χ²/dof | threshold Bo sin α = Δθ/γ |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, f] : fits) {
    m << "| " << k.plate << " | " << num(k.ratio) << " | " << pm(f.theta, f.u_theta, 3) << " | "
      << (std::isnan(k.mu) ? std::string("all") : num(k.mu)) << " | " << f.used << " | " << f.excluded << " | ";
    if (f.problem.empty())
      m << pm(f.fit.slope, f.fit.u_slope) << " | " << pm(-f.fit.intercept, f.u_dtheta()) << " | " << num(f.fit.r2, 3)
        << " | " << num(f.fit.chi2_dof, 3) << " | " << num(-f.fit.intercept / f.fit.slope) << " |\n";
    else
      m << "not fitted: " << f.problem << " | | | | |\n";
  }
  m << "\nResiduals of every fitted run: `residuals.csv` (Ca, the fit, the residual); `fits.csv` has the parameters, "
       "`results.csv` every run's Ca, Bo sin α and why it was excluded.\n\n";

  m << "## Prewetted against dry plates\n\n";
  if (pairs.empty()) {
    m << "No prewetted run that moved downhill has a dry partner (same R, α, μ, wettability and T*, in the group its "
         "group names by compare_with) that did.\n\n";
  } else {
    m << "Pairs of runs at the same R, α, μ, wettability and temperature (a prewetted group that names a dry group "
         "by compare_with is paired with that group's runs only) in which both drops moved downhill. A velocity "
         "without a steady interval is the front's over the last quarter of the record (verdict in brackets): "
         "such a ratio compares speeds at the same time after the release, not terminal speeds.\n\n"
      << "| prewetted group | T* | film (h) | R | α | μ | s_sf/s_ff | v dry (h/t) | v prewetted (h/t) | ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
    // the summary per prewetted group: a film thickness and a temperature (another fluid state) each
    std::map<std::string, std::vector<const Pair*>> by_group;
    for (const auto& p : pairs) {
      by_group[p.wet->spec->group].push_back(&p);
      m << "| " << p.wet->spec->group << " | " << num(p.wet->kT()) << " | " << num(p.wet->film_mean()) << " | "
        << num(p.dry->d("R")) << " | " << num(p.dry->d("alpha")) << " | " << num(p.dry->d("mu")) << " | "
        << num(p.dry->d("ratio")) << " | " << pm(p.dry->d("v"), p.dry->d("u_v")) << " (" << p.dry->s("verdict")
        << ") | " << pm(p.wet->d("v"), p.wet->d("u_v")) << " (" << p.wet->s("verdict") << ") | " << pm(p.ratio, p.u)
        << " |\n";
    }
    m << "\n";
    for (const auto& [group, list] : by_group) {
      double sw = 0.0, swq = 0.0, lo = 1e300, hi = 0.0;
      std::size_t significant = 0, steady = 0;
      for (const Pair* p : list) {
        lo = std::min(lo, p->ratio);
        hi = std::max(hi, p->ratio);
        if (p->u > 0.0) {
          sw += 1.0 / (p->u * p->u);
          swq += p->ratio / (p->u * p->u);
        }
        if (std::abs(p->ratio - 1.0) > 2.0 * p->u) ++significant;
        if (p->steady) ++steady;
      }
      m << "Group " << group << " (T* = " << num(list.front()->wet->kT()) << ", film "
        << num(list.front()->wet->film_mean()) << " h): speed ratios " << num(lo) << "–" << num(hi) << " over "
        << list.size() << " pairs (" << steady << " with both runs steady)";
      if (sw > 0.0) m << "; weighted mean " << pm(swq / sw, 1.0 / std::sqrt(sw));
      m << "; " << significant
        << " of them differ from 1 by more than 2 standard uncertainties (the paper: up to about 3).\n\n";
    }
  }
  {
    // drops that did not survive on the film: absorbed (no body left), by group
    std::map<std::string, std::vector<const Row*>> absorbed;
    for (const auto& row : rows)
      if (row.drop() && row.s("verdict") == "absorbed") absorbed[row.spec->group].push_back(&row);
    for (const auto& [g, list] : absorbed) {
      m << "Absorbed (the drop spread into the film until fewer than " << kMinBody
        << " particles stood above the cut; no speed): group " << g << ", " << list.size() << " run(s):";
      for (const Row* r : list) {
        const double after = r->d("absorbed_after_release");
        m << " " << r->spec->id << " at "
          << (after >= 0.0 ? num(after) + " t after the release"
                           : std::string("t = ") + num(r->d("absorbed_time")) + " (while settling)")
          << ", its fluid then a film of " << num(r->d("mean_end")) << " h (holes " << num(r->d("holes_end")) << ");";
      }
      m << "\n\n";
    }
  }
  {
    // the prewetting films (per prewetted group) against the trailing films the dry runs left behind (per
    // dry plate: a temperature each)
    std::map<std::string, std::pair<double, double>> films;  // group -> (mean thickness, lattice layers' top)
    struct Left {
      double lo = INFINITY, hi = 0.0;
      std::size_t n = 0;
    };
    std::map<std::string, Left> left;
    for (const auto& row : rows) {
      if (!row.drop()) continue;
      if (row.surface() == "prewetted") films[row.spec->group] = {row.film_mean(), row.d("film")};
      if (row.surface() == "dry" && row.d("left_fraction") > kFilmFraction) {
        auto& l = left[row.plate()];
        l.lo = std::min(l.lo, row.d("left_thickness"));
        l.hi = std::max(l.hi, row.d("left_thickness"));
        ++l.n;
      }
    }
    if (!films.empty()) {
      m << "Film thickness (the prewetting film's mean, its volume at n0 over the plate):";
      for (const auto& [g, f] : films)
        m << " " << g << " " << num(f.first) << " h"
          << (std::abs(f.first - f.second) < 1e-3
                  ? " (whole lattice layers)"
                  : " (fill = volume; its lattice layers reach " + num(f.second) + " h)")
          << ";";
      m << (left.empty() ? " no dry run left a trailing film to compare with."
                         : " the trailing films of the dry runs that left one (more than " + num(100 * kFilmFraction) +
                               " % of their fluid), averaged over the columns they cover:");
      for (const auto& [plate, l] : left)
        m << " " << plate << " " << num(l.lo) << "–" << num(l.hi) << " h (" << l.n << " runs);";
      m << " film stability: `coverage` in results.csv, the fraction of the plate's 0.5 h columns still wet at the "
           "end, and the film checks below.\n\n";
    }
  }

  {
    std::vector<const Row*> films;
    for (const auto& row : rows)
      if (row.done() && row.film_check()) films.push_back(&row);
    if (!films.empty()) {
      m << "## Film checks\n\n"
           "The prewetting film alone on the plate, run as the prewetted runs are (settled level, then tilted to α) "
           "for as many steps: the film the drops are placed on is checked to stay a film. Columns of about 1 h "
           "across; a **hole** holds less than a quarter of the mean thickness, a **bead** more than three times "
           "it; the film is **stable** when at most 5 % of its columns are holes and none is a bead (definitions, "
           "sliding/measure.hpp).\n\n"
        << "| run | s_sf/s_ff | α | mean thickness (h) | columns | holes start → end | spread start → end | "
           "thickest column / mean, end | highest particle (h) | steps | verdict |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const Row* f : films)
        m << "| " << f->spec->id << " | " << num(f->d("ratio")) << " | " << num(f->d("alpha")) << " | "
          << num(f->d("film_mean")) << " | " << num(f->d("columns")) << " | " << num(f->d("holes_start")) << " → "
          << num(f->d("holes_end")) << " | " << num(f->d("spread_start")) << " → " << num(f->d("spread_end")) << " | "
          << num(f->d("thickest_end")) << " | " << num(f->d("top_end")) << " | " << num(f->d("steps"), 6) << " | "
          << f->s("verdict") << " |\n";
      m << "\n";
    }
  }

  m << "## Flow regimes\n\n"
    << "Per plate and wettability: the largest Re of the runs that moved, the shape class of that run, and "
       "\"trailing film\" when a dry run there left more than "
    << num(100 * kFilmFraction)
    << " % of its fluid behind (26 particles of this drop, a patch of about 2.5 h² at one layer; a few particles "
       "shed at the release are not a film).\n\n";
  if (plotted) m << "![Maximum Re per wettability](" << rel << "regimes.png)\n\n";
  m << "| plate | s_sf/s_ff | θ (°) | runs | pinned | max Re | regime at max Re | largest trailing-film fraction | run "
       "|\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, g] : regimes) {
    m << "| " << k.first << " | " << num(k.second) << " | " << num(g.theta) << " | " << g.runs << " | " << g.pinned
      << " | " << (g.re_max >= 0 ? pm(g.re_max, g.u_re) : std::string("-")) << " | " << regime_label(g) << " | "
      << (k.first.rfind("dry", 0) == 0 ? num(g.left_max) : std::string("-")) << " | " << g.id_at_max << " |\n";
  }
  m << "\n";
  if (plotted) m << "## Trailing films\n\n![Final states for increasing s_sf](" << rel << "films.png)\n\n";

  m << "## Every run\n\n| run | status | verdict | v (h/t) | shape | aspect | film left | Ca | Bo sin α | Re | "
       "excluded |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    if (row.film_check()) continue;  // in the film checks' table
    m << "| " << row.spec->id << " | " << to_string(row.status.state) << " | ";
    if (row.done())
      m << row.s("verdict") << " | " << pm(row.d("v"), row.d("u_v")) << " | " << row.s("shape") << " | "
        << num(row.d("aspect")) << " | " << num(row.d("left_fraction")) << " | " << pm(row.d("Ca"), row.d("u_Ca"))
        << " | " << num(row.d("Bo_sin")) << " | " << num(row.d("Re")) << " | " << row.excluded() << " |\n";
    else
      m << row.status.message << " | | | | | | | | |\n";
  }
  io::write_atomically(s.report, [&](std::ostream& o) { o << m.str(); });
  log << "report written to " << s.report.string() << "\n";
  return sum;
}

}  // namespace pfsph::sliding
