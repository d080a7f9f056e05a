#include "core/structure.hpp"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_sf_legendre.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace pfsph {

namespace {

std::string axis_name(int d) { return std::string(1, "xyz"[d]); }

void require_finite(std::span<const Vec3> x, const char* what) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!x[i].allFinite())
      throw std::invalid_argument(std::string(what) + ": point " + std::to_string(i) + " is not finite");
}

/// Half the shortest periodic length (infinity when no axis is periodic).
double half_shortest_periodic(const model::Box& box) {
  double h = std::numeric_limits<double>::infinity();
  for (int d = 0; d < 3; ++d)
    if (box.periodic[d]) h = std::min(h, 0.5 * (box.hi[d] - box.lo[d]));
  return h;
}

template <class Frames>
void check_frames(const Frames& frames, double frame_dt, const char* what) {
  if (frames.empty()) throw std::invalid_argument(std::string(what) + ": no frames");
  if (!(frame_dt > 0.0) || !std::isfinite(frame_dt))
    throw std::invalid_argument(std::string(what) + ": frame_dt must be positive and finite, got " +
                                std::to_string(frame_dt));
  for (std::size_t f = 0; f < frames.size(); ++f)
    if (frames[f].size() != frames[0].size() || frames[f].empty())
      throw std::invalid_argument(std::string(what) + ": frame " + std::to_string(f) + " has " +
                                  std::to_string(frames[f].size()) + " particles, frame 0 has " +
                                  std::to_string(frames[0].size()) +
                                  " (all frames must hold the same, non-zero count)");
}

/// Unweighted least squares y = a + b x (gsl_fit_linear) and its R^2 against the mean of y: the
/// arithmetic of suite/statistics.cpp's fit_line (which core/ cannot include: it is layered above).
struct Line {
  double a = 0, b = 0, r2 = 0;
};
Line fit_line(const std::vector<double>& x, const std::vector<double>& y, const char* what) {
  if (x.size() < 2)
    throw std::invalid_argument(std::string(what) + ": need at least 2 points in the fit window, got " +
                                std::to_string(x.size()));
  Line f;
  double c00 = 0, c01 = 0, c11 = 0, chi2 = 0;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &f.a, &f.b, &c00, &c01, &c11, &chi2);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ss_res += (y[i] - f.a - f.b * x[i]) * (y[i] - f.a - f.b * x[i]);
    ss_tot += (y[i] - my) * (y[i] - my);
  }
  f.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  return f;
}

}  // namespace

RadialDistribution radial_distribution(std::span<const Vec3> x, const model::Box& box, double r_max, std::size_t bins) {
  for (int d = 0; d < 3; ++d) {
    if (!box.periodic[d])
      throw std::invalid_argument("radial_distribution: axis " + axis_name(d) +
                                  " is open; g(r) is normalised by whole spherical shells, which needs every axis "
                                  "periodic");
    if (!(box.hi[d] > box.lo[d]))
      throw std::invalid_argument("radial_distribution: box hi must exceed lo on axis " + axis_name(d));
  }
  const double half = half_shortest_periodic(box);
  if (!(r_max > 0.0) || r_max > half)
    throw std::invalid_argument("radial_distribution: r_max = " + std::to_string(r_max) +
                                " must be positive and at most half the shortest box length, " + std::to_string(half));
  if (bins == 0) throw std::invalid_argument("radial_distribution: bins must be positive");
  if (x.size() < 2)
    throw std::invalid_argument("radial_distribution: need at least 2 points, got " + std::to_string(x.size()));
  require_finite(x, "radial_distribution");

  RadialDistribution out;
  out.dr = r_max / static_cast<double>(bins);
  out.particles = x.size();
  const Vec3 L = box.length();
  out.volume = L[0] * L[1] * L[2];
  std::vector<std::size_t> count(bins, 0);
  const double r_max2 = r_max * r_max;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double r2 = box.displacement(x[i], x[j]).squaredNorm();
      if (r2 >= r_max2) continue;
      const auto k = static_cast<std::size_t>(std::sqrt(r2) / out.dr);
      if (k < bins) ++count[k];  // r just below r_max can round to k == bins
    }
  const double n = static_cast<double>(x.size());
  const double rho = n / out.volume;
  out.r.resize(bins);
  out.g.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double r0 = static_cast<double>(k) * out.dr, r1 = static_cast<double>(k + 1) * out.dr;
    const double shell = 4.0 / 3.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0);
    out.r[k] = 0.5 * (r0 + r1);
    out.g[k] = 2.0 * static_cast<double>(count[k]) / (n * rho * shell);
  }
  return out;
}

