#include "model/effects.hpp"

#include <stdexcept>

namespace pfsph::model {

const char* to_string(Effect e) {
  for (const auto& row : effect_table)
    if (row.effect == e) return row.name;
  return "?";
}

std::string effect_names_list() {
  std::string s;
  for (const auto& row : effect_table) s += (s.empty() ? "" : ", ") + std::string(row.name);
  return s;
}

Effect parse_effect(const std::string& name) {
  for (Effect e : all_effects)
    if (name == to_string(e)) return e;
  throw std::invalid_argument("unknown effect '" + name + "' (expected one of: " + effect_names_list() + ")");
}

EffectSet EffectSet::from_names(const std::vector<std::string>& names) {
  EffectSet s;
  for (const auto& n : names) {
    const Effect e = parse_effect(n);
    if (s.has(e)) throw std::invalid_argument("effect '" + n + "' is listed twice");
    s = s.with(e);
  }
  return s;
}

std::vector<std::string> EffectSet::names() const {
  std::vector<std::string> out;
  for (Effect e : all_effects)
    if (has(e)) out.emplace_back(pfsph::model::to_string(e));
  return out;
}

std::string EffectSet::to_string() const {
  std::string s;
  for (const auto& n : names()) s += (s.empty() ? "" : "+") + n;
  return s.empty() ? "none" : s;
}

EffectNeedsProblem effect_needs_problem(const EffectSet& e, double mu) {
  for (const auto& row : effect_table) {
    if (!e.has(row.effect)) continue;
    const std::string self = std::string("'") + row.name + "' needs ";
    for (const auto& other : effect_table)
      if ((row.needs & bit(other.effect)) && !e.has(other.effect))
        return {self + "'" + other.name + "' (" + row.why + ")", true};
    if (row.needs_mu && !(mu > 0.0)) return {self + "a viscosity > 0 (" + row.why + ")", false};
  }
  return {};
}

}  // namespace pfsph::model
