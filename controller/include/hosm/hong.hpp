#pragma once
// Hong's homogeneous law ω^H_κ (Theorem 2) and its Lyapunov function V^H = Σ W_i (the remark
// after Theorem 2), and the modified law ω^HM_κ (Theorem 3) with V̄ = Σ W_i^{(c+1)/(c+p_i)}.
//
// Both laws are instances of one nested construction, evaluated stage by stage:
//   v_0 = 0,  w_i = ⌊z_i⌉^{m_i} − ⌊v_{i−1}⌉^{m_i},  v_i = −l_i ⌊w_i⌉^{q_i},  u = v_r,
//   W_i = ∫_{v_{i−1}}^{z_i} (⌊s⌉^{m_i} − ⌊v_{i−1}⌉^{m_i}) ds,   V = Σ W_i^{δ_i},
// with, for Hong,  m_i = β_{i−1}, q_i = (p_i+κ)/(p_i β_{i−1}), δ_i = 1, and for the modified
// law  m_i = c/p_i, q_i = (p_i+κ)/c, δ_i = (c+1)/(c+p_i).
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "hosm/homogeneity.hpp"
#include "hosm/law.hpp"

namespace hosm {

/// x ↦ coef·x^e for x > 0, as one pass of a nested law takes it. The exponents the laws produce
/// are often 0, 1, 2, 3 or multiples of 1/4 below 1 (every B_i of the modified law is linear
/// in t_{i−1}, since q_{i−1} m_i = 1; κ = −1/4 and −1/6 give square roots): those are taken
/// with multiplications and sqrt, to an ulp or two and about three times faster than the general
/// exp2(log2 coef + e log2 x), which serves the rest.
struct ChainPower {
  enum class Kind : std::uint8_t { one, linear, square, cube, root2, linear_root2, root4, root2_root4, general };
  Kind kind = Kind::general;
  double e = 0.0;          // the exponent
  double coef = 1.0;       // the constant factor
  double log2_coef = 0.0;  // log2 coef, for the general kind
  /// Classifies e; an exponent within 1e-14 of a special value is that value (the laws' exponents
  /// are rationals computed in floating point, a few ulp off).
  [[nodiscard]] static ChainPower of(double e, double coef, double log2_coef);
  /// coef·x^e for x > 0; lx = log2 x, computed on first need (have_lx), so that two general
  /// powers of one x share one log2.
  [[nodiscard]] double operator()(double x, double& lx, bool& have_lx) const noexcept {
    // The two kinds every pass takes are inline; the rest share one out-of-line copy, which
    // keeps the unrolled passes small (they run between physics steps, with cold caches).
    if (kind == Kind::general) {
      if (!have_lx) {
        lx = std::log2(x);
        have_lx = true;
      }
      return std::exp2(log2_coef + e * lx);
    }
    if (kind == Kind::linear) return coef * x;
    return special(x);
  }
  /// coef·x^e for the kinds other than general and linear.
  [[nodiscard]] double special(double x) const noexcept;
};

/// The exponents and gains of one nested law, shared by Hong's and the modified law.
struct NestedChain {
  int r = 0;
  Weights weights{1, 0.0};
  std::array<double, kMaxOrder + 1> l{};      // l_1..l_r (index 1-based)
  std::array<double, kMaxOrder + 1> m{};      // inner power of stage i
  std::array<double, kMaxOrder + 1> q{};      // outer power of stage i
  std::array<double, kMaxOrder + 1> delta{};  // power of W_i in V
  double degree_u = 0.0;                      // homogeneity degree of u (= p_{r+1})
  double degree_v = 0.0;                      // homogeneity degree of V
  double alpha = 0.0;                         // exponent of the decay V̇ ≤ −C V^α (Theorems 2 and 3)
  // Fast-path data (precomputed at construction, see nested.cpp).
  std::array<double, kMaxOrder + 1> log2_l{};  // log2 l_i
  // The powers one pass takes, each coef·x^e for x > 0 (t_1 = |z_1|, t_i = |w_i| for i ≥ 2):
  std::array<ChainPower, kMaxOrder + 1> pow_z{};  // |z_i|^{m_i}
  std::array<ChainPower, kMaxOrder + 1> pow_v{};  // |v_i| = l_i t_i^{vq_i} (vq_1 = m_1 q_1, vq_i = q_i)
  std::array<ChainPower, kMaxOrder + 1> pow_b{};  // |B_i| = |v_{i−1}|^{m_i} = l_{i−1}^{m_i} t_{i−1}^{vq_{i−1} m_i}
  std::array<double, kMaxOrder + 1> inv_p{};
  std::array<double, kMaxOrder + 1> inv_n{};  // 1/(m_i + 1)
  static constexpr int kSeriesTerms = 40;     // W_i near z_i = v_{i−1}: the series of nested.cpp
  std::array<std::array<double, kSeriesTerms>, kMaxOrder + 1> w_coef{};  // C(m_i+1, k)/(m_i+1), k ≥ 2
  static constexpr int kFixedSeriesTerms = 16;  // c_2..c_17: one fixed polynomial when that is enough
  std::array<bool, kMaxOrder + 1> w_fixed{};     // stage i: c_2..c_17 reach 2^-56 for every |x| < 0.1
  bool linear = false;  // κ = 0: every power is 1 and the law is exactly linear
  std::array<std::uint32_t, kMaxOrder + 1> exp_lo{}, exp_span{};  // fast range test per z_i
  int safe_log2 = 0;
  double log2_size_bound = 0.0;  // V ≤ 2^{log2_size_bound} N^{deg V}, N = max_i |z_i|^{1/p_i} (finalize())  // |log2 of the homogeneous size| below which no intermediate overflows

