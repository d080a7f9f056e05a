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

/// T[f][l] = records[idx[l] * 8 + f] for f, l in 0..7. records must be 64-byte aligned.
inline void gather_transpose8(const double* records, const std::uint32_t* idx, double (&T)[8][8]) {
#if defined(__AVX512F__)
  const __m512d r0 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[0]));
  const __m512d r1 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[1]));
  const __m512d r2 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[2]));
  const __m512d r3 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[3]));
  const __m512d r4 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[4]));
  const __m512d r5 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[5]));
  const __m512d r6 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[6]));
  const __m512d r7 = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[7]));
  // Pairs of rows interleaved: t0 = (r0[0] r1[0] | r0[2] r1[2] | r0[4] r1[4] | r0[6] r1[6]), ...
  // (maskz forms with a full mask throughout: GCC 12 warns about the undefined source of the plain ones)
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xFF, r0, r1), t1 = _mm512_maskz_unpackhi_pd(0xFF, r0, r1);
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xFF, r2, r3), t3 = _mm512_maskz_unpackhi_pd(0xFF, r2, r3);
  const __m512d t4 = _mm512_maskz_unpacklo_pd(0xFF, r4, r5), t5 = _mm512_maskz_unpackhi_pd(0xFF, r4, r5);
  const __m512d t6 = _mm512_maskz_unpacklo_pd(0xFF, r6, r7), t7 = _mm512_maskz_unpackhi_pd(0xFF, r6, r7);
  // 128-bit lanes 0,2 (0x88) or 1,3 (0xDD) of a, then of b.
  const __m512d u0 = _mm512_maskz_shuffle_f64x2(0xFF, t0, t2, 0x88),
                u1 = _mm512_maskz_shuffle_f64x2(0xFF, t0, t2, 0xDD);
  const __m512d u2 = _mm512_maskz_shuffle_f64x2(0xFF, t1, t3, 0x88),
                u3 = _mm512_maskz_shuffle_f64x2(0xFF, t1, t3, 0xDD);
  const __m512d u4 = _mm512_maskz_shuffle_f64x2(0xFF, t4, t6, 0x88),
                u5 = _mm512_maskz_shuffle_f64x2(0xFF, t4, t6, 0xDD);
  const __m512d u6 = _mm512_maskz_shuffle_f64x2(0xFF, t5, t7, 0x88),
                u7 = _mm512_maskz_shuffle_f64x2(0xFF, t5, t7, 0xDD);
  _mm512_store_pd(T[0], _mm512_maskz_shuffle_f64x2(0xFF, u0, u4, 0x88));
  _mm512_store_pd(T[4], _mm512_maskz_shuffle_f64x2(0xFF, u0, u4, 0xDD));
  _mm512_store_pd(T[2], _mm512_maskz_shuffle_f64x2(0xFF, u1, u5, 0x88));
  _mm512_store_pd(T[6], _mm512_maskz_shuffle_f64x2(0xFF, u1, u5, 0xDD));
  _mm512_store_pd(T[1], _mm512_maskz_shuffle_f64x2(0xFF, u2, u6, 0x88));
  _mm512_store_pd(T[5], _mm512_maskz_shuffle_f64x2(0xFF, u2, u6, 0xDD));
  _mm512_store_pd(T[3], _mm512_maskz_shuffle_f64x2(0xFF, u3, u7, 0x88));
  _mm512_store_pd(T[7], _mm512_maskz_shuffle_f64x2(0xFF, u3, u7, 0xDD));
#else
  for (int l = 0; l < 8; ++l)
    for (int f = 0; f < 8; ++f) T[f][l] = records[8 * static_cast<std::size_t>(idx[l]) + f];
#endif
}

/// The first three fields only (positions, for the density pass): T[f][l] = records[idx[l] * 8 + f]
/// for f in 0..2; 17 shuffles instead of 24.
inline void gather_transpose3(const double* records, const std::uint32_t* idx, double (&T)[3][8]) {
#if defined(__AVX512F__)
  __m512d r[8];
  for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(records + 8 * static_cast<std::size_t>(idx[l]));
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xFF, r[0], r[1]), t1 = _mm512_maskz_unpackhi_pd(0xFF, r[0], r[1]);
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xFF, r[2], r[3]), t3 = _mm512_maskz_unpackhi_pd(0xFF, r[2], r[3]);
  const __m512d t4 = _mm512_maskz_unpacklo_pd(0xFF, r[4], r[5]), t5 = _mm512_maskz_unpackhi_pd(0xFF, r[4], r[5]);
  const __m512d t6 = _mm512_maskz_unpacklo_pd(0xFF, r[6], r[7]), t7 = _mm512_maskz_unpackhi_pd(0xFF, r[6], r[7]);
  const __m512d u0 = _mm512_maskz_shuffle_f64x2(0xFF, t0, t2, 0x88),
                u1 = _mm512_maskz_shuffle_f64x2(0xFF, t0, t2, 0xDD);
  const __m512d u2 = _mm512_maskz_shuffle_f64x2(0xFF, t1, t3, 0x88);
  const __m512d u4 = _mm512_maskz_shuffle_f64x2(0xFF, t4, t6, 0x88),
                u5 = _mm512_maskz_shuffle_f64x2(0xFF, t4, t6, 0xDD);
  const __m512d u6 = _mm512_maskz_shuffle_f64x2(0xFF, t5, t7, 0x88);
  _mm512_store_pd(T[0], _mm512_maskz_shuffle_f64x2(0xFF, u0, u4, 0x88));
  _mm512_store_pd(T[1], _mm512_maskz_shuffle_f64x2(0xFF, u2, u6, 0x88));
  _mm512_store_pd(T[2], _mm512_maskz_shuffle_f64x2(0xFF, u1, u5, 0x88));
#else
  for (int l = 0; l < 8; ++l)
    for (int f = 0; f < 3; ++f) T[f][l] = records[8 * static_cast<std::size_t>(idx[l]) + f];
#endif
}

}  // namespace pfsph::opt
