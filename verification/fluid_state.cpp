// Case fluid-state (issue 16; docs/paper-departures.md E4, E6): is the default PF-SPH fluid a liquid
// at the paper's temperatures? Fully periodic boxes of the bulk fluid (pressure, viscosity, cohesion,
// noise), no walls, no gravity. Four parts share one point runner:
//
//  1. Phase map. T* from 0 over 1e-6 ... 1e-2, s_ff = 0.18 and 0.09, mu = 0.1 and 1, two starts: the
//     fcc lattice at T* (no anneal), and a melt (`melt_kT` for `melt` steps) quenched linearly to T*
//     over `quench` steps. Each point is classified by two independent signs (classify_phase): the
//     global Steinhardt Q6 (12 nearest neighbours; order) and the MSD exponent at long lags (flow).
//  2. Kolmogorov viscometer (model/body_force.hpp): a cohesionless box at T* = 0 at two lengths L_z
//     (the kernel's smoothing error at the box's wavelength, extrapolated in k^2), the cohesive liquid
//     at one T* of the liquid window, and U against A over two decades at the paper's T* = 3e-6 (a
//     threshold is a yield stress tau_y = rho A_c L_z / (2 pi)).
//  3. Diffusion in the liquid window: D from the MSD and from the Green-Kubo integral of the VACF,
//     D against T* through the origin, Yeh-Hummer with two box sizes.
//  4. The paper's own protocol (eq. 17): a 4 h box started on the lattice at T* = 1-5e-6, the
//     positional variance from t0 = 210 with the slope from 260, read in steps and in time units;
//     caged, the variance's plateau is set by the cage, plateau / T* constant (a gate), and predicted
//     from the lattice's Einstein force constant.
// Item 6 of the issue (what the yield stress does to drops) compares tau_y x base area with the
// downhill weight of the critical-angle case's onsets (its CSV in the same output folder).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/drop_shape.hpp"
#include "core/observables.hpp"
#include "core/structure.hpp"
#include "model/body_force.hpp"
#include "model/kernel.hpp"
#include "model/params.hpp"
#include "reference/reference_backend.hpp"
#include "suite/runner.hpp"
#include "suite/scene_text.hpp"
#include "verification/cases.hpp"

namespace pfsph::verify {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::liquid:
      return "liquid";
    case Phase::glass:
      return "glass";
    case Phase::crystal:
      return "crystal";
    case Phase::mixed:
      break;
  }
  return "mixed";
}

Phase classify_phase(double q6_global, double exponent, double exponent_err) {
  const bool ordered = q6_global >= kOrderedQ6;
  const bool flows = exponent - 2.0 * exponent_err >= kFlowExponent;
  const bool caged = exponent + 2.0 * exponent_err < kCagedExponent;
  if (flows && !ordered) return Phase::liquid;
  if (caged) return ordered ? Phase::crystal : Phase::glass;
  return Phase::mixed;
}

bool stationary_state(double kT, double T_ratio, double T_err, double kinetic_per_particle, double D_first,
                      double D_second, double D_halves_err) {
  if (kT > 0) {
    if (std::abs(T_ratio - 1.0) > kTemperatureMargin + 3.0 * T_err) return false;
  } else if (kinetic_per_particle > kFrozenKinetic) {
    return false;
  }
  return !(D_first - D_second > 3.0 * D_halves_err);
}

std::vector<Check> evaluate_cage_plateau(const std::vector<double>& kT, const std::vector<double>& plateau,
                                         const std::vector<double>& err) {
  std::vector<Check> c;
  if (kT.size() < 2) return c;
  // weighted mean of plateau / T*; each point against it within 3 combined standard errors
  double sw = 0, swx = 0;
  for (std::size_t k = 0; k < kT.size(); ++k) {
    const double r = plateau[k] / kT[k], e = std::max(err[k] / kT[k], 1e-300);
    sw += 1.0 / (e * e);
    swx += r / (e * e);
  }
  const double mean = swx / sw, mean_err = 1.0 / std::sqrt(sw);
  for (std::size_t k = 0; k < kT.size(); ++k) {
    const double r = plateau[k] / kT[k], e = err[k] / kT[k];
    c.push_back(make_check("cage plateau / T* at T* = " + fmt(kT[k]) + " [h^2 / (m h^2/t^2)]", r, e, mean,
                           3.0 * std::sqrt(std::max(e * e - mean_err * mean_err, 0.0)), Relation::within,
                           "caged: the variance's plateau is set by the cage's force constant, <u^2> = 3 kT / k, so "
                           "plateau / T* is the same at every T* (the weighted mean over the T*); 3 standard "
                           "errors of the residual from that mean, sqrt(e^2 - e_mean^2) (4 particle groups)"));
  }
  return c;
}

