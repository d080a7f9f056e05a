#include "fuzz/targets.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/scene.hpp"
#include "io/scene_diff.hpp"
#include "lammps/setup.hpp"
#include "runs/lammps_export.hpp"
#include "sliding/sweep.hpp"

namespace pfsph::fuzz {

namespace {

constexpr std::size_t kMaxBuild = 20000;  // particles built per accepted scene (keeps an input under ~10 ms)
constexpr std::size_t kMaxExport = 6000;
constexpr std::size_t kMaxSweepRuns = 24;  // runs expanded per sweep (each reads its base scene: ~25 ms under ASan)  //
                                           // particles exported (the built-in plate has 4,704)

template <class F>
Outcome guarded(F&& f) {
  Outcome o;
  try {
    f();
    o.accepted = true;
  } catch (const std::exception& e) {
    o.message = e.what();
    o.empty_message = o.message.empty();  // the regression test and the fuzz driver fail on it
  }
  return o;
}

/// The scene scene_set() applies its overrides to when the input holds no scene text: every section, a
/// schedule and two generators, so that most keys have a value to override.
constexpr const char* kSetBase = R"([scene]
name = "fuzz-set"
seed = 3
[domain]
lo = [0, 0, -1.5]
hi = [4.67295, 4.67295, 6]
periodic = [true, true, false]
[physics]
effects = ["pressure", "viscosity", "cohesion", "adhesion", "gravity"]
s_sf = 0.05
viscosity = 0.1
gravity = 1e-4
alpha = 10
[eos]
kind = "van_der_waals"
[integrator]
dt = 0.02
[run]
steps = 10
[settle]
steps = 5
[output]
every = 5
[[schedule]]
parameter = "alpha"
end = 10
to = 20
[[particles]]
type = "plate"
surface = 0.0
[[particles]]
type = "drop"
centre = [2.3, 2.3, 1.5]
radius = 1.2
)";

/// The scene lammps_export() sets its --set lines on: what pfsph-lammps can run (no settling, no schedule,
/// a fixed dt, lambda = 1/2), a plate and a small drop.
constexpr const char* kLammpsBase = R"([scene]
name = "fuzz-lammps"
seed = 3
description = "a fuzzed export"
[domain]
lo = [0, 0, -1.5]
hi = [4.67295, 4.67295, 6]
periodic = [true, true, false]
[physics]
effects = ["pressure", "viscosity", "cohesion", "adhesion", "gravity"]
s_sf = 0.05
viscosity = 0.1
gravity = 1e-4
alpha = 10
[integrator]
dt = 0.02
adaptive = false
lambda = 0.5
[run]
steps = 10
[[particles]]
type = "plate"
surface = 0.0
[[particles]]
type = "drop"
centre = [2.3, 2.3, 1.5]
radius = 1.0
)";

/// A fresh folder of this process's own (mkdtemp), removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string name = (std::filesystem::temp_directory_path() / "pfsph_fuzz_XXXXXX").string();
    if (!::mkdtemp(name.data())) throw std::runtime_error("fuzz: cannot create a temporary folder");
    path = name;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The input of scene_set() and restart(): --set lines, then optionally `---` and a scene text (else the
/// built-in base scene).
std::pair<std::string, std::vector<std::string>> split_set_input(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::string text = kSetBase;
  std::istringstream in(input);
  for (std::string line; std::getline(in, line);) {
    if (line == "---") {  // the rest is the scene text
      const auto at = static_cast<std::size_t>(in.tellg());
      text = at <= input.size() ? input.substr(at) : std::string();
      break;
    }
    overrides.push_back(line);
  }
  return {text, overrides};
}

/// Parses and, when it asks for few enough particles and names no CSV file, builds the scene.
void parse_and_build(const std::string& text, const std::vector<std::string>& overrides) {
  io::Scene s = io::parse_scene(text, "fuzz.toml", overrides, std::filesystem::temp_directory_path());
  s.max_particles = kMaxBuild;
  for (const auto& g : s.generators)
    if (g.type == "csv") return;
  io::build_particles(s);
}

}  // namespace

Outcome scene(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&] { parse_and_build(text, {}); });
}

Outcome scene_set(const std::uint8_t* data, std::size_t size) {
  const auto input = split_set_input(data, size);  // (no structured binding: clang 14 does not capture one)
  const std::string& text = input.first;
  const std::vector<std::string>& overrides = input.second;
  return guarded([&] { parse_and_build(text, overrides); });
}

