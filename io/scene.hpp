// Scene files (TOML). A scene describes the domain, the particles (generators), the physics
// parameters and effects, the integrator, schedules, settling, run length, outputs and the seed.
// Every key is listed with its type, unit, default and model.md section in scene_keys(); that table
// is also what validates a file (an unknown key is an error naming it) and what
// `pfsph keys` prints as docs/scene-keys.md.
#pragma once
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/particles.hpp"
#include "core/run_config.hpp"

namespace pfsph::io {

/// A scene that cannot be used; the message names the file, the key and what was expected.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Lattice { fcc, sc };

/// One particle generator of a scene ([[particles]] table).
struct GeneratorSpec {
  std::string type;  ///< block, drop, cap, plate, film, csv
  Kind kind = Kind::fluid;
  Lattice lattice = Lattice::fcc;
  double spacing = 0.0;                       ///< lattice constant (fcc cube side or sc spacing); 0 = from n0/mass
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< block/film/plate extent (plate, film: x-y only)
  Vec3 centre = Vec3::Zero();                 ///< drop: the sphere's centre; cap: x-y of its base's centre (z unused)
  double radius = 0.0;          ///< drop: the sphere's radius; cap: the radius of the sphere of the cap's volume
  double angle = 0.0;           ///< cap: its contact angle (degrees)
  double surface = 0.0;         ///< plate: height of the wall surface; film, cap: the surface it lies on
  std::string side = "below";   ///< plate: solid below or above the surface
  int layers = 0;               ///< plate: solid layers (0 = enough for >= 4 layers and >= h)
  double jitter = 0.0;          ///< plate: each site displaced by up to this fraction of the nearest-neighbour distance
  double thickness = 0.0;       ///< film: the slab's height (fill = layers) or its mean thickness (fill = volume)
  std::string fill = "layers";  ///< film: whole lattice layers in the slab, or a volume (a partial top layer)
  Vec3 velocity = Vec3::Zero();
  std::string file;  ///< csv
};

struct OutputSpec {
  std::uint64_t every = 0;         ///< VTU frame every N steps (0: first and last only)
  std::uint64_t series_every = 1;  ///< time-series row every N steps
  bool vtu = true;
  bool csv_particles = false;
  std::uint64_t checkpoint_every = 0;  ///< 0: only at the end and on a signal
};

struct Scene {
  std::filesystem::path file;
  std::string name, description;
  RunConfig run;
  std::vector<GeneratorSpec> generators;
  OutputSpec output;
  std::optional<double> s_sf_ratio;    ///< s_sf given as a ratio to s_ff
  std::vector<std::string> warnings;   ///< things worth knowing that do not stop a run
  std::vector<std::size_t> generated;  ///< particles made by each generator (build_particles)
  /// build_particles refuses a scene that would generate more (not a scene key: 32-bit ids bound it;
  /// the fuzz targets lower it to keep each input cheap)
  std::size_t max_particles = 0xFFFFFFFFu;
};

/// A documented scene key: section ("physics", "particles.drop", ...), key, type, unit, default,
/// where the value comes from (model.md section) and what it means.
struct KeyDoc {
  std::string section, key, type, unit, default_value, source, meaning;
};
const std::vector<KeyDoc>& scene_keys();
/// docs/scene-keys.md, generated from scene_keys().
std::string scene_keys_markdown();

/// Whether `c` may appear in a scene name: letters, digits and . _ + - (ASCII).
bool scene_name_char(char c);
/// What makes `name` unusable as a run's folder name (`pfsph run` writes to output/<name>), or "" when it is
/// fine: empty, ".", "..", a character other than scene_name_char's (a '/', '\\', NUL or control
/// character among them), or a leading '.' or '-'. The scene parser refuses such a [scene] name with it.
std::string scene_name_problem(const std::string& name);

/// Parses and validates a scene file; `overrides` are "dotted.key=value" strings (--set).
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
/// The same from text (tests); `name` stands for the file name in messages.
Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides = {},
                  const std::filesystem::path& base_dir = ".");

/// The resolved scene as TOML (every parameter with the value used), for provenance and `pfsph check`.
std::string resolved_toml(const Scene& s);

/// Most levels of arrays and inline tables a TOML text pfsph reads may nest (toml11 recurses on each).
inline constexpr std::size_t kMaxTomlNesting = 64;

/// Why `text` is not given to toml11 ("line L, column C: ..."): it is not UTF-8, or its arrays and inline
/// tables nest deeper than kMaxTomlNesting; "" when it may be parsed. Every TOML text pfsph parses (scenes,
/// --set values, sweep files, recorded resolved scenes) is checked by it first.
std::string toml_text_problem(const std::string& text);

/// `x` as a TOML basic string that reads back as `x`: quotes, \" and \\, \n and \t, other control
/// characters (U+0000 to U+001F, U+007F) as \uXXXX (TOML 1.0). The one writer of strings into TOML: the
/// resolved scene (run.toml, checkpoints, the exported scene.toml), the sweep's --set values, spec.toml.
std::string toml_string(const std::string& x);

/// Builds the particles; adds one WallRegion per plate to s.run.walls. Throws SceneError.
ParticleSet build_particles(Scene& s);

/// The particles each generator of `s` makes, without making them: the same generators as build_particles
/// (lattice regions counted per axis, drops and CSV rows one by one), the same refusals (the particle
/// limit, a generator that makes nothing). Agrees exactly with build_particles (tests/test_scene.cpp).
std::vector<std::size_t> count_particles(const Scene& s);

/// A run's size before anything is allocated (`pfsph check` prints it; a run refuses a scene beyond the
/// machine's memory with it).
struct RunEstimate {
  std::size_t particles = 0;  ///< count_particles, summed
  double bytes = 0.0;         ///< estimated peak resident memory of `pfsph run` (conservative: see memory_bytes)
};
/// Estimated peak resident bytes of `pfsph run` on `particles` particles with `backend`, at a lattice
/// number density `density` (particles per h^3; neighbour lists grow with it): fixed + per particle, from
/// measured peaks with a margin (io/generators.cpp says which and why; docs/reports/performance.md).
double memory_bytes(std::size_t particles, BackendKind backend, double density);
/// count_particles and memory_bytes for the scene (its densest generator's lattice; CSV: the default density).
RunEstimate estimate_run(const Scene& s, BackendKind backend);
/// This machine's physical memory in bytes (sysconf), or the cgroup's memory limit when smaller (a
/// container, a batch job); 0 when it cannot be told.
std::uint64_t physical_memory();
/// This process's peak resident memory (VmHWM of /proc/self/status) in bytes; 0 where it cannot be told.
/// What pfsph bench and pfsph-lammps report as memory.
double peak_rss_bytes();
/// Refuses a scene whose estimate exceeds `memory` bytes (0: unknown, no check): "scene NAME would make N
/// particles needing about B GiB (estimate, BACKEND backend), more than this machine's M GiB of memory".
void check_memory(const Scene& s, const RunEstimate& e, BackendKind backend, std::uint64_t memory = physical_memory());

/// Lattice constant from density: fcc cube side (4 m/n0)^(1/3), sc spacing (m/n0)^(1/3).
double default_spacing(Lattice l, double n0, double mass);
/// Spacing between lattice layers normal to a cube axis: a/2 for fcc, a for sc.
double layer_spacing(Lattice l, double a);

}  // namespace pfsph::io
