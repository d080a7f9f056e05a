#include "core/backend.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace pfsph {

int thread_limit() { return 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string thread_count_problem(long long n, const std::string& shown) {
  if (n >= 1 && n <= thread_limit()) return {};
  return (shown.empty() ? std::to_string(n) : shown) + " is not a thread count here: it must be 1 to " +
         std::to_string(thread_limit()) + " (4 per core of this machine's " + std::to_string(thread_limit() / 4) +
         " cores)";
}

void check_threads(long long n, const std::string& what) {
  if (const std::string why = thread_count_problem(n); !why.empty()) throw std::invalid_argument(what + ": " + why);
}

void ForceOutput::resize(std::size_t n) {
  rho.assign(n, 0.0);
  P.assign(n, 0.0);
  a.assign(n, Vec3::Zero());
  virial.assign(n, Vec3::Zero());
  epot.assign(n, 0.0);
  a_wall.assign(n, Vec3::Zero());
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

namespace pfsph {

void check_wall_input(const ForceInput& in) {
  if (in.pair.wall_velocity == model::WallVelocity::morris && in.wall_depth.size() != in.x.size())
    throw std::invalid_argument("wall_velocity = morris: the force input holds " +
                                std::to_string(in.wall_depth.size()) + " wall depths for " +
                                std::to_string(in.x.size()) + " particles (Simulation passes wall_depths())");
}

}  // namespace pfsph