namespace {

constexpr double kN0 = 39.2;
constexpr double kDt = 0.04;

/// The friction time tau = n0 / (2 mu 18.0) of model.md §10 (the velocity memory of the noise).
double friction_time(double mu) { return kN0 / (2.0 * mu * 18.0); }

/// The error groups: 4 groups of particles by a multiplicative hash of the slot (slot mod 4 would be
/// one sc sublattice of the fcc fill per group). The groups still share the box's collective modes, so
/// their spread is a lower bound on the error where those dominate.
std::size_t group_of(std::size_t i) { return static_cast<std::size_t>((i * 0x9E3779B97F4A7C15ull) >> 62); }

/// Every frame restricted to the particles of error group g.
std::vector<std::vector<Vec3>> group_frames(const std::vector<std::vector<Vec3>>& frames, std::size_t g) {
  std::vector<std::vector<Vec3>> sub(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (std::size_t i = 0; i < frames[f].size(); ++i)
      if (group_of(i) == g) sub[f].push_back(frames[f][i]);
  return sub;
}

/// A seed per run: FNV-1a of its defining numbers, so no two runs share a noise realisation (the noise
/// is keyed by seed, step and particle ids; runs at different T* with one seed would be scaled copies).
std::uint64_t seed_of(const std::string& key) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  return h % 1000000007ull;
}

struct Protocol {
  int cells;                                   ///< box of cells^3 fcc cells
  std::vector<double> kTs, sffs, mus;          ///< the phase map's axes
  bool quenched_start;                         ///< also the quenched start
  double melt_kT;                              ///< the melt's temperature
  std::uint64_t melt, quench;                  ///< steps
  std::uint64_t transient, plateau;            ///< steps at T*
  std::uint64_t every = 5, origin_every = 25;  ///< velocity frames, position frames (steps)
  // viscometer
  std::vector<int> newton_cells_z;  ///< box lengths (cells) of the cohesionless T* = 0 run
  double liquid_kT;                 ///< the cohesive liquid's T* (viscometer, Yeh-Hummer)
  std::vector<double> yield_As;     ///< amplitudes at the paper's T*
  std::vector<double> liquid_As;    ///< amplitudes in the liquid
  std::uint64_t yield_steps;
  int yh_cells;  ///< second box of Yeh-Hummer
  // paper protocol
  int paper_cells;
  std::vector<double> paper_kTs;
  std::uint64_t paper_steps;
};

Protocol protocol(bool quick) {
  Protocol p;
  if (quick) {
    // two points that must come out on either side: a lattice at 1e-5 and the melt at 1e-2 (mu = 1)
    p.cells = 5;
    p.kTs = {1e-5, 1e-2};
    p.sffs = {0.18};
    p.mus = {1.0};
    p.quenched_start = false;
    p.melt_kT = 1e-2;
    p.melt = 0;
    p.quench = 0;
    p.transient = 750;
    p.plateau = 1500;
    p.newton_cells_z = {10};
    p.liquid_kT = 1e-2;
    p.yield_As = {};
    p.liquid_As = {};
    p.yield_steps = 0;
    p.yh_cells = 0;
    p.paper_cells = 0;
    p.paper_kTs = {};
    p.paper_steps = 0;
    return p;
  }
  p.cells = 5;
  p.kTs = {0.0, 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
  p.sffs = {0.18, 0.09};
  p.mus = {0.1, 1.0};
  p.quenched_start = true;
  p.melt_kT = 1e-2;
  p.melt = 1250;    // 50 t
  p.quench = 2500;  // 100 t: rate (1e-2 - T*) / 100 t
  p.transient = 2000;
  p.plateau = 4000;
  p.newton_cells_z = {10, 20};
  p.liquid_kT = 1e-2;
  p.yield_As = {2e-5, 6e-5, 2e-4, 6e-4, 2e-3};
  p.liquid_As = {1e-3, 3e-3, 1e-2};  // U_newton = 0.022-0.22 at L_z = 4.67 h
  p.yield_steps = 3750;
  p.yh_cells = 8;
  p.paper_cells = 8;
  p.paper_kTs = {1e-6, 2e-6, 3e-6, 4e-6, 5e-6};
  p.paper_steps = 12500;  // 500 t: the time reading's window 260-500 t
  return p;
}

struct PointSpec {
  int cells = 5, cells_z = 0;  ///< cells_z 0: cells
  double kT = 0, s_ff = 0.18, mu = 0.1;
  bool quench = false;
  double A = 0;           ///< Kolmogorov amplitude (0: no forcing)
  double U0 = 0;          ///< initial v_x = U0 sin(k z) (the forcing's Newtonian profile)
  bool structure = true;  ///< frames for MSD, VACF, Q6
  std::uint64_t transient = 0, plateau = 0;
};

struct PointResult {
  PointSpec spec;
  std::size_t n = 0;
  double Lz = 0;
  BlockMean T;                ///< T_kin / T* (kT > 0)
  double q6 = 0, q6_err = 0;  ///< global Q6 over 4 frames of the plateau
  double q6_local = 0;        ///< mean local q6
  MsdFit msd;                 ///< over lags from the fit start to half the plateau
  double D_err = 0, exponent_err = 0;
  double D_gk = 0, D_gk_err = 0;
  double D_diff_err = 0;  ///< error of D_GK - D_MSD from the groups' differences (the estimates share particles)
  BlockMean U;            ///< sin-mode amplitude of v_x (Kolmogorov)
  Phase phase = Phase::mixed;
  bool frozen = false;  ///< nothing moved (T* = 0 on the lattice)
  MsdSeries msd_series;
  double kinetic = 0;                  ///< mean kinetic energy per particle over the plateau
  double D1 = 0, D2 = 0, D12_err = 0;  ///< D of the plateau's two halves, the error of their difference
  bool stationary = true;
};

/// The MSD fit's start: past the friction time and the ballistic/caged short-time part.
double fit_start(double mu) { return std::max(2.0 * friction_time(mu), 4.0); }

std::string point_scene(const Protocol& p, const PointSpec& s) {
  const int cz = s.cells_z > 0 ? s.cells_z : s.cells;
  const Vec3 L(s.cells * fcc_cell(), s.cells * fcc_cell(), cz * fcc_cell());
  SceneText t;
  t.name = "fluid-state";
  t.seed = seed_of("point " + toml(s.kT) + " " + toml(s.s_ff) + " " + toml(s.mu) + " " + std::to_string(s.quench) +
                   " " + toml(s.A) + " " + std::to_string(s.cells) + " " + std::to_string(cz) + " " +
                   std::to_string(s.transient + s.plateau));
  t.domain(Vec3::Zero(), L, {true, true, true});
  t.effects = {"pressure", "viscosity"};
  if (s.s_ff > 0) t.effects.push_back("cohesion");
  const bool noise = s.kT > 0 || s.quench;
  if (noise) t.effects.push_back("noise");
  if (s.A != 0) t.effects.push_back("kolmogorov");
  t.set("s_ff", s.s_ff).set("viscosity", s.mu);
  if (noise) t.set("kT", s.kT);
  if (s.A != 0) t.set("kolmogorov_amplitude", s.A);
  t.dt = kDt;
  t.damping = std::nullopt;
  const std::uint64_t pre = s.quench ? p.melt + p.quench : 0;
  t.steps = pre + s.transient + s.plateau;
  if (s.quench)
    t.schedules = ramp("kT", 0, p.melt, p.melt_kT, p.melt_kT) + ramp("kT", p.melt, p.melt + p.quench, p.melt_kT, s.kT);
  t.particles = block(Vec3::Zero(), L);
  return t.str();
}

/// Sin-mode amplitude (2/N) sum v_x sin(k (z - lo_z)) of the fluid velocity.
double sin_mode(const ParticleSet& ps, const model::Box& box) {
  const double k = 2.0 * std::numbers::pi / (box.hi.z() - box.lo.z());
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!ps.is_fluid(i)) continue;
    s += ps.v[i].x() * std::sin(k * (ps.x[i].z() - box.lo.z()));
    ++n;
  }
  return 2.0 * s / static_cast<double>(n);
}

