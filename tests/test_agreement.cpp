// The optimised backend against the reference (both from one test body): neighbour finding against
// brute force, densities/pressures/accelerations/virials/energies/wall parts (a_wall) for every effect combination with
// and without walls and periodic axes, 200-step trajectories, bit-identical results for 1, 2 and 4
// threads, and disabled effects (not dispatched, and contributing exactly nothing).
//
// Tolerance of the one-state comparison (docs/reports/performance.md, "Agreement"): both backends add the
// same pair terms (model/pair.hpp) for the same pairs, in different orders and, in the optimised
// build, with fused multiply-adds. A sum of n terms computed in two orders differs by at most
// 2 (n - 1) u sum|t| (u = 2^-53; Higham, Accuracy and Stability, eq. 4.4), plus a few u |t| per term
// for the contraction. With n <= 400 neighbours that is < 1e-13 sum|t|: the bound 1e-12 sum|t|
// leaves a factor 10 and still catches any wrong or missing term (one pair's term is ~1e-3 of the
// sum). sum|t| counts, for the pressure term, the EOS's own magnitudes |P| + rho dP/drho (P is itself a
// difference, c^2 rho - c^2 rho0, whose rounding the force inherits).
#define BOOST_TEST_MODULE agreement
#include <boost/test/unit_test.hpp>

#include <omp.h>

#include <functional>
#include <iomanip>
#include <iostream>
#include <random>
#include <set>

#include "io/scene.hpp"
#include "optimized/gather.hpp"
#include "optimized/optimized_backend.hpp"
#include "reference/reference_backend.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;

namespace {

constexpr double kTol = 1e-12;

// Coverage and sanitizer builds run at -O0: there the tests do a representative subset of the work
// (fewer particles, effect sets that switch every term on and off, fewer steps). The Release build
// runs everything, at 1, 2 and 4 threads.
#ifdef PFSPH_INSTRUMENTED
constexpr bool kInstrumented = true;
#else
constexpr bool kInstrumented = false;
#endif

/// The effect sets the force comparison runs: all of them (model::effect_set_count), or
/// (instrumented) none, the bulk set, the wall set, all pair terms, and everything.
std::vector<unsigned> effect_masks() {
  if (!kInstrumented) {
    std::vector<unsigned> all(model::effect_set_count);
    for (unsigned m = 0; m < model::effect_set_count; ++m) all[m] = m;
    return all;
  }
  using model::Effect;
  const model::EffectSet bulk =
      model::EffectSet{}.with(Effect::pressure).with(Effect::viscosity).with(Effect::cohesion);
  return {0, bulk.mask, bulk.with(Effect::adhesion).mask, model::pair_term_mask, model::all_effects_mask};
}

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

/// All interacting pairs (r^2 < h^2) by brute force, as input-index pairs (fluid-fluid and
/// fluid-solid; solid-solid pairs do not interact).
PairSet brute_pairs(const model::Box& box, double h, const std::vector<Vec3>& x, const std::vector<Kind>& kind) {
  PairSet s;
  for (std::uint32_t a = 0; a < x.size(); ++a)
    for (std::uint32_t b = a + 1; b < x.size(); ++b) {
      if (kind[a] == Kind::solid && kind[b] == Kind::solid) continue;
      if (box.displacement(x[a], x[b]).squaredNorm() < h * h) s.insert({a, b});
    }
  return s;
}

/// The pairs the PairFinder's lists hold within h, as input-index pairs; fails on a duplicate.
PairSet finder_pairs(const opt::PairFinder& f, const model::Box& box, double h, const std::vector<Vec3>& x) {
  PairSet s;
  const auto& fi = f.fluid_input();
  const auto& si = f.solid_input();
  std::size_t duplicates = 0;
  for (std::size_t i = 0; i < f.fluid_count(); ++i) {
    for (auto k = f.ff_begin(i); k < f.ff_end(i); ++k) {
      const std::uint32_t a = fi[i], b = fi[f.ff_list()[k]];
      if (box.displacement(x[a], x[b]).squaredNorm() < h * h)
        duplicates += !s.insert({std::min(a, b), std::max(a, b)}).second;
    }
    for (auto k = f.fs_begin(i); k < f.fs_end(i); ++k) {
      const std::uint32_t a = fi[i], b = si[f.fs_list()[k]];
      if (box.displacement(x[a], x[b]).squaredNorm() < h * h)
        duplicates += !s.insert({std::min(a, b), std::max(a, b)}).second;
    }
  }
  BOOST_TEST(duplicates == 0u);
  return s;
}

void check_neighbours(const std::string& what, const model::Box& box, const std::vector<Vec3>& x,
                      const std::vector<Kind>& kind, double skin = 0.1) {
  BOOST_TEST_CONTEXT(what) {
    std::vector<std::uint32_t> id(x.size());
    for (std::uint32_t i = 0; i < id.size(); ++i) id[i] = i;
    opt::PairFinder f;
    f.build(box, 1.0, skin, x, kind, id, 2);
    const PairSet want = brute_pairs(box, 1.0, x, kind);
    const PairSet got = finder_pairs(f, box, 1.0, x);
    BOOST_TEST(want.size() > 0u);
    BOOST_TEST(got.size() == want.size());
    BOOST_TEST((got == want));
    // Every fluid slot appears exactly once in the colour phases.
    std::vector<int> seen(f.fluid_count(), 0);
    for (const auto& ph : f.phases())
      for (const auto& c : ph)
        for (auto s = c[0]; s < c[1]; ++s) ++seen[s];
    BOOST_TEST(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(f.fluid_count()));
    // The colouring's promise: within a phase, no two columns write into the same particle (a
    // column writes its own slots and the fluid j of its lists).
    std::size_t clashes = 0;
    for (const auto& ph : f.phases()) {
      std::vector<int> writer(f.fluid_count(), -1);
      for (std::size_t c = 0; c < ph.size(); ++c) {
        auto claim = [&](std::size_t s) {
          if (writer[s] != -1 && writer[s] != static_cast<int>(c)) ++clashes;
          writer[s] = static_cast<int>(c);
        };
        for (auto s = ph[c][0]; s < ph[c][1]; ++s) {
          claim(s);
          for (auto k = f.ff_begin(s); k < f.ff_end(s); ++k) claim(f.ff_list()[k]);
        }
      }
    }
    BOOST_TEST(clashes == 0u);
    // The padding points at the sentinel slot only.
    std::size_t bad_padding = 0;
    for (std::size_t i = 0; i < f.fluid_count(); ++i) {
      BOOST_TEST_REQUIRE((f.ff_begin(i + 1) - f.ff_begin(i)) % opt::PairFinder::kBlock == 0u);
      for (auto k = f.ff_end(i); k < f.ff_begin(i + 1); ++k) bad_padding += f.ff_list()[k] != f.fluid_count();
      for (auto k = f.fs_end(i); k < f.fs_begin(i + 1); ++k) bad_padding += f.fs_list()[k] != f.solid_count();
    }
    BOOST_TEST(bad_padding == 0u);
  }
}

std::vector<Kind> kinds(std::size_t n, double solid_fraction, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution b(solid_fraction);
  std::vector<Kind> k(n);
  for (auto& v : k) v = b(rng) ? Kind::solid : Kind::fluid;
  return k;
}

model::Box make_box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic) {
  model::Box b;
  b.lo = lo;
  b.hi = hi;
  b.periodic = periodic;
  return b;
}

