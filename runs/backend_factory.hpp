// The one place that knows every backend: builds the one a run asks for (runs/run.hpp assembles runs
// on it; the suites and tests that call a backend directly come here too).
#pragma once
#include <memory>
#include <optional>

#include "core/backend.hpp"

namespace pfsph {

/// threads <= 0: OMP_NUM_THREADS, else every core (used by the optimised backend; the reference is serial).
/// skin: the optimised backend's Verlet skin in h (unset: its default); the reference has none.
std::unique_ptr<Backend> make_backend(BackendKind kind, int threads, std::optional<double> skin = {});

}  // namespace pfsph
