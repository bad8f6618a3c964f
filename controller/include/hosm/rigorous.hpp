#pragma once
// A proof, by interval arithmetic, that V̇ < 0 on the whole unit level set of Hong's law
// (Theorem 2, V^H) or the modified law (Theorem 3, V̄), and a rigorous lower bound of the decay
// constant C of Theorem 1 (V̇ ≤ −C V^α) — rigorous within floating point: every rounding is
// enclosed (interval.hpp says what is assumed of the arithmetic and of libm's pow).
//
// Reduction to a compact set of boxes. V is homogeneous of degree deg V and the closed-loop
// field of degree κ for the dilation ζ_ε, so V̇(ζ_ε z) = ε^{deg V + κ} V̇(z) and −V̇/V^α
// (α = (deg V + κ)/deg V) is of degree 0. Every ray {ζ_ε z, ε > 0}, z ≠ 0, crosses the boundary
// of the homogeneous cube Q = {max_i |z_i|^{1/p_i} = 1} exactly once (all p_i > 0), so
//   V̇ < 0 on {V = 1}  ⇔  V̇ < 0 on ∂Q,   and   C = min_{V=1} (−V̇) = min_{∂Q} (−V̇/V^α).
// ∂Q is the union of the 2r faces {z_k = ±1, |z_j| ≤ 1 (j ≠ k)}, boxes in z. Both laws are odd
// and V even, so V̇(−z) = V̇(z): the faces z_k = +1 suffice.
//
// Enclosure of V̇ over a box, exploiting the nested structure (see rigorous.cpp):
//  - each w_i, v_i and B_i = ⌊v_{i−1}⌉^{m_i} is a monotone function of one new coordinate and of
//    the previous stage (w_i = ⌊z_i⌉^{m_i} − B_i with z_i independent of B_i), so their
//    intervals are exact ranges (up to rounding), with no dependency overestimation;
//  - W_i(z_i, v_{i−1}) is convex in z_i and quasi-convex in v_{i−1} with minimum 0 on z_i = v_{i−1}:
//    its range over a product of intervals comes from the four corners;
//  - the chain rule is written through B_i, with ∂W_i/∂B_i = −(z_i − v_{i−1}) and
//    B_{i+1} = −l_i^{m_{i+1}} ⌊w_i⌉^{q_i m_{i+1}}, so the factors |w_i|^{q_i m_{i+1} − 1} and
//    |z_1|^{m_1 q_1 m_2 − 1} that appear have exponents ≥ 0 (exactly 0 where the algebra makes
//    B linear: every stage of the modified law, stage 2 of both); the naive chain through v_i
//    (the library's NestedChain::gradient) multiplies an infinite ∂w_1/∂z_1 = m_1|z_1|^{m_1−1}
//    (Hong, m_1 < 1) by a vanishing factor at z_1 = 0, which an interval cannot resolve;
//  - ∂V/∂z_r · ω = D_r w_r · (−l_r ⌊w_r⌉^{q_r}) = −l_r D_r |w_r|^{1+q_r} (D_r = ∂V/∂W_r), one
//    monotone, non-positive term: no cancellation, and at κ = −1/r (q_r = 0, ω discontinuous on
//    w_r = 0) it is continuous, so V̇ is single-valued on the Filippov set-valued field there;
//  - exponents are exact rationals of κ and c (so 1 is 1, not 1 ± ulp, and |x|^0 = 1 exactly).
// Adaptive subdivision (best first: the box with the least lower bound of −V̇/V^α is split at
// its widest coordinate) until every box has V̇ < 0 and the lower bound of C is within a
// relative tolerance of an upper bound measured at box centres, or the box budget runs out.
// The functions allocate; they are not for the control loop.
#include <span>
#include <string>
#include <vector>

#include "hosm/analysis.hpp"
#include "hosm/hong.hpp"
#include "hosm/interval.hpp"

