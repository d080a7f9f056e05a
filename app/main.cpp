// pfsph: the command-line program. Subcommands: run, check, keys, bench, contact-angles, sweep, and the suites verify,
// manufactured, hard-cases, study. Library code throws; only this file turns exceptions into messages and exit codes,
// and only this file installs signal handlers (the one piece of process-wide state: a flag that SIGINT/SIGTERM set and
// the time loop polls).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "bench/bench.hpp"
#include "core/contact_line.hpp"
#include "core/drop_shape.hpp"
#include "core/simulation.hpp"
#include "core/wall_force.hpp"
#include "hardcases/suite.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_output.hpp"
#include "io/scene.hpp"
#include "io/scene_diff.hpp"
#include "manufactured/suite.hpp"
#include "runs/backend_factory.hpp"
#include "runs/lammps_export.hpp"
#include "runs/run.hpp"
#include "sliding/sweep.hpp"
#include "studies/suite.hpp"
#include "suite/case.hpp"
#include "suite/driver.hpp"
#include "verification/suite.hpp"

namespace {

/// --threads of every subcommand: 1 to pfsph::thread_limit() (core/backend.hpp), checked as an integer.
CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        long long n = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
        if (ec == std::errc::result_out_of_range) return pfsph::thread_count_problem(0, v);
        if (ec != std::errc() || end != v.data() + v.size()) return "'" + v + "' is not a whole number";
        return pfsph::thread_count_problem(n);
      },
      "1.." + std::to_string(pfsph::thread_limit()), "thread count");
}

std::atomic<bool> g_stop{false};  // set by the signal handler only
extern "C" void on_signal(int) { g_stop.store(true); }

/// Progress line on stderr at most every `interval` seconds: step, time, steps/s, ETA.
class Progress final : public pfsph::Observer {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void on_start(const pfsph::Simulation& s) override {
    t0_ = last_ = clock::now();
    step0_ = s.step_index();
  }
  void on_step(const pfsph::Simulation& s) override {
    const auto now = clock::now();
    if (quiet_ || std::chrono::duration<double>(now - last_).count() < 2.0) return;
    last_ = now;
    print(s, now, false);
  }
  void on_finish(const pfsph::Simulation& s) override {
    if (!quiet_) print(s, clock::now(), true);
  }

 private:
  using clock = std::chrono::steady_clock;
  void print(const pfsph::Simulation& s, clock::time_point now, bool final) const {
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = el > 0 ? static_cast<double>(s.step_index() - step0_) / el : 0.0;
    std::ostringstream m;
    m << std::fixed << std::setprecision(1) << (final ? "done: " : "") << "step " << s.step_index();
    if (s.total_steps()) m << "/" << s.total_steps();
    m << "  t = " << std::setprecision(3) << s.time() << "  " << std::setprecision(1) << rate << " steps/s";
    if (!final && s.total_steps() && rate > 0)
      m << "  ETA " << static_cast<double>(s.total_steps() - s.step_index()) / rate << " s";
    if (final) m << "  wall " << el << " s";
    if (s.settling()) m << "  (settling)";
    std::cerr << m.str() << std::endl;
  }
  bool quiet_;
  clock::time_point t0_, last_;
  std::uint64_t step0_ = 0;
};

