#include "sliding/sweep.hpp"

#include <toml.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "core/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration.hpp"
#include "io/film.hpp"
#include "io/input_file.hpp"
#include "io/run_folder.hpp"
#include "io/run_output.hpp"
#include "io/scene.hpp"
#include "io/scene_diff.hpp"
#include "runs/run.hpp"
#include "sliding/dimensionless.hpp"
#include "sliding/measure.hpp"

namespace pfsph::sliding {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

[[noreturn]] void bad(const fs::path& file, const std::string& key, const std::string& msg) {
  throw std::invalid_argument(file.string() + ": " + key + ": " + msg);
}

std::string num17(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  if (s.str().find_first_of(".eE") == std::string::npos) s << ".0";
  return s.str();
}

/// A TOML scalar as --set text (integers stay integers, floats round-trip, strings quoted).
std::string value_text(const toml::value& v, const fs::path& file, const std::string& key) {
  std::ostringstream s;
  switch (v.type()) {
    case toml::value_t::integer:
      s << v.as_integer();
      break;
    case toml::value_t::floating:
      s << num17(v.as_floating());
      break;
    case toml::value_t::boolean:
      s << (v.as_boolean() ? "true" : "false");
      break;
    case toml::value_t::string:
      s << io::toml_string(v.as_string().str);  // a newline or a control character reads back as itself
      break;
    default:
      bad(file, key, "axis values must be numbers, booleans or strings");
  }
  return s.str();
}

/// Short label of a value for run ids: numbers as %g, strings without quotes, '/' and ' ' replaced.
std::string label_text(const toml::value& v) {
  std::ostringstream s;
  if (v.is_floating())
    s << std::setprecision(6) << v.as_floating();
  else if (v.is_integer())
    s << v.as_integer();
  else if (v.is_boolean())
    s << (v.as_boolean() ? "yes" : "no");
  else if (v.is_string())
    s << v.as_string().str;
  std::string t = s.str();
  for (char& c : t)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-') c = '_';
  return t;
}

const std::map<std::string, std::string>& alias_prefix() {
  static const std::map<std::string, std::string> m = {
      {"radius", "R"}, {"alpha", "a"}, {"viscosity", "mu"}, {"s_sf_ratio", "w"}, {"gravity", "g"}};
  return m;
}
int axis_rank(const std::string& k) {
  static const std::vector<std::string> order = {"radius", "alpha", "viscosity", "s_sf_ratio", "gravity"};
  const auto it = std::find(order.begin(), order.end(), k);
  return it == order.end() ? static_cast<int>(order.size()) : static_cast<int>(it - order.begin());
}

/// The --set strings an axis value stands for, given the group's base scene.
std::vector<std::string> axis_overrides(const std::string& key, const toml::value& v, const io::Scene& base,
                                        const fs::path& file) {
  const std::string text = value_text(v, file, key);
  if (key == "viscosity" || key == "s_sf_ratio" || key == "gravity") return {"physics." + key + "=" + text};
  if (key == "alpha") {
    for (std::size_t j = 0; j < base.run.schedules.size(); ++j)
      if (base.run.schedules[j].param == ScheduledParam::alpha)
        return {"schedule." + std::to_string(j) + ".to=" + text};
    return {"physics.alpha=" + text};
  }
  if (key == "radius") {
    if (!v.is_floating() && !v.is_integer()) bad(file, "axes.radius", "expects numbers");
    const double R = v.is_floating() ? v.as_floating() : static_cast<double>(v.as_integer());
    for (std::size_t k = 0; k < base.generators.size(); ++k) {
      const auto& g = base.generators[k];
      if (g.type != "drop") continue;
      const std::string p = "particles." + std::to_string(k) + ".";
      return {p + "radius=" + num17(R), p + "centre=[" + num17(g.centre[0]) + ", " + num17(g.centre[1]) + ", " +
                                            num17(g.centre[2] - g.radius + R) + "]"};
    }
    bad(file, "axes.radius", "the base scene " + base.file.string() + " has no drop generator");
  }
  if (key.find('.') == std::string::npos)
    bad(file, "axes." + key,
        "unknown axis (known: radius, alpha, viscosity, s_sf_ratio, gravity, or a dotted scene key such as "
        "physics.kT)");
  return {key + "=" + text};
}

/// A film check: a scene whose fluid is all film (plates and films only, no drop). Its run has no drop to
/// track; it is measured by analyse_film at its start and end (docs/reports/prewetted-drops.md).
bool film_only(const io::Scene& sc) {
  bool film = false;
  for (const auto& gen : sc.generators) {
    if (gen.type == "film")
      film = true;
    else if (gen.type != "plate")
      return false;
  }
  return film;
}

}  // namespace

