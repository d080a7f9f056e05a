// Particle state, structure of arrays: one contiguous array per field, indexed by storage slot.
// `id` is stable for the life of a run (outputs and the noise key use it); storage order may change
// in other backends but every per-particle output is written by id.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/vec.hpp"

namespace pfsph {

enum class Kind : std::uint8_t { fluid = 0, solid = 1 };

struct ParticleSet {
  std::vector<std::uint32_t> id;
  std::vector<Kind> kind;
  std::vector<Vec3> x;  ///< position (wrapped into the box on periodic axes)
  std::vector<Vec3> v;  ///< velocity (for solids: the wall's prescribed velocity)
  std::vector<Vec3> a;  ///< acceleration from the last force evaluation
  std::vector<double> rho, P;
  std::vector<std::array<int, 3>> image;  ///< periodic crossings, for unwrapped positions

  std::size_t size() const { return x.size(); }
  bool is_fluid(std::size_t i) const { return kind[i] == Kind::fluid; }
  std::size_t count(Kind k) const;

  /// Appends one particle with id = current size (ids are dense 0..N-1 when built by generators).
  void add(Kind k, const Vec3& pos, const Vec3& vel = Vec3::Zero());
  void resize_fields();  ///< sizes a, rho, P, image to match x
};

}  // namespace pfsph
