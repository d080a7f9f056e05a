// The verification suite (issue 4; docs/reports/verification.md): one case per calibration or analytic
// target of the paper. A case runs its scenes, measures with the observables of model.md §10,
// compares each measurement with its target and writes CASE.json (+ CSV data and a PNG plot) into
// its output folder.
//
// A gated comparison is a Check: measured value, its uncertainty, target, tolerance and a relation;
// the tolerance's derivation is part of the check (and of the report). Numbers that are reported but
// not gated (ratios to an estimate, fitted calibration values) are Reports: they cannot fail, so they
// are kept apart from the checks.
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.hpp"

namespace pfsph::verify {

/// How a check's measured value is compared with its target.
enum class Relation {
  within,    ///< |measured - target| <= tolerance
  at_most,   ///< measured <= target + tolerance
  at_least,  ///< measured >= target - tolerance
};

struct Check {
  std::string quantity;
  double measured = 0.0;
  double error = 0.0;  ///< the measured value's standard uncertainty (statistical and stated systematic)
  double target = 0.0;
  double tolerance = 0.0;
  Relation relation = Relation::within;
  std::string derivation;  ///< where target and tolerance come from
  bool pass = false;
};

/// Builds a check and decides it. A non-finite measured value or tolerance fails.
Check make_check(std::string quantity, double measured, double error, double target, double tolerance,
                 Relation relation, std::string derivation);

struct Report {
  std::string quantity;
  double value = 0.0;
  double error = 0.0;
  std::string note;
};

struct CaseResult {
  std::string name;
  std::string mode;  ///< "quick" or "full"
  std::vector<Check> checks;
  std::vector<Report> reports;
  std::vector<std::string> notes;       ///< protocol, equilibrium detection, what was seen
  std::vector<std::string> data_files;  ///< CSV files written (relative to the output folder)
  std::string plot;                     ///< PNG (relative to the output folder), "" if none
  double seconds = 0.0;                 ///< wall time of the case
  bool pass() const;                    ///< every check passes and there is at least one
};

struct NoiseBoxRuns;  // the thermostat and diffusion cases share their runs (thermostat.cpp)

/// What a case is run with.
struct Context {
  bool quick = false;
  /// smoke sizes (with quick): the sanitizer build's run of suites whose quick variants take minutes
  /// at -O0 under AddressSanitizer; a case that has no smoke size runs its quick size
  bool smoke = false;
  std::filesystem::path out;  ///< output folder (CASE.json, CASE-*.csv, CASE.png)
  BackendKind backend = BackendKind::optimized;
  int threads = 0;  ///< <= 0: OMP_NUM_THREADS, else every core
  std::string command;
  std::string suite = "verify";  ///< the subcommand, for provenance lines
  std::function<void(const std::string&)> log;
  mutable std::shared_ptr<NoiseBoxRuns> noise_box;  ///< filled by the first of thermostat/diffusion to run
  void say(const std::string& m) const {
    if (log) log(m);
  }
};

struct CaseInfo {
  std::string name;
  std::string section;  ///< the paper's section
  std::string title;
  std::function<CaseResult(const Context&)> run;
};

/// A suite of cases that one subcommand runs and one generated report describes: `pfsph verify`
/// (verification/, docs/reports/verification.md), `pfsph manufactured`, `pfsph hard-cases` and
/// `pfsph study` share the driver, the CASE.json format and the report writer.
///
/// The report's prose that is not generated from measurements lives in markdown fragments in the
/// suite's `fragments` folder (read when the report is written, from the source tree the report is
/// written into): `intro.md`, the report's opening paragraph, and `CASE.md`, what the full runs of a
/// case showed. A fragment cites a measurement as {{quantity}}: the measured value of the case's check,
/// or the value of its report, of that name (an unknown name stops the report).
struct Suite {
  std::string command;            ///< the subcommand: "verify", "manufactured"
  std::string title;              ///< the report's heading
  std::string label;              ///< CTest label of the quick variants
  std::filesystem::path results;  ///< default output folder (relative to the working directory)
  std::string report;             ///< the report's path under docs/ (reports/NAME.md)
  std::string plot_script;        ///< under tools/
  std::string fragments;          ///< the prose's folder, relative to the source tree (verification/fragments)
  std::vector<CaseInfo> cases;    ///< in report order
  /// Reports whose quantity starts with this are also collected into a summary table at the top of
  /// the report ("" : none); the accuracy-cost study's "cheapest setting for" lines.
  std::string summary_prefix;
  /// throws std::invalid_argument naming the known cases
  const CaseInfo& find(const std::string& name) const;
};

const char* to_string(Relation r);
/// CASE.json: case, mode, pass, checks (quantity, measured, error, target, tolerance, relation,
/// derivation, pass), reports, notes, files, seconds and the provenance (version, build, backend,
/// threads, command).
std::string to_json(const CaseResult& r, const Context& ctx);
CaseResult from_json(const std::string& text);  ///< the inverse (the report reads the files back)

}  // namespace pfsph::verify
