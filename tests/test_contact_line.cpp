// Local contact angles (core/contact_line.hpp) on synthetic drops of known local angle: spherical caps,
// a sheared cap, an ellipsoidal cap and a cap whose angle varies linearly with azimuth. Beside them, the
// half-dome sphere fit (core/drop_shape.hpp, DropPart::front/rear), which reads about half of a lean.
//
// Two fills of each shape, because a lattice fill has two errors that are not the measure's:
//  - a near-continuum fill (the fluid lattice 3 times finer, 27 times the particles): what is left is the
//    method's own error (the band's extrapolation, the mean profile's circle, the deviation's model);
//  - the fluid's own lattice (n = 39.2 / h^3), K fills shifted in x and y by random fractions of the
//    lattice constant: the shape's surface falls between the lattice's layers at a different place in
//    each fill (commensurability), which moves the smoothed surface by up to half a layer spacing
//    (0.117 h) over patches parallel to a lattice plane. One fill is then off by 5-11 degrees in its
//    worst sector (measured: printed below); the mean over fills, as over a simulation's frames, is the
//    method's error plus a statistical one.
// The tolerance, 3 degrees, is the target for the method's error: on the fine fill every sector
// within 3; on the lattice fills every sector's mean within 3 + 3 SE (SE = the sector's standard deviation
// over the K fills / sqrt K, the statistical error of that mean; the fills are deterministic, so the
// check is too). Checkers are tested to fail: 5 degrees more than the truth, the ellipsoid's mean angle
// everywhere, and the measure as it was before 2026-12-24 (Deviation::line, no mirror images, band
// [0.5, 1.5] h) on the fine ellipsoid and linear cap, which it misreads by 10 and 6 degrees.
//
// Instrumented builds (PFSPH_INSTRUMENTED: coverage, sanitizers) fill fewer shapes and offsets.
#define BOOST_TEST_MODULE contact_line
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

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

/// A shape of known local angle, and the lattice cells (n) and plate radius that hold it.
struct Shape {
  std::string name;
  std::function<bool(const Vec3&)> inside;
  std::function<double(double)> truth;  ///< theta(phi), degrees
  int n = 0;
  double plate = 0.0;
  double contact_radius = std::nan("");  ///< the contact line's radius where it is a circle (the spherical caps)
};

[[maybe_unused]] Shape spherical_cap(double th, double Rc) {
  const double zc = -Rc * std::cos(rad(th));
  std::ostringstream name;
  name << "cap " << th << " (R " << Rc << " h)";
  return {name.str(),
          [=](const Vec3& x) { return (x - Vec3(0, 0, zc)).norm() < Rc; },
          [=](double) { return th; },
          static_cast<int>(std::ceil((Rc + 1.0) / test::kFluidLattice)) + 1,
          Rc + 1.5,
          Rc * std::sin(rad(th))};
}

/// A hemisphere of R = 3 h sheared by 20 degrees (110 at the front, 70 at the rear), filled on the lattice
/// (the lattice itself is not sheared, as in a simulated drop).
constexpr double kLean = 20.0;
Shape sheared_cap() {
  const double s = std::tan(rad(kLean));
  return {"sheared cap", [=](const Vec3& x) { return Vec3(x[0] - s * x[2], x[1], x[2]).norm() < 3.0; },
          [](double phi) { return sheared_theta(kLean, phi); }, 9, 4.5};
}

/// Semi-axes 4 and 2.5 h along x and y, 3.5 h in z, centre 1.5 h below the wall: contact line of semi-axes
/// 3.61 and 2.26 h, top 2 h above the wall, theta from 61.6 degrees at phi = 0 to 71.3 at 90.
constexpr Ellipsoid kEllipsoid{4.0, 2.5, 3.5, -1.5};
Shape ellipsoidal_cap() {
  return {"ellipsoidal cap", [](const Vec3& x) { return kEllipsoid.inside(x); },
          [](double phi) { return kEllipsoid.theta(phi); }, 11, 5.5};
}

/// Contact radius 3 h, theta from 110 degrees at the front linearly down to 70 at the rear.
constexpr LinearCap kLinear{3.0, 90.0, 20.0};
[[maybe_unused]] Shape linear_cap() {
  return {"linear cap", [](const Vec3& x) { return kLinear.inside(x); }, [](double phi) { return kLinear.theta(phi); },
          12, 5.0};
}

