// Scene text for the hard cases: the same TOML a user writes, so every case goes through the parser,
// the generators and Simulation::initialize's checks exactly as `pfsph run` does.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model/vec.hpp"

namespace pfsph::hard {

struct SceneText {
  std::string name = "hard";
  std::array<double, 3> lo{-8.0, -8.0, -8.0}, hi{8.0, 8.0, 8.0};
  std::array<bool, 3> periodic{false, false, false};
  std::vector<std::string> effects{"pressure", "viscosity", "cohesion"};
  std::vector<std::pair<std::string, std::string>> physics;  ///< extra [physics] keys, values as TOML text
  double dt = 0.04;
  bool force = false;
  std::uint64_t settle = 0;
  double damping = 0.02;
  std::uint64_t steps = 100;
  std::string run_extra;  ///< extra [run] lines
  std::string particles;  ///< [[particles]] tables
  std::uint64_t seed = 1;
  SceneText& set(const std::string& key, const std::string& value) {
    physics.emplace_back(key, value);
    return *this;
  }
  std::string str() const;
};

/// A periodic x-y cell of nx x ny fcc cells with a plate (surface z = 0) and open z up to `top`.
SceneText plate_scene(const std::string& name, int nx, int ny, double top);
std::string drop(const Vec3& centre, double radius, const Vec3& velocity = Vec3::Zero());
std::string block(const Vec3& lo, const Vec3& hi);

}  // namespace pfsph::hard
