// Random numbers for the thermal noise of eq. (15)-(16) (model.md §7; docs/paper-departures.md E9).
//
// Counter-based: the numbers for a pair at a step are a pure function of (seed, step, min id,
// max id, block), so every backend, loop order and thread count draws the same values and a
// restart continues the stream exactly.
//
//  - Generator: Philox4x32-10 (Salmon et al., SC'11), written here as plain 32-bit arithmetic
//    (32x32 -> 64-bit multiplies, xors, adds) so that a loop over pairs runs it in vector lanes.
//    tests/test_noise.cpp checks it bit for bit against Random123's r123::Philox4x32 (the
//    library's reference implementation) on the library's known-answer vectors and on random
//    inputs.
//      counter = (min id, max id, step mod 2^32, (step div 2^32) * 2^8 + block)
//      key     = the 64-bit seed xor "PHSNoise" (kStream), as two 32-bit words
//    Steps up to 2^56 and blocks up to 255 map to distinct counters.
//  - Uniforms: u = (k + 1/2) 2^-32 for each 32-bit output k: exact in double, in (0, 1), mean 1/2.
//  - gaussian (default): Box-Muller on (u0, u1) and (u2, u3). The logarithm and the sine and
//    cosine are this file's own branch-free polynomials (log_unit, sincos_2pi_unit below), written
//    so that the compiler vectorises them; their error against the correctly rounded functions is
//    below 4e-16 relative (log) and 2e-16 absolute (sin, cos), measured over 1e6 arguments by
//    tests/test_noise.cpp. With 32-bit uniforms the largest |normal| is sqrt(-2 ln 2^-33) = 6.76;
//    the tail beyond it has probability 1.4e-11 per draw.
//  - uniform: sqrt(3) (2u - 1), zero mean and variance 1 - 2^-64: the Groot-Warren DPD choice.
//    The fluctuation-dissipation balance needs only the second moment (model.md §7).
#pragma once
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "model/pair_options.hpp"

/// Forces inlining of the generator and transform into the pair loops: they are too long for the
/// compiler's own inlining limits, and a call inside a `#pragma omp simd` loop stops it vectorising.
#define PFSPH_FORCE_INLINE [[gnu::always_inline]] inline

