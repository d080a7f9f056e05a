#include "core/simulation.hpp"

#include "core/verlet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pfsph {

namespace {

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

model::Eos run_eos(const RunConfig& c) {
  model::EosParams e = c.params.eos;
  if (!c.params.rho0_explicit) e.rho0 = model::default_rho0(c.params, c.effects);
  return model::Eos(e);
}

double run_sound_speed(const model::Eos& eos) {
  const double c = std::sqrt(eos.sound_speed_sq(eos.params().rho0 * (1.0 + 1e-12)));
  return c > 0.0 ? c : std::sqrt(eos.params().c0_sq);
}

model::QuinticKernel run_kernel(const RunConfig& c) {
  return model::QuinticKernel(c.params.kernel_constant, c.params.h);
}

model::PairContext run_pair_context(const RunConfig& c, const model::QuinticKernel& kernel, double s_sf, double kT,
                                    std::uint64_t step, double dt) {
  model::PairContext ctx(c.params, kernel);
  ctx.s_sf = s_sf;
  ctx.kT = kT;
  ctx.inv_sqrt_dt = dt > 0.0 ? 1.0 / std::sqrt(dt) : 0.0;
  ctx.random = model::PairRandom(c.seed, step);
  return ctx;
}

model::BodyForce run_body_force(const RunConfig& c, const Vec3& gravity, double time) {
  const auto& b = c.box;
  model::BodyForce f(gravity, c.params.kolmogorov_amplitude, b.lo.z(), b.hi.z() - b.lo.z());
  if (c.params.wall_repulsion == model::WallRepulsion::plane) {
    f.plate_stiffness = c.params.wall_repulsion_stiffness;
    f.period_z = b.periodic[2] ? b.hi.z() - b.lo.z() : 0.0;
    for (const auto& w : c.walls) {
      model::RepulsivePlate r;
      const bool floor = w.surface > w.z_hi;  // the fluid lies above
      const double shift = w.velocity[2] * time;
      r.surface = w.surface + shift;
      r.normal = floor ? 1.0 : -1.0;
      const double half_layer = floor ? w.surface - w.z_hi : w.z_lo - w.surface;
      r.depth = (w.z_hi - w.z_lo) + 2.0 * half_layer;
      r.x_lo = w.x_lo, r.x_hi = w.x_hi, r.y_lo = w.y_lo, r.y_hi = w.y_hi;
      f.plates.push_back(r);
    }
  }
  return f;
}

std::vector<double> wall_depths(const std::vector<WallRegion>& walls, const ParticleSet& p, const model::Box& box) {
  constexpr double tol = 1e-6;  // h: layer centres as the generator placed them, up to round-off
  std::vector<double> depth(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i)) continue;
    const Vec3& x = p.x[i];
    bool found = false;
    for (const auto& w : walls) {
      if (!(x[0] >= w.x_lo && x[0] < w.x_hi && x[1] >= w.y_lo && x[1] < w.y_hi)) continue;
      const bool fluid_above = w.surface > w.z_hi;  // the solid lies below its surface (a floor)
      // surface - z_i, by minimum image on a periodic z axis; d > 0 behind the surface
      const double d = (fluid_above ? 1.0 : -1.0) * box.displacement(Vec3(x[0], x[1], w.surface), x)[2];
      const double near = fluid_above ? w.surface - w.z_hi : w.z_lo - w.surface;  // depth of the outer layer
      if (d < near - tol || d > near + (w.z_hi - w.z_lo) + tol) continue;
      depth[i] = fluid_above ? d : -d;
      found = true;
      break;
    }
    if (!found) {
      std::ostringstream m;
      m << "wall_velocity = morris needs each solid particle's distance to its wall's surface (model.md §8), but "
           "solid particle "
        << p.id[i] << " at (" << x.transpose()
        << ") belongs to no plate (a solid block or CSV row): use plates for the walls, or wall_velocity = wall or "
           "mirrored";
      throw std::invalid_argument(m.str());
    }
  }
  return depth;
}

