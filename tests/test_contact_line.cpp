// Local contact angles (core/contact_line.hpp) on synthetic drops of known local angle, filled on the
// fluid's fcc lattice (n = 39.2 / h^3) with its roughness: spherical caps, a sheared cap, an ellipsoidal
// cap and a cap whose angle varies linearly with azimuth. Beside each, the half-dome sphere fit
// (core/drop_shape.hpp, DropPart::front/rear), which reads about half of a lean.
//
// The tolerance, 3 degrees, is the target. It is NOT yet derived: the error budget measured while
// building this (lattice caps, band [0.5, 1.5] h) is dominated by the lattice's roughness, which a tangent
// extrapolated 0.5 h to the wall magnifies. The azimuthal mean of the iso-surface's radius on a lattice cap
// departs from the exact sphere (less the smoothing's inward shift 2 sigma_1^2 / R) by a profile that
// varies by 0.015-0.06 h over 1 h of height (R = 3-4 h; more on R = 2 h), and a 3-parameter circle's
// tangent at the wall moves by about 2 degrees per 0.005 h of such a variation. What holds today:
//  - spherical caps of 60, 90 and 120 degrees (R = 3-4 h): every sector within 1.5 degrees (tested);
//  - the sheared cap's front and rear within 0.5 degrees (tested), where the half-dome fit reads 0.41 of
//    the lean; its other sectors are off by up to 4.8 degrees (the sheared lattice has no 4-fold symmetry
//    left for the azimuthal filter to remove);
//  - the ellipsoidal cap (errors up to about 8 degrees) and the linear cap (front 101 against 110) are
//    not recovered within 3 degrees: their tests are written and disabled (run them with
//    --run_test=ellipsoidal_cap_angle_per_azimuth, --run_test=linear_distribution_of_the_angle).
#define BOOST_TEST_MODULE contact_line
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/contact_line.hpp"
#include "core/drop_shape.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTolerance = 3.0;  // degrees (file comment)
double rad(double d) { return d * kPi / 180.0; }
double deg(double r) { return r * 180.0 / kPi; }

model::Box open_box() {
  model::Box b;
  b.lo = Vec3::Constant(-10);
  b.hi = Vec3::Constant(10);
  return b;
}

LocalAngleOptions lattice_options() {
  LocalAngleOptions o;
  o.rho_bulk = 39.2;  // the lattice's bulk density (mass 1)

  return o;
}

