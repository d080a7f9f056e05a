#include "core/contact_line.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/drop_shape.hpp"

namespace pfsph {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double deg(double rad) { return rad * 180.0 / kPi; }

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("local contact angles: " + what); }

/// The fluid's number density on levels z_k = z0 + k g of a grid in the drop's frame.
class DensityGrid {
 public:
  DensityGrid(std::span<const Vec3> rel, const model::QuinticKernel& W, double g, double z0, int levels)
      : g_(g), z0_(z0) {
    const double h = W.h();
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto& r : rel) {
      xlo = std::min(xlo, r[0]);
      xhi = std::max(xhi, r[0]);
      ylo = std::min(ylo, r[1]);
      yhi = std::max(yhi, r[1]);
    }
    x0_ = xlo - h - g;
    y0_ = ylo - h - g;
    nx_ = static_cast<int>(std::ceil((xhi + h + g - x0_) / g)) + 1;
    ny_ = static_cast<int>(std::ceil((yhi + h + g - y0_) / g)) + 1;
    nz_ = levels;
    n_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 0.0);
    const double h2 = h * h;
    for (const auto& r : rel) {
      const int k0 = std::max(0, static_cast<int>(std::ceil((r[2] - h - z0) / g)));
      const int k1 = std::min(nz_ - 1, static_cast<int>(std::floor((r[2] + h - z0) / g)));
      for (int k = k0; k <= k1; ++k) {
        const double dz = z0 + k * g - r[2];
        const double rz2 = h2 - dz * dz;
        if (rz2 <= 0.0) continue;
        const double ry = std::sqrt(rz2);
        const int j0 = std::max(0, static_cast<int>(std::ceil((r[1] - ry - y0_) / g)));
        const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((r[1] + ry - y0_) / g)));
        for (int j = j0; j <= j1; ++j) {
          const double dy = y0_ + j * g - r[1];
          const double rx2 = rz2 - dy * dy;
          if (rx2 <= 0.0) continue;
          const double rx = std::sqrt(rx2);
          const int i0 = std::max(0, static_cast<int>(std::ceil((r[0] - rx - x0_) / g)));
          const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((r[0] + rx - x0_) / g)));
          double* row = &n_[index(0, j, k)];
          for (int i = i0; i <= i1; ++i) {
            const double dx = x0_ + i * g - r[0];
            row[i] += W.W(std::sqrt(dx * dx + dy * dy + dz * dz));
          }
        }
      }
    }
  }
  double z(int k) const { return z0_ + k * g_; }
  int levels() const { return nz_; }
  /// Bilinear in level k; 0 outside the grid (which holds the whole support of the field).
  double at(double x, double y, int k) const {
    const double u = (x - x0_) / g_, v = (y - y0_) / g_;
    if (!(u >= 0.0 && v >= 0.0 && u < nx_ - 1 && v < ny_ - 1)) return 0.0;
    const int i = static_cast<int>(u), j = static_cast<int>(v);
    const double a = u - i, b = v - j;
    return (1 - a) * (1 - b) * n_[index(i, j, k)] + a * (1 - b) * n_[index(i + 1, j, k)] +
           (1 - a) * b * n_[index(i, j + 1, k)] + a * b * n_[index(i + 1, j + 1, k)];
  }
  /// The outermost radius along the ray c + s u (s >= 0) where the field falls through `iso`.
  std::optional<double> crossing(const Vec3& c, const Vec3& u, int k, double iso) const {
    const double step = 0.5 * g_;
    const double reach = g_ * (nx_ + ny_);
    std::optional<double> r;
    double prev = at(c[0], c[1], k);
    for (double s = step; s < reach; s += step) {
      const double f = at(c[0] + s * u[0], c[1] + s * u[1], k);
      if (prev >= iso && f < iso) r = s - step + step * (prev - iso) / (prev - f);
      prev = f;
    }
    return r;
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + static_cast<std::size_t>(j)) * nx_ + static_cast<std::size_t>(i);
  }
  double g_, z0_, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<double> n_;
};