double coordination_number(const RadialDistribution& g, double density, double r_max) {
  if (g.g.empty() || !(g.dr > 0.0)) throw std::invalid_argument("coordination_number: empty g(r)");
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("coordination_number: density must be positive, got " + std::to_string(density));
  const double edge = g.dr * static_cast<double>(g.g.size());
  if (!(r_max >= 0.0) || r_max > edge * (1.0 + 1e-12))
    throw std::invalid_argument("coordination_number: r_max = " + std::to_string(r_max) +
                                " must lie in [0, last bin edge = " + std::to_string(edge) + "]");
  double n = 0.0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double r0 = static_cast<double>(k) * g.dr;
    if (r0 >= r_max) break;
    const double r1 = std::min(static_cast<double>(k + 1) * g.dr, r_max);
    n += density * g.g[k] * 4.0 / 3.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0);
  }
  return n;
}

BondOrder steinhardt(std::span<const Vec3> x, const model::Box& box, int l, const NeighbourRule& rule) {
  if (l < 0) throw std::invalid_argument("steinhardt: l must be >= 0, got " + std::to_string(l));
  const bool by_cutoff = rule.cutoff > 0.0;
  if (!by_cutoff && rule.nearest == 0)
    throw std::invalid_argument("steinhardt: the neighbour rule needs cutoff > 0 or nearest > 0");
  if (by_cutoff && !std::isfinite(rule.cutoff)) throw std::invalid_argument("steinhardt: the cutoff is not finite");
  if (!by_cutoff && x.size() < rule.nearest + 1)
    throw std::invalid_argument("steinhardt: " + std::to_string(rule.nearest) + " nearest neighbours need at least " +
                                std::to_string(rule.nearest + 1) + " points, got " + std::to_string(x.size()));
  require_finite(x, "steinhardt");
  const double half = half_shortest_periodic(box);
  if (by_cutoff && rule.cutoff > half)
    throw std::invalid_argument("steinhardt: cutoff " + std::to_string(rule.cutoff) +
                                " exceeds half the shortest periodic length, " + std::to_string(half));

  const auto ul = static_cast<std::size_t>(l);
  const std::size_t n = x.size();
  BondOrder out;
  out.l = l;
  out.local.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.neighbours.assign(n, 0);
  std::vector<std::complex<double>> global(ul + 1, 0.0), q(ul + 1);
  std::vector<std::pair<double, std::size_t>> cand;  // (r^2, j)
  std::vector<Vec3> bond;
  const double norm = 4.0 * std::numbers::pi / (2.0 * l + 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    cand.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) cand.emplace_back(box.displacement(x[j], x[i]).squaredNorm(), j);
    bond.clear();
    if (by_cutoff) {
      const double c2 = rule.cutoff * rule.cutoff;
      for (const auto& [r2, j] : cand)
        if (r2 < c2) bond.push_back(box.displacement(x[j], x[i]));
    } else {
      const auto k = static_cast<std::ptrdiff_t>(rule.nearest);
      std::partial_sort(cand.begin(), cand.begin() + k, cand.end());  // pairs: ties by lower index
      const double far = std::sqrt(cand[rule.nearest - 1].first);
      if (far > half)
        throw std::invalid_argument("steinhardt: the " + std::to_string(rule.nearest) + "th neighbour of point " +
                                    std::to_string(i) + " is " + std::to_string(far) +
                                    " away, beyond half the shortest periodic length " + std::to_string(half));
      for (std::ptrdiff_t b = 0; b < k; ++b) bond.push_back(box.displacement(x[cand[b].second], x[i]));
    }
    out.neighbours[i] = bond.size();
    if (bond.empty()) continue;
    std::fill(q.begin(), q.end(), 0.0);
    for (const Vec3& r : bond) {
      const double rn = r.norm();
      if (!(rn > 0.0))
        throw std::invalid_argument("steinhardt: point " + std::to_string(i) +
                                    " coincides with a neighbour (a bond of zero length has no direction)");
      const double ct = std::clamp(r[2] / rn, -1.0, 1.0);
      const double phi = std::atan2(r[1], r[0]);
      for (std::size_t m = 0; m <= ul; ++m)
        q[m] += gsl_sf_legendre_sphPlm(l, static_cast<int>(m), ct) *
                std::polar(1.0, static_cast<double>(m) * phi);  // Y_lm, m >= 0
    }
    double s = std::norm(q[0]);
    for (std::size_t m = 1; m <= ul; ++m) s += 2.0 * std::norm(q[m]);  // |q_l,-m| = |q_lm|
    const double nb = static_cast<double>(bond.size());
    out.local[i] = std::sqrt(norm * s) / nb;
    for (std::size_t m = 0; m <= ul; ++m) global[m] += q[m];
    out.bonds += bond.size();
  }
  if (out.bonds == 0) throw std::invalid_argument("steinhardt: no particle has a neighbour under the rule");
  double s = std::norm(global[0]);
  for (std::size_t m = 1; m <= ul; ++m) s += 2.0 * std::norm(global[m]);
  out.global = std::sqrt(norm * s) / static_cast<double>(out.bonds);
  double sum = 0.0, with = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (out.neighbours[i] > 0) {
      sum += out.local[i];
      with += 1.0;
    }
  out.local_mean = sum / with;
  double var = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (out.neighbours[i] > 0) var += (out.local[i] - out.local_mean) * (out.local[i] - out.local_mean);
  out.local_std = with > 1.0 ? std::sqrt(var / (with - 1.0)) : 0.0;
  return out;
}