SweepSpec parse_sweep(const std::string& text, const fs::path& file, std::size_t max_runs) {
  toml::value root;
  if (const auto bad = io::toml_text_problem(text); !bad.empty())
    throw std::invalid_argument(file.string() + ": not a valid TOML sweep file: " + bad);
  try {
    std::istringstream in(text);
    root = toml::parse(in, file.string());
  } catch (const toml::exception& e) {
    throw std::invalid_argument(file.string() + ": not a valid TOML sweep file: " + e.what());
  }
  if (!root.is_table()) bad(file, "(root)", "expected a table");
  for (const auto& [k, v] : root.as_table())
    if (k != "sweep" && k != "group") bad(file, k, "unknown section (expected [sweep] and [[group]])");
  SweepSpec s;
  s.file = file;
  const fs::path dir = file.parent_path();
  if (!root.contains("sweep") || !root.at("sweep").is_table()) bad(file, "sweep", "missing [sweep] table");
  for (const auto& [k, v] : root.at("sweep").as_table()) {
    if (k == "name" && v.is_string())
      s.name = v.as_string().str;
    else if (k == "description" && v.is_string())
      s.description = v.as_string().str;
    else if (k == "notes" && v.is_string())
      s.notes = v.as_string().str;
    else if (k == "output" && v.is_string())
      s.output = v.as_string().str;
    else if (k == "report" && v.is_string())
      s.report = dir / v.as_string().str;
    else if (k == "threads" && v.is_integer() && v.as_integer() >= 0) {
      // 0: every core; else within the limit, checked here in its own type (not at each run's start)
      if (v.as_integer() > 0)
        if (const std::string why = thread_count_problem(v.as_integer()); !why.empty()) bad(file, "sweep.threads", why);
      s.threads = static_cast<int>(v.as_integer());
    } else if (k == "backend" && v.is_string())
      s.backend = parse_backend(v.as_string().str);
    else
      bad(file, "sweep." + k,
          "unknown key or wrong type (name, description, notes, output, report: strings; threads: integer >= 0; "
          "backend: reference or optimized)");
  }
  if (s.name.empty()) bad(file, "sweep.name", "required");
  for (char c : s.name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-' && c != '_')
      bad(file, "sweep.name", "'" + s.name + "': use letters, digits and . + - _ only (it names a folder)");
  if (s.output.empty()) s.output = fs::path("sweeps") / "results" / s.name;
  if (!root.contains("group") || !root.at("group").is_array() || root.at("group").as_array().empty())
    bad(file, "group", "needs at least one [[group]]");
  std::set<std::string> ids, names;
  for (const auto& gv : root.at("group").as_array()) {
    if (!gv.is_table()) bad(file, "group", "each [[group]] must be a table");
    std::string name, base_name, compare_with;
    fs::path base;
    std::vector<std::string> set;
    std::vector<std::pair<std::string, std::vector<toml::value>>> axes;
    for (const auto& [k, v] : gv.as_table()) {
      if (k == "name" && v.is_string())
        name = v.as_string().str;
      else if (k == "base" && v.is_string()) {
        base_name = v.as_string().str;
        base = dir / base_name;
      } else if (k == "compare_with" && v.is_string()) {
        compare_with = v.as_string().str;
      } else if (k == "set" && v.is_array()) {
        for (const auto& e : v.as_array()) {
          if (!e.is_string()) bad(file, "group.set", "expects strings \"key=value\"");
          set.push_back(e.as_string().str);
        }
      } else if (k == "axes" && v.is_table()) {
        for (const auto& [ak, av] : v.as_table()) {
          if (!av.is_array() || av.as_array().empty()) bad(file, "group.axes." + ak, "expects a non-empty array");
          axes.emplace_back(ak, std::vector<toml::value>(av.as_array().begin(), av.as_array().end()));
        }
      } else {
        bad(file, "group." + k,
            "unknown key or wrong type (name, base, compare_with: strings; set: array of strings; axes: table)");
      }
    }
    if (name.empty()) bad(file, "group.name", "required");
    for (char c : name)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-' && c != '_')
        bad(file, "group.name", "'" + name + "': use letters, digits and . + - _ only (it names run folders)");
    if (!names.insert(name).second) bad(file, "group.name", "'" + name + "' appears twice");
    if (base.empty()) bad(file, "group " + name + ": base", "required (a scene file)");
    io::Scene scene;
    try {
      scene = io::load_scene(base, set);
    } catch (const std::exception& e) {
      bad(file, "group " + name + ": base", e.what());
    }
    std::stable_sort(axes.begin(), axes.end(), [](const auto& a, const auto& b) {
      const int ra = axis_rank(a.first), rb = axis_rank(b.first);
      return ra != rb ? ra < rb : a.first < b.first;
    });
    // Cartesian product, the first axis slowest; its size bounded before a run's scene is read
    double product = 1.0;
    for (const auto& ax : axes) product *= static_cast<double>(ax.second.size());
    if (static_cast<double>(s.runs.size()) + product > static_cast<double>(max_runs))
      bad(file, "group " + name + ": axes",
          "the sweep would expand to more than " + std::to_string(max_runs) + " runs (this group alone to " +
              std::to_string(static_cast<unsigned long long>(product)) + "); split it into several sweep files");
    std::vector<std::size_t> idx(axes.size(), 0);
    while (true) {
      RunSpec r;
      r.group = name;
      r.base = base;
      r.base_name = base_name;
      r.compare_with = compare_with;
      r.film_check = film_only(scene);
      r.overrides = set;
      r.id = name;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const auto& [key, vals] = axes[a];
        const toml::value& v = vals[idx[a]];
        for (auto& o : axis_overrides(key, v, scene, file)) r.overrides.push_back(o);
        const auto al = alias_prefix().find(key);
        r.id += "-" + (al != alias_prefix().end() ? al->second : label_text(toml::value(key)) + "_") + label_text(v);
        r.labels.emplace_back(key, value_text(v, file, key));
      }
      if (!ids.insert(r.id).second) bad(file, "group " + name, "run id '" + r.id + "' appears twice");
      try {  // every run's scene is validated before anything runs, and recorded in its folder (spec.toml)
        r.resolved = io::resolved_toml(io::load_scene(r.base, r.overrides));
      } catch (const std::exception& e) {
        bad(file, "run " + r.id, e.what());
      }
      s.runs.push_back(std::move(r));
      std::size_t a = axes.size();
      while (a > 0) {
        --a;
        if (++idx[a] < axes[a].second.size()) break;
        idx[a] = 0;
        if (a == 0) {
          a = axes.size() + 1;
          break;
        }
      }
      if (axes.empty() || a == axes.size() + 1) break;
    }
  }
  for (const auto& r : s.runs)  // after every group is read: a group may name a later one
    if (!r.compare_with.empty() && !names.count(r.compare_with))
      bad(file, "group " + r.group + ": compare_with", "'" + r.compare_with + "' is not a group of this sweep");
  return s;
}

