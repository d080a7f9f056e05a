// The pfsph program against a hostile user (issue 19): every class of bad input and of misuse of a run's
// folder is run as a command, in a sandbox, and checked for its exit code (README.md, "Exit codes"), the
// one line that names what is refused, and that nothing outside the output folder changed (the sandbox's
// parent is snapshotted, so a name that climbs out of the folder is caught). A restart after SIGKILL must
// leave the folder as if the run had gone straight through.
#define BOOST_TEST_MODULE hostile
#include <boost/test/unit_test.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <toml.hpp>

#include "core/backend.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/scene.hpp"
#include "io/scene_diff.hpp"
#include "lammps/setup.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
namespace fs = std::filesystem;

namespace {

const std::string bin = PFSPH_BINARY;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Every file under `root` (relative path -> content); directories as "<dir>", a FIFO or device as
/// "<special>" (reading a FIFO would block), a file over 1 MiB by its size and modification time (the
/// huge files of the size checks are not read into the test).
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string rel = fs::relative(e.path(), root).string();
    if (e.is_directory())
      out[rel] = "<dir>";
    else if (!e.is_regular_file())
      out[rel] = "<special>";
    else if (e.file_size() > (1u << 20))
      out[rel] = "<" + std::to_string(e.file_size()) + " bytes, modified " +
                 std::to_string(fs::last_write_time(e.path()).time_since_epoch().count()) + ">";
    else
      out[rel] = slurp(e.path());
  }
  return out;
}

/// What changed between two snapshots, outside `inside` (a relative folder; empty: everything counts).
std::string changed_outside(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b,
                            const std::string& inside) {
  std::string diff;
  const auto counts = [&](const std::string& k) {
    return inside.empty() || !(k == inside || k.rfind(inside + "/", 0) == 0);
  };
  for (const auto& [k, v] : a)
    if (counts(k) && (!b.count(k) || b.at(k) != v)) diff += " " + k + (b.count(k) ? " (changed)" : " (removed)");
  for (const auto& [k, v] : b)
    if (counts(k) && !a.count(k)) diff += " " + k + " (added)";
  return diff;
}

