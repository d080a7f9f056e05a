// The contact-angle calibration that scenes can use (issue 4): the static contact angle measured
// against s_sf/s_ff by `pfsph verify contact-angle` (full mode), shipped as
// data/contact-angle-calibration.csv and compiled into the program. A scene may state its
// wettability as `physics.contact_angle` (degrees) and get s_sf = ratio(theta) s_ff, with the
// ratio's uncertainty reported.
#pragma once
#include <string>
#include <vector>

namespace pfsph::io {

struct AngleCalibration {
  std::vector<double> ratio, theta, u;  ///< s_sf/s_ff, theta (degrees), its standard uncertainty
  std::string comment;                  ///< the table's '#' lines (provenance, conditions)
  std::string conditions;               ///< the last '#' line: what the table was measured for
};

/// Parses the CSV (header s_sf_over_s_ff,theta_deg,u_deg; '#' comments). Throws std::invalid_argument
/// naming `name` and the line for a malformed table, fewer than 2 rows, or a theta that does not
/// fall strictly as the ratio rises (the inverse would not be unique).
AngleCalibration parse_angle_calibration(const std::string& text, const std::string& name);

/// The shipped table (data/contact-angle-calibration.csv at build time).
const AngleCalibration& angle_calibration();

struct RatioForAngle {
  double ratio = 0.0, error = 0.0;  ///< s_sf/s_ff and its uncertainty (theta's u through the local slope)
};
/// Linear interpolation of the inverse; throws std::invalid_argument when theta is outside the
/// table's range (naming the range).
RatioForAngle ratio_for_angle(const AngleCalibration& c, double theta_deg);

/// theta (degrees) and its uncertainty at s_sf/s_ff = ratio: linear interpolation of the table (the
/// forward direction). Throws std::invalid_argument outside the table's range.
struct AngleForRatio {
  double theta = 0.0, u = 0.0;
};
AngleForRatio angle_for_ratio(const AngleCalibration& c, double ratio);

/// The surface tension of the flat slab against s_ff (`pfsph verify young-laplace`, full mode),
/// shipped as data/surface-tension-calibration.csv (header s_ff,sigma,u_stat,u_sys) and compiled in.
struct SigmaCalibration {
  std::vector<double> s_ff, sigma, u_stat, u_sys;
  std::string comment;
};
/// Throws std::invalid_argument naming `name` and the line for a malformed table, fewer than 2 rows
/// or an s_ff that does not rise from row to row.
SigmaCalibration parse_sigma_calibration(const std::string& text, const std::string& name);
const SigmaCalibration& sigma_calibration();
struct SigmaForSff {
  double sigma = 0.0, u = 0.0;  ///< u: statistical and systematic combined
};
/// Linear interpolation; throws std::invalid_argument outside the table's s_ff range.
SigmaForSff sigma_for_sff(const SigmaCalibration& c, double s_ff);

}  // namespace pfsph::io
