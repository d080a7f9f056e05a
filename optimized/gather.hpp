// Gathering neighbours for the vectorised pair loops. A neighbour's data is one 64-byte record of
// 8 doubles; a block of 8 list entries is loaded as 8 records and transposed, so that the pair loop
// reads field f of the 8 neighbours as one contiguous row T[f][0..7].
//
// Why: compilers gather from structure fields one element at a time (8 loads and 8 inserts per
// field, 64 for a block), which is what limited the pair loop; 8 record loads and a 24-shuffle
// transpose do the same in a third of the instructions. With AVX-512 the transpose uses
// intrinsics; otherwise it is a plain loop (same values bit for bit: it only moves numbers).
#pragma once
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace pfsph::opt {

#if defined(__AVX512F__)
namespace detail {

/// 128-bit lanes 0,2 (imm 0x88) or 1,3 (imm 0xDD) of a, then of b. (The maskz forms with a full mask
/// throughout: GCC 12 warns about the undefined source operand of the plain ones.)
template <int Imm>
inline __m512d lanes(__m512d a, __m512d b) {
  return _mm512_maskz_shuffle_f64x2(0xFF, a, b, Imm);
}

/// The 8 records loaded and interleaved in pairs: t[2k] = (r_2k[0] r_2k+1[0] | r_2k[2] r_2k+1[2] | ...),
/// t[2k+1] the same with the odd fields; the first stage of both transposes below.
inline void load_interleaved(const double* records, const std::uint32_t* idx, __m512d (&t)[8]) {
  for (int k = 0; k < 4; ++k) {
    const __m512d a = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[2 * k]));
    const __m512d b = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[2 * k + 1]));
    t[2 * k] = _mm512_maskz_unpacklo_pd(0xFF, a, b);
    t[2 * k + 1] = _mm512_maskz_unpackhi_pd(0xFF, a, b);
  }
}

}  // namespace detail
#endif

/// The plain definition (and the fallback without AVX-512): T[f][l] = records[idx[l] * 8 + f].
template <int Fields>
inline void gather_fields(const double* records, const std::uint32_t* idx, double (&T)[Fields][8]) {
  for (int l = 0; l < 8; ++l)
    for (int f = 0; f < Fields; ++f) T[f][l] = records[8 * static_cast<std::size_t>(idx[l]) + f];
}

/// T[f][l] = records[idx[l] * 8 + f] for f, l in 0..7. records must be 64-byte aligned.
inline void gather_transpose8(const double* records, const std::uint32_t* idx, double (&T)[8][8]) {
#if defined(__AVX512F__)
  using detail::lanes;
  __m512d t[8];
  detail::load_interleaved(records, idx, t);
  const __m512d u0 = lanes<0x88>(t[0], t[2]), u1 = lanes<0xDD>(t[0], t[2]);
  const __m512d u2 = lanes<0x88>(t[1], t[3]), u3 = lanes<0xDD>(t[1], t[3]);
  const __m512d u4 = lanes<0x88>(t[4], t[6]), u5 = lanes<0xDD>(t[4], t[6]);
  const __m512d u6 = lanes<0x88>(t[5], t[7]), u7 = lanes<0xDD>(t[5], t[7]);
  _mm512_store_pd(T[0], lanes<0x88>(u0, u4));
  _mm512_store_pd(T[4], lanes<0xDD>(u0, u4));
  _mm512_store_pd(T[2], lanes<0x88>(u1, u5));
  _mm512_store_pd(T[6], lanes<0xDD>(u1, u5));
  _mm512_store_pd(T[1], lanes<0x88>(u2, u6));
  _mm512_store_pd(T[5], lanes<0xDD>(u2, u6));
  _mm512_store_pd(T[3], lanes<0x88>(u3, u7));
  _mm512_store_pd(T[7], lanes<0xDD>(u3, u7));
#else
  gather_fields<8>(records, idx, T);
#endif
}

/// The first three fields only (positions, for the density pass); 17 shuffles instead of 24.
inline void gather_transpose3(const double* records, const std::uint32_t* idx, double (&T)[3][8]) {
#if defined(__AVX512F__)
  using detail::lanes;
  __m512d t[8];
  detail::load_interleaved(records, idx, t);
  const __m512d u0 = lanes<0x88>(t[0], t[2]), u1 = lanes<0xDD>(t[0], t[2]), u2 = lanes<0x88>(t[1], t[3]);
  const __m512d u4 = lanes<0x88>(t[4], t[6]), u5 = lanes<0xDD>(t[4], t[6]), u6 = lanes<0x88>(t[5], t[7]);
  _mm512_store_pd(T[0], lanes<0x88>(u0, u4));
  _mm512_store_pd(T[1], lanes<0x88>(u2, u6));
  _mm512_store_pd(T[2], lanes<0x88>(u1, u5));
#else
  gather_fields<3>(records, idx, T);
#endif
}

