// The time loop: density -> EOS -> forces (one backend call), kick-drift-kick integration, guards,
// observers. It reads like the algorithm of model.md §9.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/observables.hpp"
#include "core/particles.hpp"
#include "core/run_config.hpp"
#include "core/timestep.hpp"
#include "model/eos.hpp"

namespace pfsph {

/// A run stopped because the state broke an invariant (NaN, a density outside the EOS's range, a
/// fluid particle inside a wall). The message names the step, the particle and the quantity.
class InvariantViolation : public std::runtime_error {
 public:
  InvariantViolation(const std::string& what, std::uint64_t step, std::uint32_t id)
      : std::runtime_error(what), step_(step), id_(id) {}
  std::uint64_t step() const { return step_; }
  std::uint32_t particle() const { return id_; }

 private:
  std::uint64_t step_;
  std::uint32_t id_;
};

/// Everything needed to continue a run bit for bit (model.md §9; style.md 13).
struct RunState {
  std::uint64_t step = 0;
  double time = 0.0;
  double dt = 0.0;
  double settle_end_time = -1.0;  ///< time at which settling ended (-1: not yet / none)
  ParticleSet particles;
};

class Simulation;

// The physics set-up of a run, from its configuration alone: what Simulation uses and what another engine
// driving the same model (the LAMMPS pair style, lammps/) calls, so that both build it once.
/// The equation of state (eq. 5): the scene's parameters, rho0 from the model's default unless given.
model::Eos run_eos(const RunConfig& c);
/// The sound speed the Mach guard divides by: the EOS's at rho0 (just above, where it is defined), or sqrt(c0^2).
double run_sound_speed(const model::Eos& eos);
/// The kernel (eq. 4) with the run's h and normalisation.
model::QuinticKernel run_kernel(const RunConfig& c);
/// The pair terms' constants for a force pass at `step` with `dt`, for the given (scheduled) s_sf and kT:
/// the run's pair parameters, 1/sqrt(dt) and the noise key (seed, step).
model::PairContext run_pair_context(const RunConfig& c, const model::QuinticKernel& kernel, double s_sf, double kT,
                                    std::uint64_t step, double dt);
/// The body forces (model/body_force.hpp) at `time` for the gravity vector `gravity`: gravity, the Kolmogorov
/// forcing and, with wall_repulsion = plane, each plate's backstop moved with its wall's velocity.
model::BodyForce run_body_force(const RunConfig& c, const Vec3& gravity, double time);

/// wall_velocity = morris (model/pair.hpp wall_friction): per particle, a solid particle's signed depth
/// behind the surface (model.md §8) of the plate it belongs to: +d for a plate with the fluid above it,
/// -d for one with the fluid below it, d > 0 the distance from the surface; 0 for fluid particles. A
/// plate translates rigidly, so the depth never changes. A solid is a plate's when it lies between the
/// plate's bottom and top layer centres (within 1e-6 h) and inside its x-y extent. Throws
/// std::invalid_argument for a solid that belongs to no plate (a solid block or CSV row), whose distance
/// to a wall surface is not defined.
std::vector<double> wall_depths(const std::vector<WallRegion>& walls, const ParticleSet& p, const model::Box& box);

/// Outputs hook in here; the core knows nothing about files.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_start(const Simulation&) {}
  virtual void on_step(const Simulation&) {}
  virtual void on_finish(const Simulation&) {}
  /// The run is stopping early: `reason` says why; the simulation holds the last good state.
  virtual void on_abort(const Simulation&, const std::string& /*reason*/) {}
  /// The observer's measurement is complete (a sliding drop reached the end of its first lap): the
  /// run ends before its last step as if finished (on_finish, Outcome::finished). Asked before
  /// every step, also before the first one of a restarted run.
  virtual bool complete(const Simulation&) const { return false; }
};

class Simulation {
 public:
  using Logger = std::function<void(const std::string&)>;

  Simulation(RunConfig cfg, ParticleSet particles, std::unique_ptr<Backend> backend, Logger log = {});

