// The set of physical effects a scene enables (terms of eq. 1). A term whose effect is not in the
// set is not computed at all: the backends branch on the set once per pair in the reference, and the
// optimised backend instantiates its loop per set at compile time (StaticEffects below), so there a
// disabled term leaves no code in the loop.
//
// PFSPH_EFFECTS is the one declaration of every effect. Each row gives
//   name        the enum value and the name scenes use (physics.effects),
//   pair_term   computed per pair (true) or per particle (gravity, kolmogorov: model/body_force.hpp),
//   on_ff/on_fs whether the term acts on fluid-fluid / fluid-solid pairs,
//   needs       the effects it needs enabled beside it (a mask of Effect values, or 0),
//   needs_mu    whether it needs a viscosity mu > 0,
//   why         the reason given when a need is not met,
//   meaning     what the term is (docs).
// Everything else is derived from it: the enum, the names and their parser, the pair-term mask, the
// number of compile-time combinations of pair terms (the optimised backend's dispatch table) and the
// scene key documentation of physics.effects. To add a term, add a row here, its physics to
// model/pair.hpp and its parameters to the key table (io/scene_keys.cpp).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

// clang-format off
#define PFSPH_EFFECTS(X) \
  X(pressure,  true,  true,  true,  0u, false, "", "EOS pressure gradient, eq. (1) first term") \
  X(viscosity, true,  true,  true,  0u, false, "", "Morris viscosity, eq. (2)") \
  X(cohesion,  true,  true,  false, 0u, false, "", "fluid-fluid interaction force, eq. (3) with s_ff") \
  X(adhesion,  true,  false, true,  0u, false, "", "fluid-solid interaction force, eq. (3) with s_sf") \
  X(gravity,   false, false, false, 0u, false, "", "body force g") \
  X(kolmogorov, false, false, false, 0u, false, "", \
    "Kolmogorov body force a_x = A sin(2 pi z / L_z), a wall-free viscometer (docs/model.md §5a)") \
  X(noise,     true,  true,  true,  bit(Effect::viscosity), true, \
    "the random force balances the viscous friction, model.md §7", "thermal fluctuations, eq. (15)-(16)") \
  /* end of the table */
// clang-format on

namespace pfsph::model {

namespace detail {
enum EffectIndex : unsigned {
#define PFSPH_EFFECT_INDEX(name, ...) effect_index_##name,
  PFSPH_EFFECTS(PFSPH_EFFECT_INDEX)
#undef PFSPH_EFFECT_INDEX
      effect_index_count
};
}  // namespace detail

enum class Effect : std::uint8_t {
#define PFSPH_EFFECT_ENUM(name, ...) name = 1u << detail::effect_index_##name,
  PFSPH_EFFECTS(PFSPH_EFFECT_ENUM)
#undef PFSPH_EFFECT_ENUM
};

inline constexpr unsigned effect_count = detail::effect_index_count;
static_assert(effect_count <= 8, "an EffectSet is an 8-bit mask");

constexpr std::uint8_t bit(Effect e) { return static_cast<std::uint8_t>(e); }

/// One row of PFSPH_EFFECTS.
struct EffectInfo {
  Effect effect;
  const char* name;
  bool pair_term, on_fluid_fluid, on_fluid_solid;
  std::uint8_t needs;  ///< effects that must be enabled with this one
  bool needs_mu;       ///< needs a viscosity > 0
  const char* why;     ///< why the needs hold
  const char* meaning;
};

inline constexpr std::array<EffectInfo, effect_count> effect_table = {{
#define PFSPH_EFFECT_ROW(name, pair, ff, fs, needs, needs_mu, why, meaning) \
  {Effect::name, #name, pair, ff, fs, static_cast<std::uint8_t>(needs), needs_mu, why, meaning},
    PFSPH_EFFECTS(PFSPH_EFFECT_ROW)
#undef PFSPH_EFFECT_ROW
}};

inline constexpr std::array<Effect, effect_count> all_effects = [] {
  std::array<Effect, effect_count> a{};
  for (unsigned i = 0; i < effect_count; ++i) a[i] = effect_table[i].effect;
  return a;
}();

/// The masks derived from the table.
inline constexpr std::uint8_t effect_mask_where(bool EffectInfo::*column) {
  unsigned m = 0;
  for (const auto& e : effect_table)
    if (e.*column) m |= bit(e.effect);
  return static_cast<std::uint8_t>(m);
}
inline constexpr std::uint8_t all_effects_mask = static_cast<std::uint8_t>((1u << effect_count) - 1u);
inline constexpr std::uint8_t pair_term_mask = effect_mask_where(&EffectInfo::pair_term);
inline constexpr std::uint8_t fluid_solid_term_mask = effect_mask_where(&EffectInfo::on_fluid_solid);
/// Number of effect sets (all combinations of the table's effects) and of distinct pair-term sets
/// (the loops the optimised backend compiles; sets that differ only in per-particle terms share one).
inline constexpr unsigned effect_set_count = 1u << effect_count;

const char* to_string(Effect e);
Effect parse_effect(const std::string& name);  ///< throws with the list of valid names
/// "pressure, viscosity, ..., noise": the names in table order.
std::string effect_names_list();

/// A run-time effect set (bit mask). Members are plain bools so that the shared pair function
/// reads the same whether given this or a StaticEffects<> type.
struct EffectSet {
  std::uint8_t mask = 0;

  constexpr EffectSet() = default;
  constexpr explicit EffectSet(std::uint8_t m) : mask(m) {}
  constexpr bool has(Effect e) const { return (mask & bit(e)) != 0; }
  constexpr EffectSet with(Effect e) const { return EffectSet(mask | bit(e)); }
  constexpr EffectSet without(Effect e) const { return EffectSet(mask & ~bit(e)); }
  constexpr bool operator==(const EffectSet&) const = default;

#define PFSPH_EFFECT_GETTER(name, ...) \
  constexpr bool name() const { return has(Effect::name); }
  PFSPH_EFFECTS(PFSPH_EFFECT_GETTER)
#undef PFSPH_EFFECT_GETTER
  /// Pair terms need fluid-solid pairs at all (walls take part in density regardless).
  constexpr bool any_pair_term() const { return (mask & pair_term_mask) != 0; }
  /// The set without its per-particle terms: what selects the compiled pair loop.
  constexpr std::uint8_t pair_terms() const { return mask & pair_term_mask; }

  static EffectSet from_names(const std::vector<std::string>& names);
  std::vector<std::string> names() const;
  std::string to_string() const;  ///< "pressure+viscosity+cohesion", or "none"
};

/// What the set fails to provide for its effects' needs (the table's needs and needs_mu), given
/// the viscosity mu; `missing_effect` tells a missing effect from a value out of range.
struct EffectNeedsProblem {
  std::string why;  ///< empty: all needs are met
  bool missing_effect = false;
};
EffectNeedsProblem effect_needs_problem(const EffectSet& e, double mu);

/// The same interface with every answer fixed at compile time, for loops specialised per set.
template <std::uint8_t Mask>
struct StaticEffects {
  static constexpr std::uint8_t mask = Mask;
  static constexpr bool has(Effect e) { return (Mask & bit(e)) != 0; }
#define PFSPH_EFFECT_STATIC_GETTER(name, ...) \
  static constexpr bool name() { return has(Effect::name); }
  PFSPH_EFFECTS(PFSPH_EFFECT_STATIC_GETTER)
#undef PFSPH_EFFECT_STATIC_GETTER
};

}  // namespace pfsph::model
