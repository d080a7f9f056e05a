// Particle generators (model.md §1, §8): lattice blocks, drops cut from a lattice, plates (walls)
// with their guard regions, films, and particles read from CSV.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "io/csv.hpp"
#include "io/scene.hpp"

namespace pfsph::io {

double default_spacing(Lattice l, double n0, double mass) {
  const double n = n0 / mass;
  return l == Lattice::fcc ? std::cbrt(4.0 / n) : std::cbrt(1.0 / n);
}

double layer_spacing(Lattice l, double a) { return l == Lattice::fcc ? 0.5 * a : a; }

// ---------------------------------------------------------------------------------------------
// Particle generators

namespace {

/// Basis of the lattice in units of the lattice constant.
std::vector<Vec3> basis(Lattice l) {
  if (l == Lattice::sc) return {Vec3(0, 0, 0)};
  return {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
}

/// Lattice sites in [lo, hi) of the lattice that has a site of the basis' first sublattice at
/// `origin`. Blocks use origin = lo + half a layer spacing (the first layer half a layer inside each
/// face, so two blocks, or a block and its periodic image, meet at the lattice's own layer
/// spacing). Plates and films anchor z at their surface instead (see build_particles).
/// Refuses a generator whose lattice loop would visit more than `room` sites, before the loop's int
/// casts (a huge extent would overflow them): ids are 32-bit, and each particle takes ~200 bytes.
void check_sites(double sites, std::size_t room, const std::string& what) {
  if (!(sites <= static_cast<double>(room))) {
    std::ostringstream m;
    m << what << ": would generate up to " << sites << " particles, beyond the limit (" << room
      << " more allowed; scene particle limit: 32-bit ids and memory); check its extent, radius and spacing";
    throw SceneError(m.str());
  }
}

template <class F>
void fill_block(Lattice l, double a, const Vec3& lo, const Vec3& hi, const Vec3& origin, F&& emit, std::size_t room,
                const std::string& what) {
  const auto b = basis(l);
  double sites = static_cast<double>(b.size());
  for (int d = 0; d < 3; ++d)  // an empty extent (hi <= lo) counts 0, never a negative factor
    sites *= std::max(0.0, std::ceil((hi[d] - origin[d]) / a) - std::floor((lo[d] - origin[d]) / a) + 3.0);
  check_sites(sites, room, what);
  Eigen::Vector3i first, last;
  for (int d = 0; d < 3; ++d) {
    first[d] = static_cast<int>(std::floor((lo[d] - origin[d]) / a)) - 1;
    last[d] = static_cast<int>(std::ceil((hi[d] - origin[d]) / a)) + 1;
  }
  for (int i = first[0]; i <= last[0]; ++i)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int k = first[2]; k <= last[2]; ++k)
        for (const auto& e : b) {
          const Vec3 p = origin + a * (Vec3(i, j, k) + e);
          if ((p.array() < hi.array()).all() && (p.array() >= lo.array()).all()) emit(p);
        }
}

Vec3 block_origin(Lattice l, double a, const Vec3& lo) { return lo + Vec3::Constant(0.5 * layer_spacing(l, a)); }

void check_commensurate(Scene& s, const GeneratorSpec& g, const Vec3& lo, const Vec3& hi, std::size_t idx) {
  const auto& box = s.run.box;
  const double period = g.spacing;  // both lattices repeat after one lattice constant along a cube axis
  for (int d = 0; d < 3; ++d) {
    if (!box.periodic[d]) continue;
    if (std::abs(lo[d] - box.lo[d]) > 1e-9 || std::abs(hi[d] - box.hi[d]) > 1e-9) continue;
    const double cells = (hi[d] - lo[d]) / period;
    if (std::abs(cells - std::round(cells)) > 1e-3) {  // a seam under 0.001 lattice constants is harmless
      std::ostringstream m;
      m << "particles." << idx << " (" << g.type << ") spans periodic axis "
        << "xyz"[d] << " of length " << hi[d] - lo[d] << " = " << cells
        << " lattice constants: the lattice does not close across the boundary (a seam); "
        << "a length of " << std::setprecision(12) << std::max(1.0, std::round(cells)) * period << " would close it";
      s.warnings.push_back(m.str());
    }
  }
}

}  // namespace

ParticleSet build_particles(Scene& s) {
  ParticleSet p;
  auto& box = s.run.box;
  s.run.walls.clear();
  s.generated.clear();
  for (std::size_t gi = 0; gi < s.generators.size(); ++gi) {
    const auto& g = s.generators[gi];
    const std::size_t before = p.size();
    const std::string what = "particles." + std::to_string(gi) + " (" + g.type + ")";
    const std::size_t room = s.max_particles > before ? s.max_particles - before : 0;
    if (g.type == "block") {
      check_commensurate(s, g, g.lo, g.hi, gi);
      fill_block(
          g.lattice, g.spacing, g.lo, g.hi, block_origin(g.lattice, g.spacing, g.lo),
          [&](const Vec3& x) { p.add(g.kind, x, g.velocity); }, room, what);
    } else if (g.type == "drop") {
      const auto b = basis(g.lattice);
      const double half = std::ceil(g.radius / g.spacing) + 1.0;
      check_sites(std::pow(2.0 * half + 1.0, 3) * static_cast<double>(b.size()), room, what);
      const int n = static_cast<int>(half);
      for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
          for (int k = -n; k <= n; ++k)
            for (const auto& e : b) {
              const Vec3 d = g.spacing * (Vec3(i, j, k) + e);
              if (d.norm() < g.radius) p.add(Kind::fluid, g.centre + d, g.velocity);
            }
    } else if (g.type == "plate" || g.type == "film") {
      const double d = layer_spacing(g.lattice, g.spacing);
      double zlo = 0.0, zhi = 0.0;
      if (g.type == "plate") {
        const double t = g.layers * d;
        zlo = g.side == "below" ? g.surface - t : g.surface;
        zhi = zlo + t;
      } else {
        zlo = g.surface;
        zhi = g.surface + g.thickness;
      }
      const Vec3 lo(g.lo[0], g.lo[1], zlo), hi(g.hi[0], g.hi[1], zhi);
      check_commensurate(s, g, lo, hi, gi);
      // One lattice on both sides of a surface: the first fluid layer sits half a layer above the
      // surface and the solid's top layer half a layer below it, in fcc stacking order (ABAB), so a
      // film or fluid block on a plate continues the plate's lattice whatever its layer count.
      Vec3 origin = block_origin(g.lattice, g.spacing, lo);
      const double above = g.type == "film" || g.side == "below" ? 0.5 * d : -0.5 * d;
      origin[2] = g.surface + above;
      fill_block(
          g.lattice, g.spacing, lo, hi, origin, [&](const Vec3& x) { p.add(g.kind, x, g.velocity); }, room, what);
      if (g.type == "plate") {
        WallRegion w;
        w.name = "particles." + std::to_string(gi) + " (plate)";
        w.z_lo = zlo + 0.5 * d;
        w.z_hi = zhi - 0.5 * d;
        w.surface = g.surface;
        w.velocity = g.velocity;
        if (!box.periodic[0]) {
          w.x_lo = g.lo[0];
          w.x_hi = g.hi[0];
        }
        if (!box.periodic[1]) {
          w.y_lo = g.lo[1];
          w.y_hi = g.hi[1];
        }
        s.run.walls.push_back(w);
      }
    } else {  // csv
      const auto rows = read_particles_csv(g.file);
      check_sites(static_cast<double>(rows.size()), room, what);
      for (const auto& r : rows) p.add(r.kind_given ? r.kind : g.kind, r.x, r.v);
    }
    s.generated.push_back(p.size() - before);
    if (p.size() == before && g.type != "csv")
      throw SceneError(s.file.string() + ": particles." + std::to_string(gi) + " (" + g.type +
                       "): the generator produced no particles (region smaller than one lattice layer?)");
  }
  // Periodic axes hold positions in [lo, hi).
  for (std::size_t i = 0; i < p.size(); ++i) {
    box.wrap(p.x[i], p.image[i]);
    p.image[i] = {0, 0, 0};
  }
  return p;
}

}  // namespace pfsph::io
