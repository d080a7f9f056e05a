#include "core/drop_shape.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pfsph {

namespace {
constexpr double deg(double rad) { return rad * 180.0 / std::numbers::pi; }
}  // namespace

Sphere fit_sphere(std::span<const Vec3> pts) {
  if (pts.size() < 4)
    throw std::invalid_argument("sphere fit: " + std::to_string(pts.size()) + " points, need at least 4");
  // |x|^2 = 2 c.x + k, k = R^2 - |c|^2: linear least squares in (c, k). Centred first for conditioning.
  Vec3 mean = Vec3::Zero();
  for (const auto& x : pts) mean += x;
  mean /= static_cast<double>(pts.size());
  Eigen::MatrixXd A(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 x = pts[i] - mean;
    A.row(static_cast<Eigen::Index>(i)) << 2.0 * x[0], 2.0 * x[1], 2.0 * x[2], 1.0;
    b[static_cast<Eigen::Index>(i)] = x.squaredNorm();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 4) throw std::invalid_argument("sphere fit: the points are degenerate (coplanar or collinear)");
  const Eigen::Vector4d s = qr.solve(b);
  Sphere out;
  const Vec3 c(s[0], s[1], s[2]);
  const double r2 = s[3] + c.squaredNorm();
  if (!(r2 > 0.0)) throw std::invalid_argument("sphere fit: no real sphere fits the points");
  out.centre = c + mean;
  out.radius = std::sqrt(r2);
  double ss = 0.0;
  for (const auto& x : pts) {
    const double d = (x - out.centre).norm() - out.radius;
    ss += d * d;
  }
  out.rms = std::sqrt(ss / static_cast<double>(pts.size()));
  return out;
}

double cap_angle(double H, double V) {
  if (!(H > 0.0)) throw std::invalid_argument("cap angle: height must be positive");
  const double a2 = (6.0 * V / (std::numbers::pi * H) - H * H) / 3.0;
  if (!(a2 > 0.0))
    throw std::invalid_argument("cap angle: volume " + std::to_string(V) + " too small for height " +
                                std::to_string(H));
  return deg(2.0 * std::atan(H / std::sqrt(a2)));
}

std::vector<std::size_t> fluid_slots(const ParticleSet& p) {
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) fluid.push_back(i);
  return fluid;
}

Vec3 drop_centre_of_mass(const ParticleSet& p, const model::Box& box, std::span<const std::size_t> fluid) {
  if (fluid.empty()) throw std::invalid_argument("drop centre of mass: no fluid particles");
  const Vec3 ref = p.x[fluid.front()];
  Vec3 s = Vec3::Zero();
  for (auto i : fluid) s += box.displacement(p.x[i], ref);
  return ref + s / static_cast<double>(fluid.size());
}

double bulk_density(const ParticleSet& p, std::span<const std::size_t> fluid) {
  if (fluid.empty()) throw std::invalid_argument("bulk density: no fluid particles");
  std::vector<double> rho;
  rho.reserve(fluid.size());
  for (auto i : fluid) rho.push_back(p.rho[i]);
  auto k = rho.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(rho.size() - 1));
  std::nth_element(rho.begin(), k, rho.end());
  return *k;
}