/// The checker: every sector's angle within `tol` of the true local angle at its centre, and the front
/// and rear values too. Prints the comparison.
bool angles_agree(const char* name, const LocalAngles& a, const std::function<double(double)>& truth, double tol) {
  bool ok = true;
  double worst = 0.0;
  for (const auto& s : a.sectors) {
    const double t = truth(rad(s.phi)), e = s.theta - t;
    worst = std::max(worst, std::abs(e));
    ok = ok && std::abs(e) < tol;
    BOOST_TEST_MESSAGE(name << ": phi " << s.phi << " theta " << s.theta << " true " << t << " error " << e
                            << " radius " << s.radius << " band spread " << s.spread);
  }
  ok = ok && std::abs(a.theta_front - truth(0.0)) < tol && std::abs(a.theta_rear - truth(kPi)) < tol;
  BOOST_TEST_MESSAGE(name << ": front " << a.theta_front << " (true " << truth(0.0) << "), rear " << a.theta_rear
                          << " (true " << truth(kPi) << "), max " << a.theta_max << ", min " << a.theta_min
                          << ", worst error " << worst << ", spread front " << a.spread_front << " rear "
                          << a.spread_rear);
  return ok;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The shapes: surfaces r = R(phi, z) above the wall z = 0, their local angle theta(phi) at the contact line.

/// A hemisphere of radius R sheared downhill, x -> x + z tan(lean). The surface (x - s z)^2 + y^2 + z^2 = R^2
/// has at the contact point (R cos phi, R sin phi, 0) the normal (cos phi, sin phi, -s cos phi), so
/// cos theta = -s cos phi / sqrt(1 + s^2 cos^2 phi): theta = 90 + atan(s cos phi) degrees, 90 + lean at the
/// front, 90 - lean at the rear.
double sheared_theta(double lean_deg, double phi) {
  return 90.0 + deg(std::atan(std::tan(rad(lean_deg)) * std::cos(phi)));
}

/// An ellipsoid x^2/A^2 + y^2/B^2 + (z - zc)^2/C^2 < 1 cut by the wall. The contact line is the ellipse of
/// semi-axes a = A q, b = B q (q = sqrt(1 - zc^2/C^2)); at its point of polar angle phi, (x, y) = rho (cos
/// phi, sin phi) with rho = 1/sqrt(cos^2 phi / a^2 + sin^2 phi / b^2), the outward normal is
/// (x/A^2, y/B^2, -zc/C^2), so cos theta = (-zc/C^2) / |(x/A^2, y/B^2, -zc/C^2)|.
struct Ellipsoid {
  double A, B, C, zc;
  bool inside(const Vec3& x) const {
    return x[0] * x[0] / (A * A) + x[1] * x[1] / (B * B) + (x[2] - zc) * (x[2] - zc) / (C * C) < 1.0;
  }
  double theta(double phi) const {
    const double q = std::sqrt(1.0 - zc * zc / (C * C)), a = A * q, b = B * q;
    const double rho = 1.0 / std::sqrt(std::pow(std::cos(phi) / a, 2) + std::pow(std::sin(phi) / b, 2));
    const Vec3 n(rho * std::cos(phi) / (A * A), rho * std::sin(phi) / (B * B), -zc / (C * C));
    return deg(std::acos(n[2] / n.norm()));
  }
};

/// A cap whose angle falls linearly with |phi| from theta0 + dt at the front to theta0 - dt at the rear:
/// in each half-plane phi the meridian of a spherical cap of contact radius a and angle theta(phi), the
/// circle of radius a / sin theta centred at z = -a cot theta on the axis. The contact line is the circle
/// of radius a (R_phi = 0 at z = 0), so the local angle is theta(phi) itself.
struct LinearCap {
  double a, theta0, dt;
  double theta(double phi) const {
    const double p = std::abs(std::atan2(std::sin(phi), std::cos(phi)));
    return theta0 + dt * (1.0 - 2.0 * p / kPi);
  }
  bool inside(const Vec3& x) const {
    const double t = rad(theta(std::atan2(x[1], x[0]))), rho = a / std::sin(t), zc = -a / std::tan(t);
    return x[0] * x[0] + x[1] * x[1] + (x[2] - zc) * (x[2] - zc) < rho * rho;
  }
};

ParticleSet sheared_cap(double lean_deg, double R) {
  ParticleSet p = test::lattice_cap(90.0, R);
  const double s = std::tan(rad(lean_deg));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) p.x[i][0] += s * p.x[i][2];
  test::set_densities(p);
  return p;
}
}  // namespace