SweepSpec load_sweep(const fs::path& file) {
  std::string text;
  try {
    text = io::read_input_file(file, {"sweep file", io::kMaxTextBytes, ""});
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  return parse_sweep(text, file);
}

const char* to_string(RunStage s) {
  switch (s) {
    case RunStage::pending:
      return "pending";
    case RunStage::running:
      return "running";
    case RunStage::interrupted:
      return "interrupted";
    case RunStage::failed:
      return "failed";
    case RunStage::done:
      return "done";
  }
  return "?";
}

namespace {

fs::path run_dir(const fs::path& out, const RunSpec& r) { return out / "runs" / r.id; }

void write_status(const fs::path& dir, RunStage st, const std::string& msg) {
  io::write_atomically(dir / "status", [&](std::ostream& o) {
    o << to_string(st) << "\n";
    if (!msg.empty()) o << msg << "\n";
  });
}

std::string spec_text(const RunSpec& r) {
  // the base as the sweep file names it: the same whether the sweep file was given by a relative or an
  // absolute path (the manifest's are absolute)
  std::string t = "base: " + r.base_name + "\n";
  for (const auto& o : r.overrides) t += "set: " + o + "\n";
  return t;
}

}  // namespace

RunStatus read_status(const fs::path& out, const RunSpec& r) {
  RunStatus s;
  std::ifstream in(run_dir(out, r) / "status");
  if (!in) return s;
  std::string st, msg, line;
  std::getline(in, st);
  while (std::getline(in, line)) msg += (msg.empty() ? "" : "\n") + line;
  for (RunStage k : {RunStage::pending, RunStage::running, RunStage::interrupted, RunStage::failed, RunStage::done})
    if (st == to_string(k)) s.state = k;
  s.message = msg;
  return s;
}

namespace {

/// The first-lap limit of the body's front: where the drop's rear was at the release, one period on,
/// less the interaction range h and twice the rim (the contact lines lie up to a rim beyond the body's
/// front and rear): the drop's front contact line then stays at least h short of its rear's start.
/// Without a periodic x there is no lap (INFINITY).
double lap_limit(double rear_at_release, const Geometry& g) {
  return g.box.periodic[0] ? rear_at_release + g.box.length()[0] - 1.0 - 2.0 * g.rim : INFINITY;
}

/// One row of track.csv: the body after a step. The tracker writes the rows and reads them back on a
/// restart; the measurement reads them at the end.
struct TrackRow {
  std::uint64_t step = 0;
  double time = 0.0;
  bool run = false;  ///< after settling
  double front = 0.0, com = 0.0, rear = 0.0;
  std::size_t body = 0;
};
constexpr const char* kTrackHeader = "step,time,phase,front,com,rear,body";

void write_row(std::ostream& o, const TrackRow& r) {
  o << r.step << ',' << std::setprecision(17) << r.time << ',' << (r.run ? "run" : "settle") << ',' << r.front << ','
    << r.com << ',' << r.rear << ',' << r.body << '\n';
}

std::vector<TrackRow> read_track(const fs::path& file) {
  std::vector<TrackRow> rows;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string f[7];
    for (auto& x : f) std::getline(r, x, ',');
    rows.push_back({std::stoull(f[0]), std::stod(f[1]), f[2] == "run", std::stod(f[3]), std::stod(f[4]),
                    std::stod(f[5]), static_cast<std::size_t>(std::stoull(f[6]))});
  }
  return rows;
}

/// The drop's body along x after every series_every-th step (track.csv), and the first lap: the run
/// is complete when the front reaches lap_limit (it would run over its own trailing film).
class Tracker final : public Observer {
 public:
  Tracker(fs::path dir, Geometry g, std::uint64_t every, bool restarted)
      : dir_(std::move(dir)), g_(std::move(g)), every_(every), restarted_(restarted) {}

  void on_start(const Simulation& sim) override {
    const fs::path path = dir_ / "track.csv";
    std::vector<TrackRow> kept;
    if (restarted_ && fs::exists(path))
      for (const TrackRow& r : read_track(path)) {
        if (r.step > sim.step_index()) break;  // rows after the checkpoint: not this run's
        kept.push_back(r);
        ref_ = r.com;
        front_ = r.front;
        if (r.run && !lap_) set_lap(r.step, r.front, r.rear);
        if (r.body < kMinBody) absorbed_ = true;
      }
    const bool have_ref = !kept.empty();
    if (!have_ref) {
      std::vector<double> xs;
      for (std::size_t i = 0; i < sim.particles().size(); ++i)
        if (sim.particles().is_fluid(i) && sim.particles().x[i][2] > g_.body_height())
          xs.push_back(sim.particles().x[i][0]);
      if (xs.empty()) throw std::runtime_error("sliding drop: no fluid above the body height at the start");
      ref_ = periodic_mean(xs, g_.box.lo[0], g_.box.length()[0], g_.box.periodic[0]);
    }
    io::write_atomically(path, [&](std::ostream& o) {
      o << kTrackHeader << '\n';
      for (const TrackRow& r : kept) write_row(o, r);
    });
    file_.open(path, std::ios::app);
    if (!have_ref) sample(sim);
    complete_ = absorbed_ || (lap_ && front_ >= limit_);
  }
  void on_step(const Simulation& sim) override {
    if (sim.step_index() % every_ == 0) sample(sim);
  }
  void on_finish(const Simulation&) override { file_.flush(); }
  void on_abort(const Simulation&, const std::string&) override { file_.flush(); }
  bool complete(const Simulation&) const override { return complete_; }

 private:
  void sample(const Simulation& sim) {
    // a drop spread into a film has no body left: the run ends there, measured as absorbed (measure_run)
    if (const std::size_t n = body_count(sim.particles(), g_); n < kMinBody) {
      write_row(file_, {sim.step_index(), sim.time(), !sim.settling(), front_, ref_, ref_, n});
      file_.flush();
      absorbed_ = complete_ = true;
      return;
    }
    const BodySample b = measure_body(sim.particles(), g_, ref_);
    front_ = b.front;
    write_row(file_, {sim.step_index(), sim.time(), !sim.settling(), b.front, b.com, b.rear, b.count});
    file_.flush();
    if (!sim.settling() && !lap_) set_lap(sim.step_index(), b.front, b.rear);
    if (lap_ && b.front >= limit_) complete_ = true;
  }
  /// The lap starts at the first sample after settling (the release); on a restart it is read back
  /// from the kept rows of track.csv, so it is the same whatever happened after the checkpoint.
  /// lap.txt records it.
  void set_lap(std::uint64_t step, double front, double rear) {
    lap_ = true;
    limit_ = lap_limit(rear, g_);
    io::write_atomically(dir_ / "lap.txt", [&](std::ostream& o) {
      o << step << ' ' << std::setprecision(17) << front << ' ' << rear << ' ' << limit_ << '\n';
    });
  }
  fs::path dir_;
  Geometry g_;
  std::uint64_t every_;
  bool restarted_;
  std::ofstream file_;
  double ref_ = 0.0, front_ = 0.0, limit_ = 0.0;
  bool lap_ = false, complete_ = false, absorbed_ = false;
};

Geometry geometry_of(const io::Scene& sc) {
  Geometry g;
  g.box = sc.run.box;
  g.mass = sc.run.params.mass;
  bool plate = false;
  for (const auto& gen : sc.generators) {
    if (gen.type == "plate" && !plate) {
      g.surface = gen.surface;
      plate = true;
    }
    if (gen.type == "film") {
      const double d = io::layer_spacing(
          gen.lattice,
          gen.spacing > 0 ? gen.spacing : io::default_spacing(gen.lattice, sc.run.params.n0, sc.run.params.mass));
      g.film = io::film_layers(gen.thickness, d, gen.fill).slab * d;  // the body cut lies 0.5 h above it
    }
  }
  if (!plate) throw std::invalid_argument(sc.file.string() + ": a sliding-drop run needs a plate generator");
  return g;
}

/// The film's mean thickness as generated (h): its volume at the rest density, N m / n0, over the domain's
/// x-y area; what a film of fill = "volume" aims at.
double generated_film(const io::Scene& sc) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < sc.generators.size(); ++k)
    if (sc.generators[k].type == "film") n += sc.generated.at(k);
  const Vec3 L = sc.run.box.length();
  return static_cast<double>(n) * sc.run.params.mass / (sc.run.params.n0 * L[0] * L[1]);
}

