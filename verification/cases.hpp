// The cases' entry points and the pure evaluation functions behind their gates (tested on made-up
// measurements in tests/test_verification.cpp, so a checker is shown to fail on a wrong answer).
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "suite/case.hpp"
#include "suite/statistics.hpp"

namespace pfsph::verify {

CaseResult run_young_laplace(const Context& ctx);
CaseResult run_contact_angle(const Context& ctx);
CaseResult run_thermostat(const Context& ctx);
CaseResult run_diffusion(const Context& ctx);
CaseResult run_critical_angle(const Context& ctx);
CaseResult run_backend_agreement(const Context& ctx);
CaseResult run_fluid_state(const Context& ctx);

// --- measurements shared with the accuracy-cost study (studies/) ----------------------------------
/// sigma of the zero-temperature slab (young-laplace's protocol for ctx.quick), kernel "exact" or "literature".
BlockMean slab_sigma(const Context& ctx, double s_ff, const std::string& kernel = "exact");
/// sigma_R = R_eq P0 / 2 of one young-laplace drop of nominal radius R (its settling and sampling).
struct SigmaDrop {
  double sigma = 0, error = 0, R_eq = 0;
  std::size_t n = 0;
};
SigmaDrop young_laplace_drop(const Context& ctx, double R);

// --- young-laplace ------------------------------------------------------------------------------
struct YoungLaplaceEvaluation {
  LineFit pressure_line;  ///< P0 against 1/R
  LineFit sigma_line;     ///< sigma_R = R P0 / 2 against 1/R
  double sigma_inf = 0, sigma_inf_err = 0, tolman = 0, tolman_err = 0;
  std::vector<Check> checks;
};
/// R: equivalent radii; P0 and errors: virial pressures; the slab's sigma and error.
YoungLaplaceEvaluation evaluate_young_laplace(const std::vector<double>& R, const std::vector<double>& P0,
                                              const std::vector<double>& P0_err, double sigma_slab,
                                              double sigma_slab_err);

// --- thermostat ---------------------------------------------------------------------------------
/// Kinetic temperature ratio T_kin / T* of one run, with its statistical error.
struct TemperatureRun {
  double kT = 0, dt = 0;
  bool paper = false;  ///< the paper's noise variant (eq. 15-16) rather than the consistent one
  BlockMean ratio;
};
/// The thermostat gates: consistent runs at T_kin = T*, the paper's variant at (10/9) T*, and the
/// paper/consistent ratio at equal T* and dt (where the integrator bias cancels). `bias` is the
/// integrator bias of T_kin/T* at the runs' dt (measured by halving dt, or its stated bound).
std::vector<Check> evaluate_thermostat(const std::vector<TemperatureRun>& runs, double bias,
                                       const std::string& bias_derivation);
/// One noise box (the thermostat case's protocol, with these numbers): anneal, transient, plateau.
struct NoiseBoxSpec {
  int cells = 5;
  double mu = 0.5, kT = 1e-3, dt = 0.04;
  std::uint64_t anneal = 1000, transient = 3000, plateau = 2500;  ///< in steps of dt = 0.04 (scaled by 0.04/dt)
  std::string distribution = "gaussian";                          ///< physics.noise_distribution
};
struct NoiseBoxSummary {
  BlockMean T;  ///< T_kin / T* over the plateau
  double D = 0, D_err = 0;
  std::size_t n = 0;  ///< particles
};
NoiseBoxSummary noise_box(const Context& ctx, const NoiseBoxSpec& spec);

/// Stated error of the isotropic-pair estimate 10/9 (model.md §7): the excess 1/9 known to a third.
constexpr double kPaperEstimateError = 1.0 / 27.0;

// --- diffusion ----------------------------------------------------------------------------------
struct DiffusionRun {
  double kT = 0, D = 0, D_err = 0;
  double exponent = 0, exponent_err = 0;  ///< d log MSD / d log t over the fitted window
  double r2 = 0;                          ///< R^2 of the linear MSD fit
  double q6 = 0;                          ///< global Steinhardt Q6 (12 nearest) of the last frame: order
};
std::vector<Check> evaluate_diffusion(const std::vector<DiffusionRun>& runs);

// --- contact angle ------------------------------------------------------------------------------
/// One drop of a contact-angle point: placed as a cap at `start` degrees, then measured.
struct AngleSide {
  double start = 0;                 ///< placement angle, degrees (particles.cap)
  double theta = 0, theta_err = 0;  ///< sphere-fit angle and the statistical error of its time mean
  double theta_cap = 0;             ///< spherical-cap angle
  double drift = 0, drift_err = 0;  ///< mean of the last quarter minus the third quarter
};
struct AnglePoint {
  double ratio = 0;                 ///< s_sf / s_ff
  double radius = 0;                ///< drop radius (resolution) in h
  double theta = 0;                 ///< sphere-fit angle, degrees (time mean; with two sides, their mean)
  double theta_err = 0;             ///< statistical error of the mean
  double theta_cap = 0;             ///< spherical-cap angle, degrees
  double cap_tolerance = 0;         ///< the cap method's own uncertainty (height known to half a spacing)
  double drift = 0, drift_err = 0;  ///< mean of the last quarter minus the third quarter (one side)
  /// The drops behind the point: one placed above the expected angle and one below (the contact-angle
  /// case), or none (a point given directly). With two, theta is their mean, and their difference bounds
  /// where the equilibrium lies (a gap that does not close is hysteresis or a drop still moving).
  std::vector<AngleSide> sides = {};
  /// The standard uncertainty of theta used for the calibration table and the resolution comparison:
  /// statistics, half the sphere fit's difference from the cap (the measure), and half the sides' gap.
  double uncertainty() const;
  double gap() const { return sides.size() == 2 ? sides[0].theta - sides[1].theta : 0.0; }
};
/// The checks of the contact-angle points; `label` is appended to every check's quantity (a series' name).
std::vector<Check> evaluate_contact_angle(const std::vector<AnglePoint>& points, const std::string& label = "");
/// One sessile drop of the contact-angle case (its scene and protocol for ctx.quick; the drop placed
/// above its expected angle, the case's first side), the protocol's settling and sampling times
/// multiplied by `time_scale` (larger drops relax more slowly).
/// With kT > 0 the drop also feels the thermal noise (variates of `distribution`, physics.noise_distribution).
AnglePoint contact_angle_point(const Context& ctx, double R, double ratio, double time_scale = 1.0, double kT = 0.0,
                               const std::string& distribution = "gaussian");

// --- fluid state -------------------------------------------------------------------------------
/// The state of a periodic box from two independent signs: bond order and flow.
enum class Phase { liquid = 0, glass = 1, crystal = 2, mixed = 3 };
const char* to_string(Phase p);
/// Ordered: global Q6 (12 nearest neighbours) at least this. fcc gives 0.575, hcp 0.485, a thermal
/// crystal less; an isotropic set of 6N bonds gives Q6 ~ 1/sqrt(6N) = 0.018 at N = 500, so 0.2 is
/// ten of its standard deviations above a liquid's and well below a crystal's.
inline constexpr double kOrderedQ6 = 0.2;
/// Flows: the MSD exponent at long lags (past 2 friction times) at least this (1 diffusive, minus the
/// window's residual curvature); caged: below kCagedExponent (a plateau gives 0).
inline constexpr double kFlowExponent = 0.8;
inline constexpr double kCagedExponent = 0.5;
/// liquid: flows and not ordered; crystal / glass: caged, ordered / not; otherwise mixed (the signs
/// disagree or the exponent lies between). The exponent counts with 2 standard errors.
Phase classify_phase(double q6_global, double exponent, double exponent_err);
/// Stationary: the state is in equilibrium at T* on the plateau. With noise, T_kin/T* within
/// kTemperatureMargin + 3 errors of 1 (the thermostat case measures the integrator bias at dt = 0.04 as
/// <= 0.016; the margin is three times it); at T* = 0, nothing moves (a kinetic energy per particle above
/// kFrozenKinetic is stored energy being released, not thermal motion); and D does not fall between the
/// plateau's halves by more than 3 combined errors (ageing). The phase of a state that is not stationary is a snapshot.
inline constexpr double kTemperatureMargin = 0.05;
inline constexpr double kFrozenKinetic = 1e-12;
bool stationary_state(double kT, double T_ratio, double T_err, double kinetic_per_particle, double D_first,
                      double D_second, double D_halves_err);
/// Item 5's gate: in a cage plateau / T* is the same at every T* (each against the weighted mean).
std::vector<Check> evaluate_cage_plateau(const std::vector<double>& kT, const std::vector<double>& plateau,
                                         const std::vector<double>& err);

// --- critical angle ------------------------------------------------------------------------------
/// The critical-angle case's gravity (4.9x the paper's 1.64e-4; critical_angle.cpp says why).
inline constexpr double kCriticalAngleGravity = 8e-4;
/// The ElSherbini-Jacobi fit theta_R/theta_A = 0.01 Bo'^2 - 0.155 Bo' + 0.97 (eq. 10).
double elsherbini_jacobi(double bo_prime);
struct OnsetPoint {
  double radius = 0, ratio = 0, kT = 0;
  double alpha = 0;  ///< onset inclination, degrees (NaN: no onset up to the last inclination)
  double bo_prime = 0, theta_a = 0, theta_r = 0, ratio_err = 0;  ///< half-dome sphere fits (core/drop_shape.hpp)
  /// local angles at the front and rear sectors (core/contact_line.hpp); NaN: not measured
  double theta_a_local = std::nan(""), theta_r_local = std::nan(""), ratio_local_err = std::nan("");
  /// The walls' hold at the critical state (core/wall_force.hpp): -F_walls . downhill / (M g sin alpha), its
  /// standard error, and the drift allowance |M dV/dt| / (M g sin alpha); NaN: not measured
  double hold = std::nan(""), hold_err = 0, hold_drift = 0;
  double line_share = std::nan(""), line_share_err = 0;  ///< the hold's share within 1 h of the contact line
  /// Furmidge's k sigma w (cos theta_R - cos theta_A) / (M g sin alpha), local and half-dome angles; w (h)
  double furmidge_local = std::nan(""), furmidge_dome = std::nan(""), width = std::nan("");
  /// the wall (issue 17 item 3): its sites' jitter (fraction of the nearest-neighbour distance) and its lattice
  /// constant in units of the fluid's
  double wall_jitter = 0.0, wall_spacing = 1.0;
  /// |g| of the state's run: the case's kCriticalAngleGravity, or the paper's 1.64e-4 (issue 17 item 3)
  double gravity = kCriticalAngleGravity;
};
/// `scatter`: the tolerance on theta_R/theta_A about the fit (the experiments' scatter, stated);
/// `compare_fit`: gate the fit with the local angles (full mode) or only the mechanism (onset, theta_R <=
/// theta_A) and the force balance (both modes).
std::vector<Check> evaluate_critical_angle(const std::vector<OnsetPoint>& points, double scatter, bool compare_fit);

}  // namespace pfsph::verify
