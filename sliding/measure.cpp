#include "sliding/measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pfsph::sliding {

double periodic_mean(const std::vector<double>& x, double lo, double L, bool periodic) {
  if (x.empty()) throw std::invalid_argument("periodic_mean: no values");
  if (!periodic) {
    double s = 0.0;
    for (double v : x) s += v;
    return s / static_cast<double>(x.size());
  }
  // circular mean as a first guess, then the plain mean of the minimum images about it
  double c = 0.0, s = 0.0;
  for (double v : x) {
    const double a = 2.0 * std::numbers::pi * (v - lo) / L;
    c += std::cos(a);
    s += std::sin(a);
  }
  const double guess = lo + L * std::atan2(s, c) / (2.0 * std::numbers::pi);
  double m = 0.0;
  for (double v : x) m += (v - guess) - L * std::round((v - guess) / L);
  return guess + m / static_cast<double>(x.size());
}

BodySample measure_body(const ParticleSet& p, const Geometry& g, double& ref) {
  const double cut = g.body_height();
  BodySample b;
  double sum = 0.0, lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i) || p.x[i][2] <= cut) continue;
    const double d = g.box.displacement(p.x[i], Vec3(ref, p.x[i][1], p.x[i][2]))[0];
    sum += d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    ++b.count;
  }
  if (b.count == 0)
    throw std::runtime_error("sliding drop: no fluid above the body height " + std::to_string(cut) +
                             " h (the drop has spread into a film or left the plate)");
  b.com = ref + sum / static_cast<double>(b.count);
  b.front = ref + hi;
  b.rear = ref + lo;
  ref = b.com;
  return b;
}

std::pair<double, double> line_fit(const double* x, const double* y, std::size_t n) {
  if (n < 2) throw std::invalid_argument("line_fit: needs at least 2 points");
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("line_fit: the abscissae are all equal");
  const double b = sxy / sxx;
  return {my - b * mx, b};
}

namespace {

/// Standard error of the slope of a straight-line fit (residual variance over sum (x - mean)^2).
double slope_error(const double* x, const double* y, std::size_t n) {
  const auto [a, b] = line_fit(x, y, n);
  double mx = 0.0, rss = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (a + b * x[i]);
    rss += r * r;
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return n > 2 ? std::sqrt(rss / static_cast<double>(n - 2) / sxx) : 0.0;
}

struct Quadratic {
  double c = 0.0, u_c = 0.0;  ///< x = a + b s + c s^2: the curvature and its error (residual variance)
};

/// Least squares of x = a + b s + c s^2 over s = t - t0 (normal equations on centred, scaled s).
Quadratic quadratic_fit(const double* t, const double* x, std::size_t n) {
  const double t0 = t[0], T = t[n - 1] - t[0];
  // orthogonal-ish basis: u = 2 (s/T) - 1 in [-1, 1]
  double S[5] = {0, 0, 0, 0, 0}, R[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double u = 2.0 * (t[i] - t0) / T - 1.0;
    double p = 1.0;
    for (int k = 0; k < 5; ++k) {
      S[k] += p;
      if (k < 3) R[k] += p * x[i];
      p *= u;
    }
  }
  // solve the 3x3 system [S0 S1 S2; S1 S2 S3; S2 S3 S4] q = R by Cramer's rule
  const double A[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
  auto det3 = [](const double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double D = det3(A);
  double q[3];
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) M[r][s] = s == k ? R[r] : A[r][s];
    q[k] = det3(M) / D;
  }
  double rss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = 2.0 * (t[i] - t0) / T - 1.0;
    const double r = x[i] - (q[0] + q[1] * u + q[2] * u * u);
    rss += r * r;
  }
  // variance of q2: sigma^2 (A^-1)_22 = sigma^2 (S0 S2 - S1^2) / D
  const double var = n > 3 ? rss / static_cast<double>(n - 3) : 0.0;
  const double v22 = var * (S[0] * S[2] - S[1] * S[1]) / D;
  Quadratic out;
  const double k = 2.0 / T;  // du/ds
  out.c = q[2] * k * k;
  out.u_c = std::sqrt(std::max(v22, 0.0)) * k * k;
  return out;
}

}  // namespace

