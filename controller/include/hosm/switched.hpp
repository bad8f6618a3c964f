#pragma once
// The switched laws of Section 4, obtained by changing the homogeneity degree with the state:
//   U(z) = outer(z) if V_switch(z) > level,  inner(z) if V_switch(z) ≤ level.
// - Bounded law with minimum discontinuity (Theorem of §4.1): outer = ω_{−1/r}, inner = ω̄_k,
//   V_switch = V̄_k, level = A from (Condition_Saturation).
// - Fixed-time law (Theorem of §4.2): outer = ω^H_{k1} (k1 > 0), inner = ω̄_{k2} (k2 < 0),
//   V_switch = V_{k2}, level = B; the bound T ≤ T_u + T_f uses E from (eq:a).
// Either law is then made robust with RobustLaw (P = Q = 1 in the paper).
#include <memory>
#include <string>

#include "hosm/law.hpp"

namespace hosm {

struct NestedChain;

class SwitchedLaw final : public Law {
 public:
  SwitchedLaw(std::shared_ptr<const Law> outer, std::shared_ptr<const Law> inner,
              std::shared_ptr<const Lyapunov> switching, double level, std::string label = "switched");

  [[nodiscard]] int order() const noexcept override { return outer_->order(); }
  [[nodiscard]] double control(State z) const noexcept override;
  [[nodiscard]] std::string describe() const override;
  /// 0 while the outer law acts, 1 inside {V_switch ≤ level}.
  [[nodiscard]] int active_branch(State z) const noexcept override;
  /// u, the switching function V and the branch from one pass when V is the inner law's own.
  [[nodiscard]] Evaluation evaluate(State z) const noexcept override;

  [[nodiscard]] const Law& outer() const noexcept { return *outer_; }
  [[nodiscard]] const Law& inner() const noexcept { return *inner_; }
  [[nodiscard]] const Lyapunov& switching() const noexcept { return *switching_; }
  [[nodiscard]] double level() const noexcept { return level_; }

 private:
  std::shared_ptr<const Law> outer_, inner_;
  std::shared_ptr<const Lyapunov> switching_;
  double level_;
  std::string label_;
  bool paired_ = false;  // switching_ is inner_'s own Lyapunov function: V and u in one pass
  // Both laws nested (Hong's or the modified law) and paired: their chains, called directly.
  const NestedChain* near_ = nullptr;
  const NestedChain* far_ = nullptr;
};

}  // namespace hosm