void print_check(const pfsph::io::Scene& scene, pfsph::Simulation& sim, pfsph::BackendKind backend) {
  const auto& p = sim.particles();
  const auto& rc = scene.run;
  std::cout << "scene: " << scene.file.string() << " (" << scene.name << ")\n"
            << "particles: " << p.size() << " (fluid " << p.count(pfsph::Kind::fluid) << ", solid "
            << p.count(pfsph::Kind::solid) << ")\n"
            << "effects: " << rc.effects.to_string() << "\n";
  for (std::size_t g = 0; g < scene.generators.size() && g < scene.generated.size(); ++g) {
    const auto& gen = scene.generators[g];
    std::cout << "  particles." << g << " (" << gen.type << "): " << scene.generated[g];
    if (gen.type == "plate") std::cout << " solid, " << gen.layers << " layers";
    if (gen.type == "film") {
      const double d = pfsph::io::layer_spacing(gen.lattice, gen.spacing);
      const auto L = scene.run.box.length();
      // the film's volume at the rest density over the domain's x-y area (the film spans it by default)
      const double mean = static_cast<double>(scene.generated[g]) * rc.params.mass / (rc.params.n0 * L[0] * L[1]);
      if (gen.fill == "volume")
        std::cout << " fluid, " << std::floor(mean / d + 1e-9) << " whole lattice layers and part of the next (" << mean
                  << " h of fluid for mean thickness " << gen.thickness << ")";
      else
        std::cout << " fluid, " << std::floor(gen.thickness / d + 0.5) << " lattice layers (" << mean
                  << " h of fluid for thickness " << gen.thickness << ")";
    }
    std::cout << "\n";
  }
  const auto est = pfsph::io::estimate_run(scene, backend);
  std::cout << "estimated peak memory: " << std::setprecision(3) << est.bytes / 1073741824.0 << " GiB for "
            << est.particles << " particles on the " << pfsph::to_string(backend) << " backend (this machine has "
            << static_cast<double>(pfsph::io::physical_memory()) / 1073741824.0 << " GiB)\n"
            << std::setprecision(6);
  std::cout << "rho0 = " << sim.eos().params().rho0 << ", sound speed c = " << sim.sound_speed() << "\n";
  const pfsph::DtBounds b = sim.dt_bounds();
  std::cout << "dt = " << sim.dt() << (rc.integrator.adaptive ? " (adaptive)" : "") << "; bounds: " << b.describe()
            << "\n  limiting: " << b.limiting() << "\n";
  const auto o = sim.observe();
  std::cout << "initial density: min " << o.rho_min << ", max " << o.rho_max << "\n"
            << "steps: "
            << (rc.end_time ? "until t = " + std::to_string(*rc.end_time) + " after settling"
                            : std::to_string(sim.total_steps()) + " (settle " + std::to_string(rc.settle.steps) + ")")
            << "\n";
  for (const auto& w : scene.warnings) std::cout << "warning: " << w << "\n";
  std::cout << "\n" << pfsph::io::resolved_toml(scene);
}

/// A subcommand that runs a suite of cases (`verify`, `manufactured`): the same options for both.
class SuiteCommand {
 public:
  SuiteCommand(CLI::App& app, const pfsph::verify::Suite& suite, const std::string& help) : suite_(suite) {
    o_.suite = &suite;
    cmd_ = app.add_subcommand(suite.command, help);
    std::string names;
    for (const auto& c : suite.cases) names += (names.empty() ? "" : ", ") + c.name;
    cmd_->add_option("case", o_.cases, "Cases to run (default: all): " + names);
    cmd_->add_flag("--quick", o_.quick, "Quick variants (small sizes; what the test command runs)");
    cmd_->add_flag("--smoke", o_.smoke,
                   "Smoke sizes (implies --quick; what the sanitizer build runs; cases without one run quick)");
    cmd_->add_option("--output", out_, "Output folder (default: " + suite.results.string() + ")");
    cmd_->add_option("--backend", backend_, "Backend of the cases that run one (cases comparing backends run both)")
        ->check(CLI::IsMember({"reference", "optimized"}));
    cmd_->add_option("--threads", o_.threads, "Threads (default: OMP_NUM_THREADS, else every core)")
        ->check(thread_count());
    cmd_->add_flag("--report-only", o_.report_only,
                   "Regenerate docs/" + suite.report + " from the CASE.json files in the output folder; run nothing");
    cmd_->add_flag("--no-report", no_report_, "Full mode: do not regenerate docs/" + suite.report);
  }
  bool parsed() const { return cmd_->parsed(); }
  int run(int argc, char** argv) {
    o_.backend = pfsph::parse_backend(backend_);
    const std::filesystem::path src = PFSPH_SOURCE_DIR;
    o_.out = out_.empty() ? suite_.results : std::filesystem::path(out_);
    for (int i = 0; i < argc; ++i) o_.command += (i ? " " : "") + std::string(argv[i]);
    for (const auto& c : o_.cases) suite_.find(c);  // unknown names fail before anything runs
    o_.plot_script = src / "tools" / suite_.plot_script;
    // the committed report comes from the full mode with every case; quick runs write their folder only
    if ((!o_.quick && !o_.smoke && o_.cases.empty() && !no_report_) || o_.report_only)
      o_.report = src / "docs" / suite_.report;
    o_.source = src;
    const int failed = pfsph::verify::run_verify(o_, std::cerr);
    if (failed) std::cerr << suite_.command << ": " << failed << " case(s) failed" << std::endl;
    return failed ? 1 : 0;
  }