SteadyFit fit_steady(const std::vector<double>& t, const std::vector<double>& front, const std::vector<double>& com,
                     const SteadyOptions& o) {
  if (t.size() != front.size() || t.size() != com.size())
    throw std::invalid_argument("fit_steady: t, front and com must have the same length");
  SteadyFit f;
  const std::size_t n = t.size();
  f.samples = n;
  if (n < o.min_samples) {
    f.verdict = "too short";
    return f;
  }
  f.t_start = t.front();
  f.t_end = t.back();
  const std::size_t ne = std::max<std::size_t>(5, static_cast<std::size_t>(o.early_fraction * static_cast<double>(n)));
  f.v_early = line_fit(t.data(), com.data(), std::min(ne, n)).second;
  if (std::abs(com.back() - com[n / 2]) < o.pinned_travel) {
    f.pinned = true;
    f.verdict = "pinned";
    f.v = line_fit(t.data(), front.data(), n).second;
    f.v_com = line_fit(t.data(), com.data(), n).second;
    return f;
  }
  const std::size_t min_len =
      std::max(o.min_samples, static_cast<std::size_t>(std::ceil(o.min_fraction * static_cast<double>(n))));
  std::size_t chosen = n;  // none yet
  for (int g = 0; g < 20; ++g) {
    const std::size_t k = static_cast<std::size_t>(g) * n / 20;
    if (n - k < min_len) break;
    const std::size_t m = n - k;
    const Quadratic q = quadratic_fit(t.data() + k, com.data() + k, m);
    const double T = t[n - 1] - t[k];
    const double vmean = line_fit(t.data() + k, com.data() + k, m).second;
    const double dv = std::abs(2.0 * q.c * T), u_dv = 2.0 * q.u_c * T;
    f.change = vmean != 0.0 ? dv / std::abs(vmean) : INFINITY;
    // and the shape steady too: the front keeps pace with the centre (a released drop first leans)
    const double vf = line_fit(t.data() + k, front.data() + k, m).second;
    const double lean = std::abs(vf - vmean) + 2.0 * slope_error(t.data() + k, front.data() + k, m);
    if (dv + 2.0 * u_dv <= o.tolerance * std::abs(vmean) && lean <= o.tolerance * std::abs(vmean) && vmean > 0.0) {
      chosen = k;
      break;
    }
  }
  const bool found = chosen != n;
  const std::size_t last = found ? chosen : n - min_len;  // none: the last part, reported anyway
  const std::size_t m = n - last;
  chosen = last;
  f.t_start = t[chosen];
  f.v = line_fit(t.data() + chosen, front.data() + chosen, m).second;
  f.v_com = line_fit(t.data() + chosen, com.data() + chosen, m).second;
  double bs[4], mean = 0.0;
  for (int b = 0; b < 4; ++b) {
    const std::size_t s = chosen + static_cast<std::size_t>(b) * m / 4,
                      e = chosen + static_cast<std::size_t>(b + 1) * m / 4;
    bs[b] = line_fit(t.data() + s, front.data() + s, e - s).second;
    mean += bs[b] / 4.0;
  }
  double var = 0.0;
  for (double b : bs) var += (b - mean) * (b - mean) / 3.0;
  f.u_v = std::hypot(std::sqrt(var / 4.0), 0.5 * (f.v - f.v_com));
  f.steady = found;
  f.verdict = found ? "steady" : f.v > 0.0 ? "accelerating" : "not sliding";
  return f;
}

const char* to_string(ShapeClass c) {
  switch (c) {
    case ShapeClass::rounded:
      return "rounded";
    case ShapeClass::cornered:
      return "cornered";
    case ShapeClass::rivulet:
      return "rivulet";
  }
  return "?";
}

std::size_t body_count(const ParticleSet& p, const Geometry& g) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += p.is_fluid(i) && p.x[i][2] > g.body_height();
  return n;
}