Simulation::Simulation(RunConfig cfg, ParticleSet particles, std::unique_ptr<Backend> backend, Logger log)
    : cfg_(std::move(cfg)),
      backend_(std::move(backend)),
      log_(std::move(log)),
      eos_(run_eos(cfg_)),
      kernel_(run_kernel(cfg_)) {
  cfg_.box.validate(cfg_.params.h);
  if (const auto need = model::effect_needs_problem(cfg_.effects, cfg_.params.mu); !need.why.empty())
    throw std::invalid_argument("effects: " + need.why);
  if (const std::string why = model::kolmogorov_box_problem(cfg_.effects, cfg_.box); !why.empty())
    throw std::invalid_argument("effects: " + why);
  state_.particles = std::move(particles);
  state_.particles.resize_fields();
  has_solid_ = state_.particles.count(Kind::solid) > 0;
  if (cfg_.params.wall_velocity == model::WallVelocity::morris)
    wall_depth_ = wall_depths(cfg_.walls, state_.particles, cfg_.box);
  state_.dt = cfg_.integrator.dt;
  if (cfg_.settle.steps == 0) state_.settle_end_time = 0.0;
  sound_speed_ = run_sound_speed(eos_);
}

double Simulation::alpha_deg() const {
  return scheduled_value(cfg_.schedules, ScheduledParam::alpha, cfg_.params.alpha_deg, state_.step, state_.time);
}
double Simulation::g() const {
  return scheduled_value(cfg_.schedules, ScheduledParam::g, cfg_.params.g, state_.step, state_.time);
}
double Simulation::s_sf() const {
  return scheduled_value(cfg_.schedules, ScheduledParam::s_sf, cfg_.params.s_sf, state_.step, state_.time);
}
double Simulation::kT() const {
  return scheduled_value(cfg_.schedules, ScheduledParam::kT, cfg_.params.kT, state_.step, state_.time);
}
double Simulation::effective_g() const { return cfg_.effects.gravity() ? g() : 0.0; }
double Simulation::effective_kT() const { return cfg_.effects.noise() ? kT() : 0.0; }
double Simulation::effective_s_sf() const { return cfg_.effects.adhesion() && has_solid_ ? s_sf() : 0.0; }
Vec3 Simulation::gravity() const { return model::gravity_vector(g(), alpha_deg()); }
model::BodyForce Simulation::body_force() const { return run_body_force(cfg_, gravity(), state_.time); }

model::PairContext Simulation::pair_context(std::uint64_t step, double dt) const {
  return run_pair_context(cfg_, kernel_, s_sf(), kT(), step, dt);  // the scheduled parameters
}

void Simulation::compute_forces(std::uint64_t step, double dt, const std::vector<Vec3>& v) {
  auto& p = state_.particles;
  const model::PairContext ctx = pair_context(step, dt);
  ForceInput in{p.id, p.kind, p.x, v, cfg_.box, eos_, ctx, cfg_.effects, body_force()};
  in.diagnostics = false;
  in.wall_depth = wall_depth_;
  try {
    backend_->compute(in, forces_);
  } catch (const std::runtime_error& e) {  // e.g. two particles at the same position mid-run
    if (!initialized_) throw;
    throw InvariantViolation("step " + std::to_string(step) + ": " + e.what(), step, 0);
  }
  force_step_ = step;
  force_dt_ = dt;
  p.a = forces_.a;
  p.rho = forces_.rho;
  p.P = forces_.P;
}

void Simulation::ensure_diagnostics() const {
  if (forces_.has_diagnostics) return;
  const auto& p = state_.particles;
  const model::PairContext ctx = pair_context(force_step_, force_dt_);
  // After a restart the predicted velocities of the last pass are not stored: the velocities stand
  // in for them (this changes only the viscous part of the virial, and only until the next step).
  const std::vector<Vec3>& v = v_pred_.size() == p.size() ? v_pred_ : p.v;
  ForceInput in{p.id, p.kind, p.x, v, cfg_.box, eos_, ctx, cfg_.effects, body_force()};
  in.wall_depth = wall_depth_;
  ForceOutput full;
  backend_->compute(in, full);
  forces_.virial = std::move(full.virial);
  forces_.epot = std::move(full.epot);
  forces_.a_wall = std::move(full.a_wall);
  forces_.has_diagnostics = true;
}

