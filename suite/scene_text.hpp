// The scene builder of every suite: the same TOML a user writes, so every case goes through the
// parser, the generators and Simulation::initialize's checks exactly as `pfsph run` does. Numbers go
// into the text at round-trip precision (toml()), so the parsed scene holds exactly the doubles the
// case computed.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/run_config.hpp"
#include "model/vec.hpp"

namespace pfsph::verify {

/// A scene's text. The defaults are written out (seed, dt and damping: the run configuration's own
/// defaults; integrator.force = false): the scene the parser makes when they are left out. [settle] is written when it
/// has steps or a damping; left out, the parser takes the key's default (SettleConfig{}.damping), which no run uses
/// without settling steps.
struct SceneText {
  using Keys = std::vector<std::pair<std::string, std::string>>;  ///< key, value as TOML text, in order
  std::string name = "scene";
  std::uint64_t seed = RunConfig{}.seed;
  std::array<double, 3> lo{-8.0, -8.0, -8.0}, hi{8.0, 8.0, 8.0};
  std::array<bool, 3> periodic{false, false, false};
  std::vector<std::string> effects{"pressure", "viscosity", "cohesion"};
  Keys physics;  ///< [physics] keys besides effects
  Keys eos;      ///< [eos] keys ("" : none)
  double dt = IntegratorConfig{}.dt;
  bool force = false;
  std::uint64_t settle = 0;
  std::optional<double> damping = SettleConfig{}.damping;  ///< [settle] damping (nullopt: the key's default)
  std::uint64_t steps = 100;
  std::string run_extra;  ///< extra [run] lines
  std::string schedules;  ///< [[schedule]] tables (ramp(), stepped())
  std::string particles;  ///< [[particles]] tables (drop(), block(), plate())

  /// A [physics] key with its value as TOML text ("0.18", "\"summed\"").
  SceneText& set(const std::string& key, const std::string& toml_value) {
    physics.emplace_back(key, toml_value);
    return *this;
  }
  /// A [physics] number, at round-trip precision.
  SceneText& set(const std::string& key, double value);
  /// A [physics] string (quoted).
  SceneText& set_string(const std::string& key, const std::string& value);
  /// An [eos] number.
  SceneText& set_eos(const std::string& key, double value);
  /// Box of the domain.
  SceneText& domain(const Vec3& lo_, const Vec3& hi_, std::array<bool, 3> periodic_ = {false, false, false});
  std::string str() const;
};

/// A TOML vector at round-trip precision.
std::string toml(const Vec3& v);

/// A periodic x-y cell of nx x ny fcc cells with a plate (surface z = 0) and open z up to `top`.
SceneText plate_scene(const std::string& name, int nx, int ny, double top);
std::string drop(const Vec3& centre, double radius, const Vec3& velocity = Vec3::Zero());
/// A spherical cap of the volume of a sphere of radius `radius` at contact angle `angle_deg` on the surface z =
/// `surface`, its base centred at (x, y) of `centre` (particles.cap).
std::string cap(double surface, const Vec3& centre, double radius, double angle_deg);
/// A block of the lattice; `kind` "" leaves the parser's default (fluid).
std::string block(const Vec3& lo, const Vec3& hi, const std::string& kind = "");
/// A plate whose surface is the plane z = `surface`; `side` "" leaves the default (below), `velocity` none.
std::string plate(double surface, const std::string& side = "", const std::optional<Vec3>& velocity = std::nullopt);
/// [[schedule]] kind = "ramp": `parameter` from `from` at step `start` to `to` at step `end`.
std::string ramp(const std::string& parameter, std::uint64_t start, std::uint64_t end, double from, double to);
/// [[schedule]] kind = "steps": from `from` at step `start`, by `by` every `every` steps, up to `limit`.
std::string stepped(const std::string& parameter, std::uint64_t start, std::uint64_t every, double from, double by,
                    double limit);

}  // namespace pfsph::verify
