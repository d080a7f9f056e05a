// The simulation domain: an axis-aligned box whose axes are each periodic (minimum image) or open
// (unbounded: particles may leave [lo, hi) and are never clipped). model.md §12a.
//
// displacement() is THE function that turns two positions into r_ij = r_i - r_j; both backends call
// it, so a pair at exactly r = h is treated alike everywhere (pairs interact for r < h only).
#pragma once
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/vec.hpp"

namespace pfsph::model {

struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
  std::array<bool, 3> periodic{false, false, false};

  Vec3 length() const { return hi - lo; }

  /// Throws unless every periodic axis is at least 2h long (minimum image must see all neighbours).
  void validate(double h) const {
    for (int d = 0; d < 3; ++d) {
      if (!(hi[d] > lo[d]))
        throw std::invalid_argument("domain: hi must exceed lo on axis " + std::string(1, "xyz"[d]));
      if (periodic[d] && hi[d] - lo[d] < 2.0 * h)
        throw std::invalid_argument("domain: periodic axis " + std::string(1, "xyz"[d]) + " is " +
                                    std::to_string(hi[d] - lo[d]) +
                                    " long; a periodic axis must be at least 2h = " + std::to_string(2.0 * h));
    }
  }

  /// r_i - r_j with the minimum-image convention on periodic axes. Positions are kept wrapped, so
  /// one shift of L almost always suffices; the rounding fallback covers any input. Negating the
  /// arguments negates the result exactly (antisymmetry of every pair term relies on it).
  Vec3 displacement(const Vec3& ri, const Vec3& rj) const {
    Vec3 d = ri - rj;
    for (int k = 0; k < 3; ++k) {
      if (!periodic[k]) continue;
      const double L = hi[k] - lo[k], half = 0.5 * L;
      if (d[k] > half) {
        d[k] -= L;
        if (d[k] > half) d[k] -= L * std::round(d[k] / L);
      } else if (d[k] < -half) {
        d[k] += L;
        if (d[k] < -half) d[k] -= L * std::round(d[k] / L);
      }
    }
    return d;
  }

  /// Wraps x into [lo, hi) on periodic axes; counts the crossings in image (for unwrapped positions).
  /// A non-finite coordinate is left alone (the invariant guard reports it).
  void wrap(Vec3& x, std::array<int, 3>& image) const {
    for (int k = 0; k < 3; ++k) {
      if (!periodic[k] || !std::isfinite(x[k])) continue;
      const double L = hi[k] - lo[k];
      if (x[k] >= lo[k] && x[k] < hi[k]) continue;
      const double s = std::floor((x[k] - lo[k]) / L);
      x[k] -= s * L;
      image[k] += static_cast<int>(s);
      if (x[k] >= hi[k]) {
        x[k] -= L;
        ++image[k];
      }  // rounding at the upper edge
      if (x[k] < lo[k]) {
        x[k] += L;
        --image[k];
      }
    }
  }

  Vec3 unwrapped(const Vec3& x, const std::array<int, 3>& image) const {
    Vec3 u = x;
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) u[k] += image[k] * (hi[k] - lo[k]);
    return u;
  }
};

/// The minimum image of coordinate differences of positions that are wrapped into the box, axis by
/// axis and branch-free, for vectorised pair loops: |d| < L, so one shift is exact and equals
/// Box::displacement (half = +inf on an open axis: never shifts). Plain numbers, so a loop can keep
/// a private copy.
struct MinimumImage {
  double half[3], L[3];
  explicit MinimumImage(const Box& box) {
    for (int k = 0; k < 3; ++k) {
      L[k] = box.hi[k] - box.lo[k];
      half[k] = box.periodic[k] ? 0.5 * L[k] : std::numeric_limits<double>::infinity();
    }
  }
  double operator()(double d, int k) const { return d > half[k] ? d - L[k] : (d < -half[k] ? d + L[k] : d); }
};

}  // namespace pfsph::model
