// The pfsph program end to end: check on every shipped scene, a run's files, exact restart through
// the checkpoint file, SIGTERM writes a checkpoint, a diverging run leaves the last good state,
// bad input leaves existing output alone, contact-angles measures a checkpoint's drop.
#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "io/checkpoint.hpp"
#include "runs/lammps_export.hpp"
#include "runs/run.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
namespace fs = std::filesystem;

namespace {

const std::string bin = PFSPH_BINARY;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pfsph_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& args, std::string* out = nullptr) { return test::run_command(bin + " " + args, out); }

std::string data(const std::string& f) { return test::source_path("tests/data/" + f); }

bool same_particles(const ParticleSet& a, const ParticleSet& b) {
  return a.x == b.x && a.v == b.v && a.a == b.a && a.rho == b.rho && a.P == b.P && a.image == b.image;
}

}  // namespace

BOOST_AUTO_TEST_CASE(check_passes_on_every_shipped_scene) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(test::source_path("scenes"))) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    std::string out;
    BOOST_TEST_CONTEXT(e.path().filename().string() << "\n" << out) {
      BOOST_TEST(run("check " + e.path().string(), &out) == 0);
      BOOST_TEST(out.find("warning:") == std::string::npos, out);
    }
  }
  BOOST_TEST(n >= 2u);
}

BOOST_AUTO_TEST_CASE(a_run_writes_its_files_with_provenance) {
  const fs::path d = fresh("files");
  std::string out;
  BOOST_TEST_REQUIRE(run("run " + data("tiny.toml") + " --quiet --output " + d.string(), &out) == 0, out);
  for (const char* f : {"run.toml", "series.csv", "particles.pvd", "checkpoint.pfc", "frames/frame_000000000.vtu",
                        "frames/frame_000000010.vtu", "frames/frame_000000020.vtu", "csv/frame_000000020.csv"})
    BOOST_TEST(fs::exists(d / f), f);
  const std::string series = slurp(d / "series.csv");
  BOOST_TEST(series.find("# pfsph version: ") != std::string::npos);
  BOOST_TEST(series.find("# seed: 5") != std::string::npos);
  BOOST_TEST(series.find("step,time,dt,phase,E_kin") != std::string::npos);
  std::size_t rows = 0;
  std::istringstream s(series);
  for (std::string l; std::getline(s, l);)
    if (!l.empty() && std::isdigit(static_cast<unsigned char>(l[0]))) ++rows;
  BOOST_TEST(rows == 5u);  // steps 0, 5, 10, 15, 20
  const std::string toml = slurp(d / "run.toml");
  BOOST_TEST(toml.find("# backend: optimized") != std::string::npos);  // the default
  BOOST_TEST(toml.find("rho0 = 37.7") != std::string::npos);           // resolved, not the default text
  BOOST_TEST(slurp(d / "particles.pvd").find("frame_000000020.vtu") != std::string::npos);
  // the CSV state reads back as a scene's particles
  const fs::path d2 = fresh("csvback");
  fs::create_directories(d2);
  std::ofstream(d2 / "s.toml")
      << "[domain]\nlo=[0,0,0]\nhi=[2.3364759,2.3364759,2.3364759]\nperiodic=[true,true,true]\n"
         "[physics]\neffects=[\"pressure\"]\n[run]\nsteps=1\n[[particles]]\ntype=\"csv\"\nfile=\""
      << (d / "csv/frame_000000020.csv").string() << "\"\n";
  BOOST_TEST(run("check " + (d2 / "s.toml").string(), &out) == 0, out);
  BOOST_TEST(out.find("particles: 500 (fluid 500") != std::string::npos, out);
  fs::remove_all(d);
  fs::remove_all(d2);
}

