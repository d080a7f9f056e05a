#include "manufactured/suite.hpp"

namespace pfsph::manufactured {

const verify::Suite& suite() {
  static const verify::Suite s{
      "manufactured",
      "Manufactured and analytic solutions",
      "manufactured",
      "manufactured/results",
      "reports/manufactured.md",
      "manufactured_plot.py",
      "manufactured/fragments",
      {
          {"operators", "model.md §2-§6",
           "Operators on prescribed fields: density sum, pressure gradient, Morris viscous term, interaction force on "
           "a bulk; orders in h/λ and dx/h",
           run_operators},
          {"integrator", "model.md §9",
           "Integrator order: a pair in the well of φ (exact by quadrature) and a periodic lattice wave, at Δt, Δt/2, "
           "Δt/4",
           run_integrator},
          {"poiseuille", "model.md §5, §8",
           "Body-force-driven Poiseuille flow between two walls: start-up series and steady parabola, order with "
           "channel width",
           run_poiseuille},
          {"couette", "model.md §5, §8", "Plane Couette flow: start-up series and steady linear profile", run_couette},
          {"hydrostatic", "model.md §4, §8",
           "Hydrostatic column on a wall: EOS pressure against depth, particles at rest", run_hydrostatic},
      },
      ""};
  return s;
}

}  // namespace pfsph::manufactured
