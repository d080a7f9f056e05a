// Sweeps of sliding drops (issue 7; docs/reports/sliding-drops.md): a sweep file describes groups of runs,
// each group a base scene and axes (radii x inclinations x viscosities x wettabilities, or any scene
// key) whose Cartesian product is expanded into one run per combination. Runs are kept in
// OUTPUT/runs/ID/ with their own status, so a finished run is never redone, a failed one is reported
// (and retried on request), and a run interrupted by SIGTERM resumes from its checkpoint. The same
// runs can be written as a manifest, one command per line, that GNU Parallel (locally or across hosts
// over ssh) or a Slurm job array executes; `pfsph sweep FILE` afterwards only collects.
//
// Sweep file (TOML):
//   [sweep]  name, description, notes (Markdown for the report), output (default sweeps/results/NAME, relative to the
//   working
//            directory), report (a Markdown file written by the collect step, relative to the sweep
//            file; optional), threads (per run; 0: OMP_NUM_THREADS, else every core), backend
//   [[group]] name, base (scene file, relative to the sweep file), set (array of "key=value"
//            overrides for every run of the group), compare_with (a prewetted group: the dry group whose
//            runs at the same R, alpha, mu and wettability its runs are compared with; default: every dry
//            run), [group.axes] KEY = [values...]
// A group whose base has no drop (plates and films only) is a film check: its runs are measured as films
// (sliding/measure.hpp analyse_film), not tracked as drops.
// Axis keys: radius (the base's drop: radius, and its centre raised to keep the gap to the plate),
// alpha (the base's alpha schedule's final value, else physics.alpha), viscosity, s_sf_ratio, gravity
// (physics.*), or any dotted scene key as for --set.
#pragma once
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/backend.hpp"

namespace pfsph::sliding {

struct RunSpec {
  std::string id;              ///< folder name under OUTPUT/runs: group and axis values ("dry-R2-a45-mu0.3-w0.5")
  std::string group;           ///< group name
  std::string compare_with;    ///< a prewetted group: the dry group its runs are paired with ("": any dry run)
  bool film_check = false;     ///< the group's base has plates and films only: a film check, not a drop
  std::filesystem::path base;  ///< the base scene (the sweep file's directory / base_name)
  std::string base_name;       ///< as the sweep file writes it (relative to the sweep file)
  std::vector<std::string> overrides;                       ///< --set strings, in order
  std::vector<std::pair<std::string, std::string>> labels;  ///< axis key -> value text
  std::string resolved;  ///< the run's resolved scene (io::resolved_toml of base + overrides): what its folder records
};

struct SweepSpec {
  std::filesystem::path file;
  std::string name, description;
  std::string notes;             ///< what the runs showed (Markdown), printed in the report
  std::filesystem::path output;  ///< default output folder
  std::filesystem::path report;  ///< Markdown report ("" : none), absolute or relative to the working directory
  int threads = 0;
  BackendKind backend = BackendKind::optimized;
  std::vector<RunSpec> runs;  ///< the expansion, in file order (groups) and axis order
};

/// Parses and expands a sweep file. Throws std::invalid_argument naming the file and the key for a
/// malformed sweep (unknown key, empty axis, duplicate run id, a base scene that does not parse).
SweepSpec load_sweep(const std::filesystem::path& file);

/// Most runs a sweep file may expand to (the product of a group's axis lengths, summed over the groups),
/// refused by name before any run's scene is read (parse_sweep's max_runs; the fuzz target passes fewer).
inline constexpr std::size_t kMaxSweepRuns = 10000;

/// Refuses (std::invalid_argument, one line naming the run, its folder and the keys that differ) a run
/// folder under OUT/runs made by other settings than the sweep file now gives: its spec.txt (base and
/// --set lines) or its spec.toml (the resolved scene, so a changed base scene is seen too). Folders
/// without a spec are not checked. Called for every run before a sweep runs, collects or writes a manifest.
void check_run_folders(const SweepSpec& s, const std::filesystem::path& out);
SweepSpec parse_sweep(const std::string& text, const std::filesystem::path& file, std::size_t max_runs = kMaxSweepRuns);

enum class RunStage { pending, running, interrupted, failed, done };
const char* to_string(RunStage s);
struct RunStatus {
  RunStage state = RunStage::pending;
  std::string message;  ///< why it failed / where it was interrupted
};
/// OUTPUT/runs/ID/status (absent: pending).
RunStatus read_status(const std::filesystem::path& out, const RunSpec& r);

struct RunOptions {
  int threads = 0;
  BackendKind backend = BackendKind::optimized;
  const std::atomic<bool>* stop = nullptr;  ///< SIGTERM/SIGINT: checkpoint and return interrupted
  bool retry_failed = false;                ///< a failed run starts again from scratch
  bool remeasure = false;                   ///< done runs: measure again from their final checkpoint
  std::string command;                      ///< the command line, for provenance
  std::filesystem::path plot_script;        ///< tools/sliding_plot.py ("" : no plots)
  std::function<void(const std::string&)> log;
};

/// Runs one run unless it is done (returns done without running) or failed (returns failed, unless
/// retry_failed), or another process holds its lock (returns running: OUTPUT/runs/ID/lock, flock).
/// Resumes from OUTPUT/runs/ID/checkpoint.pfc when present; the run's cost accumulates across
/// processes (OUTPUT/runs/ID/cost). When the run ends it is
/// measured (sliding/measure.hpp): OUTPUT/runs/ID/result.json, final.csv, and status "done".
/// A run whose folder holds other overrides than the spec's is refused (the sweep file changed).
/// With remeasure, a done run is measured again from its final checkpoint (the analysis changed; no
/// step is run), keeping its recorded cost.
RunStage run_one(const SweepSpec& s, const RunSpec& r, const std::filesystem::path& out, const RunOptions& o);

/// The manifest: one shell command per run that is not done, each `PROGRAM sweep FILE --run ID
/// --output OUT` with absolute, quoted paths (a shared file system is assumed across hosts). Failed
/// runs are listed only with retry_failed (their lines then carry --retry-failed).
std::string manifest(const SweepSpec& s, const std::filesystem::path& out, const std::filesystem::path& program,
                     int threads, bool retry_failed = false);

struct SweepSummary {
  std::size_t total = 0, done = 0, failed = 0, pending = 0, interrupted = 0, running = 0;
  std::vector<std::string> failures;  ///< "ID: message"
};
/// Collects every run's result into OUTPUT/results.csv and OUTPUT/fits.csv (the Podgorski fit per
/// plate and wettability), and writes the report when the sweep names one.
/// `plot_script` (tools/sliding_plot.py, run by /usr/bin/python3) draws the report's figures.
SweepSummary collect(const SweepSpec& s, const std::filesystem::path& out, const std::string& command,
                     const std::filesystem::path& plot_script, std::ostream& log);

/// Runs every run in order (resumable), then collects. Stops at the first interrupted run.
SweepSummary run_sweep(const SweepSpec& s, const std::filesystem::path& out, const RunOptions& o, std::ostream& log);

}  // namespace pfsph::sliding