Footprint analyse_footprint(const ParticleSet& p, const Geometry& g) {
  Footprint f;
  const Vec3 L = g.box.length();
  const double cut = g.body_height();
  std::vector<std::size_t> fluid, body;
  std::vector<double> bx, by, brho;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    fluid.push_back(i);
    if (p.x[i][2] > cut) {
      body.push_back(i);
      bx.push_back(p.x[i][0]);
      by.push_back(p.x[i][1]);
      if (i < p.rho.size()) brho.push_back(p.rho[i]);
    }
  }
  f.fluid = fluid.size();
  f.body = body.size();
  if (body.size() < kMinBody)
    throw std::runtime_error("sliding drop: " + std::to_string(body.size()) +
                             " fluid particles above the body height " + std::to_string(cut) +
                             " h; there is no drop left to measure");
  f.com_x = periodic_mean(bx, g.box.lo[0], L[0], g.box.periodic[0]);
  f.com_y = periodic_mean(by, g.box.lo[1], L[1], g.box.periodic[1]);
  if (!brho.empty()) {
    std::nth_element(brho.begin(), brho.begin() + static_cast<long>(brho.size() / 2), brho.end());
    f.rho_bulk = brho[brho.size() / 2];
  }
  if (!(f.rho_bulk > 0.0)) throw std::runtime_error("sliding drop: the body has no density (forces not computed)");

  // offsets of every fluid particle from the body's centre
  std::vector<double> dx(fluid.size()), dy(fluid.size());
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    const Vec3& x = p.x[fluid[k]];
    const Vec3 d = g.box.displacement(x, Vec3(f.com_x, f.com_y, x[2]));
    dx[k] = d[0];
    dy[k] = d[1];
  }
  f.part.assign(fluid.size(), 0);
  std::vector<std::size_t> bk;  // body entries among fluid
  for (std::size_t k = 0; k < fluid.size(); ++k)
    if (p.x[fluid[k]][2] > cut) {
      f.part[k] = 2;
      bk.push_back(k);
    }
  if (g.film <= 0.0) {
    const double r2 = g.rim * g.rim;
    for (std::size_t k = 0; k < fluid.size(); ++k) {
      if (f.part[k] == 2) continue;
      for (std::size_t b : bk) {
        const double ex = dx[k] - dx[b], ey = dy[k] - dy[b];
        if (ex * ex + ey * ey < r2) {
          f.part[k] = 1;
          break;
        }
      }
    }
  }
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    if (f.part[k] == 0) {
      ++f.left;
      continue;
    }
    ++f.drop;
    xmin = std::min(xmin, dx[k]);
    xmax = std::max(xmax, dx[k]);
    ymin = std::min(ymin, dy[k]);
    ymax = std::max(ymax, dy[k]);
  }
  f.length = xmax - xmin;
  f.width = ymax - ymin;
  f.spans_cell = (g.box.periodic[0] && f.length >= L[0] - 0.5) || (g.box.periodic[1] && f.width >= L[1] - 0.5);
  f.aspect = f.width > 0.0 ? f.length / f.width : INFINITY;
  // widths in 0.5 h slabs from the rear
  const double slab = 0.5;
  const std::size_t ns = static_cast<std::size_t>(std::floor(f.length / slab)) + 1;
  std::vector<double> lo(ns, 1e300), hi(ns, -1e300);
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    if (f.part[k] == 0) continue;
    const std::size_t s = std::min(ns - 1, static_cast<std::size_t>((dx[k] - xmin) / slab));
    lo[s] = std::min(lo[s], dy[k]);
    hi[s] = std::max(hi[s], dy[k]);
  }
  double wmax = 0.0;
  std::size_t smax = 0;
  for (std::size_t s = 0; s < ns; ++s)
    if (hi[s] >= lo[s] && hi[s] - lo[s] > wmax) {
      wmax = hi[s] - lo[s];
      smax = s;
    }
  const std::size_t sq = std::min(ns - 1, static_cast<std::size_t>(0.25 * f.length / slab));
  const double wq = hi[sq] >= lo[sq] ? hi[sq] - lo[sq] : 0.0;
  f.rear_width = wmax > 0.0 ? wq / wmax : 0.0;
  f.tail = (static_cast<double>(smax) + 0.5) * slab;
  f.shape = f.aspect >= 2.0 ? ShapeClass::rivulet : f.rear_width < 0.7 ? ShapeClass::cornered : ShapeClass::rounded;

  const double vol = g.mass / f.rho_bulk;
  f.drop_volume = static_cast<double>(f.drop) * vol;
  f.left_volume = static_cast<double>(f.left) * vol;
  // columns of 0.5 h over the plate: occupied by the left fluid, and by any fluid below the cut
  const std::size_t cx = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(L[0] / slab)));
  const std::size_t cy = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(L[1] / slab)));
  std::vector<char> left_col(cx * cy, 0), low_col(cx * cy, 0);
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    const Vec3& x = p.x[fluid[k]];
    const double ux = (x[0] - g.box.lo[0]) / L[0], uy = (x[1] - g.box.lo[1]) / L[1];
    const std::size_t ix = std::min(cx - 1, static_cast<std::size_t>(std::max(0.0, ux) * static_cast<double>(cx)));
    const std::size_t iy = std::min(cy - 1, static_cast<std::size_t>(std::max(0.0, uy) * static_cast<double>(cy)));
    if (f.part[k] == 0) left_col[ix * cy + iy] = 1;
    if (x[2] <= cut) low_col[ix * cy + iy] = 1;
  }
  const double col_area = (L[0] / static_cast<double>(cx)) * (L[1] / static_cast<double>(cy));
  std::size_t nl = 0, nlow = 0;
  for (std::size_t c = 0; c < cx * cy; ++c) {
    nl += left_col[c];
    nlow += low_col[c];
  }
  f.left_thickness = nl ? f.left_volume / (static_cast<double>(nl) * col_area) : 0.0;
  f.coverage = static_cast<double>(nlow) / static_cast<double>(cx * cy);
  return f;
}

