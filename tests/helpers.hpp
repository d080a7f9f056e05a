// Small builders shared by the tests: particle sets on lattices, run configurations, comparisons.
#pragma once
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "optimized/optimized_backend.hpp"
#include "reference/reference_backend.hpp"
#include "runs/backend_factory.hpp"

namespace pfsph::test {

/// fcc sites filling [lo, lo + cells * a) on each axis (first layer a/4 inside the face).
inline std::vector<Vec3> fcc_block(const Vec3& lo, const Eigen::Vector3i& cells, double a = 0.4672951871697985) {
  std::vector<Vec3> out;
  const Vec3 basis[4] = {{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}};
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k)
        for (const auto& b : basis) out.push_back(lo + a * (Vec3(i, j, k) + b + Vec3::Constant(0.25)));
  return out;
}

/// A fully periodic box of `cells` fcc cells per axis filled with fluid, positions jittered by up
/// to `jitter` lattice constants (uniform, seeded).
inline ParticleSet periodic_fluid(int cells, double jitter, unsigned seed, model::Box& box,
                                  double a = 0.4672951871697985) {
  box.lo = Vec3::Zero();
  box.hi = Vec3::Constant(cells * a);
  box.periodic = {true, true, true};
  ParticleSet p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& x : fcc_block(Vec3::Zero(), Eigen::Vector3i::Constant(cells), a)) {
    Vec3 y = x + jitter * a * Vec3(u(rng), u(rng), u(rng));
    std::array<int, 3> im{0, 0, 0};
    box.wrap(y, im);
    p.add(Kind::fluid, y);
  }
  return p;
}

/// The fluid's fcc cube side at n0 = 39.2 (as the synthetic drops of test_verification and test_contact_line use it).
inline constexpr double kFluidLattice = 0.467295187169799;

/// rho of every particle by the kernel sum over all particles, fluid and solid (model.md §3), through a
/// grid of cells of side h (this also runs at -O0 in the coverage build, where all pairs took minutes).
inline void set_densities(ParticleSet& p) {
  p.resize_fields();
  const model::QuinticKernel W;
  Vec3 lo = p.x[0];
  for (const auto& x : p.x) lo = lo.cwiseMin(x);
  auto cell = [&](const Vec3& x) {
    return std::array<long, 3>{static_cast<long>(std::floor(x[0] - lo[0])), static_cast<long>(std::floor(x[1] - lo[1])),
                               static_cast<long>(std::floor(x[2] - lo[2]))};
  };
  std::map<std::array<long, 3>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < p.size(); ++i) cells[cell(p.x[i])].push_back(i);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = cell(p.x[i]);
    double rho = 0;
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long d = -1; d <= 1; ++d) {
          const auto it = cells.find({c[0] + a, c[1] + b, c[2] + d});
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) rho += W.W((p.x[i] - p.x[j]).norm());
        }
    p.rho[i] = rho;
  }
}

/// A synthetic sessile drop: fluid on the fcc lattice (kFluidLattice, layers at (m + 1/2) kFluidLattice/2
/// above the wall surface z = 0) where z > 0 and inside(x), over i, j in [-n, n] and k in [-4, n] cube
/// cells; a 4-layer solid below (z in (-1.1, 0)) out to `plate_radius` from the z axis; densities by
/// set_densities. The lattice's steps are the roughness of a simulated drop's surface.
///  - `shift`: the fluid's lattice moved by shift's x and y (the drop's shape stays), a new lattice fill
///    of the same shape;
///  - `refine` > 1: the fluid on a lattice `refine` times finer (the same shape as a near-continuum, for
///    measures that take the particles' mass: each stands for 1/refine^3 of a fluid particle); its
///    densities are then the bulk value 39.2 (the number density 39.2 refine^3 times that mass), not summed.
inline ParticleSet lattice_drop(const std::function<bool(const Vec3&)>& inside, int n, double plate_radius,
                                const Vec3& shift = Vec3::Zero(), int refine = 1) {
  ParticleSet p;
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  const double a = kFluidLattice / refine;
  const int nf = n * refine;
  for (int i = -nf; i <= nf; ++i)
    for (int j = -nf; j <= nf; ++j)
      for (int k = 0; k <= nf; ++k)
        for (const auto& b : basis) {
          const Vec3 x = a * (Vec3(i, j, k) + b) + Vec3(shift[0], shift[1], 0.25 * a);
          if (x[2] > 0 && inside(x)) p.add(Kind::fluid, x);
        }
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -4; k < 0; ++k)
        for (const auto& b : basis) {
          const Vec3 x = kFluidLattice * (Vec3(i, j, k) + b) + Vec3(0, 0, 0.25 * kFluidLattice);
          if (x[2] < 0 && x[2] > -1.1 && std::hypot(x[0], x[1]) < plate_radius) p.add(Kind::solid, x);
        }
  if (refine == 1) {
    set_densities(p);
  } else {
    p.resize_fields();
    for (auto& r : p.rho) r = 39.2;
  }
  return p;
}

/// Fluid on the fcc lattice inside the sphere |x - (0,0,zc)| < Rc above z = 0 (the wall surface), the cap
/// of contact angle theta (zc = -Rc cos theta); the solid out to Rc + 1.5.
inline ParticleSet lattice_cap(double theta_deg, double Rc) {
  const double zc = -Rc * std::cos(theta_deg * std::numbers::pi / 180.0);
  const int n = static_cast<int>(std::ceil((Rc + 1.0) / kFluidLattice)) + 1;
  return lattice_drop([&](const Vec3& x) { return (x - Vec3(0, 0, zc)).norm() < Rc; }, n, Rc + 1.5);
}

/// A simulation on the reference backend.
inline Simulation make_reference(const RunConfig& cfg, const ParticleSet& p) {
  return Simulation(cfg, p, std::make_unique<ReferenceBackend>());
}

/// The two backends as types, for tests that must hold on both (BOOST_AUTO_TEST_CASE_TEMPLATE over
/// `test::Backends`). The optimised backend runs on OpenMP's default thread count (the CTest
/// environment sets OMP_NUM_THREADS=1; the agreement tests cover 2 and 4 threads).
struct OnReference {
  static constexpr const char* name = "reference";
  static std::unique_ptr<Backend> make() { return std::make_unique<ReferenceBackend>(); }
};
struct OnOptimized {
  static constexpr const char* name = "optimized";
  static std::unique_ptr<Backend> make() { return std::make_unique<OptimizedBackend>(); }
};
using Backends = std::tuple<OnReference, OnOptimized>;

/// A simulation on the backend B (OnReference or OnOptimized).
template <class B>
Simulation make_on(const RunConfig& cfg, const ParticleSet& p) {
  return Simulation(cfg, p, B::make());
}

inline RunConfig config(const model::Box& box, model::EffectSet e) {
  RunConfig c;
  c.box = box;
  c.effects = e;
  return c;
}

inline model::EffectSet effects(std::initializer_list<model::Effect> list) {
  model::EffectSet s;
  for (auto x : list) s = s.with(x);
  return s;
}

inline std::string source_path(const std::string& rel) { return std::string(PFSPH_SOURCE_DIR) + "/" + rel; }

/// Runs a shell command, returns its exit status and captures stdout+stderr.
inline int run_command(const std::string& cmd, std::string* output = nullptr) {
  std::string full = cmd + " 2>&1";
  FILE* f = popen(full.c_str(), "r");
  if (!f) return -1;
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int status = pclose(f);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace pfsph::test
