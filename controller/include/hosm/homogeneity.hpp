#pragma once
// Weighted homogeneity of the integrator chain (Definitions 3–5 of the paper).
#include <array>
#include <span>

#include "hosm/law.hpp"

namespace hosm {

/// Dilation weights p_i = 1 + (i-1)κ, i = 1..r+1 (p_{r+1} = p_r + κ is the weight of the
/// control; Theorem 2). Stored 1-based: p(1) .. p(r+1).
class Weights {
 public:
  Weights(int r, double kappa);
  [[nodiscard]] int order() const noexcept { return r_; }
  [[nodiscard]] double kappa() const noexcept { return kappa_; }
  /// p_i for 1 ≤ i ≤ r+1.
  [[nodiscard]] double p(int i) const noexcept { return p_[static_cast<std::size_t>(i)]; }
  /// Homogeneity degree of the control u: p_r + κ = 1 + rκ.
  [[nodiscard]] double control_degree() const noexcept { return p(r_ + 1); }

 private:
  int r_;
  double kappa_;
  std::array<double, kMaxOrder + 2> p_{};
};

/// The dilation ζ_ε^p (Definition 3): out_i = ε^{p_i} z_i.
void dilate(const Weights& w, double eps, State z, std::span<double> out) noexcept;

/// The homogeneous norm Γ_{i,c}(z) = (Σ_{j≤i} |z_j|^{c/p_j})^{1/c} (Definition 6), using the
/// first i entries of z; Γ_{i,c}(ζ_ε z) = ε Γ_{i,c}(z).
[[nodiscard]] double homogeneous_norm(const Weights& w, double c, State z, int i) noexcept;

}  // namespace hosm