FilmState analyse_film(const ParticleSet& p, const Geometry& g, double column) {
  if (!(column > 0.0)) throw std::invalid_argument("analyse_film: the column size must be > 0");
  const Vec3 L = g.box.length();
  const std::size_t cx = std::max<std::size_t>(1, static_cast<std::size_t>(std::round(L[0] / column)));
  const std::size_t cy = std::max<std::size_t>(1, static_cast<std::size_t>(std::round(L[1] / column)));
  std::vector<double> vol(cx * cy, 0.0);
  FilmState f;
  f.columns = cx * cy;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    if (!(p.rho[i] > 0.0)) throw std::invalid_argument("analyse_film: a fluid particle has no density (not evaluated)");
    const Vec3& x = p.x[i];
    const double ux = (x[0] - g.box.lo[0]) / L[0], uy = (x[1] - g.box.lo[1]) / L[1];
    const std::size_t ix = std::min(cx - 1, static_cast<std::size_t>(std::max(0.0, ux) * static_cast<double>(cx)));
    const std::size_t iy = std::min(cy - 1, static_cast<std::size_t>(std::max(0.0, uy) * static_cast<double>(cy)));
    vol[ix * cy + iy] += g.mass / p.rho[i];
    f.top = std::max(f.top, x[2] - g.surface);
    ++f.fluid;
  }
  if (f.fluid == 0) throw std::invalid_argument("analyse_film: no fluid on the plate");
  const double area = (L[0] / static_cast<double>(cx)) * (L[1] / static_cast<double>(cy));
  double sum = 0.0, tmax = 0.0;
  std::size_t wet = 0, holes = 0;
  for (const double v : vol) {
    sum += v / area;
    tmax = std::max(tmax, v / area);
    wet += v > 0.0;
  }
  const double n = static_cast<double>(f.columns);
  f.mean = sum / n;
  double dev2 = 0.0;  // two passes: no cancellation for an even film
  for (const double v : vol) {
    holes += v / area < 0.25 * f.mean;
    dev2 += (v / area - f.mean) * (v / area - f.mean);
  }
  f.coverage = static_cast<double>(wet) / n;
  f.holes = static_cast<double>(holes) / n;
  f.spread = std::sqrt(dev2 / n) / f.mean;
  f.thickest = tmax / f.mean;
  return f;
}

}  // namespace pfsph::sliding
