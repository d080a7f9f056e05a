// Everything the time loop needs, independent of where it came from (a scene file, a test, a sweep).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/box.hpp"
#include "model/effects.hpp"
#include "model/params.hpp"

namespace pfsph {

/// A parameter that may change during a run (model.md §9: the paper raises alpha 1 degree every 500
/// steps and places drops by lowering g and s_sf).
enum class ScheduledParam { alpha, g, s_sf, kT };
ScheduledParam parse_scheduled_param(const std::string& s);
const char* to_string(ScheduledParam p);

struct Schedule {
  enum class Kind { ramp, steps };
  enum class Clock { step, time };
  ScheduledParam param = ScheduledParam::alpha;
  Kind kind = Kind::ramp;
  Clock clock = Clock::step;
  double start = 0.0, end = 0.0;  ///< ramp: from `start` to `end` (steps or time)
  double from = 0.0, to = 0.0;    ///< ramp: values at start and end (held after end)
  double every = 0.0, by = 0.0;   ///< steps: add `by` every `every` (steps or time) after start ...
  std::optional<double> limit;    ///< ... until the value reaches `limit` (held there)
  /// Value at the given clock, or nothing before the schedule starts.
  std::optional<double> value(double clock_value) const;
};

/// Current value of a parameter: the base value, overridden by the last schedule of that parameter
/// that has started.
double scheduled_value(const std::vector<Schedule>& schedules, ScheduledParam p, double base, std::uint64_t step,
                       double time);

/// A solid slab the fluid must not enter (for the invariant guard); z extent of the solid lattice.
struct WallRegion {
  std::string name;
  double z_lo = 0.0, z_hi = 0.0;                                    ///< centres of the bottom and top solid layers
  double surface = 0.0;                                             ///< the fluid-side wall surface (model.md §8)
  double x_lo = -1e300, x_hi = 1e300, y_lo = -1e300, y_hi = 1e300;  ///< x-y extent of the plate
  Vec3 velocity = Vec3::Zero();                                     ///< prescribed translation (Couette walls)
};

struct IntegratorConfig {
  double dt = 0.04;       ///< fixed step, or the initial/maximum step when adaptive
  bool adaptive = false;  ///< dt = safety * min(model.md §9 bounds) every step, capped at dt
  double safety = 1.0;
  double lambda = 0.5;  ///< velocity prediction v~ = v + lambda dt a (model.md §9)
  bool force = false;   ///< allow a fixed dt beyond the stability bounds
};

struct SettleConfig {
  std::uint64_t steps = 0;  ///< damped steps before the measured run (0: no settling)
  double damping = 0.02;    ///< v <- (1 - damping) v after every settling step (model.md §9)
};

struct RunConfig {
  model::Box box;
  model::ModelParams params;
  model::EffectSet effects;
  IntegratorConfig integrator;
  SettleConfig settle;
  std::vector<Schedule> schedules;
  std::vector<WallRegion> walls;
  std::uint64_t steps = 0;         ///< measured steps after settling (0 with end_time)
  std::optional<double> end_time;  ///< alternatively run until this time (after settling)
  std::uint64_t seed = 1;
  double mach_warning = 0.1;
  double mach_limit = 1.0;  ///< stop: beyond this the weakly compressible model is meaningless
};

}  // namespace pfsph