std::vector<Vec3> uniform(const model::Box& box, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> x(n);
  for (auto& p : x)
    for (int d = 0; d < 3; ++d) p[d] = std::uniform_real_distribution<double>(box.lo[d], box.hi[d])(rng);
  return x;
}

/// A handful of particles in a box, with what a backend call needs (pressure only).
struct SmallState {
  ParticleSet p;
  RunConfig cfg;
  model::Eos eos;
  model::PairContext ctx;
  SmallState(const model::Box& box, const std::vector<std::pair<Kind, Vec3>>& particles)
      : cfg(test::config(box, test::effects({model::Effect::pressure}))), eos(cfg.params.eos) {
    for (const auto& [k, x] : particles) p.add(k, x);
    p.resize_fields();
    ctx = Simulation(cfg, p, std::make_unique<ReferenceBackend>()).pair_context(0, 0.01);
  }
  ForceInput input() const {
    return ForceInput{p.id, p.kind, p.x, p.v, cfg.box, eos, ctx, cfg.effects, model::BodyForce{}};
  }
};

// ---------------------------------------------------------------------------------------------
// One state, both backends.

struct Case {
  std::string name;
  RunConfig cfg;
  ParticleSet p;
};

/// Loads a scene and perturbs it: positions by up to 0.05 h, velocities by up to 0.02 (so that the
/// viscous and wall terms are not zero).
Case scene_case(const std::string& name, const std::string& file, const std::vector<std::string>& sets = {}) {
  io::Scene s = io::load_scene(test::source_path(file), sets);
  ParticleSet p = io::build_particles(s);  // first: it fills in s.run.walls (the plates' surfaces)
  Case c{name, s.run, std::move(p)};
  std::mt19937_64 rng(std::hash<std::string>{}(name));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    if (!c.p.is_fluid(i)) continue;
    c.p.x[i] += 0.05 * Vec3(u(rng), u(rng), u(rng));
    c.cfg.box.wrap(c.p.x[i], c.p.image[i]);
    c.p.v[i] = 0.02 * Vec3(u(rng), u(rng), u(rng));
  }
  return c;
}