PointResult run_point(const Context& ctx, const Protocol& p, const PointSpec& s) {
  const std::function<void(ParticleSet&)> edit = [&](ParticleSet& ps) {
    if (s.U0 == 0) return;
    const int cz = s.cells_z > 0 ? s.cells_z : s.cells;
    const double k = 2.0 * std::numbers::pi / (cz * fcc_cell());
    for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = Vec3(s.U0 * std::sin(k * ps.x[i].z()), 0, 0);
  };
  Run run = start_run(point_scene(p, s), "fluid-state point", ctx, std::nullopt, edit);
  Simulation& sim = *run.sim;
  PointResult r;
  r.spec = s;
  r.n = sim.particles().count(Kind::fluid);
  const model::Box box = sim.config().box;
  r.Lz = box.hi.z() - box.lo.z();
  const std::uint64_t start = (s.quench ? p.melt + p.quench : 0) + s.transient;
  const double dof = 3.0 * (static_cast<double>(r.n) - 1.0);
  std::vector<double> T, U, K;
  std::vector<std::vector<Vec3>> frames, vel;
  std::vector<std::vector<Vec3>> q6_frames;
  const std::uint64_t q6_every = std::max<std::uint64_t>(1, s.plateau / 4);
  run_sampling(sim, p.every, [&](const Simulation& q) {
    if (q.step_index() <= start) return;
    const double kin = q.observe().kinetic;
    K.push_back(kin / static_cast<double>(r.n));
    if (s.kT > 0) T.push_back(2.0 * kin / dof / s.kT);
    if (s.A != 0) U.push_back(sin_mode(q.particles(), box));
    if (!s.structure) return;
    std::vector<Vec3> v(q.particles().v.begin(), q.particles().v.end());
    vel.push_back(std::move(v));
    if (q.step_index() % p.origin_every == 0) frames.push_back(unwrapped_positions(q.particles(), box));
    if ((q.step_index() - start) % q6_every == 0) q6_frames.push_back(q.particles().x);
  });
  if (!T.empty()) r.T = block_mean(T, 10);
  if (!U.empty()) r.U = block_mean(U, 10);
  for (double k : K) r.kinetic += k / static_cast<double>(K.size());
  if (!s.structure) {
    ctx.say("  fluid-state flow T* = " + fmt(s.kT) + " s_ff = " + fmt(s.s_ff) + " mu = " + fmt(s.mu) +
            " L_z = " + fmt(r.Lz) + " A = " + fmt(s.A) + ": U = " + fmt(r.U.mean) + " +- " + fmt(r.U.error));
    return r;
  }
  std::vector<double> q6s;
  for (const auto& x : q6_frames) {
    const BondOrder b = steinhardt(x, box, 6, NeighbourRule{});
    q6s.push_back(b.global);
    r.q6_local += b.local_mean / static_cast<double>(q6_frames.size());
  }
  const BlockMean qm = block_mean(q6s, q6s.size());
  r.q6 = qm.mean;
  r.q6_err = qm.error;
  // MSD and VACF: whole set, and 4 groups of particles (group_of) for the errors
  const double frame_dt = static_cast<double>(p.origin_every) * kDt;
  const double t0 = fit_start(s.mu);
  const std::size_t max_lag = frames.size() / 2;
  r.msd_series = origin_msd(frames, frame_dt, max_lag);
  double peak = 0;
  for (double m : r.msd_series.msd) peak = std::max(peak, m);
  r.frozen = peak < 1e-20;
  const double vdt = static_cast<double>(p.every) * kDt;
  const double t_gk = std::max(5.0 * friction_time(s.mu), 10.0);
  const std::size_t vlag = std::min<std::size_t>(vel.size() / 2, static_cast<std::size_t>(t_gk / vdt) + 1);
  if (!r.frozen) {
    r.msd = fit_msd(r.msd_series, t0);
    std::vector<double> Ds, ex, gk, dd;
    for (std::size_t g = 0; g < 4; ++g) {
      const auto sub = group_frames(frames, g), sv = group_frames(vel, g);
      const MsdFit m = fit_msd(origin_msd(sub, frame_dt, max_lag), t0);
      Ds.push_back(m.D);
      ex.push_back(m.exponent);
      gk.push_back(green_kubo_d(velocity_autocorrelation(sv, vdt, vlag), t_gk));
      dd.push_back(gk.back() - m.D);
    }
    r.D_diff_err = block_mean(dd, 4).error;
    r.D_err = block_mean(Ds, 4).error;
    r.exponent_err = block_mean(ex, 4).error;
    r.D_gk = green_kubo_d(velocity_autocorrelation(vel, vdt, vlag), t_gk);
    r.D_gk_err = block_mean(gk, 4).error;
    // the two halves of the plateau, each with its own lags up to a quarter of the plateau (ageing)
    const std::size_t h = frames.size() / 2;
    double D[2], E[2];
    for (int k = 0; k < 2; ++k) {
      std::vector<std::vector<Vec3>> seg(frames.begin() + k * h, frames.begin() + (k + 1) * h);
      D[k] = fit_msd(origin_msd(seg, frame_dt, h / 2), t0).D;
      std::vector<double> Dg;
      for (std::size_t g = 0; g < 4; ++g) {
        Dg.push_back(fit_msd(origin_msd(group_frames(seg, g), frame_dt, h / 2), t0).D);
      }
      E[k] = block_mean(Dg, 4).error;
    }
    r.D1 = D[0];
    r.D2 = D[1];
    r.D12_err = std::hypot(E[0], E[1]);
  }
  r.stationary = stationary_state(s.kT, r.T.mean, r.T.error, r.kinetic, r.D1, r.D2, r.D12_err);
  r.phase = r.frozen ? (r.q6 >= kOrderedQ6 ? Phase::crystal : Phase::glass)
                     : classify_phase(r.q6, r.msd.exponent, r.exponent_err);
  ctx.say("  fluid-state T* = " + fmt(s.kT) + " s_ff = " + fmt(s.s_ff) + " mu = " + fmt(s.mu) +
          (s.quench ? " quenched" : " lattice") + (s.A != 0 ? " A = " + fmt(s.A) : std::string()) +
          ": T_kin/T* = " + fmt(r.T.mean) + ", Q6 = " + fmt(r.q6) + ", MSD exponent = " + fmt(r.msd.exponent) + " +- " +
          fmt(r.exponent_err) + ", D = " + fmt(r.msd.D) + ", D_GK = " + fmt(r.D_gk) +
          (s.A != 0 ? ", U = " + fmt(r.U.mean) : "") + " -> " + to_string(r.phase) +
          (r.stationary ? "" : " (not stationary)"));
  return r;
}

/// The Morris viscosity's response to a shear wave u_x = U sin(k z), as mu_eff / mu in the
/// Kolmogorov flow (U = A n / (mu_eff k^2), n the number density, m = 1): the kernel's smoothing at
/// wavenumber k. With rho_s the kernel-summed density, the viscous term of eq. 2 on this field is
/// -(2 mu / rho_s^2) U sin(k z_i) S(k), S = sum_j (-W'(r_j)/r_j) (1 - cos(k z_j)), so
/// mu_eff / mu = 2 n S / (rho_s^2 k^2). Three ways to do the sum over neighbours:
///   continuum  an integral over uniform density n (rho_s = n):
///              f(k) = 4 int r (-W') (1 - sin(kr)/(kr)) dr / ((2/3) k^2 int r^3 (-W') dr) -> 1 as k h -> 0;
///   lattice    the perfect fcc lattice at rest (its own rho_s);
///   sliding    the fcc (001) layers (spacing a/2, areal density 2/a^2) each smeared uniformly in x and y,
///              as layers that slide past each other in the shear sample: S = sum_l 2 pi sigma W(|z_l|) (1 - cos k
///              z_l).
/// The last two bracket the lattice's quadrature error under flow.
enum class Sum { continuum, lattice, sliding };
double morris_response(double k, Sum sum) {
  const model::QuinticKernel W;
  const double a = fcc_cell();
  if (sum != Sum::continuum) {
    const double base[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    double S = 0, rho = W.W(0.0);
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j)
        for (int l = -4; l <= 4; ++l)
          for (const auto& b : base) {
            const Vec3 x = a * Vec3(i + b[0], j + b[1], l + b[2]);
            const double r = x.norm();
            if (r < 1e-12 || r >= W.h()) continue;
            S += -W.dW(r) / r * (1.0 - std::cos(k * x.z()));
            rho += W.W(r);
          }
    if (sum == Sum::sliding) {
      S = 0;
      const double sigma = 2.0 / (a * a);
      for (int l = -10; l <= 10; ++l) {
        const double z = l * a / 2.0;
        if (std::abs(z) < W.h()) S += 2.0 * std::numbers::pi * sigma * W.W(std::abs(z)) * (1.0 - std::cos(k * z));
      }
    }
    return 2.0 * kN0 * S / (rho * rho * k * k);
  }
  // composite Simpson on each of the kernel's three pieces (joints at h/3, 2h/3)
  const auto simpson = [&](const std::function<double(double)>& f) {
    double total = 0;
    for (int piece = 0; piece < 3; ++piece) {
      const int n = 2000;
      const double lo = piece / 3.0, hi = (piece + 1) / 3.0, dx = (hi - lo) / n;
      double acc = f(lo) + f(hi);
      for (int q = 1; q < n; ++q) acc += (q % 2 ? 4.0 : 2.0) * f(lo + q * dx);
      total += acc * dx / 3.0;
    }
    return total;
  };
  const double num = 4.0 * simpson([&](double r) {
                       const double x = k * r;
                       const double one_minus_sinc = x < 1e-4 ? x * x / 6.0 : 1.0 - std::sin(x) / x;
                       return r * -W.dW(r) * one_minus_sinc;
                     });
  const double den = 2.0 / 3.0 * k * k * simpson([&](double r) { return r * r * r * -W.dW(r); });
  return num / den;
}