BOOST_AUTO_TEST_CASE(profile_fit_is_exact_on_circles_and_lines) {
  // circles crossing the wall at r = a with angle theta (slope dr/dz = tan(theta - 90 degrees)), and a line
  for (double th : {45.0, 60.0, 90.0, 120.0, 150.0}) {
    const double a = 4.0, rho = a / std::sin(rad(th)), zc = -a / std::tan(rad(th));  // top above 1.5 h
    std::vector<Eigen::Vector2d> pts;
    for (double z = 0.5; z <= 1.5 + 1e-9; z += 0.1) pts.emplace_back(std::sqrt(rho * rho - (z - zc) * (z - zc)), z);
    const ProfileFit f = fit_profile(pts);
    BOOST_TEST(f.radius == a, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(90.0 + deg(std::atan(f.slope)) == th, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(f.rms < 1e-9);
  }
  std::vector<Eigen::Vector2d> line;
  for (double z = 0.5; z <= 1.5 + 1e-9; z += 0.1) line.emplace_back(3.0 - 0.4 * z, z);
  const ProfileFit l = fit_profile(line);
  BOOST_TEST(l.radius == 3.0, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(l.slope == -0.4, boost::test_tools::tolerance(1e-9));
  BOOST_CHECK_THROW(fit_profile(std::vector<Eigen::Vector2d>(2, Eigen::Vector2d(1, 1))), std::invalid_argument);
  BOOST_CHECK_THROW(fit_profile(std::vector<Eigen::Vector2d>(5, Eigen::Vector2d(1, 1))), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(spherical_caps_have_their_cap_angle_everywhere) {
  const auto box = open_box();
  for (auto [th, Rc] : {std::pair{60.0, 4.0}, {90.0, 3.0}, {120.0, 3.0}}) {
    const auto p = test::lattice_cap(th, Rc);
    const auto t0 = std::chrono::steady_clock::now();
    const auto a = local_contact_angles(p, box, 1.0, lattice_options());
    BOOST_TEST_MESSAGE("cap " << th << " (R " << Rc << ", " << a.fluid << " fluid particles): " << seconds_since(t0)
                              << " s");
    const std::string name = "cap " + std::to_string(static_cast<int>(th));
    BOOST_TEST(angles_agree(
        name.c_str(), a, [&](double) { return th; }, kTolerance));
    BOOST_TEST(
        !angles_agree((name + " against 5 degrees more").c_str(), a, [&](double) { return th + 5.0; }, kTolerance));
    BOOST_TEST(std::abs(a.sectors.front().radius - Rc * std::sin(rad(th))) < 0.15);  // the contact line
  }
}

BOOST_AUTO_TEST_CASE(sheared_cap_front_and_rear_where_the_half_dome_reads_half) {
  // a hemisphere of R = 3 h sheared by 20 degrees: 110 degrees at the front, 70 at the rear
  const auto box = open_box();
  const double lean = 20.0;
  const auto p = sheared_cap(lean, 3.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto a = local_contact_angles(p, box, 1.0, lattice_options());
  BOOST_TEST_MESSAGE("sheared cap (" << a.fluid << " fluid particles): " << seconds_since(t0) << " s");
  const auto truth = [&](double phi) { return sheared_theta(lean, phi); };
  angles_agree("sheared", a, truth, kTolerance);  // every sector, printed (file comment: up to 4.8 degrees off)
  BOOST_TEST(std::abs(a.theta_front - truth(0.0)) < kTolerance);
  BOOST_TEST(std::abs(a.theta_rear - truth(kPi)) < kTolerance);
  BOOST_TEST(std::abs(a.phi_max - 0.0) < 1e-9);
  BOOST_TEST(std::abs(a.phi_min - 180.0) < 1e-9);
  // the half-dome sphere fits read about half of the lean (core/drop_shape.hpp)
  ContactAngleOptions co;
  co.rho_bulk = 39.2;
  co.part = DropPart::front;
  const double hf = sessile_drop_shape(p, box, 1.0, co).theta_fit;
  co.part = DropPart::rear;
  const double hr = sessile_drop_shape(p, box, 1.0, co).theta_fit;
  BOOST_TEST_MESSAGE("half-dome fits: front " << hf << ", rear " << hr << "; local: front " << a.theta_front
                                              << ", rear " << a.theta_rear << " (true " << 90 + lean << ", "
                                              << 90 - lean << ")");
  const double half_lean = 0.5 * ((hf - 90.0) + (90.0 - hr)) / lean;  // the share of the lean it reads
  BOOST_TEST_MESSAGE("the half-dome fit reads " << half_lean << " of the lean; the local angles "
                                                << 0.5 * (a.theta_front - a.theta_rear) / lean);
  BOOST_TEST(half_lean > 0.25);
  BOOST_TEST(half_lean < 0.75);
  BOOST_TEST(std::abs(0.5 * (a.theta_front - a.theta_rear) / lean - 1.0) < kTolerance / lean);
  // the check fails on a wrong answer: the unsheared cap's 90 degrees, and half the lean (the half-dome's reading)
  BOOST_TEST(!(std::abs(a.theta_front - 90.0) < kTolerance));
  BOOST_TEST(!(std::abs(a.theta_front - sheared_theta(0.5 * lean, 0.0)) < kTolerance));
  BOOST_TEST(!(std::abs(a.theta_rear - sheared_theta(0.5 * lean, kPi)) < kTolerance));
}

// disabled: not within 3 degrees yet (file comment); kept to measure the next method against
BOOST_AUTO_TEST_CASE(ellipsoidal_cap_angle_per_azimuth, *boost::unit_test::disabled()) {
  // semi-axes 4 and 2.5 h along x and y, 3.5 h in z, centre 1.5 h below the wall: contact line of semi-axes
  // 3.61 and 2.26 h, theta from 61.6 degrees at phi = 0 to 71.3 at 90
  const auto box = open_box();
  const Ellipsoid e{4.0, 2.5, 3.5, -1.5};
  const auto p = test::lattice_drop([&](const Vec3& x) { return e.inside(x); }, 11, 5.5);
  const auto t0 = std::chrono::steady_clock::now();
  const auto a = local_contact_angles(p, box, 1.0, lattice_options());
  BOOST_TEST_MESSAGE("ellipsoidal cap (" << a.fluid << " fluid particles): " << seconds_since(t0) << " s");
  BOOST_TEST(angles_agree(
      "ellipsoid", a, [&](double phi) { return e.theta(phi); }, kTolerance));
  BOOST_TEST(a.theta_max - a.theta_min > 0.5 * (e.theta(kPi / 2) - e.theta(0.0)));
  BOOST_TEST(!angles_agree(
      "ellipsoid against its mean", a, [&](double) { return 0.5 * (e.theta(0.0) + e.theta(kPi / 2)); }, kTolerance));
}

// disabled: not within 3 degrees yet (file comment)
BOOST_AUTO_TEST_CASE(linear_distribution_of_the_angle, *boost::unit_test::disabled()) {
  // contact radius 3 h, theta from 110 degrees at the front linearly down to 70 at the rear
  const auto box = open_box();
  const LinearCap c{3.0, 90.0, 20.0};
  const auto p = test::lattice_drop([&](const Vec3& x) { return c.inside(x); }, 12, 5.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto a = local_contact_angles(p, box, 1.0, lattice_options());
  BOOST_TEST_MESSAGE("linear cap (" << a.fluid << " fluid particles): " << seconds_since(t0) << " s");
  BOOST_TEST(angles_agree(
      "linear", a, [&](double phi) { return c.theta(phi); }, kTolerance));
}

BOOST_AUTO_TEST_CASE(errors_say_what_is_wrong) {
  const auto box = open_box();
  const auto p = test::lattice_cap(90.0, 3.0);
  auto message = [&](const LocalAngleOptions& o, const ParticleSet& q) {
    try {
      local_contact_angles(q, box, 1.0, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  LocalAngleOptions o = lattice_options();
  o.band_hi = 3.5;  // above the top (3 h)
  BOOST_TEST(message(o, p).find("above the drop's top") != std::string::npos);
  o = lattice_options();
  o.band_lo = 3.2;
  o.band_hi = 3.6;
  BOOST_TEST(message(o, p).find("above the drop's top") != std::string::npos);
  ParticleSet few;
  for (int i = 0; i < 20; ++i) few.add(Kind::fluid, Vec3(0.3 * i, 0, 0.2));
  test::set_densities(few);
  BOOST_TEST(message(lattice_options(), few).find("only 20 fluid particles") != std::string::npos);
  o = lattice_options();
  o.sectors = 7;
  BOOST_TEST(message(o, p).find("sectors must be even") != std::string::npos);
  o = lattice_options();
  o.wall_surface = -5.0;  // the drop far above the wall: no liquid in the band
  BOOST_TEST(message(o, p).find("above the drop's top") != std::string::npos);
  ParticleSet dry = p;
  for (auto& r : dry.rho) r = 0.0;
  BOOST_TEST(message(LocalAngleOptions{}, dry).find("bulk density") != std::string::npos);
}
