#include "hardcases/suite.hpp"

namespace pfsph::hard {

const verify::Suite& suite() {
  static const verify::Suite s{
      "hard-cases",
      "Hard cases",
      "hard-cases",
      "hardcases/results",
      "reports/hard-cases.md",
      "hard_cases_plot.py",
      "hardcases/fragments",
      {
          {"timestep", "model.md §9",
           "Time step: 0.9 of the bound for 10^4 steps, the true limit by bisection, refusal beyond the bound, a "
           "forced divergent step caught",
           run_timestep},
          {"high-reynolds", "model.md §5, §6", "Two drops colliding at the lowest viscosity and strongest cohesion",
           run_high_reynolds},
          {"strong-adhesion", "model.md §6, §8", "A drop at s_sf = s_ff on a 45 degree plate (spreads into a film)",
           run_strong_adhesion},
          {"noise", "model.md §7", "Noise at the largest T*, in a periodic box and with a wall", run_noise},
          {"slide-impact", "model.md §8", "A drop sliding at alpha = 90 and a drop hitting the plate",
           run_slide_impact},
          {"close-pairs", "model.md §1, §9", "Random start with pairs at 0.01 h; identical positions refused",
           run_close_pairs},
          {"degenerate", "model.md §1, §12a",
           "One particle, no neighbours, no fluid, a drop across the periodic corner, the smallest periodic box",
           run_degenerate},
          {"mach", "model.md §10",
           "Sliding drops launched towards the Mach limit: the monitor's warning, compression against Mach, refusal at "
           "Mach > 1",
           run_mach},
          {"long-run", "model.md §9", "A closed periodic box for 10^5 steps: momentum, energy", run_long_run},
      },
      ""};
  return s;
}

}  // namespace pfsph::hard
