// Random numbers for the thermal noise of eq. (15)-(16) (model.md §7).
//
// Counter-based (Philox4x64-10, Random123): the numbers for a pair at a step are a pure function of
// (seed, step, min id, max id), so every backend, loop order and thread count draws the same values
// and a restart continues the stream exactly. Normals come from the Box-Muller transform of the
// generator's 64-bit outputs mapped into (0, 1].
#pragma once
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace pfsph::model {

class PairRandom {
 public:
  PairRandom(std::uint64_t seed, std::uint64_t step) : seed_(seed), step_(step) {}

  /// 4 independent standard normals for the unordered pair {a, b}, block `block` (0, 1, 2, ...).
  std::array<double, 4> normals4(std::uint32_t a, std::uint32_t b, std::uint64_t block = 0) const {
    const std::uint64_t lo = a < b ? a : b, hi = a < b ? b : a;
    using G = r123::Philox4x64;
    G gen;
    const G::ctr_type ctr = {{step_, lo, hi, block}};
    const G::key_type key = {{seed_, kStream}};
    const G::ctr_type r = gen(ctr, key);
    std::array<double, 4> out{};
    box_muller(r[0], r[1], out[0], out[1]);
    box_muller(r[2], r[3], out[2], out[3]);
    return out;
  }

  std::uint64_t seed() const { return seed_; }
  std::uint64_t step() const { return step_; }

 private:
  static constexpr std::uint64_t kStream = 0x5048534e6f697365ull;  // "PHSNoise": separates this use of the seed

  static void box_muller(std::uint64_t u, std::uint64_t w, double& n1, double& n2) {
    const double r = std::sqrt(-2.0 * std::log(r123::u01<double>(u)));  // u01 never returns 0
    const double t = 2.0 * std::numbers::pi * r123::u01<double>(w);
    n1 = r * std::cos(t);
    n2 = r * std::sin(t);
  }

  std::uint64_t seed_, step_;
};

}  // namespace pfsph::model