 private:
  const pfsph::verify::Suite& suite_;
  pfsph::verify::VerifyOptions o_;
  CLI::App* cmd_ = nullptr;
  std::string backend_ = "optimized", out_;
  bool no_report_ = false;
};

/// `pfsph sweep`: signals checkpoint the running run (a scheduler's time limit), as for `pfsph run`.
int run_sweep_command(int argc, char** argv, const std::string& file, const std::string& only,
                      const std::string& out_opt, int threads, bool manifest, bool collect, bool retry,
                      bool remeasure) {
  namespace sl = pfsph::sliding;
  const sl::SweepSpec spec = sl::load_sweep(file);
  const std::filesystem::path out = out_opt.empty() ? spec.output : std::filesystem::path(out_opt);
  sl::RunOptions o;
  o.threads = threads > 0 ? threads : spec.threads;
  o.backend = spec.backend;
  o.stop = &g_stop;
  o.retry_failed = retry;
  o.remeasure = remeasure;
  for (int i = 0; i < argc; ++i) o.command += (i ? " " : "") + std::string(argv[i]);
  o.plot_script = std::filesystem::path(PFSPH_SOURCE_DIR) / "tools" / "sliding_plot.py";
  o.log = [](const std::string& m) { std::cerr << m << std::endl; };
  if (manifest) {
    std::filesystem::create_directories(out);
    const std::string text = sl::manifest(spec, out, std::filesystem::canonical("/proc/self/exe"), threads, retry);
    pfsph::io::write_atomically(out / "manifest.txt", [&](std::ostream& f) { f << text; });
    std::cout << text;
    std::cerr << "manifest of " << std::count(text.begin(), text.end(), '\n') << " run(s) written to "
              << (out / "manifest.txt").string() << std::endl;
    return 0;
  }
  if (collect) {
    const auto sum = sl::collect(spec, out, o.command, o.plot_script, std::cerr);
    return sum.done == sum.total ? 0 : 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!only.empty()) {
    const auto it = std::find_if(spec.runs.begin(), spec.runs.end(), [&](const auto& r) { return r.id == only; });
    if (it == spec.runs.end()) throw std::invalid_argument("sweep " + file + " has no run '" + only + "'");
    const auto st = sl::run_one(spec, *it, out, o);
    return st == sl::RunStage::done ? 0 : st == sl::RunStage::interrupted ? 130 : 1;
  }
  const auto sum = sl::run_sweep(spec, out, o, std::cerr);
  if (g_stop.load()) return 130;
  return sum.done == sum.total ? 0 : 1;
}

/// `pfsph contact-angles FILE`: the three contact-angle measures of the drop in a checkpoint. The scene the
/// checkpoint records gives the box, the particle mass, h, the kernel constant and the default wall surface.
struct AnglesCommand {
  std::string file, downhill = "x";
  std::optional<double> wall_surface;
  int sectors = 16;
  std::vector<double> band;
  std::string deviation = "scaled";
  bool no_mirror = false;
};

