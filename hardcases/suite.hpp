// The hard-case suite (issue 6; docs/reports/hard-cases.md): scenes chosen to break a weaker code. Each case
// runs its scenes to the end (or, where the case asks for it, to the guard that stops them) and gates
// what must hold: the guards' verdict (no NaN, density in the EOS's range, no fluid inside a wall,
// Mach below the limit: checked after every step by Simulation), a total energy that does not grow,
// momentum to its round-off bound where it is conserved, and for refused input the message.
// `pfsph hard-cases` runs it through the verification suite's driver (same options, CASE.json, report).
#pragma once
#include "suite/case.hpp"

namespace pfsph::hard {

const verify::Suite& suite();

verify::CaseResult run_timestep(const verify::Context& ctx);
verify::CaseResult run_high_reynolds(const verify::Context& ctx);
verify::CaseResult run_strong_adhesion(const verify::Context& ctx);
verify::CaseResult run_noise(const verify::Context& ctx);
verify::CaseResult run_slide_impact(const verify::Context& ctx);
verify::CaseResult run_close_pairs(const verify::Context& ctx);
verify::CaseResult run_degenerate(const verify::Context& ctx);
verify::CaseResult run_mach(const verify::Context& ctx);
verify::CaseResult run_long_run(const verify::Context& ctx);

}  // namespace pfsph::hard