std::vector<Case>& cases() {
  static std::vector<Case> all = [] {
    std::vector<Case> v;
    v.push_back(scene_case("periodic bulk", "tests/data/tiny.toml"));
    v.push_back(scene_case("drop on plate, periodic x y", "tests/data/wall-drop.toml"));
    v.push_back(scene_case("drop on plate, periodic x only", "tests/data/wall-drop.toml",
                           {"domain.periodic=[true, false, false]"}));
    v.push_back(
        scene_case("free drop, open box", "tests/data/wall-drop.toml", {"domain.periodic=[false, false, false]"}));
    // a moving wall: the solid's velocity enters the viscous term
    Case m = scene_case("drop under a moving plate", "tests/data/wall-drop.toml");
    for (std::size_t i = 0; i < m.p.size(); ++i)
      if (!m.p.is_fluid(i)) m.p.v[i] = Vec3(0.01, -0.005, 0.0);
    m.name = "drop on a moving plate";
    v.push_back(std::move(m));
    // walls with their own summed density and pressure (wall_pressure = summed)
    v.push_back(scene_case("drop on plate, periodic x y, summed wall", "tests/data/wall-drop.toml",
                           {"physics.wall_pressure=\"summed\""}));
    v.push_back(scene_case("drop on plate, periodic x only, summed wall", "tests/data/wall-drop.toml",
                           {"domain.periodic=[true, false, false]", "physics.wall_pressure=\"summed\""}));
    // the mirrored wall velocity (v_j = 2 v_wall - v_i) under a moving plate
    Case w = scene_case("drop on a moving plate, mirrored wall velocity", "tests/data/wall-drop.toml",
                        {"physics.wall_velocity=\"mirrored\""});
    for (std::size_t i = 0; i < w.p.size(); ++i)
      if (!w.p.is_fluid(i)) w.p.v[i] = Vec3(0.01, -0.005, 0.0);
    v.push_back(std::move(w));
    // the distance-weighted wall velocity of Morris et al. (beta per pair from the distances to the
    // surface) under a moving plate, and in a narrow channel: a floor and a moving ceiling (both signs of
    // the depth), fluid in the middle within h of both plates
    Case mo = scene_case("drop on a moving plate, morris wall velocity", "tests/data/wall-drop.toml",
                         {"physics.wall_velocity=\"morris\""});
    for (std::size_t i = 0; i < mo.p.size(); ++i)
      if (!mo.p.is_fluid(i)) mo.p.v[i] = Vec3(0.01, -0.005, 0.0);
    v.push_back(std::move(mo));
    v.push_back(scene_case("narrow channel, moving ceiling, morris wall velocity", "tests/data/narrow-channel.toml"));
    // the plates' backstop (wall_repulsion = plane) with a fifth of the fluid's lowest layer pushed behind the
    // surface, in a floor-and-ceiling channel (both normals) and on a plate
    for (const char* file : {"tests/data/wall-drop.toml", "tests/data/narrow-channel.toml"}) {
      Case b = scene_case(std::string("backstop, fluid behind the surface, ") + file, file,
                          {"physics.wall_repulsion=\"plane\""});
      std::size_t k = 0, behind = 0;
      for (const auto& w : b.cfg.walls)
        for (std::size_t i = 0; i < b.p.size(); ++i) {
          if (!b.p.is_fluid(i)) continue;
          const bool floor = w.surface > w.z_hi;
          const double front = floor ? b.p.x[i].z() - w.surface : w.surface - b.p.x[i].z();
          if (front < 0.0 || front > 0.3 || k++ % 5 != 0) continue;
          b.p.x[i].z() = w.surface + (floor ? -0.08 : 0.08);  // behind the surface, in front of the top layer
          ++behind;
        }
      BOOST_TEST_REQUIRE(behind > 0u, file);
      v.push_back(std::move(b));
    }
    return v;
  }();
  return all;
}

struct Magnitude {
  std::vector<double> a, vir, epot;
};

