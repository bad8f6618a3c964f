#pragma once
// The signed power ⌊a⌉^α = |a|^α sign(a) (Definition 1 of the paper).
//
// Selection at zero: the paper's sign is set-valued at 0 (sign(0) = [-1, 1]). We take
// sign(0) = 0, the minimum-norm element of that set (the one Filippov solutions use on a
// sliding surface). It keeps every law odd, ω(-z) = -ω(z), makes ω(0) = 0 so the robust
// term φ̄ sign(ω) vanishes at the origin, and makes ⌊0⌉^0 = 0 consistent with ⌊0⌉^α = 0, α > 0.
#include <cmath>

namespace hosm {

/// sign(a) with the selection sign(0) = 0 (and sign(NaN) = 0: callers never pass NaN).
[[nodiscard]] constexpr double sign0(double a) noexcept {
  return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0);
}

/// ⌊a⌉^α for α ≥ 0; α = 0 gives sign0(a) (Definition 1).
[[nodiscard]] inline double sig(double a, double alpha) noexcept {
  if (a == 0.0) return 0.0;
  if (alpha == 0.0) return sign0(a);
  return std::copysign(std::pow(std::fabs(a), alpha), a);
}

}  // namespace hosm