MsdSeries origin_msd(const std::vector<std::vector<Vec3>>& frames, double frame_dt, std::size_t max_lag) {
  check_frames(frames, frame_dt, "origin_msd");
  // The arithmetic of verification/thermostat.cpp's former origin_msd, unchanged (its numbers are reported).
  MsdSeries out;
  for (std::size_t k = 1; k <= max_lag && k < frames.size(); ++k) {
    double s = 0.0;
    std::size_t c = 0;
    for (std::size_t o = 0; o + k < frames.size(); ++o) {
      const auto& a = frames[o];
      const auto& b = frames[o + k];
      Vec3 drift = Vec3::Zero();
      for (std::size_t i = 0; i < a.size(); ++i) drift += b[i] - a[i];
      drift /= static_cast<double>(a.size());
      double q = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) q += (b[i] - a[i] - drift).squaredNorm();
      s += q / static_cast<double>(a.size());
      ++c;
    }
    out.lag.push_back(static_cast<double>(k) * frame_dt);
    out.msd.push_back(s / static_cast<double>(c));
  }
  return out;
}

MsdFit fit_msd(const MsdSeries& s, double t_min, double t_max) {
  if (s.lag.size() != s.msd.size())
    throw std::invalid_argument("fit_msd: " + std::to_string(s.lag.size()) + " lags but " +
                                std::to_string(s.msd.size()) + " MSD values");
  std::vector<double> x, y, lx, ly;
  for (std::size_t k = 0; k < s.lag.size(); ++k) {
    if (!(s.lag[k] >= t_min && s.lag[k] <= t_max)) continue;
    x.push_back(s.lag[k]);
    y.push_back(s.msd[k]);
    if (s.msd[k] > 0) {
      lx.push_back(std::log(s.lag[k]));
      ly.push_back(std::log(s.msd[k]));
    }
  }
  MsdFit f;
  const Line line = fit_line(x, y, "fit_msd (MSD against t)");
  f.D = line.b / 6.0;
  f.r2 = line.r2;
  f.exponent = fit_line(lx, ly, "fit_msd (log MSD against log t)").b;
  f.plateau = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
  f.points = x.size();
  return f;
}

Vacf velocity_autocorrelation(const std::vector<std::vector<Vec3>>& velocities, double frame_dt, std::size_t max_lag) {
  check_frames(velocities, frame_dt, "velocity_autocorrelation");
  const std::size_t n = velocities[0].size(), frames = velocities.size();
  std::vector<std::vector<Vec3>> u(frames);  // centre-of-mass velocity removed per frame
  for (std::size_t f = 0; f < frames; ++f) {
    Vec3 com = Vec3::Zero();
    for (const Vec3& v : velocities[f]) com += v;
    com /= static_cast<double>(n);
    u[f].resize(n);
    for (std::size_t i = 0; i < n; ++i) u[f][i] = velocities[f][i] - com;
  }
  Vacf out;
  for (std::size_t k = 0; k <= max_lag && k < frames; ++k) {
    double s = 0.0;
    for (std::size_t o = 0; o + k < frames; ++o) {
      double q = 0.0;
      for (std::size_t i = 0; i < n; ++i) q += u[o][i].dot(u[o + k][i]);
      s += q / static_cast<double>(n);
    }
    out.lag.push_back(static_cast<double>(k) * frame_dt);
    out.c.push_back(s / (3.0 * static_cast<double>(frames - k)));
  }
  return out;
}

double green_kubo_d(const Vacf& c, double t_max) {
  if (c.lag.size() != c.c.size())
    throw std::invalid_argument("green_kubo_d: " + std::to_string(c.lag.size()) + " lags but " +
                                std::to_string(c.c.size()) + " values");
  if (c.lag.empty() || c.lag[0] != 0.0) throw std::invalid_argument("green_kubo_d: the series must start at lag 0");
  if (!(t_max >= 0.0)) throw std::invalid_argument("green_kubo_d: t_max must be >= 0, got " + std::to_string(t_max));
  const double limit = t_max * (1.0 + 1e-9);
  double d = 0.0;
  for (std::size_t k = 1; k < c.lag.size() && c.lag[k] <= limit; ++k)
    d += 0.5 * (c.c[k - 1] + c.c[k]) * (c.lag[k] - c.lag[k - 1]);
  return d;
}

}  // namespace pfsph
