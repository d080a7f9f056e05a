// The verification suite's own machinery: statistics and fits against exact answers, the drop-shape
// observables on synthetic lattice shapes of known geometry (model.md §10), and every case's
// checker shown to pass a right answer and fail a wrong one.
#define BOOST_TEST_MODULE verification
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "core/drop_shape.hpp"
#include "io/calibration.hpp"
#include "io/scene.hpp"
#include "model/kernel.hpp"
#include "suite/driver.hpp"
#include "suite/scene_text.hpp"
#include "suite/statistics.hpp"
#include "tests/helpers.hpp"
#include "verification/cases.hpp"
#include "verification/suite.hpp"

using namespace pfsph;
using namespace pfsph::verify;

using test::lattice_cap;  // tests/helpers.hpp
using test::set_densities;

BOOST_AUTO_TEST_CASE(block_mean_of_independent_blocks) {
  // blocks of constant value: the mean and its standard error are those of the block values
  std::vector<double> x;
  for (double v : {1.0, 2.0, 3.0, 4.0})
    for (int k = 0; k < 10; ++k) x.push_back(v);
  const auto b = block_mean(x, 4);
  BOOST_TEST(b.mean == 2.5, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(b.error == std::sqrt((2.25 + 0.25 + 0.25 + 2.25) / 3.0 / 4.0), boost::test_tools::tolerance(1e-14));
  BOOST_CHECK_THROW(block_mean(x, 1), std::invalid_argument);
  BOOST_CHECK_THROW(block_mean(std::vector<double>{1.0}, 2), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(block_mean_error_matches_the_scatter_of_white_noise) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(40000);
  for (auto& v : x) v = g(rng);
  const auto b = block_mean(x, 20);
  // sigma / sqrt(N) = 0.005; the block estimate of it has relative error 1/sqrt(2 (20 - 1)) = 16 %
  BOOST_TEST(std::abs(b.error - 0.005) < 3 * 0.16 * 0.005);
  BOOST_TEST(std::abs(b.mean) < 4 * 0.005);
  BOOST_TEST(autocorrelation_time(x) < 1.5);
}

BOOST_AUTO_TEST_CASE(line_fits_recover_exact_lines) {
  const std::vector<double> x{1, 2, 3, 4}, y{3, 5, 7, 9}, e{0.1, 0.1, 0.2, 0.1};
  const auto f = fit_line(x, y);
  BOOST_TEST(f.intercept == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.slope == 2.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.r2 == 1.0, boost::test_tools::tolerance(1e-12));
  const auto w = fit_line(x, y, e);
  BOOST_TEST(w.slope == 2.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(w.slope_error > 0.0);
  const auto o = fit_origin(x, std::vector<double>{2, 4, 6, 8});
  BOOST_TEST(o.slope == 2.0, boost::test_tools::tolerance(1e-12));
  BOOST_CHECK_THROW(fit_line(std::vector<double>{1}, std::vector<double>{1}), std::invalid_argument);
  double err = 0;
  BOOST_TEST(inverse_interpolate(x, y, 6.0, e, &err) == 2.5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(err > 0.0);
  BOOST_TEST(std::isnan(inverse_interpolate(x, y, 20.0)));
}

BOOST_AUTO_TEST_CASE(sphere_fit_and_cap_formula) {
  std::vector<Vec3> pts;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Vec3 d(g(rng), g(rng), std::abs(g(rng)));
    pts.push_back(Vec3(1, -2, 0.5) + 3.0 * d.normalized());
  }
  const Sphere s = fit_sphere(pts);
  BOOST_TEST((s.centre - Vec3(1, -2, 0.5)).norm() < 1e-10);
  BOOST_TEST(s.radius == 3.0, boost::test_tools::tolerance(1e-10));
  BOOST_CHECK_THROW(fit_sphere(std::vector<Vec3>(3, Vec3::Zero())), std::invalid_argument);
  BOOST_CHECK_THROW(
      fit_sphere(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 1, 0)}),
      std::invalid_argument);
  // a cap of angle theta, sphere radius R: H = R (1 - cos theta), V = pi H^2 (3R - H) / 3
  for (double th : {30.0, 60.0, 90.0, 120.0, 150.0}) {
    const double R = 2.0, H = R * (1 - std::cos(th * std::numbers::pi / 180)),
                 V = std::numbers::pi * H * H * (3 * R - H) / 3;
    BOOST_TEST(cap_angle(H, V) == th, boost::test_tools::tolerance(1e-10));
  }
  BOOST_CHECK_THROW(cap_angle(0.0, 1.0), std::invalid_argument);
  BOOST_CHECK_THROW(cap_angle(2.0, 0.1), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(contact_angle_of_lattice_caps) {
  // lattice caps of known angle: the sphere fit to the surface particles recovers theta to a few
  // degrees (the lattice's surface is rough on the scale of a spacing, 0.29 h, against R = 3 h)
  model::Box box;
  box.lo = Vec3::Constant(-10);
  box.hi = Vec3::Constant(10);
  for (double th : {60.0, 90.0, 120.0}) {
    const ParticleSet p = lattice_cap(th, 3.0);
    ContactAngleOptions o;
    o.rho_bulk = 39.2;  // the lattice's bulk density
    const DropShape d = sessile_drop_shape(p, box, 1.0, o);
    BOOST_TEST_MESSAGE("theta " << th << ": fit " << d.theta_fit << ", cap " << d.theta_cap);
    BOOST_TEST(std::abs(d.theta_fit - th) < 4.0);
    BOOST_TEST(std::abs(d.theta_cap - th) < 6.0);
    // front and rear halves of a symmetric cap give the same angle
    o.part = DropPart::front;
    const double tf = sessile_drop_shape(p, box, 1.0, o).theta_fit;
    o.part = DropPart::rear;
    const double tr = sessile_drop_shape(p, box, 1.0, o).theta_fit;
    BOOST_TEST(std::abs(tf - th) < 6.0);
    BOOST_TEST(std::abs(tr - th) < 6.0);
  }
}

BOOST_AUTO_TEST_CASE(advancing_and_receding_angles_of_a_sheared_cap) {
  // a hemisphere sheared downhill, x -> x + z tan(20 deg): its front overhangs (the liquid's angle
  // at the front contact line is 110 degrees) and its rear leans back (70). A sphere fitted to a
  // whole half-dome averages that half's lean (measured: 99 and 83 degrees), so the test asks for
  // the right order and each angle within 15 degrees of its contact-line value.
  ParticleSet p = lattice_cap(90.0, 3.0);
  const double s = std::tan(20.0 * std::numbers::pi / 180.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) p.x[i][0] += s * p.x[i][2];
  set_densities(p);
  model::Box box;
  box.lo = Vec3::Constant(-10);
  box.hi = Vec3::Constant(10);
  ContactAngleOptions o;
  o.rho_bulk = 39.2;
  o.part = DropPart::front;
  const DropShape f = sessile_drop_shape(p, box, 1.0, o);
  o.part = DropPart::rear;
  const DropShape r = sessile_drop_shape(p, box, 1.0, o);
  BOOST_TEST_MESSAGE("front " << f.theta_fit << ", rear " << r.theta_fit);
  BOOST_TEST(f.theta_fit > r.theta_fit + 10.0);
  BOOST_TEST(std::abs(f.theta_fit - 110.0) < 15.0);
  BOOST_TEST(std::abs(r.theta_fit - 70.0) < 15.0);
}

BOOST_AUTO_TEST_CASE(slab_tension_and_msd) {
  ParticleSet p;
  for (int i = 0; i < 10; ++i) p.add(Kind::fluid, Vec3(i, 0, 0));
  p.add(Kind::solid, Vec3(0, 0, -1));
  p.resize_fields();
  // every fluid particle with W = (-1, -1, 0): P_T < P_N, sigma = 10 x 1/2 x (0 + 1) / (2 A)
  std::vector<Vec3> vir(p.size(), Vec3(-1, -1, 0));
  BOOST_TEST(slab_tension(p, vir, 1.0, 5.0) == 10 * 0.5 / 10.0, boost::test_tools::tolerance(1e-14));
  // kinetic part: v_z only adds m v_z^2
  p.v[0] = Vec3(0, 0, 2);
  BOOST_TEST(slab_tension(p, vir, 1.0, 5.0) == (5.0 + 4.0) / 10.0, boost::test_tools::tolerance(1e-14));
  // MSD: half the particles cross a periodic boundary; drift is removed
  model::Box box;
  box.lo = Vec3::Zero();
  box.hi = Vec3::Constant(10);
  box.periodic = {true, true, true};
  const auto x0 = unwrapped_positions(p, box);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    p.x[i] += Vec3((i % 2) ? 0.5 : -0.5, 0, 0);
    box.wrap(p.x[i], p.image[i]);
  }
  // displacements +-0.5 about a zero mean: MSD = 0.25
  BOOST_TEST(mean_square_displacement(p, box, x0) == 0.25, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(checks_decide_and_refuse_non_finite_values) {
  BOOST_TEST(make_check("q", 1.0, 0, 1.05, 0.1, Relation::within, "").pass);
  BOOST_TEST(!make_check("q", 1.0, 0, 1.2, 0.1, Relation::within, "").pass);
  BOOST_TEST(make_check("q", 1.0, 0, 0.95, 0.1, Relation::at_most, "").pass);
  BOOST_TEST(!make_check("q", 1.2, 0, 1.0, 0.1, Relation::at_most, "").pass);
  BOOST_TEST(!make_check("q", 0.8, 0, 1.0, 0.1, Relation::at_least, "").pass);
  BOOST_TEST(!make_check("q", std::nan(""), 0, 1.0, 0.1, Relation::within, "").pass);
  BOOST_TEST(!make_check("q", 1.0, 0, 1.0, std::nan(""), Relation::within, "").pass);
  CaseResult r;
  BOOST_TEST(!r.pass());  // no checks: not a pass
  r.name = "young-laplace";
  r.checks.push_back(make_check("a", 1.0, 0.1, 1.0, 0.3, Relation::within, "why"));
  r.reports.push_back({"b", std::nan(""), 0.0, "note"});
  Context ctx;
  const CaseResult back = from_json(to_json(r, ctx));
  BOOST_TEST(back.pass());
  BOOST_TEST(back.checks.at(0).derivation == "why");
  BOOST_TEST(std::isnan(back.reports.at(0).value));
  BOOST_CHECK_THROW(find_case("no-such-case"), std::invalid_argument);
  BOOST_TEST(find_case("thermostat").name == "thermostat");
}

namespace {
bool all_pass(const std::vector<Check>& c) {
  for (const auto& k : c)
    if (!k.pass) return false;
  return !c.empty();
}
}  // namespace

BOOST_AUTO_TEST_CASE(young_laplace_checker) {
  const double s = 0.25;
  std::vector<double> R{2.5, 3.5, 4.5, 5.85}, P, e(4, 1e-3);
  for (double r : R) P.push_back(2 * s / r * (1 - 2 * 0.2 / r));  // a Tolman length of 0.2 h
  BOOST_TEST(all_pass(evaluate_young_laplace(R, P, e, s, 1e-3).checks));
  // the wrong slab sigma (a factor 1.5) fails the two-route comparison
  BOOST_TEST(!all_pass(evaluate_young_laplace(R, P, e, 1.5 * s, 1e-3).checks));
  // a pressure offset (the line misses the origin) fails
  std::vector<double> Q = P;
  for (auto& q : Q) q += 0.1;
  BOOST_TEST(!all_pass(evaluate_young_laplace(R, Q, e, s, 1e-3).checks));
  // two radii (the quick mode): no extrapolation gate, each drop held to the slab within the Tolman
  // allowance 2 sigma h / R, which at R = 2.5-3.5 h only resolves gross errors (here a slab
  // sigma 4x too large); the full mode's extrapolation carries the sharp comparison
  const std::vector<double> R2{2.5, 3.5}, P2{P[0], P[1]}, e2(2, 1e-3);
  BOOST_TEST(all_pass(evaluate_young_laplace(R2, P2, e2, s, 1e-3).checks));
  BOOST_TEST(!all_pass(evaluate_young_laplace(R2, P2, e2, 4.0 * s, 1e-3).checks));
}

BOOST_AUTO_TEST_CASE(thermostat_checker_both_directions) {
  const auto bm = [](double m, double e) {
    BlockMean b;
    b.mean = m;
    b.error = e;
    return b;
  };
  std::vector<TemperatureRun> good{{3e-6, 0.04, false, bm(1.003, 0.004)}, {3e-6, 0.04, true, bm(1.112, 0.004)}};
  BOOST_TEST(all_pass(evaluate_thermostat(good, 0.005, "")));
  // consistent noise at 10/9, or the paper's at 1: both fail
  std::vector<TemperatureRun> hot{{3e-6, 0.04, false, bm(1.11, 0.004)}, {3e-6, 0.04, true, bm(1.112, 0.004)}};
  BOOST_TEST(!all_pass(evaluate_thermostat(hot, 0.005, "")));
  std::vector<TemperatureRun> cold{{3e-6, 0.04, false, bm(1.0, 0.004)}, {3e-6, 0.04, true, bm(1.0, 0.004)}};
  BOOST_TEST(!all_pass(evaluate_thermostat(cold, 0.005, "")));
}

BOOST_AUTO_TEST_CASE(diffusion_checker) {
  std::vector<DiffusionRun> good, caged;
  for (double T : {1e-6, 2e-6, 3e-6}) {
    good.push_back({T, 4.0 * T, 0.1 * T, 1.01, 0.02, 0.999});
    caged.push_back({T, 4.0 * T + 5e-6, 0.1 * T, 0.6, 0.02, 0.9});
  }
  BOOST_TEST(all_pass(evaluate_diffusion(good)));
  BOOST_TEST(!all_pass(evaluate_diffusion(caged)));  // sub-diffusive and not through the origin
}

BOOST_AUTO_TEST_CASE(phase_classifier_and_cage_checker) {
  // the two signs: Q6 (order) and the MSD exponent (flow), the exponent counted with 2 errors
  BOOST_TEST(std::string(to_string(classify_phase(0.02, 1.0, 0.02))) == "liquid");
  BOOST_TEST(std::string(to_string(classify_phase(0.50, 0.02, 0.01))) == "crystal");
  BOOST_TEST(std::string(to_string(classify_phase(0.05, 0.10, 0.01))) == "glass");
  BOOST_TEST(std::string(to_string(classify_phase(0.50, 1.00, 0.01))) ==
             "mixed");  // ordered yet flowing: the signs disagree
  BOOST_TEST(std::string(to_string(classify_phase(0.02, 0.65, 0.01))) == "mixed");  // between caged and flowing
  BOOST_TEST(std::string(to_string(classify_phase(0.02, 0.85, 0.05))) == "mixed");  // flows only within its error
  BOOST_TEST(std::string(to_string(classify_phase(0.02, 0.45, 0.05))) == "mixed");  // caged only within its error
  BOOST_TEST(std::string(to_string(Phase::glass)) == "glass");
  // stationary: T_kin at T*, nothing moving at T* = 0, D not falling between the plateau's halves
  BOOST_TEST(stationary_state(1e-3, 1.01, 0.005, 1.5e-3, 1e-3, 1e-3, 1e-4));
  BOOST_TEST(!stationary_state(1e-3, 1.20, 0.005, 1.8e-3, 1e-3, 1e-3, 1e-4));  // hot: still releasing energy
  BOOST_TEST(stationary_state(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0));             // the frozen lattice
  BOOST_TEST(!stationary_state(0.0, 0.0, 0.0, 1e-8, 5e-6, 5e-6, 1e-7));        // moving at T* = 0
  BOOST_TEST(!stationary_state(1e-3, 1.0, 0.005, 1.5e-3, 2e-3, 1e-3, 1e-4));   // ageing: D halves
  BOOST_TEST(stationary_state(1e-3, 1.0, 0.005, 1.5e-3, 1.1e-3, 1e-3, 1e-4));  // within 3 errors
  // plateau proportional to T* passes; a plateau that does not scale (a fixed cage, or growth) fails
  const std::vector<double> T = {1e-6, 2e-6, 3e-6, 4e-6};
  BOOST_TEST(all_pass(evaluate_cage_plateau(T, {1e-4, 2.01e-4, 2.98e-4, 4e-4}, {2e-6, 2e-6, 3e-6, 4e-6})));
  BOOST_TEST(!all_pass(evaluate_cage_plateau(T, {1e-4, 1.5e-4, 1.8e-4, 2e-4}, {2e-6, 2e-6, 3e-6, 4e-6})));
  BOOST_TEST(evaluate_cage_plateau({1e-6}, {1e-4}, {1e-6}).empty());
}

BOOST_AUTO_TEST_CASE(contact_angle_checker) {
  std::vector<AnglePoint> good{{0.3, 2, 120, 0.5, 119, 2, 0.1, 0.3},
                               {0.6, 2, 90, 0.5, 91, 2, 0.1, 0.3},
                               {0.3, 3, 121, 0.5, 120, 2, 0.1, 0.3},
                               {0.6, 3, 89, 0.5, 90, 2, 0.1, 0.3}};
  BOOST_TEST(all_pass(evaluate_contact_angle(good)));
  auto rising = good;
  rising[1].theta = 130;  // theta rises with s_sf at R = 2
  BOOST_TEST(!all_pass(evaluate_contact_angle(rising)));
  auto resolution = good;
  resolution[3].theta = 75;
  resolution[3].theta_cap = 75;  // the R = 3 curve differs from R = 2 by 15 degrees
  BOOST_TEST(!all_pass(evaluate_contact_angle(resolution)));
  auto drifting = good;
  drifting[0].drift = 5;
  BOOST_TEST(!all_pass(evaluate_contact_angle(drifting)));
  // two sides (placed above and below): their agreement is a gate, and each side's drift is one
  auto sided = good;
  for (auto& a : sided)
    a.sides = {{a.theta + 10, a.theta + 0.4, 0.5, a.theta_cap, 0.1, 0.3},
               {a.theta - 10, a.theta - 0.4, 0.5, a.theta_cap, 0.1, 0.3}};
  BOOST_TEST(all_pass(evaluate_contact_angle(sided)));
  auto hysteresis = sided;
  hysteresis[2].sides[0].theta += 6;  // placed above, the drop stays 6.8 degrees above the one placed below
  BOOST_TEST(!all_pass(evaluate_contact_angle(hysteresis)));
  auto side_drifts = sided;
  side_drifts[1].sides[1].drift = 4;  // the point's own drift is quiet; one of its drops still moves
  BOOST_TEST(!all_pass(evaluate_contact_angle(side_drifts)));
  // the resolution target is 3 degrees plus 3 standard errors of the means: 4 degrees apart with errors of
  // 0.1 fails, 2.5 passes
  auto near = good;
  for (auto& a : near) a.theta_err = 0.1;
  near[3].theta = near[1].theta - 2.5;
  near[3].theta_cap = near[3].theta + 1;
  BOOST_TEST(all_pass(evaluate_contact_angle(near)));
  near[3].theta = near[1].theta - 4;
  near[3].theta_cap = near[3].theta + 1;
  BOOST_TEST(!all_pass(evaluate_contact_angle(near)));
}

BOOST_AUTO_TEST_CASE(critical_angle_checker) {
  BOOST_TEST(elsherbini_jacobi(0.0) == 0.97);
  BOOST_TEST(elsherbini_jacobi(3.0) == 0.09 - 0.465 + 0.97, boost::test_tools::tolerance(1e-14));
  const double b = 1.2, q = elsherbini_jacobi(b);
  // a point held at rest (hold 1.01 +- 0.01, drift 0), whose local angles follow eq. 10
  auto point = [&](double ta, double tr, double local_ratio) {
    OnsetPoint o{2, 0.5, 0, 20, b, ta, tr, 0.01};
    o.theta_a_local = 100;
    o.theta_r_local = 100 * local_ratio;
    o.ratio_local_err = 0.01;
    o.hold = 1.01;
    o.hold_err = 0.01;
    return o;
  };
  auto named = [](const std::vector<Check>& c, const std::string& word) {
    return std::count_if(c.begin(), c.end(),
                         [&](const Check& k) { return k.quantity.find(word) != std::string::npos; });
  };
  std::vector<OnsetPoint> good{point(100, 100 * q, q)};
  const auto gc = evaluate_critical_angle(good, 0.05, true);
  BOOST_TEST(all_pass(gc));
  BOOST_TEST(named(gc, "ElSherbini") == 1);  // one per state (issue 17's contract)
  BOOST_TEST(named(gc, "force") == 1);
  // the local angles decide the fit: 0.1 off with errors 0.01 fails the 0.05 + 3 x 0.01; 0.07 passes
  std::vector<OnsetPoint> off{point(100, 100 * q, q - 0.1)};
  BOOST_TEST(!all_pass(evaluate_critical_angle(off, 0.05, true)));
  BOOST_TEST(all_pass(evaluate_critical_angle(off, 0.05, false)));  // the mechanism and the balance alone hold
  off[0] = point(100, 100 * q, q - 0.07);
  BOOST_TEST(all_pass(evaluate_critical_angle(off, 0.05, true)));
  std::vector<OnsetPoint> unmeasured{point(100, 100 * q, q)};
  unmeasured[0].theta_a_local = std::nan("");
  BOOST_TEST(!all_pass(evaluate_critical_angle(unmeasured, 0.05, true)));
  // the force balance: 10 % short of the weight with an error of 0.01 fails; a drift allowance of 0.1 covers it
  std::vector<OnsetPoint> short_hold{point(100, 100 * q, q)};
  short_hold[0].hold = 0.9;
  BOOST_TEST(!all_pass(evaluate_critical_angle(short_hold, 0.05, false)));
  short_hold[0].hold_drift = 0.1;
  BOOST_TEST(all_pass(evaluate_critical_angle(short_hold, 0.05, false)));
  short_hold[0].hold = std::nan("");  // not measured is not a pass
  BOOST_TEST(!all_pass(evaluate_critical_angle(short_hold, 0.05, false)));
  std::vector<OnsetPoint> none{{2, 0.5, 0, std::nan(""), 0, 0, 0, 0}};
  BOOST_TEST(!all_pass(evaluate_critical_angle(none, 0.05, false)));
  std::vector<OnsetPoint> inverted{point(90, 100, q)};  // rear steeper than front
  BOOST_TEST(!all_pass(evaluate_critical_angle(inverted, 0.05, false)));
}

BOOST_AUTO_TEST_CASE(contact_angle_calibration_table_and_scene_key) {
  const std::string text =
      "# static angle, s_ff = 0.18\ns_sf_over_s_ff,theta_deg,u_deg\n0.2,110,1\n0.5,80,1\n0.8,50,2\n";
  const io::AngleCalibration c = io::parse_angle_calibration(text, "t.csv");
  BOOST_TEST(c.ratio.size() == 3u);
  const io::RatioForAngle r = io::ratio_for_angle(c, 65.0);
  BOOST_TEST(r.ratio == 0.65, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(r.error == std::hypot(0.5 * 1, 0.5 * 2) / 100.0, boost::test_tools::tolerance(1e-12));
  BOOST_CHECK_THROW(io::ratio_for_angle(c, 120.0), std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_angle_calibration("s_sf_over_s_ff,theta_deg,u_deg\n0.2,110,1\n0.5,120,1\n", "bad"),
                    std::invalid_argument);  // the angle rises: no unique inverse
  BOOST_CHECK_THROW(io::parse_angle_calibration("ratio,theta\n0.2,110\n", "bad"), std::invalid_argument);
  BOOST_CHECK_THROW(io::parse_angle_calibration("s_sf_over_s_ff,theta_deg,u_deg\n0.2,x,1\n", "bad"),
                    std::invalid_argument);
  // the shipped table through the scene key: s_sf follows from the angle, with a note of its error
  const io::AngleCalibration& shipped = io::angle_calibration();
  const double mid = 0.5 * (shipped.theta.front() + shipped.theta.back());
  const std::string scene =
      "[domain]\nlo = [0, 0, 0]\nhi = [4, 4, 4]\n[physics]\neffects = [\"pressure\", \"cohesion\", \"adhesion\"]\n"
      "wall_pressure = \"summed\"\ncontact_angle = " +
      std::to_string(mid) + "\n[run]\nsteps = 1\n[[particles]]\ntype = \"block\"\nlo = [1, 1, 1]\nhi = [2, 2, 2]\n";
  const io::Scene s = io::parse_scene(scene, "angle.toml");
  const io::RatioForAngle want = io::ratio_for_angle(shipped, std::stod(std::to_string(mid)));  // as written
  BOOST_TEST(s.run.params.s_sf == want.ratio * 0.18, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!s.warnings.empty());
  BOOST_TEST(s.warnings.front().find("contact_angle") != std::string::npos);
  BOOST_CHECK_THROW(io::parse_scene(scene + "", "angle.toml", {"physics.s_sf=0.1"}), io::SceneError);
  BOOST_CHECK_THROW(io::parse_scene(scene, "angle.toml", {"physics.contact_angle=179.0"}), io::SceneError);
}

// The report's prose fragments cite measurements by name: the value comes from the case's results, and
// a name the results do not hold stops the report (a stale fragment cannot print a stale number).
BOOST_AUTO_TEST_CASE(fragments_cite_measurements_by_name) {
  CaseResult r;
  r.name = "demo";
  r.checks.push_back(make_check("ratio", 7.744247, 0.0, 1.0, 10.0, Relation::at_least, ""));
  r.reports.push_back({"|drift| (m h/t)", 1.2957e-14, 0.0, ""});
  BOOST_TEST(expand_fragment("factor {{ratio}}, drift {{|drift| (m h/t)}}.", r, "demo.md") ==
             "factor 7.744, drift 1.296e-14.");
  BOOST_TEST(expand_fragment("no citation", r, "demo.md") == "no citation");
  BOOST_CHECK_THROW(expand_fragment("{{missing}}", r, "demo.md"), std::invalid_argument);
  BOOST_CHECK_THROW(expand_fragment("{{ratio", r, "demo.md"), std::invalid_argument);
}

// SceneText leaves [settle] out when it has neither steps nor a damping (the parser then takes the key's
// documented default, 0.02, unused without settling steps), and round-trips its numbers exactly.
BOOST_AUTO_TEST_CASE(scene_text_parses_to_the_numbers_it_was_given) {
  SceneText s;
  s.name = "t";
  s.domain(Vec3::Zero(), Vec3::Constant(0.1 + 2.2), {true, true, true});
  s.effects = {"pressure"};
  s.set("s_ff", 0.1 * 3);
  s.damping = std::nullopt;
  s.particles = block(Vec3::Zero(), Vec3::Constant(0.1 + 2.2));
  const io::Scene a = io::parse_scene(s.str(), "t");
  BOOST_TEST(a.run.box.hi[0] == 0.1 + 2.2);
  BOOST_TEST(a.run.params.s_ff == 0.1 * 3);
  BOOST_TEST(a.run.settle.damping == 0.02);
  BOOST_TEST(s.str().find("[settle]") == std::string::npos);
  s.damping = 0.5;
  BOOST_TEST(io::parse_scene(s.str(), "t").run.settle.damping == 0.5);
}
