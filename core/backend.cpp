#include "core/backend.hpp"

#include <stdexcept>

namespace pfsph {

void ForceOutput::resize(std::size_t n) {
  rho.assign(n, 0.0);
  P.assign(n, 0.0);
  a.assign(n, Vec3::Zero());
  virial.assign(n, Vec3::Zero());
  epot.assign(n, 0.0);
  pairs = 0;
  solid_pairs = 0;
  has_diagnostics = false;
}

BackendKind parse_backend(const std::string& s) {
  if (s == "reference") return BackendKind::reference;
  if (s == "optimized") return BackendKind::optimized;
  throw std::invalid_argument("unknown backend '" + s + "' (expected 'reference' or 'optimized')");
}

const char* to_string(BackendKind k) { return k == BackendKind::reference ? "reference" : "optimized"; }

}  // namespace pfsph
