// The optimised backend: cell lists with a Verlet skin (pair_finder.hpp), particles sorted by cell,
// Newton's third law over a half list, OpenMP over colour phases, and a force loop instantiated at
// compile time for each set of pair terms (model::StaticEffects): a term a scene does not enable has
// no code in the loop that runs. The pair terms themselves come from model/pair.hpp, as in the
// reference; only finding, storing and looping over pairs differ.
//
// Deterministic by construction: the result is bit-identical for any number of threads (see
// pair_finder.hpp for the phase colouring; all sums are serial loops in list order).
#pragma once
#include <cstdint>
#include <vector>

#include "core/backend.hpp"
#include "optimized/pair_finder.hpp"

namespace pfsph {

class OptimizedBackend final : public Backend {
 public:
  /// threads <= 0: OpenMP's default (OMP_NUM_THREADS, else the number of cores).
  /// skin: Verlet skin in units of h (lists hold pairs within (1 + skin) h).
  explicit OptimizedBackend(int threads = 0, double skin = 0.1);
  std::string name() const override { return "optimized"; }
  int threads() const override { return threads_; }
  void compute(const ForceInput& in, ForceOutput& out) override;
  std::vector<Vec3> list_anchor() const override { return finder_.anchor(); }
  void set_list_anchor(std::vector<Vec3> anchor) override { pending_anchor_ = std::move(anchor); }

  /// The pair-term mask (effects without gravity) of the force loop the last compute() ran, and how
  /// many times each mask was dispatched: tests use it to show a disabled term is not dispatched.
  std::uint8_t last_dispatched_mask() const { return last_mask_; }
  const opt::PairFinder& pair_finder() const { return finder_; }
  /// Bytes held by the backend (lists, grid, sorted copies), for the memory report.
  std::size_t bytes() const;

  /// Wall seconds spent so far in each stage of compute(), for the benchmark's breakdown.
  struct Timings {
    double lists = 0.0;    ///< staleness check and list rebuilds
    double load = 0.0;     ///< copying the state into sorted order
    double density = 0.0;  ///< density pass and EOS
    double force = 0.0;    ///< force pass
    double store = 0.0;    ///< copying results back to input order
    std::uint64_t calls = 0;
  };
  const Timings& timings() const { return timings_; }

  /// Per-particle data the pair loop gathers for a neighbour j: one 64-byte record, loaded whole
  /// and transposed per block of 8 neighbours (optimized/gather.hpp).
  struct alignas(64) Neighbour {
    double x, y, z, pf, vx, vy, vz, rho;
  };
  /// A particle's position alone, what the density pass gathers: half a cache line.
  struct alignas(32) Position {
    double x, y, z, unused;
  };
  /// Per-particle accumulators of the force pass, one cache line: what its pair loop scatters into.
  /// (The density pass sums into rho_.)
  struct alignas(64) Accumulator {
    double ax, ay, az, epot, vxx, vyy, vzz;
  };

  /// The force loops are compiled in this many translation units (optimized/force_pass.hpp).
  static constexpr unsigned kForcePassParts = 4;

 private:
  template <std::uint8_t Mask, bool Diagnostics>
  void force_pass(const ForceInput& in);
  using ForcePass = void (OptimizedBackend::*)(const ForceInput&);
  /// Writes the address of each loop of part Part into table[2 * mask + diagnostics].
  template <unsigned Part>
  static void force_pass_part(ForcePass* table);
  void density_pass(const ForceInput& in);
  /// wall_pressure = summed: the walls' densities (fluid and solid neighbours, eq. 4) and pressures.
  void solid_density(const ForceInput& in);

  int threads_;
  double skin_;
  opt::PairFinder finder_;
  std::vector<Neighbour> fluid_, solid_;     // sorted slots, then one far-away dummy (list padding)
  std::vector<Position> fluid_x_, solid_x_;  // the same positions, dummy included, for the density pass
  std::vector<std::uint32_t> fluid_id_, solid_id_;
  std::vector<Accumulator> acc_;
  std::vector<double> P_, rho_;                   // pressure, density of each sorted fluid slot
  std::vector<Vec3> wall_acc_;                    // diagnostics: each fluid slot's solid-list sum (a_wall)
  std::vector<double> solid_rho_, solid_static_;  // summed walls: density; its solid-solid part
  std::vector<double> solid_depth_;               // wall_velocity = morris: each solid slot's signed depth
  std::uint64_t static_builds_ = ~0ull;           // finder build the static part belongs to
  std::uint64_t pairs_ = 0, solid_pairs_ = 0;
  Timings timings_;
  std::vector<Vec3> pending_anchor_;  // from a checkpoint: the next build uses these positions
  std::uint8_t last_mask_ = 0;
};

}  // namespace pfsph
