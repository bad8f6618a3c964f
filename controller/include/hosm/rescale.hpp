#pragma once
// Time rescaling by τ > 1 (the remark closing Section 4, after Hong et al. 2005):
//   ω̄(z) = τ^r ω(z_1, z_2/τ, ..., z_r/τ^{r−1}),  V̄(z) = V(z_1, z_2/τ, ..., z_r/τ^{r−1});
// settling times divide by τ.
#include <array>
#include <memory>
#include <string>

#include "hosm/law.hpp"

namespace hosm {

namespace detail {
/// z̄_i = τ^{1−i} z_i with the factors τ^{1−i} precomputed: the state map the rescaled law and
/// the rescaled Lyapunov function share.
class StateRescaling {
 public:
  StateRescaling() = default;
  /// Throws std::invalid_argument if τ is not finite or τ ≤ 0.
  StateRescaling(double tau, int r);
  void apply(State z, double* out) const noexcept {
    for (std::size_t i = 0; i < z.size(); ++i) out[i] = z[i] * factor_[i + 1];
  }
  /// τ^{1−i} for the 0-based entry i (∂z̄_i/∂z_i).
  [[nodiscard]] double factor(std::size_t i) const noexcept { return factor_[i + 1]; }

 private:
  std::array<double, kMaxOrder + 1> factor_{};
};
}  // namespace detail

class TimeRescaledLaw final : public Law {
 public:
  /// Throws std::invalid_argument if τ is not finite or τ ≤ 0 (τ > 1 accelerates).
  TimeRescaledLaw(std::shared_ptr<const Law> base, double tau);
  [[nodiscard]] int order() const noexcept override { return base_->order(); }
  [[nodiscard]] double control(State z) const noexcept override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] int active_branch(State z) const noexcept override;
  /// V as TimeRescaledLyapunov reports it: V(z̄).
  [[nodiscard]] Evaluation evaluate(State z) const noexcept override;
  [[nodiscard]] double tau() const noexcept { return tau_; }
  /// z̄_i = τ^{1−i} z_i.
  void rescale_state(State z, std::span<double> out) const noexcept;

 private:
  std::shared_ptr<const Law> base_;
  double tau_;
  detail::StateRescaling scale_;
  double tau_r_;
};

class TimeRescaledLyapunov final : public Lyapunov {
 public:
  TimeRescaledLyapunov(std::shared_ptr<const Lyapunov> base, double tau);
  [[nodiscard]] int order() const noexcept override { return base_->order(); }
  [[nodiscard]] double value(State z) const noexcept override;
  void gradient(State z, std::span<double> grad) const noexcept override;
  [[nodiscard]] double degree() const noexcept override { return base_->degree(); }

 private:
  std::shared_ptr<const Lyapunov> base_;
  detail::StateRescaling scale_;
};

}  // namespace hosm
