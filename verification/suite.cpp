#include "verification/suite.hpp"

#include "verification/cases.hpp"

namespace pfsph::verify {

const Suite& verification_suite() {
  static const Suite suite{
      "verify",
      "Verification",
      "verification",
      "verification/results",
      "reports/verification.md",
      "verification_plot.py",
      "verification/fragments",
      {
          {"young-laplace", "III.A", "Young-Laplace surface tension (virial pressure) and the flat slab",
           run_young_laplace},
          {"contact-angle", "III.B", "Static contact angle against s_sf/s_ff at Bo = 1", run_contact_angle},
          {"thermostat", "VI", "Equipartition under the SDPD thermostat", run_thermostat},
          {"diffusion", "VI", "Self-diffusion against temperature", run_diffusion},
          {"critical-angle", "IV, VI", "Critical contact angles against the ElSherbini-Jacobi fit", run_critical_angle},
          {"fluid-state", "VI",
           "Is the model fluid a liquid? Phase map, Kolmogorov viscometer, diffusion where it flows", run_fluid_state},
          {"backend-agreement", "-", "Reference against optimised backend on physics", run_backend_agreement},
      },
      ""};
  return suite;
}

const std::vector<CaseInfo>& cases() { return verification_suite().cases; }

const CaseInfo& find_case(const std::string& name) { return verification_suite().find(name); }

}  // namespace pfsph::verify
