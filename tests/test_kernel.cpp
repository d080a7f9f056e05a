// Kernel W (eq. 1, 4) and interaction force phi (eq. 3): normalisation, gradients, continuity,
// the zero of phi, and the lattice densities of model.md §1/§3.
#define BOOST_TEST_MODULE kernel
#include <boost/test/unit_test.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <numbers>

#include "model/interaction.hpp"
#include "model/kernel.hpp"
#include "model/vec.hpp"

using namespace pfsph;
using namespace pfsph::model;

namespace {

/// 4 pi integral_0^h f(r) r^2 dr by GSL adaptive quadrature with break points at the spline joints.
template <class F>
double radial_integral(F f, int power = 2) {
  struct Ctx {
    F* f;
    int p;
  } ctx{&f, power};
  gsl_function g{[](double r, void* c) {
                   auto* x = static_cast<Ctx*>(c);
                   return (*x->f)(r)*std::pow(r, x->p);
                 },
                 &ctx};
  double pts[] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
  auto* ws = gsl_integration_workspace_alloc(100);
  double res = 0, err = 0;
  gsl_set_error_handler_off();
  const int status = gsl_integration_qagp(&g, pts, 4, 0.0, 1e-12, 100, ws, &res, &err);
  BOOST_REQUIRE(status == 0);
  gsl_integration_workspace_free(ws);
  return 4.0 * std::numbers::pi * res;
}

/// Sum over a lattice (sc spacing dx, or fcc cube side a) of W, and the neighbour count inside h.
double lattice_sum(const QuinticKernel& k, bool fcc, double a, int* count = nullptr) {
  const std::vector<Vec3> basis =
      fcc ? std::vector<Vec3>{{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}} : std::vector<Vec3>{{0, 0, 0}};
  double s = 0.0;
  int c = 0;
  const int n = static_cast<int>(1.0 / a) + 2;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l)
        for (const auto& b : basis) {
          const double r = (a * (Vec3(i, j, l) + b)).norm();
          s += k.W(r);
          if (r < 1.0 && r > 0.0) ++c;
        }
  if (count) *count = c;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(exact_kernel_is_normalised) {
  const QuinticKernel k(KernelConstant::exact);
  // Quadrature of a piecewise polynomial with break points at the joints: exact to ~1e-15.
  BOOST_TEST(std::abs(radial_integral([&](double r) { return k.W(r); }) - 1.0) < 1e-10);
  BOOST_TEST(std::abs(k.W(0.0) - 4.727) < 5e-4);  // model.md §2
}

BOOST_AUTO_TEST_CASE(literature_kernel_is_off_by_0_28_percent) {
  const QuinticKernel k(KernelConstant::literature);
  const double norm = radial_integral([&](double r) { return k.W(r); });
  // 81/359 / (9/40) = 1.002786: the stated 0.28 %.
  BOOST_TEST(std::abs(norm - 1.0027855153) < 1e-9);
  BOOST_TEST(norm - 1.0 > 0.0027);
  BOOST_TEST(norm - 1.0 < 0.0029);
}

BOOST_AUTO_TEST_CASE(gradient_moment_matches_model) {
  // integral of (-W'/r) dV = 18.0 / h^2 (model.md §2), used by the diffusion estimate.
  const QuinticKernel k;
  const double m = radial_integral([&](double r) { return r > 0 ? -k.dW(r) / r : 0.0; });
  BOOST_TEST(std::abs(m - 18.0) < 0.01);
}

BOOST_AUTO_TEST_CASE(derivative_matches_finite_difference) {
  const QuinticKernel k;
  for (double r = 0.01; r < 1.0; r += 0.0173) {
    const double e = 1e-6;
    const double fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
    // central difference error ~ e^2 W''' / 6 ~ 1e-12 * 1e3: bound 1e-7 relative to |W'|max ~ 10
    BOOST_TEST(std::abs(fd - k.dW(r)) < 1e-7);
    const double fd2 = (k.dW(r + e) - k.dW(r - e)) / (2 * e);
    BOOST_TEST(std::abs(fd2 - k.d2W(r)) < 1e-5);
  }
  BOOST_TEST(k.dW(0.0) == 0.0);
  BOOST_TEST(k.W(1.0) == 0.0);
  BOOST_TEST(k.dW(1.0) == 0.0);
}

BOOST_AUTO_TEST_CASE(kernel_is_continuous_at_joints) {
  const QuinticKernel k;
  for (double q : {1.0 / 3.0, 2.0 / 3.0, 1.0}) {
    const double e = 1e-9;
    // W is C4 at the joints: jumps of W, W', W'' are below e times the next derivative (~1e3).
    BOOST_TEST(std::abs(k.W(q - e) - k.W(q + e)) < 1e-6);
    BOOST_TEST(std::abs(k.dW(q - e) - k.dW(q + e)) < 1e-5);
    BOOST_TEST(std::abs(k.d2W(q - e) - k.d2W(q + e)) < 1e-4);
  }
}

BOOST_AUTO_TEST_CASE(gradient_sums_to_zero_on_a_lattice) {
  // sum_j grad W(r_ij) over a full lattice around a site vanishes by symmetry (round-off only).
  const QuinticKernel k;
  const double dx = 0.2944;
  Vec3 s = Vec3::Zero();
  double mag = 0;
  const Vec3 xi(0.0, 0.0, 0.0);
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        const Vec3 rij = xi - dx * Vec3(i, j, l);
        const double r = rij.norm();
        if (r <= 0 || r >= 1) continue;
        s += k.dW(r) * rij / r;
        mag += std::abs(k.dW(r));
      }
  BOOST_TEST(s.norm() < 1e-13 * mag);
  BOOST_TEST(mag > 100.0);  // the sum did see the neighbours
}

