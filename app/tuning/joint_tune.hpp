#pragma once
// Joint tuning of all gains l_1..l_r of Hong's law (Theorem 2) or the modified law (Theorem 3):
// the least peak |ω| on the unit level set {V = 1} (what the actuator must deliver there)
// subject to the sampled level-set certificate C ≥ min_decay (C = −max_{V=1} V̇, Theorem 1) for
// every κ listed, with l_1 fixed. The stage-by-stage search of the library (hosm::tune_gains,
// the induction of Theorem 3's proof) is the other method; `hosm tune --method` picks one.
//
// How (each step decided by a measurement; figures in joint_tune.cpp and the README):
//  1. κ = 0 first. There both laws are the linear law u = −l_r w_r and V = |w|²/2, whose C is an
//     eigenvalue (hosm::linear_decay_constant): the least l_r with C ≥ min_decay is found
//     exactly and cheaply. (Pole placement of the linear law does not give a start: with l_1 = 1
//     the poles at −r give l = (1, 2.5, 5, 10, 25) at r = 5, which this V does not certify; it
//     needs l_5 ≥ 143 for C ≥ 0.05.)
//  2. Continuation in κ from 0 to the target (the most negative κ listed) in equal steps, each
//     started from the previous step's gains; a step that finds no gains is halved (three
//     times at most), and the run stops there, reporting the κ reached.
//  3. At each κ the profile problem: V̇ is affine and non-increasing in l_r (V does not depend
//     on l_r; the term −l_r ∂V/∂W_r |w_r|^{1+q_r} ≤ 0 is the only one with l_r), so the sampled C
//     is non-decreasing in l_r and the least l_r with C ≥ min_decay is found by bisection on
//     log l_r. Subplex (Rowan 1990) minimises the peak |ω| over log l_2..l_{r−1} with l_r at that
//     least value. This removes the steep direction: the feasible set is a narrow curved
//     valley in the log-gains (log l_r must grow like a multiple of log l_{r−1}), on which a
//     simplex in all gains (COBYLA with an exact penalty, the earlier version) stalled.
//  4. The result is re-checked on the dense sample (check_decay's defaults); if the re-check
//     finds V̇ ≥ 0, its worst points join the search sample (cutting planes) and the last step
//     is repeated.
// The level set is sampled by hosm::check_decay (Halton directions over {V = 1}, on every
// sliding surface w_i = 0 and their intersections, local searches from the worst).
//
// Limits (measured): the gains needed grow doubly exponentially with r (each stage must dominate
// L_{i−1} = l_{i−1}^{m_i}). With large gains V̇ near the surfaces is a small difference of large
// terms and is not resolved in binary64: check_decay encloses V̇ at its local maxima by interval
// arithmetic and a check whose enclosures reach 0 counts as failed (at r = 5, κ = −0.146,
// l_5 = 5.4e11 the sampled V̇ = −0.15 lies in [−0.80, 0.49]). So the continuation stops where
// the gains it would need cannot be checked in doubles; gain_max (1e12) is a further bound.
#include <functional>
#include <string>
#include <vector>

#include "hosm/analysis.hpp"

