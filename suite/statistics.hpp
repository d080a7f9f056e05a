// Statistics and fits used by the verification cases. Each is tested against an exact answer
// (tests/test_verification.cpp).
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace pfsph::verify {

/// Mean of a time series and its standard error from `blocks` contiguous block means:
/// err = std(block means) / sqrt(blocks). Blocks longer than the correlation time make the block
/// means independent, so err is the statistical error of the mean (Flyvbjerg-Petersen).
struct BlockMean {
  double mean = 0.0, error = 0.0;
  std::size_t blocks = 0, per_block = 0;
};
BlockMean block_mean(std::span<const double> x, std::size_t blocks);

/// Integrated autocorrelation time of a series in samples, tau = 1/2 + sum_k rho(k), summed until
/// the first non-positive rho (a simple window); the thermostat case reports block length / tau.
double autocorrelation_time(std::span<const double> x);

/// Weighted least-squares line y = a + b x (GSL gsl_fit_wlinear; weights 1/err^2 when errors are
/// given, else an unweighted fit whose errors come from the residuals).
struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double intercept_error = 0.0, slope_error = 0.0, covariance = 0.0;
  double r2 = 0.0;        ///< coefficient of determination
  double chi2_dof = 0.0;  ///< chi^2 per degree of freedom (weighted fits), residual variance (unweighted)
};
LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> yerr = {});

/// Line through the origin y = b x (GSL gsl_fit_mul / gsl_fit_wmul).
struct OriginFit {
  double slope = 0.0, slope_error = 0.0, r2 = 0.0;
};
OriginFit fit_origin(std::span<const double> x, std::span<const double> y, std::span<const double> yerr = {});

/// x where the piecewise-linear curve through (x_k, y_k) reaches y (first crossing, k in order);
/// NaN when y is outside the curve's range. `err` (may be null) gets the x uncertainty from the
/// y errors of the two bracketing points, propagated through the local slope.
double inverse_interpolate(std::span<const double> x, std::span<const double> y, double target,
                           std::span<const double> yerr = {}, double* err = nullptr);

}  // namespace pfsph::verify
