#include "sliding/dimensionless.hpp"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pfsph::sliding {

Groups groups(double mu, Uncertain v, Uncertain sigma, double rho, double g, Uncertain V, double alpha_deg) {
  if (!(mu > 0.0) || !(sigma.value > 0.0) || !(rho > 0.0) || !(V.value > 0.0))
    throw std::invalid_argument("dimensionless groups need mu, sigma, rho and V > 0");
  const double rs = sigma.u / sigma.value, rV = V.u / V.value;
  Groups o;
  o.Ca.value = mu * v.value / sigma.value;
  o.Ca.u = std::abs(o.Ca.value) * std::hypot(v.value != 0.0 ? v.u / v.value : 0.0, rs);
  if (v.value == 0.0) o.Ca.u = mu * v.u / sigma.value;
  o.Ca_stat = {o.Ca.value, mu * v.u / sigma.value};
  o.Bo.value = rho * g * std::pow(V.value, 2.0 / 3.0) / sigma.value;
  // rho V = N m is exact (V = N m / rho): Bo = (rho V) g V^(-1/3) / sigma, Re = (rho V) v V^(-2/3) / mu
  o.Bo.u = o.Bo.value * std::hypot(rs, rV / 3.0);
  const double s = std::sin(alpha_deg * std::numbers::pi / 180.0);
  o.Bo_sin = {o.Bo.value * s, o.Bo.u * s};
  o.Re.value = rho * v.value * std::cbrt(V.value) / mu;
  o.Re.u = rho * std::cbrt(V.value) / mu * std::hypot(v.u, v.value * 2.0 * rV / 3.0);
  return o;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& u_y) {
  const std::size_t n = x.size();
  if (y.size() != n || u_y.size() != n) throw std::invalid_argument("fit_line: x, y and u_y differ in length");
  if (n < 3) throw std::invalid_argument("fit_line: needs at least 3 points, has " + std::to_string(n));
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(u_y[i] > 0.0) || !std::isfinite(u_y[i]))
      throw std::invalid_argument("fit_line: point " + std::to_string(i) + " has uncertainty " +
                                  std::to_string(u_y[i]));
    w[i] = 1.0 / (u_y[i] * u_y[i]);
  }
  double c0 = 0, c1 = 0, c00 = 0, c01 = 0, c11 = 0, chisq = 0;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, n, &c0, &c1, &c00, &c01, &c11, &chisq);
  LineFit f;
  f.n = n;
  f.intercept = c0;
  f.slope = c1;
  f.chi2_dof = chisq / static_cast<double>(n - 2);
  const double scale = f.chi2_dof > 1.0 ? std::sqrt(f.chi2_dof) : 1.0;
  f.u_intercept = std::sqrt(c00) * scale;
  f.u_slope = std::sqrt(c11) * scale;
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sw += w[i];
    swy += w[i] * y[i];
  }
  const double ym = swy / sw;
  double tot = 0.0;
  f.residuals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.residuals[i] = y[i] - (c0 + c1 * x[i]);
    tot += w[i] * (y[i] - ym) * (y[i] - ym);
  }
  f.r2 = tot > 0.0 ? 1.0 - chisq / tot : 0.0;
  return f;
}

}  // namespace pfsph::sliding