struct Timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

/// The parameters every result.json holds: the final inclination (a schedule may have tilted the plate), mu,
/// g, s_ff, the wettability s_sf/s_ff, the film (its lattice layers' top and, with one, its generated mean
/// thickness) and the noise's kT (0 without noise: a T* = 0 run).
json run_parameters(const io::Scene& sc, const Simulation& sim, const Geometry& geo) {
  const auto& prm = sc.run.params;
  json j;
  j["alpha"] = sim.alpha_deg();
  j["mu"] = prm.mu;
  j["g"] = prm.g;
  j["s_ff"] = prm.s_ff;
  j["ratio"] = prm.s_sf / prm.s_ff;
  j["film"] = geo.film;
  if (geo.film > 0.0) j["film_mean"] = generated_film(sc);
  j["kT"] = sim.effective_kT();
  return j;
}

/// What a run cost and when it ran (UTC), for result.json.
struct Cost {
  double seconds = 0.0;
  std::uint64_t steps_this_process = 0;
  std::string started, finished;  ///< when the run first started, when its last step ran
};

/// Writes result.json: `j` with the step, time, cost and provenance (the build that measured it: run.toml
/// has the run's own) appended.
void write_result(const fs::path& dir, json j, const Simulation& sim, const Cost& c) {
  j["steps"] = sim.step_index();
  j["time"] = sim.time();
  j["seconds"] = c.seconds;
  j["steps_this_process"] = c.steps_this_process;
  j["started"] = c.started;
  j["finished"] = c.finished;
  j["measured_by"] = io::build_version();
  io::write_atomically(dir / "result.json", [&](std::ostream& o) { o << j.dump(1) << "\n"; });
}

