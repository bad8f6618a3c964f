#pragma once
// A certified settling-time bound for a law, from the Lyapunov analysis, or the reason there is
// none: one place for the rules, used by `hosm certify`, `hosm analyze` and the run summary:
//   hong / hm, κ < 0      Theorem 1 with Theorem 4: T ≤ V(z0)^{1−α} / (C (1−α))
//   bounded (§4.1)        T ≤ T_outer(z0) + T_inner(A): the outer law's V reaches 0 no later
//                         than that, so {V̄_k ≤ A} is entered before; then the inner law
//   fixed-time (§4.2)     T ≤ T_u + T_f when both laws are certified and E > 0
// A law is certified when its V is C¹, V̇ < 0 on its whole unit level set (C > 0), and, for a
// robust law, V̇ under the worst φ, γ stays below the pure chain's (Theorem 4).
//
// Which C a bound uses. The sampled check (hosm::check_decay) gives −max V̇ over the points it
// examined: an upper estimate of the true C, and a bound computed with an overestimated C is
// not a bound. So where the interval check (hosm::prove_decay, rigorous within floating point)
// runs — Hong's or the modified law, V C¹, r ≤ IntervalCheckOptions::max_order — the bound
// uses its rigorous lower bound of C when it proves V̇ < 0, the law is not certified when it
// refutes it, and the sampled C is used, and the reason says so, when it is undecided. Beyond
// max_order the sampled C is used and the reason says that it is sampled evidence.
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hosm/analysis.hpp"
#include "hosm/hong.hpp"
#include "laws/law_spec.hpp"

namespace hosm::app {

/// The analysis of one homogeneous law of the certificate.
struct LawCheck {
  std::string role;         // "law", "outer", "inner", "far", "near"
  std::string description;
  double alpha = 0;         // exponent of the decay V̇ ≤ −C V^α
  double C = 0;             // the C the bound uses: C_lower when the interval check proved, else C_sampled
  double C_sampled = 0;     // −max_{V=1} V̇ over the sampled points (NaN if not finite)
  bool decreasing = false;  // V̇ < 0 at every examined point of {V = 1} (and not refuted)
  /// The interval check: "proved", "refuted", "undecided", or why it was not run.
  std::string interval_check = "not run";
  std::optional<double> C_lower, C_upper;  // its rigorous bounds of the best C (when it ran)
  std::string C_source;     // "interval lower bound" or "sampled"
  std::vector<double> counterexample;  // refuted: a state where V̇ ≥ 0 (rigorously)
  bool C1 = false;          // V continuously differentiable
  std::optional<bool> robust_ok;  // Theorem 4 at the worst φ, γ (robust laws)
};

struct Certificate {
  bool certified = false;
  double bound = 0.0;       // seconds, valid when certified
  std::string reason;       // what the bound rests on, or why there is none
  std::vector<LawCheck> checks;
  std::optional<double> V0, A, E, T_u, T_f, T_inner_from_A;
  /// The same bound from another initial state (the constants are computed once).
  std::function<double(State)> bound_at;
};

/// When the interval check runs, and with what budget.
struct IntervalCheckOptions {
  int max_order = 3;           // run it for r ≤ max_order (r = 4 can take minutes or stay undecided)
  long max_boxes = 2'000'000;  // box enclosures, at most
  double c_rel_tol = 0.05;     // refine until C_lower ≥ (1 − c_rel_tol) C_upper
};

/// Throws std::invalid_argument for a law the library rejects.
[[nodiscard]] Certificate certify_law(const LawSpec& spec, std::span<const double> z0, const LevelSetOptions& opt = {},
                                      const IntervalCheckOptions& interval = {});

/// The interval check of one nested law (Hong's or the modified one) as LawCheck records it:
/// fills interval_check, C_lower, C_upper; returns the report. Throws what prove_decay throws.
struct IntervalVerdict {
  std::string verdict;  // proved / refuted / undecided
  double C_lower = 0, C_upper = 0;
  long boxes = 0;
  std::vector<double> counterexample;
  std::string message;
};
/// stage_weights: the a_i of V_a (StageWeightedLyapunov); empty: the paper's V.
[[nodiscard]] IntervalVerdict interval_check(const NestedLaw& law, const IntervalCheckOptions& opt,
                                             std::span<const double> stage_weights = {});

}  // namespace hosm::app
