#include "manufactured/analytic.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "suite/statistics.hpp"

namespace pfsph::manufactured {

namespace {

constexpr double pi = std::numbers::pi;

/// int_0^h f(r) dr by 40-point Gauss-Legendre on 60 equal pieces. Every spline joint of the kernel
/// (h/3, 2h/3) and of phi (0.4, 0.5, 0.8 h) is a piece boundary, so on each piece the integrand is a
/// polynomial times at most sin(kr)/(kr): exact to round-off for small k, and still better than 1e-14
/// at k h = 700 (10 radians per piece). GSL supplies the nodes and weights.
double integrate(const std::function<double(double)>& f, double h) {
  static constexpr int pieces = 60;
  gsl_integration_glfixed_table* tab = gsl_integration_glfixed_table_alloc(40);
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  double total = 0.0;
  for (int i = 0; i < pieces; ++i) total += gsl_integration_glfixed(&F, h * i / pieces, h * (i + 1) / pieces, tab);
  gsl_integration_glfixed_table_free(tab);
  return total;
}

double sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 + x * x * x * x / 120.0 : std::sin(x) / x; }
// 1 - sinc(x), without cancellation at small x
double one_minus_sinc(double x) {
  return std::abs(x) < 1e-2 ? x * x / 6.0 - x * x * x * x / 120.0 + std::pow(x, 6) / 5040.0 : 1.0 - std::sin(x) / x;
}

}  // namespace

double kernel_transform(const model::QuinticKernel& W, double k) {
  return integrate([&](double r) { return W.W(r) * sinc(k * r) * 4.0 * pi * r * r; }, W.h());
}

double morris_transform(const model::QuinticKernel& W, double k) {
  return integrate([&](double r) { return 2.0 * W.dW(r) * sinc(k * r) * 4.0 * pi * r; }, W.h());
}

double morris_eigenvalue(const model::QuinticKernel& W, double k) {
  return integrate([&](double r) { return 2.0 * W.dW(r) * one_minus_sinc(k * r) * 4.0 * pi * r; }, W.h());
}

double interaction_virial_integral(const model::InteractionShape& s, double h) {
  const double reach = std::max(s.h1, s.h2) * h;
  for (double joint : {0.5 * s.h1, s.h1, 0.5 * s.h2, s.h2}) {
    const double pieces = joint * h / reach * 60.0;
    if (std::abs(pieces - std::round(pieces)) > 1e-9)
      throw std::invalid_argument("interaction_virial_integral: a spline joint of phi is not a quadrature break");
  }
  return integrate([&](double r) { return model::phi(r, s) * r * 4.0 * pi * r * r; }, reach);
}

namespace {

/// A bound on the remainder of a sum truncated at N from its last changes: a remainder c N^-p changes
/// by about 2 p c N^-(p+1) over two shells, so it is at most |change| N / (2p). Partial sums over
/// cubes oscillate (a change can be small by accident), so the larger of the last two changes is used.
/// p: the kernel's transform decays as K^-7 and the shells grow as N^2, so its remainder falls as
/// N^-4 (p = 2 is used, conservatively); phi r has a kink at r = 0 (phi(0) = 1): its transform decays
/// as K^-4 and the remainder as N^-1 (p = 1).
double truncation(double s_n, double s_n2, double s_n4, int N, double p = 2.0) {
  return std::max(std::abs(s_n - s_n2), std::abs(s_n2 - s_n4)) * N / (2.0 * p);
}

/// sum over n in [-N, N]^3 except 0 of f(K = (2 pi / dx) n)
template <class F>
double reciprocal_sum(double dx, int N, F&& f) {
  const double g = 2.0 * pi / dx;
  double s = 0.0;
  for (int a = -N; a <= N; ++a)
    for (int b = -N; b <= N; ++b)
      for (int c = -N; c <= N; ++c)
        if (a || b || c) s += f(Vec3(g * a, g * b, g * c));
  return s;
}

/// 1 + sum_{K != 0} f(|K|) for a radial transform f, with its truncation bound (remainder ~N^-p).
/// f depends on |n|^2 only, so it is evaluated once per shell, for the three partial sums alike.
template <class F>
LatticeSum radial_lattice_sum(double dx, int N, double p, F&& f) {
  std::vector<double> cache(3 * N * N + 1, std::nan(""));
  auto sum = [&](int n) {
    return reciprocal_sum(dx, n, [&](const Vec3& K) {
      const int n2 = static_cast<int>(std::lround(K.squaredNorm() * dx * dx / (4 * pi * pi)));
      if (std::isnan(cache[n2])) cache[n2] = f(K.norm());
      return cache[n2];
    });
  };
  const double s = sum(N);
  return {1.0 + s, truncation(s, sum(N - 2), sum(N - 4), N, p)};
}

}  // namespace