Outcome restart(const std::uint8_t* data, std::size_t size) {
  const auto input = split_set_input(data, size);  // (no structured binding: clang 14 does not capture one)
  const std::string& text = input.first;
  const std::vector<std::string>& overrides = input.second;
  std::string bug;
  Outcome o = guarded([&] {
    const std::string before = io::resolved_toml(io::parse_scene(text, "checkpoint.toml"));
    const std::string after = io::resolved_toml(io::parse_scene(text, "restart.toml", overrides));
    const auto say = [&](const std::string& what) {
      if (bug.empty()) bug = what;
    };
    if (!io::scene_changes(before, before).empty()) say("a resolved scene differs from itself");
    const auto ab = io::scene_changes(before, after, "a", "b", true),
               ba = io::scene_changes(after, before, "b", "a", true);
    if (ab.size() != ba.size()) say("the comparison is not symmetric in its count");
    for (std::size_t i = 0; i < ab.size() && i < ba.size(); ++i)
      if (ab[i].key != ba[i].key || ab[i].before != ba[i].after || ab[i].after != ba[i].before)
        say("the comparison is not symmetric at " + ab[i].key);
    const auto kb = io::resolved_keys(before), ka = io::resolved_keys(after);
    for (const auto& c : ab)
      if (!std::binary_search(kb.begin(), kb.end(), c.key) && !std::binary_search(ka.begin(), ka.end(), c.key))
        say("a change names " + c.key + ", a key of neither scene");
    std::size_t bound = 0;
    for (const auto& c : ab) bound += io::free_to_change(c.key) ? 0 : 1;
    if (io::scene_changes(before, after).size() != bound) say("the refused changes are not the non-free ones");
    if ((before == after) != ab.empty()) say("equal texts and an empty comparison disagree");
    // the resolved scene, read back as a scene (what run.toml is to a user), resolves to itself
    const io::Scene back = io::parse_scene(io::resolved_part(after), "run.toml");
    for (const auto& c : io::scene_changes(after, io::resolved_toml(back), "resolved", "read back", true))
      say("the resolved scene does not read back: " + c.text());
  });
  o.bug = bug;
  return o;
}

Outcome sweep(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string bug;
  Outcome o = guarded([&] {
    const sliding::SweepSpec s = sliding::parse_sweep(
        text, std::filesystem::path(PFSPH_SOURCE_DIR) / "sweeps" / "fuzz-input.toml", kMaxSweepRuns);
    std::vector<std::string> ids;
    for (const auto& r : s.runs) {
      ids.push_back(r.id);
      const io::Scene back = io::parse_scene(r.resolved, "spec.toml");
      for (const auto& c : io::scene_changes(r.resolved, io::resolved_toml(back), "resolved", "read back", true))
        if (bug.empty()) bug = "run " + r.id + ": its resolved scene does not read back: " + c.text();
    }
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end() && bug.empty()) bug = "two runs share an id";
  });
  o.bug = bug;
  return o;
}

Outcome lammps_export(const std::uint8_t* data, std::size_t size) {
  const auto input = split_set_input(data, size);
  const std::string text = input.first == kSetBase ? std::string(kLammpsBase) : input.first;
  const std::vector<std::string>& overrides = input.second;
  std::string bug;
  Outcome o = guarded([&] {
    io::Scene s = io::parse_scene(text, "fuzz.toml", overrides, std::filesystem::temp_directory_path());
    for (const auto& g : s.generators)
      if (g.type == "csv") throw std::invalid_argument("fuzz: a CSV generator is not exported by this target");
    s.max_particles = kMaxExport;
    std::size_t n = 0;
    for (const std::size_t k : io::count_particles(s)) n += k;
    if (n > kMaxExport) throw std::invalid_argument("fuzz: more particles than the target exports");
    const std::string resolved = io::resolved_toml(s);
    const TempDir dir;
    const std::uint64_t steps = runs::export_lammps(s, dir.path, {}, false, 1);
    const auto say = [&](const std::string& what) {
      if (bug.empty()) bug = what;
    };
    const std::string written = file_bytes(dir.path / "scene.toml");
    if (written != resolved) say("scene.toml is not the resolved scene");
    for (const auto& c : io::scene_changes(resolved, io::resolved_toml(io::parse_scene(written, "scene.toml")),
                                           "resolved", "read back", true))
      say("scene.toml does not read back: " + c.text());
    const std::string input = file_bytes(dir.path / "in.lammps");
    if (input.find("\nrun " + std::to_string(steps) + "\n") == std::string::npos)
      say("in.lammps does not run the " + std::to_string(steps) + " steps export_lammps returned");
    const std::string data_file = file_bytes(dir.path / "data.lammps");
    runs::export_lammps(s, dir.path, {}, false, 1);  // the same export again: accepted, the same files
    if (file_bytes(dir.path / "data.lammps") != data_file || file_bytes(dir.path / "in.lammps") != input)
      say("a second export of the same scene wrote other files");
  });
  o.bug = bug;
  return o;
}

Outcome lammps_input(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return guarded([&] { lammps::make_setup(io::parse_scene(text, "scene.toml"), "scene.toml"); });
}

Outcome csv(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  return guarded([&] { io::parse_particles_csv(in, "fuzz.csv"); });
}

Outcome checkpoint(const std::uint8_t* data, std::size_t size) {
  // a fresh file of our own (mkstemp: no predictable name in the shared temporary folder)
  std::string name = (std::filesystem::temp_directory_path() / "pfsph_fuzz_XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("fuzz checkpoint: cannot create a temporary file");
  for (std::size_t done = 0; done < size;) {
    const auto w = ::write(fd, data + done, size - done);
    if (w <= 0) break;
    done += static_cast<std::size_t>(w);
  }
  ::close(fd);
  Outcome o = guarded([&] { io::read_checkpoint(name); });
  std::error_code ec;
  std::filesystem::remove(name, ec);
  return o;
}

}  // namespace pfsph::fuzz
