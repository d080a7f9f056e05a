#include "optimized/pair_finder.hpp"

#include <algorithm>
#include <cmath>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace pfsph::opt {

namespace {

Vec3 wrapped(const model::Box& box, Vec3 x) {
  std::array<int, 3> im{0, 0, 0};
  box.wrap(x, im);
  return x;
}

/// Neighbour offsets along one axis: {0} for a one-cell axis, else {-1, 0, 1}.
std::vector<int> axis_offsets(const GridAxis& a) {
  if (a.cells == 1) return {0};
  return {-1, 0, 1};
}

/// Colour of a column index along an axis with `n` columns, for writes that reach `reach` columns
/// forward and backward (A: reach 1 forward only -> period 2; B: reach 1 both ways -> period 3).
/// On a wrapping axis whose column count is not a multiple of the period, the trailing columns get
/// colours of their own so that no two columns of a colour are closer than the period cyclically.
int axis_colour(int c, int n, int period, bool wrap) {
  const int full = (n / period) * period;
  if (wrap && n % period != 0 && c >= full) return period + (c - full);
  return c % period;
}

/// The cut of a list build: the minimum image and (h + skin)^2.
struct Cut {
  model::MinimumImage image;
  double cut2;
};

/// The candidates j in [b, e) of (X, Y, Z) within the cut of (xi, yi, zi): appended to out[c...]
/// when out is given, and the new count returned. Counting and filling call this one function, so
/// both passes decide every candidate identically (the fill writes exactly the counted entries).
/// AVX-512: 8 candidates at a time, kept ones compress-stored; otherwise branch-free compaction.
inline std::size_t scan(const Cut& k, double xi, double yi, double zi, const double* X, const double* Y,
                        const double* Z, std::uint64_t b, std::uint64_t e, std::uint32_t* out, std::size_t c) {
#if defined(__AVX512F__)
  const __m512d px = _mm512_set1_pd(xi), py = _mm512_set1_pd(yi), pz = _mm512_set1_pd(zi);
  const __m512d cut2 = _mm512_set1_pd(k.cut2);
  const __m256i step = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  auto axis = [](__m512d p, const double* src, __mmask8 valid, double hl, double L) {
    const __m512d d = _mm512_sub_pd(p, _mm512_maskz_loadu_pd(valid, src));
    const __mmask8 up = _mm512_cmp_pd_mask(d, _mm512_set1_pd(hl), _CMP_GT_OQ);
    const __mmask8 down = _mm512_cmp_pd_mask(d, _mm512_set1_pd(-hl), _CMP_LT_OQ);
    const __m512d Lv = _mm512_set1_pd(L);
    return _mm512_mask_add_pd(_mm512_mask_sub_pd(d, up, d, Lv), down, d, Lv);
  };
  for (std::uint64_t j = b; j < e; j += 8) {
    const __mmask8 valid = e - j >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << (e - j)) - 1u);
    const __m512d dx = axis(px, X + j, valid, k.image.half[0], k.image.L[0]);
    const __m512d dy = axis(py, Y + j, valid, k.image.half[1], k.image.L[1]);
    const __m512d dz = axis(pz, Z + j, valid, k.image.half[2], k.image.L[2]);
    const __m512d r2 =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __mmask8 in = _mm512_cmp_pd_mask(r2, cut2, _CMP_LT_OQ) & valid;
    if (out) {
      const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), step);
      _mm256_mask_compressstoreu_epi32(out + c, in, idx);
    }
    c += static_cast<std::size_t>(__builtin_popcount(in));
  }
#else
  for (std::uint64_t j = b; j < e; ++j) {
    const double dx = k.image(xi - X[j], 0), dy = k.image(yi - Y[j], 1), dz = k.image(zi - Z[j], 2);
    const bool in = (dx * dx + dy * dy) + dz * dz < k.cut2;
    if (out && in) out[c] = static_cast<std::uint32_t>(j);
    c += in;
  }
#endif
  return c;
}

}  // namespace

std::array<int, 3> PairFinder::cell_coords(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d) {
    const GridAxis& a = axis_[d];
    const double s = std::floor((x[d] - a.origin) / a.width);
    c[d] = s <= 0.0 ? 0 : (s >= a.cells - 1 ? a.cells - 1 : static_cast<int>(s));
  }
  return c;
}

