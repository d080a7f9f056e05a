// Weighting function W of the paper's eq. (1) and (4): the quintic spline ("fourth-order" kernel)
// with compact support h (model.md §2). Units: W in 1/h^3, W' = dW/dr in 1/h^4.
//
//   W(r) = alpha [ (3-3q)^5 - 6 (2-3q)^5 + 15 (1-3q)^5 ],  q = r/h, each bracket only while positive
//   alpha = 9/(40 pi h^3)   exact normalisation (integral of W over space = 1)          [default]
//   alpha = 81/(359 pi h^3) the constant quoted in the model's lineage (0.28 % too large) [literature]
//
// W vanishes for r >= h; pairs interact only for r < h (see Box::displacement and docs/model.md).
#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pfsph::model {

enum class KernelConstant { exact, literature };

inline KernelConstant parse_kernel_constant(const std::string& s) {
  if (s == "exact") return KernelConstant::exact;
  if (s == "literature") return KernelConstant::literature;
  throw std::invalid_argument("unknown kernel constant '" + s + "' (expected 'exact' or 'literature')");
}
inline const char* to_string(KernelConstant k) { return k == KernelConstant::exact ? "exact" : "literature"; }

class QuinticKernel {
 public:
  explicit QuinticKernel(KernelConstant c = KernelConstant::exact, double h = 1.0)
      : h_(h),
        inv_h_(1.0 / h),
        alpha_((c == KernelConstant::exact ? 9.0 / (40.0 * std::numbers::pi) : 81.0 / (359.0 * std::numbers::pi)) /
               (h * h * h)) {}

  double h() const { return h_; }
  double alpha() const { return alpha_; }

  /// W(r), eq. (4). Zero for r >= h. Written without branches (each bracket clamped at 0, which
  /// adds or subtracts an exact 0.0), so that a loop over pairs vectorises; the values are the same
  /// bit for bit as the bracket-by-bracket form.
  double W(double r) const {
    const double q = r * inv_h_;
    const double a = pos(3.0 - 3.0 * q), b = pos(2.0 - 3.0 * q), c = pos(1.0 - 3.0 * q);
    return alpha_ * (pow5(a) - 6.0 * pow5(b) + 15.0 * pow5(c));
  }

  /// dW/dr (<= 0), the gradient magnitude in eq. (1) and (2). Zero for r >= h and at r = 0.
  double dW(double r) const {
    const double q = r * inv_h_;
    const double a = pos(3.0 - 3.0 * q), b = pos(2.0 - 3.0 * q), c = pos(1.0 - 3.0 * q);
    return -15.0 * alpha_ * inv_h_ * (pow4(a) - 6.0 * pow4(b) + 15.0 * pow4(c));  // d/dr x^5 = -15/h x^4
  }

  /// d2W/dr2, used by tests (continuity at the spline joints) and by the stability estimate.
  double d2W(double r) const {
    const double q = r * inv_h_;
    if (q >= 1.0) return 0.0;
    const double a = 3.0 - 3.0 * q, b = 2.0 - 3.0 * q, c = 1.0 - 3.0 * q;
    double s = a * a * a;
    if (b > 0.0) s -= 6.0 * b * b * b;
    if (c > 0.0) s += 15.0 * c * c * c;
    return 180.0 * alpha_ * inv_h_ * inv_h_ * s;
  }

 private:
  static double pow4(double x) {
    const double x2 = x * x;
    return x2 * x2;
  }
  static double pow5(double x) { return pow4(x) * x; }
  static double pos(double x) { return x > 0.0 ? x : 0.0; }
  double h_, inv_h_, alpha_;
};

}  // namespace pfsph::model