/// Per particle, the sum of the magnitudes of the terms that make up a, the virial and the energy.
Magnitude magnitudes(const ForceInput& in, const ForceOutput& ref) {
  const std::size_t n = in.x.size();
  const auto& c = in.pair;
  const double m = c.mass, h = c.kernel.h();
  Magnitude g{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  auto pscale = [&](double P, double rho) {
    return (std::abs(P) + rho * std::abs(in.eos.sound_speed_sq(rho))) / (rho * rho);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (in.kind[i] != Kind::fluid) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 rij = in.box.displacement(in.x[i], in.x[j]);
      const double r = rij.norm();
      if (!(r * r < h * h)) continue;
      const bool js = in.kind[j] != Kind::fluid;
      const bool own = !js || c.wall_pressure == model::WallPressure::summed;  // the wall's own rho, P
      const double rho_j = own ? ref.rho[j] : ref.rho[i], P_j = own ? ref.P[j] : ref.P[i];
      const double dW = std::abs(c.kernel.dW(r));
      double t = 0.0;
      if (in.effects.pressure()) t += m * (pscale(ref.P[i], ref.rho[i]) + pscale(P_j, rho_j)) * dW;
      // the pair's wall friction factor: the context's constant, or Morris's from the distances
      const double beta = js ? model::wall_friction(c, rij[2], in.wall_depth.empty() ? 0.0 : in.wall_depth[j]) : 1.0;
      if (in.effects.viscosity())
        t += m * 2.0 * c.mu / (ref.rho[i] * rho_j) * dW / r * (in.v[i] - in.v[j]).norm() * beta;
      if (js ? in.effects.adhesion() : in.effects.cohesion())
        t += std::abs((js ? c.s_sf : c.s_ff) * model::phi(r, c.shape)) / m;
      if (in.effects.noise()) t += model::pair_noise(c, rij, r, ref.rho[i], rho_j, in.id[i], in.id[j], js, beta).norm();
      g.a[i] += t;
      g.vir[i] += r * m * t;
      g.epot[i] += std::abs(model::pair_potential(in.effects, c, r, js));
    }
    // the body forces are terms of a too (the backends may round g_x + A sin(k z) differently: FMA)
    if (in.effects.gravity()) g.a[i] += in.body.gravity.norm();
    if (in.effects.kolmogorov()) g.a[i] += std::abs(in.body.kolmogorov);
  }
  return g;
}

struct Compared {
  double worst_a = 0.0, worst_rho = 0.0;  // in units of the tolerance
  bool pairs_equal = true;
};

Compared compare_state(const Case& cs, model::EffectSet eff, OptimizedBackend& opt) {
  Simulation sim(cs.cfg, cs.p, std::make_unique<ReferenceBackend>());
  model::PairContext ctx = sim.pair_context(17, 0.01);
  ctx.kT = 1e-4;  // noise amplitude well above round-off (scenes without noise have kT = 0)
  model::EosParams ep = cs.cfg.params.eos;
  if (!cs.cfg.params.rho0_explicit) ep.rho0 = model::default_rho0(cs.cfg.params, eff);
  const model::Eos eos(ep);
  // both body forces non-zero (gravity, and a Kolmogorov forcing of wavelength L_z: z varies over the state)
  const auto& box = cs.cfg.box;
  // and the plates' backstop where the scene has it (wall_repulsion = plane: the run's plates, else none)
  model::BodyForce g(Vec3(1e-3, -2e-3, -3e-3), 2e-3, box.lo.z(), box.hi.z() - box.lo.z());
  const model::BodyForce run_body = sim.body_force();
  g.plates = run_body.plates;
  g.plate_stiffness = run_body.plate_stiffness;
  g.period_z = run_body.period_z;
  ForceInput in{cs.p.id, cs.p.kind, cs.p.x, cs.p.v, cs.cfg.box, eos, ctx, eff, g};
  in.wall_depth = sim.wall_depth();  // wall_velocity = morris: the solids' depths (empty otherwise)
  ReferenceBackend ref;
  ForceOutput ro, oo;
  ref.compute(in, ro);
  opt.compute(in, oo);
  const Magnitude mag = magnitudes(in, ro);
  Compared r;
  r.pairs_equal = ro.pairs == oo.pairs && ro.solid_pairs == oo.solid_pairs;
  for (std::size_t i = 0; i < cs.p.size(); ++i) {
    if (!cs.p.is_fluid(i)) {
      BOOST_TEST_REQUIRE(oo.a[i].isZero(0.0));
      BOOST_TEST_REQUIRE(oo.a_wall[i].isZero(0.0));
      // summed walls: the same density and pressure; otherwise none
      BOOST_TEST_REQUIRE(std::abs(oo.rho[i] - ro.rho[i]) <= kTol * ro.rho[i] + 1e-300);
      BOOST_TEST_REQUIRE(std::abs(oo.P[i] - ro.P[i]) <= kTol * (std::abs(ro.P[i]) + ro.rho[i]) + 1e-300);
      continue;
    }
    const double ta = kTol * mag.a[i] + 1e-300, tv = kTol * mag.vir[i] + 1e-300, te = kTol * mag.epot[i] + 1e-300;
    const double trho = kTol * ro.rho[i];
    const double tP = kTol * (std::abs(ro.P[i]) + ro.rho[i] * std::abs(eos.sound_speed_sq(ro.rho[i])));
    const double da = (oo.a[i] - ro.a[i]).cwiseAbs().maxCoeff();
    r.worst_a = std::max(r.worst_a, da / ta);
    r.worst_rho = std::max(r.worst_rho, std::abs(oo.rho[i] - ro.rho[i]) / trho);
    if (da > ta || std::abs(oo.rho[i] - ro.rho[i]) > trho || std::abs(oo.P[i] - ro.P[i]) > tP ||
        (oo.virial[i] - ro.virial[i]).cwiseAbs().maxCoeff() > tv || std::abs(oo.epot[i] - ro.epot[i]) > te ||
        (oo.a_wall[i] - ro.a_wall[i]).cwiseAbs().maxCoeff() > ta) {
      BOOST_ERROR(cs.name << ", effects " << eff.to_string() << ": particle " << cs.p.id[i] << " differs: a "
                          << oo.a[i].transpose() << " vs " << ro.a[i].transpose() << " (tol " << ta << "), rho "
                          << oo.rho[i] << " vs " << ro.rho[i] << ", P " << oo.P[i] << " vs " << ro.P[i] << ", virial "
                          << oo.virial[i].transpose() << " vs " << ro.virial[i].transpose() << ", epot " << oo.epot[i]
                          << " vs " << ro.epot[i] << ", a_wall " << oo.a_wall[i].transpose() << " vs "
                          << ro.a_wall[i].transpose());
      return r;
    }
  }
  return r;
}

