// What every hard case measures while it runs a scene: the guards' verdict (the simulation checks NaN,
// the EOS's density range and wall entry after every step and stops with an InvariantViolation), and
// the margins the report shows: density range, top Mach number, total-energy rise, momentum drift
// against its round-off bound, the lowest fluid height, the warnings the monitor printed.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "suite/runner.hpp"

namespace pfsph::hard {

/// The energy scale that separates bounded from divergent: N m (0.01 c)^2 / 2, the kinetic energy of
/// every fluid particle moving at Mach 0.01. A stable run of a scene without noise, driving or moving
/// walls cannot gain energy (viscosity only removes it; the time integrator's error oscillates with
/// an amplitude of order (c dt / h)^2 times the acoustic energy, far below this); a divergent one
/// reaches Mach ~ 1 within a few hundred steps, 10^4 times this scale.
double energy_scale(std::size_t fluid, double mass, double c);

struct Probe {
  std::string name;
  std::uint64_t steps = 0;  ///< steps completed
  double seconds = 0.0;
  double dt = 0.0;
  DtBounds bounds;  ///< at the start
  std::size_t fluid = 0;
  double c = 0.0;     ///< sound speed
  double rho0 = 0.0;  ///< the EOS's rest density
  double rho_min = std::numeric_limits<double>::infinity(), rho_max = 0.0;
  double mach_max = 0.0;          ///< max|v|/c over every step (what the monitor sees), not only the samples
  double e0 = 0.0, e_rise = 0.0;  ///< total energy at the start; max over samples of E(t) - min_{s<=t} E(s)
  double ke0 = 0.0, ke_last = 0.0;
  Vec3 p0 = Vec3::Zero();
  double p_drift = 0.0;     ///< max |P(t) - P(0)| over samples (fluid momentum)
  double p_roundoff = 0.0;  ///< its round-off bound: 8 eps sum over steps of dt sum_i m |a_i| (sampled maximum)
  double z_min = std::numeric_limits<double>::infinity();  ///< lowest fluid z (wall penetration margin)
  std::vector<std::string> warnings;
  std::string failure;  ///< the InvariantViolation's message, "" if the run completed
  bool finished() const { return failure.empty(); }
  double energy_tolerance() const;  ///< energy_scale(fluid, 1, c) with the scene's mass
  double mass = 1.0;
};

struct ProbeOptions {
  std::uint64_t every = 50;  ///< sampling cadence (energies cost a diagnostics pass)
  std::optional<BackendKind> backend;
  std::function<void(ParticleSet&)> edit;
  /// called at each sample (series rows)
  std::function<void(const Simulation&, const Observables&, const Probe&)> on_sample;
};

/// Builds the scene (throws what the parser or Simulation::initialize throws: refused input) and runs
/// it to the end or to the first invariant violation, which it records instead of rethrowing.
Probe probe(const std::string& toml, const std::string& name, const verify::Context& ctx, const ProbeOptions& o = {});

/// Smallest distance between two fluid particles (minimum image), O(N^2).
double min_pair_distance(const ParticleSet& p, const model::Box& box);

}  // namespace pfsph::hard
