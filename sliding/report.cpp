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
#include "io/run_output.hpp"
#include "sliding/dimensionless.hpp"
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
  std::string plate() const { return d("film") > 0.0 ? "prewetted" : "dry"; }
  /// in the Podgorski fit: steady, moving, and not a rivulet (the scaling assumes a rounded or
  /// cornered drop, as the paper's Fig. 4)
  std::string excluded() const {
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
      o << row.spec->id << ',' << row.spec->group << ',' << to_string(row.status.state) << ','
        << (row.done() ? row.excluded() : "");
      for (const char* c : kColumns) {
        o << ',';
        if (!row.done() || !row.r.contains(c)) continue;
        const auto& v = row.r[c];
        if (v.is_string())
          o << v.get<std::string>();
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
    if (!row.done()) continue;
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
    if (!w.done() || w.plate() != "prewetted" || w.b("pinned") || w.b("spans_cell") || !(w.d("v") > 0.0)) continue;
    for (const auto& d : rows) {
      if (!d.done() || d.plate() != "dry") continue;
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
    if (!row.done()) continue;
    auto& g = regimes[{row.plate(), row.d("ratio")}];
    ++g.runs;
    g.theta = row.d("theta");
    if (row.b("pinned")) {
      ++g.pinned;
      continue;
    }
    ++g.shapes[row.s("shape")];
    if (row.plate() == "dry") g.left_max = std::max(g.left_max, row.d("left_fraction"));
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
       "`data/contact-angle-calibration.csv`; ρ is the body's median density, V the drop's particles over ρ (its "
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
    m << "No prewetted run that moved downhill has a dry partner (same R, α, μ, wettability) that did.\n\n";
  } else {
    double lo = 1e300, hi = 0.0;
    m << "Pairs of runs at the same R, α, μ and wettability in which both drops moved downhill. A velocity "
         "without a steady interval is the front's over the last quarter of the record (verdict in brackets): "
         "such a ratio compares speeds at the same time after the release, not terminal speeds.\n\n"
      << "| R | α | μ | s_sf/s_ff | v dry (h/t) | v prewetted (h/t) | ratio |\n|---|---|---|---|---|---|---|\n";
    for (const auto& p : pairs) {
      lo = std::min(lo, p.ratio);
      hi = std::max(hi, p.ratio);
      m << "| " << num(p.dry->d("R")) << " | " << num(p.dry->d("alpha")) << " | " << num(p.dry->d("mu")) << " | "
        << num(p.dry->d("ratio")) << " | " << pm(p.dry->d("v"), p.dry->d("u_v")) << " (" << p.dry->s("verdict")
        << ") | " << pm(p.wet->d("v"), p.wet->d("u_v")) << " (" << p.wet->s("verdict") << ") | " << pm(p.ratio, p.u)
        << " |\n";
    }
    double sw = 0.0, swq = 0.0;
    std::size_t significant = 0, steady = 0;
    for (const auto& p : pairs) {
      if (p.u > 0.0) {
        sw += 1.0 / (p.u * p.u);
        swq += p.ratio / (p.u * p.u);
      }
      if (std::abs(p.ratio - 1.0) > 2.0 * p.u) ++significant;
      if (p.steady) ++steady;
    }
    m << "\nSpeed ratios " << num(lo) << "–" << num(hi) << " over " << pairs.size() << " pairs (" << steady
      << " with both runs steady)";
    if (sw > 0.0) m << "; weighted mean " << pm(swq / sw, 1.0 / std::sqrt(sw));
    m << "; " << significant
      << " of them differ from 1 by more than 2 standard uncertainties (the paper: up to about 3).\n\n";
  }
  {
    // the prewetting film against the trailing films the dry runs left behind
    double film = NAN, tmin = INFINITY, tmax = 0.0;
    std::size_t nf = 0;
    for (const auto& row : rows) {
      if (!row.done()) continue;
      if (row.plate() == "prewetted") film = row.d("film");
      if (row.plate() == "dry" && row.d("left_fraction") > kFilmFraction) {
        tmin = std::min(tmin, row.d("left_thickness"));
        tmax = std::max(tmax, row.d("left_thickness"));
        ++nf;
      }
    }
    if (std::isfinite(film)) {
      m << "Film thickness: the prewetting film is " << num(film)
        << " h (whole lattice layers of the film generator). ";
      if (nf)
        m << "The trailing films of the " << nf << " dry runs that left one (more than " << num(100 * kFilmFraction)
          << " % of their fluid) average " << num(tmin) << "–" << num(tmax) << " h over the columns they cover. ";
      else
        m << "No dry run left a trailing film to compare with. ";
      m << "Film stability: `coverage` in results.csv, the fraction of the plate's 0.5 h columns still wet at the "
           "end.\n\n";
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
      << (k.first == "dry" ? num(g.left_max) : std::string("-")) << " | " << g.id_at_max << " |\n";
  }
  m << "\n";
  if (plotted) m << "## Trailing films\n\n![Final states for increasing s_sf](" << rel << "films.png)\n\n";

  m << "## Every run\n\n| run | status | verdict | v (h/t) | shape | aspect | film left | Ca | Bo sin α | Re | "
       "excluded |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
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
