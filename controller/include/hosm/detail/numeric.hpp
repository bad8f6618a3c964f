#pragma once
// Small numeric helpers shared by the laws (internal).
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>

namespace hosm::detail {

/// The biased exponent field of x: 0 for zeros and subnormals, 2047 for inf and NaN.
inline std::uint32_t biased_exponent(double x) noexcept {
  return static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(x) >> 52) & 0x7ffu;
}

/// floor(log2|x|) from the exponent bits (x ≠ 0); subnormals report −1023.
inline int exponent_of(double x) noexcept { return static_cast<int>(biased_exponent(x)) - 1023; }

/// x · 2^t for real t without intermediate overflow or needless precision loss (the integer
/// part goes through ldexp); saturates at ±DBL_MAX, underflows gracefully to 0.
inline double scale_pow2(double x, double t) noexcept {
  if (x == 0.0) return 0.0;
  if (std::log2(std::fabs(x)) + t >= 1024.0) return std::copysign(DBL_MAX, x);
  const double n = std::floor(t);
  const double r = std::ldexp(x * std::exp2(t - n), static_cast<int>(n));
  return std::isfinite(r) ? r : std::copysign(DBL_MAX, x);
}

/// ±DBL_MAX for ±inf, x otherwise.
inline double clamp_finite(double x) noexcept { return std::isfinite(x) ? x : std::copysign(DBL_MAX, x); }

}  // namespace hosm::detail
