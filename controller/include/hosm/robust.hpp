#pragma once
// The robust extension of Theorem 4: for the perturbed chain z_r' = φ(t) + γ(t) u with
// |φ| ≤ φ̄ and γ_m ≤ γ ≤ γ_M,  u = P (ω(z) + Q φ̄ sign ω(z)) / γ_m,  P, Q ≥ 1.
#include <memory>
#include <string>

#include "hosm/law.hpp"

namespace hosm {

/// Bounds (H1) on the unknown drift and gain of the perturbed chain.
struct PlantBounds {
  double gamma_m = 1.0;  // 0 < γ_m ≤ γ(t)
  double gamma_M = 1.0;  // γ(t) ≤ γ_M
  double phibar = 0.0;   // |φ(t)| ≤ φ̄
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class RobustLaw final : public Law {
 public:
  /// Throws std::invalid_argument if the bounds are invalid or P < 1 or Q < 1.
  RobustLaw(std::shared_ptr<const Law> nominal, PlantBounds bounds, double P = 1.0, double Q = 1.0);

  [[nodiscard]] int order() const noexcept override { return nominal_->order(); }
  /// Eq. (transf); the product is clamped to ±DBL_MAX so it stays finite.
  [[nodiscard]] double control(State z) const noexcept override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] int active_branch(State z) const noexcept override { return nominal_->active_branch(z); }
  [[nodiscard]] Evaluation evaluate(State z) const noexcept override {
    Evaluation e = nominal_->evaluate(z);
    e.u = from_nominal(e.u);
    return e;
  }

  [[nodiscard]] const Law& nominal() const noexcept { return *nominal_; }
  [[nodiscard]] const PlantBounds& bounds() const noexcept { return bounds_; }
  [[nodiscard]] double P() const noexcept { return P_; }
  [[nodiscard]] double Q() const noexcept { return Q_; }
  /// The robust control computed from an already evaluated nominal value ω.
  [[nodiscard]] double from_nominal(double omega) const noexcept;

 private:
  std::shared_ptr<const Law> nominal_;
  PlantBounds bounds_;
  double P_, Q_;
  double gain_ = 1.0, offset_ = 0.0;  // P/γ_m and P Q φ̄/γ_m: u = sign(ω)(gain |ω| + offset)
};

}  // namespace hosm