  /// Validates the state (identical positions, the EOS's range), computes the first forces and checks
  /// dt against the stability bounds. Called by run(); public for tests and `pfsph check`.
  void initialize();
  /// Continues from a checkpointed state instead of initialising (no force recomputation).
  /// list_anchor: the backend's list positions stored with the checkpoint (Backend::list_anchor).
  void restore(RunState s, std::vector<Vec3> list_anchor = {});

  /// One step of model.md §9. Throws InvariantViolation (state is then the broken one).
  void step();

  enum class Outcome { finished, interrupted };
  /// Runs to the end (settling, then the measured steps, or until an observer's complete()). `stop` (may be null) is
  /// polled every step; when it becomes true, observers get on_abort("interrupted") and the run returns `interrupted`.
  /// On an invariant violation the state is rolled back to the last good step, observers get
  /// on_abort(message), and the InvariantViolation is rethrown.
  Outcome run(const std::vector<Observer*>& observers, const std::atomic<bool>* stop = nullptr);

  bool done() const;
  bool done_at(const RunState& s) const;  ///< whether this run would be over in state `s` (a checkpoint's)
  std::uint64_t total_steps() const;      ///< settle + measured steps (0 when the run ends by time)

  const RunConfig& config() const { return cfg_; }
  const ParticleSet& particles() const { return state_.particles; }
  const RunState& state() const { return state_; }
  /// The last force pass. Its virial and epot (diagnostics) are computed on first use after a step:
  /// a step asks the backend for the dynamics only.
  const ForceOutput& forces() const {
    ensure_diagnostics();
    return forces_;
  }
  const model::Eos& eos() const { return eos_; }
  /// What ForceInput::wall_depth gets: wall_depths() with wall_velocity = morris, else empty.
  const std::vector<double>& wall_depth() const { return wall_depth_; }
  const Backend& backend() const { return *backend_; }
  /// The pair terms' step constants (schedules applied) that a force pass at `step` with `dt` uses.
  model::PairContext pair_context(std::uint64_t step, double dt) const;
  std::uint64_t step_index() const { return state_.step; }
  double time() const { return state_.time; }
  double dt() const { return state_.dt; }
  bool settling() const { return state_.step < cfg_.settle.steps; }
  double settle_end_time() const { return state_.settle_end_time; }
  /// Current values of the scheduled parameters.
  double alpha_deg() const;
  double g() const;
  double s_sf() const;
  double kT() const;
  /// The values the forces apply, for reports (series.csv): the scheduled value above, or 0 when the
  /// parameter acts through an effect that is off: g without `gravity`, kT without `noise`, s_sf without
  /// `adhesion` or without a solid particle (adhesion acts on fluid-solid pairs only).
  double effective_g() const;
  double effective_kT() const;
  double effective_s_sf() const;
  Vec3 gravity() const;
  model::BodyForce body_force() const;  ///< gravity() and the Kolmogorov forcing (model/body_force.hpp)
  double sound_speed() const { return sound_speed_; }
  DtBounds dt_bounds() const;
  Observables observe() const;

 private:
  void compute_forces(std::uint64_t step, double dt, const std::vector<Vec3>& v_pred);
  /// Recomputes virial and epot for the state of the last force pass (same step, dt and
  /// velocities), if that pass skipped them. Densities, pressures and accelerations are untouched.
  void ensure_diagnostics() const;
  /// What is wrong with fluid particle slot i (non-finite state, density, wall entry), or "".
  std::string invariant_problem(std::size_t i) const;
  void check_invariants();
  void check_initial_state() const;
  double next_dt() const;

  RunConfig cfg_;
  RunState state_;
  std::unique_ptr<Backend> backend_;
  Logger log_;
  model::Eos eos_;
  model::QuinticKernel kernel_;
  mutable ForceOutput forces_;  // mutable: diagnostics are filled in lazily by ensure_diagnostics()
  std::uint64_t force_step_ = 0;
  double force_dt_ = 0.0;
  std::vector<Vec3> v_pred_;
  double sound_speed_ = 0.0;
  double mach_warned_ = 0.0;
  bool initialized_ = false;
  bool has_solid_ = false;          ///< some particle is solid (the kinds never change)
  std::vector<double> wall_depth_;  ///< wall_depths(), with wall_velocity = morris only (else empty)
};

}  // namespace pfsph
