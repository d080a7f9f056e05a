// The fuzz targets' kept inputs as regression tests (fuzz/README.md): every file of fuzz/corpus/TARGET
// and fuzz/crashers/TARGET is fed to the same entry point libFuzzer drives. Each must be accepted or
// refused with a message; a crash or a sanitizer report (this test runs in the sanitizer build too)
// fails the test. The targets' checkers are tested on inputs with a known verdict.
#define BOOST_TEST_MODULE fuzz_corpus
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>

#include "fuzz/targets.hpp"
#include "tests/helpers.hpp"

namespace fs = std::filesystem;
using pfsph::fuzz::Outcome;

namespace {

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Outcome feed(const std::function<Outcome(const std::uint8_t*, std::size_t)>& f, const std::string& s) {
  return f(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

const std::map<std::string, std::function<Outcome(const std::uint8_t*, std::size_t)>> targets{
    {"scene", pfsph::fuzz::scene},
    {"scene_set", pfsph::fuzz::scene_set},
    {"restart", pfsph::fuzz::restart},
    {"csv", pfsph::fuzz::csv},
    {"checkpoint", pfsph::fuzz::checkpoint},
    {"sweep", pfsph::fuzz::sweep},
    {"lammps_export", pfsph::fuzz::lammps_export},
    {"lammps_input", pfsph::fuzz::lammps_input}};

}  // namespace

BOOST_AUTO_TEST_CASE(targets_accept_good_input_and_refuse_bad_input_with_a_message) {
  const std::string scene = bytes(pfsph::test::source_path("tests/data/tiny.toml"));
  BOOST_TEST(feed(pfsph::fuzz::scene, scene).accepted);
  const Outcome bad = feed(pfsph::fuzz::scene, scene + "\n[physics]\nviscosity = -1.0\n");
  BOOST_TEST(!bad.accepted);
  BOOST_TEST(!bad.message.empty());
  BOOST_TEST(feed(pfsph::fuzz::csv, "x,y,z\n0,0,0\n1,2,3\n").accepted);
  const Outcome csv = feed(pfsph::fuzz::csv, "x,y\n0,0\n");
  BOOST_TEST(!csv.accepted);
  BOOST_TEST(csv.message.find("z") != std::string::npos, csv.message);
  const Outcome cp = feed(pfsph::fuzz::checkpoint, "PFSPH not a checkpoint");
  BOOST_TEST(!cp.accepted);
  BOOST_TEST(!cp.message.empty());
  BOOST_TEST(!cp.empty_message);
  // a scene asking for more particles than the fuzz cap is refused before any is generated
  const Outcome big = feed(pfsph::fuzz::scene,
                           "[scene]\nname=\"big\"\n[domain]\nlo=[0.0,0.0,0.0]\nhi=[1e6,1e6,1e6]\n[physics]\n"
                           "effects=[\"pressure\"]\n[run]\nsteps=1\n[[particles]]\ntype=\"block\"\n"
                           "lo=[0.0,0.0,0.0]\nhi=[1e6,1e6,1e6]\n");
  BOOST_TEST(!big.accepted);
  BOOST_TEST(big.message.find("beyond the limit") != std::string::npos, big.message);
  // the --set path: overrides of the built-in scene, one a line, or of the scene after `---`
  BOOST_TEST(feed(pfsph::fuzz::scene_set, "").accepted);
  BOOST_TEST(feed(pfsph::fuzz::scene_set, "physics.viscosity=0.03\nrun.steps=7").accepted);
  const Outcome set = feed(pfsph::fuzz::scene_set, "physics.viscosity=-1");
  BOOST_TEST(!set.accepted);
  BOOST_TEST(set.message.rfind("--set physics.viscosity=-1: ", 0) == 0u, set.message);
  BOOST_TEST(feed(pfsph::fuzz::scene_set, "run.steps=3\n---\n" + scene).accepted);
  const Outcome text = feed(pfsph::fuzz::scene_set, "run.steps=3\n---\n" + scene + "\n[physics]\nviscosity = -1.0\n");
  BOOST_TEST(!text.accepted);
  BOOST_TEST(!text.message.empty());
  // the restart comparison: its properties hold on the base scene, changed or not, and on every shipped scene
  for (const std::string in : {"", "physics.viscosity=0.5", "run.steps=99\noutput.every=3", "settle.steps=300",
                               "particles.1.radius=1.3\nscene.seed=4"}) {
    const Outcome r = feed(pfsph::fuzz::restart, in);
    BOOST_TEST(r.accepted, in << ": " << r.message);
    BOOST_TEST(r.bug == "", in);
  }
  for (const auto& e : fs::directory_iterator(pfsph::test::source_path("scenes"))) {
    const Outcome r = feed(pfsph::fuzz::restart, "physics.viscosity=0.25\n---\n" + bytes(e.path()));
    BOOST_TEST(r.accepted, e.path().filename() << ": " << r.message);
    BOOST_TEST(r.bug == "", e.path().filename());
  }
}

BOOST_AUTO_TEST_CASE(the_sweep_and_lammps_targets_accept_their_seeds_and_refuse_by_name) {
  const auto seed = [](const std::string& f) { return bytes(pfsph::test::source_path("fuzz/corpus/" + f)); };
  for (const char* f : {"sweep/seed-quick.toml", "sweep/seed-strings.toml"}) {
    const Outcome o = feed(pfsph::fuzz::sweep, seed(f));
    BOOST_TEST(o.accepted, f << ": " << o.message);
    BOOST_TEST(o.bug == "", f);
  }
  const Outcome many = feed(pfsph::fuzz::sweep, seed("sweep/seed-many.toml"));
  BOOST_TEST(many.message.find("more than 24 runs") != std::string::npos, many.message);
  for (const char* f : {"lammps_export/seed-base", "lammps_export/seed-strings", "lammps_export/seed-morris"}) {
    const Outcome o = feed(pfsph::fuzz::lammps_export, seed(f));
    BOOST_TEST(o.accepted, f << ": " << o.message);
    BOOST_TEST(o.bug == "", f);
  }
  const Outcome end = feed(pfsph::fuzz::lammps_export, seed("lammps_export/seed-end-time"));
  BOOST_TEST(end.message.find("2147483647") != std::string::npos, end.message);
  const Outcome settle = feed(pfsph::fuzz::lammps_export, seed("lammps_export/seed-settle"));
  BOOST_TEST(settle.message.find("settle.steps = 4") != std::string::npos, settle.message);
  BOOST_TEST(feed(pfsph::fuzz::lammps_input, seed("lammps_input/seed-drop.toml")).accepted);
  const Outcome in = feed(pfsph::fuzz::lammps_input, seed("lammps_input/seed-refused.toml"));
  BOOST_TEST(in.message.find("integrator.lambda = 0.6") != std::string::npos, in.message);
}

BOOST_AUTO_TEST_CASE(every_kept_input_is_accepted_or_refused_with_a_message) {
  std::size_t files = 0;
  for (const auto& [name, target] : targets)
    for (const char* dir : {"fuzz/corpus/", "fuzz/crashers/"}) {
      const fs::path d = pfsph::test::source_path(std::string(dir) + name);
      if (!fs::exists(d)) continue;
      for (const auto& e : fs::directory_iterator(d)) {
        if (!e.is_regular_file() || e.path().filename() == ".gitkeep") continue;
        ++files;
        const Outcome o = feed(target, bytes(e.path()));
        BOOST_TEST((o.accepted || !o.empty_message), name << ": " << e.path().filename().string());
        BOOST_TEST(o.bug == "", name << ": " << e.path().filename().string());
        // the crashers must stay refused for the reason that was fixed (without ASan an over-read
        // need not crash, so "no crash" alone would not guard them in a Release build)
        if (std::string(dir) == "fuzz/crashers/" && name == "scene")
          BOOST_TEST(o.message.find("UTF-8") != std::string::npos, e.path().filename().string() << ": " << o.message);
      }
    }
  BOOST_TEST_MESSAGE(files << " kept inputs");
  BOOST_TEST(files > 0u);
}