void Simulation::check_initial_state() const {
  const auto& p = state_.particles;
  // Identical positions: sort slots lexicographically by position; equal neighbours are duplicates.
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto less = [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(p.x[a].data(), p.x[a].data() + 3, p.x[b].data(), p.x[b].data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto a = order[k - 1], b = order[k];
    if (p.x[a] == p.x[b]) {
      std::ostringstream m;
      m << "particles " << p.id[a] << " and " << p.id[b] << " start at the same position (" << p.x[a].transpose()
        << "); close pairs are allowed, identical positions are not (a pair at r = 0 has no direction)";
      throw std::invalid_argument(m.str());
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!finite(p.x[i]) || !finite(p.v[i])) {
      std::ostringstream m;
      m << "particle " << p.id[i] << " has a non-finite initial position or velocity";
      throw std::invalid_argument(m.str());
    }
  }
}

DtBounds Simulation::dt_bounds() const {
  const auto& p = state_.particles;
  double rho_min = std::numeric_limits<double>::infinity(), rho_max = 0.0, a_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    rho_min = std::min(rho_min, p.rho[i]);
    rho_max = std::max(rho_max, p.rho[i]);
    a_max = std::max(a_max, p.a[i].norm());
  }
  if (!std::isfinite(rho_min)) rho_min = rho_max = eos_.params().rho0;
  const double c_sq = cfg_.effects.pressure() ? eos_.max_sound_speed_sq(std::min(rho_min, eos_.params().rho0),
                                                                        std::max(rho_max, eos_.params().rho0))
                                              : 0.0;
  const double wall_k = cfg_.params.wall_repulsion == model::WallRepulsion::plane && !cfg_.walls.empty()
                            ? cfg_.params.wall_repulsion_stiffness
                            : 0.0;
  return compute_dt_bounds(cfg_.params.h, c_sq, rho_min, cfg_.effects.viscosity() ? cfg_.params.mu : 0.0, a_max,
                           wall_k);
}

double Simulation::next_dt() const {
  if (!cfg_.integrator.adaptive) return cfg_.integrator.dt;
  return std::min(cfg_.integrator.dt, cfg_.integrator.safety * dt_bounds().min());
}

void Simulation::initialize() {
  check_initial_state();
  auto& p = state_.particles;
  v_pred_ = p.v;
  compute_forces(0, state_.dt, v_pred_);
  // Refuse an EOS that has no liquid state where the fluid starts (model.md §4).
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i) && !eos_.valid(p.rho[i])) {
      std::ostringstream m;
      m << "equation of state '" << model::to_string(eos_.params().kind)
        << "' has no liquid state at the initial density " << p.rho[i] << " of particle " << p.id[i]
        << " (valid: " << eos_.valid_range()
        << "); the paper's literal van der Waals parameters (b rho/m >= 1) cannot describe this fluid, see "
           "docs/paper-departures.md";
      throw std::invalid_argument(m.str());
    }
  }
  state_.dt = next_dt();
  const DtBounds b = dt_bounds();
  if (!cfg_.integrator.adaptive && state_.dt > b.min()) {
    std::ostringstream m;
    m << "integrator.dt = " << state_.dt << " exceeds the " << b.limiting()
      << "; lower dt, use integrator.adaptive = true, or set integrator.force = true to run anyway";
    if (!cfg_.integrator.force) throw std::invalid_argument(m.str());
    if (log_) log_("warning: " + m.str() + " (forced)");
  }
  check_invariants();
  initialized_ = true;
}

