#pragma once
// Small statistics shared by the reports (sweep, compare).
#include <vector>

namespace hosm::app {

/// Spearman rank correlation of x and y (same length): average ranks for ties, +inf ranks
/// last; NaN for fewer than 3 points or a constant sample.
[[nodiscard]] double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace hosm::app
