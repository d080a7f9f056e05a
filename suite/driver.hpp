// The suite driver (`pfsph verify`, `manufactured`, `hard-cases`, `study`): runs the named cases (all when none),
// writes CASE.json, CSV data and a PNG plot per case into the output folder, and in full mode regenerates
// docs/reports/verification.md.
#pragma once
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "suite/case.hpp"

namespace pfsph::verify {

struct VerifyOptions {
  const Suite* suite = nullptr;  ///< the suite to run (required)
  bool quick = false;
  bool smoke = false;  ///< smoke sizes (implies quick; Context::smoke)
  std::filesystem::path out = "verification/results";
  std::vector<std::string> cases;  ///< empty: every case
  BackendKind backend = BackendKind::optimized;
  int threads = 0;
  std::string command;
  std::filesystem::path report;       ///< docs/reports/NAME.md to regenerate ("" : none)
  std::filesystem::path source;       ///< the source tree: the suite's fragments, data/ (with a report)
  bool report_only = false;           ///< regenerate the report from the JSON files in `out`, run nothing
  std::filesystem::path plot_script;  ///< tools/verification_plot.py ("" : no plots)
  std::string python = "/usr/bin/python3";
};

/// Runs the cases; returns the number of cases that failed (a case that throws fails, with its
/// error in CASE.json and the log).
int run_verify(const VerifyOptions& o, std::ostream& log);

/// The report from the CASE.json files in `results` (cases in report order; a missing file is listed as
/// not run) and the suite's prose fragments under `source` (Suite::fragments). Plots stay in `results`:
/// the report links to them there. Throws std::invalid_argument for a missing intro fragment or a
/// fragment that cites a measurement the case's results do not hold.
void write_report(const Suite& suite, const std::filesystem::path& results, const std::filesystem::path& report,
                  const std::filesystem::path& source);

/// A fragment's text with every {{quantity}} replaced by the case's measured value of that name
/// (check: measured, report: value; 4 significant digits). `where` names the fragment in messages.
std::string expand_fragment(const std::string& text, const CaseResult& r, const std::string& where);

}  // namespace pfsph::verify