/// T[f][l] = records[idx[l] * 4 + f] for f = 0, 1, 2: the positions from 32-byte records (x, y, z,
/// unused), for the density pass. records must be 32-byte aligned. The records are loaded in pairs
/// (l, l + 2) into one 512-bit register, interleaved and the 128-bit lanes picked: 7 shuffles.
inline void gather_transpose3_compact(const double* records, const std::uint32_t* idx, double (&T)[3][8]) {
#if defined(__AVX512F__)
  auto rec = [&](int l) { return _mm256_load_pd(records + 4 * static_cast<std::size_t>(idx[l])); };
  const __m512d zero = _mm512_setzero_pd();
  auto pair = [&](int a, int b) {  // (r_a | r_b)
    return _mm512_maskz_insertf64x4(0xFF, _mm512_maskz_insertf64x4(0xFF, zero, rec(a), 0), rec(b), 1);
  };
  const __m512d t0 = pair(0, 2), t1 = pair(1, 3), t2 = pair(4, 6), t3 = pair(5, 7);
  const __m512d xz_lo = _mm512_maskz_unpacklo_pd(0xFF, t0, t1);  // x0 x1 z0 z1 x2 x3 z2 z3
  const __m512d xz_hi = _mm512_maskz_unpacklo_pd(0xFF, t2, t3);  // x4 x5 z4 z5 x6 x7 z6 z7
  const __m512d y_lo = _mm512_maskz_unpackhi_pd(0xFF, t0, t1), y_hi = _mm512_maskz_unpackhi_pd(0xFF, t2, t3);
  _mm512_store_pd(T[0], _mm512_maskz_shuffle_f64x2(0xFF, xz_lo, xz_hi, 0x88));
  _mm512_store_pd(T[1], _mm512_maskz_shuffle_f64x2(0xFF, y_lo, y_hi, 0x88));
  _mm512_store_pd(T[2], _mm512_maskz_shuffle_f64x2(0xFF, xz_lo, xz_hi, 0xDD));
#else
  for (int l = 0; l < 8; ++l)
    for (int f = 0; f < 3; ++f) T[f][l] = records[4 * static_cast<std::size_t>(idx[l]) + f];
#endif
}

/// The Newton scatter of a block: records[idx[l] * 8 + f] -= row_f[l] for f = 0, 1, 2 and l < n
/// (n <= 8; the lanes past n are padding and are not touched). The indices of a block are distinct,
/// so each record gets the very subtraction the plain loop gives it, in the same order. With
/// AVX-512 the three rows are transposed into one (x, y, z, 0) vector a lane, and each record is
/// updated by one 256-bit load, subtraction and store (the 4th field gets - 0, which keeps it).
inline void scatter_subtract3(double* records, const std::uint32_t* idx, std::size_t n, const double* row_x,
                              const double* row_y, const double* row_z) {
#if defined(__AVX512F__)
  const __m512d x = _mm512_loadu_pd(row_x), y = _mm512_loadu_pd(row_y), z = _mm512_loadu_pd(row_z);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d xy_even = _mm512_maskz_unpacklo_pd(0xFF, x, y), xy_odd = _mm512_maskz_unpackhi_pd(0xFF, x, y);
  const __m512d z_even = _mm512_maskz_unpacklo_pd(0xFF, z, zero), z_odd = _mm512_maskz_unpackhi_pd(0xFF, z, zero);
  // (x_l y_l | z_l 0) for l = 0, 4 / 2, 6 / 1, 5 / 3, 7 in the two 256-bit halves.
  const __m512d p04 = _mm512_maskz_shuffle_f64x2(0xFF, xy_even, z_even, 0x88);  // xy0 xy4 z0 z4
  const __m512d p26 = _mm512_maskz_shuffle_f64x2(0xFF, xy_even, z_even, 0xDD);  // xy2 xy6 z2 z6
  const __m512d p15 = _mm512_maskz_shuffle_f64x2(0xFF, xy_odd, z_odd, 0x88);
  const __m512d p37 = _mm512_maskz_shuffle_f64x2(0xFF, xy_odd, z_odd, 0xDD);
  const __m512d q04 = _mm512_maskz_shuffle_f64x2(0xFF, p04, p04, 0xD8);  // xy0 z0 xy4 z4
  const __m512d q26 = _mm512_maskz_shuffle_f64x2(0xFF, p26, p26, 0xD8);
  const __m512d q15 = _mm512_maskz_shuffle_f64x2(0xFF, p15, p15, 0xD8);
  const __m512d q37 = _mm512_maskz_shuffle_f64x2(0xFF, p37, p37, 0xD8);
  const __m256d lane[8] = {_mm512_maskz_extractf64x4_pd(0xF, q04, 0), _mm512_maskz_extractf64x4_pd(0xF, q15, 0),
                           _mm512_maskz_extractf64x4_pd(0xF, q26, 0), _mm512_maskz_extractf64x4_pd(0xF, q37, 0),
                           _mm512_maskz_extractf64x4_pd(0xF, q04, 1), _mm512_maskz_extractf64x4_pd(0xF, q15, 1),
                           _mm512_maskz_extractf64x4_pd(0xF, q26, 1), _mm512_maskz_extractf64x4_pd(0xF, q37, 1)};
  for (std::size_t l = 0; l < n; ++l) {
    double* r = records + 8 * static_cast<std::size_t>(idx[l]);
    _mm256_store_pd(r, _mm256_sub_pd(_mm256_load_pd(r), lane[l]));
  }
#else
  for (std::size_t l = 0; l < n; ++l) {
    double* r = records + 8 * static_cast<std::size_t>(idx[l]);
    r[0] -= row_x[l];
    r[1] -= row_y[l];
    r[2] -= row_z[l];
  }
#endif
}

/// Asks the cache for the 8 records of the next block of a list while the current one is computed:
/// the indices are known in advance, the addresses are not predictable by the hardware prefetcher.
/// Record size in doubles: 8 (Neighbour) or 4 (positions).
template <std::size_t Stride = 8>
inline void prefetch_records(const double* records, const std::uint32_t* idx) {
  for (int l = 0; l < 8; ++l) __builtin_prefetch(records + Stride * static_cast<std::size_t>(idx[l]));
}

}  // namespace pfsph::opt