  /// u = v_r (fast, no allocation, finite for every finite z).
  [[nodiscard]] double control(State z) const noexcept;
  /// V(z) (finite for every finite z).
  [[nodiscard]] double lyapunov(State z) const noexcept { return evaluate(z, nullptr); }
  /// V(z), and u = v_r into *u when u is not null, from one pass through the stages; stops
  /// early (returning a lower bound of V, *u unset) once the partial sum exceeds stop_above.
  [[nodiscard]] double evaluate(State z, double* u, double stop_above = INFINITY) const noexcept;
  /// ∇V(z) by a reverse pass through the stages (exact derivatives; ±inf where V is not C¹).
  /// With stage weights a (size r, see StageWeightedLyapunov), ∇V_a instead; empty: the paper's V.
  void gradient(State z, std::span<double> grad, std::span<const double> a = {}) const noexcept;
  /// V_a(z) = Σ a_i W_i^{δ_i} (StageWeightedLyapunov). Evaluated at the normalised point
  /// ζ_{1/ρ} z, ρ = max_i |z_i|^{1/p_i}, and scaled back by ρ^{deg V}: finite for moderate gains at
  /// every finite z. Not on the hot path (it is the analysis's certificate, not the law's V).
  [[nodiscard]] double lyapunov_weighted(State z, std::span<const double> a) const noexcept;
  /// V(z), and u into *u when u is not null, computed on the base-2 logarithms of the
  /// magnitudes: no intermediate can overflow for any finite gains and state (u and V beyond
  /// the largest double are clamped to ±DBL_MAX). The path control() and evaluate() take when
  /// the fast one is not finite (gains so large that even the unit state overflows); slower.
  [[nodiscard]] double evaluate_wide(State z, double* u) const noexcept;

  void finalize();  // fills the fast-path data; called by the law constructors

 private:
  template <bool kWithV, int R>
  [[nodiscard]] double pass(const double* z, double* u, double stop_above) const noexcept;
  template <int R>
  [[nodiscard]] double control_r(const double* z) const noexcept;
  template <int R>
  [[nodiscard]] double evaluate_r(const double* z, double* u, double stop_above) const noexcept;
  [[nodiscard]] double control_scaled(const double* z) const noexcept;
  [[nodiscard]] double evaluate_scaled(const double* z, double* u, double stop_above) const noexcept;
  template <int R>
  [[nodiscard]] bool in_safe_range(const double* z) const noexcept;
  template <int R>
  [[nodiscard]] bool surely_at_most(const double* z, double level) const noexcept;
  [[nodiscard]] int size_log2(const double* z, bool& all_zero) const noexcept;
};

/// What Hong's law and the modified law share: the law, its Lyapunov function and their
/// one-pass evaluation all come from one NestedChain; each law only fills in its exponents.
class NestedLaw : public Law, public Lyapunov {
 public:
  [[nodiscard]] int order() const noexcept override { return chain_.r; }
  [[nodiscard]] const NestedChain* nested_chain() const noexcept override { return &chain_; }
  [[nodiscard]] double control(State z) const noexcept override { return chain_.control(z); }
  [[nodiscard]] double value(State z) const noexcept override { return chain_.lyapunov(z); }
  [[nodiscard]] double value_with_control(State z, double* u, double stop_above = INFINITY) const noexcept override {
    return chain_.evaluate(z, u, stop_above);
  }
  [[nodiscard]] const Law* paired_law() const noexcept override { return this; }
  [[nodiscard]] Evaluation evaluate(State z) const noexcept override {
    Evaluation e;
    e.V = chain_.evaluate(z, &e.u);
    return e;
  }
  void gradient(State z, std::span<double> g) const noexcept override { chain_.gradient(z, g); }
  /// deg V: 2 + κ for V^H (Theorem 2), c + 1 for V̄ (Theorem 3).
  [[nodiscard]] double degree() const noexcept override { return chain_.degree_v; }

