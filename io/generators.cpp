// Particle generators (model.md §1, §8): lattice blocks, drops cut from a lattice, spherical caps on a
// wall, plates (walls) with their guard regions, films, and particles read from CSV.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "io/csv.hpp"
#include "io/film.hpp"
#include "io/scene.hpp"
#include "model/noise.hpp"

namespace pfsph::io {

double default_spacing(Lattice l, double n0, double mass) {
  const double n = n0 / mass;
  return l == Lattice::fcc ? std::cbrt(4.0 / n) : std::cbrt(1.0 / n);
}

double layer_spacing(Lattice l, double a) { return l == Lattice::fcc ? 0.5 * a : a; }

// ---------------------------------------------------------------------------------------------
// Particle generators

FilmLayers film_layers(double thickness, double layer, const std::string& fill) {
  const double n = thickness / layer;
  if (!(n <= 1e6))  // before the int cast; a million layers are far beyond the particle limit anyway
    throw SceneError("particles (film): thickness " + std::to_string(thickness) + " h is " + std::to_string(n) +
                     " lattice layers, beyond 10^6");
  FilmLayers f;
  if (fill != "volume") {  // the sites with (k + 1/2) d < thickness
    f.full = f.slab = std::max(0, static_cast<int>(std::ceil(n - 0.5)));
    return f;
  }
  f.full = static_cast<int>(std::floor(n + 1e-9));
  f.part = std::max(0.0, n - f.full);
  if (f.part < 1e-9) f.part = 0.0;
  f.slab = f.full + (f.part > 0.0 ? 1 : 0);
  return f;
}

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

/// The number of sites fill_block emits, without visiting them: a site is emitted when each of its three
/// coordinates origin[d] + a (i_d + e[d]) lies in [lo[d], hi[d]), so for each basis site e the count is
/// the product of three per-axis counts, each taken with the same scalar expression and test as the
/// loop's (io/ is built without FMA contraction, so the two agree bit for bit; tests/test_scene.cpp
/// compares them on every shipped scene). O(extent) instead of O(volume): a scene of 10^8 particles is
/// counted in microseconds.
std::size_t count_block(Lattice l, double a, const Vec3& lo, const Vec3& hi, const Vec3& origin, std::size_t room,
                        const std::string& what) {
  const auto b = basis(l);
  double sites = static_cast<double>(b.size());
  for (int d = 0; d < 3; ++d)
    sites *= std::max(0.0, std::ceil((hi[d] - origin[d]) / a) - std::floor((lo[d] - origin[d]) / a) + 3.0);
  check_sites(sites, room, what);
  std::size_t total = 0;
  for (const auto& e : b) {
    std::size_t n = 1;
    for (int d = 0; d < 3; ++d) {
      const int first = static_cast<int>(std::floor((lo[d] - origin[d]) / a)) - 1;
      const int last = static_cast<int>(std::ceil((hi[d] - origin[d]) / a)) + 1;
      std::size_t on_axis = 0;
      for (int i = first; i <= last; ++i) {
        const double x = origin[d] + a * (static_cast<double>(i) + e[d]);
        if (x < hi[d] && x >= lo[d]) ++on_axis;
      }
      n *= on_axis;
    }
    total += n;
  }
  return total;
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

FilmLayers film_layers(const GeneratorSpec& g) {
  return io::film_layers(g.thickness, layer_spacing(g.lattice, g.spacing), g.fill);
}

/// The rank key of the site `p` of a fill = "volume" film's partial top layer: frac(i a1 + j a2), (i, j) the
/// site's x and y in steps of `step` from the lattice origin (fcc: a/2, where a (100) layer's sites have i + j
/// of one parity; sc: a), a1 = 1/rho, a2 = 1/rho^2 (rho^3 = rho + 1: the 2-d Kronecker sequence of the
/// plastic number, Roberts' R2). The layer keeps the sites of the smallest keys: a fraction `part` of
/// them, spread evenly over the layer with no patch and no stripe (a random choice would leave holes and
/// clusters of a few spacings), the same for every seed.
double partial_layer_key(const Vec3& p, const Vec3& origin, double step) {
  constexpr double a1 = 0.75487766624669276, a2 = 0.56984029099805327;
  const double i = std::round((p[0] - origin[0]) / step), j = std::round((p[1] - origin[1]) / step);
  const double u = i * a1 + j * a2;
  return u - std::floor(u);
}

/// A plate's jitter (particles.plate.jitter): site `site` of generator `gi` moved by a uniform vector in
/// [-j d, j d]^3, d the nearest-neighbour distance, drawn from Philox4x32-10 (model/noise.hpp) with the
/// counter (site, generator, 0, "wall") and the scene seed as key: the same wall whatever builds it.
Vec3 site_jitter(std::uint64_t seed, std::size_t gi, std::uint32_t site, const GeneratorSpec& g) {
  const double d = g.lattice == Lattice::fcc ? g.spacing / std::numbers::sqrt2 : g.spacing;
  const model::Words4 w =
      model::philox4x32_10({site, static_cast<std::uint32_t>(gi), 0u, 0x77616c6cu}, static_cast<std::uint32_t>(seed),
                           static_cast<std::uint32_t>(seed >> 32));
  auto u = [](std::uint32_t x) { return (static_cast<double>(x) + 0.5) * 0x1p-32; };  // (0, 1)
  return g.jitter * d * Vec3(2.0 * u(w.w0) - 1.0, 2.0 * u(w.w1) - 1.0, 2.0 * u(w.w2) - 1.0);
}

/// A plate's or film's slab: its extent in z and the origin of its lattice.
struct Slab {
  Vec3 lo, hi, origin;
  double layer = 0.0;
};
Slab slab(const GeneratorSpec& g) {
  Slab b;
  b.layer = layer_spacing(g.lattice, g.spacing);
  double zlo = 0.0, zhi = 0.0;
  if (g.type == "plate") {
    const double t = g.layers * b.layer;
    zlo = g.side == "below" ? g.surface - t : g.surface;
    zhi = zlo + t;
  } else {
    zlo = g.surface;
    zhi = g.surface + (g.fill == "volume" ? film_layers(g).slab * b.layer : g.thickness);
  }
  b.lo = Vec3(g.lo[0], g.lo[1], zlo);
  b.hi = Vec3(g.hi[0], g.hi[1], zhi);
  // One lattice on both sides of a surface: the first fluid layer sits half a layer above the
  // surface and the solid's top layer half a layer below it, in fcc stacking order (ABAB), so a
  // film or fluid block on a plate continues the plate's lattice whatever its layer count.
  b.origin = block_origin(g.lattice, g.spacing, b.lo);
  const double above = g.type == "film" || g.side == "below" ? 0.5 * b.layer : -0.5 * b.layer;
  b.origin[2] = g.surface + above;
  return b;
}

/// A spherical cap lying on the surface z = g.surface: the part above the surface of a sphere of radius rc,
/// centred at (centre x, centre y, surface - rc cos(angle)), whose volume is that of a sphere of radius
/// g.radius (V = pi rc^3 (2 - 3 cos + cos^3) / 3 = 4 pi R^3 / 3). Its lattice continues a plate's on the
/// domain's x-y (slab(): origin at the domain's lower x-y corner plus half a layer, z half a layer above the
/// surface), so a cap on a plate starts in the fluid's own stacking against the wall.
struct Cap {
  double rc = 0.0, zc = 0.0, base = 0.0, height = 0.0;
  Vec3 origin;
};
Cap cap(const Scene& s, const GeneratorSpec& g) {
  Cap c;
  const double th = g.angle * std::numbers::pi / 180.0, ct = std::cos(th);
  c.rc = g.radius * std::cbrt(4.0 / (2.0 - 3.0 * ct + ct * ct * ct));
  c.zc = g.surface - c.rc * ct;
  c.height = c.rc * (1.0 - ct);
  c.base = g.angle < 90.0 ? c.rc * std::sin(th) : c.rc;  // the widest horizontal radius
  c.origin = block_origin(g.lattice, g.spacing, s.run.box.lo);
  c.origin[2] = g.surface + 0.5 * layer_spacing(g.lattice, g.spacing);
  return c;
}

/// What count_particles passes to generate(): it counts the particles emitted, and lattice regions
/// (blocks, plates, films) are counted by count_block without visiting their sites.
struct Counter {
  std::size_t n = 0;
  void operator()(Kind, const Vec3&, const Vec3&) { ++n; }
};

/// Calls emit(kind, x, v) for every particle generator `gi` of `s` makes, at most `room` of them (refused
/// beyond, before the lattice loops run). The one place the generators' particles are made: build_particles
/// stores them, count_particles counts them (a Counter).
template <class Emit>
void generate(const Scene& s, std::size_t gi, std::size_t room, Emit&& emit) {
  constexpr bool counting = std::is_same_v<std::decay_t<Emit>, Counter>;
  const auto& g = s.generators[gi];
  const std::string what = "particles." + std::to_string(gi) + " (" + g.type + ")";
  if (g.type == "block") {
    const Vec3 origin = block_origin(g.lattice, g.spacing, g.lo);
    if constexpr (counting)
      emit.n += count_block(g.lattice, g.spacing, g.lo, g.hi, origin, room, what);
    else
      fill_block(
          g.lattice, g.spacing, g.lo, g.hi, origin, [&](const Vec3& x) { emit(g.kind, x, g.velocity); }, room, what);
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
            if (d.norm() < g.radius) emit(Kind::fluid, g.centre + d, g.velocity);
          }
  } else if (g.type == "cap") {
    const Cap c = cap(s, g);
    const auto b = basis(g.lattice);
    const double a = g.spacing;
    Eigen::Vector3i first, last;
    for (int d = 0; d < 2; ++d) {
      first[d] = static_cast<int>(std::floor((g.centre[d] - c.base - c.origin[d]) / a)) - 1;
      last[d] = static_cast<int>(std::ceil((g.centre[d] + c.base - c.origin[d]) / a)) + 1;
    }
    first[2] = -1;
    last[2] = static_cast<int>(std::ceil(c.height / a)) + 1;
    double sites = static_cast<double>(b.size());
    for (int d = 0; d < 3; ++d) sites *= static_cast<double>(last[d] - first[d] + 1);
    check_sites(sites, room, what);
    const Vec3 centre(g.centre[0], g.centre[1], c.zc);
    for (int i = first[0]; i <= last[0]; ++i)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int k = first[2]; k <= last[2]; ++k)
          for (const auto& e : b) {
            const Vec3 p = c.origin + a * (Vec3(i, j, k) + e);
            if (p[2] > g.surface && (p - centre).norm() < c.rc) emit(Kind::fluid, p, g.velocity);
          }
  } else if (g.type == "film" && g.fill == "volume") {
    // whole layers as they come; the partial top layer's sites are ranked (partial_layer_key) and the
    // round(part x its sites) first kept, so the film holds its mean thickness to within one site
    const Slab b = slab(g);
    const FilmLayers f = film_layers(g);
    const double top = g.surface + (f.full + 0.5) * b.layer;  // the partial layer's sites' height
    const double step = g.lattice == Lattice::fcc ? 0.5 * g.spacing : g.spacing;
    std::vector<std::pair<double, Vec3>> partial;
    fill_block(
        g.lattice, g.spacing, b.lo, b.hi, b.origin,
        [&](const Vec3& x) {
          if (std::abs(x[2] - top) < 0.25 * b.layer)
            partial.emplace_back(partial_layer_key(x, b.origin, step), x);
          else
            emit(g.kind, x, g.velocity);
        },
        room, what);
    const auto keep = static_cast<std::size_t>(std::llround(f.part * static_cast<double>(partial.size())));
    std::sort(partial.begin(), partial.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    for (std::size_t k = 0; k < keep; ++k) emit(g.kind, partial[k].second, g.velocity);
  } else if (g.type == "plate" || g.type == "film") {
    const Slab b = slab(g);
    if constexpr (counting) {
      emit.n += count_block(g.lattice, g.spacing, b.lo, b.hi, b.origin, room, what);
    } else if (g.type == "plate" && g.jitter > 0.0) {
      std::uint32_t site = 0;
      fill_block(
          g.lattice, g.spacing, b.lo, b.hi, b.origin,
          [&](const Vec3& x) { emit(g.kind, x + site_jitter(s.run.seed, gi, site++, g), g.velocity); }, room, what);
    } else {
      fill_block(
          g.lattice, g.spacing, b.lo, b.hi, b.origin, [&](const Vec3& x) { emit(g.kind, x, g.velocity); }, room, what);
    }
  } else {  // csv
    const auto rows = read_particles_csv(g.file);
    check_sites(static_cast<double>(rows.size()), room, what);
    for (const auto& r : rows) emit(r.kind_given ? r.kind : g.kind, r.x, r.v);
  }
}

void check_not_empty(const Scene& s, std::size_t gi, std::size_t made) {
  const auto& g = s.generators[gi];
  if (made == 0 && g.type != "csv")
    throw SceneError(s.file.string() + ": particles." + std::to_string(gi) + " (" + g.type +
                     "): the generator produced no particles (region smaller than one lattice layer?)");
}

}  // namespace

