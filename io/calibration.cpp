#include "io/calibration.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "pfsph_calibration.hpp"  // generated: the text of data/contact-angle-calibration.csv

namespace pfsph::io {

AngleCalibration parse_angle_calibration(const std::string& text, const std::string& name) {
  AngleCalibration c;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    if (line[0] == '#') {
      c.comment +=
          line.substr(line.find_first_not_of("# ") == std::string::npos ? 1 : line.find_first_not_of("# ")) + "\n";
      continue;
    }
    if (!header) {
      if (line.rfind("s_sf_over_s_ff,theta_deg,u_deg", 0) != 0)
        throw std::invalid_argument(name + ":" + std::to_string(n) +
                                    ": expected the header s_sf_over_s_ff,theta_deg,u_deg");
      header = true;
      continue;
    }
    // strtod, not operator>>: it reads "nan" (a missing uncertainty)
    double v[3];
    const char* q = line.c_str();
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(q, &end);
      ok = end != q && (k == 2 ? (*end == '\0' || *end == '\r') : *end == ',');
      q = end + 1;
    }
    if (!ok || !std::isfinite(v[0]) || !std::isfinite(v[1]))
      throw std::invalid_argument(name + ":" + std::to_string(n) + ": expected three numbers");
    if (!c.ratio.empty() && !(v[0] > c.ratio.back() && v[1] < c.theta.back()))
      throw std::invalid_argument(
          name + ":" + std::to_string(n) +
          ": the ratio must rise and the angle fall from row to row (the inverse must be unique)");
    c.ratio.push_back(v[0]);
    c.theta.push_back(v[1]);
    c.u.push_back(std::isfinite(v[2]) ? v[2] : 0.0);
  }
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

}  // namespace pfsph::io
