#include "studies/suite.hpp"

namespace pfsph::study {

const verify::Suite& suite() {
  static const verify::Suite s{
      "study",
      "What accuracy costs in time",
      "Each case turns one knob a user chooses (drop resolution, time step, kernel constant, backend, run length) "
      "and measures what it buys: an observable's relative error against an analytic value or the most resolved "
      "affordable run, beside the wall time of each setting on this machine (named in each case's notes). The "
      "plots put error against wall time on log axes, one curve per knob (work-precision). Each case lists the "
      "cheapest setting that reaches 1 %, 5 % and 10 % (error plus its statistical uncertainty at most the level); "
      "the summary table below collects them. Times are whole runs of the "
      "verification suites' own protocols (settling included), measured once each: ratios within one run are "
      "meaningful, absolute seconds depend on the machine's load.",
      "accuracy-cost",
      "studies/results",
      "accuracy-cost.md",
      "study_plot.py",
      {
          {"sigma-resolution", "III.A", "Surface tension against drop radius (1.77 ... 5.85 h)", "", "",
           run_sigma_resolution},
          {"angle-resolution", "III.B", "Static contact angle against drop radius", "", "", run_angle_resolution},
          {"poiseuille-dt", "model.md §9", "Poiseuille start-up error against the time step", "", "",
           run_poiseuille_dt},
          {"thermostat-dt", "VI", "Kinetic-temperature bias against the time step", "", "", run_thermostat_dt},
          {"kernel", "model.md §2", "Kernel constant: exact 9/(40 pi) against the literature's 81/(359 pi)", "", "",
           run_kernel},
          {"backend", "model.md §12", "Reference against optimised backend at equal error", "", "", run_backend},
          {"statistics", "VI", "Statistical error bars of T_kin and D against run length", "", "", run_statistics},
      },
      "cheapest setting for "};
  return s;
}

}  // namespace pfsph::study