LatticeSum lattice_density(const model::QuinticKernel& W, double dx, int N) {
  return radial_lattice_sum(dx, N, 2.0, [&](double k) { return kernel_transform(W, k); });
}

LatticeSum lattice_virial_factor(const model::InteractionShape& shape, double dx, int N) {
  const double g0 = interaction_virial_integral(shape);  // also checks that phi's joints are quadrature breaks
  const double reach = std::max(shape.h1, shape.h2);
  return radial_lattice_sum(dx, N, 1.0, [&](double k) {
    return integrate([&](double r) { return model::phi(r, shape) * r * sinc(k * r) * 4.0 * pi * r * r; }, reach) / g0;
  });
}

LatticeSum lattice_gradient_factor(const model::QuinticKernel& W, double dx, const Vec3& q, int N) {
  auto sum = [&](int n) {
    return kernel_transform(W, q.norm()) + reciprocal_sum(dx, n, [&](const Vec3& K) {
             const Vec3 p = q + K;
             return (1.0 + K.dot(q) / q.squaredNorm()) * kernel_transform(W, p.norm());
           });
  };
  const double v = sum(N);
  return {v, truncation(v, sum(N - 2), sum(N - 4), N)};
}

LatticeSum lattice_morris_factor(const model::QuinticKernel& W, double dx, const Vec3& q, int N) {
  auto sum = [&](int n) {
    return morris_eigenvalue(W, q.norm()) + reciprocal_sum(dx, n, [&](const Vec3& K) {
             return morris_transform(W, K.norm()) - morris_transform(W, (q + K).norm());
           });
  };
  const double v = sum(N);
  return {v, truncation(v, sum(N - 2), sum(N - 4), N)};
}

double poiseuille(double z, double t, double H, double g, double nu) {
  const double steady = g / (2.0 * nu) * z * (H - z);
  const double scale = g * H * H / (8.0 * nu);
  double transient = 0.0;
  for (int k = 1; k < 100000; k += 2) {
    const double n = k;  // in double: n^3 overflows int beyond n = 1290 (UBSan found it at t = 0)
    const double term =
        4.0 * g * H * H / (nu * pi * pi * pi * n * n * n) * std::exp(-n * n * pi * pi * nu * t / (H * H));
    transient += term * std::sin(n * pi * z / H);
    if (term < 1e-16 * scale) break;
  }
  return steady - transient;
}

double couette(double z, double t, double H, double U, double nu) {
  if (!(t > 0.0)) throw std::invalid_argument("couette: the start-up series is compared at t > 0");
  double transient = 0.0;
  for (int k = 1; k < 1000000; ++k) {
    const double n = k;  // in double: n^2 overflows int beyond n = 46340
    const double term = 2.0 * U / (pi * n) * std::exp(-n * n * pi * pi * nu * t / (H * H));
    transient += (k % 2 ? 1.0 : -1.0) * term * std::sin(n * pi * z / H);
    if (term < 1e-16 * U) break;
  }
  return U * z / H - transient;
}

Order observed_order(std::span<const double> x, std::span<const double> error) {
  if (x.size() != error.size() || x.size() < 2)
    throw std::invalid_argument("observed_order: needs at least two (resolution, error) pairs");
  std::vector<double> lx, le;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(error[i] > 0.0))
      throw std::invalid_argument("observed_order: resolutions and errors must be positive (error " +
                                  std::to_string(error[i]) + ")");
    lx.push_back(std::log(x[i]));
    le.push_back(std::log(error[i]));
  }
  Order o;
  if (x.size() == 2) {
    o.p = (le[1] - le[0]) / (lx[1] - lx[0]);
    o.r2 = 1.0;
    return o;
  }
  const verify::LineFit f = verify::fit_line(lx, le);
  o.p = f.slope;
  o.p_err = f.slope_error;
  o.r2 = f.r2;
  return o;
}

double relative_l2(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("relative_l2: needs paired, non-empty samples");
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  if (!(den > 0.0)) throw std::invalid_argument("relative_l2: the exact samples are all zero");
  return std::sqrt(num / den);
}

verify::Check order_check(const std::string& quantity, const Order& o, double expected, double band,
                          bool lower_bound_only, const std::string& derivation) {
  return verify::make_check(quantity, o.p, o.p_err, expected, band,
                            lower_bound_only ? verify::Relation::at_least : verify::Relation::within, derivation);
}

}  // namespace pfsph::manufactured
