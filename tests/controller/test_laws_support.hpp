#pragma once
// Generators shared by the controller property tests.
#include <rapidcheck.h>

#include <cmath>
#include <vector>

namespace hosm::testing {

/// A real in [lo, hi] (rapidcheck has no built-in double range).
inline rc::Gen<double> uniform(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange<int>(0, 1000001), [lo, hi](int k) { return lo + (hi - lo) * (k / 1e6); });
}

/// A nonzero real of either sign with magnitude 10^[lo, hi].
inline rc::Gen<double> signed_magnitude(double lo, double hi) {
  return rc::gen::apply([](double e, bool neg) { return (neg ? -1.0 : 1.0) * std::pow(10.0, e); }, uniform(lo, hi),
                        rc::gen::arbitrary<bool>());
}

inline rc::Gen<std::vector<double>> state(int r, double lo = -2.0, double hi = 2.0) {
  return rc::gen::container<std::vector<double>>(static_cast<std::size_t>(r), signed_magnitude(lo, hi));
}

inline rc::Gen<std::vector<double>> gains(int r) {
  return rc::gen::container<std::vector<double>>(static_cast<std::size_t>(r), uniform(0.5, 20.0));
}

/// |a − b| ≤ tol · max(|a|, |b|, floor).
inline bool close(double a, double b, double tol, double floor = 1e-300) {
  return std::fabs(a - b) <= tol * std::max({std::fabs(a), std::fabs(b), floor});
}

}  // namespace hosm::testing
