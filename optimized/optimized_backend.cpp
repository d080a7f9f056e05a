#include "optimized/optimized_backend.hpp"

#include <omp.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pfsph {

namespace {

/// Minimum image of one coordinate difference of two wrapped positions (|d| < L, so one shift is
/// exact and equals model::Box::displacement). half = +inf on an open axis: never shifts.
inline double min_image(double d, double half, double L) { return d > half ? d - L : (d < -half ? d + L : d); }

struct Image {
  double half[3], L[3];
  explicit Image(const model::Box& box) {
    for (int k = 0; k < 3; ++k) {
      L[k] = box.hi[k] - box.lo[k];
      half[k] = box.periodic[k] ? 0.5 * L[k] : std::numeric_limits<double>::infinity();
    }
  }
};

/// Thread-local scratch for one particle's list: the pair loop writes per-pair values here with
/// a vectorisable loop, then a serial loop sums them in list order (fixed order, no atomics).
struct Scratch {
  std::vector<double> dx, dy, dz, fx, fy, fz, pot;
  void resize(std::size_t n) {
    for (auto* v : {&dx, &dy, &dz, &fx, &fy, &fz, &pot}) v->resize(n);
  }
};

constexpr std::uint8_t kPairTermBits = static_cast<std::uint8_t>(
    static_cast<unsigned>(model::Effect::pressure) | static_cast<unsigned>(model::Effect::viscosity) |
    static_cast<unsigned>(model::Effect::cohesion) | static_cast<unsigned>(model::Effect::adhesion) |
    static_cast<unsigned>(model::Effect::noise));

}  // namespace

OptimizedBackend::OptimizedBackend(int threads, double skin)
    : threads_(threads > 0 ? threads : omp_get_max_threads()), skin_(skin) {
  if (!(skin >= 0.0)) throw std::invalid_argument("optimised backend: the Verlet skin must be >= 0");
}

std::size_t OptimizedBackend::bytes() const {
  return finder_.bytes() + (fluid_.capacity() + solid_.capacity()) * sizeof(Neighbour) +
         acc_.capacity() * sizeof(Accumulator) + P_.capacity() * sizeof(double) +
         (fluid_id_.capacity() + solid_id_.capacity()) * sizeof(std::uint32_t);
}

void OptimizedBackend::density_pass(const ForceInput& in) {
  const std::size_t nf = finder_.fluid_count();
  const double h = in.pair.kernel.h(), h2 = h * h, m = in.pair.mass;
  const double self = m * in.pair.kernel.W(0.0);
  const Image im(in.box);
  const auto& kernel = in.pair.kernel;
  const std::uint32_t* ff = finder_.ff_list().data();
  const std::uint32_t* fs = finder_.fs_list().data();
  const Neighbour* F = fluid_.data();
  const Neighbour* S = solid_.data();
  Accumulator* acc = acc_.data();

#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t i = 0; i < nf; ++i) acc[i] = Accumulator{0, 0, 0, 0, 0, 0, 0, self};

  // A pair at r = 0 (identical positions) has no direction: found here, reported after the loop.
  std::size_t bad_i = nf, bad_j = 0;
  bool bad_solid = false;
  std::uint64_t ff_pairs = 0, fs_pairs = 0;
#pragma omp parallel num_threads(threads_) reduction(+ : ff_pairs, fs_pairs)
  {
    std::vector<double> w(finder_.max_list_length());
    for (const auto& phase : finder_.phases()) {
#pragma omp for schedule(dynamic, 1)
      for (std::size_t c = 0; c < phase.size(); ++c) {
        for (std::size_t i = phase[c][0]; i < phase[c][1]; ++i) {
          const Neighbour& p = F[i];
          double own = 0.0;
          for (int side = 0; side < 2; ++side) {
            const std::uint64_t b = side ? finder_.fs_begin(i) : finder_.ff_begin(i);
            const std::size_t len = (side ? finder_.fs_begin(i + 1) : finder_.ff_begin(i + 1)) - b;
            const std::uint32_t* L = (side ? fs : ff) + b;
            const Neighbour* Q = side ? S : F;
            int zero = 0;
            std::uint64_t hits = 0;
#pragma omp simd reduction(| : zero) reduction(+ : hits)
            for (std::size_t k = 0; k < len; ++k) {
              const Neighbour& q = Q[L[k]];
              const double dx = min_image(p.x - q.x, im.half[0], im.L[0]);
              const double dy = min_image(p.y - q.y, im.half[1], im.L[1]);
              const double dz = min_image(p.z - q.z, im.half[2], im.L[2]);
              const double r2 = dx * dx + dy * dy + dz * dz;
              w[k] = r2 < h2 ? m * kernel.W(std::sqrt(r2)) : 0.0;  // eq. (4)
              zero |= r2 == 0.0;
              hits += r2 < h2;
            }
            (side ? fs_pairs : ff_pairs) += hits;
            if (zero) {
#pragma omp critical(pfsph_zero_pair)
              if (i < bad_i) {
                bad_i = i;
                bad_solid = side;
                for (std::size_t k = 0; k < len; ++k) {
                  const Neighbour& q = Q[L[k]];
                  if (p.x == q.x && p.y == q.y && p.z == q.z) bad_j = L[k];
                }
              }
            }
            if (side) {
              for (std::size_t k = 0; k < len; ++k) own += w[k];
            } else {
              for (std::size_t k = 0; k < len; ++k) {
                own += w[k];
                acc[L[k]].rho += w[k];  // Newton pair: the same W for both sides
              }
            }
          }
          acc[i].rho += own;
        }
      }
    }
  }
  pairs_ = 2 * ff_pairs + fs_pairs;  // ordered pairs within h, as the reference counts them
  if (bad_i < nf) {
    std::ostringstream msg;
    const std::uint32_t a = fluid_id_[bad_i], b = bad_solid ? solid_id_[bad_j] : fluid_id_[bad_j];
    msg << "particles " << a << " and " << b << " are at the same position (" << F[bad_i].x << " " << F[bad_i].y << " "
        << F[bad_i].z << "): a pair at r = 0 has no direction";
    throw std::runtime_error(msg.str());
  }
}