int run_contact_angles(const AnglesCommand& a) {
  const std::string what = "checkpoint " + a.file;
  pfsph::io::Checkpoint c = pfsph::io::read_checkpoint(a.file);
  const std::string recorded = pfsph::io::resolved_part(c.scene);
  if (recorded.empty())
    throw std::invalid_argument(what +
                                " holds no record of its scene (box, mass, kernel), so its drop cannot be "
                                "measured");
  const pfsph::io::Scene scene = pfsph::io::parse_scene(recorded, what);
  const pfsph::ParticleSet& p = c.state.particles;
  const std::size_t nfluid = p.count(pfsph::Kind::fluid);
  if (nfluid == 0) throw std::invalid_argument(what + " holds no fluid particles: there is no drop to measure");

  pfsph::LocalAngleOptions lo;
  std::string wall_from = "--wall-surface";
  if (a.wall_surface) {
    lo.wall_surface = *a.wall_surface;
  } else {  // a plate with its solid below the surface has the fluid above it
    std::vector<std::size_t> plates;
    for (std::size_t g = 0; g < scene.generators.size(); ++g)
      if (scene.generators[g].type == "plate" && scene.generators[g].side == "below") plates.push_back(g);
    if (plates.size() != 1 || scene.generators[plates[0]].velocity[2] != 0.0)
      throw std::invalid_argument(what + "'s scene has " + std::to_string(plates.size()) +
                                  (plates.size() == 1 ? " plate with the fluid above it, moving normal to its surface"
                                                      : " plates with the fluid above them") +
                                  ": give the wall's surface height with --wall-surface Z");
    lo.wall_surface = scene.generators[plates[0]].surface;
    wall_from = "plate particles." + std::to_string(plates[0]);
  }
  lo.sectors = a.sectors;
  if (!a.band.empty()) {
    lo.band_lo = a.band[0];
    lo.band_hi = a.band[1];
  }
  lo.downhill = a.downhill == "y" ? pfsph::Vec3::UnitY() : pfsph::Vec3::UnitX();
  lo.deviation = a.deviation == "line"             ? pfsph::Deviation::line
                 : a.deviation == "line-curvature" ? pfsph::Deviation::line_curvature
                                                   : pfsph::Deviation::scaled;
  lo.mirror = !a.no_mirror;
  const auto& mp = scene.run.params;
  lo.h = mp.h;
  lo.kernel = mp.kernel_constant;
  const pfsph::model::Box& box = scene.run.box;
  // the local measure may fail on a drop the others still measure (a band above a flat drop's top, a profile
  // that does not reach the wall): then the others are printed, the reason named, and the exit status is 1
  pfsph::LocalAngles la;
  std::string local_failed;
  try {
    la = pfsph::local_contact_angles(p, box, mp.mass, lo);
  } catch (const std::invalid_argument& e) {
    local_failed = e.what();
    const auto fluid = pfsph::fluid_slots(p);
    la.rho_bulk = pfsph::bulk_density(p, fluid);
  }

  pfsph::ContactAngleOptions co;
  co.wall_surface = lo.wall_surface;
  co.downhill = lo.downhill;
  co.rho_bulk = la.rho_bulk;  // the same bulk density for every measure
  co.part = pfsph::DropPart::front;
  const pfsph::DropShape front = pfsph::sessile_drop_shape(p, box, mp.mass, co);
  co.part = pfsph::DropPart::rear;
  const pfsph::DropShape rear = pfsph::sessile_drop_shape(p, box, mp.mass, co);
  co.part = pfsph::DropPart::whole;
  const pfsph::DropShape whole = pfsph::sessile_drop_shape(p, box, mp.mass, co);

  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "checkpoint: " << a.file << " (scene " << scene.name << ", step " << c.state.step << ", t = " << c.state.time
    << ")\n"
    << "fluid: " << nfluid << " particles, rho_bulk " << la.rho_bulk << "; wall surface z = " << lo.wall_surface << " ("
    << wall_from << "); downhill +" << a.downhill << "\n";
  if (local_failed.empty()) {
    o << "contact line centre (x, y) = (" << la.base_centre[0] << ", " << la.base_centre[1] << "), drop top " << la.top
      << " h above the wall; band [" << lo.band_lo << ", " << lo.band_hi << "] h, " << la.bands
      << " band(s) for the spread; profile model " << a.deviation << ", mirror images " << (lo.mirror ? "on" : "off")
      << "\n\n"
      << "local contact angles (core/contact_line.hpp), phi counter-clockwise about +z from downhill:\n"
      << std::setw(10) << "phi_deg" << std::setw(12) << "theta_deg" << std::setw(11) << "radius_h" << std::setw(12)
      << "spread_deg"
      << "\n";
    for (const auto& s : la.sectors)
      o << std::setw(10) << s.phi << std::setw(12) << s.theta << std::setw(11) << s.radius << std::setw(12) << s.spread
        << "\n";
    o << "\n"
      << "theta_max      " << std::setw(8) << la.theta_max << " deg at phi " << la.phi_max << "  (band spread "
      << la.spread_max << ")\n"
      << "theta_min      " << std::setw(8) << la.theta_min << " deg at phi " << la.phi_min << "  (band spread "
      << la.spread_min << ")\n"
      << "front (phi 0)  " << std::setw(8) << la.theta_front << " deg  (band spread " << la.spread_front << ")\n"
      << "rear (phi 180) " << std::setw(8) << la.theta_rear << " deg  (band spread " << la.spread_rear << ")\n"
      << "band spread    " << std::setw(8) << std::max({la.spread_max, la.spread_min, la.spread_front, la.spread_rear})
      << " deg (largest of the above)\n\n";
  } else {
    o << "\nlocal contact angles (core/contact_line.hpp): not measured: " << local_failed << "\n\n";
  }
  o << "half-dome sphere fit (core/drop_shape.hpp): front " << front.theta_fit << " deg, rear " << rear.theta_fit
    << " deg\n"
    << "whole drop (core/drop_shape.hpp): sphere fit " << whole.theta_fit << " deg, cap of height and volume "
    << whole.theta_cap << " deg\n";
  // the walls' force on the drop (core/wall_force.hpp), from a force pass of the checkpoint's state; the plates'
  // regions (the backstop, Morris's depths) come from building the recorded scene's particles once more
  try {
    pfsph::io::Scene walls = scene;
    (void)pfsph::io::build_particles(walls);
    pfsph::Simulation sim(walls.run, p, pfsph::make_backend(pfsph::BackendKind::optimized, 1));
    sim.restore(c.state);
    pfsph::WallForceOptions wo;
    wo.wall_surface = lo.wall_surface;
    wo.downhill = lo.downhill;
    wo.mass = mp.mass;
    const pfsph::WallForce w =
        pfsph::wall_force_on_drop(sim.particles(), sim.forces().a_wall, sim.body_force(), box, wo);
    const double weight = mp.mass * static_cast<double>(nfluid) * sim.gravity().dot(lo.downhill);
    auto part = [&](const char* name, const pfsph::WallForcePart& f) {
      o << "  " << std::left << std::setw(26) << name << std::right << " downhill " << std::setw(10) << f.downhill
        << "  across " << std::setw(10) << f.across << "  normal " << std::setw(10) << f.normal << "  (" << f.particles
        << " particles)\n";
    };
    o << std::setprecision(5) << "\nthe walls' force on the drop (core/wall_force.hpp; m h/t^2; the viscous and noise "
      << "parts from the checkpoint's velocities):\n";
    part("total", w.total);
    part("within 1 h of the line", w.contact_line);
    part("interior of the base", w.interior);
    o << "  footprint " << w.footprint << " particles, width " << w.width << " h across the slope, length " << w.length
      << " h; weight's downhill component M g . downhill = " << weight;
    if (weight != 0.0) o << "; hold -F . downhill / that = " << -w.total.downhill / weight;
    o << "\n" << std::setprecision(2);
  } catch (const std::exception& e) {  // a scene whose particles cannot be rebuilt (a CSV gone), a bad state
    o << "\nthe walls' force on the drop (core/wall_force.hpp): not measured: " << e.what() << "\n";
  }
  if (!local_failed.empty()) {
    std::cout << o.str();
    std::cerr << "error: local contact angles not measured: " << local_failed << "\n";
    return 1;
  }
  o << "\naccuracy on lattice caps (core/contact_line.hpp, defaults): the method's own error within 3 deg in every "
       "sector on near-continuum fills of spherical (60-120 deg), sheared, ellipsoidal and linear theta(phi) caps; "
       "one fill on the fluid's lattice is off by up to 5-11 deg in its worst sector (where its surface falls between "
       "lattice layers), the mean over 16 fills within 3.1 deg: average over frames; a half-dome fit reads about half "
       "of a contact-line lean\n";
  std::cout << o.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pfsph: pairwise-force SPH for droplet and film flow on fracture surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", pfsph::io::build_version() + " (" + pfsph::io::build_description() + ")");

  std::string scene_file, backend = "optimized", output, restart;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;

  auto* run =
      app.add_subcommand("run", "Run a scene: writes VTU/PVD frames, series.csv, checkpoints into the output folder");
  run->add_option("scene", scene_file, "Scene file (TOML)")->required();
  run->add_option("--set", sets, "Override a scene key: section.key=value (repeatable)");
  run->add_option("--backend", backend, "optimized (default: cell lists + OpenMP) or reference (all pairs, serial)")
      ->check(CLI::IsMember({"reference", "optimized"}));
  run->add_option(
         "--threads", threads,
         "Threads for the optimised backend (default: OMP_NUM_THREADS, else every core; the reference is serial)")
      ->check(thread_count());
  run->add_option("--output", output, "Output folder (default: output/<scene name>)");
  run->add_option("--restart", restart,
                  "Continue from a checkpoint written by a run of this scene (every value the state depends on must "
                  "be the same; output.*, run.steps and run.end_time may change)");
  std::vector<std::string> allow_change;
  run->add_option("--allow-change", allow_change,
                  "With --restart: let this scene key (section.key, as in pfsph check) differ from the checkpoint's "
                  "run; recorded in run.toml and series.csv (repeatable)");
  bool force = false;
  run->add_flag("--force", force,
                "Replace an output folder that holds another run (a different scene or seed); only pfsph's own "
                "files are removed");
  run->add_flag("--quiet", quiet, "No progress line");

  auto* check = app.add_subcommand(
      "check", "Validate a scene and print it resolved, with particle counts, effects and dt bounds");
  check->add_option("scene", scene_file, "Scene file (TOML)")->required();
  check->add_option("--set", sets, "Override a scene key: section.key=value (repeatable)");
  check->add_option("--threads", threads, "Threads of the first force pass (default: OMP_NUM_THREADS, else every core)")
      ->check(thread_count());

  std::string export_dir;
  auto* exporter = app.add_subcommand(
      "export-lammps",
      "Write a scene as a LAMMPS run of the same model for pfsph-lammps: DIR/data.lammps (particles, types, box), "
      "DIR/in.lammps (input script) and DIR/scene.toml (the resolved scene the pair style reads); schedules, "
      "settling, an adaptive dt and lambda != 1/2 are refused by name");
  exporter->add_option("scene", scene_file, "Scene file (TOML)")->required();
  exporter->add_option("dir", export_dir, "Folder to write (created)")->required();
  exporter->add_option("--set", sets, "Override a scene key: section.key=value (repeatable)");
  bool export_force = false;
  exporter->add_flag("--force", export_force,
                     "Replace files in DIR that pfsph export-lammps did not write, or changed since, or another "
                     "scene's export; other files stay");
  exporter
      ->add_option("--threads", threads,
                   "Threads of pfsph's start-up checks (default: OMP_NUM_THREADS, else every core)")
      ->check(thread_count());

  auto* keys = app.add_subcommand("keys", "Print the reference of every scene key (Markdown, docs/scene-keys.md)");

  pfsph::bench::Options bo;
  std::string bench_backend = "optimized";
  std::vector<std::string> bench_effects;
  auto* bench = app.add_subcommand(
      "bench",
      "Time whole steps on a bulk liquid at n = 39.2 and print RESULT lines (JSON); with no options: N ~ 1e5, "
      "pressure+viscosity+cohesion, on every core and then on one");
  bench->add_option("--n", bo.n, "Fluid particles (the nearest fcc block is used)")->check(CLI::PositiveNumber);
  bench->add_option("--threads", bo.threads, "Threads (default: OMP_NUM_THREADS, else every core)")
      ->check(thread_count());
  bench->add_option("--reps", bo.reps, "Timed repeats (median, min, max are reported)")->check(CLI::PositiveNumber);
  bench->add_option("--steps", bo.steps, "Steps per repeat (default: about one second's worth)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--backend", bench_backend, "optimized or reference")
      ->check(CLI::IsMember({"reference", "optimized"}));
  bench->add_option("--effects", bench_effects, "Effects (default: pressure viscosity cohesion)")->delimiter(',');
  bench->add_flag("--walls", bo.walls, "A plate under the liquid (periodic x, y; adhesion acts if enabled)");
  bench->add_option("--label", bo.label, "Label of the RESULT line");
  bench
      ->add_option("--kT", bo.kT,
                   "Thermal energy when noise is on (default 1e-4; 0 runs the noise loop at zero amplitude)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--skin", bo.skin, "Verlet skin of the optimised backend, in h (default 0.1)")
      ->check(CLI::NonNegativeNumber);
  std::string bench_distribution = "gaussian", bench_wall_velocity = "wall";
  bench
      ->add_option("--wall-velocity", bench_wall_velocity,
                   "With --walls: the plate's wall velocity option, wall (default), mirrored or morris")
      ->check(CLI::IsMember({"wall", "mirrored", "morris"}));
  bench->add_option("--noise-distribution", bench_distribution, "Variates of the noise: gaussian (default) or uniform")
      ->check(CLI::IsMember({"gaussian", "uniform"}));

  // `verify` and `manufactured` run a suite of cases through one driver (suite/driver.hpp)
  SuiteCommand verify_cmd(
      app, pfsph::verify::verification_suite(),
      "Run the verification cases (docs/reports/verification.md): CASE.json, CSV and a plot per case; the "
      "full mode regenerates docs/reports/verification.md. Exits non-zero when a case fails.");
  SuiteCommand manufactured_cmd(
      app, pfsph::manufactured::suite(),
      "Run the manufactured and analytic-solution cases (docs/reports/manufactured.md): operator accuracy and "
      "convergence "
      "orders, integrator order, Poiseuille, Couette, hydrostatic column. The full mode regenerates "
      "docs/reports/manufactured.md. Exits non-zero when a case fails.");
  SuiteCommand hard_cmd(
      app, pfsph::hard::suite(),
      "Run the hard cases (docs/reports/hard-cases.md): time steps at and beyond the stability bound, extreme "
      "parameters, random and degenerate starts, the Mach limit, a long closed run. The full mode "
      "regenerates docs/reports/hard-cases.md. Exits non-zero when a case fails.");
  SuiteCommand study_cmd(
      app, pfsph::study::suite(),
      "Measure what accuracy costs in time (docs/reports/accuracy-cost.md): error against wall time for "
      "resolution, time step, kernel constant, backend and run length. The full mode regenerates "
      "docs/reports/accuracy-cost.md. Exits non-zero when a case fails.");

  std::string sweep_file, sweep_run, sweep_out;
  int sweep_threads = 0;
  bool sweep_manifest = false, sweep_collect = false, sweep_retry = false;
  auto* sweep = app.add_subcommand(
      "sweep",
      "Expand a sweep file into runs and run them (resumable: a finished run is never redone), then collect "
      "results.csv, the Podgorski fits and the report (docs/reports/sliding-drops.md)");
  sweep->add_option("sweep", sweep_file, "Sweep file (TOML; sweeps/)")->required();
  sweep->add_flag("--manifest", sweep_manifest,
                  "Write OUTPUT/manifest.txt, one command per run not done (GNU Parallel, a Slurm array), and "
                  "print it; run nothing");
  sweep->add_option("--run", sweep_run, "Run only this run (what a manifest line does); resumes from its checkpoint");
  sweep->add_flag("--collect", sweep_collect, "Run nothing: collect the results and write the report");
  sweep->add_flag("--retry-failed", sweep_retry, "Run failed runs again from scratch (default: report and skip them)");
  bool sweep_remeasure = false;
  sweep->add_flag("--remeasure", sweep_remeasure,
                  "Measure done runs again from their final checkpoints (after a change of the analysis; no steps)");
  sweep->add_option("--output", sweep_out, "Output folder (default: the sweep's output key)");
  sweep->add_option("--threads", sweep_threads, "Threads per run (default: the sweep's threads key)")
      ->check(thread_count());

  AnglesCommand angles_o;
  auto* angles = app.add_subcommand(
      "contact-angles",
      "Measure the drop in a checkpoint: local contact angles around the contact line (theta per sector, max, min, "
      "front, rear, band spread), the half-dome sphere fits' front and rear, the whole drop's sphere-fit and cap "
      "angles, and the walls' force on the drop (total, within 1 h of the contact line, under the base's interior)");
  angles->add_option("checkpoint", angles_o.file, "Checkpoint written by pfsph run (checkpoint.pfc)")->required();
  angles->add_option("--wall-surface", angles_o.wall_surface,
                     "Height of the wall surface, fluid above it (default: the scene's plate, if it has exactly one "
                     "with the fluid above)");
  angles->add_option("--sectors", angles_o.sectors, "Azimuthal sectors (even, >= 4; default 16)");
  angles->add_option("--band", angles_o.band, "Band of the profile fit above the wall, LO HI in h (default 0.3 1.3)")
      ->expected(2);
  angles
      ->add_option("--profile-model", angles_o.deviation,
                   "A sector's departure from the mean profile: scaled (default), line (the measure before "
                   "2026-12-24, with --no-mirror --band 0.5 1.5), line-curvature")
      ->check(CLI::IsMember({"scaled", "line", "line-curvature"}));
  angles->add_flag("--no-mirror", angles_o.no_mirror,
                   "The density field without the fluid's mirror images in the wall plane (the measure before "
                   "2026-12-24)");
  angles->add_option("--downhill", angles_o.downhill, "Direction of phi = 0, the front: x (default) or y")
      ->check(CLI::IsMember({"x", "y"}));

  const CLI::App& app_c = app;
  const auto commands = app_c.get_subcommands(std::function<bool(const CLI::App*)>{});
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->get_name() == argv[1]; })) {
    std::string names;  // CLI11 says only "A subcommand is required"
    for (const auto* c : commands) names += (names.empty() ? "" : ", ") + c->get_name();
    std::cerr << "error: '" << argv[1] << "' is not a pfsph command (commands: " << names << ")" << std::endl;
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every refused command line exits 2, as every refused input does
    // (CLI11's own codes, 105 to 113, are not documented to users: README.md lists pfsph's)
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (keys->parsed()) {
      std::cout << pfsph::io::scene_keys_markdown();
      return 0;
    }
    if (bench->parsed()) {
      bo.backend = pfsph::parse_backend(bench_backend);
      bo.noise_distribution = pfsph::model::parse_noise_distribution(bench_distribution);
      bo.wall_velocity = pfsph::model::parse_wall_velocity(bench_wall_velocity);
      if (!bench_effects.empty()) bo.effects = pfsph::model::EffectSet::from_names(bench_effects);
      const auto r = pfsph::bench::run(bo);
      std::cout << pfsph::bench::result_line(r) << std::endl;
      if (bench->count("--threads") == 0 && r.threads > 1 && bo.backend == pfsph::BackendKind::optimized) {
        bo.threads = 1;  // the same case on one core: the parallel efficiency
        std::cout << pfsph::bench::result_line(pfsph::bench::run(bo)) << std::endl;
      }
      return 0;
    }
    for (SuiteCommand* sc : {&verify_cmd, &manufactured_cmd, &hard_cmd, &study_cmd})
      if (sc->parsed()) return sc->run(argc, argv);
    if (angles->parsed()) return run_contact_angles(angles_o);
    if (exporter->parsed()) {
      const auto steps = pfsph::runs::export_lammps(
          pfsph::io::load_scene(scene_file, sets), export_dir,
          [](const std::string& m) { std::cerr << m << std::endl; }, export_force, threads);
      std::cout << "wrote " << export_dir << "/{in.lammps,data.lammps,scene.toml}: run with pfsph-lammps -in in.lammps "
                << "in that folder (" << steps << " steps)" << std::endl;
      return 0;
    }
    if (sweep->parsed())
      return run_sweep_command(argc, argv, sweep_file, sweep_run, sweep_out, sweep_threads, sweep_manifest,
                               sweep_collect, sweep_retry, sweep_remeasure);
    if (run->parsed()) {  // from here on a signal asks for a checkpoint instead of killing the run
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
    }
    auto log = [&](const std::string& m) { std::cerr << m << std::endl; };
    pfsph::runs::Run r =
        pfsph::runs::open(pfsph::io::load_scene(scene_file, sets), {pfsph::parse_backend(backend), threads}, log);
    pfsph::Simulation& sim = *r.sim;

    if (check->parsed()) {
      sim.initialize();
      print_check(r.scene, sim, r.backend);
      return 0;
    }

    for (const auto& w : r.scene.warnings) log("warning: " + w);
    const std::filesystem::path outdir =
        output.empty() ? std::filesystem::path("output") / r.scene.name : std::filesystem::path(output);
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    if (!allow_change.empty() && restart.empty())
      throw std::invalid_argument("--allow-change " + allow_change.front() +
                                  ": only a restart (--restart) has "
                                  "earlier values to change");
    if (!restart.empty()) {
      pfsph::runs::resume(r, restart, allow_change);
      if (sim.done()) {
        log("nothing to do: " + restart + " is at step " + std::to_string(sim.step_index()) +
            ", the end of this run (raise " + (r.scene.run.end_time ? "run.end_time" : "run.steps") +
            " to continue it); " + outdir.string() + " is left as it was");
        return 0;
      }
      log("restarted from " + restart + " at step " + std::to_string(sim.step_index()));
      for (const auto& c : r.changes) log("changed at this restart: " + c.text());
    }
    const pfsph::io::Provenance prov = pfsph::runs::provenance(r, scene_file, command, pfsph::io::utc_now());
    Progress progress(quiet);
    const auto outcome = pfsph::runs::execute(r, outdir, prov, {&progress}, &g_stop, force);
    if (outcome == pfsph::Simulation::Outcome::interrupted) {
      const std::string cp = pfsph::io::RunOutput::checkpoint_in(outdir).string();
      std::cerr << "interrupted at step " << sim.step_index() << ": checkpoint written to " << cp
                << " (continue with --restart " << cp << ")" << std::endl;
      return 130;
    }
    std::cerr << "output written to " << outdir.string() << std::endl;
    return 0;
  } catch (const pfsph::InvariantViolation& e) {  // runs::execute says what it saved
    std::cerr << "error: invariant violated: " << e.what() << std::endl;
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
}
