#include "hardcases/probe.hpp"

#include <chrono>
#include <cmath>

namespace pfsph::hard {

double energy_scale(std::size_t fluid, double mass, double c) {
  const double v = 0.01 * c;
  return 0.5 * static_cast<double>(fluid) * mass * v * v;
}

double Probe::energy_tolerance() const { return energy_scale(fluid, mass, c); }

Probe probe(const std::string& toml, const std::string& name, const verify::Context& ctx, const ProbeOptions& o) {
  Probe pr;
  pr.name = name;
  verify::Context cap = ctx;  // the monitor's warnings are kept (and still shown)
  cap.log = [&pr, &ctx](const std::string& m) {
    if (m.rfind("warning", 0) == 0) pr.warnings.push_back(m);
    ctx.say(m);
  };
  const auto t0 = std::chrono::steady_clock::now();
  verify::Run r = verify::start_run(toml, name, cap, o.backend, o.edit);
  Simulation& sim = *r.sim;
  pr.mass = r.mass();
  pr.dt = sim.dt();
  pr.bounds = sim.dt_bounds();
  pr.c = sim.sound_speed();
  pr.rho0 = sim.eos().params().rho0;
  const std::uint64_t start = sim.step_index();
  double force_scale = 0.0;  // max over samples of dt sum_i m |a_i|
  double e_low = 0.0;        // lowest total energy sampled so far
  auto sample = [&] {
    const Observables ob = sim.observe();
    const auto& p = sim.particles();
    double fs = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      fs += pr.mass * p.a[i].norm();
      pr.z_min = std::min(pr.z_min, p.x[i].z());
    }
    force_scale = std::max(force_scale, sim.dt() * fs);
    if (sim.step_index() == start) {
      pr.e0 = ob.total;
      pr.ke0 = ob.kinetic;
      pr.p0 = ob.momentum;
      pr.fluid = ob.fluid;
      e_low = ob.total;
    }
    pr.e_rise = std::max(pr.e_rise, ob.total - e_low);  // a gain after any loss counts
    e_low = std::min(e_low, ob.total);
    pr.ke_last = ob.kinetic;
    pr.p_drift = std::max(pr.p_drift, (ob.momentum - pr.p0).norm());
    if (ob.fluid) {
      pr.rho_min = std::min(pr.rho_min, ob.rho_min);
      pr.rho_max = std::max(pr.rho_max, ob.rho_max);
    }
    pr.mach_max = std::max(pr.mach_max, ob.mach);
    pr.steps = sim.step_index() - start;
    if (o.on_sample) o.on_sample(sim, ob, pr);
  };
  sample();
  try {
    const auto step_mach = [&] {  // the monitor checks every step; so does the probe
      const auto& p = sim.particles();
      double v2 = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i)) v2 = std::max(v2, p.v[i].squaredNorm());
      if (pr.c > 0.0) pr.mach_max = std::max(pr.mach_max, std::sqrt(v2) / pr.c);
    };
    while (!sim.done()) {
      sim.step();
      step_mach();
      if (o.every && (sim.step_index() - start) % o.every == 0) sample();
    }
    pr.steps = sim.step_index() - start;
    if (o.every && pr.steps % o.every != 0) sample();
  } catch (const InvariantViolation& e) {
    pr.failure = e.what();
    pr.steps = sim.step_index() - start;
  }
  // round-off of a momentum that pairwise-antisymmetric forces conserve exactly: each step adds at
  // most a few ulps of every particle's force impulse (8 eps: the sum's ordering, the pair terms'
  // products); summed linearly over the steps, the worst case
  pr.p_roundoff = 8.0 * std::numeric_limits<double>::epsilon() * force_scale * static_cast<double>(pr.steps);
  pr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pr;
}

double min_pair_distance(const ParticleSet& p, const model::Box& box) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (p.is_fluid(j)) best = std::min(best, box.displacement(p.x[i], p.x[j]).norm());
  }
  return best;
}

}  // namespace pfsph::hard
