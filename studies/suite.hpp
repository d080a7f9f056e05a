// What accuracy costs in time (issue 6; docs/reports/accuracy-cost.md): each case turns one knob (drop
// resolution, time step, kernel constant, backend, run length), measures an observable's error
// against an analytic value or the most resolved run, and the wall time each setting took, on this
// machine. The report's work-precision plots put error (log) against wall time (log), one curve per
// knob, and each case names the cheapest setting that reaches 1 %, 5 % and 10 %.
// `pfsph study` runs it through the verification suite's driver (same options, CASE.json, report).
#pragma once
#include <string>
#include <vector>

#include "suite/case.hpp"

namespace pfsph::study {

const verify::Suite& suite();

/// One measured setting: the knob's value, the observable's relative error (and its statistical
/// uncertainty) and the wall time of the run.
struct Point {
  std::string curve;  ///< which knob and observable ("R, sigma")
  double setting = 0, error = 0, error_err = 0, seconds = 0;
  std::string label;  ///< the setting in words ("R = 2.5 h")
};
/// The cheapest point (least wall time) whose error + its uncertainty is at most `level`, or nullptr.
const Point* cheapest(const std::vector<Point>& points, double level);
/// "R = 2.5 h (41 s)", or "not reached (best: 7.3 % at ...)".
std::string cheapest_text(const std::vector<Point>& points, double level);

/// The CPU model and core count (/proc/cpuinfo), for "measured on".
std::string machine();

verify::CaseResult run_sigma_resolution(const verify::Context& ctx);
verify::CaseResult run_angle_resolution(const verify::Context& ctx);
verify::CaseResult run_poiseuille_dt(const verify::Context& ctx);
verify::CaseResult run_thermostat_dt(const verify::Context& ctx);
verify::CaseResult run_kernel(const verify::Context& ctx);
verify::CaseResult run_backend(const verify::Context& ctx);
verify::CaseResult run_statistics(const verify::Context& ctx);
verify::CaseResult run_noise_distribution(const verify::Context& ctx);

}  // namespace pfsph::study
