// The optimised backend's force pass (OptimizedBackend::force_pass), its helpers, and the table of
// its instantiations, one per set of pair terms and diagnostics flag. Included by the translation units
// optimized/force_pass_part*.cpp only, each of which instantiates a share of the loops (the key modulo
// OptimizedBackend::kForcePassParts), so that a build compiles them in parallel: as one translation unit
// the 64 loops were the longest single compile of the project (issue 32). The code is unchanged.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "optimized/gather.hpp"
#include "optimized/optimized_backend.hpp"

#include <omp.h>

namespace pfsph {

namespace opt::force {

static_assert(sizeof(OptimizedBackend::Neighbour) == 64, "a neighbour record is one cache line of 8 doubles");
static_assert(sizeof(OptimizedBackend::Accumulator) == 64 && alignof(OptimizedBackend::Accumulator) == 64,
              "an accumulator is one aligned cache line: opt::scatter_subtract3 updates it as 8 doubles");
enum Field { kX = 0, kY, kZ, kPf, kVx, kVy, kVz, kRho };  // the record's layout, as gather_transpose8 sees it

/// Thread-local scratch for one particle's list: the vectorised pair loop writes each pair's force,
/// virial and energy here, and a serial loop hands them to the neighbours in list order.
struct Scratch {
  std::vector<double> fx, fy, fz, vx, vy, vz, pot;  // force, virial r_ij (x) m f_ij, energy
  void resize(std::size_t n) {
    for (auto* v : {&fx, &fy, &fz, &vx, &vy, &vz, &pot}) v->assign(n, 0.0);
  }
};

inline constexpr double kFar = 1e30;

/// The consistent noise (model::pair_noise_consistent, eq. 15-16) of one particle's whole list (n
/// entries with the padding), in vector lanes: the counter-based generator and the transform to
/// variates run lane by lane, the neighbours' records gathered by index. Entries at r >= h get 0.
/// A loop of its own, apart from the deterministic terms' loop, so that nothing the compiler does
/// with one (common subexpressions, where it fuses multiply-adds) can change the other's bits.
/// Morris: the pair's wall friction factor from the solids' depths (model::wall_friction; solid lists
/// with wall_velocity = morris only), else the context's constant.
template <model::NoiseDistribution D, bool JSolid, bool Morris>
PFSPH_FORCE_INLINE void noise_list(const model::PairContext& ctx, const model::MinimumImage img, double h2, double px,
                                   double py, double pz, double rho_i, std::uint32_t id_i, const double* __restrict Q,
                                   const std::uint32_t* __restrict L, const std::uint32_t* __restrict ids,
                                   const double* __restrict depth, std::size_t n, double* __restrict nx,
                                   double* __restrict ny, double* __restrict nz) {
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = L[k];
    const double dx = img(px - Q[8 * j + kX], 0), dy = img(py - Q[8 * j + kY], 1), dz = img(pz - Q[8 * j + kZ], 2);
    const double r2 = dx * dx + dy * dy + dz * dz;
    // 1 inside h, 0 beyond (the terms are finite there): a multiply, since a select on the result lets
    // the compiler move the whole computation under a branch, which stops it vectorising.
    const double keep = r2 < h2 ? 1.0 : 0.0;
    double beta = ctx.wall_friction;  // = model::wall_friction for every option but morris
    if constexpr (Morris) beta = model::wall_friction(ctx, dz, depth[j]);
    double ax, ay, az;
    model::pair_noise_consistent<D>(ctx, std::sqrt(r2), rho_i, Q[8 * j + kRho], id_i, ids[j], JSolid, beta, ax, ay, az);
    nx[k] = keep * ax;
    ny[k] = keep * ay;
    nz[k] = keep * az;
  }
}

}  // namespace opt::force