void write_film(json& j, const char* when, const FilmState& f) {
  j[std::string("coverage_") + when] = f.coverage;
  j[std::string("holes_") + when] = f.holes;
  j[std::string("spread_") + when] = f.spread;
  j[std::string("thickest_") + when] = f.thickest;
  j[std::string("top_") + when] = f.top;
  j[std::string("mean_") + when] = f.mean;
}

/// Measures a finished film check: the film as generated (the scene's particles built again, their
/// densities evaluated) and at the end; result.json with kind = "film", verdict stable or dewetted.
void measure_film(const fs::path& dir, const io::Scene& sc, const Simulation& sim, const Geometry& geo, double seconds,
                  std::uint64_t steps_this_process, const std::string& started, const std::string& finished) {
  io::Scene fresh = sc;
  ParticleSet p0 = io::build_particles(fresh);
  const auto& prm = sc.run.params;
  // the film as generated, each particle at the rest density n0 (a mass density: the lattice holds n0 / m
  // sites per unit volume, model.md §1), so that its columns' volumes are the generated ones
  for (std::size_t i = 0; i < p0.size(); ++i) p0.rho[i] = prm.n0;
  const FilmState f0 = analyse_film(p0, geo), f1 = analyse_film(sim.particles(), geo);
  json j = run_parameters(sc, sim, geo);
  j["kind"] = "film";
  j["fluid_particles"] = f1.fluid;
  j["columns"] = f1.columns;
  write_film(j, "start", f0);
  write_film(j, "end", f1);
  j["stable"] = f1.stable();
  j["verdict"] = f1.stable() ? "stable" : "dewetted";
  write_result(dir, j, sim, {seconds, steps_this_process, started, finished});
}

/// Measures a run whose drop was absorbed (its body fell below kMinBody particles, sliding/measure.hpp): no
/// speed, no footprint; when it happened, the body at the release, and the fluid as a film (analyse_film over
/// every fluid particle: the prewetting film and the drop spread into it). result.json, verdict "absorbed".
void measure_absorbed(const fs::path& dir, const io::Scene& sc, const Simulation& sim, const Geometry& geo,
                      const std::vector<TrackRow>& rows, double seconds, std::uint64_t steps_this_process,
                      const std::string& started, const std::string& finished) {
  double release = NAN;
  std::size_t body_release = 0;
  for (const TrackRow& r : rows)
    if (r.run) {
      release = r.time;
      body_release = r.body;
      break;
    }
  const FilmState f = analyse_film(sim.particles(), geo);
  json j = run_parameters(sc, sim, geo);
  j["R"] = 0.0;
  for (const auto& gen : sc.generators)
    if (gen.type == "drop") j["R"] = gen.radius;
  j["verdict"] = "absorbed";
  j["steady"] = false;
  j["pinned"] = false;
  j["v"] = 0.0;
  j["u_v"] = 0.0;
  j["shape"] = "absorbed";
  j["absorbed_time"] = sim.time();
  j["absorbed_after_release"] = std::isfinite(release) ? sim.time() - release : -1.0;  // < 0: while settling
  j["body_release"] = body_release;
  j["body_end"] = rows.back().body;
  j["fluid_particles"] = f.fluid;
  j["coverage"] = f.coverage;
  write_film(j, "end", f);
  j["lap_complete"] = false;
  write_result(dir, j, sim, {seconds, steps_this_process, started, finished});
}

