#include "model/effects.hpp"

#include <stdexcept>

namespace pfsph::model {

const char* to_string(Effect e) {
  switch (e) {
    case Effect::pressure:
      return "pressure";
    case Effect::viscosity:
      return "viscosity";
    case Effect::cohesion:
      return "cohesion";
    case Effect::adhesion:
      return "adhesion";
    case Effect::gravity:
      return "gravity";
    case Effect::noise:
      return "noise";
  }
  return "?";
}

Effect parse_effect(const std::string& name) {
  for (Effect e : all_effects)
    if (name == to_string(e)) return e;
  throw std::invalid_argument("unknown effect '" + name +
                              "' (expected one of: pressure, viscosity, cohesion, adhesion, gravity, noise)");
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

}  // namespace pfsph::model