/// The particle state after `steps` steps.
ParticleSet run_steps(const Case& cs, std::unique_ptr<Backend> b, int steps) {
  Simulation sim(cs.cfg, cs.p, std::move(b));
  sim.initialize();
  for (int k = 0; k < steps; ++k) sim.step();
  return sim.particles();
}

}  // namespace

BOOST_AUTO_TEST_SUITE(neighbours)

BOOST_AUTO_TEST_CASE(record_gather_transposes_exactly) {
  // optimized/gather.hpp: the AVX-512 shuffles (or the plain loop) against the definition.
  std::vector<OptimizedBackend::Neighbour> rec(40);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (auto& r : rec) r = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
  const std::uint32_t idx[8] = {39, 0, 17, 17, 5, 38, 1, 22};
  alignas(64) double T[8][8];
  alignas(64) double T3[3][8];
  const double* base = reinterpret_cast<const double*>(rec.data());
  opt::gather_transpose8(base, idx, T);
  opt::gather_transpose3(base, idx, T3);
  for (int l = 0; l < 8; ++l) {
    const double* r = base + 8 * idx[l];
    for (int f = 0; f < 8; ++f) BOOST_TEST(T[f][l] == r[f]);
    for (int f = 0; f < 3; ++f) BOOST_TEST(T3[f][l] == r[f]);
  }
  alignas(64) double P[8][8];  // the plain definition, which the build without AVX-512 uses
  opt::gather_fields<8>(base, idx, P);
  for (int f = 0; f < 8; ++f)
    for (int l = 0; l < 8; ++l) BOOST_TEST(P[f][l] == T[f][l]);
}

BOOST_AUTO_TEST_CASE(random_open_box_with_solids) {
  const auto box = make_box(Vec3(-1, 0, 0), Vec3(5, 4.5, 3.5), {false, false, false});
  const auto x = uniform(box, kInstrumented ? 600 : 2500, 1);
  check_neighbours("random, open", box, x, kinds(x.size(), 0.3, 2));
}

BOOST_AUTO_TEST_CASE(perturbed_lattice_periodic) {
  model::Box box;
  ParticleSet p = test::periodic_fluid(kInstrumented ? 5 : 7, 0.3, 3, box);
  check_neighbours("fcc lattice, jittered, periodic", box, p.x, p.kind);
}

BOOST_AUTO_TEST_CASE(clustered) {
  const auto box = make_box(Vec3(0, 0, 0), Vec3(6, 6, 6), {true, false, true});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> nd(0.0, 0.35);
  std::vector<Vec3> x;
  const Vec3 centres[] = {{0.2, 1, 1}, {3, 3, 5.9}, {5.5, 5.5, 0.1}, {3, 0.5, 3}};
  for (const auto& c : centres)
    for (int k = 0; k < (kInstrumented ? 100 : 400); ++k) {
      Vec3 y = c + Vec3(nd(rng), nd(rng), nd(rng));
      std::array<int, 3> im{};
      box.wrap(y, im);
      x.push_back(y);
    }
  check_neighbours("gaussian clusters, periodic x z", box, x, kinds(x.size(), 0.2, 5));
}

