#include "core/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pfsph {

ScheduledParam parse_scheduled_param(const std::string& s) {
  if (s == "alpha") return ScheduledParam::alpha;
  if (s == "g") return ScheduledParam::g;
  if (s == "s_sf") return ScheduledParam::s_sf;
  if (s == "kT") return ScheduledParam::kT;
  throw std::invalid_argument("unknown scheduled parameter '" + s + "' (expected alpha, g, s_sf or kT)");
}

const char* to_string(ScheduledParam p) {
  switch (p) {
    case ScheduledParam::alpha:
      return "alpha";
    case ScheduledParam::g:
      return "g";
    case ScheduledParam::s_sf:
      return "s_sf";
    case ScheduledParam::kT:
      return "kT";
  }
  return "?";
}

std::optional<double> Schedule::value(double c) const {
  if (c < start) return std::nullopt;
  if (kind == Kind::ramp) {
    if (c >= end || end <= start) return to;
    return from + (to - from) * (c - start) / (end - start);
  }
  const double n = std::floor((c - start) / every);
  double v = from + n * by;
  if (limit) v = by >= 0.0 ? std::min(v, *limit) : std::max(v, *limit);
  return v;
}

double scheduled_value(const std::vector<Schedule>& schedules, ScheduledParam p, double base, std::uint64_t step,
                       double time) {
  double v = base;
  for (const auto& s : schedules) {
    if (s.param != p) continue;
    const double c = s.clock == Schedule::Clock::step ? static_cast<double>(step) : time;
    if (auto x = s.value(c)) v = *x;
  }
  return v;
}

}  // namespace pfsph