namespace hosm {

/// A nested law (Hong's or the modified one) with its exponents given exactly: κ and c as
/// rationals, the gains as the doubles they are.
struct ExactNestedLaw {
  NestedKind kind = NestedKind::hong;
  int r = 0;
  Rational kappa;
  Rational c{1, 1};  // the modified law's c
  std::vector<double> gains;
  /// The stage weights a_1..a_r of V_a = Σ a_i W_i^{δ_i} (StageWeightedLyapunov, hong.hpp);
  /// empty: the paper's V, every a_i = 1.
  std::vector<double> stage_weights;
};

/// The exact form of a constructed law: κ (and c) recovered as the rational with the smallest
/// denominator ≤ 10000 within 1e-12 (so −1/3 typed as a double is −1/3); throws
/// std::invalid_argument (naming "kappa" or "c") if there is none.
[[nodiscard]] ExactNestedLaw exact_law(const HongLaw& law);
[[nodiscard]] ExactNestedLaw exact_law(const HongModifiedLaw& law);

/// V, V̇ (pure chain, ż_i = z_{i+1}, ż_r = ω) and ∇V enclosed over boxes of states.
class IntervalChain {
 public:
  /// Throws std::invalid_argument (naming the parameter) if r ∉ [1, kMaxOrder], κ is out of
  /// the law's range, c < 1, the gains or stage weights are not positive and finite, some p_i ≤ 0 (i ≤ r), or
  /// V is not C¹ (an exponent of ∇V is negative: Hong's law with κ > 0).
  explicit IntervalChain(const ExactNestedLaw& law);

  struct Enclosure {
    Interval V;
    Interval vdot;
  };
  /// Encloses V and V̇ over the box (box.size() == order()).
  [[nodiscard]] Enclosure enclose(std::span<const Interval> box) const noexcept;
  /// Encloses ∇V over the box into grad (size order()).
  void gradient(std::span<const Interval> box, std::span<Interval> grad) const noexcept;

  [[nodiscard]] int order() const noexcept { return r_; }
  /// α = (deg V + κ)/deg V, exactly.
  [[nodiscard]] Rational alpha() const noexcept { return alpha_; }
  [[nodiscard]] const Exponent& alpha_exponent() const noexcept { return alpha_e_; }

 private:
  struct Stage {
    Exponent m, mp1, mm1;  // m_i, m_i + 1, m_i − 1 (i ≥ 2)
    Exponent f;            // |v_i| = l_i |x_i|^{f_i}: f_1 = m_1 q_1 (x_1 = z_1), f_i = q_i (x_i = w_i)
    Exponent e, em1;       // B_{i+1} = −L_i ⌊x_i⌉^{e_i}: e_1 = m_1 q_1 m_2, e_i = q_i m_{i+1}; e_i − 1
    Exponent delta, dm1;   // δ_i, δ_i − 1
    Interval l, L;         // l_i, L_i = l_i^{m_{i+1}}
    Interval a = 1.0;      // the stage weight a_i of V_a (1 for the paper's V)
    bool a_one = true;     // a_i = 1: no product taken (the paper's V, enclosed as before)
    Interval m_val, e_val, delta_val, inv_mp1;
    bool delta_one = false;
  };
  struct Forward;
  void forward(std::span<const Interval> box, Forward& f) const noexcept;
  [[nodiscard]] Interval stage_W(int i, Interval z, Interval v) const noexcept;

  int r_ = 0;
  std::vector<Stage> st_;  // 1-based (st_[0] unused)
  Exponent u_exp_;         // 1 + q_r: ∂V/∂z_r ω = −l_r D_r |w_r|^{1+q_r}
  Rational alpha_;
  Exponent alpha_e_;
};

struct ProofOptions {
  long max_boxes = 2'000'000;  // box enclosures evaluated, at most (centres not counted)
  /// Stop refining once the lower bound of C is within this fraction of the upper bound
  /// found at box centres (1 = stop as soon as V̇ < 0 is proved on every box).
  double c_rel_tol = 0.1;
};

enum class ProofVerdict { proved, refuted, undecided };

struct ProofReport {
  ProofVerdict verdict = ProofVerdict::undecided;
  long boxes = 0;              // box enclosures evaluated
  long points = 0;             // box centres evaluated
  long leaves = 0;             // boxes in the final cover
  double C_lower = 0.0;        // proved: V̇ ≤ −C_lower V^α everywhere (rigorous)
  double C_upper = 0.0;        // min of −V̇/V^α over the centres (a rigorous upper bound of the best C)
  std::vector<double> C_upper_point;   // the centre where that minimum was found
  Rational alpha;              // the exponent of the decay
  std::vector<double> counterexample;  // refuted: a state on ∂Q where V̇ ≥ 0 (rigorously)
  Interval vdot_at_counterexample;
  double min_width = 0.0;      // the narrowest box side examined
  std::string message;
};

/// Proves (or refutes) V̇ < 0 on the unit level set and bounds C from below. Deterministic.
/// Throws what IntervalChain's constructor throws.
[[nodiscard]] ProofReport prove_decay(const ExactNestedLaw& law, const ProofOptions& opt = {});

[[nodiscard]] const char* to_string(ProofVerdict v) noexcept;

}  // namespace hosm