BOOST_AUTO_TEST_CASE(tiny_and_mixed_periodic_boxes) {
  // 2h is the smallest periodic axis allowed; 2.2h and 3.3h give one (minimum-image) cell, 3.4h and
  // 4.5h three and four wrapping cells (cells >= h + skin = 1.1h), 8h seven. Odd and
  // non-multiple-of-3 column counts exercise the colour remainders.
  const std::vector<double> sides =
      kInstrumented ? std::vector<double>{2.0, 2.2, 3.4, 4.5} : std::vector<double>{2.0, 2.2, 3.3, 3.4, 4.5, 5.6, 8.0};
  for (double L : sides)
    for (std::array<bool, 3> per : {std::array<bool, 3>{true, true, true}, {true, false, true}, {false, true, false}}) {
      const auto box = make_box(Vec3(0, 0, 0), Vec3(L, L * 1.1, L * 0.95), per);
      const double per_volume = kInstrumented ? 6.0 : 30.0;
      const auto x = uniform(box, static_cast<std::size_t>(per_volume * L * L * L), static_cast<unsigned>(L * 10));
      std::ostringstream what;
      what << "L = " << L << ", periodic " << per[0] << per[1] << per[2];
      check_neighbours(what.str(), box, x, kinds(x.size(), 0.25, 6));
    }
}

BOOST_AUTO_TEST_CASE(pairs_at_exactly_h_do_not_interact) {
  // Convention (both backends, docs/model.md): r < h interacts, r = h does not.
  const auto box = make_box(Vec3(0, 0, 0), Vec3(6, 6, 6), {true, true, true});
  const double below = std::nextafter(1.25, 0.0);
  std::vector<Vec3> x = {{0.25, 0.5, 0.5}, {1.25, 0.5, 0.5},    // r = h exactly
                         {0.25, 2.5, 2.5}, {5.25, 2.5, 2.5},    // r = h across the periodic face
                         {0.25, 4.5, 4.5}, {below, 4.5, 4.5}};  // r just below h
  const std::vector<Kind> k(x.size(), Kind::fluid);
  PairSet want = brute_pairs(box, 1.0, x, k);
  BOOST_TEST(want.size() == 1u);
  BOOST_TEST((want.count({4, 5}) == 1u));
  std::vector<std::uint32_t> id = {0, 1, 2, 3, 4, 5};
  opt::PairFinder f;
  f.build(box, 1.0, 0.1, x, k, id, 1);
  BOOST_TEST((finder_pairs(f, box, 1.0, x) == want));
  // ... and the force passes count the same single pair.
  std::vector<std::pair<Kind, Vec3>> fluid;
  for (const auto& y : x) fluid.emplace_back(Kind::fluid, y);
  const SmallState st(box, fluid);
  ForceOutput ro, oo;
  ReferenceBackend().compute(st.input(), ro);
  OptimizedBackend(1).compute(st.input(), oo);
  BOOST_TEST(ro.pairs == 2u);
  BOOST_TEST(oo.pairs == 2u);
  BOOST_TEST(oo.rho[0] == ro.rho[0]);  // W(h) = 0 would hide a miscount: pairs are counted above
}

BOOST_AUTO_TEST_CASE(identical_positions_are_refused_naming_both) {
  const auto box = make_box(Vec3(0, 0, 0), Vec3(3, 3, 3), {false, false, false});
  SmallState st(box, {{Kind::fluid, Vec3(1, 1, 1)}, {Kind::fluid, Vec3(1.5, 1, 1)}, {Kind::solid, Vec3(1.5, 1, 1)}});
  const ForceInput in = st.input();
  ForceOutput o;
  OptimizedBackend b(2);
  try {
    b.compute(in, o);
    BOOST_ERROR("no error for identical positions");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()).find("particles 1 and 2 are at the same position") != std::string::npos, e.what());
  }
  st.p.x[1] = Vec3(std::nan(""), 1, 1);
  const ForceInput bad = st.input();
  BOOST_CHECK_EXCEPTION(OptimizedBackend(1).compute(bad, o), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("particle 1 has a non-finite position") != std::string::npos;
  });
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(forces)

BOOST_AUTO_TEST_CASE(every_effect_combination_matches_the_reference) {
  const int threads = omp_get_max_threads();
  BOOST_TEST_MESSAGE("optimised backend on " << threads << " thread(s) (OMP_NUM_THREADS)");
  const std::size_t ncases = kInstrumented ? 2 : cases().size();
  for (std::size_t c = 0; c < ncases; ++c) {
    const Case& cs = cases()[c];
    OptimizedBackend opt(threads);  // one backend across all sets: its lists are reused
    Compared worst;
    for (unsigned mask : effect_masks()) {
      const model::EffectSet eff(static_cast<std::uint8_t>(mask));
      const Compared c = compare_state(cs, eff, opt);
      BOOST_TEST(c.pairs_equal, cs.name << ", " << eff.to_string() << ": pair counts differ");
      // stated independently of the effect table's pair-term column: every effect is a pair term but
      // gravity and kolmogorov, the body forces added per particle (a new per-particle effect is named here too)
      BOOST_TEST(
          opt.last_dispatched_mask() == eff.without(model::Effect::gravity).without(model::Effect::kolmogorov).mask,
          "dispatched loop for " << eff.to_string());
      worst.worst_a = std::max(worst.worst_a, c.worst_a);
      worst.worst_rho = std::max(worst.worst_rho, c.worst_rho);
    }
    BOOST_TEST_MESSAGE(cs.name << ": worst |a_opt - a_ref| = " << worst.worst_a << " x tolerance, worst rho "
                               << worst.worst_rho << " x tolerance, over " << effect_masks().size()
                               << " effect sets; lists built " << opt.pair_finder().builds() << " time(s)");
    BOOST_TEST(opt.pair_finder().builds() == 1u);
  }
}