void Simulation::restore(RunState s, std::vector<Vec3> list_anchor) {
  if (s.particles.size() != state_.particles.size())
    throw std::invalid_argument("checkpoint holds " + std::to_string(s.particles.size()) + " particles, the scene " +
                                std::to_string(state_.particles.size()));
  state_ = std::move(s);
  // Densities, pressures and accelerations come with the checkpoint; the per-pair outputs (virial,
  // potential) are diagnostics only and are refreshed by the next step.
  forces_.resize(state_.particles.size());
  forces_.rho = state_.particles.rho;
  forces_.P = state_.particles.P;
  forces_.a = state_.particles.a;
  force_step_ = state_.step;
  force_dt_ = state_.dt;
  v_pred_.clear();  // another state's predicted velocities: the restored velocities stand in (ensure_diagnostics)
  if (!list_anchor.empty()) backend_->set_list_anchor(std::move(list_anchor));
  initialized_ = true;
}

void Simulation::step() {
  auto& p = state_.particles;
  const double dt = state_.dt;
  const double lambda = cfg_.integrator.lambda;
  const std::size_t n = p.size();
  v_pred_.resize(n);
  const int threads = backend_->threads();  // per-particle loops: independent, so any split is exact
  // Kick, drift (model.md §9): v_half = v + dt/2 a; x += dt v_half; v~ = v + lambda dt a.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.is_fluid(i)) {
      v_pred_[i] = verlet_kick_drift(p.x[i], p.v[i], p.a[i], dt, lambda);
    } else {
      v_pred_[i] = p.v[i];  // walls move rigidly with their prescribed velocity
      verlet_drift_rigid(p.x[i], p.v[i], dt);
    }
    cfg_.box.wrap(p.x[i], p.image[i]);
  }
  // The forces belong to the new step: advance the clock first so that scheduled parameters
  // (alpha, g, s_sf, kT) and the noise key are those of step n+1 at time t + dt.
  const std::uint64_t next = state_.step + 1;
  const bool damp = next <= cfg_.settle.steps && cfg_.settle.damping > 0.0;
  state_.step = next;
  state_.time += dt;
  compute_forces(next, dt, v_pred_);
  // Kick: v = v_half + dt/2 a(x, v~).
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) continue;
    verlet_kick(p.v[i], p.a[i], dt);
    if (damp) p.v[i] *= (1.0 - cfg_.settle.damping);
  }
  if (cfg_.settle.steps > 0 && state_.step == cfg_.settle.steps) {
    state_.settle_end_time = state_.time;
    if (log_) log_("settling ended at step " + std::to_string(state_.step) + ", t = " + std::to_string(state_.time));
  }
  check_invariants();
  state_.dt = next_dt();
}

std::string Simulation::invariant_problem(std::size_t i) const {
  const auto& p = state_.particles;
  if (!finite(p.x[i])) return "has a non-finite position";
  if (!finite(p.v[i])) return "has a non-finite velocity";
  if (!finite(p.a[i])) return "has a non-finite acceleration";
  if (!std::isfinite(p.rho[i]) || !(p.rho[i] > 0.0))
    return "has density " + std::to_string(p.rho[i]) + " (must be > 0)";
  if (!eos_.valid(p.rho[i]))
    return "has density " + std::to_string(p.rho[i]) + " outside the equation of state's range " + eos_.valid_range();
  for (const auto& w : cfg_.walls) {
    const double z0 = w.z_lo + w.velocity[2] * state_.time, z1 = w.z_hi + w.velocity[2] * state_.time;
    const Vec3& xi = p.x[i];
    if (xi[2] > z0 && xi[2] < z1 && xi[0] >= w.x_lo && xi[0] < w.x_hi && xi[1] >= w.y_lo && xi[1] < w.y_hi) {
      std::ostringstream m;
      m << "entered wall '" << w.name << "' (z = " << p.x[i][2] << ", the solid spans " << z0 << " .. " << z1 << ")";
      return m.str();
    }
  }
  return {};
}