/// A free drop (R = 2 h) in a periodic box of 8 h at T*: the fraction of its particles that left it,
/// averaged over the last half of the run. A particle has left when its kernel density is below a
/// quarter of n0: a surface particle keeps about half of the bulk density, a particle one h outside
/// the drop only its own self-contribution W(0).
struct Vapour {
  double fraction = 0, final_fraction = 0;
  std::size_t n = 0;
};
Vapour vapour_fraction(const Context& ctx, double kT, double s_ff, double mu, std::uint64_t steps) {
  SceneText t;
  t.name = "fluid-state-vapour";
  t.seed = seed_of("vapour " + toml(kT) + " " + toml(s_ff));
  t.domain(Vec3::Constant(-4.0), Vec3::Constant(4.0), {true, true, true});
  t.effects = {"pressure", "viscosity", "cohesion", "noise"};
  t.set("s_ff", s_ff).set("viscosity", mu).set("kT", kT);
  t.dt = kDt;
  t.damping = std::nullopt;
  t.steps = steps;
  t.particles = drop(Vec3::Zero(), 2.0);
  Run run = start_run(t.str(), "fluid-state vapour drop", ctx);
  Simulation& sim = *run.sim;
  Vapour v;
  v.n = sim.particles().count(Kind::fluid);
  std::vector<double> f;
  run_sampling(sim, 50, [&](const Simulation& q) {
    if (q.step_index() * 2 < steps) return;
    std::size_t gone = 0;
    for (std::size_t i = 0; i < q.particles().size(); ++i) gone += q.particles().rho[i] < 0.25 * kN0;
    f.push_back(static_cast<double>(gone) / static_cast<double>(v.n));
  });
  for (double x : f) v.fraction += x / static_cast<double>(f.size());
  v.final_fraction = f.empty() ? 0.0 : f.back();
  ctx.say("  vapour drop T* = " + fmt(kT) + " s_ff = " + fmt(s_ff) + ": vapour fraction " + fmt(v.fraction));
  return v;
}

/// Einstein force constant of the lattice: -d a_x / d x of one particle displaced by delta in the
/// perfect fcc box (T = 0), by a central difference of the backend's own forces.
double einstein_constant(const Context& ctx, int cells, double s_ff, double mu) {
  Protocol p = protocol(true);
  PointSpec s;
  s.cells = cells;
  s.s_ff = s_ff;
  s.mu = mu;
  s.transient = 1;
  Run run = start_run(point_scene(p, s), "fluid-state Einstein constant", ctx);
  const Simulation& sim = *run.sim;
  const ParticleSet& ps = sim.particles();
  const model::PairContext pc = sim.pair_context(0, kDt);
  ReferenceBackend backend;
  const double delta = 1e-4;
  double a[2];
  for (int side = 0; side < 2; ++side) {
    std::vector<Vec3> x = ps.x;
    x[0].x() += side == 0 ? delta : -delta;
    const std::vector<Vec3> v(ps.size(), Vec3::Zero());
    ForceInput in{ps.id, ps.kind, x, v, sim.config().box, sim.eos(), pc, sim.config().effects, model::BodyForce{}};
    ForceOutput out;
    backend.compute(in, out);
    a[side] = out.a[0].x();
  }
  return -(a[0] - a[1]) / (2.0 * delta);
}

struct PaperRun {
  double kT = 0;
  double D_steps = 0, D_time = 0;         ///< slope of sigma^2 (no 6), h^2/t, the two readings
  double plateau = 0, plateau_err = 0;    ///< mean sigma^2 over the time reading's window
  double exponent = 0, exponent_err = 0;  ///< d log sigma^2 / d log t over the time reading's window
  std::vector<double> t_steps, s_steps;   ///< sigma^2 from t0 = 210 steps
  std::vector<double> t_time, s_time;     ///< sigma^2 from t0 = 210 t
};

PaperRun run_paper(const Context& ctx, const Protocol& p, double kT) {
  PointSpec s;
  s.cells = p.paper_cells;
  s.kT = kT;
  s.s_ff = model::ModelParams{}.s_ff;
  s.mu = 0.1;
  s.transient = 0;
  s.plateau = p.paper_steps;
  s.structure = false;
  Run run = start_run(point_scene(p, s), "fluid-state paper protocol", ctx);
  Simulation& sim = *run.sim;
  const model::Box box = sim.config().box;
  PaperRun r;
  r.kT = kT;
  const std::uint64_t t0_steps = 210, t0_time = static_cast<std::uint64_t>(std::llround(210.0 / kDt));
  std::vector<Vec3> ref_steps, ref_time;
  std::vector<std::vector<double>> groups(4);
  const auto sigma2 = [&](const std::vector<Vec3>& ref, const std::vector<Vec3>& x, std::vector<double>* g) {
    double s2 = 0;
    std::vector<double> gs(4, 0.0), gn(4, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = (x[i] - ref[i]).squaredNorm();
      s2 += d;
      gs[group_of(i)] += d;
      gn[group_of(i)] += 1.0;
    }
    if (g)
      for (int k = 0; k < 4; ++k) g[k].push_back(gs[k] / gn[k]);
    return s2 / static_cast<double>(x.size());
  };
  run_sampling(sim, 10, [&](const Simulation& q) {
    const std::uint64_t st = q.step_index();
    if (st < t0_steps) return;
    const std::vector<Vec3> x = unwrapped_positions(q.particles(), box);
    if (st == t0_steps) ref_steps = x;
    if (st == t0_time) ref_time = x;
    if (!ref_steps.empty() && st <= 1000) {
      r.t_steps.push_back(static_cast<double>(st - t0_steps) * kDt);
      r.s_steps.push_back(sigma2(ref_steps, x, nullptr));
    }
    if (!ref_time.empty()) {
      const bool window = static_cast<double>(st) * kDt >= 260.0;
      r.t_time.push_back(static_cast<double>(st - t0_time) * kDt);
      r.s_time.push_back(sigma2(ref_time, x, window ? groups.data() : nullptr));
    }
  });
  const auto slope_from = [](const std::vector<double>& t, const std::vector<double>& y, double from) {
    std::vector<double> a, b;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= from) {
        a.push_back(t[k]);
        b.push_back(y[k]);
      }
    return fit_line(a, b).slope;
  };
  r.D_steps = slope_from(r.t_steps, r.s_steps, (260.0 - 210.0) * kDt);
  r.D_time = slope_from(r.t_time, r.s_time, 260.0 - 210.0);
  std::vector<double> gm;
  for (const auto& g : groups) {
    double m = 0;
    for (double v : g) m += v;
    gm.push_back(m / static_cast<double>(g.size()));
  }
  const BlockMean pm = block_mean(gm, 4);
  r.plateau = pm.mean;
  r.plateau_err = pm.error;
  // caged or not: the log-log slope of sigma^2 over the window (lags >= 50 t), per group for its error
  std::vector<double> lt;
  for (double t : r.t_time)
    if (t >= 50.0) lt.push_back(std::log(t));
  const auto log_slope = [&](const std::vector<double>& y) {
    std::vector<double> ly;
    for (std::size_t k = y.size() - lt.size(); k < y.size(); ++k) ly.push_back(std::log(std::max(y[k], 1e-300)));
    return fit_line(lt, ly).slope;
  };
  r.exponent = log_slope(r.s_time);
  std::vector<double> ge;
  for (const auto& g : groups) ge.push_back(log_slope(g));
  r.exponent_err = block_mean(ge, 4).error;
  ctx.say("  paper protocol T* = " + fmt(kT) + ": D(steps) = " + fmt(r.D_steps) + ", D(time) = " + fmt(r.D_time) +
          ", plateau = " + fmt(r.plateau) + " +- " + fmt(r.plateau_err));
  return r;
}

