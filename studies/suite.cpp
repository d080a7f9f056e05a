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
          {"sigma-resolution", "III.A", "Surface tension against drop radius (1.77 ... 5.85 h)",
           "6 min at 2 threads (measured: a slab and 5 drops up to 32,997 particles)",
           "sigma_R approaches the slab's non-monotonically (21.5, 7.7, 10.6, 9.2, 5.5 % at R = 1.77 ... 5.85 h): the "
           "drops' frozen-in structure differs (docs/verification.md), so 5 % is not reached at affordable sizes and R "
           "= 2.5 h gives 10 % for 7.5 s.",
           run_sigma_resolution},
          {"angle-resolution", "III.B", "Static contact angle against drop radius",
           "3.5 min at 2 threads (4 sessile drops, R = 1.5 ... 4 h)",
           "The R = 4 h drop still drifts (-2.3 +- 0.4 deg) after a protocol lengthened by (R/3)^1.5, so R = 3 h is "
           "the reference; R = 1.5 and 2 h lie 4.0 and 1.7 % below it.",
           run_angle_resolution},
          {"poiseuille-dt", "model.md §9", "Poiseuille start-up error against the time step", "10 s at 2 threads",
           "The start-up error is 1.75-1.95 % at every dt from 0.9 to 0.11 of the bound: the wall treatment's spatial "
           "error, not the time step, sets it.",
           run_poiseuille_dt},
          {"thermostat-dt", "VI", "Kinetic-temperature bias against the time step",
           "5 min at 2 threads (4 noise boxes, dt = 0.08 ... 0.01)",
           "T_kin/T* - 1 lies within +-0.9 % at dt = 0.08 ... 0.01 (errors 0.4-0.7 %): no dt bias is resolved at T* = "
           "1e-3, mu = 0.5.",
           run_thermostat_dt},
          {"kernel", "model.md §2", "Kernel constant: exact 9/(40 pi) against the literature's 81/(359 pi)",
           "20 s at 2 threads",
           "The literature constant raises every density by 3240/3231 and lowers the slab sigma by 0.79 % at the same "
           "cost.",
           run_kernel},
          {"backend", "model.md §12", "Reference against optimised backend at equal error",
           "20 s (the reference is serial)",
           "The same error to 7e-18; the reference takes 27.7x the optimised backend's time (2 threads).", run_backend},
          {"statistics", "VI", "Statistical error bars of T_kin and D against run length",
           "3.7 min at 2 threads (4 noise boxes, plateaus 1250 ... 10000 steps)",
           "The T_kin error bar falls as L^-0.496; D's as L^-0.23 (its error bar comes from 4 particle groups and is "
           "noisier).",
           run_statistics},
      },
      "cheapest setting for "};
  return s;
}

}  // namespace pfsph::study
