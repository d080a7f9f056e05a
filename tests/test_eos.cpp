// Equation of state (eq. 5, model.md §4): values, the clamp, the derived rho0, the van der Waals
// option, the refusal of the paper's literal parameters, and the internal energy u(rho).
#define BOOST_TEST_MODULE eos
#include <boost/test/unit_test.hpp>

#include "model/eos.hpp"
#include "model/params.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::model;

BOOST_AUTO_TEST_CASE(linear_law_values_and_clamp) {
  EosParams p;
  p.rho0 = 37.75;
  const Eos e(p);
  BOOST_TEST(e.pressure(37.75) == 0.0);
  BOOST_TEST(std::abs(e.pressure(39.25) - 1.5) < 1e-12);
  BOOST_TEST(e.pressure(30.0) == 0.0);  // clamped
  p.clamp = false;
  BOOST_TEST(std::abs(Eos(p).pressure(30.0) - (-7.75)) < 1e-12);
  BOOST_TEST(e.sound_speed_sq(39.0) == 1.0);
}

BOOST_AUTO_TEST_CASE(rho0_follows_s_ff) {
  ModelParams p;
  const EffectSet coh = EffectSet{}.with(Effect::cohesion);
  p.s_ff = 0.18;
  BOOST_TEST(std::abs(default_rho0(p, coh) - (39.2 - 8.0527 * 0.18)) < 1e-3);
  p.s_ff = 0.1;
  BOOST_TEST(std::abs(default_rho0(p, coh) - (39.2 - 0.80527)) < 1e-3);
  BOOST_TEST(default_rho0(p, EffectSet{}) == 39.2);  // no cohesion: rho0 = n0
}

BOOST_AUTO_TEST_CASE(van_der_waals_option) {
  EosParams p;
  p.kind = EosKind::van_der_waals;
  p.rho0 = 39.2;
  const Eos e(p);
  // rho_s puts P = 0 at rho0 on the liquid branch: rt0 = (3 + sqrt(9 - 6.4))/2 = 2.30623.
  BOOST_TEST(std::abs(e.rho_scale() - 39.2 / 2.3062257748) < 1e-6);
  BOOST_TEST(std::abs(e.pressure(39.2)) < 1e-12);
  BOOST_TEST(e.pressure(40.0) > 0.0);
  BOOST_TEST(e.pressure(35.0) == 0.0);  // negative branch clamped
  // slope at rho0 ~ 0.95 (model.md §4)
  BOOST_TEST(std::abs(e.sound_speed_sq(39.2 * (1 + 1e-12)) - 0.95) < 0.03);
  BOOST_TEST(e.sound_speed_sq(39.0) == 0.0);  // clamped side: no stiffness
  const double fd = (e.pressure(39.2 + 1e-5) - e.pressure(39.2)) / 1e-5;
  BOOST_TEST(std::abs(fd - e.sound_speed_sq(39.2 + 5e-6)) < 1e-3);
  BOOST_TEST(e.valid(39.2));
  BOOST_TEST(!e.valid(e.rho_scale() * 3.0));  // b rt >= 1
}

BOOST_AUTO_TEST_CASE(literal_paper_law_has_no_liquid_at_rho_39) {
  EosParams p;
  p.kind = EosKind::van_der_waals;
  p.rho_s = 1.0;  // the paper as printed: no reduced density
  const Eos e(p);
  BOOST_TEST(!e.valid(39.2));  // 1 - b rho = -12: no liquid state
  BOOST_TEST(e.valid(2.306));  // its liquid branch lives at rho < 3
  BOOST_TEST(std::abs(Eos(p).params().rho0 - 39.2) < 1e-12);
}

BOOST_AUTO_TEST_CASE(internal_energy_derivative_is_P_over_rho_squared) {
  for (auto kind : {EosKind::linear, EosKind::van_der_waals}) {
    EosParams p;
    p.kind = kind;
    p.rho0 = 38.0;
    const Eos e(p);
    for (double rho : {38.5, 39.0, 40.0, 41.5}) {
      const double h = 1e-6;
      const double du = (e.internal_energy(rho + h) - e.internal_energy(rho - h)) / (2 * h);
      BOOST_TEST(std::abs(du - e.pressure(rho) / (rho * rho)) < 1e-8);
    }
    BOOST_TEST(e.internal_energy(37.0) == 0.0);  // clamped region
  }
  // van der Waals gas branch (rho below the lower root rho_s * 0.694, where P > 0 again)
  EosParams v;
  v.kind = EosKind::van_der_waals;
  v.rho0 = 38.0;
  const Eos e(v);
  for (double rho : {2.0, 5.0, 10.0}) {
    const double h = 1e-6;
    const double du = (e.internal_energy(rho + h) - e.internal_energy(rho - h)) / (2 * h);
    BOOST_TEST(e.pressure(rho) > 0.0);
    BOOST_TEST(std::abs(du - e.pressure(rho) / (rho * rho)) < 1e-7);
  }
}

BOOST_AUTO_TEST_CASE(bad_parameters_are_refused) {
  EosParams p;
  p.c0_sq = -1.0;
  BOOST_CHECK_THROW(Eos{p}, std::invalid_argument);
  p = EosParams{};
  p.kind = EosKind::van_der_waals;
  p.a = 1.0;  // a < 4 b kT: no P = 0 root
  BOOST_CHECK_THROW(Eos{p}, std::invalid_argument);
  BOOST_CHECK_THROW(parse_eos_kind("ideal"), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(literal_scene_is_refused_naming_the_eos) {
  std::string out;
  const int rc = test::run_command(
      std::string(PFSPH_BINARY) + " check " + test::source_path("tests/data/literal-paper-eos.toml"), &out);
  BOOST_TEST(rc != 0);
  BOOST_TEST(out.find("van_der_waals") != std::string::npos);
  BOOST_TEST(out.find("no liquid state") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(van_der_waals_gas_branch_pressure) {
  // The clamp removes only the negative range between the formula's roots; an isolated particle
  // (rho = W(0) = 4.727) sits on the gas branch with P ~ 0.26 at the default rho0 = 37.75
  // (rho_s = 16.37): rt = 0.2888, P = 1.6 rt/(1 - rt/3) - 3 rt^2 = 0.261.
  EosParams p;
  p.kind = EosKind::van_der_waals;
  p.rho0 = 37.7505;
  const Eos e(p);
  BOOST_TEST(std::abs(e.pressure(4.727) - 0.261) < 0.002);
  double pmax = 0.0;
  for (double rho = 0.1; rho < 11.0; rho += 0.01) pmax = std::max(pmax, e.pressure(rho));
  BOOST_TEST(pmax < 0.27);
  BOOST_TEST(pmax > 0.26);
  BOOST_TEST(e.pressure(20.0) == 0.0);  // between the roots: clamped
}