  [[nodiscard]] double kappa() const noexcept { return chain_.weights.kappa(); }
  [[nodiscard]] const Weights& weights() const noexcept { return chain_.weights; }
  [[nodiscard]] double gain(int i) const noexcept { return chain_.l[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const NestedChain& chain() const noexcept { return chain_; }
  /// Exponent α of the decay V̇ ≤ −C V^α: (2 + 2κ)/(2 + κ) for Hong's law (Theorem 2),
  /// (c + 1 + κ)/(c + 1) for the modified law (Theorem 3).
  [[nodiscard]] double decay_exponent() const noexcept { return chain_.alpha; }

 protected:
  NestedLaw() = default;
  NestedChain chain_;
};

/// V_a = Σ a_i W_i^{δ_i}, a_i > 0: the Lyapunov function of a nested law with a weight per
/// stage (a_i = 1 is the paper's V). Each W_i^{δ_i} is homogeneous of degree deg V, so V_a is
/// homogeneous of that degree, positive definite and C¹ wherever V is, and Theorem 1 applies to
/// it as to V: V̇_a ≤ −C V_a^α on {V_a = 1} bounds the settling time the same way. Theorem 4's
/// geometric condition is the same too (∂V_a/∂z_r = a_r ∂W_r^{δ_r}/∂z_r). The weights change
/// the certificate, never the law. Why they are there: with every a_i = 1, stage i's gain must
/// dominate the previous one's to the power m_i on the whole level set, and at r = 5, 6 the
/// gains that would certify κ = −1/(r+1) are beyond what binary64 resolves; a small weight on
/// the last stage lets a much smaller l_{r−1} and l_r pass (README, "Tuned gains").
/// Throws std::invalid_argument (naming "stage_weights") unless a has r entries, each positive
/// and finite: the one check of stage weights (StageWeightedLyapunov, the interval check).
void require_stage_weights(std::span<const double> a, int r);

class StageWeightedLyapunov final : public Lyapunov {
 public:
  /// Throws std::invalid_argument (naming "stage_weights") unless a has the law's order and every
  /// a_i is positive and finite. The law must outlive this object.
  StageWeightedLyapunov(const NestedLaw& law, std::span<const double> a);
  [[nodiscard]] int order() const noexcept override { return law_.order(); }
  [[nodiscard]] double value(State z) const noexcept override;
  [[nodiscard]] const Law* paired_law() const noexcept override { return &law_; }
  void gradient(State z, std::span<double> g) const noexcept override;
  [[nodiscard]] double degree() const noexcept override { return law_.degree(); }
  [[nodiscard]] const NestedLaw& law() const noexcept { return law_; }
  [[nodiscard]] std::span<const double> stage_weights() const noexcept {
    return {a_.data(), static_cast<std::size_t>(law_.order())};
  }

 private:
  const NestedLaw& law_;
  std::array<double, kMaxOrder> a_{};
};

/// Hong's law ω^H_κ, κ ∈ [−1/r, 1/r] (Theorem 2), with β_0 = p_2, (β_i + 1) p_{i+1} = β_0 + 1.
class HongLaw final : public NestedLaw {
 public:
  /// Throws std::invalid_argument (naming the parameter) if r ∉ [1, kMaxOrder],
  /// κ ∉ [−1/r, 1/r], gains.size() != r or a gain is not positive and finite.
  HongLaw(int r, double kappa, std::span<const double> gains);

  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double beta(int i) const noexcept { return chain_.m[static_cast<std::size_t>(i + 1)]; }
};

/// The modified law ω^HM_κ, κ ∈ [−1/r, 0], c ≥ max p_i (Theorem 3).
class HongModifiedLaw final : public NestedLaw {
 public:
  /// Throws std::invalid_argument if κ ∉ [−1/r, 0], c < max p_i (= 1), or the gains are wrong.
  HongModifiedLaw(int r, double kappa, std::span<const double> gains, double c);

  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double c() const noexcept { return c_; }

 private:
  double c_;
};

}  // namespace hosm
