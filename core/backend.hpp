// The one seam between "what the physics is" (model/) and "how pairs are found" (the backends).
//
// A backend takes the particle state (positions, the velocities the viscous and noise terms see,
// ids, kinds), the box, the step's pair context (model/pair.hpp) and the set of enabled effects, and
// returns per particle: density (eq. 4), pressure (eq. 5), acceleration (eq. 1), the virial sums
// sum_j r_ij (x) f_ij (diagonal; model.md §10: the virial pressure and the slab stress) and the
// interaction-potential energy, and (diagnostics) the part of each fluid acceleration its solid
// neighbours give. Solids get zero acceleration (they move only by prescription).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "model/body_force.hpp"
#include "model/box.hpp"
#include "model/effects.hpp"
#include "model/eos.hpp"
#include "model/pair.hpp"

namespace pfsph {

struct ForceInput {
  std::span<const std::uint32_t> id;
  std::span<const Kind> kind;
  std::span<const Vec3> x;
  std::span<const Vec3> v;  ///< predicted fluid velocities (model.md §9) and wall velocities for solids
  const model::Box& box;
  const model::Eos& eos;
  const model::PairContext& pair;
  model::EffectSet effects;
  model::BodyForce body = {};  ///< body forces (gravity, kolmogorov) added to fluid accelerations, model/body_force.hpp
  /// Whether virial and epot are wanted. They are diagnostics (observables), not dynamics: a
  /// backend may skip them when false (the time loop asks for them only when it is observed).
  bool diagnostics = true;
  /// wall_velocity = morris only (model/pair.hpp wall_friction): per particle, a solid's signed depth
  /// behind its plate's surface (wall_depths, core/simulation.hpp; 0 for fluid). Empty otherwise.
  std::span<const double> wall_depth = {};
};

/// Throws std::invalid_argument unless `in` carries what its wall velocity option needs (wall_depth
/// for every particle with wall_velocity = morris); every backend calls it.
void check_wall_input(const ForceInput& in);

struct ForceOutput {
  std::vector<double> rho, P;
  std::vector<Vec3> a;
  std::vector<Vec3> virial;  ///< per fluid particle: sum_j (r_ij)_k (f_ij)_k, k = x, y, z (f = m dv/dt)
  std::vector<double> epot;  ///< per fluid particle: its share of the pair potential energy
  /// per fluid particle: the sum of its fluid-solid pair terms of eq. (1) (pressure, viscosity, adhesion,
  /// noise; h/t^2), the walls' pull on it (core/wall_force.hpp); zero for solids. A diagnostic: filled with
  /// the virial, and the wall_repulsion backstop (a body force, model/body_force.hpp) is not in it.
  std::vector<Vec3> a_wall;
  std::uint64_t pairs = 0;        ///< ordered pairs within h (fluid-fluid twice, fluid-solid once)
  std::uint64_t solid_pairs = 0;  ///< of which fluid-solid
  bool has_diagnostics = false;   ///< virial and epot hold this pass's values

  void resize(std::size_t n);
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  /// Threads the backend runs on; the time loop uses as many for its per-particle loops.
  virtual int threads() const { return 1; }
  /// Density, EOS and force pass for the given state. Throws on an invalid state (for example two
  /// particles at the same position), naming the particles.
  virtual void compute(const ForceInput& in, ForceOutput& out) = 0;

  /// Positions (in input order) the backend's neighbour lists were last built from; empty for a
  /// backend that keeps no lists. A checkpoint stores them: set_list_anchor() makes the next
  /// compute() build its lists from them, so that a restarted run sums every pair in the same order
  /// as the run that wrote the checkpoint and continues it bit for bit.
  virtual std::vector<Vec3> list_anchor() const { return {}; }
  virtual void set_list_anchor(std::vector<Vec3> /*anchor*/) {}
};

enum class BackendKind { reference, optimized };
BackendKind parse_backend(const std::string& s);

/// The most threads a run may ask for: 4 per core of this machine (std::thread::hardware_concurrency;
/// more only oversubscribes the cores, and very large counts make the OpenMP runtime fail to create its
/// threads, which it reports by aborting or hanging).
int thread_limit();
/// "" when 1 <= n <= thread_limit(), else why not ("0 is not a thread count here: it must be 1 to 8 ...");
/// `shown` stands for n in the message (the text a user gave, when it was beyond long long).
std::string thread_count_problem(long long n, const std::string& shown = {});
/// Throws std::invalid_argument "`what`: " + thread_count_problem(n) when there is one.
void check_threads(long long n, const std::string& what);
const char* to_string(BackendKind k);

}  // namespace pfsph