/// Every shape, or in instrumented builds (-O0) the ellipsoidal cap, the hardest for the measure.
std::vector<Shape> shapes() {
#ifdef PFSPH_INSTRUMENTED
  return {ellipsoidal_cap()};
#else
  return {spherical_cap(60.0, 4.0),
          spherical_cap(90.0, 3.0),
          spherical_cap(120.0, 3.0),
          spherical_cap(90.0, 2.0),
          spherical_cap(120.0, 2.5),  // the critical-angle case's small drops
          sheared_cap(),
          ellipsoidal_cap(),
          linear_cap()};
#endif
}

constexpr int kFine = 3;  ///< the near-continuum fill: the fluid lattice 3 times finer

/// The local angles of a shape filled on the lattice, shifted by `shift` (x, y) or `refine` times finer.
LocalAngles measure(const Shape& s, const LocalAngleOptions& o, const Vec3& shift = Vec3::Zero(), int refine = 1) {
  const auto p = test::lattice_drop(s.inside, s.n, s.plate, shift, refine);
  return local_contact_angles(p, open_box(), 1.0 / (refine * refine * refine), o);
}

/// The offsets of the lattice fills: K shifts uniform in [0, a)^2, a seeded generator (deterministic).
std::vector<Vec3> lattice_shifts(int K) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, test::kFluidLattice);
  std::vector<Vec3> out;
  for (int k = 0; k < K; ++k) out.emplace_back(u(rng), u(rng), 0.0);
  return out;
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

BOOST_AUTO_TEST_CASE(method_error_on_near_continuum_fills) {
  // every shape on the fine fill: every sector within 3 degrees (file comment); the ellipsoid's and the
  // linear cap's measures kept for the checks below
  std::map<std::string, LocalAngles> measured;
  for (const auto& s : shapes()) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto a = measure(s, lattice_options(), Vec3::Zero(), kFine);
    BOOST_TEST_MESSAGE(s.name << " (fine fill, " << a.fluid << " particles): " << seconds_since(t0) << " s");
    BOOST_TEST(angles_agree(s.name.c_str(), a, s.truth, kTolerance), s.name);
    BOOST_TEST(!angles_agree((s.name + " against 5 degrees more").c_str(), a,
                             [&](double phi) { return s.truth(phi) + 5.0; }, kTolerance),
               s.name);
    if (std::isfinite(s.contact_radius))  // the contact line of a spherical cap: Rc sin theta
      BOOST_TEST(std::abs(a.sectors.front().radius - s.contact_radius) < 0.05, s.name);
    measured[s.name] = a;
  }
  // the ellipsoid's angles vary: its mean angle everywhere is a wrong answer
  const auto& e = measured.at("ellipsoidal cap");
  BOOST_TEST(e.theta_max - e.theta_min > 0.5 * (kEllipsoid.theta(kPi / 2) - kEllipsoid.theta(0.0)));
  BOOST_TEST(!angles_agree(
      "ellipsoid against its mean", e,
      [&](double) { return 0.5 * (kEllipsoid.theta(0.0) + kEllipsoid.theta(kPi / 2)); }, kTolerance));
  // the measure before 2026-12-24 misreads the ellipsoid and the linear cap (10 and 6 degrees)
  LocalAngleOptions old = lattice_options();
  old.deviation = Deviation::line;
  old.mirror = false;
  old.band_lo = 0.5;
  old.band_hi = 1.5;
  for (const auto& s : shapes()) {
    if (s.name != "ellipsoidal cap" && s.name != "linear cap") continue;
    old.shape_hi = measured.at(s.name).top - 0.5;  // the old default: the drop's top less h/2
    BOOST_TEST(!angles_agree((s.name + ", the old measure").c_str(), measure(s, old, Vec3::Zero(), kFine), s.truth,
                             kTolerance),
               s.name);
  }
#ifndef PFSPH_INSTRUMENTED
  // the band's bottom (core/contact_line.hpp, "mirror images and band from 0.3 h"): lower, the wedge between
  // the interface and its image rounds the iso-surface, and the 120-degree cap reads further off
  const Shape c120 = spherical_cap(120.0, 3.0);
  LocalAngleOptions low = lattice_options();
  low.band_lo = 0.2;
  low.band_hi = 1.2;
  const double e_low = measure(c120, low, Vec3::Zero(), kFine).theta_front - 120.0;
  const double e_default = measured.at(c120.name).theta_front - 120.0;
  BOOST_TEST_MESSAGE("cap 120 (R 3 h), fine fill: band from 0.2 h " << e_low << " degrees, from 0.3 h " << e_default);
  BOOST_TEST(std::abs(e_low) > std::abs(e_default) + 1.0);
#endif
}

