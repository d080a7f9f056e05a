#include "model/interaction.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pfsph::model {
namespace {

struct Integrand {
  const InteractionShape* shape;
  int power;
};

double integrand(double r, void* params) {
  const auto* in = static_cast<const Integrand*>(params);
  return std::pow(r, in->power) * phi(r, *in->shape);
}

/// integral_0^h2 r^power phi(r) dr with GSL's adaptive Gauss-Kronrod; the break points at the spline
/// joints make each panel a polynomial, so the result is exact to round-off.
double moment(int power, const InteractionShape& p) {
  Integrand in{&p, power};
  gsl_function f{&integrand, &in};
  double pts[] = {0.0, 0.5 * p.h1, 0.5 * p.h2, p.h1, p.h2};
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(64);
  double result = 0.0, abserr = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_integration_qagp(&f, pts, 5, 0.0, 1e-12, 64, ws, &result, &abserr);
  gsl_set_error_handler(old);
  gsl_integration_workspace_free(ws);
  if (status != GSL_SUCCESS)
    throw std::runtime_error(std::string("interaction-force moment integral failed: ") + gsl_strerror(status));
  return result;
}

}  // namespace

double pair_pressure_coefficient(double n, const InteractionShape& p) {
  return n * n / 6.0 * 4.0 * std::numbers::pi * moment(3, p);
}

double kirkwood_buff_sigma_coefficient(double n, const InteractionShape& p) {
  return -std::numbers::pi * n * n / 8.0 * moment(4, p);
}

double phi_zero(const InteractionShape& p) {
  double lo = 0.0, hi = 0.5 * (p.h1 + p.h2);  // phi(0) > 0, phi just below h is < 0
  if (!(phi(lo, p) > 0.0 && phi(hi, p) < 0.0)) throw std::runtime_error("phi has no sign change in (0, h)");
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (phi(mid, p) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pfsph::model