/// The fluid's number density at any point, by the kernel sum over cells of side h.
class FluidCells {
 public:
  FluidCells(std::span<const Vec3> rel, const model::QuinticKernel& W) : rel_(rel), W_(W), h_(W.h()) {
    for (std::size_t i = 0; i < rel.size(); ++i) cells_[key(cell(rel[i]))].push_back(i);
  }
  double operator()(const Vec3& x) const {
    const auto c = cell(x);
    double s = 0.0;
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long d = -1; d <= 1; ++d) {
          const auto it = cells_.find(key({c[0] + a, c[1] + b, c[2] + d}));
          if (it == cells_.end()) continue;
          for (std::size_t j : it->second) {
            const double d2 = (rel_[j] - x).squaredNorm();
            if (d2 < h_ * h_) s += W_.W(std::sqrt(d2));
          }
        }
    return s;
  }

 private:
  std::array<long, 3> cell(const Vec3& x) const {
    return {static_cast<long>(std::floor(x[0] / h_)), static_cast<long>(std::floor(x[1] / h_)),
            static_cast<long>(std::floor(x[2] / h_))};
  }
  static std::uint64_t key(const std::array<long, 3>& c) {
    return (static_cast<std::uint64_t>(c[0] + (1 << 20)) << 42) | (static_cast<std::uint64_t>(c[1] + (1 << 20)) << 21) |
           static_cast<std::uint64_t>(c[2] + (1 << 20));
  }
  std::span<const Vec3> rel_;
  const model::QuinticKernel& W_;
  double h_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

struct Band {
  double lo, hi;
};

struct SectorFit {
  ProfileFit fit;
  std::size_t points = 0;
};

}  // namespace

double ProfileFit::r(double z) const {
  const double v = (z - mean_z) / scale;
  if (std::abs(A) < 1e-12 * std::hypot(D, E)) return mean_r - scale * (E * v + F) / D;
  const double disc = D * D - 4.0 * A * (A * v * v + E * v + F);
  if (disc < 0.0) return std::nan("");
  return mean_r + scale * (-D + branch * std::sqrt(disc)) / (2.0 * A);
}

double ProfileFit::dr_dz(double z) const {
  const double v = (z - mean_z) / scale, u = (r(z) - mean_r) / scale;
  return -(2.0 * A * v + E) / (2.0 * A * u + D);
}

ProfileFit fit_profile(std::span<const Eigen::Vector2d> rz) {
  const std::size_t n = rz.size();
  if (n < 3) fail("a profile of " + std::to_string(n) + " points, need at least 3");
  for (const auto& q : rz)
    if (!q.allFinite()) fail("a profile point is not finite");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : rz) mean += q;
  mean /= static_cast<double>(n);
  double s2 = 0.0;
  for (const auto& q : rz) s2 += (q - mean).squaredNorm();
  const double S = std::sqrt(s2 / static_cast<double>(n));
  if (!(S > 0.0)) fail("the profile's points coincide");
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  double vmin = 1e300;
  for (const auto& q : rz) {
    const Eigen::Vector2d w = (q - mean) / S;
    const Eigen::Vector4d row(w.squaredNorm(), w[0], w[1], 1.0);
    M += row * row.transpose();
    vmin = std::min(vmin, w[1]);
  }
  M /= static_cast<double>(n);
  // Pratt: M p = eta B p, B the constraint D^2 + E^2 - 4AF; the smallest eta >= 0 minimises p^T M p
  Eigen::Matrix4d Binv = Eigen::Matrix4d::Zero();
  Binv(0, 3) = Binv(3, 0) = -0.5;
  Binv(1, 1) = Binv(2, 2) = 1.0;
  Eigen::EigenSolver<Eigen::Matrix4d> es(Binv * M);
  if (es.info() != Eigen::Success) fail("the profile fit did not converge");
  int best = -1;
  double eta = 1e300;
  const double floor = -1e-10 * M.trace();
  for (int i = 0; i < 4; ++i) {
    const auto e = es.eigenvalues()[i];
    if (std::abs(e.imag()) > 1e-9 * (1.0 + std::abs(e.real())) || e.real() < floor) continue;
    const Eigen::Vector4d p = es.eigenvectors().col(i).real();
    if (p[1] * p[1] + p[2] * p[2] - 4.0 * p[0] * p[3] <= 0.0) continue;  // not a real circle or line
    if (e.real() < eta) {
      eta = e.real();
      best = i;
    }
  }
  if (best < 0) fail("the profile's points are degenerate");
  const Eigen::Vector4d p = es.eigenvectors().col(best).real();
  ProfileFit out;
  out.A = p[0];
  out.D = p[1];
  out.E = p[2];
  out.F = p[3];
  out.mean_r = mean[0];
  out.mean_z = mean[1];
  out.scale = S;
  // the branch of the circle (r on its outer or inner side) that the lowest points are on
  double uref = 0.0;
  int nref = 0;
  for (const auto& q : rz) {
    const Eigen::Vector2d w = (q - mean) / S;
    if (w[1] < vmin + 1e-9) {
      uref += w[0];
      ++nref;
    }
  }
  uref /= nref;
  if (std::abs(out.A) >= 1e-12 * std::hypot(out.D, out.E))
    out.branch = 2.0 * out.A * uref + out.D >= 0.0 ? 1.0 : -1.0;  // u = (-D + branch sqrt(disc)) / 2A
  out.radius = out.r(0.0);
  if (!std::isfinite(out.radius))
    fail("the circle fitted to the profile does not reach the wall (its centre is " +
         num(std::abs(out.mean_z + S * (-out.E / (2.0 * out.A)))) + " h from it, radius " +
         num(S / std::abs(2.0 * out.A) * std::sqrt(out.D * out.D + out.E * out.E - 4.0 * out.A * out.F)) + " h)");
  out.slope = out.dr_dz(0.0);
  double ss = 0.0;
  for (const auto& q : rz) {
    const Eigen::Vector2d w = (q - mean) / S;
    const double G = out.A * w.squaredNorm() + out.D * w[0] + out.E * w[1] + out.F;
    const double grad = std::hypot(2.0 * out.A * w[0] + out.D, 2.0 * out.A * w[1] + out.E);
    const double d = G / grad * S;
    ss += d * d;
  }
  out.rms = std::sqrt(ss / static_cast<double>(n));
  return out;
}

