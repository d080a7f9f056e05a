#include "runs/backend_factory.hpp"

#include <stdexcept>

#include "optimized/optimized_backend.hpp"
#include "reference/reference_backend.hpp"

namespace pfsph {

std::unique_ptr<Backend> make_backend(BackendKind kind, int threads, std::optional<double> skin) {
  switch (kind) {
    case BackendKind::reference:
      return std::make_unique<ReferenceBackend>();
    case BackendKind::optimized:
      return skin ? std::make_unique<OptimizedBackend>(threads, *skin) : std::make_unique<OptimizedBackend>(threads);
  }
  throw std::invalid_argument("unknown backend");
}

}  // namespace pfsph
