// Sliding drops (issue 7): the measurements of sliding/measure.hpp on synthetic particle sets and
// series of known answer, the dimensionless groups and the GSL fit, the calibration tables, and the
// sweep's expansion, bookkeeping (done runs are not redone, failures are kept, an interrupted run
// resumes to the same result), manifest and collect step on a tiny scene. Every checker is also shown
// to reject a wrong answer.
#define BOOST_TEST_MODULE sliding
#include <boost/test/unit_test.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "io/calibration.hpp"
#include "io/checkpoint.hpp"
#include "sliding/dimensionless.hpp"
#include "sliding/measure.hpp"
#include "sliding/sweep.hpp"

using namespace pfsph;
using namespace pfsph::sliding;
namespace fs = std::filesystem;

namespace {

model::Box plate_box(double lx, double ly) {
  model::Box b;
  b.lo = Vec3(0, 0, -1);
  b.hi = Vec3(lx, ly, 6);
  b.periodic = {true, true, false};
  return b;
}

/// Fluid on a 0.3 h grid inside a footprint given by its half-width w(s) at s = x - centre along x,
/// up to height `top` (a flat-topped drop), wrapped into the box; rho = 38.
void add_footprint(ParticleSet& p, const model::Box& box, double cx, double cy, double x_lo, double x_hi,
                   const std::function<double(double)>& half_width, double top) {
  const double d = 0.3;
  for (double s = x_lo + d / 2; s < x_hi; s += d) {
    const double w = half_width(s);
    for (double y = -w + d / 2; y < w; y += d)
      for (double z = 0.15; z < top; z += d) {
        Vec3 x(cx + s, cy + y, z);
        std::array<int, 3> im{0, 0, 0};
        box.wrap(x, im);
        p.add(Kind::fluid, x);
      }
  }
  p.resize_fields();
  for (auto& r : p.rho) r = 38.0;
}

Geometry geometry(const model::Box& b) {
  Geometry g;
  g.box = b;
  return g;
}

}  // namespace

