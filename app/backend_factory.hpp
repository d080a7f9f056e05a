// The one place that knows every backend: builds the one a run asks for.
#pragma once
#include <memory>

#include "core/backend.hpp"

namespace pfsph {

/// threads <= 0: OMP_NUM_THREADS, else every core (used by the optimised backend; the reference is serial).
std::unique_ptr<Backend> make_backend(BackendKind kind, int threads);

}  // namespace pfsph