template <std::uint8_t Mask, bool Diagnostics>
void OptimizedBackend::force_pass(const ForceInput& in) {
  using namespace opt::force;  // the record layout, Scratch, kFar, noise_list
  constexpr std::size_t B = opt::PairFinder::kBlock;
  constexpr model::StaticEffects<Mask> eff{};
  const model::PairContext& ctx_ref = in.pair;
  const double h = ctx_ref.kernel.h(), h2 = h * h, m = ctx_ref.mass;
  const model::MinimumImage im(in.box);
  const OptimizedBackend::Neighbour* F = fluid_.data();
  const OptimizedBackend::Neighbour* S = solid_.data();
  Accumulator* acc = acc_.data();
  Vec3* wall = wall_acc_.data();  // sized nf when Diagnostics
  constexpr bool any_solid_term = (Mask & model::fluid_solid_term_mask) != 0;
  // The pair's wall friction factor matters to the viscous and noise terms only; with wall_velocity =
  // morris the solid lists run a loop that computes it per pair from the solids' depths (solid_depth_),
  // every other option keeps the loop with the context's constant.
  constexpr bool uses_beta = eff.viscosity() || eff.noise();
  const bool morris_run = uses_beta && ctx_ref.wall_velocity == model::WallVelocity::morris;
  const double* depth_ref = solid_depth_.data();

#pragma omp parallel num_threads(threads_)
  {
    // Private copies of the loop's constants (see density_pass).
    const model::PairContext ctx = ctx_ref;
    const model::MinimumImage img = im;
    const double h2_ = h2, m_ = m;
    (void)m_;  // used by the diagnostics only
    const bool morris = morris_run;
    const double* D = depth_ref;
    Scratch t;
    t.resize(finder_.max_list_length() + B);
    double *fxs = t.fx.data(), *fys = t.fy.data(), *fzs = t.fz.data(), *pots = t.pot.data();
    double *vxs = t.vx.data(), *vys = t.vy.data(), *vzs = t.vz.data();
    std::vector<double> nx, ny, nz;
    if constexpr (eff.noise()) {
      nx.assign(finder_.max_list_length() + B, 0.0);
      ny = nx;
      nz = nx;
    }
    for (const auto& phase : finder_.phases()) {
#pragma omp for schedule(static, 1)
      for (std::size_t c = 0; c < phase.size(); ++c) {
        for (std::size_t i = phase[c][0]; i < phase[c][1]; ++i) {
          const double px = F[i].x, py = F[i].y, pz = F[i].z, pvx = F[i].vx, pvy = F[i].vy, pvz = F[i].vz;
          const double prho = F[i].rho, ppf = F[i].pf;
          // Lanes of i's own sums: a (3), virial (3), energy.
          double la[B] = {}, lb[B] = {}, lc[B] = {}, lvx[B] = {}, lvy[B] = {}, lvz[B] = {}, le[B] = {};
          // Always inlined: called for the fluid list and for one of the two solid-list variants, and a
          // call that the compiler chose not to inline would change the code (and the fused
          // multiply-adds) of every option's loop.
          auto side_pass = [&](auto solid_tag, auto morris_tag) __attribute__((always_inline)) {
            constexpr bool js = decltype(solid_tag)::value;
            constexpr bool mo = decltype(morris_tag)::value;  // js only: beta per pair (wall_velocity = morris)
            const opt::PairFinder::Span list = js ? finder_.solid_neighbours(i) : finder_.fluid_neighbours(i);
            const std::size_t len = list.len, padded = list.padded;
            if (len == 0) return;
            const std::uint32_t* L = list.entries;
            const double* Q = reinterpret_cast<const double*>(js ? S : F);
            // Noise (eq. 15-16) for the whole list first, into nx, ny, nz. The paper's variant (9 variates
            // and a 3x3 matrix per pair) one pair at a time, the consistent one in vector lanes.
            if constexpr (eff.noise()) {
              const std::uint32_t* ids = js ? solid_id_.data() : fluid_id_.data();  // sized count + 1 (padding)
              const std::uint32_t id_i = fluid_id_[i];
              if (ctx.noise == model::NoiseVariant::paper) {
                for (std::size_t k = 0; k < padded; ++k) {
                  nx[k] = ny[k] = nz[k] = 0.0;
                  if (k >= len) continue;
                  const double* q = Q + 8 * static_cast<std::size_t>(L[k]);
                  const Vec3 rij(img(px - q[kX], 0), img(py - q[kY], 1), img(pz - q[kZ], 2));
                  const double r2 = rij.squaredNorm();
                  if (!(r2 < h2_)) continue;
                  const double beta = mo ? model::wall_friction(ctx, rij[2], D[L[k]]) : ctx.wall_friction;
                  const Vec3 f = model::pair_noise(ctx, rij, std::sqrt(r2), prho, q[kRho], id_i, ids[L[k]], js, beta);
                  nx[k] = f[0];
                  ny[k] = f[1];
                  nz[k] = f[2];
                }
              } else if (ctx.noise_distribution == model::NoiseDistribution::gaussian) {
                noise_list<model::NoiseDistribution::gaussian, js, mo>(ctx, img, h2_, px, py, pz, prho, id_i, Q, L, ids,
                                                                       D, padded, nx.data(), ny.data(), nz.data());
              } else {
                noise_list<model::NoiseDistribution::uniform, js, mo>(ctx, img, h2_, px, py, pz, prho, id_i, Q, L, ids,
                                                                      D, padded, nx.data(), ny.data(), nz.data());
              }
            }
            constexpr double share = js ? 1.0 : 0.5;  // a fluid pair's energy is split between the two
            const double *nxp = nx.data(), *nyp = ny.data(), *nzp = nz.data();
            alignas(64) double T[8][8];
            for (std::size_t k0 = 0; k0 < padded; k0 += B) {
              if (k0 + B < padded) opt::prefetch_records(Q, L + k0 + B);
              opt::gather_transpose8(Q, L + k0, T);
              // The pair terms of model/pair.hpp (eq. 1-3), vectorised over a block of the list.
#pragma omp simd
              for (std::size_t l = 0; l < B; ++l) {
                const std::size_t k = k0 + l;
                const double dx = img(px - T[kX][l], 0);
                const double dy = img(py - T[kY][l], 1);
                const double dz = img(pz - T[kZ][l], 2);
                const double r2 = dx * dx + dy * dy + dz * dz;
                const bool inside = r2 < h2_;
                const double r = std::sqrt(r2);
                double beta = ctx.wall_friction;  // = model::wall_friction for every option but morris
                if constexpr (mo) beta = model::wall_friction(ctx, dz, D[L[k]]);
                const model::PairCoefficients cf =
                    model::pair_coefficients(eff, ctx, r, prho, ppf, T[kRho][l], T[kPf][l], js, beta);
                const double cr = inside ? cf.radial : 0.0, cv = inside ? cf.velocity : 0.0;
                double fx = cr * dx + cv * (pvx - T[kVx][l]);
                double fy = cr * dy + cv * (pvy - T[kVy][l]);
                double fz = cr * dz + cv * (pvz - T[kVz][l]);
                if constexpr (eff.noise()) {
                  fx += nxp[k];
                  fy += nyp[k];
                  fz += nzp[k];
                }
                fxs[k] = fx;
                fys[k] = fy;
                fzs[k] = fz;
                la[l] += fx;
                lb[l] += fy;
                lc[l] += fz;
                if constexpr (Diagnostics) {
                  const double vx = dx * (m_ * fx), vy = dy * (m_ * fy), vz = dz * (m_ * fz);  // r_ij (x) f_ij
                  vxs[k] = vx;
                  vys[k] = vy;
                  vzs[k] = vz;
                  lvx[l] += vx;
                  lvy[l] += vy;
                  lvz[l] += vz;
                }
                if constexpr (Diagnostics && (js ? eff.adhesion() : eff.cohesion())) {
                  const double e = inside ? share * model::pair_potential(eff, ctx, r, js) : 0.0;
                  pots[k] = e;
                  le[l] += e;
                }
              }
              // Without diagnostics, fluid j gets -f (see below) block by block: each j is once in
              // the list and nothing else writes it meanwhile, so the order per j is the same.
              if constexpr (!js && !Diagnostics)
                if (k0 < len)
                  opt::scatter_subtract3(reinterpret_cast<double*>(acc), L + k0, std::min(B, len - k0), fxs + k0,
                                         fys + k0, fzs + k0);
            }
            if constexpr (js && Diagnostics) {
              // ForceOutput::a_wall: i's solid-list terms, serially in list order (padding entries are 0;
              // only the thread that owns i writes its slot)
              Vec3 w = Vec3::Zero();
              for (std::size_t k = 0; k < len; ++k) w += Vec3(fxs[k], fys[k], fzs[k]);
              wall[i] = w;
            }
            if constexpr (!js && Diagnostics) {
              // Fluid j gets -f (Newton's third law, exact: every pair term is antisymmetric), the
              // same virial r_ij (x) m f_ij, and the other half of the pair energy; serial, in list
              // order (the colour phases guarantee no other thread writes these particles now).
              for (std::size_t k = 0; k < len; ++k) {
                Accumulator& o = acc[L[k]];
                o.ax -= fxs[k];
                o.ay -= fys[k];
                o.az -= fzs[k];
                o.vxx += vxs[k];
                o.vyy += vys[k];
                o.vzz += vzs[k];
                if constexpr (eff.cohesion()) o.epot += pots[k];
              }
            }
          };
          side_pass(std::false_type{}, std::false_type{});
          if constexpr (any_solid_term) {
            if constexpr (uses_beta) {
              if (morris)
                side_pass(std::true_type{}, std::true_type{});
              else
                side_pass(std::true_type{}, std::false_type{});
            } else {
              side_pass(std::true_type{}, std::false_type{});
            }
          }
          auto sum = [](const double* v) { return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7])); };
          Accumulator& a = acc[i];
          a.ax += sum(la);
          a.ay += sum(lb);
          a.az += sum(lc);
          a.vxx += sum(lvx);
          a.vyy += sum(lvy);
          a.vzz += sum(lvz);
          a.epot += sum(le);
        }
      }
    }
  }
}

