// Pair finding for the optimised backend: a cell grid, particles sorted by cell, and Verlet lists
// with a skin (cells and lists no smaller than h + skin), rebuilt only when some particle has moved
// more than skin/2 since the last build (so no pair within h can be missing from the lists).
//
//  - Fluid-fluid pairs: a HALF list. Each unordered pair is stored once, with the particle whose cell
//    comes first in the half stencil (13 forward neighbour cells, and j > i inside a cell). The pass
//    over it applies Newton's third law: i gets +f, j gets -f.
//  - Fluid-solid pairs: a one-sided list per fluid particle (27 cells). Solids never own a list,
//    so solid-solid pairs are never looked at (walls are large).
//  - Determinism without atomics: the grid is cut into columns (cells sharing the two leading
//    coordinates A, B), each a contiguous run of sorted fluid slots. A column writes only into
//    itself and into columns (a, b+1), (a+1, b-1..b+1). Columns are coloured so that two columns of
//    one colour never write into the same column; the passes run colour by colour, columns of a
//    colour in parallel, each column serially. Every particle therefore receives its contributions
//    in one fixed order, whatever the number of threads (docs/architecture.md, "Determinism").
//
// Conventions: pairs interact for r^2 < h^2 (the list holds r^2 < (h+skin)^2 and the passes test
// r^2 < h^2, as the reference does). A periodic axis with fewer than 3 cells of width >= h + skin is
// one cell wide: its neighbours are found by minimum image within that cell, never twice.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "model/box.hpp"

namespace pfsph::opt {

/// One axis of the cell grid.
struct GridAxis {
  double origin = 0.0;  ///< coordinate of the low face of cell 0
  double width = 1.0;   ///< cell width (>= h + skin)
  int cells = 1;
  bool wrap = false;  ///< periodic with >= 3 cells: neighbour indices wrap around
};

/// Sorted, grouped slots and the pair lists. All indices are sorted slots, not input indices.
class PairFinder {
 public:
  /// Builds everything from the input state. Throws std::runtime_error naming the particle when a
  /// position is not finite.
  void build(const model::Box& box, double h, double skin, std::span<const Vec3> x, std::span<const Kind> kind,
             std::span<const std::uint32_t> id, int threads);

  /// True when the lists built for (box, h, skin, the particle kinds) may miss a pair at the
  /// positions x: some particle has moved by more than skin/2 (minimum image) since the build, or
  /// the number or kinds of particles changed, or the box or h did.
  bool stale(const model::Box& box, double h, std::span<const Vec3> x, std::span<const Kind> kind, int threads) const;

  std::size_t fluid_count() const { return fluid_input_.size(); }
  std::size_t solid_count() const { return solid_input_.size(); }
  /// Sorted slot -> input index.
  const std::vector<std::uint32_t>& fluid_input() const { return fluid_input_; }
  const std::vector<std::uint32_t>& solid_input() const { return solid_input_; }

  /// Lists are padded to a multiple of kBlock entries with a sentinel slot (fluid_count() or
  /// solid_count()), so that the pair loops run in whole vector blocks with no remainder loop; the
  /// backends keep a far-away dummy particle in that slot, whose terms are exactly zero.
  static constexpr std::size_t kBlock = 8;

  /// Fluid-fluid half list of sorted fluid slot i: ff_list()[ff_begin(i) .. ff_end(i)) holds the
  /// real entries, ff_begin(i + 1) ends the padding.
  std::uint64_t ff_begin(std::size_t i) const { return ff_offset_[i]; }
  std::uint64_t ff_end(std::size_t i) const { return ff_offset_[i] + ff_count_[i]; }
  const std::vector<std::uint32_t>& ff_list() const { return ff_list_; }
  /// Fluid-solid list of sorted fluid slot i (entries are sorted solid slots), padded likewise.
  std::uint64_t fs_begin(std::size_t i) const { return fs_offset_[i]; }
  std::uint64_t fs_end(std::size_t i) const { return fs_offset_[i] + fs_count_[i]; }
  const std::vector<std::uint32_t>& fs_list() const { return fs_list_; }
  std::size_t max_list_length() const { return max_list_; }  ///< padded

  /// One particle's list: its entries, how many are real, how many with the padding.
  struct Span {
    const std::uint32_t* entries;
    std::size_t len, padded;
  };
  Span fluid_neighbours(std::size_t i) const {
    return {ff_list_.data() + ff_offset_[i], ff_count_[i], ff_offset_[i + 1] - ff_offset_[i]};
  }
  Span solid_neighbours(std::size_t i) const {
    return {fs_list_.data() + fs_offset_[i], fs_count_[i], fs_offset_[i + 1] - fs_offset_[i]};
  }

  /// Colour phases: each is a list of columns [begin, end) of sorted fluid slots. Columns within a
  /// phase may run concurrently; phases run in order.
  using Column = std::array<std::uint32_t, 2>;
  const std::vector<std::vector<Column>>& phases() const { return phases_; }

  std::uint64_t builds() const { return builds_; }
  /// The positions (input order) of the last build.
  const std::vector<Vec3>& anchor() const { return x_at_build_; }
  /// Bytes held by the lists, offsets and grid (for the memory report).
  std::size_t bytes() const;

 private:
  std::array<int, 3> cell_coords(const Vec3& x) const;
  std::uint64_t cell_key(const std::array<int, 3>& c) const;  // in (A, B, C) order

  std::array<GridAxis, 3> axis_{};
  std::array<int, 3> order_{0, 1, 2};
  model::Box box_{};
  double h_ = 0.0, skin_ = 0.0;
  std::vector<std::uint32_t> fluid_input_, solid_input_;
  std::vector<Kind> kind_at_build_;
  std::vector<Vec3> x_at_build_;  // input order
  std::vector<std::uint64_t> fluid_cell_start_, solid_cell_start_;
  std::vector<std::uint64_t> ff_offset_, fs_offset_;
  std::vector<std::uint32_t> ff_count_, fs_count_;
  std::vector<std::uint32_t> ff_list_, fs_list_;
  std::vector<std::vector<Column>> phases_;
  std::size_t max_list_ = 0;
  std::uint64_t builds_ = 0;
};

}  // namespace pfsph::opt
