// `pfsph manufactured` (issue 5; docs/reports/manufactured.md): tests whose exact answer is known by
// construction. Each case asserts error bounds and, where it runs a sequence of resolutions, the
// observed order of convergence against the expected one, with the band's derivation beside it. The
// cases run through the shared suite driver (suite/driver.hpp): CASE.json, CSV data
// and a plot per case; the full mode regenerates docs/reports/manufactured.md.
#pragma once
#include "suite/case.hpp"

namespace pfsph::manufactured {

/// The suite: operators, integrator, poiseuille, couette, hydrostatic.
const verify::Suite& suite();

verify::CaseResult run_operators(const verify::Context& ctx);
verify::CaseResult run_integrator(const verify::Context& ctx);
verify::CaseResult run_poiseuille(const verify::Context& ctx);
verify::CaseResult run_couette(const verify::Context& ctx);

/// For the accuracy-cost study: the Poiseuille start-up (mirrored wall velocity) between plates
/// `cells` fcc cells apart (H = cells x 0.4673 h), run with `dt` to tau_fraction x tau; the largest
/// relative L2 error against the start-up series over [tau/4, end].
double poiseuille_startup_l2(const verify::Context& ctx, int cells, double dt, double tau_fraction, BackendKind b);
double poiseuille_tau(int cells);  ///< tau = H^2 / (pi^2 nu) of that channel
verify::CaseResult run_hydrostatic(const verify::Context& ctx);

}  // namespace pfsph::manufactured
