// The one place that knows every backend: builds the one a run asks for.
#pragma once
#include <memory>

#include "core/backend.hpp"

namespace pfsph {

/// threads = 0: OMP_NUM_THREADS or the machine's default (used by the optimised backend).
std::unique_ptr<Backend> make_backend(BackendKind kind, int threads);

}  // namespace pfsph