LocalAngles local_contact_angles(const ParticleSet& p, const model::Box& box, double mass, const LocalAngleOptions& o) {
  const int N = o.sectors, m = o.rays_per_sector;
  const double g = o.grid;
  if (N < 4 || N % 2) fail("sectors must be even and at least 4, not " + std::to_string(N));
  if (m < 1) fail("rays per sector must be at least 1, not " + std::to_string(m));
  if (o.lattice_order < 0) fail("lattice order must not be negative");
  if (2 * o.harmonics + 1 >= N * m)
    fail("azimuthal order " + std::to_string(o.harmonics) + " needs more than " + std::to_string(2 * o.harmonics + 1) +
         " rays (sectors x rays per sector)");
  if (!(o.h > 0.0)) fail("h must be positive");
  if (!(g > 0.0 && g <= 0.5 * o.h)) fail("grid spacing " + num(g) + " must be in (0, h/2]");
  if (!(o.iso_fraction > 0.0 && o.iso_fraction < 1.0))
    fail("iso fraction " + num(o.iso_fraction) + " must be in (0, 1)");
  if (!(o.band_lo >= 0.0 && o.band_hi - o.band_lo >= 2.0 * g - 1e-12))
    fail("band [" + num(o.band_lo) + ", " + num(o.band_hi) +
         "] must start at or above the wall and span at least 3 grid levels");
  if (!(o.band_shift >= 0.0)) fail("band shift must not be negative");
  if (!(mass > 0.0)) fail("particle mass must be positive");
  const Vec3 d0 = Vec3(o.downhill[0], o.downhill[1], 0.0);
  if (!(d0.norm() > 0.0)) fail("downhill must have a component in the wall plane");
  const Vec3 ex = d0.normalized(), ey = Vec3::UnitZ().cross(ex);

  LocalAngles out;
  const std::vector<std::size_t> fluid = fluid_slots(p);
  out.fluid = fluid.size();
  if (fluid.size() < 50) fail("only " + std::to_string(fluid.size()) + " fluid particles, need at least 50");
  out.com = drop_centre_of_mass(p, box, fluid);
  out.rho_bulk = o.rho_bulk > 0.0 ? o.rho_bulk : bulk_density(p, fluid);
  if (!(out.rho_bulk > 0.0))
    fail("the bulk density is " + num(out.rho_bulk) + " (a state without densities? give rho_bulk)");
  out.iso_level = o.iso_fraction * out.rho_bulk / mass;
  const model::QuinticKernel W(o.kernel, o.h);

  // positions in the drop's frame: x, y from the centre of mass (minimum image), z above the wall
  std::vector<Vec3> rel;
  rel.reserve(fluid.size());
  Vec3 base = Vec3::Zero();
  std::size_t nbase = 0;
  for (auto i : fluid) {
    Vec3 r = box.displacement(p.x[i], out.com);
    r[2] = p.x[i][2] - o.wall_surface;
    rel.push_back(r);
    if (r[2] < o.band_lo) {
      base += r;
      ++nbase;
    }
  }
  Vec3 c = nbase ? Vec3(base[0] / nbase, base[1] / nbase, 0.0) : Vec3::Zero();

  // the drop's top above c: the iso-surface on the vertical, by direct sums
  // the field's particles: the fluid, and with `mirror` its images in the wall plane (those within h of it)
  std::vector<Vec3> field = rel;
  if (o.mirror)
    for (const auto& r : rel)
      if (r[2] < o.h) field.emplace_back(r[0], r[1], -r[2]);
  const FluidCells density(field, W);
  {
    double zmax = -1e300;
    for (const auto& r : rel) zmax = std::max(zmax, r[2]);
    double prev = density(Vec3(c[0], c[1], o.band_lo));
    if (prev < out.iso_level)
      fail("the band [" + num(o.band_lo) + ", " + num(o.band_hi) + "] h is above the drop's top: no liquid at " +
           num(o.band_lo) + " h above the wall on the vertical through the base centre");
    out.top = zmax + o.h;
    for (double z = o.band_lo + 0.5 * g; z < zmax + o.h; z += 0.5 * g) {
      const double f = density(Vec3(c[0], c[1], z));
      if (f < out.iso_level) {
        out.top = z - 0.5 * g + 0.5 * g * (prev - out.iso_level) / (prev - f);
        break;
      }
      prev = f;
    }
  }
  if (o.band_hi > out.top)
    fail("the band [" + num(o.band_lo) + ", " + num(o.band_hi) + "] h reaches above the drop's top, " + num(out.top) +
         " h above the wall (iso-surface on the vertical through the base centre): lower band_hi");

  std::vector<Band> bands{{o.band_lo, o.band_hi}};
  if (o.band_shift > 0.0) {
    if (o.band_hi - o.band_shift - o.band_lo >= 2.0 * g - 1e-12) bands.push_back({o.band_lo, o.band_hi - o.band_shift});
    if (o.band_hi + o.band_shift <= out.top) bands.push_back({o.band_lo + o.band_shift, o.band_hi + o.band_shift});
  }
  // the shape band's top: shape_hi, or (0) half an h above the band's, neither above the drop's top nor below band_hi
  const double shape_hi = std::max(o.band_hi, std::min(o.shape_hi > 0.0 ? o.shape_hi : o.band_hi + 0.5 * o.h, out.top));
  double zhi = o.harmonics < 0 ? 0.0 : shape_hi;
  for (const auto& b : bands) zhi = std::max(zhi, b.hi);
  const int levels = static_cast<int>(std::floor((zhi - o.band_lo) / g + 1e-9)) + 1;
  const DensityGrid grid(field, W, g, o.band_lo, levels);

  const double dphi = 2.0 * kPi / N;
  auto direction = [&](double phi) { return Vec3(std::cos(phi) * ex + std::sin(phi) * ey); };
  // The crossing radii of Q = N m rays, equally spaced (ray q at phi_q = (q - (m - 1)/2) dphi / m, so the
  // m rays of sector k are spread over it), at every level from the band's bottom to the top of the shape
  // band. At each level their azimuthal Fourier series, orders 0..M without the multiples of lattice_order
  // (the lattice's own anisotropy). The mean profile r0(z) (order 0) is fitted by a circle c(z) over the
  // shape band [lo, shape_hi]; each sector's profile y_k(z) = r0(z) + (its orders >= 1 at phi_k) by
  // y_k = a + b z + (1 + gamma) c(z) over the band [lo, hi]. With M < 0, each sector's own rays, pooled, are
  // fitted by a circle over the band instead.
  const int Q = N * m, M = o.harmonics;
  auto kept = [&](int n) { return n <= M && (o.lattice_order <= 0 || n == 0 || n % o.lattice_order != 0); };
  auto fit_sectors = [&](const Band& b, const Vec3& centre) {
    std::vector<std::vector<Eigen::Vector2d>> pts(static_cast<std::size_t>(N));
    std::vector<Eigen::Vector2d> mean_pts;
    std::vector<double> r(static_cast<std::size_t>(Q));
    const double top = M < 0 ? b.hi : std::max(b.hi, shape_hi);
    for (int l = 0; l < grid.levels(); ++l) {
      const double z = grid.z(l);
      if (z < b.lo - 1e-9 || z > top + 1e-9) continue;
      const bool in_band = z <= b.hi + 1e-9;
      for (int q = 0; q < Q; ++q) {
        const double phi = (q - 0.5 * (m - 1)) * dphi / m;
        const Vec3 u = direction(phi);
        auto x = grid.crossing(centre, u, l, out.iso_level);
        if (x && o.refine) {  // bisection on the exact sum about the grid's estimate
          double a = std::max(0.0, *x - g), bb = *x + g;
          const Vec3 c0(centre[0], centre[1], z);
          if (density(c0 + a * u) >= out.iso_level && density(c0 + bb * u) < out.iso_level) {
            for (int it = 0; it < 30; ++it) {
              const double mid = 0.5 * (a + bb);
              (density(c0 + mid * u) >= out.iso_level ? a : bb) = mid;
            }
            x = 0.5 * (a + bb);
          }
        }
        if (!x)
          fail("no interface crossing in sector " + std::to_string(((q + m / 2) / m) % N) + " (phi " + num(deg(phi)) +
               " degrees) at " + num(z) + " h above the wall");
        r[static_cast<std::size_t>(q)] = *x;
      }
      if (M < 0) {
        for (int q = 0; q < Q; ++q)
          pts[static_cast<std::size_t>(q / m)].emplace_back(r[static_cast<std::size_t>(q)], z);
        continue;
      }
      std::vector<double> ca(static_cast<std::size_t>(M + 1), 0.0), sa(static_cast<std::size_t>(M + 1), 0.0);
      for (int q = 0; q < Q; ++q) {
        const double phi = (q - 0.5 * (m - 1)) * dphi / m;
        for (int n = 0; n <= M; ++n) {
          ca[static_cast<std::size_t>(n)] += r[static_cast<std::size_t>(q)] * std::cos(n * phi);
          sa[static_cast<std::size_t>(n)] += r[static_cast<std::size_t>(q)] * std::sin(n * phi);
        }
      }
      mean_pts.emplace_back(ca[0] / Q, z);
      if (!in_band) continue;
      for (int k = 0; k < N; ++k) {
        double v = 0.0;
        for (int n = 1; n <= M; ++n)
          if (kept(n))
            v += 2.0 / Q *
                 (ca[static_cast<std::size_t>(n)] * std::cos(n * k * dphi) +
                  sa[static_cast<std::size_t>(n)] * std::sin(n * k * dphi));
        pts[static_cast<std::size_t>(k)].emplace_back(v, z);
      }
    }
    auto where = [&](int k) {
      return "sector " + std::to_string(k) + " (phi " + num(deg(k * dphi)) + " degrees), band [" + num(b.lo) + ", " +
             num(b.hi) + "]: ";
    };
    std::vector<SectorFit> fits(static_cast<std::size_t>(N));
    if (M < 0) {
      for (int k = 0; k < N; ++k) {
        try {
          fits[static_cast<std::size_t>(k)].fit = fit_profile(pts[static_cast<std::size_t>(k)]);
        } catch (const std::invalid_argument& e) {
          fail(where(k) + e.what());
        }
        fits[static_cast<std::size_t>(k)].points = pts[static_cast<std::size_t>(k)].size();
      }
      return fits;
    }
    ProfileFit shape;
    try {
      shape = fit_profile(mean_pts);
    } catch (const std::invalid_argument& e) {
      fail("the mean profile over [" + num(b.lo) + ", " + num(top) + "] h: " + e.what());
    }
    for (int k = 0; k < N; ++k) {
      const auto& pk = pts[static_cast<std::size_t>(k)];
      const auto n = static_cast<Eigen::Index>(pk.size());
      Eigen::MatrixXd X(n, 3);
      Eigen::VectorXd y(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double z = pk[static_cast<std::size_t>(i)][1], cz = shape.r(z);
        if (!std::isfinite(cz)) fail(where(k) + "the mean profile's circle does not reach " + num(z) + " h");
        X.row(i) << 1.0, z, cz;
        y[i] = pk[static_cast<std::size_t>(i)][0];
      }
      // the deviation d_k(z) (file comment, step 3): scaled, gamma c(z) + b z; line, a + b z; line_curvature,
      // a + b z + gamma c(z) (a line when c(z) is straight over the band: rank 2)
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      if (o.deviation == Deviation::scaled) {
        const Eigen::Vector2d w2 = X.rightCols(2).colPivHouseholderQr().solve(y);
        w << 0.0, w2[0], w2[1];
      } else {
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
        qr.setThreshold(1e-9);
        if (qr.rank() == 3 && o.deviation == Deviation::line_curvature) {
          w = qr.solve(y);
        } else {
          const Eigen::Vector2d w2 = X.leftCols(2).colPivHouseholderQr().solve(y);
          w << w2[0], w2[1], 0.0;
        }
      }
      auto& f = fits[static_cast<std::size_t>(k)];
      f.fit = shape;
      f.fit.radius = w[0] + (1.0 + w[2]) * shape.radius;
      f.fit.slope = w[1] + (1.0 + w[2]) * shape.slope;  // the mean's circle plus the sector's deviation
      f.fit.rms = std::sqrt((X * w - y).squaredNorm() / static_cast<double>(n));
      f.points = pk.size();
    }
    return fits;
  };
  // the base centre: the mean of the contact points, three passes
  for (int pass = 0; pass < 3; ++pass) {
    const auto fits = fit_sectors(bands.front(), c);
    Vec3 s = Vec3::Zero();
    for (int k = 0; k < N; ++k) s += fits[static_cast<std::size_t>(k)].fit.radius * direction(k * dphi);
    c += s / N;
  }
  auto angles = [&](const std::vector<SectorFit>& fits) {
    std::vector<double> th(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) {
      const auto& f = fits[static_cast<std::size_t>(k)].fit;
      const double Rp = (fits[static_cast<std::size_t>((k + 1) % N)].fit.radius -
                         fits[static_cast<std::size_t>((k + N - 1) % N)].fit.radius) /
                        (2.0 * dphi);
      const double q = Rp / f.radius;
      th[static_cast<std::size_t>(k)] =
          deg(std::acos(std::clamp(-f.slope / std::sqrt(1.0 + q * q + f.slope * f.slope), -1.0, 1.0)));
    }
    return th;
  };
  struct Summary {
    double max, min, front, rear;
    int kmax, kmin;
  };
  auto summarise = [&](const std::vector<double>& th) {
    Summary s{};
    s.kmax = static_cast<int>(std::max_element(th.begin(), th.end()) - th.begin());
    s.kmin = static_cast<int>(std::min_element(th.begin(), th.end()) - th.begin());
    s.max = th[static_cast<std::size_t>(s.kmax)];
    s.min = th[static_cast<std::size_t>(s.kmin)];
    s.front = th.front();
    s.rear = th[static_cast<std::size_t>(N / 2)];
    return s;
  };
  const auto main_fits = fit_sectors(bands.front(), c);
  const auto main_th = angles(main_fits);
  const Summary sm = summarise(main_th);
  out.sectors.resize(static_cast<std::size_t>(N));
  for (int k = 0; k < N; ++k) {
    auto& s = out.sectors[static_cast<std::size_t>(k)];
    const auto& f = main_fits[static_cast<std::size_t>(k)];
    s.phi = deg(k * dphi);
    s.theta = main_th[static_cast<std::size_t>(k)];
    s.radius = f.fit.radius;
    s.slope = f.fit.slope;
    s.rms = f.fit.rms;
    s.points = f.points;
  }
  out.theta_max = sm.max;
  out.theta_min = sm.min;
  out.phi_max = deg(sm.kmax * dphi);
  out.phi_min = deg(sm.kmin * dphi);
  out.theta_front = sm.front;
  out.theta_rear = sm.rear;
  for (std::size_t b = 1; b < bands.size(); ++b) {
    const auto th = angles(fit_sectors(bands[b], c));
    const Summary s = summarise(th);
    for (int k = 0; k < N; ++k) {
      auto& sec = out.sectors[static_cast<std::size_t>(k)];
      sec.spread = std::max(sec.spread, std::abs(th[static_cast<std::size_t>(k)] - sec.theta));
    }
    out.spread_max = std::max(out.spread_max, std::abs(s.max - sm.max));
    out.spread_min = std::max(out.spread_min, std::abs(s.min - sm.min));
    out.spread_front = std::max(out.spread_front, std::abs(s.front - sm.front));
    out.spread_rear = std::max(out.spread_rear, std::abs(s.rear - sm.rear));
  }
  out.bands = static_cast<int>(bands.size());
  // the base centre back in the box's coordinates
  const Vec3 cb = out.com + c[0] * Vec3::UnitX() + c[1] * Vec3::UnitY();
  out.base_centre = Vec3(cb[0], cb[1], o.wall_surface);
  return out;
}

}  // namespace pfsph
