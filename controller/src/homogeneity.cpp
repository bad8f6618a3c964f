#include "hosm/homogeneity.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hosm {

Weights::Weights(int r, double kappa) : r_(r), kappa_(kappa) {
  if (r < 1 || r > kMaxOrder)
    throw std::invalid_argument("order r must be in [1, " + std::to_string(kMaxOrder) + "], got " + std::to_string(r));
  if (!std::isfinite(kappa)) throw std::invalid_argument("kappa must be finite");
  for (int i = 1; i <= r + 1; ++i) {
    const double p = 1.0 + (i - 1) * kappa;  // Theorem 2
    // κ = −1/r makes p_{r+1} = 0 exactly (a bounded control); keep it exact despite rounding.
    p_[static_cast<std::size_t>(i)] = std::fabs(p) < 1e-14 ? 0.0 : p;
  }
}

void dilate(const Weights& w, double eps, State z, std::span<double> out) noexcept {
  for (int i = 1; i <= w.order(); ++i)
    out[static_cast<std::size_t>(i - 1)] = std::pow(eps, w.p(i)) * z[static_cast<std::size_t>(i - 1)];
}

double homogeneous_norm(const Weights& w, double c, State z, int i) noexcept {
  double s = 0.0;  // Definition 6: Γ_{i,c}(z) = (Σ_{j≤i} |z_j|^{c/p_j})^{1/c}
  for (int j = 1; j <= i; ++j) s += std::pow(std::fabs(z[static_cast<std::size_t>(j - 1)]), c / w.p(j));
  return std::pow(s, 1.0 / c);
}

}  // namespace hosm