void Simulation::check_invariants() {
  const auto& p = state_.particles;
  const auto fail = [&](std::size_t i, const std::string& what) {
    std::ostringstream m;
    m << "step " << state_.step << " (t = " << state_.time << "): particle " << p.id[i] << " " << what;
    throw InvariantViolation(m.str(), state_.step, p.id[i]);
  };
  // In parallel: the first (lowest-slot) particle with a problem, and the top speed (both exact
  // whatever the thread count: min and max do not depend on the order).
  const std::size_t n = p.size();
  std::size_t first_bad = n;
  double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(min                        \
                                                    : first_bad) reduction(max \
                                                                           : vmax) num_threads(backend_->threads())
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) continue;
    if (i < first_bad && !invariant_problem(i).empty()) first_bad = i;
    vmax = std::max(vmax, p.v[i].norm());
  }
  if (first_bad < n) fail(first_bad, invariant_problem(first_bad));
  const auto fastest = [&] {  // needed only for a message
    for (std::size_t i = 0; i < n; ++i)
      if (p.is_fluid(i) && p.v[i].norm() == vmax) return i;
    return std::size_t{0};
  };
  const double mach = sound_speed_ > 0.0 ? vmax / sound_speed_ : 0.0;
  if (mach > cfg_.mach_limit) {
    std::ostringstream m;
    m << "moves at Mach " << mach << " (speed " << vmax << ", sound speed " << sound_speed_
      << "), beyond run.mach_limit = " << cfg_.mach_limit
      << ": the weakly compressible model no longer holds; the usual cause is a time step beyond the "
      << "stability bound (" << dt_bounds().limiting() << ", dt = " << state_.dt << ")";
    fail(fastest(), m.str());
  }
  if (mach > cfg_.mach_warning && mach > 1.25 * mach_warned_) {
    mach_warned_ = mach;
    if (log_) {
      std::ostringstream m;
      m << "warning: step " << state_.step << ": Mach number max|v|/c = " << mach << " (particle " << p.id[fastest()]
        << ") exceeds " << cfg_.mach_warning << "; weak compressibility no longer holds";
      log_(m.str());
    }
  }
}

bool Simulation::done() const { return done_at(state_); }

bool Simulation::done_at(const RunState& s) const {
  if (cfg_.end_time)
    return s.step >= cfg_.settle.steps && s.settle_end_time >= 0.0 &&
           s.time >= s.settle_end_time + *cfg_.end_time - 1e-12 * s.dt;
  return s.step >= total_steps();
}

std::uint64_t Simulation::total_steps() const { return cfg_.end_time ? 0 : cfg_.settle.steps + cfg_.steps; }

Observables Simulation::observe() const {
  ensure_diagnostics();
  Observables o = measure(state_.particles, forces_, cfg_.box, eos_, cfg_.params.mass, gravity(),
                          cfg_.effects.gravity(), sound_speed_);
  add_plate_energy(o, state_.particles, body_force(), cfg_.params.mass);
  return o;
}

Simulation::Outcome Simulation::run(const std::vector<Observer*>& observers, const std::atomic<bool>* stop) {
  if (!initialized_) initialize();
  for (auto* o : observers) o->on_start(*this);
  RunState last_good;
  const auto measurement_complete = [&] {
    for (auto* o : observers)
      if (o->complete(*this)) return true;
    return false;
  };
  while (!done() && !measurement_complete()) {
    if (stop && stop->load()) {
      for (auto* o : observers) o->on_abort(*this, "interrupted by a signal");
      return Outcome::interrupted;
    }
    last_good.step = state_.step;
    last_good.time = state_.time;
    last_good.dt = state_.dt;
    last_good.settle_end_time = state_.settle_end_time;
    last_good.particles = state_.particles;  // O(N) copy; the step itself costs O(N * neighbours)
    try {
      step();
    } catch (const InvariantViolation& e) {
      state_ = std::move(last_good);  // the last good state, exactly as it was (restartable)
      forces_.rho = state_.particles.rho;
      forces_.P = state_.particles.P;
      forces_.a = state_.particles.a;
      forces_.has_diagnostics = false;  // recomputed for the restored state if it is observed
      v_pred_.clear();                  // the failed step's: the restored velocities stand in (ensure_diagnostics)
      force_step_ = state_.step;
      force_dt_ = state_.dt;
      for (auto* o : observers) o->on_abort(*this, e.what());
      throw;
    }
    for (auto* o : observers) o->on_step(*this);
  }
  for (auto* o : observers) o->on_finish(*this);
  return Outcome::finished;
}

}  // namespace pfsph
