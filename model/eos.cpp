#include "model/eos.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pfsph::model {

EosKind parse_eos_kind(const std::string& s) {
  if (s == "linear") return EosKind::linear;
  if (s == "van_der_waals") return EosKind::van_der_waals;
  throw std::invalid_argument("unknown equation of state '" + s + "' (expected 'linear' or 'van_der_waals')");
}

const char* to_string(EosKind k) { return k == EosKind::linear ? "linear" : "van_der_waals"; }

Eos::Eos(const EosParams& p) : p_(p) {
  if (p_.kind == EosKind::linear) {
    if (!(p_.c0_sq > 0.0)) throw std::invalid_argument("eos.c0_sq must be > 0 (got " + std::to_string(p_.c0_sq) + ")");
    return;
  }
  if (!(p_.kT > 0.0 && p_.a > 0.0 && p_.b > 0.0))
    throw std::invalid_argument("van der Waals constants kT, a, b must be > 0");
  const double disc = p_.a * p_.a - 4.0 * p_.a * p_.b * p_.kT;
  if (disc <= 0.0)
    throw std::invalid_argument("van der Waals constants have no liquid branch (a < 4 b kT): no P = 0 root");
  const double rt_liquid = (p_.a + std::sqrt(disc)) / (2.0 * p_.a * p_.b);  // a b rt^2 - a rt + kT = 0
  const double rt_gas = (p_.a - std::sqrt(disc)) / (2.0 * p_.a * p_.b);
  rho_s_ = p_.rho_s > 0.0 ? p_.rho_s : p_.rho0 / rt_liquid;  // default: P = 0 at rho0 on the liquid branch
  rho_liquid_ = rho_s_ * rt_liquid;
  rho_gas_ = rho_s_ * rt_gas;
}

double Eos::sound_speed_sq(double rho) const {
  if (p_.kind == EosKind::linear) return (p_.clamp && rho < p_.rho0) ? 0.0 : p_.c0_sq;
  if (p_.clamp && pressure(rho) <= 0.0) return 0.0;
  const double rt = rho / rho_s_;
  const double d = 1.0 - p_.b * rt;
  return (p_.kT / (d * d) - 2.0 * p_.a * rt) / rho_s_;
}

double Eos::max_sound_speed_sq(double rho_lo, double rho_hi) const {
  if (p_.kind == EosKind::linear) return p_.c0_sq;
  double best = 0.0;
  const int n = 64;
  for (int k = 0; k <= n; ++k) {
    const double rho = rho_lo + (rho_hi - rho_lo) * k / n;
    if (valid(rho)) best = std::max(best, sound_speed_sq(rho));
  }
  return best;
}

double Eos::internal_energy(double rho) const {
  if (p_.kind == EosKind::linear) {
    // integral of c0^2 (r - rho0)/r^2 from rho0: c0^2 [ln(rho/rho0) + rho0/rho - 1]; the clamped part is 0.
    if (p_.clamp && rho <= p_.rho0) return 0.0;
    return p_.c0_sq * (std::log(rho / p_.rho0) + p_.rho0 / rho - 1.0);
  }
  // van der Waals (unclamped branch): integral of P/r^2 with P = rt kT/(1 - b rt) - a rt^2, rt = r/rho_s:
  //   P/r^2 = kT/(rho_s r (1 - b r/rho_s)) - a/rho_s^2  ->  F(r) = (kT/rho_s)[ln r - ln(1 - b r/rho_s)] - a r/rho_s^2
  auto F = [&](double r) {
    return p_.kT / rho_s_ * (std::log(r) - std::log(1.0 - p_.b * r / rho_s_)) - p_.a * r / (rho_s_ * rho_s_);
  };
  // u = 0 at the liquid root (= rho0 unless rho_s is set). Clamped: P = 0 between the two roots of
  // the formula; above the liquid root and below the gas-branch root the formula applies.
  if (!p_.clamp || rho >= rho_liquid_) return F(rho) - F(rho_liquid_);
  return rho >= rho_gas_ ? 0.0 : F(rho) - F(rho_gas_);
}

double Eos::rho_max() const {
  if (p_.kind == EosKind::linear) return std::numeric_limits<double>::infinity();
  return rho_s_ / p_.b;
}

std::string Eos::valid_range() const {
  std::ostringstream s;
  if (p_.kind == EosKind::linear)
    s << "rho > 0";
  else
    s << "0 < rho < rho_s/b = " << rho_max() << " (van der Waals, rho_s = " << rho_s_ << ")";
  return s.str();
}

}  // namespace pfsph::model
