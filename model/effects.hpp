// The set of physical effects a scene enables (terms of eq. 1). A term whose effect is not in the
// set is not computed at all: the backends branch on the set once per pair in the reference, and the
// optimised backend instantiates its loop per set at compile time (StaticEffects below), so there a
// disabled term leaves no code in the loop.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pfsph::model {

enum class Effect : std::uint8_t {
  pressure = 1u << 0,   ///< EOS pressure gradient, eq. (1) first term
  viscosity = 1u << 1,  ///< Morris viscosity, eq. (2)
  cohesion = 1u << 2,   ///< fluid-fluid interaction force, eq. (3) with s_ff
  adhesion = 1u << 3,   ///< fluid-solid interaction force, eq. (3) with s_sf
  gravity = 1u << 4,    ///< body force g
  noise = 1u << 5,      ///< thermal fluctuations, eq. (15)-(16)
};

inline constexpr Effect all_effects[] = {Effect::pressure, Effect::viscosity, Effect::cohesion,
                                         Effect::adhesion, Effect::gravity,   Effect::noise};
inline constexpr unsigned effect_count = 6;

const char* to_string(Effect e);
Effect parse_effect(const std::string& name);  ///< throws with the list of valid names

/// A run-time effect set (bit mask). Members are plain bools so that the shared pair function
/// reads the same whether given this or a StaticEffects<> type.
struct EffectSet {
  std::uint8_t mask = 0;

  constexpr EffectSet() = default;
  constexpr explicit EffectSet(std::uint8_t m) : mask(m) {}
  constexpr bool has(Effect e) const { return (mask & static_cast<std::uint8_t>(e)) != 0; }
  constexpr EffectSet with(Effect e) const { return EffectSet(mask | static_cast<std::uint8_t>(e)); }
  constexpr EffectSet without(Effect e) const { return EffectSet(mask & ~static_cast<std::uint8_t>(e)); }
  constexpr bool operator==(const EffectSet&) const = default;

  constexpr bool pressure() const { return has(Effect::pressure); }
  constexpr bool viscosity() const { return has(Effect::viscosity); }
  constexpr bool cohesion() const { return has(Effect::cohesion); }
  constexpr bool adhesion() const { return has(Effect::adhesion); }
  constexpr bool gravity() const { return has(Effect::gravity); }
  constexpr bool noise() const { return has(Effect::noise); }
  /// Pair terms need fluid-solid pairs at all (walls take part in density regardless).
  constexpr bool any_pair_term() const { return (mask & 0b101111u) != 0; }

  static EffectSet from_names(const std::vector<std::string>& names);
  std::vector<std::string> names() const;
  std::string to_string() const;  ///< "pressure+viscosity+cohesion", or "none"
};

/// The same interface with every answer fixed at compile time, for loops specialised per set.
template <std::uint8_t Mask>
struct StaticEffects {
  static constexpr std::uint8_t mask = Mask;
  static constexpr bool has(Effect e) { return (Mask & static_cast<std::uint8_t>(e)) != 0; }
  static constexpr bool pressure() { return has(Effect::pressure); }
  static constexpr bool viscosity() { return has(Effect::viscosity); }
  static constexpr bool cohesion() { return has(Effect::cohesion); }
  static constexpr bool adhesion() { return has(Effect::adhesion); }
  static constexpr bool gravity() { return has(Effect::gravity); }
  static constexpr bool noise() { return has(Effect::noise); }
};

}  // namespace pfsph::model