BOOST_AUTO_TEST_CASE(lattice_fills_mean_over_offsets) {
  // K fills on the fluid's own lattice at random shifts: each sector's mean error within 3 + 3 SE
#ifdef PFSPH_INSTRUMENTED
  const int K = 4;
#else
  const int K = 16;
#endif
  const auto shifts = lattice_shifts(K);
  const LocalAngleOptions o = lattice_options();
  for (const auto& s : shapes()) {
    std::vector<std::vector<double>> err(static_cast<std::size_t>(o.sectors));
    double worst_fill = 0.0;
    for (const auto& d : shifts) {
      const auto a = measure(s, o, d);
      for (int k = 0; k < o.sectors; ++k) {
        const auto& sec = a.sectors[static_cast<std::size_t>(k)];
        const double e = sec.theta - s.truth(rad(sec.phi));
        err[static_cast<std::size_t>(k)].push_back(e);
        worst_fill = std::max(worst_fill, std::abs(e));
      }
    }
    double worst_mean = 0.0, worst_se = 0.0;
    bool ok = true;
    for (int k = 0; k < o.sectors; ++k) {
      const auto& e = err[static_cast<std::size_t>(k)];
      double m = 0.0, v = 0.0;
      for (double x : e) m += x / K;
      for (double x : e) v += (x - m) * (x - m) / (K - 1);
      const double se = std::sqrt(v / K);
      ok = ok && std::abs(m) < kTolerance + 3.0 * se;
      if (std::abs(m) > worst_mean) {
        worst_mean = std::abs(m);
        worst_se = se;
      }
      BOOST_TEST_MESSAGE(s.name << ": phi " << 360.0 * k / o.sectors << " mean error " << m << " SE " << se << " (" << K
                                << " fills)");
    }
    BOOST_TEST_MESSAGE(s.name << ": worst sector mean " << worst_mean << " (SE " << worst_se << "), worst single fill "
                              << worst_fill);
    BOOST_TEST(ok, s.name);
    // one fill misses the 3 degrees (the file comment's lattice error): if the measure ever read single fills
    // within the target, the comment's advice to average frames would be stale
    BOOST_TEST(worst_fill > kTolerance, s.name);
  }
}

BOOST_AUTO_TEST_CASE(sheared_cap_front_and_rear_where_the_half_dome_reads_half) {
  // the fine fill of the sheared hemisphere: 110 degrees at the front, 70 at the rear
  const auto box = open_box();
  const Shape sh = sheared_cap();
  const auto a = measure(sh, lattice_options(), Vec3::Zero(), kFine);
  BOOST_TEST(std::abs(a.theta_front - sh.truth(0.0)) < kTolerance);
  BOOST_TEST(std::abs(a.theta_rear - sh.truth(kPi)) < kTolerance);
  BOOST_TEST(std::abs(a.phi_max - 0.0) < 1e-9);
  BOOST_TEST(std::abs(a.phi_min - 180.0) < 1e-9);
  // the half-dome sphere fits read about half of the lean (core/drop_shape.hpp), on the lattice fill (they
  // pick surface particles by their summed densities)
  const auto p = test::lattice_drop(sh.inside, sh.n, sh.plate);
  ContactAngleOptions co;
  co.rho_bulk = 39.2;
  co.part = DropPart::front;
  const double hf = sessile_drop_shape(p, box, 1.0, co).theta_fit;
  co.part = DropPart::rear;
  const double hr = sessile_drop_shape(p, box, 1.0, co).theta_fit;
  BOOST_TEST_MESSAGE("half-dome fits: front " << hf << ", rear " << hr << "; local: front " << a.theta_front
                                              << ", rear " << a.theta_rear << " (true " << 90 + kLean << ", "
                                              << 90 - kLean << ")");
  const double half_lean = 0.5 * ((hf - 90.0) + (90.0 - hr)) / kLean;  // the share of the lean it reads
  BOOST_TEST_MESSAGE("the half-dome fit reads " << half_lean << " of the lean; the local angles "
                                                << 0.5 * (a.theta_front - a.theta_rear) / kLean);
  BOOST_TEST(half_lean > 0.25);
  BOOST_TEST(half_lean < 0.75);
  BOOST_TEST(std::abs(0.5 * (a.theta_front - a.theta_rear) / kLean - 1.0) < kTolerance / kLean);
  // the check fails on a wrong answer: the unsheared cap's 90 degrees, and half the lean (the half-dome's reading)
  BOOST_TEST(!(std::abs(a.theta_front - 90.0) < kTolerance));
  BOOST_TEST(!(std::abs(a.theta_front - sheared_theta(0.5 * kLean, 0.0)) < kTolerance));
  BOOST_TEST(!(std::abs(a.theta_rear - sheared_theta(0.5 * kLean, kPi)) < kTolerance));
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