/// Measures a finished run and writes result.json and final.csv (a film check: result.json only).
void measure_run(const fs::path& dir, const io::Scene& sc, const Simulation& sim, const Geometry& geo, double seconds,
                 std::uint64_t steps_this_process, const std::string& started, const std::string& finished) {
  if (film_only(sc)) {
    measure_film(dir, sc, sim, geo, seconds, steps_this_process, started, finished);
    return;
  }
  const auto rows = read_track(dir / "track.csv");
  if (!rows.empty() && rows.back().body < kMinBody) {
    measure_absorbed(dir, sc, sim, geo, rows, seconds, steps_this_process, started, finished);
    return;
  }
  std::vector<double> t, front, com, body;
  double limit = INFINITY;  // from the first row after settling (the release), as the tracker's
  for (const TrackRow& r : rows) {
    if (!r.run) continue;
    if (!t.empty() && front.back() >= limit) break;  // the first lap ended at the previous row
    if (t.empty()) limit = lap_limit(r.rear, geo);
    body.push_back(static_cast<double>(r.body));
    t.push_back(r.time);
    front.push_back(r.front);
    com.push_back(r.com);
  }
  const SteadyFit fit = fit_steady(t, front, com);
  const Footprint fp = analyse_footprint(sim.particles(), geo);
  const auto& prm = sc.run.params;
  std::size_t drop_n = 0;
  double R = 0.0;
  for (std::size_t k = 0; k < sc.generators.size(); ++k)
    if (sc.generators[k].type == "drop") {
      drop_n += sc.generated.at(k);
      R = sc.generators[k].radius;
    }
  const double ratio = prm.s_sf / prm.s_ff;
  const auto sigma = io::sigma_for_sff(io::sigma_calibration(), prm.s_ff);
  io::AngleForRatio theta{NAN, NAN};
  std::string theta_note;
  try {
    theta = io::angle_for_ratio(io::angle_calibration(), ratio);
  } catch (const std::exception& e) {
    theta_note = e.what();
  }
  const double alpha = sim.alpha_deg();  // the final inclination (a schedule may have tilted the plate)
  const double rho = fp.rho_bulk;
  const double V = static_cast<double>(drop_n) * prm.mass / rho;
  const double u_V = V * std::abs(rho - sim.eos().params().rho0) / rho;
  const double v = fit.pinned ? 0.0 : fit.v;
  const double u_v = fit.pinned ? 0.0 : fit.u_v;
  const Groups gr = groups(prm.mu, {v, u_v}, {sigma.sigma, sigma.u}, rho, prm.g, {V, u_V}, alpha);
  json j = run_parameters(sc, sim, geo);
  j["R"] = R;
  j["drop_particles"] = drop_n;
  j["fluid_particles"] = fp.fluid;
  j["settle_end"] = sim.settle_end_time();
  j["lap_complete"] = sim.step_index() < sim.total_steps();
  // A drop whose body still shrinks by more than 10 % across the second half of its steady interval
  // (without one: of the record's last part) is spreading into a
  // film (its own, or the prewetting one): its front is no longer a drop's. (Settling into a lower
  // shape after the release, as a drop merging with a prewetting film does, is not spreading.)
  // The comparison is over the interval's second half: its first may hold the drop's reshaping after
  // the release when the interval starts there.
  double body_mid = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= 0.5 * (fit.t_start + fit.t_end)) {
      body_mid = body[k];
      break;
    }
  const double body_fraction = body_mid > 0.0 && !body.empty() ? body.back() / body_mid : 0.0;
  const bool spreading = !fit.pinned && body_fraction < 0.9;
  j["body_fraction"] = body_fraction;
  j["body_release"] = body.empty() ? 0.0 : body.front();
  j["body_end"] = body.empty() ? 0.0 : body.back();
  j["verdict"] = spreading ? std::string("spreading") : fit.verdict;  // also without a steady interval
  j["steady"] = fit.steady && !spreading;
  j["pinned"] = fit.pinned;
  j["t_start"] = fit.t_start;
  j["t_end"] = fit.t_end;
  j["v"] = v;
  j["u_v"] = u_v;
  j["v_com"] = fit.v_com;
  j["v_early"] = fit.v_early;
  j["change"] = std::isfinite(fit.change) ? fit.change : -1.0;
  j["samples"] = fit.samples;
  j["shape"] = to_string(fp.shape);
  j["spans_cell"] = fp.spans_cell;
  j["length"] = fp.length;
  j["width"] = fp.width;
  j["aspect"] = fp.aspect;
  j["rear_width"] = fp.rear_width;
  j["tail"] = fp.tail;
  j["rho_bulk"] = rho;
  j["drop_volume"] = fp.drop_volume;
  j["left_particles"] = fp.left;
  j["left_volume"] = fp.left_volume;
  j["left_fraction"] = fp.fluid ? static_cast<double>(fp.left) / static_cast<double>(fp.fluid) : 0.0;
  j["left_thickness"] = fp.left_thickness;
  j["coverage"] = fp.coverage;
  j["sigma"] = sigma.sigma;
  j["u_sigma"] = sigma.u;
  j["theta"] = theta.theta;
  j["u_theta"] = theta.u;
  if (!theta_note.empty()) j["theta_note"] = theta_note;
  j["V"] = V;
  j["u_V"] = u_V;
  j["Ca"] = gr.Ca.value;
  j["u_Ca"] = gr.Ca.u;
  j["u_Ca_stat"] = gr.Ca_stat.u;
  j["Bo"] = gr.Bo.value;
  j["u_Bo"] = gr.Bo.u;
  j["Bo_sin"] = gr.Bo_sin.value;
  j["u_Bo_sin"] = gr.Bo_sin.u;
  j["Re"] = gr.Re.value;
  j["u_Re"] = gr.Re.u;
  write_result(dir, j, sim, {seconds, steps_this_process, started, finished});
  // the final state for the film pictures: offsets from the body's centre, height above the plate
  io::write_atomically(dir / "final.csv", [&](std::ostream& o) {
    o << "dx,dy,z,part\n" << std::setprecision(6);
    std::size_t k = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      if (!sim.particles().is_fluid(i)) continue;
      const Vec3& x = sim.particles().x[i];
      const Vec3 d = geo.box.displacement(x, Vec3(fp.com_x, fp.com_y, x[2]));
      o << d[0] << ',' << d[1] << ',' << x[2] - geo.surface << ',' << fp.part[k++] << '\n';
    }
  });
}

}  // namespace

