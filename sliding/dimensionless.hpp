// The dimensionless groups of a sliding drop (model.md §10; the paper's eq. 8, 12, 14) with their
// uncertainties, and the Podgorski fit Ca = gamma Bo sin(alpha) - Delta_theta (eq. 13) by weighted
// least squares (GSL gsl_fit_wlinear).
#pragma once
#include <cstddef>
#include <vector>

namespace pfsph::sliding {

struct Uncertain {
  double value = 0.0, u = 0.0;  ///< value and standard uncertainty
};

/// Inputs in model units: mu [m/(h t)], v [h/t], sigma [m/t^2], rho [m/h^3], g [h/t^2], V [h^3].
/// Ca = mu v / sigma; Bo = rho g V^(2/3) / sigma; Re = rho v V^(1/3) / mu. Uncertainties are
/// propagated to first order from v, sigma and V (mu, g and alpha are set, not measured). The drop's
/// mass rho V = N m is exact (V is N m / rho), so Bo = (rho V) g V^(-1/3) / sigma carries V's relative
/// uncertainty times 1/3 and Re = (rho V) v V^(-2/3) / mu times 2/3.
/// Ca_stat: Ca with the velocity's uncertainty only. sigma's uncertainty is common to every run of one
/// s_ff (one calibration value) and scales Ca and Bo alike, so it does not belong in the fit's
/// weights: gamma does not depend on it, Delta_theta scales with 1/sigma (collect adds it there).
struct Groups {
  Uncertain Ca, Ca_stat, Bo, Bo_sin, Re;
};
Groups groups(double mu, Uncertain v, Uncertain sigma, double rho, double g, Uncertain V, double alpha_deg);

/// y = intercept + slope x with weights 1/u_y^2. Parameter uncertainties come from the weighted
/// covariance, scaled by sqrt(chi^2/dof) when that exceeds 1 (the scatter is then larger than the
/// stated errors: they are taken from the scatter). R^2 is the weighted coefficient of determination.
/// Throws std::invalid_argument for fewer than 3 points or a non-positive uncertainty.
struct LineFit {
  double slope = 0.0, u_slope = 0.0, intercept = 0.0, u_intercept = 0.0;
  double r2 = 0.0, chi2_dof = 0.0;
  std::size_t n = 0;
  std::vector<double> residuals;  ///< y - fit, per point
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& u_y);

}  // namespace pfsph::sliding