std::vector<std::size_t> count_particles(const Scene& s) {
  std::vector<std::size_t> out;
  std::size_t total = 0;
  for (std::size_t gi = 0; gi < s.generators.size(); ++gi) {
    Counter c;
    const std::size_t room = s.max_particles > total ? s.max_particles - total : 0;
    generate(s, gi, room, c);
    check_not_empty(s, gi, c.n);
    out.push_back(c.n);
    total += c.n;
  }
  return out;
}

ParticleSet build_particles(Scene& s) {
  ParticleSet p;
  auto& box = s.run.box;
  s.run.walls.clear();
  s.generated.clear();
  for (std::size_t gi = 0; gi < s.generators.size(); ++gi) {
    const auto& g = s.generators[gi];
    const std::size_t before = p.size();
    const std::size_t room = s.max_particles > before ? s.max_particles - before : 0;
    if (g.type == "block") check_commensurate(s, g, g.lo, g.hi, gi);
    if (g.type == "plate" || g.type == "film") {
      const Slab b = slab(g);
      check_commensurate(s, g, b.lo, b.hi, gi);
    }
    if (g.type == "plate" && g.jitter > 0.0 && s.run.params.wall_velocity == model::WallVelocity::morris)
      throw SceneError(s.file.string() + ": particles." + std::to_string(gi) +
                       " (plate): jitter > 0 with physics.wall_velocity = \"morris\": Morris's wall velocity needs "
                       "each solid's depth behind the surface from its lattice layer (core/simulation.hpp "
                       "wall_depths), and a jittered site is off its layer");
    generate(s, gi, room, [&](Kind k, const Vec3& x, const Vec3& v) { p.add(k, x, v); });
    if (g.type == "plate") {
      const Slab b = slab(g);
      WallRegion w;
      w.name = "particles." + std::to_string(gi) + " (plate)";
      w.z_lo = b.lo[2] + 0.5 * b.layer;
      w.z_hi = b.hi[2] - 0.5 * b.layer;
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
    s.generated.push_back(p.size() - before);
    check_not_empty(s, gi, p.size() - before);
  }
  // adhesion acts on fluid-solid pairs only (model/effects.hpp): with no solid particle it does nothing
  if (s.run.effects.adhesion() && p.count(Kind::solid) == 0)
    s.warnings.push_back(
        "the effect 'adhesion' is enabled but the scene has no solid particles (no plate, no solid block or CSV "
        "rows): adhesion and its s_sf have no effect");
  // Periodic axes hold positions in [lo, hi).
  for (std::size_t i = 0; i < p.size(); ++i) {
    box.wrap(p.x[i], p.image[i]);
    p.image[i] = {0, 0, 0};
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Memory estimate

// Peak resident set of `pfsph run` (/usr/bin/time -v, maximum resident set size), on periodic fcc blocks of
// fluid at the default density (n0 = 39.2, pressure + viscosity + cohesion, 2 steps, a first and last VTU
// frame and the final checkpoint, --threads 1), minus the 500-particle baseline (8.5 MB):
//   optimized: 10976 particles 1341 B, 31500: 1367 B, 97556: 1448 B, 1000188: 1378 B per particle;
//   reference: 10976 particles 589 B, 31500: 639 B per particle (O(N^2) time: not measured beyond).
// The optimised backend's share is mostly its neighbour lists (docs/reports/performance.md, Memory: about
// 450 B of list entries per particle at this density), which grow with the number of neighbours, i.e. with
// the number density; the rest (particle state, the force output, the last good state, the backend's sorted
// copy, the checkpoint and frame buffers) does not. The estimate takes
//   optimized: 1024 B + 1024 B x max(1, density / 39.2) per particle,
//   reference: 1024 B per particle,
// and 64 MiB fixed (program, libraries, OpenMP threads' stacks): 2048 B at the default density is 1.4 times
// the largest measured figure, which covers a list vector's growth by doubling (up to twice its entries) and
// solid particles (counted as fluid: they cost less). A refusal on this estimate is meant for scenes beyond
// the machine by a wide margin (the 1.6e8-particle scene of issue 19 needs about 300 GiB); a scene near the
// limit should be tried.
constexpr double kDefaultDensity = 39.2;  // model::ModelParams{}.n0 / mass: the measurements' density
constexpr double kFixedBytes = 64.0 * 1024 * 1024;

namespace {

// CSV rows are where the file puts them, at any density: the number density a row sees on average, from a
// count per cell of side h, sum_c n_c^2 / (N h^3) (each of a cell's n_c rows sees its n_c / h^3). The
// neighbour lists grow with it; issue 33's 1e6 rows in an 8^3 h^3 box are at ~2000 per h^3, 50 times the
// default density, which the estimate had assumed.
double csv_density(const std::vector<CsvParticle>& rows, double h) {
  if (rows.empty() || !(h > 0.0)) return 0.0;
  std::unordered_map<std::uint64_t, std::uint64_t> cells;
  cells.reserve(rows.size());
  for (const auto& r : rows) {
    std::uint64_t key = 0;
    for (int d = 0; d < 3; ++d) {
      const double c = std::clamp(std::floor(r.x[d] / h), -1048576.0, 1048575.0);  // 21 bits an axis
      key = (key << 21) | (static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + 1048576) & 0x1FFFFF);
    }
    ++cells[key];
  }
  double sum = 0.0;
  for (const auto& [k, n] : cells) sum += static_cast<double>(n) * static_cast<double>(n);
  return sum / (static_cast<double>(rows.size()) * h * h * h);
}

}  // namespace

double memory_bytes(std::size_t particles, BackendKind backend, double density) {
  const double n = static_cast<double>(particles);
  const double lists = std::max(1.0, density / kDefaultDensity);
  const double per_particle = backend == BackendKind::optimized ? 1024.0 + 1024.0 * lists : 1024.0;
  return kFixedBytes + n * per_particle;
}

RunEstimate estimate_run(const Scene& s, BackendKind backend) {
  RunEstimate e;
  for (const std::size_t n : count_particles(s)) e.particles += n;
  double density = kDefaultDensity;
  for (const auto& g : s.generators)
    if (g.type != "csv" && g.spacing > 0.0)
      density = std::max(density, static_cast<double>(basis(g.lattice).size()) / std::pow(g.spacing, 3));
    else if (g.type == "csv")
      density = std::max(density, csv_density(read_particles_csv(g.file), s.run.params.h));
  e.bytes = memory_bytes(e.particles, backend, density);
  return e;
}

double peak_rss_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0.0;
}

std::uint64_t physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  std::uint64_t m = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  // a container's or a batch job's limit is this run's memory: cgroup v2 memory.max ("max" when
  // unlimited), or v1 memory.limit_in_bytes (a huge number when unlimited)
  for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream cg(f);
    std::uint64_t limit = 0;
    if (cg >> limit && limit > 0) m = std::min(m, limit);
  }
  return m;
}

void check_memory(const Scene& s, const RunEstimate& e, BackendKind backend, std::uint64_t memory) {
  if (memory == 0 || e.bytes <= static_cast<double>(memory)) return;
  constexpr double GiB = 1024.0 * 1024.0 * 1024.0;
  std::ostringstream m;
  m << std::setprecision(3) << "scene " << s.name << " would make " << e.particles << " particles needing about "
    << e.bytes / GiB << " GiB (estimate, " << to_string(backend) << " backend), more than this machine's "
    << static_cast<double>(memory) / GiB << " GiB of memory";
  throw SceneError(m.str());
}

}  // namespace pfsph::io