namespace {

std::string host_pid() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  return std::string(host) + ":" + std::to_string(::getpid());
}

/// Wall time spent on a run by earlier processes (OUTPUT/runs/ID/cost: seconds, accumulated at every
/// interruption), so that a resumed run reports its whole cost.
double earlier_cost(const fs::path& dir) {
  std::ifstream in(dir / "cost");
  double s = 0.0;
  return in >> s ? s : 0.0;
}
void add_cost(const fs::path& dir, double seconds) {
  const double total = earlier_cost(dir) + seconds;
  io::write_atomically(dir / "cost", [&](std::ostream& o) { o << std::setprecision(17) << total << "\n"; });
}

/// The refusal of check_run_folders for one run folder ("" when it holds this run or no spec yet).
std::string spec_problem(const fs::path& dir, const RunSpec& r) {
  if (!fs::exists(dir / "spec.txt")) return "";
  const io::InputKind kind{"run spec", io::kMaxTextBytes, ""};
  const std::string old = io::read_input_file(dir / "spec.txt", kind), spec = spec_text(r);
  std::string differs;
  if (fs::exists(dir / "spec.toml")) {  // the resolved scene: a change of the base scene's content is seen too
    for (const auto& c : io::scene_changes(io::read_input_file(dir / "spec.toml", kind), r.resolved,
                                           (dir / "spec.toml").string(), "the sweep file's run", true))
      differs += (differs.empty() ? "" : ", ") + c.text();
  }
  if (differs.empty() && old != spec) {
    const auto lines = [](std::string t) {
      for (auto p = t.find('\n'); p != std::string::npos && p + 1 < t.size(); p = t.find('\n', p))
        t.replace(p, 1, "; ");
      if (!t.empty() && t.back() == '\n') t.pop_back();
      return t;
    };
    differs = "recorded " + lines(old) + ", now " + lines(spec);
  }
  if (differs.empty()) return "";
  return "run " + r.id + " in " + dir.string() + " was made by other settings than the sweep file now gives (" +
         io::one_line(differs) + "); use another --output, or remove that run's folder to run it again";
}

void check_spec(const fs::path& dir, const RunSpec& r) {
  if (const std::string why = spec_problem(dir, r); !why.empty()) throw std::invalid_argument(why);
  if (!fs::exists(dir / "spec.txt")) {
    io::write_atomically(dir / "spec.toml", [&](std::ostream& f) { f << r.resolved; });
    io::write_atomically(dir / "spec.txt", [&](std::ostream& f) { f << spec_text(r); });
  }
}

}  // namespace

