#include "optimized/optimized_backend.hpp"
#include "optimized/force_pass.hpp"

#include <algorithm>

#include <omp.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pfsph {

using namespace opt::force;  // kFar and the record layout (optimized/force_pass.hpp)

OptimizedBackend::OptimizedBackend(int threads, double skin)
    : threads_(threads > 0 ? threads : omp_get_max_threads()), skin_(skin) {
  if (!(skin >= 0.0)) throw std::invalid_argument("optimised backend: the Verlet skin must be >= 0");
  check_threads(threads_, threads > 0 ? "threads" : "OMP_NUM_THREADS (the default thread count)");
}

std::size_t OptimizedBackend::bytes() const {
  return finder_.bytes() + (fluid_.capacity() + solid_.capacity()) * sizeof(Neighbour) +
         (fluid_x_.capacity() + solid_x_.capacity()) * sizeof(Position) + acc_.capacity() * sizeof(Accumulator) +
         (P_.capacity() + rho_.capacity() + solid_depth_.capacity()) * sizeof(double) +
         wall_acc_.capacity() * sizeof(Vec3) + (fluid_id_.capacity() + solid_id_.capacity()) * sizeof(std::uint32_t);
}

void OptimizedBackend::density_pass(const ForceInput& in) {
  constexpr std::size_t B = opt::PairFinder::kBlock;
  const std::size_t nf = finder_.fluid_count();
  const double h = in.pair.kernel.h(), h2 = h * h, m = in.pair.mass;
  const double self = m * in.pair.kernel.W(0.0);
  const model::MinimumImage im(in.box);
  const model::QuinticKernel kernel = in.pair.kernel;
  const OptimizedBackend::Position* F = fluid_x_.data();
  const OptimizedBackend::Position* S = solid_x_.data();
  // Densities are summed in a dense array: the Newton scatter touches 8 bytes per neighbour, not a
  // 64-byte line.
  double* rho = rho_.data();

#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t i = 0; i < nf; ++i) rho[i] = self;

  // A pair at r = 0 (identical positions) has no direction: found here, reported after the loop.
  std::size_t bad_i = nf, bad_j = 0;
  bool bad_solid = false;
  std::uint64_t ff_pairs = 0, fs_pairs = 0;
#pragma omp parallel num_threads(threads_) reduction(+ : ff_pairs, fs_pairs)
  {
    // Private copies of the loop's constants: shared variables reach an OpenMP region through
    // pointers, and loads through pointers keep the compiler from vectorising the loop.
    const model::QuinticKernel kern = kernel;
    const model::MinimumImage img = im;
    const double h2_ = h2, m_ = m, self_ = self;
    std::vector<double> wbuf(finder_.max_list_length() + B);
    double* w = wbuf.data();
    for (const auto& phase : finder_.phases()) {
#pragma omp for schedule(static, 1)
      for (std::size_t c = 0; c < phase.size(); ++c) {
        for (std::size_t i = phase[c][0]; i < phase[c][1]; ++i) {
          const double px = F[i].x, py = F[i].y, pz = F[i].z;
          double own = 0.0;
          for (int side = 0; side < 2; ++side) {
            const opt::PairFinder::Span list = side ? finder_.solid_neighbours(i) : finder_.fluid_neighbours(i);
            const std::size_t len = list.len, padded = list.padded;
            if (len == 0) continue;
            const std::uint32_t* L = list.entries;
            const double* Q = reinterpret_cast<const double*>(side ? S : F);
            // Whole blocks (the padding's dummy neighbour is far away: W = 0), each lane summed on
            // its own and the lanes added in a fixed order: vectorised, and still deterministic.
            // Each lane also counts its pairs within h (r^2 < h^2, as the reference counts them) and
            // keeps its largest W: W(0) is the largest value, so a pair at r = 0 (or a hair above it)
            // shows as W >= W(0), and the loop below looks closer. Written as arithmetic (a count in
            // a double, exact; a max): a conditional add there stops GCC vectorising the loop.
            double lane[B] = {}, hit[B] = {}, wmax[B] = {};
            alignas(64) double T[3][8];
            for (std::size_t k0 = 0; k0 < padded; k0 += B) {
              if (k0 + B < padded) opt::prefetch_records<4>(Q, L + k0 + B);
              opt::gather_transpose3_compact(Q, L + k0, T);
#pragma omp simd
              for (std::size_t l = 0; l < B; ++l) {
                const double dx = img(px - T[kX][l], 0);
                const double dy = img(py - T[kY][l], 1);
                const double dz = img(pz - T[kZ][l], 2);
                const double r2 = dx * dx + dy * dy + dz * dz;
                const double inside = r2 < h2_ ? 1.0 : 0.0;
                const double wk = inside * (m_ * kern.W(std::sqrt(r2)));  // eq. (4); W(r >= h) is finite
                w[k0 + l] = wk;
                lane[l] += wk;
                hit[l] += inside;
                wmax[l] = std::max(wmax[l], wk);
              }
            }
            own += ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
            // The padding entries point at the far-away dummy (W = 0): they count nothing.
            (side ? fs_pairs : ff_pairs) += static_cast<std::uint64_t>(((hit[0] + hit[1]) + (hit[2] + hit[3])) +
                                                                       ((hit[4] + hit[5]) + (hit[6] + hit[7])));
            const bool suspect = *std::max_element(wmax, wmax + B) >= self_;
            if (suspect) {
              for (std::size_t k = 0; k < len; ++k) {
                const double* q = Q + 4 * static_cast<std::size_t>(L[k]);
                if (px == q[kX] && py == q[kY] && pz == q[kZ]) {
#pragma omp critical(pfsph_zero_pair)
                  if (i < bad_i) {
                    bad_i = i;
                    bad_solid = side;
                    bad_j = L[k];
                  }
                }
              }
            }
            if (!side)
              for (std::size_t k = 0; k < len; ++k) rho[L[k]] += w[k];  // Newton pair: the same W
          }
          rho[i] += own;
        }
      }
    }
  }
  pairs_ = 2 * ff_pairs + fs_pairs;  // ordered pairs within h, as the reference counts them
  solid_pairs_ = fs_pairs;
  if (bad_i < nf) {
    std::ostringstream msg;
    const std::uint32_t a = fluid_id_[bad_i], b = bad_solid ? solid_id_[bad_j] : fluid_id_[bad_j];
    msg << "particles " << a << " and " << b << " are at the same position (" << F[bad_i].x << " " << F[bad_i].y << " "
        << F[bad_i].z << "): a pair at r = 0 has no direction";
    throw std::runtime_error(msg.str());
  }
}