template <std::uint8_t Mask>
void OptimizedBackend::force_pass(const ForceInput& in) {
  constexpr model::StaticEffects<Mask> eff{};
  const model::PairContext& ctx = in.pair;
  const double h = ctx.kernel.h(), h2 = h * h, m = ctx.mass;
  const Image im(in.box);
  const std::uint32_t* ff = finder_.ff_list().data();
  const std::uint32_t* fs = finder_.fs_list().data();
  const Neighbour* F = fluid_.data();
  const Neighbour* S = solid_.data();
  Accumulator* acc = acc_.data();

#pragma omp parallel num_threads(threads_)
  {
    Scratch t;
    t.resize(finder_.max_list_length());
    double *dxs = t.dx.data(), *dys = t.dy.data(), *dzs = t.dz.data();
    double *fxs = t.fx.data(), *fys = t.fy.data(), *fzs = t.fz.data(), *pots = t.pot.data();
    for (const auto& phase : finder_.phases()) {
#pragma omp for schedule(dynamic, 1)
      for (std::size_t c = 0; c < phase.size(); ++c) {
        for (std::size_t i = phase[c][0]; i < phase[c][1]; ++i) {
          const Neighbour& p = F[i];
          Accumulator own{0, 0, 0, 0, 0, 0, 0, 0};
          for (int side = 0; side < 2; ++side) {
            const bool solid = side == 1;
            if constexpr (!(eff.pressure() || eff.viscosity() || eff.adhesion() || eff.noise()))
              if (solid) break;  // no term acts between fluid and solid
            const std::uint64_t b = solid ? finder_.fs_begin(i) : finder_.ff_begin(i);
            const std::size_t len = (solid ? finder_.fs_begin(i + 1) : finder_.ff_begin(i + 1)) - b;
            const std::uint32_t* L = (solid ? fs : ff) + b;
            const Neighbour* Q = solid ? S : F;
            // The pair terms of model/pair.hpp, vectorised over the list (eq. 1-3).
            auto pair_loop = [&](auto solid_tag) {
              constexpr bool js = decltype(solid_tag)::value;
#pragma omp simd
              for (std::size_t k = 0; k < len; ++k) {
                const Neighbour& q = Q[L[k]];
                const double dx = min_image(p.x - q.x, im.half[0], im.L[0]);
                const double dy = min_image(p.y - q.y, im.half[1], im.L[1]);
                const double dz = min_image(p.z - q.z, im.half[2], im.L[2]);
                const double r2 = dx * dx + dy * dy + dz * dz;
                const bool inside = r2 < h2;
                const double r = std::sqrt(r2);
                const model::PairCoefficients cf = model::pair_coefficients(eff, ctx, r, p.rho, p.pf, q.rho, q.pf, js);
                const double cr = inside ? cf.radial : 0.0, cv = inside ? cf.velocity : 0.0;
                dxs[k] = dx;
                dys[k] = dy;
                dzs[k] = dz;
                fxs[k] = cr * dx + cv * (p.vx - q.vx);
                fys[k] = cr * dy + cv * (p.vy - q.vy);
                fzs[k] = cr * dz + cv * (p.vz - q.vz);
                if constexpr (js ? eff.adhesion() : eff.cohesion())
                  pots[k] = inside ? model::pair_potential(eff, ctx, r, js) : 0.0;
              }
            };
            if (solid)
              pair_loop(std::true_type{});
            else
              pair_loop(std::false_type{});
            if constexpr (eff.noise()) {  // eq. (15)-(16): counter-based, so serial per pair
              const std::uint32_t id_i = fluid_id_[i];
              for (std::size_t k = 0; k < len; ++k) {
                const Vec3 rij(dxs[k], dys[k], dzs[k]);
                const double r2 = rij.squaredNorm();
                if (!(r2 < h2)) continue;
                const std::uint32_t j = L[k];
                const Vec3 f = model::pair_noise(ctx, rij, std::sqrt(r2), p.rho, Q[j].rho, id_i,
                                                 solid ? solid_id_[j] : fluid_id_[j], solid);
                fxs[k] += f[0];
                fys[k] += f[1];
                fzs[k] += f[2];
              }
            }
            // Sums in list order. Fluid j gets -f (Newton's third law, exact: every pair term is
            // antisymmetric), the same virial r_ij (x) m f_ij, and half of the pair energy.
            const bool with_pot = solid ? eff.adhesion() : eff.cohesion();
            for (std::size_t k = 0; k < len; ++k) {
              const double vx = dxs[k] * (m * fxs[k]), vy = dys[k] * (m * fys[k]), vz = dzs[k] * (m * fzs[k]);
              own.ax += fxs[k];
              own.ay += fys[k];
              own.az += fzs[k];
              own.vxx += vx;
              own.vyy += vy;
              own.vzz += vz;
              if (solid) {
                if (with_pot) own.epot += pots[k];
              } else {
                Accumulator& o = acc[L[k]];
                o.ax -= fxs[k];
                o.ay -= fys[k];
                o.az -= fzs[k];
                o.vxx += vx;
                o.vyy += vy;
                o.vzz += vz;
                if (with_pot) {
                  own.epot += 0.5 * pots[k];
                  o.epot += 0.5 * pots[k];
                }
              }
            }
          }
          Accumulator& a = acc[i];
          a.ax += own.ax;
          a.ay += own.ay;
          a.az += own.az;
          a.vxx += own.vxx;
          a.vyy += own.vyy;
          a.vzz += own.vzz;
          a.epot += own.epot;
        }
      }
    }
  }
}