BOOST_AUTO_TEST_CASE(lattice_densities) {
  int count = 0;
  // Simple cubic dx = 0.2944: 39.197 (exact), 39.306 (literature), 170 neighbours (model.md §1, §3).
  BOOST_TEST(std::abs(lattice_sum(QuinticKernel(KernelConstant::exact), false, 0.2944, &count) - 39.197) < 0.002);
  BOOST_TEST(count == 170);
  BOOST_TEST(std::abs(lattice_sum(QuinticKernel(KernelConstant::literature), false, 0.2944) - 39.306) < 0.002);
  // fcc cube side 0.4673: 39.194 with 176 neighbours.
  BOOST_TEST(std::abs(lattice_sum(QuinticKernel(), true, 0.4673, &count) - 39.194) < 0.002);
  BOOST_TEST(count == 176);
}

BOOST_AUTO_TEST_CASE(interaction_force_shape) {
  BOOST_TEST(phi(0.0) == 1.0);
  BOOST_TEST(std::abs(phi_zero() - 0.4529) < 1e-4);
  BOOST_TEST(phi(1.0) == 0.0);
  BOOST_TEST(phi(0.3) > 0.0);
  BOOST_TEST(phi(0.7) < 0.0);
  // Continuity at the joints of both splines: r = 0.4, 0.5, 0.8.
  for (double r : {0.4, 0.5, 0.8, 1.0}) {
    const double e = 1e-9;
    BOOST_TEST(std::abs(phi(r - e) - phi(r + e)) < 1e-7);
    const double d1 = (phi(r - e) - phi(r - 3 * e)) / (2 * e), d2 = (phi(r + 3 * e) - phi(r + e)) / (2 * e);
    BOOST_TEST(std::abs(d1 - d2) < 1e-4);  // w is C1 at its joint q = 1/2
  }
  BOOST_TEST(spline_w(0.0) == 1.0);  // unnormalised (model.md §6)
}

BOOST_AUTO_TEST_CASE(potential_is_the_integral_of_phi) {
  // -dPhi/dr = phi by finite differences, and Phi(h) = 0.
  BOOST_TEST(phi_potential(1.0) == 0.0);
  for (double r = 0.02; r < 1.0; r += 0.031) {
    const double e = 1e-6;
    const double fd = -(phi_potential(r + e) - phi_potential(r - e)) / (2 * e);
    BOOST_TEST(std::abs(fd - phi(r)) < 1e-8);
  }
}

BOOST_AUTO_TEST_CASE(sharp_interface_estimates) {
  // model.md §6: pairwise pressure ~ -8.05 s_ff and sigma ~ 1.46 s_ff at n = 39.2.
  BOOST_TEST(std::abs(pair_pressure_coefficient(39.2) - (-8.05)) < 0.01);
  BOOST_TEST(std::abs(kirkwood_buff_sigma_coefficient(39.2) - 1.46) < 0.005);
}