BOOST_AUTO_TEST_CASE(a_disabled_effect_contributes_exactly_nothing) {
  // With an effect off, the loop compiled without it gives bit for bit what the loop with it gives
  // at zero strength (g = 0, s_ff = 0, s_sf = 0, mu = 0, kT = 0): the term is absent, not small.
  const Case& cs = cases()[1];
  const model::EffectSet all(model::all_effects_mask);
  struct Zero {
    model::Effect e;
    std::function<void(model::PairContext&, model::BodyForce&)> zero;
  };
  using BF = model::BodyForce;
  const std::vector<Zero> zs = {{model::Effect::gravity, [](model::PairContext&, BF& b) { b.gravity.setZero(); }},
                                {model::Effect::kolmogorov, [](model::PairContext&, BF& b) { b.kolmogorov = 0.0; }},
                                {model::Effect::cohesion, [](model::PairContext& c, BF&) { c.s_ff = 0.0; }},
                                {model::Effect::adhesion, [](model::PairContext& c, BF&) { c.s_sf = 0.0; }},
                                {model::Effect::noise, [](model::PairContext& c, BF&) { c.kT = 0.0; }}};
  Simulation sim(cs.cfg, cs.p, std::make_unique<ReferenceBackend>());
  const model::Eos eos(cs.cfg.params.eos);
  for (const auto& z : zs) {
    model::PairContext ctx = sim.pair_context(3, 0.01);
    ctx.kT = 1e-4;
    BF g(Vec3(0.0, 0.0, -1e-3), 2e-3, cs.cfg.box.lo.z(), cs.cfg.box.hi.z() - cs.cfg.box.lo.z());
    z.zero(ctx, g);
    const model::EffectSet off = all.without(z.e);
    OptimizedBackend b(2);
    ForceOutput on_zero, absent;
    b.compute(ForceInput{cs.p.id, cs.p.kind, cs.p.x, cs.p.v, cs.cfg.box, eos, ctx, all, g}, on_zero);
    b.compute(ForceInput{cs.p.id, cs.p.kind, cs.p.x, cs.p.v, cs.cfg.box, eos, ctx, off, g}, absent);
    BOOST_TEST(b.last_dispatched_mask() == off.pair_terms());
    BOOST_TEST((absent.a == on_zero.a), model::to_string(z.e)
                                            << " off differs from " << model::to_string(z.e) << " at zero strength");
  }
}

