// The files of a run, as an Observer of the time loop. In the output folder:
//   run.toml          the resolved scene, preceded by the provenance as comments
//   series.csv        one row of observables every output.series_every steps
//   particles.pvd     time index of the frames (ParaView opens this)
//   frames/walls.vtu  static solid particles, written once and listed beside every frame
//   frames/frame_NNNNNNNNN.vtu   fluid (and moving solid) particles every output.every steps
//   csv/frame_NNNNNNNNN.csv      the same as CSV when output.csv_particles
//   checkpoint.pfc    the latest checkpoint (cadence output.checkpoint_every, the end, a signal)
//   last_good.{pfc,vtu,csv} and failure.txt when an invariant broke
//   run.lock          held (flock) while a process writes the folder
// Every file is written atomically; series.csv is appended and flushed row by row.
// A folder holds one run (io/run_folder.hpp): a fresh start replaces the files of the same run (or of
// another run only when told to), a restart removes what was written after its checkpoint and
// rewrites the PVD index from the frames that remain, so the folder looks as if the run had gone
// straight through; series.csv and run.toml record each restart.
#pragma once
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/run_folder.hpp"
#include "io/scene.hpp"
#include "io/scene_diff.hpp"
#include "io/vtu.hpp"

namespace pfsph::io {

/// `text` on one line: control characters (a newline in a path or an argument) as \xNN. What pfsph writes
/// into a comment line (provenance, restart records, warnings) passes through it.
std::string one_line(const std::string& text);

struct Provenance {
  std::string version;     ///< git describe of the source
  std::string build_type;  ///< CMake build type and compiler
  std::string backend;
  int threads = 1;
  std::string scene_file;
  std::string command;  ///< the command line
  std::string started;  ///< UTC time
  std::uint64_t seed = 0;
  std::string run_id;                ///< the run's identity (io::new_run_id), kept by its restarts
  std::string restarted_from;        ///< the checkpoint this process continues (empty: a fresh start)
  std::vector<SceneChange> changes;  ///< scene values changed at that restart (--allow-change)
  std::string text() const;          ///< "key: value" lines
};

/// Version string of this build (git describe at build time) and build description.
std::string build_version();
std::string build_description();
/// The current time, UTC, ISO 8601 (2026-12-15T08:37:37Z): provenance lines and run records.
std::string utc_now();

/// How a run treats its output folder.
struct FolderMode {
  bool restarted = false;  ///< continues the run in the folder from a checkpoint
  bool replace = false;    ///< a fresh start may replace another run's files (`pfsph run --force`)
};

class RunOutput final : public Observer {
 public:
  /// Nothing is written before on_start, which runs after the simulation has initialised (so input the
  /// simulation refuses leaves the folder as it was). on_start takes the folder's lock and, without
  /// `replace`, throws std::invalid_argument when another process holds it, when a fresh start finds
  /// another run (run.toml differs in a value the state depends on) or this run unfinished (its
  /// checkpoint before the end: continue it with --restart), or when a restart finds another run (another
  /// run id). Only then are a killed process's temporaries removed.
  RunOutput(std::filesystem::path dir, const Scene& scene, Provenance prov, FolderMode mode);
  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim) override;
  void on_finish(const Simulation& sim) override;
  void on_abort(const Simulation& sim, const std::string& reason) override;

  const std::filesystem::path& dir() const { return dir_; }
  /// The latest checkpoint of the run whose folder is `dir`.
  static std::filesystem::path checkpoint_in(const std::filesystem::path& dir) { return dir / "checkpoint.pfc"; }
  std::filesystem::path checkpoint_path() const { return checkpoint_in(dir_); }
  void write_checkpoint_now(const Simulation& sim, const std::filesystem::path& path) const;
  /// on_abort wrote last_good.{pfc,vtu,csv} (an invariant broke after the run had started).
  bool wrote_last_good() const { return wrote_last_good_; }

 private:
  void write_frame(const Simulation& sim);
  void write_series_row(const Simulation& sim);
  std::string header() const;
  void claim_folder(const Simulation& sim);
  void write_pvd_index() const;
  void continue_series(const Simulation& sim);
  std::string restart_record(const Simulation& sim) const;

  std::filesystem::path dir_;
  const Scene& scene_;
  Provenance prov_;
  FolderMode mode_;
  std::unique_ptr<FolderLock> lock_;
  bool wrote_last_good_ = false;
  std::ofstream series_;
  std::vector<PvdEntry> pvd_;
  std::vector<std::size_t> moving_, static_solids_;
  std::uint64_t last_frame_step_ = static_cast<std::uint64_t>(-1);
};

}  // namespace pfsph::io
