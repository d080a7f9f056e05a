#include "io/calibration.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "pfsph_calibration.hpp"  // generated: the text of data/contact-angle-calibration.csv

namespace pfsph::io {

namespace {

/// The rows of a calibration table: '#' lines are comments (appended to `comment` without their "# "),
/// the first other line must start with `header`, every further line holds `columns` comma-separated
/// numbers, read with strtod (not operator>>: it reads "nan", a missing uncertainty). `row` gets the
/// line number and the values. Throws std::invalid_argument naming `name` and the line.
void read_table(const std::string& text, const std::string& name, const std::string& header, int columns,
                std::string& comment, const std::function<void(int, const std::vector<double>&)>& row) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool seen_header = false;
  std::vector<double> v(static_cast<std::size_t>(columns));
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto first = line.find_first_not_of("# ");
      comment += line.substr(first == std::string::npos ? 1 : first) + "\n";
      continue;
    }
    if (!seen_header) {
      if (line.rfind(header, 0) != 0)
        throw std::invalid_argument(name + ":" + std::to_string(n) + ": expected the header " + header);
      seen_header = true;
      continue;
    }
    const char* q = line.c_str();
    bool ok = true;
    for (int k = 0; k < columns && ok; ++k) {
      char* end = nullptr;
      v[static_cast<std::size_t>(k)] = std::strtod(q, &end);
      ok = end != q && (k == columns - 1 ? (*end == '\0' || *end == '\r') : *end == ',');
      q = end + 1;
    }
    if (!ok)
      throw std::invalid_argument(name + ":" + std::to_string(n) + ": expected " + std::to_string(columns) +
                                  " numbers");
    row(n, v);
  }
}

}  // namespace

AngleCalibration parse_angle_calibration(const std::string& text, const std::string& name) {
  AngleCalibration c;
  read_table(text, name, "s_sf_over_s_ff,theta_deg,u_deg", 3, c.comment, [&](int n, const std::vector<double>& v) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
      throw std::invalid_argument(name + ":" + std::to_string(n) + ": expected 3 numbers (the uncertainty may be nan)");
    if (!c.ratio.empty() && !(v[0] > c.ratio.back() && v[1] < c.theta.back()))
      throw std::invalid_argument(
          name + ":" + std::to_string(n) +
          ": the ratio must rise and the angle fall from row to row (the inverse must be unique)");
    c.ratio.push_back(v[0]);
    c.theta.push_back(v[1]);
    c.u.push_back(std::isfinite(v[2]) ? v[2] : 0.0);
  });
  if (c.ratio.size() < 2) throw std::invalid_argument(name + ": needs at least 2 rows");
  return c;
}

const AngleCalibration& angle_calibration() {
  if (std::string(kContactAngleCalibration).empty())
    throw std::invalid_argument(
        "this build has no contact-angle calibration table (data/contact-angle-calibration.csv, "
        "written by `pfsph verify contact-angle`); give s_sf or s_sf_ratio");
  static const AngleCalibration c =
      parse_angle_calibration(kContactAngleCalibration, "data/contact-angle-calibration.csv");
  return c;
}

RatioForAngle ratio_for_angle(const AngleCalibration& c, double th) {
  for (std::size_t k = 0; k + 1 < c.ratio.size(); ++k) {
    if (th > c.theta[k] || th < c.theta[k + 1]) continue;
    const double t = (c.theta[k] - th) / (c.theta[k] - c.theta[k + 1]);
    const double slope = (c.theta[k + 1] - c.theta[k]) / (c.ratio[k + 1] - c.ratio[k]);
    const double u = std::hypot((1.0 - t) * c.u[k], t * c.u[k + 1]);
    return {c.ratio[k] + t * (c.ratio[k + 1] - c.ratio[k]), u / std::abs(slope)};
  }
  std::ostringstream m;
  m << "contact angle " << th << " degrees is outside the calibrated range " << c.theta.back() << " .. "
    << c.theta.front() << " degrees (s_sf/s_ff " << c.ratio.front() << " .. " << c.ratio.back()
    << "); give s_sf or s_sf_ratio instead";
  throw std::invalid_argument(m.str());
}

AngleForRatio angle_for_ratio(const AngleCalibration& c, double ratio) {
  for (std::size_t k = 0; k + 1 < c.ratio.size(); ++k) {
    if (ratio < c.ratio[k] || ratio > c.ratio[k + 1]) continue;
    const double t = (ratio - c.ratio[k]) / (c.ratio[k + 1] - c.ratio[k]);
    return {c.theta[k] + t * (c.theta[k + 1] - c.theta[k]), std::hypot((1.0 - t) * c.u[k], t * c.u[k + 1])};
  }
  std::ostringstream m;
  m << "s_sf/s_ff = " << ratio << " is outside the contact-angle calibration's range " << c.ratio.front() << " .. "
    << c.ratio.back();
  throw std::invalid_argument(m.str());
}

SigmaCalibration parse_sigma_calibration(const std::string& text, const std::string& name) {
  SigmaCalibration c;
  read_table(text, name, "s_ff,sigma,u_stat,u_sys", 4, c.comment, [&](int n, const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(x)) throw std::invalid_argument(name + ":" + std::to_string(n) + ": expected 4 numbers");
    if (!c.s_ff.empty() && !(v[0] > c.s_ff.back()))
      throw std::invalid_argument(name + ":" + std::to_string(n) + ": s_ff must rise from row to row");
    if (!(v[1] > 0.0) || v[2] < 0.0 || v[3] < 0.0)
      throw std::invalid_argument(name + ":" + std::to_string(n) + ": sigma must be positive, uncertainties >= 0");
    c.s_ff.push_back(v[0]);
    c.sigma.push_back(v[1]);
    c.u_stat.push_back(v[2]);
    c.u_sys.push_back(v[3]);
  });
  if (c.s_ff.size() < 2) throw std::invalid_argument(name + ": needs at least 2 rows");
  return c;
}

const SigmaCalibration& sigma_calibration() {
  static const SigmaCalibration c =
      parse_sigma_calibration(kSurfaceTensionCalibration, "data/surface-tension-calibration.csv");
  return c;
}

SigmaForSff sigma_for_sff(const SigmaCalibration& c, double s_ff) {
  for (std::size_t k = 0; k + 1 < c.s_ff.size(); ++k) {
    if (s_ff < c.s_ff[k] || s_ff > c.s_ff[k + 1]) continue;
    const double t = (s_ff - c.s_ff[k]) / (c.s_ff[k + 1] - c.s_ff[k]);
    const double us = std::hypot((1.0 - t) * c.u_stat[k], t * c.u_stat[k + 1]);
    const double uy = (1.0 - t) * c.u_sys[k] + t * c.u_sys[k + 1];  // a systematic: interpolated, not averaged down
    return {c.sigma[k] + t * (c.sigma[k + 1] - c.sigma[k]), std::hypot(us, uy)};
  }
  std::ostringstream m;
  m << "s_ff = " << s_ff << " is outside the surface-tension calibration's range " << c.s_ff.front() << " .. "
    << c.s_ff.back() << " (data/surface-tension-calibration.csv)";
  throw std::invalid_argument(m.str());
}

}  // namespace pfsph::io
