#include "core/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pfsph {

Observables measure(const ParticleSet& p, const ForceOutput& f, const model::Box& box, const model::Eos& eos,
                    double mass, const Vec3& gravity, bool gravity_on, double sound_speed, const Vec3& downhill) {
  Observables o;
  o.rho_min = std::numeric_limits<double>::infinity();
  o.rho_max = -std::numeric_limits<double>::infinity();
  o.front = -std::numeric_limits<double>::infinity();
  Vec3 msum = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) {
      // walls with their own density (wall_pressure = summed) hold internal energy too
      if (f.rho.size() == p.size() && f.rho[i] > 0.0) o.internal += mass * eos.internal_energy(f.rho[i]);
      continue;
    }
    ++o.fluid;
    const Vec3 xu = box.unwrapped(p.x[i], p.image[i]);
    const double v2 = p.v[i].squaredNorm();
    o.kinetic += 0.5 * mass * v2;
    o.internal += mass * eos.internal_energy(p.rho[i]);
    o.interaction += f.epot.empty() ? 0.0 : f.epot[i];
    if (gravity_on) o.gravitational -= mass * gravity.dot(xu);
    o.momentum += mass * p.v[i];
    msum += mass * xu;
    o.front = std::max(o.front, xu.dot(downhill));
    o.rho_min = std::min(o.rho_min, p.rho[i]);
    o.rho_max = std::max(o.rho_max, p.rho[i]);
    o.max_speed = std::max(o.max_speed, std::sqrt(v2));
  }
  if (o.fluid == 0) {
    o.rho_min = o.rho_max = o.front = 0.0;
  } else {
    o.com = msum / (mass * static_cast<double>(o.fluid));
  }
  o.total = o.kinetic + o.internal + o.interaction + o.gravitational;
  o.mach = sound_speed > 0.0 ? o.max_speed / sound_speed : 0.0;
  return o;
}

void add_plate_energy(Observables& o, const ParticleSet& p, const model::BodyForce& body, double mass) {
  if (body.plates.empty()) return;
  double u = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) u += mass * model::plate_potential(body, p.x[i]);
  o.wall += u;
  o.total += u;
}

double virial_pressure(const ParticleSet& p, std::span<const Vec3> virial, const model::Box& box, const Vec3& centre,
                       double r_v, double mass) {
  double kin = 0.0, vir = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    if (box.displacement(p.x[i], centre).norm() >= r_v) continue;
    kin += mass * p.v[i].squaredNorm();
    vir += virial[i].sum();
  }
  const double V = 4.0 / 3.0 * std::numbers::pi * r_v * r_v * r_v;
  return (kin + 0.5 * vir) / (3.0 * V);
}

double equivalent_radius(std::size_t n, double mass, double rho_bulk) {
  return std::cbrt(3.0 * static_cast<double>(n) * mass / (4.0 * std::numbers::pi * rho_bulk));
}

}  // namespace pfsph
