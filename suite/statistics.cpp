#include "suite/statistics.hpp"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace pfsph::verify {

BlockMean block_mean(std::span<const double> x, std::size_t blocks) {
  if (blocks < 2) throw std::invalid_argument("block_mean: need at least 2 blocks");
  if (x.size() < blocks)
    throw std::invalid_argument("block_mean: " + std::to_string(x.size()) + " samples cannot make " +
                                std::to_string(blocks) + " blocks");
  BlockMean b;
  b.blocks = blocks;
  b.per_block = x.size() / blocks;
  // the samples that do not fill a block are dropped from the start (equilibration end), not the end
  const std::size_t first = x.size() - b.per_block * blocks;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t k = 0; k < blocks; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i < b.per_block; ++i) s += x[first + k * b.per_block + i];
    means[k] = s / static_cast<double>(b.per_block);
  }
  b.mean = std::accumulate(means.begin(), means.end(), 0.0) / static_cast<double>(blocks);
  double var = 0.0;
  for (double m : means) var += (m - b.mean) * (m - b.mean);
  var /= static_cast<double>(blocks - 1);
  b.error = std::sqrt(var / static_cast<double>(blocks));
  return b;
}

double autocorrelation_time(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 4) return std::numeric_limits<double>::quiet_NaN();
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  double c0 = 0.0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  if (c0 == 0.0) return 0.5;
  double tau = 0.5;
  for (std::size_t k = 1; k < n / 2; ++k) {
    double c = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) c += (x[i] - mean) * (x[i + k] - mean);
    const double rho = c / c0;
    if (rho <= 0.0) break;
    tau += rho;
  }
  return tau;
}

namespace {
void check_sizes(const char* what, std::span<const double> x, std::span<const double> y, std::span<const double> e,
                 std::size_t need) {
  if (x.size() != y.size() || (!e.empty() && e.size() != x.size()))
    throw std::invalid_argument(std::string(what) + ": x, y and errors differ in length");
  if (x.size() < need)
    throw std::invalid_argument(std::string(what) + ": need at least " + std::to_string(need) + " points");
  for (double v : e)
    if (!(v > 0.0)) throw std::invalid_argument(std::string(what) + ": errors must be positive");
}

double r_squared(std::span<const double> x, std::span<const double> y, double a, double b) {
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ss_res += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
    ss_tot += (y[i] - my) * (y[i] - my);
  }
  return ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
}
}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> yerr) {
  LineFit f;
  double c00 = 0, c01 = 0, c11 = 0, chi2 = 0;
  if (yerr.empty()) {
    check_sizes("fit_line", x, y, yerr, 2);
    gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &f.intercept, &f.slope, &c00, &c01, &c11, &chi2);
    f.chi2_dof = x.size() > 2 ? chi2 / static_cast<double>(x.size() - 2) : 0.0;
  } else {
    check_sizes("fit_line", x, y, yerr, 2);
    std::vector<double> w(yerr.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 / (yerr[i] * yerr[i]);
    gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &f.intercept, &f.slope, &c00, &c01, &c11, &chi2);
    f.chi2_dof = x.size() > 2 ? chi2 / static_cast<double>(x.size() - 2) : 0.0;
  }
  f.intercept_error = std::sqrt(c00);
  f.slope_error = std::sqrt(c11);
  f.covariance = c01;
  f.r2 = r_squared(x, y, f.intercept, f.slope);
  return f;
}

OriginFit fit_origin(std::span<const double> x, std::span<const double> y, std::span<const double> yerr) {
  OriginFit f;
  double c11 = 0, chi2 = 0;
  check_sizes("fit_origin", x, y, yerr, 1);
  if (yerr.empty()) {
    gsl_fit_mul(x.data(), 1, y.data(), 1, x.size(), &f.slope, &c11, &chi2);
  } else {
    std::vector<double> w(yerr.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 / (yerr[i] * yerr[i]);
    gsl_fit_wmul(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &f.slope, &c11, &chi2);
  }
  f.slope_error = std::sqrt(c11);
  // R^2 about the origin model, against the mean (comparable with an ordinary fit's R^2)
  f.r2 = r_squared(x, y, 0.0, f.slope);
  return f;
}

double inverse_interpolate(std::span<const double> x, std::span<const double> y, double target,
                           std::span<const double> yerr, double* err) {
  if (err) *err = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double y0 = y[k], y1 = y[k + 1];
    if ((target - y0) * (target - y1) > 0.0 || y0 == y1) continue;
    const double t = (target - y0) / (y1 - y0);
    const double xs = x[k] + t * (x[k + 1] - x[k]);
    if (err && !yerr.empty()) {
      const double slope = (y1 - y0) / (x[k + 1] - x[k]);
      const double ey = std::hypot((1.0 - t) * yerr[k], t * yerr[k + 1]);
      *err = ey / std::abs(slope);
    }
    return xs;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace pfsph::verify