DropShape sessile_drop_shape(const ParticleSet& p, const model::Box& box, double mass, const ContactAngleOptions& o) {
  DropShape d;
  const std::vector<std::size_t> fluid = fluid_slots(p);
  if (fluid.size() < 4) throw std::invalid_argument("drop shape: fewer than 4 fluid particles");
  d.com = drop_centre_of_mass(p, box, fluid);
  d.rho_bulk = o.rho_bulk > 0.0 ? o.rho_bulk : bulk_density(p, fluid);
  const double cut = o.density_fraction * d.rho_bulk;
  const Vec3 dir = Vec3(o.downhill[0], o.downhill[1], 0.0).normalized();
  double zmax = -1e300;
  std::vector<Vec3> rel;
  rel.reserve(fluid.size());
  for (auto i : fluid) {
    Vec3 r = box.displacement(p.x[i], d.com);
    r[2] = p.x[i][2] - o.wall_surface;  // heights from the wall surface
    zmax = std::max(zmax, r[2]);
    rel.push_back(r);
  }
  d.volume = static_cast<double>(fluid.size()) * mass / d.rho_bulk;
  d.height = zmax + 0.5 * std::cbrt(mass / d.rho_bulk);
  // front and rear split at the middle of the wetted base along the plane of motion (the fluid
  // below the margin), which a sliding drop's centre of mass (shifted towards its bulkier side) is not
  double lo = 1e300, hi = -1e300;
  for (const auto& r : rel)
    if (r[2] < o.margin) {
      lo = std::min(lo, r.dot(dir));
      hi = std::max(hi, r.dot(dir));
    }
  const double split = lo <= hi ? 0.5 * (lo + hi) : 0.0;
  std::vector<Vec3> pts;
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    const Vec3& r = rel[k];
    if (p.rho[fluid[k]] >= cut || r[2] <= o.margin) continue;
    const double along = r.dot(dir) - split;
    if ((o.part == DropPart::front && along < 0.0) || (o.part == DropPart::rear && along > 0.0)) continue;
    pts.push_back(r);
  }
  d.surface_points = pts.size();
  if (pts.size() < 4)
    throw std::invalid_argument("drop shape: only " + std::to_string(pts.size()) + " surface points above the margin");
  d.sphere = fit_sphere(pts);
  const double c = std::clamp(-d.sphere.centre[2] / d.sphere.radius, -1.0, 1.0);
  d.theta_fit = deg(std::acos(c));
  try {
    d.theta_cap = cap_angle(d.height, d.volume);
  } catch (const std::invalid_argument&) {
    d.theta_cap = std::nan("");  // taller than a cap of its volume (V <= pi H^3 / 6): no cap angle
  }
  return d;
}

double slab_tension(const ParticleSet& p, std::span<const Vec3> virial, double mass, double area) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    const Vec3& v = p.v[i];
    s += mass * (v[2] * v[2] - 0.5 * (v[0] * v[0] + v[1] * v[1]));
    s += 0.5 * (virial[i][2] - 0.5 * (virial[i][0] + virial[i][1]));
  }
  return s / (2.0 * area);
}

SlabStress slab_stress(const ParticleSet& p, std::span<const Vec3> virial, double mass, double area) {
  double zlo = 1e300, zhi = -1e300;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      zlo = std::min(zlo, p.x[i][2]);
      zhi = std::max(zhi, p.x[i][2]);
      ++n;
    }
  const double mid = 0.5 * (zlo + zhi), quarter = 0.25 * (zhi - zlo);
  double all = 0.0, bulk = 0.0;
  std::size_t nb = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    const Vec3& v = p.v[i];
    const double d = mass * (v[2] * v[2] - 0.5 * (v[0] * v[0] + v[1] * v[1])) +
                     0.5 * (virial[i][2] - 0.5 * (virial[i][0] + virial[i][1]));
    all += d;
    if (std::abs(p.x[i][2] - mid) < quarter) {
      bulk += d;
      ++nb;
    }
  }
  SlabStress s;
  s.raw = all / (2.0 * area);
  if (nb == 0) throw std::invalid_argument("slab stress: no particles in the bulk region");
  s.corrected = (all - static_cast<double>(n) / static_cast<double>(nb) * bulk) / (2.0 * area);
  s.bulk_anisotropy = bulk / (area * 2.0 * quarter);
  return s;
}

std::vector<Vec3> unwrapped_positions(const ParticleSet& p, const model::Box& box) {
  std::vector<Vec3> u(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) u[i] = box.unwrapped(p.x[i], p.image[i]);
  return u;
}

double mean_square_displacement(const ParticleSet& p, const model::Box& box, std::span<const Vec3> x0) {
  if (x0.size() != p.size()) throw std::invalid_argument("MSD: reference positions do not match the particles");
  Vec3 drift = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    drift += box.unwrapped(p.x[i], p.image[i]) - x0[i];
    ++n;
  }
  if (n == 0) return 0.0;
  drift /= static_cast<double>(n);
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) s += (box.unwrapped(p.x[i], p.image[i]) - x0[i] - drift).squaredNorm();
  return s / static_cast<double>(n);
}

}  // namespace pfsph