void OptimizedBackend::solid_density(const ForceInput& in) {
  const std::size_t nf = finder_.fluid_count(), ns = finder_.solid_count();
  const double h = in.pair.kernel.h(), h2 = h * h, m = in.pair.mass;
  const model::MinimumImage img(in.box);
  const model::QuinticKernel& kern = in.pair.kernel;
  if (ns == 0) return;
  // Solid-solid part: it changes only when the sorted order does (a list build), provided that no
  // two solids within h of each other move relative to one another (each wall translates rigidly;
  // walls with different velocities must be more than h apart, as Couette plates are). Found
  // through a grid of cells >= h over the solids; periodic axes wrap, and a cell reached twice
  // through the wrap of a short axis is visited once.
  if (static_builds_ != finder_.builds() || solid_static_.size() != ns) {
    solid_static_.assign(ns, 0.0);
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (std::size_t s = 0; s < ns; ++s) {
      const Vec3 x(solid_[s].x, solid_[s].y, solid_[s].z);
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    std::array<long, 3> n{1, 1, 1};
    std::array<double, 3> org{}, width{};
    for (int d = 0; d < 3; ++d) {
      const bool per = in.box.periodic[d];
      org[d] = per ? in.box.lo[d] : lo[d];
      const double L = per ? in.box.hi[d] - in.box.lo[d] : hi[d] - lo[d];
      n[d] = std::max(1L, static_cast<long>(std::floor(L / h)));
      width[d] = per ? L / static_cast<double>(n[d]) : std::max(h, L / static_cast<double>(n[d]));
    }
    auto cell_of = [&](std::size_t s, int d) {
      const double x = d == 0 ? solid_[s].x : d == 1 ? solid_[s].y : solid_[s].z;
      return std::clamp(static_cast<long>(std::floor((x - org[d]) / width[d])), 0L, n[d] - 1);
    };
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(n[0] * n[1] * n[2]));
    for (std::size_t s = 0; s < ns; ++s)
      cells[static_cast<std::size_t>((cell_of(s, 0) * n[1] + cell_of(s, 1)) * n[2] + cell_of(s, 2))].push_back(
          static_cast<std::uint32_t>(s));
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads_)
    for (std::size_t s = 0; s < ns; ++s) {
      const long c[3] = {cell_of(s, 0), cell_of(s, 1), cell_of(s, 2)};
      std::vector<long> seen;
      double rho = 0.0;
      for (long a = -1; a <= 1; ++a)
        for (long b = -1; b <= 1; ++b)
          for (long e = -1; e <= 1; ++e) {
            long q[3] = {c[0] + a, c[1] + b, c[2] + e};
            bool out = false;
            for (int d = 0; d < 3; ++d) {
              if (in.box.periodic[d])
                q[d] = ((q[d] % n[d]) + n[d]) % n[d];
              else
                out |= q[d] < 0 || q[d] >= n[d];
            }
            if (out) continue;
            const long key = (q[0] * n[1] + q[1]) * n[2] + q[2];
            if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
            seen.push_back(key);
            for (std::uint32_t t : cells[static_cast<std::size_t>(key)]) {
              const double dx = img(solid_[s].x - solid_[t].x, 0), dy = img(solid_[s].y - solid_[t].y, 1),
                           dz = img(solid_[s].z - solid_[t].z, 2);
              const double r2 = dx * dx + dy * dy + dz * dz;
              if (r2 < h2) rho += m * kern.W(std::sqrt(r2));  // includes t = s (self)
            }
          }
      solid_static_[s] = rho;
    }
    static_builds_ = finder_.builds();
  }
  // Fluid part: every fluid-solid pair of the one-sided lists, serially in slot order (the lists
  // are one-sided, so a solid's sum gathers from many columns; serial keeps it deterministic).
  solid_rho_ = solid_static_;
  for (std::size_t i = 0; i < nf; ++i) {
    const opt::PairFinder::Span list = finder_.solid_neighbours(i);
    for (std::size_t k = 0; k < list.len; ++k) {
      const std::uint32_t s = list.entries[k];
      const double dx = img(fluid_[i].x - solid_[s].x, 0), dy = img(fluid_[i].y - solid_[s].y, 1),
                   dz = img(fluid_[i].z - solid_[s].z, 2);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 < h2) solid_rho_[s] += m * kern.W(std::sqrt(r2));
    }
  }
  for (std::size_t s = 0; s < ns; ++s) {
    solid_[s].rho = solid_rho_[s];
    solid_[s].pf = model::pressure_factor(in.eos.pressure(solid_rho_[s]), solid_rho_[s]);
  }
}

