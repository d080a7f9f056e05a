// The manufactured suite's exact answers and gates (manufactured/analytic.hpp): each exact solution
// against an independent property (limits, Taylor coefficients, the PDE itself), and each gate shown
// to fail on a wrong answer.
#define BOOST_TEST_MODULE manufactured
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "manufactured/analytic.hpp"
#include "manufactured/suite.hpp"

using namespace pfsph;
using namespace pfsph::manufactured;

namespace {
const model::QuinticKernel W;
constexpr double pi = std::numbers::pi;
}  // namespace

BOOST_AUTO_TEST_CASE(kernel_transform_is_normalised_and_second_order) {
  BOOST_TEST(kernel_transform(W, 0.0) == 1.0, boost::test_tools::tolerance(1e-12));
  // W^(k) = 1 - k^2 <r^2>/6 + O(k^4), <r^2> = int r^2 W dV (computed here by a plain midpoint sum)
  double m2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) / n;
    m2 += r * r * W.W(r) * 4 * pi * r * r / n;
  }
  const double k = 0.05;
  BOOST_TEST((1.0 - kernel_transform(W, k)) / (k * k) == m2 / 6.0, boost::test_tools::tolerance(1e-3));
  // the literature constant is 0.28 % larger (model.md §2)
  const model::QuinticKernel lit(model::KernelConstant::literature);
  BOOST_TEST(kernel_transform(lit, 0.0) == 81.0 / 359.0 / (9.0 / 40.0), boost::test_tools::tolerance(1e-10));
}

BOOST_AUTO_TEST_CASE(morris_eigenvalue_tends_to_the_laplacian) {
  for (double k : {0.01, 0.03})
    BOOST_TEST(morris_eigenvalue(W, k) / (-k * k) == 1.0, boost::test_tools::tolerance(1e-3));
  // at k h of order 1 the smoothing is visible and of one sign (the operator under-reads)
  const double k = 2 * pi / 3;
  BOOST_TEST(morris_eigenvalue(W, k) / (-k * k) < 0.99);
  BOOST_TEST(morris_eigenvalue(W, k) / (-k * k) > 0.5);
}

BOOST_AUTO_TEST_CASE(interaction_virial_integral_matches_model_md) {
  // model.md §6: pair pressure -8.05 s_ff at n = 39.2 (n^2 s I / 6)
  const double I = interaction_virial_integral(model::InteractionShape{});
  BOOST_TEST(39.2 * 39.2 * I / 6.0 == -8.05, boost::test_tools::tolerance(1e-3));
}

BOOST_AUTO_TEST_CASE(poiseuille_series_limits_and_pde) {
  const double H = 4.2, g = 1e-4, nu = 1.0 / 39.2;
  // t = 0: at rest; t -> infinity: the parabola
  for (double z : {0.3, 1.1, 2.1, 3.9}) {
    BOOST_TEST(std::abs(poiseuille(z, 0.0, H, g, nu)) < 1e-12 * g * H * H / nu);
    BOOST_TEST(poiseuille(z, 1e6, H, g, nu) == g / (2 * nu) * z * (H - z), boost::test_tools::tolerance(1e-12));
  }
  // no slip at both walls at any time
  BOOST_TEST(std::abs(poiseuille(0.0, 10.0, H, g, nu)) < 1e-15);
  BOOST_TEST(std::abs(poiseuille(H, 10.0, H, g, nu)) < 1e-12 * g * H * H / nu);
  // the PDE u_t = nu u_zz + g, by central differences
  const double z = 1.3, t = 20.0, dz = 1e-3, dt = 1e-3;
  const double ut = (poiseuille(z, t + dt, H, g, nu) - poiseuille(z, t - dt, H, g, nu)) / (2 * dt);
  const double uzz =
      (poiseuille(z + dz, t, H, g, nu) - 2 * poiseuille(z, t, H, g, nu) + poiseuille(z - dz, t, H, g, nu)) / (dz * dz);
  BOOST_TEST(ut == nu * uzz + g, boost::test_tools::tolerance(1e-5));
}

