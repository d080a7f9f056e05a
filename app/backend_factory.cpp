#include "app/backend_factory.hpp"

#include <stdexcept>

#include "reference/reference_backend.hpp"

namespace pfsph {

std::unique_ptr<Backend> make_backend(BackendKind kind, int /*threads*/) {
  switch (kind) {
    case BackendKind::reference:
      return std::make_unique<ReferenceBackend>();
    case BackendKind::optimized:
      throw std::invalid_argument(
          "the optimised backend (cell lists + OpenMP) is not built yet; it is the next milestone "
          "(see optimized/README.md). Use --backend reference");
  }
  throw std::invalid_argument("unknown backend");
}

}  // namespace pfsph