void OptimizedBackend::compute(const ForceInput& in, ForceOutput& out) {
  const std::size_t n = in.x.size();
  const double h = in.pair.kernel.h();
  check_wall_input(in);
  const double t0 = omp_get_wtime();
  if (!pending_anchor_.empty()) {  // a restart: the lists of the run that wrote the checkpoint
    if (pending_anchor_.size() != n)
      throw std::invalid_argument("optimised backend: the list anchor holds " + std::to_string(pending_anchor_.size()) +
                                  " positions, the state " + std::to_string(n));
    finder_.build(in.box, h, skin_ * h, pending_anchor_, in.kind, in.id, threads_);
    pending_anchor_.clear();
  }
  if (finder_.stale(in.box, h, in.x, in.kind, threads_))
    finder_.build(in.box, h, skin_ * h, in.x, in.kind, in.id, threads_);
  const double t1 = omp_get_wtime();
  const std::size_t nf = finder_.fluid_count(), ns = finder_.solid_count();
  const auto& fi = finder_.fluid_input();
  const auto& si = finder_.solid_input();
  // One dummy particle past the end of each array: the padding entries of the lists point at it.
  // It is far outside any box (also after a minimum-image shift), so every pair term with it is 0.
  fluid_.resize(nf + 1);
  solid_.resize(ns + 1);
  fluid_x_.resize(nf + 1);
  solid_x_.resize(ns + 1);
  fluid_id_.resize(nf + 1);  // + the padding's dummy (its noise is masked: it is beyond h)
  solid_id_.resize(ns + 1);
  acc_.resize(nf);
  P_.resize(nf);
  rho_.resize(nf);
  auto load = [&](Neighbour& q, std::size_t k) {
    Vec3 x = in.x[k];
    std::array<int, 3> image{0, 0, 0};
    in.box.wrap(x, image);
    q = Neighbour{x[0], x[1], x[2], 0.0, in.v[k][0], in.v[k][1], in.v[k][2], 0.0};
  };
  fluid_[nf] = solid_[ns] = Neighbour{kFar, kFar, kFar, 0.0, 0.0, 0.0, 0.0, 1.0};
  fluid_id_[nf] = solid_id_[ns] = 0;
  fluid_x_[nf] = solid_x_[ns] = Position{kFar, kFar, kFar, 0.0};
#pragma omp parallel num_threads(threads_)
  {
#pragma omp for schedule(static) nowait
    for (std::size_t s = 0; s < nf; ++s) {
      load(fluid_[s], fi[s]);
      fluid_x_[s] = Position{fluid_[s].x, fluid_[s].y, fluid_[s].z, 0.0};
      fluid_id_[s] = in.id[fi[s]];
    }
#pragma omp for schedule(static)
    for (std::size_t s = 0; s < ns; ++s) {
      load(solid_[s], si[s]);
      solid_x_[s] = Position{solid_[s].x, solid_[s].y, solid_[s].z, 0.0};
      solid_id_[s] = in.id[si[s]];
    }
  }

  if (in.pair.wall_velocity == model::WallVelocity::morris) {  // the solids' depths in slot order
    solid_depth_.resize(ns + 1);
    for (std::size_t s = 0; s < ns; ++s) solid_depth_[s] = in.wall_depth[si[s]];
    solid_depth_[ns] = 1.0;  // the padding's dummy: far away, so its pair terms are masked; any depth > 0
  }

  const double t2 = omp_get_wtime();
  density_pass(in);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t s = 0; s < nf; ++s) {
    const double rho = rho_[s];
    fluid_[s].rho = rho;
    P_[s] = in.eos.pressure(rho);  // eq. (5)
    fluid_[s].pf = model::pressure_factor(P_[s], rho);
    acc_[s] = Accumulator{};  // what the force pass sums into
  }
  if (in.diagnostics) wall_acc_.assign(nf, Vec3::Zero());  // each slot's solid-list sum (ForceOutput::a_wall)
  const bool summed = in.pair.wall_pressure == model::WallPressure::summed;
  if (summed) solid_density(in);

  // One dispatch per call from the run-time set to the loop compiled for it. Index: 2 * mask +
  // diagnostics; masks that differ only in gravity (added per particle) share one loop.
  // The loops are compiled in the parts optimized/force_pass_part*.cpp; the table is filled once.
  static const std::array<ForcePass, 2 * model::effect_set_count> table = [] {
    std::array<ForcePass, 2 * model::effect_set_count> t{};
    force_pass_part<0>(t.data());
    force_pass_part<1>(t.data());
    force_pass_part<2>(t.data());
    force_pass_part<3>(t.data());
    return t;
  }();
  last_mask_ = in.effects.pair_terms();
  const double t3 = omp_get_wtime();
  (this->*table[2 * last_mask_ + (in.diagnostics ? 1 : 0)])(in);
  const double t4 = omp_get_wtime();

  if (out.rho.size() != n || out.epot.size() != n || out.a_wall.size() != n) {
    out.resize(n);
  } else {
    for (std::size_t s = 0; s < ns; ++s) {  // fluid entries are all overwritten below
      const std::size_t k = si[s];
      out.rho[k] = out.P[k] = out.epot[k] = 0.0;
      out.a[k] = out.virial[k] = out.a_wall[k] = Vec3::Zero();
    }
  }
  if (summed)
    for (std::size_t s = 0; s < ns; ++s) {
      out.rho[si[s]] = solid_rho_[s];
      out.P[si[s]] = in.eos.pressure(solid_rho_[s]);
    }
  out.pairs = pairs_;
  out.solid_pairs = solid_pairs_;
  out.has_diagnostics = in.diagnostics;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t s = 0; s < nf; ++s) {
    const std::size_t k = fi[s];
    const Accumulator& a = acc_[s];
    out.rho[k] = rho_[s];
    out.P[k] = P_[s];
    out.a[k] = Vec3(a.ax, a.ay, a.az) + model::body_acceleration(in.effects, in.body, in.x[k]);
    out.virial[k] = Vec3(a.vxx, a.vyy, a.vzz);
    out.epot[k] = a.epot;
    out.a_wall[k] = in.diagnostics ? wall_acc_[s] : Vec3::Zero();
  }
  const double t5 = omp_get_wtime();
  timings_.lists += t1 - t0;
  timings_.load += t2 - t1;
  timings_.density += t3 - t2;
  timings_.force += t4 - t3;
  timings_.store += t5 - t4;
  ++timings_.calls;
}

}  // namespace pfsph