BOOST_AUTO_TEST_CASE(periodic_mean_across_the_boundary) {
  BOOST_TEST(periodic_mean({9.5, 0.5}, 0.0, 10.0, true) == 0.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::abs(periodic_mean({9.5, 0.5}, 0.0, 10.0, true) - 5.0) > 4.0);  // not the plain mean
  BOOST_TEST(periodic_mean({9.5, 0.5}, 0.0, 10.0, false) == 5.0);
  BOOST_CHECK_THROW(periodic_mean({}, 0.0, 10.0, true), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(body_front_and_centre_by_minimum_image) {
  const auto box = plate_box(10.0, 6.0);
  ParticleSet p;
  // a 3 h long block across the periodic boundary at x = 10: from 8.5 to 11.5 (wrapped to 1.5)
  add_footprint(
      p, box, 10.0, 3.0, -1.5, 1.5, [](double) { return 1.0; }, 2.0);
  const std::size_t nb = p.size();
  // a film far behind, below the body height: must not move the body
  for (double x = 3.0; x < 6.0; x += 0.3) p.add(Kind::fluid, Vec3(x, 3.0, 0.15));
  p.resize_fields();
  double ref = 9.0;  // an unwrapped reference near the drop
  const BodySample b = measure_body(p, geometry(box), ref);
  BOOST_TEST(b.count < nb);  // the lowest layer (z = 0.15 < 0.5) is not body
  BOOST_TEST(b.front == 11.35, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(b.rear == 8.65, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(b.com == 10.0, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(ref == b.com);
  // one lap later the same particles read one length on when the reference has moved on
  double ref2 = 19.0;
  BOOST_TEST(measure_body(p, geometry(box), ref2).front == 21.35, boost::test_tools::tolerance(1e-9));
  ParticleSet empty = p;
  for (auto& x : empty.x) x[2] = 0.1;
  BOOST_CHECK_THROW(measure_body(empty, geometry(box), ref), std::runtime_error);
}

namespace {
/// x(t) of a drop released from rest that relaxes to speed v with time constant tau, plus noise.
void relaxing_series(double v, double tau, double noise, std::vector<double>& t, std::vector<double>& x,
                     std::vector<double>& c, double T = 200.0) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, noise);
  for (double s = 0.0; s <= T; s += 0.4) {
    t.push_back(100.0 + s);
    const double xc = v * (s - tau * (1.0 - std::exp(-s / tau)));
    c.push_back(xc);
    x.push_back(xc + 2.0 + n(rng));
  }
}
}  // namespace

BOOST_AUTO_TEST_CASE(steady_interval_of_a_relaxing_drop) {
  std::vector<double> t, x, c;
  relaxing_series(0.02, 15.0, 0.01, t, x, c);
  const SteadyFit f = fit_steady(t, x, c);
  BOOST_TEST(f.steady);
  BOOST_TEST(f.verdict == "steady");
  // the interval starts once the velocity deficit exp(-s/tau) is small: after at least one tau
  BOOST_TEST(f.t_start >= 100.0 + 15.0);
  BOOST_TEST(std::abs(f.v - 0.02) < 3.0 * f.u_v + 0.02 * std::exp(-(f.t_start - 100.0) / 15.0));
  BOOST_TEST(f.u_v > 0.0);
  BOOST_TEST(f.v_early < 0.5 * f.v);  // released from rest
  BOOST_TEST(std::abs(f.v_com - 0.02) < 2e-3);
}

BOOST_AUTO_TEST_CASE(the_steady_interval_waits_for_the_shape) {
  // the centre is steady at once, but the front runs ahead while the drop leans (time constant 30):
  // the interval starts only when the front keeps pace with the centre to 10 %
  std::vector<double> t, x, c;
  for (double s = 0.0; s <= 300.0; s += 0.4) {
    t.push_back(s);
    c.push_back(0.02 * s);
    x.push_back(c.back() + 2.0 + 3.0 * (1.0 - std::exp(-s / 30.0)));
  }
  const SteadyFit f = fit_steady(t, x, c);
  BOOST_TEST(f.steady);
  BOOST_TEST(f.t_start > 0.0);  // over the whole record the front's slope is 0.02 + ~0.005: too fast
  // the definition's promise: the front's velocity over the interval within 10 % of the centre's
  BOOST_TEST(std::abs(f.v - 0.02) <= 0.1 * 0.02);
  // without the lean the whole record is steady
  std::vector<double> x0;
  for (double v : c) x0.push_back(v + 2.0);
  BOOST_TEST(fit_steady(t, x0, c).t_start == 0.0);
}

BOOST_AUTO_TEST_CASE(a_drop_that_keeps_accelerating_has_no_steady_interval) {
  std::vector<double> t, x, c;
  for (double s = 0.0; s <= 200.0; s += 0.4) {
    t.push_back(s);
    c.push_back(1e-4 * s * s);
    x.push_back(c.back() + 2.0);
  }
  const SteadyFit f = fit_steady(t, x, c);
  BOOST_TEST(!f.steady);
  BOOST_TEST(f.verdict == "accelerating");
  // and the checker is not blind: a relaxation far slower than the record also fails
  std::vector<double> t2, x2, c2;
  relaxing_series(0.02, 400.0, 0.0, t2, x2, c2);
  BOOST_TEST(!fit_steady(t2, x2, c2).steady);
  // a front that drifts back (a drop reshaping in place) is not sliding, whatever its curvature
  std::vector<double> t3, x3, c3;
  for (double s = 0.0; s <= 200.0; s += 0.4) {
    t3.push_back(s);
    c3.push_back(0.3 - 1e-5 * s * s);
    x3.push_back(c3.back() + 2.0);
  }
  BOOST_TEST(fit_steady(t3, x3, c3).verdict == "not sliding");
}

BOOST_AUTO_TEST_CASE(a_pinned_drop_and_a_short_record) {
  std::vector<double> t, x, c;
  relaxing_series(1e-4, 15.0, 0.01, t, x, c);  // 0.02 h in 200 t
  const SteadyFit f = fit_steady(t, x, c);
  BOOST_TEST(f.pinned);
  BOOST_TEST(!f.steady);
  std::vector<double> ts(t.begin(), t.begin() + 10), xs(x.begin(), x.begin() + 10), cs(c.begin(), c.begin() + 10);
  BOOST_TEST(fit_steady(ts, xs, cs).verdict == "too short");
  BOOST_CHECK_THROW(fit_steady(t, xs, c), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(shape_classes_of_synthetic_footprints) {
  const auto box = plate_box(20.0, 10.0);
  {  // an ellipse 4 x 4: rounded
    ParticleSet p;
    add_footprint(
        p, box, 10.0, 5.0, -2.0, 2.0, [](double s) { return 2.0 * std::sqrt(std::max(0.0, 1 - s * s / 4)); }, 1.5);
    const Footprint f = analyse_footprint(p, geometry(box));
    BOOST_TEST(std::string(to_string(f.shape)) == "rounded");
    BOOST_TEST(f.aspect == 1.0, boost::test_tools::tolerance(0.1));
    BOOST_TEST(f.rear_width > 0.75);
    BOOST_TEST(f.left == 0u);
    BOOST_TEST(f.rho_bulk == 38.0);
    BOOST_TEST(!f.spans_cell);
    // the same drop in a cell only 4.2 h wide reaches across it (and touches its image)
    ParticleSet q;
    const auto narrow = plate_box(20.0, 4.2);
    add_footprint(
        q, narrow, 10.0, 2.1, -2.0, 2.0, [](double s) { return 2.0 * std::sqrt(std::max(0.0, 1 - s * s / 4)); }, 1.5);
    BOOST_TEST(analyse_footprint(q, geometry(narrow)).spans_cell);
  }
  {  // front half an ellipse, rear half a triangle (a corner): cornered
    ParticleSet p;
    add_footprint(
        p, box, 10.0, 5.0, -3.0, 2.0,
        [](double s) { return s >= 0 ? 2.0 * std::sqrt(std::max(0.0, 1 - s * s / 4)) : 2.0 * (1 + s / 3.0); }, 1.5);
    const Footprint f = analyse_footprint(p, geometry(box));
    BOOST_TEST(std::string(to_string(f.shape)) == "cornered");
    BOOST_TEST(f.rear_width < 0.7);
    BOOST_TEST(f.tail > 2.0);  // the widest slab is near the centre, 3 h from the rear
  }
  {  // an ellipse 8 x 3: a rivulet
    ParticleSet p;
    add_footprint(
        p, box, 10.0, 5.0, -4.0, 4.0, [](double s) { return 1.5 * std::sqrt(std::max(0.0, 1 - s * s / 16)); }, 1.5);
    const Footprint f = analyse_footprint(p, geometry(box));
    BOOST_TEST(std::string(to_string(f.shape)) == "rivulet");
    BOOST_TEST(f.aspect > 2.0);
  }
}

BOOST_AUTO_TEST_CASE(trailing_film_volume_and_coverage) {
  const auto box = plate_box(20.0, 10.0);
  ParticleSet p;
  add_footprint(
      p, box, 10.0, 5.0, -2.0, 2.0, [](double s) { return 2.0 * std::sqrt(std::max(0.0, 1 - s * s / 4)); }, 1.5);
  const std::size_t n_drop = p.size();
  // a one-layer film 2 h wide from 2 to 6.5 h behind the drop's centre (the rear is at -2, the rim 1 h)
  std::size_t n_film = 0;
  for (double x = 10.0 - 6.5; x < 10.0 - 3.1; x += 0.3)
    for (double y = 4.0; y < 6.0; y += 0.3, ++n_film) p.add(Kind::fluid, Vec3(x, y, 0.15));
  p.resize_fields();
  for (auto& r : p.rho) r = 38.0;
  const Footprint f = analyse_footprint(p, geometry(box));
  BOOST_TEST(f.left == n_film);
  BOOST_TEST(f.drop == n_drop);
  BOOST_TEST(f.left_volume == static_cast<double>(n_film) / 38.0, boost::test_tools::tolerance(1e-12));
  // thickness: the film's volume over the 0.5 h columns it covers (about 3.4 x 2 h): ~ n/38 / 7
  BOOST_TEST(f.left_thickness > 0.5 * static_cast<double>(n_film) / 38.0 / 9.0);
  BOOST_TEST(f.left_thickness < static_cast<double>(n_film) / 38.0 / 5.0);
  BOOST_TEST(f.coverage > 0.0);
  BOOST_TEST(f.coverage < 0.2);
  // on a prewetted plate the film is not "left behind": only the body is the drop
  Geometry wet = geometry(box);
  wet.film = 0.3;
  const Footprint w = analyse_footprint(p, wet);
  BOOST_TEST(w.drop == w.body);
}

BOOST_AUTO_TEST_CASE(dimensionless_groups_by_hand) {
  const Groups g = groups(0.3, {0.03, 0.003}, {0.25, 0.0}, 38.0, 8e-4, {33.5, 0.0}, 30.0);
  BOOST_TEST(g.Ca.value == 0.3 * 0.03 / 0.25, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(g.Ca.u == 0.1 * g.Ca.value, boost::test_tools::tolerance(1e-12));  // 10 % of v, sigma exact
  BOOST_TEST(g.Bo.value == 38.0 * 8e-4 * std::pow(33.5, 2.0 / 3.0) / 0.25, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(g.Bo_sin.value == 0.5 * g.Bo.value, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g.Re.value == 38.0 * 0.03 * std::cbrt(33.5) / 0.3, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(g.Ca_stat.u == g.Ca.u, boost::test_tools::tolerance(1e-12));
  const Groups h = groups(0.3, {0.03, 0.0}, {0.25, 0.025}, 38.0, 8e-4, {33.5, 0.0}, 30.0);
  BOOST_TEST(h.Ca.u == 0.1 * h.Ca.value, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(h.Ca_stat.u == 0.0);  // sigma's part is not statistical
  BOOST_TEST(h.Bo.u == 0.1 * h.Bo.value, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(h.Re.u == 0.0);
  // V's uncertainty at fixed mass rho V: Bo ~ V^(-1/3), Re ~ V^(-2/3); checked by finite differences
  const double eps = 1e-6;
  const Groups lo = groups(0.3, {0.03, 0.0}, {0.25, 0.0}, 38.0 / (1 - eps), 8e-4, {33.5 * (1 - eps), 0.0}, 30.0);
  const Groups hi = groups(0.3, {0.03, 0.0}, {0.25, 0.0}, 38.0 / (1 + eps), 8e-4, {33.5 * (1 + eps), 0.0}, 30.0);
  const Groups k = groups(0.3, {0.03, 0.0}, {0.25, 0.0}, 38.0, 8e-4, {33.5, 0.1 * 33.5}, 30.0);
  BOOST_TEST(k.Bo.u == std::abs(hi.Bo.value - lo.Bo.value) / (2 * eps) * 0.1, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(k.Re.u == std::abs(hi.Re.value - lo.Re.value) / (2 * eps) * 0.1, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(k.Bo.u == k.Bo.value * 0.1 / 3.0, boost::test_tools::tolerance(1e-9));
  BOOST_CHECK_THROW(groups(0.0, {0.03, 0.0}, {0.25, 0.0}, 38.0, 8e-4, {33.5, 0.0}, 30.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(weighted_line_fit) {
  // Ca = 0.05 Bo sin(a) - 0.01 exactly
  std::vector<double> x{0.3, 0.5, 0.7, 0.9, 1.2}, y, u(5, 1e-3);
  for (double v : x) y.push_back(0.05 * v - 0.01);
  const LineFit f = fit_line(x, y, u);
  BOOST_TEST(f.slope == 0.05, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(-f.intercept == 0.01, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(f.r2 == 1.0, boost::test_tools::tolerance(1e-12));
  // scatter larger than the errors: chi2/dof > 1 and the parameter errors grow with it
  std::vector<double> y2 = y;
  y2[1] += 0.01;
  y2[3] -= 0.01;
  const LineFit g = fit_line(x, y2, u);
  BOOST_TEST(g.chi2_dof > 10.0);
  BOOST_TEST(g.r2 < 0.99);
  BOOST_TEST(g.u_slope == f.u_slope * std::sqrt(g.chi2_dof), boost::test_tools::tolerance(1e-9));
  BOOST_TEST(std::abs(g.residuals[1]) > 0.005);
  // the weights matter: an outlier with a large error moves the fit little, with a small one a lot
  std::vector<double> y3 = y, u3 = u;
  y3[4] += 0.02;
  u3[4] = 1.0;
  BOOST_TEST(fit_line(x, y3, u3).slope == 0.05, boost::test_tools::tolerance(1e-5));
  BOOST_TEST(std::abs(fit_line(x, y3, u).slope - 0.05) > 0.01);
  BOOST_CHECK_THROW(fit_line({1, 2}, {1, 2}, {1, 1}), std::invalid_argument);
  BOOST_CHECK_THROW(fit_line(x, y, {1, 1, 0, 1, 1}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(calibration_tables_forward) {
  const auto s = io::sigma_for_sff(io::sigma_calibration(), 0.18);
  BOOST_TEST(s.sigma == 0.254992870024, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(s.u > 0.04 * s.sigma);  // the slab-against-drops systematic
  BOOST_CHECK_THROW(io::sigma_for_sff(io::sigma_calibration(), 0.3), std::invalid_argument);
  // between nodes: sigma linear; u_stat combined as independent, u_sys interpolated (common)
  const auto c = io::parse_sigma_calibration("s_ff,sigma,u_stat,u_sys\n0.1,0.2,0.003,0.01\n0.2,0.4,0.004,0.03\n", "t");
  const auto mid = io::sigma_for_sff(c, 0.15);
  BOOST_TEST(mid.sigma == 0.3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(mid.u == std::hypot(std::hypot(0.0015, 0.002), 0.02), boost::test_tools::tolerance(1e-12));
  // the shipped angle table at a node and half way between two (its values change when it is regenerated)
  const io::AngleCalibration& cal = io::angle_calibration();
  BOOST_TEST_REQUIRE(cal.ratio.size() >= 3u);
  const auto a = io::angle_for_ratio(cal, cal.ratio[1]);
  BOOST_TEST(a.theta == cal.theta[1], boost::test_tools::tolerance(1e-9));
  const auto m = io::angle_for_ratio(cal, 0.5 * (cal.ratio[1] + cal.ratio[2]));  // half way: the mean angle
  BOOST_TEST(m.theta == 0.5 * (cal.theta[1] + cal.theta[2]), boost::test_tools::tolerance(1e-9));
  BOOST_CHECK_THROW(io::angle_for_ratio(io::angle_calibration(), 0.1), std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_sigma_calibration("s_ff,sigma,u_stat,u_sys\n0.1,0.2,0,0\n", "t"), std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_sigma_calibration("s_ff,sigma,u_stat,u_sys\n0.2,0.2,0,0\n0.1,0.3,0,0\n", "t"),
                    std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_sigma_calibration("x\n", "t"), std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_sigma_calibration("s_ff,sigma,u_stat,u_sys\n0.1,-1,0,0\n0.2,0.3,0,0\n", "t"),
                    std::invalid_argument);
}

// ---- sweeps on a tiny scene ----

BOOST_AUTO_TEST_CASE(a_film_alone_is_stable_or_dewetted_by_its_columns) {
  // A one-layer film on a 0.25 h grid over a 20 x 10 h plate (rho 38, mass 1): mean thickness 16 / 38 per h^2,
  // every 1 h column holds 16 particles: stable, no hole, no bead, spread 0.
  const auto box = plate_box(20.0, 10.0);
  const auto film = [&](const std::function<bool(double, double)>& keep) {
    ParticleSet p;
    for (double x = 0.125; x < 20.0; x += 0.25)
      for (double y = 0.125; y < 10.0; y += 0.25)
        if (keep(x, y)) p.add(Kind::fluid, Vec3(x, y, 0.12));
    p.resize_fields();
    for (auto& r : p.rho) r = 38.0;
    return p;
  };
  const FilmState f = analyse_film(film([](double, double) { return true; }), geometry(box));
  BOOST_TEST(f.columns == 200u);
  BOOST_TEST(f.mean == 16.0 / 38.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.coverage == 1.0);
  BOOST_TEST(f.holes == 0.0);
  BOOST_TEST(f.spread < 1e-12);
  BOOST_TEST(f.thickest == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.stable());
  // a film with a 4 x 3 h hole: 12 of 200 columns empty (6 %), the rest unchanged: not stable
  const FilmState h = analyse_film(
      film([](double x, double y) { return !(x > 8.0 && x < 12.0 && y > 3.0 && y < 6.0); }), geometry(box));
  BOOST_TEST(h.holes == 0.06, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(h.coverage == 0.94, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!h.stable());
  // a hole of 2 x 2 h (2 %) is within the definition
  BOOST_TEST(
      analyse_film(film([](double x, double y) { return !(x > 8.0 && x < 10.0 && y > 3.0 && y < 5.0); }), geometry(box))
          .stable());
  // the same fluid gathered into a bead: a column holding 4 times the mean, the rest of the film intact
  ParticleSet b = film([](double, double) { return true; });
  for (int k = 0; k < 48; ++k) b.add(Kind::fluid, Vec3(5.5, 5.5, 0.32 + 0.05 * k));
  b.resize_fields();
  for (auto& r : b.rho) r = 38.0;
  const FilmState bead = analyse_film(b, geometry(box));
  BOOST_TEST(bead.thickest > 3.0);
  BOOST_TEST(bead.top > 2.6);
  BOOST_TEST(!bead.stable());
  BOOST_CHECK_THROW(analyse_film(ParticleSet{}, geometry(box)), std::invalid_argument);
  // body_count: the fluid above the cut (0.5 h over the dry plate); the film is below it, the bead's top above
  BOOST_TEST(body_count(b, geometry(box)) == 44u);  // the bead at 0.32 + 0.05 k > 0.5 h for k = 4..47
}

namespace {

struct TinySweep {
  fs::path dir, out;
  SweepSpec spec;
  explicit TinySweep(const std::string& name, const std::string& axes = "alpha = [45.0, 90.0]") {
    dir = fs::temp_directory_path() / ("pfsph-test-sliding-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(fs::path(PFSPH_SOURCE_DIR) / "tests" / "data" / "sweep-tiny.toml", dir / "tiny.toml");
    const std::string text = "[sweep]\nname = \"" + name +
                             "\"\ndescription = \"tiny\"\n[[group]]\nname = \"dry\"\nbase = \"tiny.toml\"\n"
                             "[group.axes]\n" +
                             axes + "\n";
    std::ofstream(dir / "sweep.toml") << text;
    spec = load_sweep(dir / "sweep.toml");
    out = dir / "out";
  }
  RunOptions options() const {
    RunOptions o;
    o.threads = 1;
    o.command = "test_sliding";
    return o;
  }
  nlohmann::json result(const RunSpec& r) const {
    std::ifstream in(out / "runs" / r.id / "result.json");
    return nlohmann::json::parse(in);
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(sweep_expansion_ids_and_overrides) {
  TinySweep t("expand", "radius = [1.2, 1.5]\nalpha = [30.0, 60.0, 90.0]\nviscosity = [0.5, 1.0]");
  BOOST_TEST(t.spec.runs.size() == 12u);
  BOOST_TEST(t.spec.runs.front().id == "dry-R1.2-a30-mu0.5");
  BOOST_TEST(t.spec.runs.back().id == "dry-R1.5-a90-mu1");
  BOOST_TEST(t.spec.output == fs::path("sweeps/results/expand"));
  const auto& o = t.spec.runs.back().overrides;
  // radius: the drop (generator 1) and its centre raised by the change of radius; alpha: the schedule
  BOOST_TEST((std::find(o.begin(), o.end(), "particles.1.radius=1.5") != o.end()));
  BOOST_TEST((std::find(o.begin(), o.end(),
                        "particles.1.centre=[2.7999999999999998, 1.8700000000000001, "
                        "1.6200000000000001]") != o.end()));
  BOOST_TEST((std::find(o.begin(), o.end(), "schedule.0.to=90.0") != o.end()));
  BOOST_TEST((std::find(o.begin(), o.end(), "physics.viscosity=1.0") != o.end()));
  // malformed sweeps are refused, naming the key
  const auto refuses = [&](const std::string& text, const std::string& what) {
    try {
      parse_sweep(text, t.dir / "bad.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(what) != std::string::npos;
    }
    return false;
  };
  const std::string g = "[[group]]\nname = \"a\"\nbase = \"tiny.toml\"\n";
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\nbogus = 1\n" + g, "sweep.bogus"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n", "needs at least one [[group]]"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + "[group.axes]\nalpha = []\n", "non-empty array"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + "[group.axes]\nradiuss = [1.0]\n", "unknown axis"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + g, "appears twice"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n[[group]]\nname = \"a\"\nbase = \"missing.toml\"\n", "missing.toml"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + "set = [\"physics.viscosity=-1\"]\n", "viscosity"));
  BOOST_TEST(refuses("[sweep\n", "not a valid TOML"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n[[group]]\nname = \"a b\"\nbase = \"tiny.toml\"\n", "letters, digits"));
  BOOST_TEST(refuses("[sweep]\nname = \"x;y\"\n" + g, "letters, digits"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + "compare_with = \"dry\"\n", "'dry' is not a group"));
  BOOST_TEST(refuses("[sweep]\nname = \"x\"\n" + g + "compare_with = 3\n", "group.compare_with"));
}

BOOST_AUTO_TEST_CASE(runs_are_done_once_and_interruptions_resume_to_the_same_result) {
  TinySweep t("resume", "alpha = [60.0]");
  const RunSpec& r = t.spec.runs.front();
  // uninterrupted reference, in its own folder
  const fs::path ref_out = t.dir / "ref";
  BOOST_TEST((run_one(t.spec, r, ref_out, t.options()) == RunStage::done));
  const auto ref = [&] {
    std::ifstream in(ref_out / "runs" / r.id / "result.json");
    return nlohmann::json::parse(in);
  }();
  // interrupted when settling ends (the log says so), as a scheduler's SIGTERM would
  std::atomic<bool> stop{false};
  RunOptions o = t.options();
  o.stop = &stop;
  o.log = [&](const std::string& m) {
    if (m.find("settling ended") != std::string::npos) stop.store(true);
  };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::interrupted));
  BOOST_TEST((read_status(t.out, r).state == RunStage::interrupted));
  BOOST_TEST(fs::exists(t.out / "runs" / r.id / "checkpoint.pfc"));
  stop.store(false);
  // as if the process had then run on and been killed without a checkpoint: rows and a lap past the
  // checkpoint's step, which the resume must drop
  {
    std::ofstream tr(t.out / "runs" / r.id / "track.csv", std::ios::app);
    for (int k = 44; k <= 80; k += 4) tr << k << ",9.9,run,99.0,99.0,99.0,7\n";
    std::ofstream(t.out / "runs" / r.id / "lap.txt") << "60 99.0 98.0 97.0\n";
  }
  std::string resumed;
  o.log = [&](const std::string& m) { resumed += m + "\n"; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::done));
  BOOST_TEST(resumed.find("resumed from its checkpoint at step 40\n") != std::string::npos);
  const auto res = t.result(r);
  for (const char* k : {"v", "u_v", "v_com", "aspect", "Ca", "Re", "left_volume", "steps"})
    BOOST_TEST(res[k].dump() == ref[k].dump(), k);
  const auto slurp = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  BOOST_TEST(slurp(t.out / "runs" / r.id / "track.csv") == slurp(ref_out / "runs" / r.id / "track.csv"));
  BOOST_TEST(slurp(t.out / "runs" / r.id / "lap.txt") == slurp(ref_out / "runs" / r.id / "lap.txt"));
  // done is never redone: the result file is left as it is
  const auto stamp = fs::last_write_time(t.out / "runs" / r.id / "result.json");
  std::string again;
  o.log = [&](const std::string& m) { again += m; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::done));
  BOOST_TEST(again.empty());
  BOOST_TEST((fs::last_write_time(t.out / "runs" / r.id / "result.json") == stamp));
  BOOST_TEST(manifest(t.spec, t.out, "/usr/bin/pfsph", 1).empty());  // nothing left to run
  // measured again from the final checkpoint: no step is run, and the same state gives the same numbers
  o.remeasure = true;
  std::string re;
  o.log = [&](const std::string& m) { re += m; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::done));
  BOOST_TEST(re.find("measured again from its final checkpoint (step 200)") != std::string::npos, re);
  const auto again_res = t.result(r);
  for (const char* k : {"v", "v_com", "aspect", "Ca", "Re", "left_volume", "steps", "seconds"})
    BOOST_TEST(again_res[k].dump() == res[k].dump(), k);
}

BOOST_AUTO_TEST_CASE(a_resume_refuses_a_checkpoint_of_another_seed_or_other_particles) {
  // The run's spec names its base scene, not the scene's content, so the base's seed can change between an
  // interruption and the resume; the resume goes through runs::resume, which refuses the checkpoint as
  // `pfsph run --restart` does (tests/test_cli.cpp), instead of splicing two noise sequences.
  TinySweep t("seed", "alpha = [60.0]");
  const RunSpec& r = t.spec.runs.front();
  std::atomic<bool> stop{false};
  RunOptions o = t.options();
  o.stop = &stop;
  o.log = [&](const std::string& m) {
    if (m.find("settling ended") != std::string::npos) stop.store(true);
  };
  BOOST_TEST_REQUIRE((run_one(t.spec, r, t.out, o) == RunStage::interrupted));
  stop.store(false);
  const fs::path cp = t.out / "runs" / r.id / "checkpoint.pfc";
  const auto slurp = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string base = slurp(t.dir / "tiny.toml");
  BOOST_TEST_REQUIRE(base.find("seed = 7\n") != std::string::npos);
  std::string other = base;
  other.replace(other.find("seed = 7\n"), 9, "seed = 8\n");
  std::ofstream(t.dir / "tiny.toml") << other;
  std::string log;
  o.log = [&](const std::string& m) { log += m + "\n"; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::failed), log);
  const RunStatus st = read_status(t.out, r);
  BOOST_TEST((st.state == RunStage::failed));
  BOOST_TEST(st.message.find("was written with seed 7, the scene has seed 8") != std::string::npos, st.message);
  BOOST_TEST(log.find("resumed from its checkpoint") == std::string::npos, log);
  BOOST_TEST(io::read_checkpoint(cp).state.step == 40u);  // left as it was: nothing ran on it

  // the same seed, but a checkpoint whose particles are not the scene's (two slots of other kinds swapped)
  std::ofstream(t.dir / "tiny.toml") << base;
  io::Checkpoint c = io::read_checkpoint(cp);
  auto& kinds = c.state.particles.kind;
  const auto solid = std::find(kinds.begin(), kinds.end(), Kind::solid);
  const auto fluid = std::find(kinds.begin(), kinds.end(), Kind::fluid);
  BOOST_TEST_REQUIRE((solid != kinds.end() && fluid != kinds.end()));
  std::iter_swap(solid, fluid);
  io::write_checkpoint(cp, c);
  o.retry_failed = false;
  fs::remove(t.out / "runs" / r.id / "status");  // as if it had been interrupted again
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::failed));
  BOOST_TEST(read_status(t.out, r).message.find("holds other particles than the scene") != std::string::npos,
             read_status(t.out, r).message);
}

BOOST_AUTO_TEST_CASE(a_failed_run_is_kept_reported_and_retried_on_request) {
  TinySweep t("failed", "alpha = [45.0]\n\"integrator.dt\" = [0.5]");
  const RunSpec& r = t.spec.runs.front();
  std::string log;
  RunOptions o = t.options();
  o.log = [&](const std::string& m) { log += m + "\n"; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::failed));
  const RunStatus st = read_status(t.out, r);
  BOOST_TEST((st.state == RunStage::failed));
  BOOST_TEST(st.message.find("exceeds") != std::string::npos);  // the dt bound's message
  log.clear();
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::failed));
  BOOST_TEST(log.find("not retried") != std::string::npos);
  o.retry_failed = true;
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::failed));  // retried (and fails again)
  std::ostringstream clog;
  const SweepSummary s = collect(t.spec, t.out, "test", "", clog);
  BOOST_TEST(s.failed == 1u);
  BOOST_TEST(s.failures.front().find(r.id) == 0u);
  // the manifest leaves it out (its line would only fail again), unless asked to retry: then with
  // absolute, quoted paths, the run id and --retry-failed
  BOOST_TEST(manifest(t.spec, t.out, "/usr/bin/pfsph", 2).empty());
  const std::string m = manifest(t.spec, t.out, "/usr/bin/pfsph", 2, true);
  BOOST_TEST(m.find("'/usr/bin/pfsph' sweep '" + fs::absolute(t.dir / "sweep.toml").lexically_normal().string() +
                    "' --run '" + r.id + "'") == 0u,
             m);
  BOOST_TEST(m.find("--threads 2 --retry-failed\n") != std::string::npos, m);
}

BOOST_AUTO_TEST_CASE(a_run_locked_by_another_process_is_skipped) {
  TinySweep t("locked", "alpha = [45.0]");
  const RunSpec& r = t.spec.runs.front();
  fs::create_directories(t.out / "runs" / r.id);
  const int fd = ::open((t.out / "runs" / r.id / "lock").c_str(), O_RDWR | O_CREAT, 0644);
  BOOST_TEST_REQUIRE(fd >= 0);
  BOOST_TEST_REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  std::string log;
  RunOptions o = t.options();
  o.log = [&](const std::string& m) { log += m; };
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::running));
  BOOST_TEST(log.find("running in another process") != std::string::npos, log);
  BOOST_TEST(!fs::exists(t.out / "runs" / r.id / "track.csv"));  // nothing was touched
  ::close(fd);                                                   // the other process ends
  BOOST_TEST((run_one(t.spec, r, t.out, o) == RunStage::done));
}

BOOST_AUTO_TEST_CASE(a_changed_sweep_file_does_not_reuse_old_runs) {
  TinySweep t("changed", "alpha = [45.0]");
  const RunSpec& r = t.spec.runs.front();
  fs::create_directories(t.out / "runs" / r.id);
  std::ofstream(t.out / "runs" / r.id / "spec.txt") << "base: other.toml\n";
  BOOST_CHECK_THROW(run_one(t.spec, r, t.out, t.options()), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(collect_fits_ratios_and_regimes_from_results) {
  // synthetic results: Ca = 0.05 Bo sin(a) - 0.01 on the dry plate, twice as fast prewetted
  TinySweep t("collect", "alpha = [20.0, 40.0, 60.0, 90.0]");
  SweepSpec s = t.spec;
  // a second dry group twice as fast (dry2): the wet group names "dry" as its comparison (compare_with), so
  // no pair takes a dry2 run; and one film check (a film alone), which enters no fit, pair or regime
  std::vector<RunSpec> wet, dry2;
  for (auto r : s.runs) {
    RunSpec d = r;
    d.id = "dry2" + r.id.substr(3);
    d.group = "dry2";
    dry2.push_back(d);
    r.id = "wet" + r.id.substr(3);
    r.group = "wet";
    r.compare_with = "dry";
    wet.push_back(r);
  }
  s.runs.insert(s.runs.end(), wet.begin(), wet.end());
  s.runs.insert(s.runs.end(), dry2.begin(), dry2.end());
  // a noisy dry and prewetted pair (T* = 1e-3) at 40 deg, the wet one naming no group: it pairs with the noisy
  // dry run only (the same T*), 3 times as fast; the two are fitted under their own plate name
  for (const char* g : {"dryhot", "wethot"}) {
    RunSpec h = s.runs[1];
    h.id = std::string(g) + "-a40";
    h.group = g;
    h.compare_with = "";
    s.runs.push_back(h);
  }
  // a prewetted run whose drop was absorbed into the film: no pair, listed by group
  RunSpec gone = s.runs[2];
  gone.id = "wetgone-a60";
  gone.group = "wetgone";
  s.runs.push_back(gone);
  {
    const nlohmann::json j = {{"R", 2.0},
                              {"alpha", 60.0},
                              {"mu", 1.0},
                              {"ratio", 0.5},
                              {"film", 0.47},
                              {"verdict", "absorbed"},
                              {"steady", false},
                              {"pinned", false},
                              {"v", 0.0},
                              {"u_v", 0.0},
                              {"shape", "absorbed"},
                              {"absorbed_time", 150.0},
                              {"absorbed_after_release", 90.0},
                              {"mean_end", 0.67},
                              {"holes_end", 0.0},
                              {"seconds", 1.0},
                              {"steps", 100}};
    const fs::path d = t.out / "runs" / gone.id;
    fs::create_directories(d);
    std::ofstream(d / "result.json") << j.dump();
    std::ofstream(d / "status") << "done\n";
  }
  RunSpec film = s.runs.front();
  film.id = "film-a90";
  film.group = "film";
  s.runs.push_back(film);
  {
    const nlohmann::json j = {{"kind", "film"},    {"alpha", 90.0},       {"mu", 1.0},           {"ratio", 0.5},
                              {"film", 0.2336},    {"film_mean", 0.19},   {"columns", 165},      {"holes_start", 0.0},
                              {"holes_end", 0.01}, {"spread_start", 0.1}, {"spread_end", 0.2},   {"thickest_end", 1.6},
                              {"top_end", 0.35},   {"stable", true},      {"verdict", "stable"}, {"steps", 100},
                              {"seconds", 1.0}};
    const fs::path d = t.out / "runs" / film.id;
    fs::create_directories(d);
    std::ofstream(d / "result.json") << j.dump();
    std::ofstream(d / "status") << "done\n";
  }
  for (const auto& r : s.runs) {
    if (r.group == "film" || r.group == "wetgone") continue;
    const bool w = r.group == "wet" || r.group == "wethot";
    const double a = std::stod(r.labels.front().second);
    const double bs = 1.2 * std::sin(a * M_PI / 180.0), ca = (w ? 2.0 : 1.0) * (0.05 * bs - 0.01);
    nlohmann::json j = {{"R", 2.0},
                        {"alpha", a},
                        {"mu", 1.0},
                        {"ratio", 0.5},
                        {"film", w ? 0.47 : 0.0},
                        {"theta", 84.1},
                        {"u_theta", 1.2},
                        {"verdict", "steady"},
                        {"steady", true},
                        {"pinned", false},
                        {"v", ca * (r.group == "dry2"     ? 0.5
                                    : r.group == "wethot" ? 0.375
                                                          : 0.25)},
                        {"kT", r.group.find("hot") != std::string::npos ? 1e-3 : 0.0},
                        {"u_v", 1e-5},
                        {"shape", a > 80 ? "rivulet" : "rounded"},
                        {"Ca", ca},
                        {"u_Ca", 1e-4},
                        {"u_Ca_stat", 1e-4},
                        {"sigma", 0.25},
                        {"u_sigma", 0.025},
                        {"Bo_sin", bs},
                        {"Re", ca * 100},
                        {"u_Re", 0.01},
                        {"left_fraction", 0.05},
                        {"seconds", 1.0},
                        {"steps", 100}};
    const fs::path d = t.out / "runs" / r.id;
    fs::create_directories(d);
    std::ofstream(d / "result.json") << j.dump();
    std::ofstream(d / "status") << "done\n";
  }
  s.report = t.dir / "report.md";
  std::ostringstream log;
  const SweepSummary sum = collect(s, t.out, "pfsph sweep sweep.toml", "", log);
  BOOST_TEST(sum.done == 16u);
  std::ifstream fits(t.out / "fits.csv");
  std::string line, all;
  bool found = false;
  while (std::getline(fits, line)) {
    all += line + "\n";
    if (line.rfind("dry,0.5,", 0) == 0 && line.find(",all,6,2,") != std::string::npos) {
      std::stringstream ss(line);
      std::vector<std::string> f;
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      BOOST_TEST(std::stod(f[7]) == 0.05, boost::test_tools::tolerance(1e-6));  // gamma
      BOOST_TEST(std::stod(f[9]) == 0.01, boost::test_tools::tolerance(1e-5));  // delta theta
      // its uncertainty holds sigma's 10 % (Delta_theta scales with 1/sigma): at least 0.001; gamma's does not
      BOOST_TEST(std::stod(f[10]) >= 0.001 * (1 - 1e-9));
      BOOST_TEST(std::stod(f[8]) < 1e-3);
      BOOST_TEST(std::stod(f[13]) == 0.2, boost::test_tools::tolerance(1e-5));  // threshold
      found = true;
    }
  }
  BOOST_TEST(found, all);
  std::ifstream pr(t.out / "prewetted-ratio.csv");
  std::getline(pr, line);
  std::size_t pairs = 0;
  while (std::getline(pr, line)) {
    ++pairs;
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    BOOST_TEST_REQUIRE(f.size() == 13u);
    // speed_ratio: 2 at T* = 0; the hot pair 3 (the wet run twice the Ca at 1.5 times the speed factor)
    BOOST_TEST(std::stod(f[10]) == (f[1] == "wethot-a40" ? 3.0 : 2.0), boost::test_tools::tolerance(1e-9));
    if (f[1] == "wethot-a40") BOOST_TEST(f[0] == "dryhot-a40");
    BOOST_TEST(f[12] == "1");  // both steady
  }
  BOOST_TEST(pairs == 5u);
  std::ifstream reg(t.out / "regimes.csv");
  std::string regs((std::istreambuf_iterator<char>(reg)), std::istreambuf_iterator<char>());
  BOOST_TEST(regs.find("rivulet + trailing film") != std::string::npos);  // the largest Re is the 90 deg rivulet
  BOOST_TEST(fs::exists(s.report));
  std::ifstream rep(s.report);
  std::string text((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  BOOST_TEST(text.find("| dry | 0.5 |") != std::string::npos);
  BOOST_TEST(text.find("| 2 ± ") != std::string::npos);  // the prewetted/dry ratio column
  BOOST_TEST(text.find("| 1 ± ") == std::string::npos);  // no pair with the dry2 group
  BOOST_TEST(text.find("## Film checks") != std::string::npos);
  BOOST_TEST(text.find("group wetgone, 1 run(s): wetgone-a60 at 90 t after the release, its fluid then a film of "
                       "0.67 h") != std::string::npos,
             text);
  BOOST_TEST(text.find("Group wet (T* = 0, film 0.47 h): speed ratios 2–2 over 4 pairs") != std::string::npos, text);
  BOOST_TEST(text.find("Group wethot (T* = 0.001, film 0.47 h): speed ratios 3–3 over 1 pairs") != std::string::npos);
  BOOST_TEST(text.find("| dry T*=0.001 | 0.5 |") != std::string::npos);  // fitted apart (a regime row)
  BOOST_TEST(text.find("| film-a90 | 0.5 | 90 | 0.19 | 165 | 0 → 0.01 |") != std::string::npos, text);
  std::ifstream res(t.out / "results.csv");
  std::string rtext((std::istreambuf_iterator<char>(res)), std::istreambuf_iterator<char>());
  BOOST_TEST(rtext.find("film-a90,film,done,film check,") != std::string::npos);
  BOOST_TEST(fs::exists(t.out / "residuals.csv"));
}