namespace hosm::app {

struct JointTuneOptions {
  NestedKind kind = NestedKind::hong;
  std::vector<double> kappas;   // the certificate must hold for every κ listed (κ ≤ 0)
  double c = 1.0;               // the modified law's c (the κ = 0 start needs c = 1)
  double l1 = 1.0;              // l_1 is fixed: it sets the time scale (see joint_tune.cpp)
  double min_decay = 0.2;       // the margin: C ≥ min_decay on the search sample, for every κ
  /// The C of the exact κ = 0 design (0: min_decay). The least l_r at κ = 0 sits where C
  /// saturates in l_r, and at r = 5 the first step (κ = −1/288) then finds no l_5 ≤ 1e12 with
  /// C ≥ min_decay; a start with C above the margin leaves room for the continuation.
  double start_decay = 0.0;
  double gain_min = 1e-2, gain_max = 1e12;  // bounds on every l_i
  LevelSetOptions search{1500, 2, 60, 200};  // the sampling inside the optimiser
  LevelSetOptions recheck{};    // the dense re-check (check_decay's defaults)
  int kappa_steps = 0;          // steps from κ = 0 to the target; 0: r + 1
  int max_evaluations = 60;     // Subplex evaluations (profile points) per κ step
  int max_rounds = 3;           // re-check rounds (cutting planes) at the target
  double time_budget = 0.0;     // seconds; 0: none. When spent, the run stops with what it has.
  /// Called after each κ step with a line of progress (for stderr).
  std::function<void(const std::string&)> progress;
  /// Start at the target κ from these gains instead of the κ = 0 design and the continuation
  /// (one κ listed): the profile optimisation runs there directly. With stage_weights, every check
  /// uses V_a = Σ a_i W_i^{δ_i} (StageWeightedLyapunov) instead of the paper's V; the peak |ω|
  /// stays measured on the paper's {V = 1}. `hosm tune` fills both from weighted_tune at r ≥ 5,
  /// where the continuation stalls (README, "Tuned gains").
  std::vector<double> start_gains;
  std::vector<double> stage_weights;
};

/// One step of the continuation in κ.
struct KappaStep {
  double kappa = 0.0;
  std::vector<double> gains;
  double C = 0.0;             // min over the κ in force of the sampled C (search sample)
  double peak_control = 0.0;  // max |ω| on {V = 1} (search sample)
  bool feasible = false;
};

struct JointTuneResult {
  bool ok = false;                  // the target κ was reached and every κ passes the dense re-check
  std::vector<double> gains;        // at the last κ reached (the target when ok)
  double kappa_reached = 0.0;       // the most negative κ of the continuation with feasible gains
  double peak_control = 0.0;        // max over κ of max_{V=1} |ω| (re-check sampling)
  std::vector<double> C;            // per κ listed, the search sample's C
  std::vector<double> C_recheck;    // per κ listed, the dense re-check's C
  std::string claim;                // what the re-check can claim (check_decay's words)
  std::vector<KappaStep> path;      // the continuation, step by step
  long samples = 0;                 // level-set points evaluated in all
  long checks = 0;                  // sampled checks run
  int evaluations = 0;              // profile points the optimiser evaluated
  double seconds = 0.0;             // wall time
  std::string message;
};

/// The exact κ = 0 design: the least l_r with linear_decay_constant ≥ min_decay, l_2..l_{r−1}
/// optimised (Subplex on log-gains) for it, l_1 given. Deterministic.
[[nodiscard]] std::vector<double> linear_start(int r, double l1, double min_decay, double gain_max);

/// Joint tuning (deterministic for given options). Throws std::invalid_argument if the options
/// are unusable (no κ, r out of range, a κ out of the law's range or positive, c ≠ 1 for the
/// modified law, bad bounds).
[[nodiscard]] JointTuneResult joint_tune(int r, const JointTuneOptions& opt);

/// The stage-weighted induction (`hosm tune --method weighted`): Theorem 3's induction with a
/// weight a_i per stage in the Lyapunov function, V_a = Σ a_i W_i^{δ_i} (StageWeightedLyapunov),
/// at one κ. Stage i is appended to the certified (i−1)-chain: for each trial weight
/// a_i = a_{i−1}·10^{−k} (k = 0..max_weight_decades) the least l_i with sampled C_i ≥ min_decay
/// is found by bisection (V̇_a is affine and non-increasing in l_i, V_a does not depend on it); the
/// smallest such l_i is kept, then a_2..a_i are polished (Subplex on log a, for the largest C_i).
/// On the surface w_i = 0 the i-chain's V̇_a/V_a^α equals the (i−1)-chain's, so C_i ≤ C_{i−1}: the
/// polish keeps headroom for the stages still to come. Why: with every a_i = 1 the gains that
/// certify κ = −1/(r+1) at r = 5, 6 are beyond what binary64 resolves (README); a small a_i lets
/// l_i stay moderate (measured: r = 4, modified law, κ = −1/6: l_4 = 40 passes with weights, not
/// with unit weights below l_4 ≈ 160).
struct WeightedTuneOptions {
  NestedKind kind = NestedKind::hong;
  double kappa = 0.0;      // the target κ (< 0)
  double c = 1.0;          // the modified law's c
  double l1 = 1.0;         // l_1 (fixed: the time scale)
  double min_decay = 0.05; // C_i ≥ min_decay at every stage i ≥ 2 (search sample)
  double gain_max = 1e12;
  int max_weight_decades = 24;   // trial weights a_i = a_{i−1} 10^{−k}, k = 0..this
  int polish_evaluations = 60;   // Subplex evaluations of the weight polish per stage
  int max_rounds = 3;            // dense re-check rounds (cutting planes) at the last stage
  LevelSetOptions search{4000, 2, 60, 200};  // 1500 (the joint default) failed the re-check at r = 6 (Hong)
  LevelSetOptions recheck{};
  double time_budget = 0.0;      // seconds; 0: none
  std::function<void(const std::string&)> progress;
};

struct WeightedStage {
  int order = 0;
  std::vector<double> gains, stage_weights;
  double C = 0.0;  // sampled C of the order-i chain (search sample)
};

struct WeightedTuneResult {
  bool ok = false;                     // every stage passed and the dense re-check passes
  std::vector<double> gains, stage_weights;
  double C_search = 0.0, C_recheck = 0.0;
  std::string claim;                   // the dense re-check's words
  std::vector<WeightedStage> stages;
  long samples = 0;
  long checks = 0;
  double seconds = 0.0;
  std::string message;
};

/// Deterministic for given options. Throws std::invalid_argument on unusable options.
[[nodiscard]] WeightedTuneResult weighted_tune(int r, const WeightedTuneOptions& opt);

}  // namespace hosm::app