BOOST_AUTO_TEST_CASE(skipping_the_diagnostics_leaves_the_dynamics_bit_identical) {
  // A step asks for accelerations only; virial and energy are computed when observed
  // (Simulation::ensure_diagnostics). Both ways give the same dynamics, bit for bit, and the lazily
  // filled diagnostics equal those of a pass that computed them directly.
  for (const Case& cs : cases()) {
    Simulation sim(cs.cfg, cs.p, std::make_unique<ReferenceBackend>());
    const model::PairContext ctx = sim.pair_context(5, 0.01);
    const model::Eos eos(cs.cfg.params.eos);
    ForceInput in{cs.p.id, cs.p.kind, cs.p.x, cs.p.v, cs.cfg.box, eos, ctx, cs.cfg.effects, Vec3(0, 0, -1e-3)};
    in.wall_depth = sim.wall_depth();
    OptimizedBackend b(2);
    ForceOutput with, without;
    b.compute(in, with);
    in.diagnostics = false;
    b.compute(in, without);
    BOOST_TEST(with.has_diagnostics);
    BOOST_TEST(!without.has_diagnostics);
    BOOST_TEST((with.a == without.a), cs.name);
    BOOST_TEST((with.rho == without.rho), cs.name);
    BOOST_TEST((with.P == without.P), cs.name);
  }
  // The lazy diagnostics after 3 steps against the reference, which computes them in the step: the
  // states differ by round-off only (see the trajectory test), so 1e-9 of the largest term is ample.
  const Case& cs = cases()[1];
  Simulation lazy(cs.cfg, cs.p, std::make_unique<OptimizedBackend>(2));
  Simulation eager(cs.cfg, cs.p, std::make_unique<ReferenceBackend>());
  lazy.initialize();
  eager.initialize();
  for (int k = 0; k < 3; ++k) {
    lazy.step();
    eager.step();
  }
  const ForceOutput& f = lazy.forces();  // fills the diagnostics now
  const ForceOutput& g = eager.forces();
  BOOST_TEST(f.has_diagnostics);
  double scale = 0.0, worst = 0.0, escale = 0.0, eworst = 0.0;
  for (std::size_t i = 0; i < cs.p.size(); ++i) {
    scale = std::max(scale, g.virial[i].cwiseAbs().maxCoeff());
    worst = std::max(worst, (f.virial[i] - g.virial[i]).cwiseAbs().maxCoeff());
    escale = std::max(escale, std::abs(g.epot[i]));
    eworst = std::max(eworst, std::abs(f.epot[i] - g.epot[i]));
  }
  BOOST_TEST(scale > 0.0);
  BOOST_TEST(worst <= 1e-9 * scale);
  BOOST_TEST(eworst <= 1e-9 * escale);
  BOOST_TEST(std::abs(lazy.observe().total - eager.observe().total) <= 1e-9 * std::abs(eager.observe().total));
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(trajectories)

BOOST_AUTO_TEST_CASE(drop_on_plate_200_steps_both_backends) {
  // Differences start at round-off (1e-16 of a force) and are amplified by the flow's sensitivity to
  // its initial state, exp(lambda t). The bound: 1e-9 h in position after 200 steps, seven orders
  // below the particle spacing (0.3 h) and far below any discretisation error; a wrong pair term
  // gives differences of order 1e-4 h within a few steps.
  const int steps = kInstrumented ? 8 : 200;
  Case cs = scene_case("drop on plate, 200 steps", "tests/data/wall-drop.toml", {"run.steps=200"});
  Simulation a(cs.cfg, cs.p, std::make_unique<ReferenceBackend>());
  Simulation b(cs.cfg, cs.p, std::make_unique<OptimizedBackend>(omp_get_max_threads()));
  a.initialize();
  b.initialize();
  std::ostringstream table;
  double worst = 0.0;
  for (int k = 1; k <= steps; ++k) {
    a.step();
    b.step();
    double dx = 0.0, dv = 0.0;
    for (std::size_t i = 0; i < cs.p.size(); ++i) {
      dx = std::max(dx, (a.particles().x[i] - b.particles().x[i]).cwiseAbs().maxCoeff());
      dv = std::max(dv, (a.particles().v[i] - b.particles().v[i]).cwiseAbs().maxCoeff());
    }
    worst = std::max(worst, dx);
    if (k == 1 || k == 10 || k == 50 || k == 100 || k == 150 || k == 200)
      table << "  step " << std::setw(3) << k << ": max |dx| = " << std::scientific << std::setprecision(2) << dx
            << " h, max |dv| = " << dv << "\n";
  }
  const auto& f = dynamic_cast<const OptimizedBackend&>(b.backend()).pair_finder();
  BOOST_TEST_MESSAGE("reference vs optimised, " << cs.p.size() << " particles, dt = " << b.dt() << ":\n"
                                                << table.str() << "  neighbour lists built " << f.builds()
                                                << " times in " << steps + 1 << " force passes");
  BOOST_TEST(worst < 1e-9);
  BOOST_TEST(f.builds() < static_cast<std::uint64_t>(steps + 1));  // the skin lets lists be reused
}

BOOST_AUTO_TEST_CASE(bit_identical_for_1_2_and_4_threads) {
  // (wall pressure, wall velocity): morris runs its own solid-list loop, with noise
  for (const auto& [wall, velocity] : {std::pair{"mirror", "wall"}, {"summed", "wall"}, {"mirror", "morris"}})
    for (const char* file : {"tests/data/tiny.toml", "tests/data/wall-drop.toml"}) {
      if (std::string(wall) == "summed" && std::string(file) == "tests/data/tiny.toml") continue;  // no walls
      if (std::string(velocity) == "morris" && std::string(file) == "tests/data/tiny.toml") continue;
      Case cs = scene_case(file, file,
                           {"physics.kT=1e-4", std::string("physics.wall_pressure=\"") + wall + "\"",
                            std::string("physics.wall_velocity=\"") + velocity + "\"",
                            "physics.effects=[\"pressure\", \"viscosity\", "
                            "\"cohesion\", \"adhesion\", \"gravity\", \"noise\"]"});
      std::vector<ParticleSet> out;
      for (int t : {1, 2, 4})
        out.push_back(run_steps(cs, std::make_unique<OptimizedBackend>(t), kInstrumented ? 12 : 60));
      for (std::size_t k = 1; k < out.size(); ++k) {
        BOOST_TEST((out[k].x == out[0].x),
                   file << ": positions differ between 1 and " << (k == 1 ? 2 : 4) << " threads");
        BOOST_TEST((out[k].v == out[0].v), file << ": velocities differ");
        BOOST_TEST((out[k].rho == out[0].rho), file << ": densities differ");
      }
      BOOST_TEST((out[0].x != cs.p.x));  // it moved
    }
}

BOOST_AUTO_TEST_SUITE_END()
