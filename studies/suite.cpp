#include "studies/suite.hpp"

namespace pfsph::study {

const verify::Suite& suite() {
  static const verify::Suite s{
      "study",
      "What accuracy costs in time",
      "accuracy-cost",
      "studies/results",
      "reports/accuracy-cost.md",
      "study_plot.py",
      "studies/fragments",
      {
          {"sigma-resolution", "III.A", "Surface tension against drop radius (1.77 ... 5.85 h)", run_sigma_resolution},
          {"angle-resolution", "III.B", "Static contact angle against drop radius", run_angle_resolution},
          {"poiseuille-dt", "model.md §9", "Poiseuille start-up error against the time step", run_poiseuille_dt},
          {"thermostat-dt", "VI", "Kinetic-temperature bias against the time step", run_thermostat_dt},
          {"kernel", "model.md §2", "Kernel constant: exact 9/(40 pi) against the literature's 81/(359 pi)",
           run_kernel},
          {"backend", "model.md §12", "Reference against optimised backend at equal error", run_backend},
          {"statistics", "VI", "Statistical error bars of T_kin and D against run length", run_statistics},
          {"noise-distribution", "VI, model.md §7",
           "Gaussian against uniform noise variates: T_kin, D and a sessile angle, and their cost",
           run_noise_distribution},
      },
      "cheapest setting for "};
  return s;
}

}  // namespace pfsph::study