RunStage run_one(const SweepSpec& /*s*/, const RunSpec& r, const fs::path& out, const RunOptions& o) {
  const fs::path dir = run_dir(out, r);
  auto say = [&](const std::string& m) {
    if (o.log) o.log(r.id + ": " + m);
  };
  // a done run counts only when the folder holds this run: its spec is compared first
  if (const std::string why = spec_problem(dir, r); !why.empty()) throw std::invalid_argument(why);
  if (read_status(out, r).state == RunStage::done && !o.remeasure) return RunStage::done;
  fs::create_directories(dir);
  // two processes never work in one run folder, whatever starts them (flock: released on SIGKILL too)
  const io::FolderLock lock(dir / "lock");
  if (!lock.held()) {
    say("running in another process (" + read_status(out, r).message + "); skipped");
    return RunStage::running;
  }
  const RunStatus st = read_status(out, r);  // again, under the lock
  check_spec(dir, r);
  if (st.state == RunStage::done && !o.remeasure) return RunStage::done;
  if (st.state == RunStage::done) {  // measure again from the final checkpoint; no step is run
    try {
      json old;
      {
        std::ifstream in(dir / "result.json");
        old = json::parse(in);
      }
      runs::Run run = runs::open(io::load_scene(r.base, r.overrides), {o.backend, 1});
      const Geometry geo = geometry_of(run.scene);
      runs::resume(run, io::RunOutput::checkpoint_in(dir));
      const Simulation& sim = *run.sim;
      measure_run(dir, run.scene, sim, geo, old.at("seconds").get<double>(),
                  old.at("steps_this_process").get<std::uint64_t>(), old.value("started", std::string()),
                  old.value("finished", std::string()));
      say("measured again from its final checkpoint (step " + std::to_string(sim.step_index()) + ")");
      return RunStage::done;
    } catch (const std::exception& e) {
      write_status(dir, RunStage::failed, std::string("measuring again failed: ") + e.what());
      say(std::string("measuring again failed: ") + e.what());
      return RunStage::failed;
    }
  }
  if (st.state == RunStage::failed && !o.retry_failed) {
    say("failed before (" + st.message + "); not retried (--retry-failed)");
    return RunStage::failed;
  }
  if (st.state == RunStage::failed) {  // a retry starts from scratch (the lock and the spec stay)
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename() != "lock" && e.path().filename() != "spec.txt" && e.path().filename() != "spec.toml")
        fs::remove_all(e.path());
  }
  Timer timer;
  const std::string started = io::utc_now();
  try {
    runs::Run run =
        runs::open(io::load_scene(r.base, r.overrides), {o.backend, o.threads}, [&](const std::string& m) { say(m); });
    const io::Scene& scene = run.scene;
    Simulation& sim = *run.sim;
    const Geometry geo = geometry_of(scene);
    const fs::path cp = io::RunOutput::checkpoint_in(dir);
    const bool restarted = fs::exists(cp);
    if (restarted) {
      runs::resume(run, cp);
      say("resumed from its checkpoint at step " + std::to_string(sim.step_index()));
    }
    // after the resume: a restart's provenance names its checkpoint and keeps the run's id
    const io::Provenance prov = runs::provenance(run, r.base.string(), o.command + " (run " + r.id + ")", started);
    const std::uint64_t step0 = sim.step_index();
    if (!fs::exists(dir / "started"))
      io::write_atomically(dir / "started", [&](std::ostream& f) { f << started << "\n"; });
    write_status(dir, RunStage::running, "by " + host_pid() + " since " + started);
    Tracker tracker(dir, geo, std::max<std::uint64_t>(1, scene.output.series_every), restarted);
    std::vector<Observer*> observers;
    if (!film_only(scene)) observers.push_back(&tracker);  // a film check has no drop to track
    const auto outcome = runs::execute(run, dir, prov, observers, o.stop);
    if (outcome == Simulation::Outcome::interrupted) {
      add_cost(dir, timer.seconds());
      write_status(dir, RunStage::interrupted, "at step " + std::to_string(sim.step_index()));
      say("interrupted at step " + std::to_string(sim.step_index()) + "; checkpoint " + cp.string());
      return RunStage::interrupted;
    }
    std::string first_start;
    std::ifstream(dir / "started") >> first_start;  // written before the run's first step
    measure_run(dir, scene, sim, geo, earlier_cost(dir) + timer.seconds(), sim.step_index() - step0, first_start,
                io::utc_now());
    write_status(dir, RunStage::done, "");
    std::ifstream in(dir / "result.json");
    const json j = json::parse(in);
    std::ostringstream m;
    m << std::setprecision(4) << "done in " << timer.seconds() << " s: " << j["verdict"].get<std::string>();
    if (j["verdict"] == "absorbed")
      m << " into the film at t = " << j["absorbed_time"].get<double>();
    else if (j.value("kind", std::string()) == "film")
      m << ", holes " << j["holes_end"].get<double>() << ", thickest column " << j["thickest_end"].get<double>()
        << " x the mean";
    else
      m << ", v = " << j["v"].get<double>() << " h/t, " << j["shape"].get<std::string>()
        << ", Ca = " << j["Ca"].get<double>();
    say(m.str());
    return RunStage::done;
  } catch (const std::exception& e) {
    add_cost(dir, timer.seconds());
    write_status(dir, RunStage::failed, e.what());
    say(std::string("failed: ") + e.what());
    return RunStage::failed;
  }
}

void check_run_folders(const SweepSpec& s, const fs::path& out) {
  for (const auto& r : s.runs)
    if (const std::string why = spec_problem(run_dir(out, r), r); !why.empty()) throw std::invalid_argument(why);
}

std::string manifest(const SweepSpec& s, const fs::path& out, const fs::path& program, int threads, bool retry_failed) {
  check_run_folders(s, out);
  const auto q = [](const std::string& t) {
    std::string r = "'";
    for (char c : t) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
  };
  const auto qp = [&](const fs::path& p) { return q(fs::absolute(p).lexically_normal().string()); };
  std::ostringstream m;
  for (const auto& r : s.runs) {
    const RunStage st = read_status(out, r).state;
    if (st == RunStage::done || (st == RunStage::failed && !retry_failed)) continue;
    m << qp(program) << " sweep " << qp(s.file) << " --run " << q(r.id) << " --output " << qp(out);
    if (threads > 0) m << " --threads " << threads;
    if (st == RunStage::failed) m << " --retry-failed";
    m << "\n";
  }
  return m.str();
}

SweepSummary run_sweep(const SweepSpec& s, const fs::path& out, const RunOptions& o, std::ostream& log) {
  check_run_folders(s, out);  // before any run: a changed sweep file never mixes old and new runs
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    if (read_status(out, s.runs[k]).state == RunStage::done && !o.remeasure) continue;
    if (o.log) o.log("run " + std::to_string(k + 1) + "/" + std::to_string(s.runs.size()) + ": " + s.runs[k].id);
    if (run_one(s, s.runs[k], out, o) == RunStage::interrupted) break;
  }
  return collect(s, out, o.command, o.plot_script, log);
}

}  // namespace pfsph::sliding