/// The loops of one part: every table index (2 * mask + diagnostics) whose loop's key (the mask with
/// gravity removed, then the flag) falls in this part gets its loop's address.
template <unsigned Part>
void OptimizedBackend::force_pass_part(ForcePass* table) {
  const auto one = [table]<std::size_t M>() {
    constexpr std::uint8_t mask = static_cast<std::uint8_t>((M / 2) & model::pair_term_mask);
    constexpr bool diagnostics = (M % 2) == 1;
    constexpr std::size_t key = 2 * std::size_t{mask} + (diagnostics ? 1 : 0);
    if constexpr (key % kForcePassParts == Part) table[M] = &OptimizedBackend::force_pass<mask, diagnostics>;
  };
  [&one]<std::size_t... M>(std::index_sequence<M...>) { (one.template operator()<M>(), ...); }
  (std::make_index_sequence<2 * model::effect_set_count>{});
}

// Compiled in optimized/force_pass_part{0,1,2,3}.cpp, nowhere else.
extern template void OptimizedBackend::force_pass_part<0>(ForcePass* table);
extern template void OptimizedBackend::force_pass_part<1>(ForcePass* table);
extern template void OptimizedBackend::force_pass_part<2>(ForcePass* table);
extern template void OptimizedBackend::force_pass_part<3>(ForcePass* table);
static_assert(OptimizedBackend::kForcePassParts == 4, "one force_pass_part*.cpp and one extern line per part");

}  // namespace pfsph