BOOST_AUTO_TEST_CASE(couette_series_limits_and_pde) {
  const double H = 4.2, U = 0.01, nu = 1.0 / 39.2;
  BOOST_TEST(couette(2.0, 1e6, H, U, nu) == U * 2.0 / H, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::abs(couette(2.0, 1e-3, H, U, nu)) < 1e-6 * U);  // still at rest in the middle
  BOOST_TEST(couette(H, 5.0, H, U, nu) == U, boost::test_tools::tolerance(1e-9));
  const double z = 3.1, t = 15.0, dz = 1e-3, dt = 1e-3;
  const double ut = (couette(z, t + dt, H, U, nu) - couette(z, t - dt, H, U, nu)) / (2 * dt);
  const double uzz =
      (couette(z + dz, t, H, U, nu) - 2 * couette(z, t, H, U, nu) + couette(z - dz, t, H, U, nu)) / (dz * dz);
  BOOST_TEST(ut == nu * uzz, boost::test_tools::tolerance(1e-4));
  BOOST_CHECK_THROW(couette(1.0, 0.0, H, U, nu), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(observed_order_recovers_a_known_power) {
  const std::vector<double> x{0.4, 0.2, 0.1, 0.05};
  std::vector<double> e;
  for (double v : x) e.push_back(3.0 * v * v * (1.0 + 0.01 * v));
  const Order o = observed_order(x, e);
  BOOST_TEST(o.p == 2.0, boost::test_tools::tolerance(0.01));
  BOOST_TEST(o.r2 > 0.999);
  const std::vector<double> x2{0.1, 0.05}, e2{1e-2, 2.5e-3};
  BOOST_TEST(observed_order(x2, e2).p == 2.0, boost::test_tools::tolerance(1e-12));
  const std::vector<double> bad{1.0, 0.0};
  BOOST_CHECK_THROW(observed_order(x2, bad), std::invalid_argument);
  BOOST_CHECK_THROW(observed_order(std::vector<double>{1.0}, std::vector<double>{1.0}), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(order_gates_fail_on_a_wrong_order) {
  const Order second{2.05, 0.02, 1.0}, first{1.02, 0.02, 1.0};
  BOOST_TEST(order_check("x", second, 2.0, 0.15, false, "").pass);
  BOOST_TEST(!order_check("x", first, 2.0, 0.15, false, "").pass);
  BOOST_TEST(!order_check("x", Order{2.5, 0.0, 1.0}, 2.0, 0.15, false, "").pass);  // too fast fails a band
  BOOST_TEST(order_check("x", Order{5.0, 0.0, 1.0}, 2.0, 0.0, true, "").pass);     // but passes a lower bound
  BOOST_TEST(!order_check("x", first, 2.0, 0.0, true, "").pass);
  BOOST_TEST(!order_check("x", Order{std::nan(""), 0.0, 0.0}, 2.0, 1.0, false, "").pass);
}

BOOST_AUTO_TEST_CASE(relative_l2_is_relative) {
  const std::vector<double> ex{1.0, 2.0, 2.0}, same{1.0, 2.0, 2.0}, off{1.0, 2.0, 2.3};
  BOOST_TEST(relative_l2(same, ex) == 0.0);
  BOOST_TEST(relative_l2(off, ex) == 0.1, boost::test_tools::tolerance(1e-12));
  const std::vector<double> zero{0.0, 0.0, 0.0};
  BOOST_CHECK_THROW(relative_l2(off, zero), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(the_suite_names_its_cases) {
  const auto& s = suite();
  BOOST_TEST(s.command == "manufactured");
  BOOST_TEST(s.cases.size() == 5u);
  BOOST_TEST(s.find("poiseuille").name == "poiseuille");
  BOOST_CHECK_THROW(s.find("no-such-case"), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(lattice_density_sum_equals_the_direct_lattice_sum) {
  // the Poisson (reciprocal-lattice) sum against the plain sum over lattice vectors within h
  for (double dx : {0.4, 0.2944, 0.25}) {
    double direct = 0;
    const int n = static_cast<int>(1.0 / dx) + 1;
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b)
        for (int c = -n; c <= n; ++c) direct += dx * dx * dx * W.W(dx * std::sqrt(double(a * a + b * b + c * c)));
    const LatticeSum s = lattice_density(W, dx);
    BOOST_TEST(std::abs(s.value - direct) <= s.truncation + 1e-13);
    BOOST_TEST(s.truncation < 1e-8);
  }
  // model.md §3: the sc lattice of spacing 0.2944 h with m = 1 has rho = 39.197
  BOOST_TEST(lattice_density(W, 0.2944).value / std::pow(0.2944, 3) == 39.197, boost::test_tools::tolerance(2e-5));
}

BOOST_AUTO_TEST_CASE(lattice_operator_factors_tend_to_their_continuum_values) {
  const double k = 2 * pi / 4.0;
  // (N = 6, one spacing: these sums take minutes at -O0 in the coverage build at the cases' N = 10)
  for (double dx : {1.0 / 6.0}) {
    const LatticeSum S = lattice_gradient_factor(W, dx, Vec3(k, k, k), 6);
    const LatticeSum M = lattice_morris_factor(W, dx, Vec3(0, k, k), 6);
    // aliasing at |K| >= 2 pi / dx: below 1e-4 of the continuum value at these spacings
    BOOST_TEST(std::abs(S.value / kernel_transform(W, std::sqrt(3.0) * k) - 1.0) < 1e-4);
    BOOST_TEST(std::abs(M.value / morris_eigenvalue(W, std::sqrt(2.0) * k) - 1.0) < 1e-4);
  }
  // the virial factor against the plain lattice sum of phi(R) |R| over R within h (at the model
  // spacing the lattice sum is 10 % above the continuum integral: phi r has a kink at 0)
  const model::InteractionShape shape;
  for (double dx : {0.2944}) {
    double direct = 0;
    const int n = static_cast<int>(1.0 / dx) + 1;
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b)
        for (int c = -n; c <= n; ++c) {
          const double r = dx * std::sqrt(double(a * a + b * b + c * c));
          if (r > 0 && r < 1) direct += dx * dx * dx * model::phi(r, shape) * r;
        }
    const LatticeSum V = lattice_virial_factor(shape, dx, 16);
    BOOST_TEST(std::abs(V.value - direct / interaction_virial_integral(shape)) <= V.truncation);
    BOOST_TEST(V.truncation < 0.02);
  }
}
