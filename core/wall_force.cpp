#include "core/wall_force.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/drop_shape.hpp"

namespace pfsph {

namespace {

WallForcePart& add(WallForcePart& part, const Vec3& f, const Vec3& e_down, const Vec3& e_across) {
  part.force += f;
  part.downhill += f.dot(e_down);
  part.across += f.dot(e_across);
  part.normal += f.z();
  if (f != Vec3::Zero()) ++part.particles;
  return part;
}

}  // namespace

WallForce wall_force_on_drop(const ParticleSet& p, std::span<const Vec3> a_wall, const model::BodyForce& body,
                             const model::Box& box, const WallForceOptions& o) {
  if (a_wall.size() != p.size())
    throw std::invalid_argument("wall force: a_wall holds " + std::to_string(a_wall.size()) + " entries for " +
                                std::to_string(p.size()) +
                                " particles (the force pass's diagnostics were not computed)");
  if (!(o.band > 0.0) || !(o.footprint_height > 0.0))
    throw std::invalid_argument("wall force: the contact-line band and the footprint height must be positive");
  if (o.sectors < 4) throw std::invalid_argument("wall force: at least 4 sectors");
  Vec3 e_down(o.downhill.x(), o.downhill.y(), 0.0);
  if (!(e_down.norm() > 0.0)) throw std::invalid_argument("wall force: the downhill direction has no x-y part");
  e_down.normalize();
  const Vec3 e_across(-e_down.y(), e_down.x(), 0.0);  // e_z x e_down

  const std::vector<std::size_t> fluid = fluid_slots(p);
  const Vec3 com = drop_centre_of_mass(p, box, fluid);
  // in-plane positions relative to the centre of mass (minimum image), heights above the surface
  std::vector<Vec3> rel(fluid.size());
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    const Vec3 d = box.displacement(p.x[fluid[k]], com);
    rel[k] = Vec3(d.x(), d.y(), p.x[fluid[k]].z() - o.wall_surface);
  }
  WallForce w;
  Vec3 c = Vec3::Zero();
  for (const Vec3& r : rel)
    if (r.z() < o.footprint_height) {
      c += Vec3(r.x(), r.y(), 0.0);
      ++w.footprint;
    }
  if (w.footprint < 4)
    throw std::invalid_argument("wall force: " + std::to_string(w.footprint) + " fluid particles within " +
                                std::to_string(o.footprint_height) +
                                " h of the wall surface: the drop has no base (at least 4 are needed)");
  c /= static_cast<double>(w.footprint);
  w.base_centre = com + c;
  w.base_centre.z() = o.wall_surface;

  const int N = o.sectors;
  const double dphi = 2.0 * std::numbers::pi / N;
  auto azimuth = [&](const Vec3& r) {  // counter-clockwise about +z from downhill, in [0, 2 pi)
    const double a = std::atan2(r.dot(e_across), r.dot(e_down));
    return a < 0.0 ? a + 2.0 * std::numbers::pi : a;
  };
  std::vector<double> R(N, -1.0);
  double ylo = 1e300, yhi = -1e300, xlo = 1e300, xhi = -1e300;
  for (const Vec3& r : rel) {
    if (r.z() >= o.footprint_height) continue;
    const Vec3 q(r.x() - c.x(), r.y() - c.y(), 0.0);
    const int k = static_cast<int>(std::floor(azimuth(q) / dphi + 0.5)) % N;
    R[k] = std::max(R[k], q.norm());
    ylo = std::min(ylo, q.dot(e_across)), yhi = std::max(yhi, q.dot(e_across));
    xlo = std::min(xlo, q.dot(e_down)), xhi = std::max(xhi, q.dot(e_down));
  }
  // sectors without footprint particles: linear between the nearest filled ones (at least one is filled)
  std::vector<double> filled = R;
  for (int k = 0; k < N; ++k) {
    if (R[k] >= 0.0) continue;
    int a = 1, b = 1;
    while (R[((k - a) % N + N) % N] < 0.0) ++a;
    while (R[(k + b) % N] < 0.0) ++b;
    const double ra = R[((k - a) % N + N) % N], rb = R[(k + b) % N];
    filled[k] = ra + (rb - ra) * a / static_cast<double>(a + b);
  }
  w.line_radius = filled;
  const double spacing = std::cbrt(o.mass / bulk_density(p, fluid));  // the fluid's mean particle spacing
  w.width = yhi - ylo + spacing;
  w.length = xhi - xlo + spacing;

  for (std::size_t k = 0; k < fluid.size(); ++k) {
    const std::size_t i = fluid[k];
    const double az = model::plate_acceleration(body, p.x[i]);
    const Vec3 f = o.mass * (a_wall[i] + Vec3(0.0, 0.0, az));
    w.backstop_normal += o.mass * az;
    add(w.total, f, e_down, e_across);
    const Vec3 q(rel[k].x() - c.x(), rel[k].y() - c.y(), 0.0);
    const double u = azimuth(q) / dphi;  // sector coordinate
    const int k0 = static_cast<int>(std::floor(u)) % N, k1 = (k0 + 1) % N;
    const double t = u - std::floor(u);
    const double line = (1.0 - t) * filled[k0] + t * filled[k1];
    const double d = std::hypot(q.norm() - line, rel[k].z());
    add(d < o.band ? w.contact_line : w.interior, f, e_down, e_across);
  }
  return w;
}

double furmidge_retention(double sigma, double width, double theta_r, double theta_a) {
  constexpr double k = 24.0 / (std::numbers::pi * std::numbers::pi * std::numbers::pi);
  const double d = std::numbers::pi / 180.0;
  return k * sigma * width * (std::cos(theta_r * d) - std::cos(theta_a * d));
}

}  // namespace pfsph