std::uint64_t PairFinder::cell_key(const std::array<int, 3>& c) const {
  const std::uint64_t nb = axis_[order_[1]].cells, nc = axis_[order_[2]].cells;
  return (static_cast<std::uint64_t>(c[order_[0]]) * nb + c[order_[1]]) * nc + c[order_[2]];
}

void PairFinder::build(const model::Box& box, double h, double skin, std::span<const Vec3> x,
                       std::span<const Kind> kind, std::span<const std::uint32_t> id, int threads) {
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(x[i][0]) && std::isfinite(x[i][1]) && std::isfinite(x[i][2]))) {
      std::ostringstream m;
      m << "particle " << id[i] << " has a non-finite position; no neighbours can be found for it";
      throw std::runtime_error(m.str());
    }
  }
  box_ = box;
  h_ = h;
  skin_ = skin;
  const double cut = h + skin;

  // Grid axes (see the header): periodic axes tile the box exactly, open axes span the particles.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  for (int d = 0; d < 3; ++d) {
    GridAxis& a = axis_[d];
    if (box.periodic[d]) {
      const double L = box.hi[d] - box.lo[d];
      a.cells = static_cast<int>(std::floor(L / cut));
      if (a.cells < 3) a.cells = 1;
      a.width = L / a.cells;
      a.origin = box.lo[d];
      a.wrap = a.cells >= 3;
    } else {
      a.origin = n ? lo[d] : 0.0;
      a.width = cut;
      const double extent = n ? hi[d] - lo[d] : 0.0;
      a.cells = static_cast<int>(std::min(std::floor(extent / cut) + 1.0, 1e9));
      a.wrap = false;
    }
  }
  // A few particles far apart on an open axis must not cost memory: coarsen until the grid has
  // at most 2 cells per particle (coarser cells are still correct, only slower).
  const double max_cells = std::max<double>(64.0, 2.0 * static_cast<double>(n));
  while (static_cast<double>(axis_[0].cells) * axis_[1].cells * axis_[2].cells > max_cells) {
    int d = 0;
    for (int k = 1; k < 3; ++k)
      if (axis_[k].cells > axis_[d].cells) d = k;
    GridAxis& a = axis_[d];
    if (box.periodic[d]) {
      a.cells /= 2;
      if (a.cells < 3) a.cells = 1;
      a.width = (box.hi[d] - box.lo[d]) / a.cells;
      a.wrap = a.cells >= 3;
    } else {
      a.width *= 2.0;
      a.cells = static_cast<int>(std::floor((hi[d] - lo[d]) / a.width) + 1.0);
    }
  }
  order_ = {0, 1, 2};
  std::stable_sort(order_.begin(), order_.end(), [&](int p, int q) { return axis_[p].cells > axis_[q].cells; });
  const std::uint64_t ncell = static_cast<std::uint64_t>(axis_[0].cells) * axis_[1].cells * axis_[2].cells;

  // Counting sort by cell key, stable in input order (so the order is a function of the state only).
  std::vector<std::uint64_t> key(n);
  std::vector<Vec3> xw(n);
  std::size_t nf = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xw[i] = wrapped(box, x[i]);
    key[i] = cell_key(cell_coords(xw[i]));
    nf += kind[i] == Kind::fluid;
  }
  auto sort_kind = [&](Kind k, std::size_t count, std::vector<std::uint64_t>& start, std::vector<std::uint32_t>& out) {
    start.assign(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == k) ++start[key[i] + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    out.assign(count, 0);
    std::vector<std::uint64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == k) out[fill[key[i]]++] = static_cast<std::uint32_t>(i);
  };
  sort_kind(Kind::fluid, nf, fluid_cell_start_, fluid_input_);
  sort_kind(Kind::solid, n - nf, solid_cell_start_, solid_input_);
  // Sorted, wrapped positions as separate arrays, so that the candidate scans vectorise.
  std::vector<double> fx(nf), fy(nf), fz(nf), sx(n - nf), sy(n - nf), sz(n - nf);
  std::vector<std::array<int, 3>> cf(nf);
  for (std::size_t s = 0; s < nf; ++s) {
    const Vec3& p = xw[fluid_input_[s]];
    fx[s] = p[0];
    fy[s] = p[1];
    fz[s] = p[2];
    cf[s] = cell_coords(p);
  }
  for (std::size_t s = 0; s < sx.size(); ++s) {
    const Vec3& p = xw[solid_input_[s]];
    sx[s] = p[0];
    sy[s] = p[1];
    sz[s] = p[2];
  }
  std::vector<std::uint64_t>().swap(key);
  std::vector<Vec3>().swap(xw);

  // Stencils in (A, B, C) offsets: the half stencil (lexicographically positive offsets) for
  // fluid-fluid, the full one for fluid-solid.
  std::vector<std::array<int, 3>> half, full;
  for (int oa : axis_offsets(axis_[order_[0]]))
    for (int ob : axis_offsets(axis_[order_[1]]))
      for (int oc : axis_offsets(axis_[order_[2]])) {
        full.push_back({oa, ob, oc});
        if (oa > 0 || (oa == 0 && ob > 0) || (oa == 0 && ob == 0 && oc > 0)) half.push_back({oa, ob, oc});
      }
  // The neighbour cell of c (in x, y, z coordinates) at an (A, B, C) offset, or false if none.
  auto neighbour = [&](const std::array<int, 3>& c, const std::array<int, 3>& o, std::uint64_t& out) {
    std::array<int, 3> nb{};
    for (int k = 0; k < 3; ++k) {
      const int d = order_[k];
      const GridAxis& a = axis_[d];
      int v = c[d] + o[k];
      if (a.wrap) {
        v = (v + a.cells) % a.cells;
      } else if (v < 0 || v >= a.cells) {
        return false;
      }
      nb[d] = v;
    }
    out = cell_key(nb);
    return true;
  };
  const double cut2 = cut * cut;
  const Cut cutoff{model::MinimumImage(box), cut2};

  // Two passes over the candidates, count then fill, so the lists are built in place (no copy).
  ff_offset_.assign(nf + 1, 0);
  fs_offset_.assign(nf + 1, 0);
  ff_count_.assign(nf, 0);
  fs_count_.assign(nf, 0);
  const auto pad = [](std::uint64_t c) { return (c + kBlock - 1) / kBlock * kBlock; };
  const std::uint32_t fluid_sentinel = static_cast<std::uint32_t>(nf);
  const std::uint32_t solid_sentinel = static_cast<std::uint32_t>(n - nf);
  bool mismatch = false;  // the fill found other entries than the count: would be a bug in scan()
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel num_threads(threads) reduction(|| : mismatch)
    {
#pragma omp for schedule(dynamic, 256)
      for (std::size_t i = 0; i < nf; ++i) {
        const double xi = fx[i], yi = fy[i], zi = fz[i];
        const std::uint64_t own = cell_key(cf[i]);
        std::uint64_t cell = 0;
        std::size_t nff = 0, nfs = 0;
        if (pass == 0) {
          nff =
              scan(cutoff, xi, yi, zi, fx.data(), fy.data(), fz.data(), i + 1, fluid_cell_start_[own + 1], nullptr, 0);
          for (const auto& o : half)
            if (neighbour(cf[i], o, cell))
              nff = scan(cutoff, xi, yi, zi, fx.data(), fy.data(), fz.data(), fluid_cell_start_[cell],
                         fluid_cell_start_[cell + 1], nullptr, nff);
          if (!sx.empty())
            for (const auto& o : full)
              if (neighbour(cf[i], o, cell))
                nfs = scan(cutoff, xi, yi, zi, sx.data(), sy.data(), sz.data(), solid_cell_start_[cell],
                           solid_cell_start_[cell + 1], nullptr, nfs);
          ff_count_[i] = static_cast<std::uint32_t>(nff);
          fs_count_[i] = static_cast<std::uint32_t>(nfs);
          ff_offset_[i + 1] = pad(nff);
          fs_offset_[i + 1] = pad(nfs);
          continue;
        }
        // The fill pass writes into the list itself (its segment was sized by the count pass, with
        // the same decisions) and pads the rest with the sentinel.
        std::uint32_t* ffl = ff_list_.data() + ff_offset_[i];
        nff = scan(cutoff, xi, yi, zi, fx.data(), fy.data(), fz.data(), i + 1, fluid_cell_start_[own + 1], ffl, 0);
        for (const auto& o : half)
          if (neighbour(cf[i], o, cell))
            nff = scan(cutoff, xi, yi, zi, fx.data(), fy.data(), fz.data(), fluid_cell_start_[cell],
                       fluid_cell_start_[cell + 1], ffl, nff);
        if (nff != ff_count_[i]) mismatch = true;
        std::fill(ff_list_.begin() + ff_offset_[i] + nff, ff_list_.begin() + ff_offset_[i + 1], fluid_sentinel);
        if (!sx.empty()) {
          for (const auto& o : full)
            if (neighbour(cf[i], o, cell))
              nfs = scan(cutoff, xi, yi, zi, sx.data(), sy.data(), sz.data(), solid_cell_start_[cell],
                         solid_cell_start_[cell + 1], fs_list_.data() + fs_offset_[i], nfs);
          if (nfs != fs_count_[i]) mismatch = true;
          std::fill(fs_list_.begin() + fs_offset_[i] + nfs, fs_list_.begin() + fs_offset_[i + 1], solid_sentinel);
        }
      }
    }
    if (!pass) {
      std::partial_sum(ff_offset_.begin(), ff_offset_.end(), ff_offset_.begin());
      std::partial_sum(fs_offset_.begin(), fs_offset_.end(), fs_offset_.begin());
      // Reuse the old lists' memory (no page faults on every rebuild); when a list must grow, free
      // the old one first and leave 10 % headroom, so old and new never coexist.
      for (auto [list, size] : {std::pair{&ff_list_, ff_offset_[nf]}, std::pair{&fs_list_, fs_offset_[nf]}}) {
        if (size > list->capacity()) {
          std::vector<std::uint32_t>().swap(*list);
          list->reserve(size + size / 10);
        }
        list->resize(size);
      }
    }
  }
  if (mismatch) throw std::logic_error("pair finder: the fill pass disagrees with the count pass");
  max_list_ = 0;
  for (std::size_t i = 0; i < nf; ++i)
    max_list_ = std::max<std::size_t>(max_list_,
                                      std::max(ff_offset_[i + 1] - ff_offset_[i], fs_offset_[i + 1] - fs_offset_[i]));

  // Columns and their colours. A column (a, b) writes into (a, b..b+1) and (a+1, b-1..b+1): colour
  // by a modulo 2 and b modulo 3 (with the wrap-around remainders of axis_colour).
  const GridAxis &A = axis_[order_[0]], &B = axis_[order_[1]];
  const std::uint64_t nC = axis_[order_[2]].cells;
  const int colours_b = 3 + 2;
  std::vector<std::vector<Column>> by_colour(3 * colours_b);
  for (int a = 0; a < A.cells; ++a)
    for (int b = 0; b < B.cells; ++b) {
      const std::uint64_t first = (static_cast<std::uint64_t>(a) * B.cells + b) * nC;
      const auto begin = static_cast<std::uint32_t>(fluid_cell_start_[first]);
      const auto end = static_cast<std::uint32_t>(fluid_cell_start_[first + nC]);
      if (begin == end) continue;
      const int colour = axis_colour(a, A.cells, 2, A.wrap) * colours_b + axis_colour(b, B.cells, 3, B.wrap);
      by_colour[colour].push_back({begin, end});
    }
  phases_.clear();
  for (auto& p : by_colour)
    if (!p.empty()) phases_.push_back(std::move(p));

  kind_at_build_.assign(kind.begin(), kind.end());
  x_at_build_.assign(x.begin(), x.end());
  ++builds_;
}

bool PairFinder::stale(const model::Box& box, double h, std::span<const Vec3> x, std::span<const Kind> kind,
                       int threads) const {
  if (builds_ == 0 || x.size() != x_at_build_.size() || h != h_) return true;
  if (box.lo != box_.lo || box.hi != box_.hi || box.periodic != box_.periodic) return true;
  if (!std::equal(kind.begin(), kind.end(), kind_at_build_.begin())) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  bool moved = false;
#pragma omp parallel for reduction(|| : moved) schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d2 = box.displacement(x[i], x_at_build_[i]).squaredNorm();
    if (!(d2 <= limit2)) moved = true;  // also true for a non-finite position: rebuild reports it
  }
  return moved;
}

std::size_t PairFinder::bytes() const {
  return (fluid_input_.capacity() + solid_input_.capacity() + ff_list_.capacity() + fs_list_.capacity()) *
             sizeof(std::uint32_t) +
         (fluid_cell_start_.capacity() + solid_cell_start_.capacity() + ff_offset_.capacity() + fs_offset_.capacity()) *
             sizeof(std::uint64_t) +
         x_at_build_.capacity() * sizeof(Vec3) + kind_at_build_.capacity();
}

}  // namespace pfsph::opt
