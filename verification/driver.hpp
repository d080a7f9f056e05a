// `pfsph verify`: runs the named cases (all when none), writes CASE.json, CSV data and a PNG plot
// per case into the output folder, and in full mode regenerates docs/verification.md.
#pragma once
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "verification/case.hpp"

namespace pfsph::verify {

struct VerifyOptions {
  const Suite* suite = &verification_suite();
  bool quick = false;
  bool smoke = false;  ///< smoke sizes (implies quick; Context::smoke)
  std::filesystem::path out = "verification/results";
  std::vector<std::string> cases;  ///< empty: every case
  BackendKind backend = BackendKind::optimized;
  int threads = 0;
  std::string command;
  std::filesystem::path report;       ///< docs/verification.md to regenerate ("" : none)
  bool report_only = false;           ///< regenerate the report from the JSON files in `out`, run nothing
  std::filesystem::path plot_script;  ///< tools/verification_plot.py ("" : no plots)
  std::string python = "/usr/bin/python3";
};

/// Runs the cases; returns the number of cases that failed (a case that throws fails, with its
/// error in CASE.json and the log).
int run_verify(const VerifyOptions& o, std::ostream& log);

/// docs/verification.md from the CASE.json files in `results` (cases in report order; a missing
/// file is listed as not run). Plots are copied next to the report, into `<report stem>/`.
void write_report(const Suite& suite, const std::filesystem::path& results, const std::filesystem::path& report);

}  // namespace pfsph::verify
