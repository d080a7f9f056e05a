// Equation of state, the paper's eq. (5) (model.md §4). Units: P in mass/(h time^2) (model units),
// rho in mass/h^3; u(rho) is the internal energy per unit mass with du/drho = P/rho^2.
//
// linear (default):  P = c0^2 (rho - rho0), clamped at P >= 0 when `clamp` is on.
// van_der_waals:     P = rt kT/(1 - b rt) - a rt^2,  rt = rho/rho_s (reduced density), clamped like
//                    the linear law; rho_s puts P = 0 at rho0 on the liquid branch (rt = 2.306 for the
//                    paper's kT = 1.6, a = 3, b = 1/3). With rho_s = 1 this is the paper's literal law,
//                    which has no liquid state at rho ~ 39 (1 - b rho < 0): it is refused, see
//                    check_state().
#pragma once
#include <string>

namespace pfsph::model {

enum class EosKind { linear, van_der_waals };

EosKind parse_eos_kind(const std::string& s);
const char* to_string(EosKind k);

struct EosParams {
  EosKind kind = EosKind::linear;
  double c0_sq = 1.0;                       ///< linear: c0^2 (h^2/time^2)
  double rho0 = 39.2;                       ///< rest density where P = 0 (resolved from s_ff unless set, model.md §4)
  bool clamp = true;                        ///< clamp P at >= 0
  double kT = 1.6, a = 3.0, b = 1.0 / 3.0;  ///< van der Waals constants of the paper
  double rho_s = 0.0;                       ///< van der Waals density scale; 0 = derive from rho0 (P(rho0) = 0)
};

class Eos {
 public:
  explicit Eos(const EosParams& p);

  const EosParams& params() const { return p_; }
  double rho_scale() const { return rho_s_; }

  /// P(rho), eq. (5).
  double pressure(double rho) const {
    if (p_.kind == EosKind::linear) {
      const double P = p_.c0_sq * (rho - p_.rho0);
      return (p_.clamp && P < 0.0) ? 0.0 : P;
    }
    const double rt = rho / rho_s_;
    const double P = rt * p_.kT / (1.0 - p_.b * rt) - p_.a * rt * rt;
    return (p_.clamp && P < 0.0) ? 0.0 : P;
  }

  /// dP/drho (the squared sound speed c^2), used by the time-step bound (model.md §9).
  double sound_speed_sq(double rho) const;

  /// Largest c^2 over the density range [rho_lo, rho_hi] (sampled; for the bound).
  double max_sound_speed_sq(double rho_lo, double rho_hi) const;

  /// Internal energy per unit mass u(rho) = integral_{rho0}^{rho} P/rho'^2 drho' (energy checks);
  /// for van der Waals the lower limit is the liquid root of the formula (rho0 unless rho_s is set).
  double internal_energy(double rho) const;

  /// True when rho lies where the law is defined (rho > 0, and b rho/rho_s < 1 for van der Waals).
  bool valid(double rho) const { return rho > 0.0 && (p_.kind == EosKind::linear || p_.b * rho / rho_s_ < 1.0); }

  /// Upper end of the valid density range (infinity for the linear law).
  double rho_max() const;

  /// Description of the valid range for messages.
  std::string valid_range() const;

 private:
  EosParams p_;
  double rho_s_ = 1.0;
  double rho_liquid_ = 0.0, rho_gas_ = 0.0;  ///< van der Waals: the roots of the unclamped formula
};

}  // namespace pfsph::model