namespace {

using ForcePass = void (OptimizedBackend::*)(const ForceInput&);

}  // namespace

void OptimizedBackend::compute(const ForceInput& in, ForceOutput& out) {
  const std::size_t n = in.x.size();
  const double h = in.pair.kernel.h();
  if (finder_.stale(in.box, h, in.x, in.kind, threads_))
    finder_.build(in.box, h, skin_ * h, in.x, in.kind, in.id, threads_);
  const std::size_t nf = finder_.fluid_count(), ns = finder_.solid_count();
  const auto& fi = finder_.fluid_input();
  const auto& si = finder_.solid_input();
  fluid_.resize(nf);
  solid_.resize(ns);
  fluid_id_.resize(nf);
  solid_id_.resize(ns);
  acc_.resize(nf);
  P_.resize(nf);

  auto load = [&](std::size_t k, Neighbour& q) {
    Vec3 x = in.x[k];
    std::array<int, 3> image{0, 0, 0};
    in.box.wrap(x, image);
    q = Neighbour{x[0], x[1], x[2], 0.0, in.v[k][0], in.v[k][1], in.v[k][2], 0.0};
  };
#pragma omp parallel num_threads(threads_)
  {
#pragma omp for schedule(static) nowait
    for (std::size_t s = 0; s < nf; ++s) {
      load(fi[s], fluid_[s]);
      fluid_id_[s] = in.id[fi[s]];
    }
#pragma omp for schedule(static)
    for (std::size_t s = 0; s < ns; ++s) {
      load(si[s], solid_[s]);
      solid_id_[s] = in.id[si[s]];
    }
  }

  density_pass(in);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t s = 0; s < nf; ++s) {
    const double rho = acc_[s].rho;
    P_[s] = in.eos.pressure(rho);  // eq. (5)
    fluid_[s].rho = rho;
    fluid_[s].pf = model::pressure_factor(P_[s], rho);
  }

  // One dispatch per call from the run-time set to the loop compiled for it.
  static constexpr auto table = []<std::size_t... M>(std::index_sequence<M...>) {
    return std::array<ForcePass, sizeof...(M)>{
        &OptimizedBackend::force_pass<static_cast<std::uint8_t>(M & kPairTermBits)>...};
  }
  (std::make_index_sequence<64>{});
  last_mask_ = in.effects.mask & kPairTermBits;
  (this->*table[last_mask_])(in);

  out.resize(n);
  out.pairs = pairs_;
  const Vec3 g = in.effects.gravity() ? in.gravity : Vec3::Zero();
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t s = 0; s < nf; ++s) {
    const std::size_t k = fi[s];
    const Accumulator& a = acc_[s];
    out.rho[k] = a.rho;
    out.P[k] = P_[s];
    out.a[k] = Vec3(a.ax, a.ay, a.az) + g;
    out.virial[k] = Vec3(a.vxx, a.vyy, a.vzz);
    out.epot[k] = a.epot;
  }
}

}  // namespace pfsph