/// The onsets of the critical-angle case (its CSV in the output folder), for item 6.
struct Onset {
  double R = 0, ratio = 0, kT = 0, alpha = 0, theta = 0;
};
std::vector<Onset> read_onsets(const std::filesystem::path& file) {
  std::vector<Onset> v;
  std::ifstream in(file);
  if (!in) return v;
  std::string line;
  std::vector<std::string> cols;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (cols.empty()) {
      cols = f;
      continue;
    }
    std::map<std::string, double> m;
    for (std::size_t k = 0; k < f.size() && k < cols.size(); ++k) m[cols[k]] = std::stod(f[k]);
    bool complete = true;
    for (const char* c : {"R", "ratio", "kT", "alpha", "theta_A", "theta_R"})
      complete = complete && m.count(c) && std::isfinite(m[c]);
    if (!complete) continue;  // no onset up to the last inclination (alpha NaN), or an older file
    v.push_back({m["R"], m["ratio"], m["kT"], m["alpha"], 0.5 * (m["theta_A"] + m["theta_R"])});
  }
  return v;
}

}  // namespace

CaseResult run_fluid_state(const Context& ctx) {
  CaseResult r = start_case(ctx, "fluid-state");
  const Protocol p = protocol(ctx.quick);
  const double sff0 = model::ModelParams{}.s_ff;

  // --- 1. the phase map -------------------------------------------------------------------------
  Table map{{"kT",
             "s_ff",
             "mu",
             "quenched",
             "N",
             "T_over_Tstar",
             "Q6",
             "Q6_err",
             "q6_local",
             "msd_exponent",
             "msd_exponent_err",
             "msd_plateau",
             "D_msd",
             "D_msd_err",
             "D_gk",
             "D_gk_err",
             "D_first_half",
             "D_second_half",
             "D_halves_err",
             "kinetic_per_particle",
             "stationary",
             "phase"},
            {}};
  Table msd{{"kT", "s_ff", "mu", "quenched", "lag", "msd"}, {}};
  std::vector<PointResult> points;
  for (double sff : p.sffs)
    for (double mu : p.mus)
      for (int q = 0; q < (p.quenched_start ? 2 : 1); ++q)
        for (double kT : p.kTs) {
          PointSpec s;
          s.cells = p.cells;
          s.kT = kT;
          s.s_ff = sff;
          s.mu = mu;
          s.quench = q == 1;
          s.transient = p.transient;
          s.plateau = p.plateau;
          PointResult pr = run_point(ctx, p, s);
          map.add({kT,
                   sff,
                   mu,
                   static_cast<double>(q),
                   static_cast<double>(pr.n),
                   pr.T.mean,
                   pr.q6,
                   pr.q6_err,
                   pr.q6_local,
                   pr.msd.exponent,
                   pr.exponent_err,
                   pr.msd.plateau,
                   pr.msd.D,
                   pr.D_err,
                   pr.D_gk,
                   pr.D_gk_err,
                   pr.D1,
                   pr.D2,
                   pr.D12_err,
                   pr.kinetic,
                   pr.stationary ? 1.0 : 0.0,
                   static_cast<double>(pr.phase)});
          for (std::size_t k = 0; k < pr.msd_series.lag.size(); ++k)
            msd.add({kT, sff, mu, static_cast<double>(q), pr.msd_series.lag[k], pr.msd_series.msd[k]});
          points.push_back(std::move(pr));
        }
  map.write(ctx, r, "fluid-state-map.csv",
            "phase: 0 liquid, 1 glass, 2 crystal, 3 mixed (classify_phase: Q6 >= 0.2 ordered; MSD exponent - 2 err >= "
            "0.8 flows, + 2 err < 0.5 caged)");
  msd.write(ctx, r, "fluid-state-msd.csv", "origin-averaged MSD of each map point (centre-of-mass drift removed)");

  // melting temperature bracket per series: the highest solid T* below the lowest liquid T*
  for (double sff : p.sffs)
    for (double mu : p.mus)
      for (int q = 0; q < (p.quenched_start ? 2 : 1); ++q) {
        double lo = -1, hi = -1;
        for (const auto& pt : points) {
          if (pt.spec.s_ff != sff || pt.spec.mu != mu || pt.spec.quench != (q == 1) || !pt.stationary) continue;
          if (pt.phase == Phase::liquid && hi < 0) hi = pt.spec.kT;
          if ((pt.phase == Phase::crystal || pt.phase == Phase::glass) && (hi < 0)) lo = pt.spec.kT;
        }
        const std::string series = "s_ff = " + fmt(sff) + ", mu = " + fmt(mu) + (q ? ", quenched" : ", lattice");
        r.reports.push_back(
            {"highest solid T* below the first liquid, " + series, lo, 0.0,
             "stationary points only; -1: none; the melting temperature lies between this and the next"});
        r.reports.push_back({"lowest liquid T*, " + series, hi, 0.0, "-1: no liquid up to the highest T*"});
      }
  // a free drop at the highest T* of the map, at each cohesion: does it stay a drop?
  for (double sff : p.sffs) {
    const double Tmax = p.kTs.back();
    const Vapour v = vapour_fraction(ctx, Tmax, sff, 0.1, ctx.quick ? 1000 : 2500);
    r.reports.push_back({"vapour fraction of a free R = 2 h drop at T* = " + fmt(Tmax) + ", s_ff = " + fmt(sff),
                         v.fraction, 0.0,
                         "particles below a quarter of n0 in kernel density, mean over the run's second half (" +
                             std::to_string(v.n) + " particles, mu = 0.1); at the end " + fmt(v.final_fraction)});
  }
  // the quick mode's mechanism checks: the lattice at 1e-5 does not flow, the box at 1e-2 does
  for (const auto& pt : points) {
    if (pt.spec.s_ff != sff0) continue;
    const std::string at = " at T* = " + fmt(pt.spec.kT) + ", mu = " + fmt(pt.spec.mu) +
                           (pt.spec.quench ? " (quenched)" : " (lattice start)");
    if (pt.spec.kT >= 1e-2 && !pt.spec.quench)
      r.checks.push_back(make_check("MSD exponent" + at, pt.msd.exponent, pt.exponent_err, 1.0,
                                    0.1 + 3.0 * pt.exponent_err, Relation::within,
                                    "the box melts at T* = 1e-2 (a liquid: MSD ~ t); 3 standard errors (4 groups) plus "
                                    "0.1 for the window's residual short-time curvature"));
    if (pt.spec.kT == 1e-5 && !pt.spec.quench)
      r.checks.push_back(make_check("Q6" + at, pt.q6, pt.q6_err, kOrderedQ6, 3.0 * pt.q6_err, Relation::at_least,
                                    "the lattice started at T* = 1e-5 stays ordered: Q6 above the ordered threshold "
                                    "0.2 (fcc 0.575; an isotropic set of 6N bonds gives 1/sqrt(6N) = 0.018)"));
  }

  // --- 3. diffusion in the liquid window (mu = 1 lattice-start series at s_ff = 0.18) ------------
  Table diff{{"kT", "mu", "L", "D_msd", "D_msd_err", "D_gk", "D_gk_err", "D_meanfield", "Sc", "Sc_paper"}, {}};
  std::vector<double> dT, dD, dE;
  const PointResult* yh_small = nullptr;
  for (const auto& pt : points) {
    if (pt.spec.s_ff != sff0 || pt.spec.quench || pt.phase != Phase::liquid) continue;
    const double Dmf = pt.spec.kT * kN0 / (2.0 * pt.spec.mu * 18.0);
    const double Sc = pt.spec.mu / (kN0 * pt.msd.D), Sc_paper = pt.spec.mu / (kN0 * 6.0 * pt.msd.D * kDt);
    diff.add({pt.spec.kT, pt.spec.mu, pt.Lz, pt.msd.D, pt.D_err, pt.D_gk, pt.D_gk_err, Dmf, Sc, Sc_paper});
    const std::string at = " at T* = " + fmt(pt.spec.kT) + ", mu = " + fmt(pt.spec.mu);
    const double e = pt.D_diff_err;
    r.checks.push_back(make_check(
        "D(Green-Kubo) - D(MSD)" + at, pt.D_gk - pt.msd.D, e, 0.0, 3.0 * e, Relation::within,
        "two independent estimates of D (VACF integral to 5 friction times, at least 10 t; "
        "MSD slope past 2 friction times); 3 standard errors of the difference over 4 particle groups (the two "
        "estimates share the particles, so the difference is taken per group)"));
    r.reports.push_back({"D / mean-field kT n/(2 mu 18.0)" + at, pt.msd.D / Dmf, pt.D_err / Dmf, ""});
    r.reports.push_back({"Schmidt number mu/(rho D)" + at, Sc, Sc * pt.D_err / pt.msd.D,
                         "the paper's eq. 17 convention (MSD per step, no 6) gives " + fmt(Sc_paper)});
    if (pt.spec.mu == 1.0) {
      dT.push_back(pt.spec.kT);
      dD.push_back(pt.msd.D);
      dE.push_back(std::max(pt.D_err, 1e-30));
      if (pt.spec.kT == p.liquid_kT) yh_small = &pt;
    }
  }
  if (dT.size() >= 3) {
    const OriginFit f = fit_origin(dT, dD, dE);
    const LineFit g = fit_line(dT, dD, dE);
    r.reports.push_back({"slope dD/dT* through the origin, mu = 1", f.slope, f.slope_error, ""});
    for (std::size_t k = 0; k < dT.size(); ++k)
      r.reports.push_back(
          {"residual D - slope T* at T* = " + fmt(dT[k]) + ", mu = 1 [h^2/t]", dD[k] - f.slope * dT[k], dE[k], ""});
    r.checks.push_back(make_check("intercept of D against T* in the liquid window, mu = 1 [h^2/t]", g.intercept,
                                  g.intercept_error, 0.0, 3.0 * g.intercept_error, Relation::within,
                                  "D proportional to T* at fixed viscosity (Stokes-Einstein): the line passes through "
                                  "the origin within 3 standard errors of its intercept"));
  }

  // --- 2. the Kolmogorov viscometer --------------------------------------------------------------
  Table visc{{"kind", "kT", "s_ff", "mu", "Lz", "A", "U", "U_err", "U_newton", "mu_eff"}, {}};
  std::vector<double> nk2, nmu, nmu_err;
  for (int cz : p.newton_cells_z) {
    // cohesionless, T* = 0: the operator's own effective viscosity at k = 2 pi / L_z
    PointSpec s;
    s.cells = 5;
    s.cells_z = cz;
    s.kT = 0;
    s.s_ff = 0;
    s.mu = 1.0;
    s.structure = false;
    const double Lz = cz * fcc_cell(), k2 = std::pow(2.0 * std::numbers::pi / Lz, 2);
    const double tau = kN0 / (s.mu * k2);  // viscous relaxation time of the mode
    s.A = 0.01 * s.mu * k2 / kN0;          // U_newton = 0.01 (Mach 0.01)
    s.U0 = 0.01;
    const auto steps = static_cast<std::uint64_t>(std::ceil(tau / kDt));
    s.transient = 6 * steps;  // the start's offset from the steady U decays as e^{-t/tau}: e^{-6} at the window
    s.plateau = 2 * steps;
    const PointResult pr = run_point(ctx, p, s);
    const double mu_eff = s.A * kN0 / (k2 * pr.U.mean);
    const double transient_bound = std::abs(s.U0 - pr.U.mean) / pr.U.mean * std::exp(-6.0);
    const double mu_err = mu_eff * pr.U.error / pr.U.mean;
    nk2.push_back(k2);
    nmu.push_back(mu_eff);
    nmu_err.push_back(mu_err);
    visc.add({0, 0, 0, s.mu, Lz, s.A, pr.U.mean, pr.U.error, 0.01, mu_eff});
    const double k = 2.0 * std::numbers::pi / Lz;
    const double f = morris_response(k, Sum::continuum), f_lat = morris_response(k, Sum::lattice),
                 f_slide = morris_response(k, Sum::sliding);
    const double quadrature = std::max(std::abs(f_lat - f), std::abs(f_slide - f));
    r.checks.push_back(make_check(
        "mu_eff / mu, cohesionless, T* = 0, L_z = " + fmt(Lz) + " h", mu_eff / s.mu, mu_err / s.mu, f,
        3.0 * mu_err / s.mu + quadrature + transient_bound, Relation::within,
        "the Morris operator's response at k = 2 pi / L_z, f(k) = " + fmt(f) +
            " (the kernel's smoothing, integrated; morris_response): 3 standard errors (10 blocks of the mode "
            "amplitude), plus the lattice's quadrature error, bracketed by the lattice at rest (" +
            fmt(f_lat) + ") and sliding layers (" + fmt(f_slide) + "): " + fmt(quadrature) +
            ", plus what is left of the start's offset after 6 relaxation times, |U0 - U|/U e^-6 = " +
            fmt(transient_bound)));
    r.reports.push_back(
        {"kernel smoothing f(k) at L_z = " + fmt(Lz) + " h", f, 0.0,
         "continuum; the fcc lattice at rest gives " + fmt(f_lat) + ", sliding layers " + fmt(f_slide)});
  }
  if (nk2.size() == 2) {
    // mu(k) = mu_inf + c k^2: two lengths give mu_inf; its truncation error is bounded by the k^2 step
    // times (k_long / k_short)^2 (the next term, if the series falls geometrically)
    const double c = (nmu[0] - nmu[1]) / (nk2[0] - nk2[1]);
    const double inf = nmu[1] - c * nk2[1];
    const double trunc = std::abs(c * nk2[1]) * nk2[1] / nk2[0];
    const double e = std::hypot(nmu_err[1] * nk2[0] / (nk2[0] - nk2[1]), nmu_err[0] * nk2[1] / (nk2[0] - nk2[1]));
    r.checks.push_back(make_check("mu_eff(k -> 0) / mu, cohesionless, T* = 0", inf / 1.0, e, 1.0, 3.0 * e + trunc,
                                  Relation::within,
                                  "the Morris viscosity is consistent (model.md §5): mu_eff -> mu as k h -> 0; "
                                  "extrapolated in k^2 from two box lengths, 3 standard errors (10 blocks of the "
                                  "mode amplitude) plus the extrapolation's truncation bound " +
                                      fmt(trunc)));
    r.reports.push_back({"smoothing coefficient c of mu_eff = mu (1 + c k^2) [h^2]", c, 0.0, ""});
  }
  double mu_eff_liquid = std::numeric_limits<double>::quiet_NaN();
  if (!ctx.quick) {
    // the cohesive liquid at liquid_kT, mu = 1, L_z = 10 cells: U against A over a decade
    std::vector<double> As, Us, Ue;
    for (double A : p.liquid_As) {
      PointSpec s;
      s.cells = 5;
      s.cells_z = 10;
      s.kT = p.liquid_kT;
      s.s_ff = sff0;
      s.mu = 1.0;
      s.A = A;
      s.structure = false;
      const double Lz = 10 * fcc_cell(), k2 = std::pow(2.0 * std::numbers::pi / Lz, 2);
      const double tau = kN0 / (s.mu * k2);
      const auto steps = static_cast<std::uint64_t>(std::ceil(tau / kDt));
      s.U0 = model::kolmogorov_amplitude_newtonian(A, kN0, Lz, s.mu);
      s.transient = 3 * steps;
      s.plateau = 15 * steps;
      const PointResult pr = run_point(ctx, p, s);
      As.push_back(A);
      Us.push_back(pr.U.mean);
      Ue.push_back(std::max(pr.U.error, 1e-30));
      visc.add({1, s.kT, sff0, s.mu, Lz, A, pr.U.mean, pr.U.error, s.U0, A * kN0 / (k2 * pr.U.mean)});
    }
    const OriginFit f = fit_origin(As, Us, Ue);
    const LineFit g = fit_line(As, Us, Ue);
    const double Lz = 10 * fcc_cell(), k2 = std::pow(2.0 * std::numbers::pi / Lz, 2);
    mu_eff_liquid = f.slope > 0 ? kN0 / (k2 * f.slope) : std::numeric_limits<double>::quiet_NaN();
    const double mu_err = mu_eff_liquid * f.slope_error / f.slope;
    r.checks.push_back(make_check("intercept of U against A in the liquid (T* = " + fmt(p.liquid_kT) + ") [h/t]",
                                  g.intercept, g.intercept_error, 0.0, 3.0 * g.intercept_error, Relation::within,
                                  "a Newtonian liquid: U linear in A through the origin (no yield stress); 3 standard "
                                  "errors of the intercept"));
    r.reports.push_back({"mu_eff / mu of the cohesive liquid at T* = " + fmt(p.liquid_kT) + ", L_z = " + fmt(Lz) + " h",
                         mu_eff_liquid, mu_err,
                         "includes the kinetic share; the kernel's smoothing alone gives f(k) = " +
                             fmt(morris_response(2.0 * std::numbers::pi / Lz, Sum::continuum)) +
                             " at this L_z; compare rho D below"});
    if (yh_small)
      r.reports.push_back({"kinetic share estimate rho D / mu at T* = " + fmt(p.liquid_kT), kN0 * yh_small->msd.D, 0.0,
                           "order of the momentum carried by the particles' own motion"});
    // U against A at the paper's T* from the lattice, s_ff = 0.18, mu = 0.1 (the paper's)
    double held = -1, flows = -1;
    for (double A : p.yield_As) {
      PointSpec s;
      s.cells = 5;
      s.kT = 3e-6;
      s.s_ff = sff0;
      s.mu = 0.1;
      s.A = A;
      s.structure = false;
      s.transient = p.yield_steps / 2;
      s.plateau = p.yield_steps / 2;
      const double Lz = 5 * fcc_cell();
      const PointResult pr = run_point(ctx, p, s);
      const double UN = model::kolmogorov_amplitude_newtonian(A, kN0, Lz, s.mu);
      visc.add({2, s.kT, sff0, s.mu, Lz, A, pr.U.mean, pr.U.error, UN,
                A * kN0 * Lz * Lz / (4 * std::numbers::pi * std::numbers::pi * pr.U.mean)});
      // held: under a tenth of the Newtonian response (the transient of a liquid with mu: 1 - e^{-t/tau}
      // reaches 0.75 of U_N at the window's start, 75 t / 54 t); flows: above half of it
      if (pr.U.mean > 0.5 * UN && flows < 0) flows = A;
      if (pr.U.mean < 0.1 * UN && flows < 0) held = A;  // held below the first amplitude that flows
      if (pr.U.mean < 0.1 * UN && flows > 0)
        r.notes.push_back("the yield scan is not monotone: A = " + fmt(A) + " is held above A = " + fmt(flows) +
                          ", which flowed");
      r.reports.push_back({"U / U_newton at T* = 3e-6, A = " + fmt(A), pr.U.mean / UN, pr.U.error / UN, ""});
    }
    const double Ly = 5 * fcc_cell();  // the yield runs' L_z
    const auto tau_y = [&](double A) { return A < 0 ? -1.0 : kN0 * A * Ly / (2.0 * std::numbers::pi); };
    r.reports.push_back({"yield stress bracket low tau_y(A held) at T* = 3e-6 [m/(h t^2)]", tau_y(held), 0.0,
                         "rho A L_z / (2 pi) at the largest A held (U < 0.1 U_newton); -1: none held"});
    r.reports.push_back({"yield stress bracket high tau_y(A flows) at T* = 3e-6 [m/(h t^2)]", tau_y(flows), 0.0,
                         "at the smallest A that flows (U > 0.5 U_newton); -1: none flowed"});
    // --- 6. what the yield stress does to drops ---------------------------------------------------
    const auto onsets = read_onsets(ctx.out / "critical-angle-points.csv");
    if (held > 0 && !onsets.empty())
      for (const auto& o : onsets) {
        const double V = 4.0 / 3.0 * std::numbers::pi * o.R * o.R * o.R;
        const double th = o.theta * std::numbers::pi / 180.0;
        const double Rc =
            std::cbrt(3.0 * V / (std::numbers::pi * (2.0 - 3.0 * std::cos(th) + std::pow(std::cos(th), 3))));
        const double a = Rc * std::sin(th);
        const double Fy = tau_y(held) * std::numbers::pi * a * a;
        const double Fg = kN0 * V * kCriticalAngleGravity * std::sin(o.alpha * std::numbers::pi / 180.0);
        r.reports.push_back({"tau_y(held) x base area / (rho g V sin alpha) at R = " + fmt(o.R) +
                                 ", s_sf/s_ff = " + fmt(o.ratio) + (o.kT > 0 ? ", noise" : ""),
                             Fy / Fg, 0.0, "alpha = " + fmt(o.alpha) + " deg, base radius " + fmt(a) + " h"});
      }
    else
      r.notes.push_back(
          "Item 6 (retention by the yield stress) needs critical-angle-points.csv in the output folder "
          "and a held amplitude; " +
          std::string(onsets.empty() ? "the CSV was not found." : "no amplitude was held."));

    // Yeh-Hummer: the liquid_kT point in a second box
    if (yh_small) {
      PointSpec s = yh_small->spec;
      s.cells = p.yh_cells;
      const PointResult big = run_point(ctx, p, s);
      diff.add({s.kT, s.mu, big.Lz, big.msd.D, big.D_err, big.D_gk, big.D_gk_err, s.kT * kN0 / (2 * s.mu * 18.0),
                s.mu / (kN0 * big.msd.D), s.mu / (kN0 * 6 * big.msd.D * kDt)});
      const double mu_h = std::isfinite(mu_eff_liquid) ? mu_eff_liquid : s.mu;
      const double pred = 2.837297 * s.kT / (6.0 * std::numbers::pi * mu_h) * (1.0 / yh_small->Lz - 1.0 / big.Lz);
      const double e = std::hypot(big.D_err, yh_small->D_err);
      r.checks.push_back(
          make_check("D(L = " + fmt(big.Lz) + ") - D(L = " + fmt(yh_small->Lz) + ") at T* = " + fmt(s.kT) + " [h^2/t]",
                     big.msd.D - yh_small->msd.D, e, pred, 3.0 * e, Relation::within,
                     "Yeh-Hummer: D(L) = D_inf - 2.837 kT / (6 pi mu_eff L), mu_eff from the "
                     "viscometer; 3 combined standard errors"));
    }
  }
  visc.write(ctx, r, "fluid-state-viscometer.csv",
             "kind 0: cohesionless T* = 0; 1: cohesive liquid; 2: the paper's T* from the lattice");
  diff.write(ctx, r, "fluid-state-diffusion.csv", "liquid points of the map at s_ff = 0.18 (lattice start)");

  // --- 4. the paper's protocol ----------------------------------------------------------------------
  if (!p.paper_kTs.empty()) {
    // Schmidt numbers: mu / (rho D) with D in h^2/t, and the paper's eq. 17 convention (D per step, no 6 in it)
    Table pp{{"kT", "D_steps", "D_time", "plateau", "plateau_err", "plateau_einstein", "exponent", "exponent_err",
              "Sc_steps_reading", "Sc_time_reading", "Sc_steps_reading_per_step"},
             {}};
    Table ps{{"kT", "reading", "t", "sigma2"}, {}};
    const double kE = einstein_constant(ctx, p.paper_cells, sff0, 0.1);
    r.reports.push_back({"Einstein force constant of the fcc lattice [m/t^2]", kE, 0.0,
                         "-d a_x/d x of one particle displaced in the perfect lattice (central difference)"});
    std::vector<double> kT, pl, pe;
    for (double T : p.paper_kTs) {
      const PaperRun pr = run_paper(ctx, p, T);
      const double ein = 6.0 * T / kE;
      pp.add({T, pr.D_steps, pr.D_time, pr.plateau, pr.plateau_err, ein, pr.exponent, pr.exponent_err,
              0.1 / (kN0 * pr.D_steps), 0.1 / (kN0 * pr.D_time), 0.1 / (kN0 * pr.D_steps * kDt)});
      r.checks.push_back(
          make_check("positional-variance exponent (time reading, lags >= 50 t) at T* = " + fmt(T), pr.exponent,
                     pr.exponent_err, kCagedExponent, 3.0 * pr.exponent_err, Relation::at_most,
                     "caged, the premise of the plateau gate: sigma^2 grows slower than t^0.5 (a liquid gives "
                     "1, where plateau / T* would be constant too); 3 standard errors of 4 particle groups"));
      for (std::size_t k = 0; k < pr.t_steps.size(); ++k) ps.add({T, 0, pr.t_steps[k], pr.s_steps[k]});
      for (std::size_t k = 0; k < pr.t_time.size(); k += 10) ps.add({T, 1, pr.t_time[k], pr.s_time[k]});
      kT.push_back(T);
      pl.push_back(pr.plateau);
      pe.push_back(pr.plateau_err);
      r.reports.push_back(
          {"paper protocol D (steps reading: t0 = 210 steps, slope from 260) at T* = " + fmt(T) + " [h^2/t]",
           pr.D_steps, 0.0, "eq. 17: slope of sigma_r^2 (no 6)"});
      r.reports.push_back(
          {"paper protocol D (time reading: t0 = 210 t, slope 260-500 t) at T* = " + fmt(T) + " [h^2/t]", pr.D_time,
           0.0, ""});
      r.reports.push_back({"cage plateau / Einstein prediction 6 kT / k_E at T* = " + fmt(T), pr.plateau / ein,
                           pr.plateau_err / ein, "the Einstein cage (independent sites) underestimates <u^2>"});
    }
    const auto cc = evaluate_cage_plateau(kT, pl, pe);
    r.checks.insert(r.checks.end(), cc.begin(), cc.end());
    const LineFit f = fit_line(kT, pl);
    r.reports.push_back({"R^2 of the plateau against T*", f.r2, 0.0, ""});
    pp.write(ctx, r, "fluid-state-paper.csv", "the paper's protocol (eq. 17) in its 4 h box from the lattice");
    ps.write(ctx, r, "fluid-state-paper-variance.csv", "sigma_r^2 against time; reading 0: steps, 1: time units");
  }

  std::ostringstream note;
  note << "Box " << p.cells << "^3 fcc cells (" << fmt(p.cells * fcc_cell())
       << " h, 500 particles), periodic, dt = " << kDt << "; " << p.transient << " steps at T* then " << p.plateau
       << " sampled (velocities every 5 steps, positions every 25, Q6 at 4 frames)";
  if (p.quenched_start)
    note << "; the quenched start melts at T* = " << p.melt_kT << " for " << p.melt << " steps and ramps to T* over "
         << p.quench << " steps (rate (1e-2 - T*) / " << fmt(p.quench * kDt) << " t)";
  note << ". Phases (classify_phase): ordered if Q6 >= 0.2; flows if the MSD exponent minus 2 errors is >= 0.8; caged "
          "if plus 2 errors it is < 0.5; liquid = flows and not ordered, crystal/glass = caged and ordered/not; else "
          "mixed. Each point is also marked stationary or not (stationary_state: T_kin/T* within 0.05 + 3 errors of "
          "1, at T* = 0 nothing moving, D not falling between the plateau's halves by more than 3 errors); the "
          "melting brackets use stationary points only. T* = 0 on the lattice is frozen (nothing moves).";
  r.notes.push_back(note.str());
  return r;
}

}  // namespace pfsph::verify