BOOST_AUTO_TEST_CASE(static_walls_are_written_once) {
  const fs::path d = fresh("walls");
  std::string out;
  BOOST_TEST_REQUIRE(run("run " + data("wall-drop.toml") + " --quiet --output " + d.string(), &out) == 0, out);
  BOOST_TEST(fs::exists(d / "frames/walls.vtu"));
  const std::string pvd = slurp(d / "particles.pvd");
  BOOST_TEST(pvd.find("part=\"1\" file=\"frames/walls.vtu\"") != std::string::npos);
  // frames hold the fluid only: much smaller than the walls file
  BOOST_TEST(fs::file_size(d / "frames/frame_000000003.vtu") < fs::file_size(d / "frames/walls.vtu"));
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(restart_through_the_checkpoint_file_is_exact) {
  const fs::path full = fresh("full"), half = fresh("half");
  std::string out;
  BOOST_TEST_REQUIRE(run("run " + data("tiny.toml") + " --quiet --output " + full.string(), &out) == 0, out);
  BOOST_TEST_REQUIRE(
      run("run " + data("tiny.toml") + " --quiet --set run.steps=10 --output " + half.string(), &out) == 0, out);
  BOOST_TEST_REQUIRE(run("run " + data("tiny.toml") + " --quiet --restart " + (half / "checkpoint.pfc").string() +
                             " --output " + half.string(),
                         &out) == 0,
                     out);
  const auto a = io::read_checkpoint(full / "checkpoint.pfc"), b = io::read_checkpoint(half / "checkpoint.pfc");
  BOOST_TEST(a.state.step == 20u);
  BOOST_TEST(b.state.step == 20u);
  BOOST_TEST(a.state.time == b.state.time);
  BOOST_TEST(same_particles(a.state.particles, b.state.particles));
  // the restarted series continues without duplicate rows
  const std::string series = slurp(half / "series.csv");
  BOOST_TEST(series.find("\n10,") != std::string::npos);
  BOOST_TEST(series.find("\n10,") == series.rfind("\n10,"));
  BOOST_TEST(series.find("\n20,") != std::string::npos);
  // a checkpoint of another seed is refused
  BOOST_TEST(run("run " + data("tiny.toml") + " --quiet --set scene.seed=6 --restart " +
                     (half / "checkpoint.pfc").string() + " --output " + fresh("seed").string(),
                 &out) == 2);
  BOOST_TEST(out.find("seed") != std::string::npos);
  fs::remove_all(full);
  fs::remove_all(half);
}

BOOST_AUTO_TEST_CASE(restart_is_exact_on_both_backends_and_for_a_drop_on_a_plate) {
  // The optimised backend's lists are part of the checkpoint (their anchor positions), so a restart
  // sums every pair in the same order as the uninterrupted run, whatever step the lists were built at.
#ifdef PFSPH_INSTRUMENTED
  const std::string total = "24", part = "11";  // -O0 builds: the reference backend costs ~2 s a step under gcov
#else
  const std::string total = "40", part = "17";
#endif
  for (const char* backend : {"reference", "optimized"}) {
    const fs::path full = fresh(std::string("full_") + backend), half = fresh(std::string("half_") + backend);
    const std::string common = " --quiet --backend " + std::string(backend) + " --set run.steps=" + total;
    std::string out;
    BOOST_TEST_REQUIRE(run("run " + data("wall-drop.toml") + common + " --output " + full.string(), &out) == 0, out);
    BOOST_TEST_REQUIRE(run("run " + data("wall-drop.toml") + " --quiet --backend " + backend +
                               " --set run.steps=" + part + " --output " + half.string(),
                           &out) == 0,
                       out);
    BOOST_TEST_REQUIRE(run("run " + data("wall-drop.toml") + common + " --restart " +
                               (half / "checkpoint.pfc").string() + " --output " + half.string(),
                           &out) == 0,
                       out);
    const auto a = io::read_checkpoint(full / "checkpoint.pfc"), b = io::read_checkpoint(half / "checkpoint.pfc");
    BOOST_TEST(b.state.step == std::stoul(total));
    BOOST_TEST(same_particles(a.state.particles, b.state.particles), backend);
    BOOST_TEST((std::string(backend) == "reference") == b.list_anchor.empty());
    fs::remove_all(full);
    fs::remove_all(half);
  }
}

BOOST_AUTO_TEST_CASE(bench_prints_result_lines) {
  // `pfsph bench` is a contract with ../shared/peers: one RESULT {json} line per configuration.
  std::string out;
  BOOST_TEST_REQUIRE(run("bench --n 500 --threads 1 --reps 2 --steps 2", &out) == 0, out);
  BOOST_TEST(out.rfind("RESULT {", 0) == 0u, out);
  for (const char* key : {"\"code\": \"pfsph\"", "\"label\": \"bulk pressure+viscosity+cohesion\"",
                          "\"par\": \"serial\"", "\"cores\": 1", "\"N\": 500", "\"nn\": ", "\"t_step_med_s\": ",
                          "\"t_step_min_s\": ", "\"t_step_max_s\": ", "\"passes\": 2", "\"reps\": 2"})
    BOOST_TEST(out.find(key) != std::string::npos, key);
  BOOST_TEST(std::count(out.begin(), out.end(), '\n') == 1);
  BOOST_TEST_REQUIRE(run("bench --n 500 --backend reference --reps 1 --steps 2 --walls --effects "
                         "pressure,adhesion --label mine",
                         &out) == 0,
                     out);
  BOOST_TEST(out.find("\"label\": \"mine\"") != std::string::npos, out);
  BOOST_TEST(out.find("\"backend\": \"reference\"") != std::string::npos, out);
  BOOST_TEST(out.find("\"walls\": true") != std::string::npos, out);
  BOOST_TEST(run("bench --effects pressure,magnetism", &out) == 2, out);
  BOOST_TEST(out.find("magnetism") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(sigterm_writes_a_checkpoint) {
  const fs::path d = fresh("term");
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string scene = data("tiny.toml"), out = d.string();
    execl(bin.c_str(), bin.c_str(), "run", scene.c_str(), "--quiet", "--set", "run.steps=1000000", "--output",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // wait until the run has started writing (series rows), then ask it to stop as a scheduler would
  for (int k = 0; k < 2400 && !(fs::exists(d / "series.csv") && fs::file_size(d / "series.csv") > 2000); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  BOOST_TEST(WIFEXITED(status));
  BOOST_TEST(WEXITSTATUS(status) == 130);
  BOOST_TEST_REQUIRE(fs::exists(d / "checkpoint.pfc"));
  const auto c = io::read_checkpoint(d / "checkpoint.pfc");
  BOOST_TEST(c.state.step > 0u);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(divergence_leaves_the_last_good_state) {
  const fs::path d = fresh("diverge");
  std::string out;
  const int rc = run("run " + data("tiny.toml") +
                         " --quiet --set integrator.dt=3.0 --set integrator.force=true --output " + d.string(),
                     &out);
  BOOST_TEST(rc == 3, out);
  BOOST_TEST(out.find("invariant violated: step ") != std::string::npos, out);
  BOOST_TEST(out.find("particle ") != std::string::npos);
  for (const char* f : {"last_good.pfc", "last_good.vtu", "last_good.csv", "failure.txt", "series.csv"})
    BOOST_TEST(fs::exists(d / f), f);
  const auto c = io::read_checkpoint(d / "last_good.pfc");
  for (const auto& x : c.state.particles.x) BOOST_TEST_REQUIRE(x.allFinite());
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(bad_input_is_refused_and_existing_output_kept) {
  const fs::path d = fresh("keep");
  std::string out;
  BOOST_TEST_REQUIRE(run("run " + data("tiny.toml") + " --quiet --set run.steps=5 --output " + d.string(), &out) == 0,
                     out);
  const std::string before = slurp(d / "series.csv");
  BOOST_TEST(run("run " + data("tiny.toml") + " --quiet --set physics.viscosity=-1 --output " + d.string(), &out) == 2);
  BOOST_TEST(out.find("physics.viscosity") != std::string::npos, out);
  BOOST_TEST(slurp(d / "series.csv") == before);
  BOOST_TEST(run("run " + data("tiny.toml") + " --set integrator.dt=0.2 --output " + d.string(), &out) == 2);
  BOOST_TEST(out.find("exceeds the sound-speed bound") != std::string::npos, out);
  BOOST_TEST(slurp(d / "series.csv") == before);
  BOOST_TEST(run("run /nonexistent.toml", &out) == 2);
  BOOST_TEST(out.find("cannot open") != std::string::npos);
  BOOST_TEST(run("run " + data("tiny.toml") + " --backend gpu", &out) != 0);
  BOOST_TEST(run("frobnicate", &out) != 0);
  BOOST_TEST(run("--help", &out) == 0);
  BOOST_TEST(out.find("run") != std::string::npos);
  BOOST_TEST(out.find("check") != std::string::npos);
  fs::remove_all(d);
}

namespace {
/// The number after the first `label` in `out` (NaN when absent).
double value_after(const std::string& out, const std::string& label) {
  const auto at = out.find(label);
  if (at == std::string::npos) return std::nan("");
  std::istringstream s(out.substr(at + label.size()));
  double v = std::nan("");
  s >> v;
  return s ? v : std::nan("");
}
}  // namespace

BOOST_AUTO_TEST_CASE(contact_angles_measures_the_drop_of_a_checkpoint) {
  // A 90-degree lattice cap of radius 3 h (tests/helpers.hpp, the cap of tests/test_contact_line.cpp) read
  // from CSV onto pfsph's plate, one step run: the checkpoint's drop is that cap. This fill (the lattice at
  // its unshifted offset) reads 89.56 degrees in every sector; 1.5 degrees is this fill's
  // bound, not the measure's (a fill at another offset can be 5-11 degrees off, core/contact_line.hpp).
  const fs::path d = fresh("angles");
  fs::create_directories(d);
  {
    const ParticleSet cap = test::lattice_cap(90.0, 3.0);
    std::ofstream csv(d / "cap.csv");
    csv << "x,y,z\n" << std::setprecision(17);
    for (std::size_t i = 0; i < cap.size(); ++i)
      if (cap.is_fluid(i)) csv << cap.x[i][0] << "," << cap.x[i][1] << "," << cap.x[i][2] << "\n";
  }
  const std::string head =
      "[domain]\nlo=[-4.5,-4.5,-1.5]\nhi=[4.5,4.5,4.5]\nperiodic=[false,false,false]\n[physics]\n"
      "effects=[\"pressure\",\"cohesion\",\"adhesion\"]\ns_sf_ratio=0.5\n[run]\nsteps=1\n[output]\nvtu=false\n"
      "[[particles]]\ntype=\"plate\"\nsurface=0.0\n";
  std::ofstream(d / "cap.toml") << "[scene]\nname=\"cap\"\n"
                                << head << "[[particles]]\ntype=\"csv\"\nfile=\"cap.csv\"\n";
  std::ofstream(d / "plate.toml") << "[scene]\nname=\"plate\"\n" << head;
  std::string out;
  BOOST_TEST_REQUIRE(run("run " + (d / "cap.toml").string() + " --quiet --output " + (d / "cap").string(), &out) == 0,
                     out);
  const std::string cp = (d / "cap" / "checkpoint.pfc").string();
  BOOST_TEST_REQUIRE(run("contact-angles " + cp + " --sectors 12", &out) == 0, out);
  BOOST_TEST_MESSAGE(out);
  // the table: one row per sector, phi every 30 degrees, the contact line at the cap's base radius 3 h
  std::istringstream lines(out.substr(out.find("spread_deg")));
  std::string line;
  std::getline(lines, line);
  int rows = 0;
  for (double phi, theta, radius, spread; std::getline(lines, line) && !line.empty(); ++rows) {
    std::istringstream r(line);
    BOOST_TEST_REQUIRE(static_cast<bool>(r >> phi >> theta >> radius >> spread), line);
    BOOST_TEST(phi == 30.0 * rows);
    BOOST_TEST(std::abs(theta - 90.0) < 1.5, line);
    BOOST_TEST(std::abs(radius - 3.0) < 0.15, line);  // test_contact_line's contact-line check
    BOOST_TEST(std::isfinite(spread));
  }
  BOOST_TEST(rows == 12);
  for (const char* label : {"theta_max", "theta_min", "front (phi 0)", "rear (phi 180)"})
    BOOST_TEST(std::abs(value_after(out, label) - 90.0) < 1.5, label);
  BOOST_TEST(std::isfinite(value_after(out, "band spread")));
  // the other two measures, labelled
  for (const char* label : {"half-dome sphere fit (core/drop_shape.hpp): front", ", rear",
                            "whole drop (core/drop_shape.hpp): sphere fit", "cap of height and volume"})
    BOOST_TEST(std::isfinite(value_after(out, label)), label);
  BOOST_TEST(out.find("accuracy on lattice caps") != std::string::npos);
  BOOST_TEST(out.find("wall surface z = 0.00 (plate particles.0)") != std::string::npos);
  // the walls' force (core/wall_force.hpp): its two parts add up to the total (5 decimals printed), the footprint
  // is the cap's base of radius 3 h, and without gravity there is no weight to hold
  const std::string forces = out.substr(out.find("the walls' force on the drop"));
  for (const char* component : {" downhill", "  across", "  normal"}) {
    auto at = [&](const std::string& row) { return value_after(forces.substr(forces.find(row)), component); };
    const double total = at("total"), line = at("within 1 h of the line"), interior = at("interior of the base");
    BOOST_TEST(std::isfinite(total), component);
    BOOST_TEST(std::abs(total - line - interior) <= 2e-5,
               component << ": " << total << " vs " << line << " + " << interior);
  }
  BOOST_TEST(std::abs(value_after(forces, "width") - 6.0) < 0.5, forces);
  BOOST_TEST(forces.find("hold") == std::string::npos, forces);
  // refused input: exit 2 and one line naming the problem
  BOOST_TEST(run("contact-angles " + (d / "none.pfc").string(), &out) == 2);
  BOOST_TEST(out.find("error: ") == 0u, out);
  BOOST_TEST(out.find("cannot open the checkpoint") != std::string::npos, out);
  BOOST_TEST(run("contact-angles " + (d / "cap.csv").string(), &out) == 2);
  BOOST_TEST(out.find("not a pfsph checkpoint") != std::string::npos, out);
  // a band the local measure cannot use: the other measures are still printed, the reason named, exit 1
  BOOST_TEST(run("contact-angles " + cp + " --band 3.5 4", &out) == 1);
  BOOST_TEST(out.find("local contact angles (core/contact_line.hpp): not measured") != std::string::npos, out);
  BOOST_TEST(out.find("above the drop's top") != std::string::npos, out);
  BOOST_TEST(std::isfinite(value_after(out, "whole drop (core/drop_shape.hpp): sphere fit")), out);
  BOOST_TEST(out.find("spread_deg") == std::string::npos, out);
  BOOST_TEST(run("run " + (d / "plate.toml").string() + " --quiet --output " + (d / "plate").string(), &out) == 0, out);
  BOOST_TEST(run("contact-angles " + (d / "plate" / "checkpoint.pfc").string(), &out) == 2);
  BOOST_TEST(out.find("holds no fluid particles") != std::string::npos, out);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(export_lammps_writes_a_run_and_refuses_by_name) {
  // pfsph export-lammps (runs/lammps_export.hpp): the files, the particles as pfsph builds them, the refusals
  std::string out;
  // pfsph export-lammps of the demo into `dir` with `sets`; its exit code
  const auto export_demo = [&](const fs::path& dir, const std::string& sets) {
    return run("export-lammps " + test::source_path("scenes/demo.toml") + " " + dir.string() + sets, &out);
  };
  // refused: exit code 2 as every refusal, the message names `what`, nothing is written
  const auto refused = [&](const fs::path& dir, const std::string& sets, const std::string& what) {
    BOOST_TEST(export_demo(dir, sets) == 2);
    BOOST_TEST(out.find(what) != std::string::npos, out);
    BOOST_TEST(!fs::exists(dir));
  };
  const fs::path d = fresh("export_lammps");
  BOOST_TEST_REQUIRE(export_demo(d, " --set settle.steps=0 --set run.steps=7") == 0, out);
  BOOST_TEST(out.find("(7 steps)") != std::string::npos, out);
  const std::string in = slurp(d / "in.lammps");
  for (const char* line : {"pair_style pfsph scene.toml", "fix integrate all pfsph/verlet", "comm_modify vel yes",
                           "boundary p p m", "run 7", "exclude type 2 2", "timestep 0.04"})
    BOOST_TEST(in.find(line) != std::string::npos, line);
  const std::string data_file = slurp(d / "data.lammps");
  BOOST_TEST(data_file.find("4489 atoms") != std::string::npos);
  // the exported scene is the resolved scene, and it loads with the same values
  const io::Scene exported = io::load_scene(d / "scene.toml");
  BOOST_TEST(exported.run.params.s_ff == 0.18);
  BOOST_TEST(exported.run.settle.steps == 0u);
  // every atom line: tag = id + 1, type 1 fluid / 2 solid, the generator's position to 17 digits
  io::Scene s = io::load_scene(test::source_path("scenes/demo.toml"), {"settle.steps=0"});
  const ParticleSet p = io::build_particles(s);
  std::istringstream lines(data_file.substr(data_file.find("Atoms # atomic")));
  std::string l;
  std::getline(lines, l);
  std::getline(lines, l);
  std::size_t n = 0;
  for (; n < p.size() && std::getline(lines, l); ++n) {
    std::istringstream a(l);
    std::uint64_t tag = 0;
    int type = 0;
    Vec3 x;
    a >> tag >> type >> x[0] >> x[1] >> x[2];
    BOOST_TEST_REQUIRE(tag == p.id[n] + 1);
    BOOST_TEST_REQUIRE(type == (p.is_fluid(n) ? 1 : 2));
    BOOST_TEST_REQUIRE((x - p.x[n]).norm() == 0.0);
  }
  BOOST_TEST(n == p.size());
  // a summed wall pressure needs the walls' densities: solid-solid pairs stay in the lists
  const fs::path d2 = fresh("export_lammps_summed");
  BOOST_TEST_REQUIRE(export_demo(d2, " --set settle.steps=0 --set physics.wall_pressure=\\\"summed\\\"") == 0, out);
  BOOST_TEST(slurp(d2 / "in.lammps").find("exclude") == std::string::npos);
  // refused: the demo settles; an adaptive dt with lambda 0.6 is refused for both
  const fs::path d3 = fresh("export_lammps_refused");
  refused(d3, "", "settle.steps = 300");
  refused(d3, " --set settle.steps=0 --set integrator.lambda=0.6 --set integrator.adaptive=true",
          "integrator.lambda = 0.6");
  BOOST_TEST(out.find("integrator.adaptive = true") != std::string::npos, out);
  // an end_time becomes the steps pfsph runs (its own stopping rule on its summed clock, which may run one
  // step past end_time / dt), checked against pfsph's run of the same scene
  {
    std::string tiny = slurp(data("tiny.toml"));
    const auto at = tiny.find("steps = 20");
    BOOST_TEST_REQUIRE(at != std::string::npos);
    tiny.replace(at, 10, "end_time = 2.0");
    const fs::path scene_file =
        fs::temp_directory_path() / ("pfsph_cli_end_time_" + std::to_string(::getpid()) + ".toml");
    std::ofstream(scene_file) << tiny;
    BOOST_TEST_REQUIRE(run("export-lammps " + scene_file.string() + " " + d3.string(), &out) == 0, out);
    auto r = runs::open(io::load_scene(scene_file), {BackendKind::optimized, 1});
    r.sim->initialize();
    std::uint64_t steps = 0;
    while (!r.sim->done()) r.sim->step(), ++steps;
    BOOST_TEST_MESSAGE("end_time 2.0, dt 0.04: pfsph runs " << steps << " steps");
    BOOST_TEST(slurp(d3 / "in.lammps").find("run " + std::to_string(steps) + "\n") != std::string::npos);
    fs::remove(scene_file);
  }
  // pfsph's own start-up checks refuse what pfsph refuses: a dt beyond the stability bound
  const fs::path d4 = fresh("export_lammps_dt");
  refused(d4, " --set settle.steps=0 --set integrator.dt=2.0", "integrator.dt = 2 exceeds");
  // and the backstop, which the pair style cannot rebuild, is refused by name
  refused(d4, " --set settle.steps=0 --set physics.wall_repulsion=\"plane\"", "physics.wall_repulsion = plane");
  for (const auto& x : {d, d2, d3, d4}) fs::remove_all(x);
}
