#include "hardcases/suite.hpp"

namespace pfsph::hard {

const verify::Suite& suite() {
  static const verify::Suite s{
      "hard-cases",
      "Hard cases",
      "Scenes chosen to break a weaker code: time steps at and beyond the stability bound, the paper's highest "
      "Reynolds number, the strongest adhesion, the hottest noise, vertical plates and impacts, random starts with "
      "pairs at 0.01 h, degenerate particle sets and boxes, drops near the Mach limit, and a long closed run. Every "
      "run is stepped to its end with Simulation's guards active (finite state, density in the EOS's range, no "
      "fluid inside a wall, Mach below 1, checked after each step); the cases gate what must hold beside them (a "
      "total energy that does not grow, momentum to its round-off bound, exact answers where there is one) and, "
      "for input that must be refused, the message. The time series of each case (energy rise in units of the "
      "Mach-0.01 energy, Mach number) are plotted.",
      "hard-cases",
      "hardcases/results",
      "hard-cases.md",
      "hard_cases_plot.py",
      {
          {"timestep", "model.md §9",
           "Time step: 0.9 of the bound for 10^4 steps, the true limit by bisection, "
           "refusal beyond the bound, a forced divergent step caught",
           "84 s on a quiet core (10^4 steps of a 2566-particle drop, 9 trials of 2000 steps); the run shown ran "
           "beside a CI job",
           "The bound is conservative by a factor of 7.7 for a free drop (sound-speed bound 0.0833 at c = 1): dt = "
           "7.74 x "
           "bound ran 2000 steps with the guards holding and no energy gain, 8 x bound diverged (Mach 0.6 within 300 "
           "steps). "
           "At 0.9 of the bound the energy only fell over 10^4 steps and momentum stayed at 2e-14 (bound 1e-10). A "
           "fixed dt "
           "beyond the bound is refused naming the limiting bound and integrator.force; forced far beyond it, the "
           "guards stop "
           "the run and Simulation::run leaves the last good state.",
           run_timestep},
          {"high-reynolds", "model.md §5, §6", "Two drops colliding at the lowest viscosity and strongest cohesion",
           "9 s on one core",
           "Re = 1200 (eq. 14 with the relative speed): the drops coalesce, Mach reaches 0.22 during the impact, the "
           "energy "
           "only falls and momentum stays at round-off (2e-13).",
           run_high_reynolds},
          {"strong-adhesion", "model.md §6, §8", "A drop at s_sf = s_ff on a 45 degree plate (spreads into a film)",
           "2.5 min on one core (two runs of 8000 steps, R = 2.5 h on a 24 x 24-cell plate)",
           "At s_sf = s_ff the drop spreads into a film (86 % of the fluid within 0.5 h of the wall). Settled or not, "
           "the "
           "full-size drop holds; the quick size (R = 1.2 h) released unsettled pushes one particle between the top "
           "solid "
           "layer's particles at step ~330 (also at s_sf = 0.8 s_ff and mu = 0.1), which the wall guard names: small "
           "drops "
           "need the settling the shipped scenes do.",
           run_strong_adhesion},
          {"noise", "model.md §7", "Noise at the largest T*, in a periodic box and with a wall",
           "4 min on one core (2048-particle box, 5000 steps; a drop on a plate, 3000 steps)",
           "The box heats from its cold lattice to 1.33 T* over 200 t (the released lattice energy the thermostat case "
           "anneals away); momentum stays at 5e-15. The drop on the plate stays hot, 30 T*, from the relaxation of its "
           "lattice cut, with no wall entry.",
           run_noise},
          {"slide-impact", "model.md §8", "A drop sliding at alpha = 90 and a drop hitting the plate",
           "29 s on a quiet core; the run shown ran beside a CI job",
           "At alpha = 90 the drop slides at 5.5e-3 h/t and stays attached; the impact at 0.05 h/t reaches the plate "
           "with "
           "the energy only falling and no wall entry (lowest fluid particle 0.004 h below the surface plane, above "
           "the "
           "solid's top layer).",
           run_slide_impact},
          {"close-pairs", "model.md §1, §9", "Random start with pairs at 0.01 h; identical positions refused",
           "7 s on one core",
           "From uniform random positions with five pairs at 0.01 h (densities up to 2.05 rho0, Mach 0.3 in the first "
           "steps) the damped liquid relaxes: the closest pair ends at 0.27 h, energy only falls, momentum at "
           "round-off.",
           run_close_pairs},
          {"degenerate", "model.md §1, §12a",
           "One particle, no neighbours, no fluid, a drop across the periodic corner, the smallest periodic box",
           "2 s on one core",
           "One particle follows x0 + v0 t + g t^2/2 to 2e-13 h; isolated particles feel exactly zero force; a plate "
           "without fluid steps; a drop across the periodic corner has the densities of the same drop in the middle to "
           "3e-15; the 2 h box (2 cells per axis, a lattice seam) gives the same forces on both backends to 1.5e-15.",
           run_degenerate},
          {"mach", "model.md §10",
           "Sliding drops launched towards the Mach limit: the monitor's warning, "
           "compression against Mach, refusal at Mach > 1",
           "42 s on a quiet core; the run shown ran beside a CI job",
           "At mu = 0.01 a drop settled on the 45 degree plate and released under g up to 0.04 holds up to Mach 0.50; "
           "at "
           "g = 0.04 (Mach 0.65) a fluid particle is driven into the wall and the guard stops the run. The monitor "
           "warns "
           "exactly when Mach exceeds 0.1; results are trustworthy below it (density error ~ Ma^2 <= 1 %).",
           run_mach},
          {"long-run", "model.md §9", "A closed periodic box for 10^5 steps: momentum, energy",
           "46 s on one core (10^5 steps, 500 particles)",
           "Over 10^5 steps momentum stays at 1.3e-14 (bound 2.4e-11), the energy never rises, and the initial "
           "Mach-0.01 "
           "motion decays to 1.5e-10 of its kinetic energy.",
           run_long_run},
      },
      ""};
  return s;
}

}  // namespace pfsph::hard