namespace pfsph::model {

/// a*b + c, fused (one rounding) where the target has FMA, else as written. Explicit, so that the
/// polynomials' bits do not depend on the compiler's contraction choices in the loop they are
/// inlined into.
PFSPH_FORCE_INLINE double fmadd(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Four 32-bit words, the counter or the output of Philox4x32. Named members rather than an array:
/// inside a `#pragma omp simd` loop an array indexed by operator[] is addressable and becomes a
/// per-lane memory array (scatter stores), while named members stay in registers.
struct Words4 {
  std::uint32_t w0, w1, w2, w3;
};

/// Philox4x32-10: 10 rounds of the Philox S-box with the Weyl key schedule (Random123's constants).
/// Plain scalar code without branches: a loop over pairs vectorises it.
PFSPH_FORCE_INLINE Words4 philox4x32_10(Words4 ctr, std::uint32_t key0, std::uint32_t key1) {
  constexpr std::uint64_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u;  // multipliers
  constexpr std::uint64_t W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;  // key bumps (golden ratio, sqrt(3) - 1)
  constexpr std::uint64_t low = 0xFFFFFFFFu;
  // The 32-bit words held in 64-bit integers (always < 2^32): a vector lane of 64 bits then takes the
  // 32x32 -> 64-bit product with one instruction, without widening and narrowing 32-bit lanes.
  std::uint64_t c0 = ctr.w0, c1 = ctr.w1, c2 = ctr.w2, c3 = ctr.w3, k0 = key0, k1 = key1;
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {  // unrolled, so that a loop over pairs around it vectorises
    const std::uint64_t p0 = M0 * (c0 & low), p1 = M1 * (c2 & low);
    const std::uint64_t n0 = (p1 >> 32) ^ c1 ^ k0, n2 = (p0 >> 32) ^ c3 ^ k1;
    c1 = p1 & low;
    c3 = p0 & low;
    c0 = n0;
    c2 = n2;
    k0 = (k0 + W0) & low;
    k1 = (k1 + W1) & low;
  }
  return {static_cast<std::uint32_t>(c0), static_cast<std::uint32_t>(c1), static_cast<std::uint32_t>(c2),
          static_cast<std::uint32_t>(c3)};
}

/// ln(u) for u in (0, 1] (normal numbers), without branches or library calls: u = 2^e m with
/// m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716, summed to s^21
/// (truncation < 1e-18); e ln 2 with ln 2 split in two parts so that the product is exact.
PFSPH_FORCE_INLINE double log_unit(double u) {
  const auto bits = std::bit_cast<std::uint64_t>(u);
  const auto exponent = static_cast<std::int64_t>(bits >> 52) - 1023;
  double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // [1, 2)
  const bool high = m > std::numbers::sqrt2;
  m = high ? 0.5 * m : m;
  const double e = static_cast<double>(exponent + (high ? 1 : 0));
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double p = 1.0 / 21.0;
  p = fmadd(p, s2, 1.0 / 19.0);
  p = fmadd(p, s2, 1.0 / 17.0);
  p = fmadd(p, s2, 1.0 / 15.0);
  p = fmadd(p, s2, 1.0 / 13.0);
  p = fmadd(p, s2, 1.0 / 11.0);
  p = fmadd(p, s2, 1.0 / 9.0);
  p = fmadd(p, s2, 1.0 / 7.0);
  p = fmadd(p, s2, 1.0 / 5.0);
  p = fmadd(p, s2, 1.0 / 3.0);
  constexpr double ln2_hi = 0.693147180369123816490;  // 32 significant bits: e * ln2_hi is exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (e * ln2_lo + 2.0 * s + 2.0 * s * s2 * p);
}

/// cos(2 pi k 2^-32) and sin(2 pi k 2^-32) for a 32-bit k, without branches or library calls: the
/// quadrant q = round(k / 2^30) and the remainder f = k / 2^30 - q in [-1/2, 1/2] are exact integer
/// arithmetic; sin and cos of t = f pi/2 in [-pi/4, pi/4] by their Taylor series to t^17 and t^16
/// (truncation < 5e-17), then rotated by q quarter turns.
PFSPH_FORCE_INLINE void sincos_2pi_unit(std::uint32_t k, double& c, double& s) {
  const std::uint32_t q = (k + (1u << 29)) >> 30;             // 0..4 (4 = a full turn)
  const auto rem = static_cast<std::int32_t>(k - (q << 30));  // in [-2^29, 2^29)
  const double t = static_cast<double>(rem) * (std::numbers::pi / 2.0 / 1073741824.0);
  const double t2 = t * t;
  double ps = -1.0 / 355687428096000.0;  // -1/17!
  ps = fmadd(ps, t2, 1.0 / 1307674368000.0);
  ps = fmadd(ps, t2, -1.0 / 6227020800.0);
  ps = fmadd(ps, t2, 1.0 / 39916800.0);
  ps = fmadd(ps, t2, -1.0 / 362880.0);
  ps = fmadd(ps, t2, 1.0 / 5040.0);
  ps = fmadd(ps, t2, -1.0 / 120.0);
  ps = fmadd(ps, t2, 1.0 / 6.0);
  const double sn = t - t * t2 * ps;
  double pc = 1.0 / 20922789888000.0;  // 1/16!
  pc = fmadd(pc, t2, -1.0 / 87178291200.0);
  pc = fmadd(pc, t2, 1.0 / 479001600.0);
  pc = fmadd(pc, t2, -1.0 / 3628800.0);
  pc = fmadd(pc, t2, 1.0 / 40320.0);
  pc = fmadd(pc, t2, -1.0 / 720.0);
  pc = fmadd(pc, t2, 1.0 / 24.0);
  pc = fmadd(pc, t2, -0.5);
  const double cs = 1.0 + t2 * pc;
  const std::uint32_t quarter = q & 3u;  // rotate (cs, sn) by quarter * pi/2
  c = quarter == 0 ? cs : quarter == 1 ? -sn : quarter == 2 ? -cs : sn;
  s = quarter == 0 ? sn : quarter == 1 ? cs : quarter == 2 ? -sn : -cs;
}

/// u = (k + 1/2) 2^-32, exact in double: in (0, 1), symmetric about 1/2.
PFSPH_FORCE_INLINE double unit_open(std::uint32_t k) { return (static_cast<double>(k) + 0.5) * 0x1p-32; }

/// Two independent standard normals from two 32-bit words (Box-Muller).
PFSPH_FORCE_INLINE void box_muller(std::uint32_t a, std::uint32_t b, double& n1, double& n2) {
  const double r = std::sqrt(-2.0 * log_unit(unit_open(a)));
  double c, s;
  sincos_2pi_unit(b, c, s);
  n1 = r * c;
  n2 = r * s;
}

/// A zero-mean, unit-variance uniform variate from a 32-bit word: sqrt(3) (2u - 1).
PFSPH_FORCE_INLINE double uniform_variate(std::uint32_t a) {
  constexpr double sqrt3 = 1.7320508075688772935;
  return sqrt3 * (2.0 * unit_open(a) - 1.0);
}

/// Four variates of one draw (named members for the reason given at Words4).
struct Variates4 {
  double v0, v1, v2, v3;
  std::array<double, 4> array() const { return {v0, v1, v2, v3}; }
};

class PairRandom {
 public:
  PairRandom(std::uint64_t seed, std::uint64_t step) : seed_(seed), step_(step) {}

  /// The 4 raw 32-bit words of the unordered pair {a, b}, block `block` (0..255).
  PFSPH_FORCE_INLINE Words4 words(std::uint32_t a, std::uint32_t b, std::uint32_t block = 0) const {
    const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    const std::uint64_t key = seed_ ^ kStream;
    return philox4x32_10(
        {lo, hi, static_cast<std::uint32_t>(step_), (static_cast<std::uint32_t>(step_ >> 32) << 8) | (block & 0xFFu)},
        static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32));
  }

  /// 4 independent zero-mean, unit-variance variates of distribution D for the pair {a, b}.
  template <NoiseDistribution D>
  PFSPH_FORCE_INLINE Variates4 variates4(std::uint32_t a, std::uint32_t b, std::uint32_t block = 0) const {
    const Words4 w = words(a, b, block);
    Variates4 out;
    if constexpr (D == NoiseDistribution::gaussian) {
      box_muller(w.w0, w.w1, out.v0, out.v1);
      box_muller(w.w2, w.w3, out.v2, out.v3);
    } else {
      out = {uniform_variate(w.w0), uniform_variate(w.w1), uniform_variate(w.w2), uniform_variate(w.w3)};
    }
    return out;
  }
  /// The same with the distribution chosen at run time.
  std::array<double, 4> variates4(std::uint32_t a, std::uint32_t b, std::uint32_t block, NoiseDistribution d) const {
    return (d == NoiseDistribution::gaussian ? variates4<NoiseDistribution::gaussian>(a, b, block)
                                             : variates4<NoiseDistribution::uniform>(a, b, block))
        .array();
  }

  /// 4 independent standard normals for the pair {a, b}, block `block`.
  std::array<double, 4> normals4(std::uint32_t a, std::uint32_t b, std::uint32_t block = 0) const {
    return variates4<NoiseDistribution::gaussian>(a, b, block).array();
  }

  std::uint64_t seed() const { return seed_; }
  std::uint64_t step() const { return step_; }

 private:
  static constexpr std::uint64_t kStream = 0x5048534e6f697365ull;  // "PHSNoise": separates this use of the seed

  std::uint64_t seed_, step_;
};

}  // namespace pfsph::model
