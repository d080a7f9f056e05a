// Small builders shared by the tests: particle sets on lattices, run configurations, comparisons.
#pragma once
#include <cmath>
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
