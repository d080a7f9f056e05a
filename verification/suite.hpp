// `pfsph verify` (issue 4; docs/reports/verification.md): one case per calibration or analytic target
// of the paper. The cases run through the shared suite driver (suite/driver.hpp).
#pragma once
#include <string>
#include <vector>

#include "suite/case.hpp"

namespace pfsph::verify {

/// The verification suite (issue 4).
const Suite& verification_suite();
/// Its cases, in report order.
const std::vector<CaseInfo>& cases();
const CaseInfo& find_case(const std::string& name);  ///< verification_suite().find(name)

}  // namespace pfsph::verify
