#include "manufactured/suite.hpp"

namespace pfsph::manufactured {

const verify::Suite& suite() {
  static const verify::Suite s{
      "manufactured",
      "Manufactured and analytic solutions",
      "Every case here has an exact answer known by construction: operators on prescribed fields, a conservative "
      "problem integrated at three time steps, flows with analytic solutions, a fluid at rest. Each asserts error "
      "bounds and, where it runs a sequence of resolutions, the observed order of convergence (least-squares slope of "
      "log error against log resolution) against the expected order, with the band's derivation in the table.",
      "manufactured",
      "manufactured/results",
      "manufactured.md",
      "manufactured_plot.py",
      {
          {"operators", "model.md §2-§6",
           "Operators on prescribed fields: density sum, pressure gradient, Morris "
           "viscous term, interaction force on a bulk; orders in h/λ and dx/h",
           "about 2 min on one core (4 λ and 7 dx values, up to 110,592 particles; the reference backend on the "
           "lattices of <= 8000)",
           "", run_operators},
          {"integrator", "model.md §9",
           "Integrator order: a pair in the well of φ (exact by quadrature) and a "
           "periodic lattice wave, at Δt, Δt/2, Δt/4",
           "under a minute", "", run_integrator},
          {"poiseuille", "model.md §5, §8",
           "Body-force-driven Poiseuille flow between two walls: start-up series and "
           "steady parabola, order with channel width",
           "about 10 min on one core (4 widths to the steady state)", "", run_poiseuille},
          {"couette", "model.md §5, §8", "Plane Couette flow: start-up series and steady linear profile",
           "about 5 min on one core", "", run_couette},
          {"hydrostatic", "model.md §4, §8",
           "Hydrostatic column on a wall: EOS pressure against depth, particles at "
           "rest",
           "about 2 min on one core", "", run_hydrostatic},
      }};
  return s;
}

}  // namespace pfsph::manufactured