/// A sandbox: ROOT/work is the commands' working directory, holding copies of the test scenes; ROOT
/// is what is snapshotted.
struct Sandbox {
  fs::path root, work;
  explicit Sandbox(const std::string& name) {
    root = fs::temp_directory_path() / ("pfsph_hostile_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(root);
    work = root / "work";
    fs::create_directories(work);
    for (const char* f : {"tiny.toml", "wall-drop.toml"})
      fs::copy_file(test::source_path(std::string("tests/data/") + f), work / f);
  }
  ~Sandbox() { fs::remove_all(root); }
  /// Runs `pfsph ARGS` in work/; returns the exit code, the output in `out`.
  int run(const std::string& args, std::string& out) const {
    return test::run_command("cd " + work.string() + " && " + bin + " " + args, &out);
  }
  /// Runs a command that must be refused: exit code `code`, a message containing each of `needles`, and
  /// nothing changed in the sandbox outside work/`output` (empty: nothing changed anywhere).
  void refused(const std::string& args, int code, const std::vector<std::string>& needles,
               const std::string& output = "") const {
    const auto before = snapshot(root);
    std::string out;
    const int rc = run(args, out);
    BOOST_TEST_CONTEXT("pfsph " << args << "\n" << out) {
      BOOST_TEST(rc == code);
      for (const auto& n : needles) BOOST_TEST(out.find(n) != std::string::npos, "message names '" << n << "'");
      BOOST_TEST(changed_outside(before, snapshot(root), output.empty() ? "" : "work/" + output) == "");
      BOOST_TEST((out.find("Run with --help") == std::string::npos || code == 2));
    }
  }
  /// Starts `pfsph run tiny.toml` for a million steps into work/`out` and returns once it has written
  /// some series rows (it is running, its folder is claimed).
  pid_t start_long_run(const std::string& out) const {
    const pid_t pid = fork();
    if (pid == 0) {
      if (::chdir(work.c_str()) != 0) _exit(126);
      execl(bin.c_str(), bin.c_str(), "run", "tiny.toml", "--quiet", "--set", "run.steps=1000000", "--output",
            out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const fs::path series = work / out / "series.csv";
    for (int k = 0; k < 2400 && !(fs::exists(series) && fs::file_size(series) > 2000); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return pid;
  }
  void ok(const std::string& args, std::string* output = nullptr) const {
    std::string out;
    const int rc = run(args, out);
    BOOST_TEST_REQUIRE(rc == 0, "pfsph " << args << "\n" << out);
    if (output) *output = out;
  }
};

int lines_with(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

/// Sends `sig` to a started run and returns its exit status (-1 when it did not exit normally).
int stop(pid_t pid, int sig) {
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Data rows of series.csv (lines starting with a digit).
std::vector<std::string> series_rows(const fs::path& f) {
  std::vector<std::string> rows;
  std::istringstream s(slurp(f));
  for (std::string l; std::getline(s, l);)
    if (!l.empty() && std::isdigit(static_cast<unsigned char>(l[0]))) rows.push_back(l);
  return rows;
}

/// A frame (VTU or CSV) without its provenance comments (which name the command and its start time).
std::string frame_data(const fs::path& f) {
  const std::string text = std::regex_replace(slurp(f), std::regex("<!--[^]*?-->"), "");
  std::string out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);)
    if (l.empty() || l[0] != '#') out += l + "\n";
  return out;
}

}  // namespace

// ---- restarts -------------------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(a_restart_refuses_a_changed_scene_unless_the_change_is_named) {
  Sandbox s("changed");
  s.ok("run tiny.toml --quiet --set settle.steps=4 --set run.steps=10 --output a");
  const std::string series = slurp(s.work / "a/series.csv");
  // the issue's two cases: more settling steps, another viscosity; each refused by name, the folder kept
  s.refused("run tiny.toml --quiet --set settle.steps=300 --set run.steps=20 --output a --restart a/checkpoint.pfc", 2,
            {"checkpoint a/checkpoint.pfc", "settle.steps: 4 -> 300", "--allow-change"});
  s.refused(
      "run tiny.toml --quiet --set settle.steps=4 --set run.steps=20 --set physics.viscosity=0.5 --output a "
      "--restart a/checkpoint.pfc",
      2, {"physics.viscosity: 0.1 -> 0.5"});
  s.refused(
      "run tiny.toml --quiet --set settle.steps=4 --set run.steps=20 --set scene.seed=6 --output a "
      "--restart a/checkpoint.pfc",
      2, {"seed 5", "seed 6"});
  // a key that is no key of the scene, and --allow-change without a restart
  s.refused(
      "run tiny.toml --quiet --set settle.steps=4 --set run.steps=20 --output a --restart a/checkpoint.pfc "
      "--allow-change physics.viscosty",
      2, {"--allow-change physics.viscosty", "not a key"});
  s.refused("run tiny.toml --quiet --allow-change physics.viscosity --output b", 2, {"--allow-change", "--restart"});
  // output keys and the run length may change; a named change is recorded in run.toml and series.csv
  std::string out;
  s.ok(
      "run tiny.toml --quiet --set settle.steps=4 --set run.steps=20 --set physics.viscosity=0.5 --set "
      "output.every=2 --output a --restart a/checkpoint.pfc --allow-change physics.viscosity",
      &out);
  BOOST_TEST(out.find("changed at this restart: physics.viscosity: 0.1 -> 0.5") != std::string::npos, out);
  BOOST_TEST(slurp(s.work / "a/run.toml").find("changed physics.viscosity: 0.1 -> 0.5") != std::string::npos);
  BOOST_TEST(slurp(s.work / "a/run.toml").find("viscosity = 0.5") != std::string::npos);
  const std::string after = slurp(s.work / "a/series.csv");
  BOOST_TEST(after.rfind(series, 0) == 0u);  // the rows before the restart are kept as they were
  BOOST_TEST(after.find("# restart at step 14 from a/checkpoint.pfc") != std::string::npos, after);
  BOOST_TEST(series_rows(s.work / "a/series.csv").size() == 7u);  // steps 0, 5, 10, 14 and 15, 20, 24
}

BOOST_AUTO_TEST_CASE(a_restart_with_nothing_to_do_or_past_the_end_changes_nothing) {
  Sandbox s("done");
  s.ok("run tiny.toml --quiet --output a");
  std::string out;
  const auto before = snapshot(s.root);
  BOOST_TEST(s.run("run tiny.toml --output a --restart a/checkpoint.pfc", out) == 0, out);
  BOOST_TEST(out.find("nothing to do: a/checkpoint.pfc is at step 20") != std::string::npos, out);
  BOOST_TEST(out.find("steps/s") == std::string::npos, out);
  BOOST_TEST(changed_outside(before, snapshot(s.root), "") == "");
  s.refused("run tiny.toml --quiet --set run.steps=10 --output a --restart a/checkpoint.pfc", 2,
            {"at step 20, past the end of this run (step 10"});
}

BOOST_AUTO_TEST_CASE(restarts_list_each_frame_once_and_walls_once_per_frame) {
  Sandbox s("pvd");
  s.ok("run wall-drop.toml --quiet --set run.steps=6 --output a");
  for (int steps : {9, 12, 15}) {
    s.ok("run wall-drop.toml --quiet --set run.steps=" + std::to_string(steps) +
         " --output a --restart a/checkpoint.pfc");
    const std::string pvd = slurp(s.work / "a/particles.pvd");
    const int frames = steps / 3 + 1;  // output.every = 3: steps 0, 3, ..., steps
    BOOST_TEST(lines_with(pvd, "part=\"0\"") == frames, pvd);
    BOOST_TEST(lines_with(pvd, "walls.vtu") == frames, pvd);
    for (int k = 0; k <= steps; k += 3) {
      char name[40];
      std::snprintf(name, sizeof name, "frames/frame_%09d.vtu", k);
      BOOST_TEST(lines_with(pvd, name) == 1, name);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_restart_after_sigkill_leaves_the_folder_as_a_straight_run) {
  Sandbox s("kill");
  const std::string common = " --quiet --set run.steps=400 --set output.every=5 --set output.checkpoint_every=40 ";
  s.ok("run tiny.toml" + common + "--output straight");
  // the same run killed (no chance to clean up) between two checkpoints, so frames after the last
  // checkpoint are on disk; then a temporary file of the killed process is planted, as a kill during a
  // write leaves it
  const fs::path d = s.work / "killed";
  const pid_t pid = fork();
  if (pid == 0) {
    if (::chdir(s.work.c_str()) != 0) _exit(126);
    execl(bin.c_str(), bin.c_str(), "run", "tiny.toml", "--quiet", "--set", "run.steps=400", "--set", "output.every=5",
          "--set", "output.checkpoint_every=40", "--output", "killed", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto checkpoint_step = [&] {
    try {
      return io::read_checkpoint(d / "checkpoint.pfc").state.step;
    } catch (const std::exception&) {
      return std::uint64_t{0};
    }
  };
  const auto frame = [&](std::uint64_t step) {
    char name[40];
    std::snprintf(name, sizeof name, "frame_%09llu.vtu", static_cast<unsigned long long>(step));
    return d / "frames" / name;
  };
  for (int k = 0; k < 12000; ++k) {  // until a frame after a checkpoint at step 80 to 320 is on disk
    const std::uint64_t c = checkpoint_step();
    if (c >= 80 && c <= 320 && fs::exists(frame(c + 5))) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  BOOST_TEST_REQUIRE(WIFSIGNALED(status));
  const std::uint64_t at = checkpoint_step();
  BOOST_TEST_REQUIRE(at >= 80u);
  std::ofstream(d / "frames" / ("frame_000000999.vtu.tmp." + std::to_string(pid))) << "torn";
  std::ofstream(d / ("series.csv.tmp." + std::to_string(pid))) << "torn";
  BOOST_TEST_MESSAGE("killed after the checkpoint at step " << at);
  s.ok("run tiny.toml" + common + "--output killed --restart killed/checkpoint.pfc");

  // the same files (no temporaries, no frames beyond the run), one PVD entry per frame, the same data
  auto names = [](const fs::path& dir) {
    std::vector<std::string> n;
    for (const auto& e : fs::recursive_directory_iterator(dir)) n.push_back(fs::relative(e.path(), dir).string());
    std::sort(n.begin(), n.end());
    return n;
  };
  BOOST_TEST(names(d) == names(s.work / "straight"), boost::test_tools::per_element());
  const std::string pvd = slurp(d / "particles.pvd");
  BOOST_TEST(lines_with(pvd, "<DataSet") == 81);  // steps 0, 5, ..., 400
  BOOST_TEST(std::regex_replace(pvd, std::regex("\\s+"), " ") ==
             std::regex_replace(slurp(s.work / "straight/particles.pvd"), std::regex("\\s+"), " "));
  for (const char* f : {"frames/frame_000000100.vtu", "frames/frame_000000400.vtu", "csv/frame_000000235.csv"})
    BOOST_TEST((frame_data(d / f) == frame_data(s.work / "straight" / f)), f);
  BOOST_TEST(series_rows(d / "series.csv") == series_rows(s.work / "straight/series.csv"),
             boost::test_tools::per_element());
  const auto a = io::read_checkpoint(d / "checkpoint.pfc"), b = io::read_checkpoint(s.work / "straight/checkpoint.pfc");
  BOOST_TEST((a.state.particles.x == b.state.particles.x && a.state.particles.v == b.state.particles.v));
  BOOST_TEST(lines_with(slurp(d / "series.csv"), "# restart at step " + std::to_string(at)) == 1);
}

BOOST_AUTO_TEST_CASE(a_restart_from_an_earlier_checkpoint_abandons_what_came_after_it) {
  Sandbox s("earlier");
  s.ok("run tiny.toml --quiet --set run.steps=20 --set output.every=5 --output a");
  fs::copy_file(s.work / "a/checkpoint.pfc", s.work / "cp20.pfc");
  // a restart that changes a value on purpose, then a temporary of a killed process and a user's file
  s.ok(
      "run tiny.toml --quiet --set run.steps=40 --set output.every=5 --set physics.viscosity=0.5 --output a "
      "--restart a/checkpoint.pfc --allow-change physics.viscosity");
  std::ofstream(s.work / "a/user.tmp.1") << "the user's";
  std::ofstream(s.work / "a/frames/frame_000000045.vtu.tmp.1") << "torn";
  // back to step 20 with the original values and another frame cadence: the folder is the checkpoint's
  // run (its run id), whatever the restart changed; frames, rows and records after step 20 go
  s.ok("run tiny.toml --quiet --set run.steps=40 --set output.every=10 --output a --restart cp20.pfc");
  const std::string pvd = slurp(s.work / "a/particles.pvd");
  for (int k : {0, 5, 10, 15, 20, 30, 40}) {
    char name[40];
    std::snprintf(name, sizeof name, "frames/frame_%09d.vtu", k);
    BOOST_TEST(lines_with(pvd, name) == 1, name);
    BOOST_TEST(fs::exists(s.work / "a" / name), name);
  }
  for (const char* gone : {"frames/frame_000000025.vtu", "frames/frame_000000035.vtu", "csv/frame_000000025.csv",
                           "frames/frame_000000045.vtu.tmp.1"})
    BOOST_TEST(!fs::exists(s.work / "a" / gone), gone);
  BOOST_TEST(lines_with(pvd, "part=\"0\"") == 7, pvd);
  BOOST_TEST(fs::exists(s.work / "a/user.tmp.1"));  // not a name pfsph writes
  const std::string series = slurp(s.work / "a/series.csv"), toml = slurp(s.work / "a/run.toml");
  BOOST_TEST(lines_with(series, "# restart at step ") == 1, series);  // the abandoned one at step 20 is gone
  BOOST_TEST(lines_with(series, "from cp20.pfc") == 1, series);
  BOOST_TEST(lines_with(toml, "# restart at step ") == 1, toml);
  BOOST_TEST(toml.find("viscosity = 0.1") != std::string::npos);
  BOOST_TEST(series_rows(s.work / "a/series.csv").size() == 9u);  // 0, 5, ..., 40
}

BOOST_AUTO_TEST_CASE(a_restart_without_vtu_output_still_rewrites_the_index) {
  Sandbox s("novtu");
  s.ok("run tiny.toml --quiet --set run.steps=10 --set output.every=5 --output a");
  fs::copy_file(s.work / "a/checkpoint.pfc", s.work / "cp10.pfc");
  s.ok("run tiny.toml --quiet --set run.steps=20 --set output.every=5 --output a --restart a/checkpoint.pfc");
  s.ok("run tiny.toml --quiet --set run.steps=20 --set output.vtu=false --output a --restart cp10.pfc");
  const std::string pvd = slurp(s.work / "a/particles.pvd");
  BOOST_TEST(lines_with(pvd, "part=\"0\"") == 3, pvd);  // frames 0, 5, 10: the later ones are gone
  BOOST_TEST(pvd.find("frame_000000015") == std::string::npos, pvd);
  BOOST_TEST(!fs::exists(s.work / "a/frames/frame_000000015.vtu"));
}

BOOST_AUTO_TEST_CASE(a_fresh_start_does_not_replace_this_runs_unfinished_progress) {
  Sandbox s("unfinished");
  // SIGTERM mid-run leaves a checkpoint before the end
  BOOST_TEST_REQUIRE(stop(s.start_long_run("a"), SIGTERM) == 130);
  s.refused("run tiny.toml --quiet --set run.steps=1000000 --output a", 2,
            {"output folder a holds this run, unfinished at step ", "--restart a/checkpoint.pfc", "--force"});
  s.ok("run tiny.toml --quiet --set run.steps=1000000 --set run.steps=4 --output a --force");
  BOOST_TEST(series_rows(s.work / "a/series.csv").size() == 2u);  // steps 0 and 4
  // a finished run of the same scene is replaced without a word: it is written again bit for bit
  s.ok("run tiny.toml --quiet --set run.steps=4 --output a");
}

// ---- output folders -------------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(an_output_folder_holding_another_run_is_refused_unless_forced) {
  Sandbox s("folder");
  s.ok("run tiny.toml --quiet --set run.steps=30 --output a");
  std::ofstream(s.work / "a" / "notes.txt") << "the user's own file";
  s.refused("run tiny.toml --quiet --set scene.seed=6 --output a", 2,
            {"output folder a holds another run (scene.seed: 5 -> 6)", "--force"});
  s.refused("run wall-drop.toml --quiet --output a", 2, {"output folder a holds another run"});
  // the same run again replaces its own files (frames of the longer old run do not stay)
  s.ok("run tiny.toml --quiet --set run.steps=10 --output a");
  BOOST_TEST(!fs::exists(s.work / "a/frames/frame_000000030.vtu"));
  BOOST_TEST(series_rows(s.work / "a/series.csv").size() == 3u);
  // --force replaces another run; files that are not pfsph's stay
  s.ok("run tiny.toml --quiet --set scene.seed=6 --set run.steps=10 --output a --force");
  BOOST_TEST(slurp(s.work / "a/run.toml").find("seed = 6") != std::string::npos);
  BOOST_TEST(slurp(s.work / "a/notes.txt") == "the user's own file");
  // a restart into the folder of another run: refused, or with --force the folder starts afresh
  s.ok("run wall-drop.toml --quiet --output wd");
  s.refused("run wall-drop.toml --quiet --set run.steps=9 --output a --restart wd/checkpoint.pfc", 2,
            {"output folder a holds another run (run id ", "the checkpoint's is "});
  s.ok("run wall-drop.toml --quiet --set run.steps=9 --output a --restart wd/checkpoint.pfc --force");
  BOOST_TEST(slurp(s.work / "a/run.toml").find("name = \"wall-drop\"") != std::string::npos);
  BOOST_TEST(!fs::exists(s.work / "a/csv/frame_000000010.csv"));                 // nothing of the tiny run stays
  BOOST_TEST(lines_with(slurp(s.work / "a/particles.pvd"), "part=\"0\"") == 1);  // step 9 only: the rest is in wd
}

BOOST_AUTO_TEST_CASE(a_folder_in_use_by_another_process_is_refused) {
  Sandbox s("busy");
  const pid_t pid = s.start_long_run("a");
  std::string out;
  const int rc = s.run("run tiny.toml --quiet --set run.steps=1000000 --output a", out);
  BOOST_TEST(stop(pid, SIGTERM) == 130);
  BOOST_TEST(rc == 2, out);
  BOOST_TEST(out.find("output folder a is in use by another pfsph process") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(names_from_the_scene_never_leave_the_output_folder) {
  Sandbox s("names");
  const fs::path absolute = "/tmp/pfsph_hostile_absolute";
  fs::remove_all(absolute);
  for (const std::string name : {"../escape", "/tmp/pfsph_hostile_absolute", "a/b", "..", ".hidden", ""})
    s.refused("run tiny.toml --quiet --set 'scene.name=\"" + name + "\"'", 2, {"scene.name"});
  BOOST_TEST(!fs::exists(absolute));
  fs::remove_all(absolute);
  s.ok("run tiny.toml --quiet --set run.steps=2 --set 'scene.name=\"tiny-2_b.c\"'");
  BOOST_TEST(fs::exists(s.work / "output/tiny-2_b.c/series.csv"));
}

// ---- failures and their messages ------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(a_guard_at_step_zero_does_not_claim_a_saved_state) {
  Sandbox s("guard0");
  // an initial speed beyond run.mach_limit: the guard stops the run before its first step
  std::string out;
  const int rc = s.run("run tiny.toml --quiet --set 'particles.0.velocity=[3.0, 0, 0]' --output a", out);
  BOOST_TEST(rc == 3, out);
  BOOST_TEST(out.find("invariant violated: step 0") != std::string::npos, out);
  BOOST_TEST(out.find("nothing was written") != std::string::npos, out);
  BOOST_TEST(out.find("last_good.pfc") == std::string::npos, out);
  BOOST_TEST(!fs::exists(s.work / "a"));
  // a guard after the start does save it, and says where
  BOOST_TEST(s.run("run tiny.toml --quiet --set integrator.dt=3.0 --set integrator.force=true --output b", out) == 3);
  BOOST_TEST(out.find("was written to b/last_good.pfc") != std::string::npos, out);
  BOOST_TEST(fs::exists(s.work / "b/last_good.pfc"));
}

BOOST_AUTO_TEST_CASE(numbers_are_checked_in_their_own_type) {
  Sandbox s("numbers");
  std::ofstream(s.work / "big.toml") << slurp(s.work / "tiny.toml") << "\n[settle]\nsteps = 99999999999999999999\n";
  s.refused("run big.toml --quiet --output a", 2,
            {"big.toml: settle.steps: integer 99999999999999999999 is beyond the 64-bit range", "line "});
  s.refused("run tiny.toml --quiet --output a --set physics.viscosity=1e400", 2,
            {"--set physics.viscosity=1e400", "beyond the range of a double"});
  s.refused("run tiny.toml --quiet --output a --set scene.seed=-1", 2, {"--set scene.seed=-1", "must lie in"});
  s.refused("run tiny.toml --quiet --output a --set physics.viscosity=inf", 2, {"physics.viscosity"});
}

BOOST_AUTO_TEST_CASE(set_errors_name_the_set_argument) {
  Sandbox s("set");
  s.refused("run tiny.toml --quiet --output a --set physics.viscosity=-1", 2, {"--set physics.viscosity=-1:"});
  s.refused("run tiny.toml --quiet --output a --set run.steps=abc", 2, {"--set run.steps=abc:", "integer"});
  s.refused("check tiny.toml --set physics.effects=3", 2, {"--set physics.effects=3:"});
  s.refused("check tiny.toml --set nosuch.key=1", 2, {"nosuch"});
  s.refused("check tiny.toml --set novalue", 2, {"--set novalue", "key=value"});
}

BOOST_AUTO_TEST_CASE(a_directory_is_named_as_not_a_file) {
  Sandbox s("dirs");
  fs::create_directories(s.work / "scene.toml.d");
  fs::create_directories(s.work / "cp.pfc");
  s.refused("run scene.toml.d --quiet --output a", 2, {"scene.toml.d: is a directory, not a scene file"});
  s.refused("check scene.toml.d", 2, {"scene.toml.d: is a directory, not a scene file"});
  s.refused("run tiny.toml --quiet --output a --restart cp.pfc", 2, {"cp.pfc: is a directory, not a checkpoint file"});
  s.refused("run /nonexistent/scene.toml --quiet", 2, {"/nonexistent/scene.toml", "cannot open"});
  // the picture script on a folder that is not a run's: one line, exit 2, no traceback
  std::string out;
  BOOST_TEST(test::run_command("/usr/bin/python3 " + test::source_path("tools/plot_state.py") + " " + s.work.string(),
                               &out) == 2,
             out);
  BOOST_TEST(out.find("has no particles.pvd") != std::string::npos, out);
  BOOST_TEST(out.find("Traceback") == std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(a_scene_beyond_the_machines_memory_is_refused_up_front) {
  Sandbox s("huge");
  // a block of ~1.6e8 fluid particles (the issue's case): refused with the figures before allocating
  std::ofstream(s.work / "huge.toml") << "[scene]\nname = \"huge\"\n[domain]\nlo = [0, 0, 0]\nhi = [256, 256, 64]\n"
                                         "periodic = [true, true, true]\n[physics]\neffects = [\"pressure\"]\n"
                                         "[run]\nsteps = 1\n[[particles]]\ntype = \"block\"\nlo = [0, 0, 0]\n"
                                         "hi = [256, 256, 64]\n";
  const auto t0 = std::chrono::steady_clock::now();
  s.refused("run huge.toml --quiet --output a", 2, {"scene huge would make 1", "particles needing about", "GiB"});
  s.refused("check huge.toml", 2, {"more than this machine's"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BOOST_TEST(seconds < 20.0);  // two processes; the old path allocated for ~20 s before std::bad_alloc
  std::string out;
  BOOST_TEST(s.run("check tiny.toml", out) == 0, out);
  BOOST_TEST(out.find("estimated peak memory: ") != std::string::npos, out);
  BOOST_TEST(out.find("for 500 particles") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(parameters_without_their_effect_are_named_and_not_reported_as_acting) {
  Sandbox s("unused");
  std::string out;
  s.ok("run tiny.toml --quiet --set run.steps=2 --set physics.gravity=0.001 --set physics.alpha=30 --output a", &out);
  BOOST_TEST(out.find("warning: physics.gravity and physics.alpha are set but the effect 'gravity' is not enabled") !=
                 std::string::npos,
             out);
  BOOST_TEST(slurp(s.work / "a/run.toml").find("# warning: physics.gravity") != std::string::npos);
  // series.csv reports g as it acts: 0 (the column is the 22nd)
  for (const auto& row : series_rows(s.work / "a/series.csv")) {
    std::vector<std::string> col;
    std::stringstream r(row);
    for (std::string c; std::getline(r, c, ',');) col.push_back(c);
    BOOST_TEST_REQUIRE(col.size() == 24u);
    BOOST_TEST(col[21] == "0", row);
    BOOST_TEST(col[23] == "1e-05", row);  // kT acts: noise is on
  }
  s.ok("check wall-drop.toml --set 'physics.effects=[\"pressure\",\"viscosity\"]'", &out);
  BOOST_TEST(out.find("warning: ") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(thread_counts_are_bounded) {
  Sandbox s("threads");
  const std::string limit = std::to_string(thread_limit());
  for (const std::string t : {"0", "-3", "100000", "99999999999999999999999", "two", "1.5"})
    s.refused("run tiny.toml --quiet --output a --threads " + t, 2, {"--threads"});
  s.refused("run tiny.toml --quiet --output a --threads 0", 2, {"1 to " + limit});
  s.refused("bench --threads 100000", 2, {"1 to " + limit});
  // the default comes from OMP_NUM_THREADS: bounded as well, and named
  std::string out;
  BOOST_TEST(test::run_command(
                 "cd " + s.work.string() + " && OMP_NUM_THREADS=100000 " + bin + " run tiny.toml --quiet --output a",
                 &out) == 2,
             out);
  BOOST_TEST(out.find("OMP_NUM_THREADS") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(command_line_errors_exit_2_and_help_exits_0) {
  Sandbox s("usage");
  s.refused("frobnicate", 2, {"'frobnicate' is not a pfsph command (commands: run, check"});
  s.refused("run", 2, {"scene"});
  s.refused("run tiny.toml --backend gpu", 2, {"gpu"});
  s.refused("run tiny.toml --no-such-flag", 2, {"--no-such-flag"});
  std::string out;
  BOOST_TEST(s.run("--help", out) == 0);
  BOOST_TEST(s.run("--version", out) == 0);
  BOOST_TEST(s.run("run --help", out) == 0);
  BOOST_TEST(out.find("--allow-change") != std::string::npos);
  BOOST_TEST(out.find("--force") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(a_negative_verdict_exits_1) {
  // collecting a sweep whose runs are not done: the command worked, its answer is "not done"
  Sandbox s("verdict");
  std::string out;
  BOOST_TEST(s.run("sweep " + test::source_path("sweeps/sliding-quick.toml") + " --collect --output sw", out) == 1,
             out);
  BOOST_TEST(out.find("0 of 2 runs done") != std::string::npos, out);
}

BOOST_AUTO_TEST_CASE(an_interrupted_run_exits_130_with_its_checkpoint) {
  Sandbox s("sigint");
  BOOST_TEST(stop(s.start_long_run("a"), SIGINT) == 130);
  BOOST_TEST(io::read_checkpoint(s.work / "a/checkpoint.pfc").state.step > 0u);
}

// ---- issue 33: round two --------------------------------------------------------------------------------

namespace {

/// The description of a scene parsed from tiny.toml with `description = <toml>` added, or the refusal.
std::string description_of(const std::string& toml_value, std::string* refusal) {
  std::string text = slurp(test::source_path("tests/data/tiny.toml"));
  text.replace(text.find("[scene]\n"), 8, "[scene]\ndescription = " + toml_value + "\n");
  try {
    return io::parse_scene(text, "strings.toml").description;
  } catch (const std::exception& e) {
    *refusal = e.what();
    return "";
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_string_written_into_toml_reads_back_as_itself) {
  // the property over the fuzz corpus (each file whole and each of its lines) and hostile strings: what
  // io::toml_string writes parses to the same string, and survives the resolved scene (run.toml, the
  // checkpoint, the exported scene.toml) read back; a string that is not UTF-8 is refused by the parser
  std::vector<std::string> strings = {"",
                                      "line one\nline two",
                                      "\"",
                                      "\\",
                                      "\\n",
                                      "tab\there",
                                      "\r\n",
                                      std::string(1, '\0'),
                                      "\x01\x1f\x7f",
                                      "'''",
                                      "\"\"\"",
                                      "#",
                                      "a = 1",
                                      "\xc3\xa9t\xc3\xa9",
                                      "\xf0\x9f\x98\x80",
                                      "]\n[physics]\nviscosity = 9"};
  for (const auto& dir : fs::directory_iterator(test::source_path("fuzz/corpus")))
    for (const auto& f : fs::directory_iterator(dir.path())) {
      const std::string bytes = slurp(f.path());
      strings.push_back(bytes.substr(0, 4096));
      std::istringstream lines(bytes);
      for (std::string l; std::getline(lines, l);) strings.push_back(l);
    }
  std::sort(strings.begin(), strings.end());
  strings.erase(std::unique(strings.begin(), strings.end()), strings.end());
  std::size_t read_back = 0, not_utf8 = 0, k = 0;
  for (const auto& x : strings) {
    // the parser toml11 on `v = STRING`, then every 20th (and every hostile one) through a whole scene: its
    // description in the file, by --set, and in the resolved scene read back
    const std::string text = "v = " + io::toml_string(x) + "\n";
    if (!io::toml_text_problem(text).empty()) {
      BOOST_TEST(io::toml_text_problem(text).find("UTF-8") != std::string::npos);
      ++not_utf8;
      continue;
    }
    ++read_back;
    std::istringstream in(text);
    BOOST_TEST(toml::find<std::string>(toml::parse(in, "v.toml"), "v") == x, "'" << x << "'");
    if (k++ % 20 != 0 && x.size() > 40) continue;
    std::string refusal;
    BOOST_TEST(description_of(io::toml_string(x), &refusal) == x, refusal);
    io::Scene s = io::parse_scene(slurp(test::source_path("tests/data/tiny.toml")), "tiny.toml",
                                  {"scene.description=" + io::toml_string(x)});
    BOOST_TEST(s.description == x);
    BOOST_TEST(io::parse_scene(io::resolved_toml(s), "run.toml").description == x);
  }
  BOOST_TEST_MESSAGE(strings.size() << " strings: " << read_back << " read back, " << not_utf8 << " not UTF-8");
  BOOST_TEST(read_back > 1000u);
  // CSV fields: a comma, a quote or a newline is quoted
  BOOST_TEST(io::csv_field("plain") == "plain");
  BOOST_TEST(io::csv_field("a,b") == "\"a,b\"");
  BOOST_TEST(io::csv_field("say \"x\"\nnext") == "\"say \"\"x\"\"\nnext\"");
}

BOOST_AUTO_TEST_CASE(a_description_with_a_newline_restarts_resumes_and_exports) {
  // issue 33, 1: the newline was written unescaped into run.toml, the checkpoint and the exported scene.toml:
  // the restart failed ("not a readable resolved scene"), pfsph-lammps refused its own export
  Sandbox s("newline");
  const std::string desc = " --set 'scene.description=\"line one\\nline \\\"two\\\" \\\\ \\u0007\"' ";
  s.ok("run tiny.toml --quiet --set run.steps=10" + desc + "--output a");
  const std::string series = slurp(s.work / "a/series.csv");
  s.ok("run tiny.toml --quiet --set run.steps=20" + desc + "--output a --restart a/checkpoint.pfc");
  BOOST_TEST(slurp(s.work / "a/series.csv").rfind(series, 0) == 0u);  // nothing written before is lost
  const std::string want = "line one\nline \"two\" \\ \x07";
  BOOST_TEST(io::parse_scene(io::resolved_part(slurp(s.work / "a/run.toml")), "run.toml").description == want);
  BOOST_TEST(
      io::parse_scene(io::resolved_part(io::read_checkpoint(s.work / "a/checkpoint.pfc").scene), "cp").description ==
      want);
  // a command line with a newline (a --set value that is no TOML: a plain string) stays in its comment line
  s.ok("run tiny.toml --quiet --set run.steps=2 --set \"scene.description=a$(printf '\\nb')\" --output nl");
  BOOST_TEST(io::parse_scene(slurp(s.work / "nl/run.toml"), "run.toml").description == "a\nb");
  // the export: pfsph-lammps's reader (lammps::make_setup) takes its own scene.toml
  s.ok("export-lammps tiny.toml lmp" + desc);
  BOOST_TEST(io::load_scene(s.work / "lmp/scene.toml").description == want);
  BOOST_CHECK_NO_THROW(lammps::make_setup((s.work / "lmp/scene.toml").string()));
}

BOOST_AUTO_TEST_CASE(a_sweep_run_made_by_other_settings_is_refused_by_name) {
  // issue 33, 2: a changed group `set` (or base scene) said "2 of 2 runs done" with the old results
  Sandbox s("sweepspec");
  fs::copy_file(test::source_path("tests/data/sweep-tiny.toml"), s.work / "base.toml");
  const auto sweep =
      [&](const std::string& set) {
        std::ofstream(s.work / "sweep.toml")
            << "[sweep]\nname = \"spec\"\n[[group]]\nname = \"dry\"\nbase = \"base.toml\"\n"
               "set = [\"run.steps=40\""
            << set << "]\n[group.axes]\nalpha = [45.0, 90.0]\n";
      };
  sweep("");
  std::string out;
  BOOST_TEST(s.run("sweep sweep.toml --output sw --threads 1", out) == 0, out);
  BOOST_TEST_REQUIRE(out.find("2 of 2 runs done") != std::string::npos, out);
  const std::string results = slurp(s.work / "sw/results.csv");
  BOOST_TEST(fs::exists(s.work / "sw/runs/dry-a45/spec.toml"));  // the resolved scene, base content and all
  sweep(", \"physics.viscosity=0.3\"");
  for (const std::string cmd :
       {"sweep sweep.toml --output sw --threads 1", "sweep sweep.toml --output sw --collect",
        "sweep sweep.toml --output sw --manifest", "sweep sweep.toml --output sw --run dry-a90"})
    s.refused(cmd, 2,
              {"in sw/runs/dry-a", "was made by other settings than the sweep file now gives",
               "physics.viscosity: 1 -> 0.3", "another --output"});
  BOOST_TEST(slurp(s.work / "sw/results.csv") == results);
  // a change of the base scene's content, the sweep file as it was
  sweep("");
  std::ofstream(s.work / "base.toml", std::ios::app) << "\n";
  BOOST_TEST(s.run("sweep sweep.toml --output sw --collect", out) == 0, out);  // a comment: the same scene
  const std::string base = slurp(s.work / "base.toml");
  std::ofstream(s.work / "base.toml") << std::regex_replace(base, std::regex("s_ff = 0.18"), "s_ff = 0.2");
  s.refused("sweep sweep.toml --output sw --collect", 2, {"was made by other settings", "physics.s_ff: 0.18 -> 0.2"});
}

BOOST_AUTO_TEST_CASE(devices_fifos_and_huge_files_are_refused_before_they_are_read) {
  // issue 33, 3: --restart /dev/zero grew to 16.8 GB, check /dev/zero to 5.2 GB; a 3 GB zero-filled .pfc
  // ended in std::bad_alloc: the magic number was checked after the whole file was read
  Sandbox s("devices");
  s.refused("run tiny.toml --quiet --output a --restart /dev/zero", 2,
            {"/dev/zero: is a character device, not a regular file: not read as a checkpoint file"});
  s.refused("check /dev/zero", 2, {"/dev/zero: is a character device", "scene file"});
  BOOST_TEST(::mkfifo((s.work / "fifo.toml").c_str(), 0600) == 0);
  s.refused("check fifo.toml", 2, {"fifo.toml: is a FIFO, not a regular file"});
  {  // a sparse 3 GB file of zeros: refused on its first 8 bytes
    std::ofstream(s.work / "zeros.pfc").close();
    fs::resize_file(s.work / "zeros.pfc", 3ull << 30);
  }
  const auto t0 = std::chrono::steady_clock::now();
  s.refused("run tiny.toml --quiet --output a --restart zeros.pfc", 2,
            {"zeros.pfc: not a pfsph checkpoint (bad magic or too short)"});
  {  // a 100 MB scene file: beyond the 64 MiB a scene file may have
    std::ofstream(s.work / "big.toml").close();
    fs::resize_file(s.work / "big.toml", 100ull << 20);
  }
  s.refused("check big.toml", 2, {"big.toml: is 104857600 bytes, more than the 67108864 a scene file may have"});
  s.refused("sweep big.toml --collect", 2, {"big.toml: is 104857600 bytes", "sweep file"});
  s.refused("sweep /dev/zero --collect", 2, {"/dev/zero: is a character device", "sweep file"});
  std::ofstream(s.work / "csv.toml") << slurp(s.work / "tiny.toml")
                                     << "\n[[particles]]\ntype = \"csv\"\nfile = \"/dev/zero\"\n";
  s.refused("check csv.toml", 2, {"/dev/zero: is a character device", "particle CSV file"});
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20.0);
}

BOOST_AUTO_TEST_CASE(dense_csv_rows_are_counted_at_their_own_density) {
  // issue 33, 4: 1e6 CSV rows in an 8^3 h^3 box: check took 14.7 GB and over 60 s, the estimate assumed the
  // default density. The rows are here in a 2^3 h^3 corner (125,000 per h^3): about 3 TB, refused on any machine
  Sandbox s("densecsv");
  {
    std::ofstream f(s.work / "dense.csv");
    f << "x,y,z\n";
    for (int i = 0; i < 1000000; ++i)
      f << 2.0 * ((i % 100) + 0.5) / 100.0 << ',' << 2.0 * (((i / 100) % 100) + 0.5) / 100.0 << ','
        << 2.0 * ((i / 10000) + 0.5) / 100.0 << '\n';
  }
  std::ofstream(s.work / "dense.toml") << "[scene]\nname = \"dense\"\n[domain]\nlo = [0, 0, 0]\nhi = [8, 8, 8]\n"
                                          "periodic = [true, true, true]\n[physics]\neffects = [\"pressure\"]\n"
                                          "[run]\nsteps = 1\n[[particles]]\ntype = \"csv\"\nfile = \"dense.csv\"\n";
  const auto t0 = std::chrono::steady_clock::now();
  s.refused("check dense.toml", 2,
            {"scene dense would make 1000000 particles needing about", "GiB", "more than this machine's"});
  s.refused("run dense.toml --quiet --output a", 2, {"scene dense would make 1000000 particles"});
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 30.0);
  BOOST_TEST(!fs::exists(s.work / "a"));
}

BOOST_AUTO_TEST_CASE(an_export_of_a_very_long_run_is_bounded) {
  // issue 33, 5: export-lammps with run.end_time = 1e12 spun (steps counted one at a time; at 1e300 the
  // summed clock stops advancing)
  Sandbox s("endtime");
  std::ofstream(s.work / "long.toml") << std::regex_replace(slurp(s.work / "tiny.toml"), std::regex("steps = 20"),
                                                            "end_time = 1e12");
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string T : {"1e12", "1e300"})
    s.refused("export-lammps long.toml lmp --set run.end_time=" + T, 2,
              {"run.end_time = " + T.substr(0, 1) + "e+", "more than the 2147483647 a LAMMPS run command takes"});
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20.0);
  BOOST_TEST(!fs::exists(s.work / "lmp/in.lammps"));
  std::string out;
  s.ok("export-lammps long.toml lmp --set run.end_time=1.0", &out);  // dt = 0.02 ... whatever tiny's is
  BOOST_TEST(out.find(" steps)") != std::string::npos, out);
  s.refused("export-lammps tiny.toml lmp2 --set run.steps=3000000000", 2, {"run.steps = 3000000000", "2147483647"});
}

BOOST_AUTO_TEST_CASE(an_export_folder_is_treated_as_a_run_folder) {
  // issue 33, 7: an export into a folder with the user's own in.lammps overwrote it silently; two exports
  // into one folder at once could leave a mixed set. The split-run defect (6) is tested against LAMMPS itself
  // in test_lammps (a_run_split_in_two_and_a_restart_go_on_as_one_run, label lammps).
  Sandbox s("exportdir");
  fs::create_directories(s.work / "mine");
  std::ofstream(s.work / "mine/in.lammps") << "# the user's own input\n";
  s.refused("export-lammps tiny.toml mine", 2,
            {"export folder mine holds files pfsph export-lammps did not write (in.lammps)", "--force"}, "mine");
  BOOST_TEST(slurp(s.work / "mine/in.lammps") == "# the user's own input\n");
  BOOST_TEST(!fs::exists(s.work / "mine/data.lammps"));
  // an export, then the same export again (replaced without a word), then another scene's: refused
  s.ok("export-lammps tiny.toml lmp");
  const std::string data = slurp(s.work / "lmp/data.lammps");
  std::ofstream(s.work / "lmp/notes.txt") << "the user's";
  s.ok("export-lammps tiny.toml lmp");
  BOOST_TEST(slurp(s.work / "lmp/data.lammps") == data);
  s.refused("export-lammps tiny.toml lmp --set physics.viscosity=0.5", 2,
            {"export folder lmp holds the export of another scene (physics.viscosity: 0.1 -> 0.5)", "--force"});
  // a user's edit of an exported file is the user's work: refused, then replaced with --force
  std::ofstream(s.work / "lmp/in.lammps", std::ios::app) << "run 20\n";
  s.refused("export-lammps tiny.toml lmp", 2, {"files changed since pfsph export-lammps wrote them (in.lammps)"});
  s.ok("export-lammps tiny.toml lmp --set physics.viscosity=0.5 --force");
  BOOST_TEST(slurp(s.work / "lmp/notes.txt") == "the user's");  // not pfsph's: left alone
  BOOST_TEST(slurp(s.work / "lmp/scene.toml").find("viscosity = 0.5") != std::string::npos);
  // a folder held by another export (its lock): refused
  const int fd = ::open((s.work / "lmp/export.lock").c_str(), O_RDWR);
  BOOST_TEST_REQUIRE(fd >= 0);
  BOOST_TEST_REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  s.refused("export-lammps tiny.toml lmp --force", 2, {"export folder lmp is in use by another pfsph export-lammps"});
  ::close(fd);
}

BOOST_AUTO_TEST_CASE(every_command_that_reads_omp_num_threads_takes_threads) {
  Sandbox s("threads2");
  for (const std::string cmd : {"check tiny.toml", "export-lammps tiny.toml lmp"}) {
    s.refused(cmd + " --threads 0", 2, {"--threads"});
    std::string out;
    BOOST_TEST(test::run_command("cd " + s.work.string() + " && OMP_NUM_THREADS=100000 " + bin + " " + cmd, &out) == 2,
               out);
    BOOST_TEST(out.find("OMP_NUM_THREADS") != std::string::npos, out);
    BOOST_TEST(s.run(cmd + " --threads 1", out) == 0, out);
  }
}

BOOST_AUTO_TEST_CASE(a_sweep_of_too_many_runs_is_refused_before_its_scenes_are_read) {
  Sandbox s("sweepsize");
  fs::copy_file(test::source_path("tests/data/sweep-tiny.toml"), s.work / "base.toml");
  std::string values;
  for (int i = 0; i < 200; ++i) values += (i ? ", " : "") + std::to_string(10 + i % 80) + "." + std::to_string(i);
  std::ofstream(s.work / "sweep.toml") << "[sweep]\nname = \"big\"\n[[group]]\nname = \"g\"\nbase = \"base.toml\"\n"
                                          "[group.axes]\nalpha = ["
                                       << values << "]\nviscosity = [" << values << "]\n";
  const auto t0 = std::chrono::steady_clock::now();
  s.refused("sweep sweep.toml --manifest --output sw", 2,
            {"group g: axes", "more than 10000 runs (this group alone to 40000)"});
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10.0);
}

BOOST_AUTO_TEST_CASE(toml_nested_beyond_64_levels_is_refused_before_it_is_parsed) {
  // toml11 parses arrays and inline tables by recursion: 100,000 '[' after a key segfaulted `pfsph check`
  // on f9aadb6. Every TOML text pfsph parses is counted first (io::toml_text_problem); 64 levels still parse.
  Sandbox s("nesting");
  const std::string deep(100000, '[');
  std::ofstream(s.work / "deep.toml") << "[scene]\nname = \"deep\"\n[physics]\nalpha = " << deep << "\n";
  s.refused("check deep.toml", 2, {"deep.toml", "line 4, column 73", "nested deeper than 64 levels"});
  s.refused("run deep.toml --quiet --output a", 2, {"nested deeper than 64 levels"});
  s.refused("run tiny.toml --quiet --output a --set 'physics.alpha=" + std::string(10000, '{') + "'", 2,
            {"--set physics.alpha", "nested deeper than 64 levels"});
  std::ofstream(s.work / "sweep.toml") << "[sweep]\nname = \"deep\"\nx = " << deep << "\n";
  s.refused("sweep sweep.toml --manifest --output sw", 2, {"sweep.toml", "nested deeper than 64 levels"});
  // at the bound: 64 levels reach the scene reader, which names the key it does not know
  const std::string edge = std::string(64, '[') + std::string(64, ']');
  std::string out;
  BOOST_TEST(s.run("check tiny.toml --set 'physics.foo=" + edge + "'", out) == 2, out);
  BOOST_TEST(out.find("nested deeper") == std::string::npos, out);
  BOOST_TEST(out.find("physics.foo") != std::string::npos, out);
}
