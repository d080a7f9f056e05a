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
           "74 s on one core (measured: 4 λ and 7 dx values, up to 110,592 particles; the reference backend on the "
           "lattices of <= 8000)",
           "On perfect lattices every operator equals its exact lattice sum (Poisson summation over the reciprocal "
           "lattice): the density to 2e-10 (1e-13 at dx <= h/5), the pressure gradient and the Morris term to 3e-8. "
           "Their "
           "lattice errors are no power law of dx: they oscillate in sign under an envelope that falls about as "
           "dx^5-dx^8. The interaction's virial pair pressure on the sc lattice lies 31 % (dx = 0.4 h) to 0.4 % "
           "(dx = h/7) above its continuum value -8.05 s_ff at n0 (φ r has a kink at r = 0, so its lattice sum "
           "converges slowly); model.md §4's rho0 = 39.2 - 8.05 s_ff rests on the continuum value.",
           run_operators},
          {"integrator", "model.md §9",
           "Integrator order: a pair in the well of φ (exact by quadrature) and a "
           "periodic lattice wave, at Δt, Δt/2, Δt/4",
           "34 s on one core (measured)",
           "Second order on both problems and both backends, positions and velocities (the two backends give the "
           "same errors to the digits shown).",
           run_integrator},
          {"poiseuille", "model.md §5, §8",
           "Body-force-driven Poiseuille flow between two walls: start-up series and "
           "steady parabola, order with channel width",
           "3 min on one core (measured: 4 widths to 7 τ, the reference to τ, model.md's wall velocity beside)",
           "With model.md §8's wall velocity (v_j = v_wall) the fluid slips: L2 21 % at the steady state. With "
           "`wall_velocity = mirrored` (docs/paper-departures.md E7) the error is under 2 % from τ/4 to 2.8 τ "
           "(1.94 % at τ/4, 1.4 % at τ) and grows to 2.30 % at the steady state: the first fluid layer runs 12 % "
           "fast, the second 6 % slow, the core 1.7 % slow. It falls with the width (2.67, 2.30, 1.97, 1.51 % at "
           "H = 2.8, 4.2, 5.6, 8.4 h), more slowly than first order (0.52): the doubled friction of the simple "
           "mirror over-drags, by an amount that does not shrink like h/H. Not reached: the 2 % target at the "
           "steady state and the order. Next step: the distance-weighted mirror of Morris et al. (1997), which "
           "needs each fluid-wall pair's distances to the surface.",
           run_poiseuille},
          {"couette", "model.md §5, §8", "Plane Couette flow: start-up series and steady linear profile",
           "2.5 min on one core (measured)",
           "With `wall_velocity = mirrored`: 1.5 % through the start-up, 0.6 % at the steady state, first order in "
           "h/H; with model.md's v_j = v_wall 18 % during the start-up and 3.5 % at the steady state.",
           run_couette},
          {"hydrostatic", "model.md §4, §8",
           "Hydrostatic column on a wall: EOS pressure against depth, particles at "
           "rest",
           "3 min on one core (measured; the reference backend's run is most of it)",
           "Pressure in single fcc layers alternates between the A and B layers of the stacking, more towards the "
           "free surface, where the clamped EOS leaves the top layer at P = 0 and free to rearrange; bins of one "
           "lattice constant average it out and give dP/dz within 1.2 % of -ρ̄ g.",
           run_hydrostatic},
      },
      ""};
  return s;
}

}  // namespace pfsph::manufactured
