#pragma once
// One description of a law, shared by the command line (`hosm eval`, `analyze`), the scenario
// files and `hosm compare`, and the factory that builds the controller-library objects from it.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hosm/cascade.hpp"
#include "hosm/controller.hpp"
#include "hosm/law.hpp"
#include "hosm/robust.hpp"
#include "laws/estimator_spec.hpp"
#include "laws/law_kind.hpp"

namespace hosm::app {

/// How the law is turned into samples of u (hosm/controller.hpp).
enum class Discretization {
  explicit_hold,  // u_k = U(z_k), held over the period (the paper's Section 5)
  implicit,       // u_k ∈ U(predicted z_{k+1}(u_k)): the implicit (consistent) discretisation
  integrate,      // the law of order r + 1 commands u̇ (Levant's chattering attenuation)
};
[[nodiscard]] const char* name_of(Discretization d) noexcept;

/// The cascaded PID of a channel (LawKind::cascade_pid): the nominal drive the loader reads from
/// the plant, and the tuning rule (hosm::tune_cascade; its period is the control period).
struct CascadeSpec {
  CascadePlant plant;
  CascadeTuningRule rule;
  double velocity_limit = INFINITY;          // |v_ref| ≤ this (the plant's velocity_limit)
  std::optional<double> position_bandwidth;  // ω_p [rad/s] set by a gain rule (instead of ω_c/separation)
};

struct LawSpec {
  LawKind kind = LawKind::hong;
  int r = 0;
  double kappa = 0.0;              // hong, hm; bounded: the inner k; fixed-time: k2 (near)
  double kappa_far = 0.25;         // fixed-time: k1 (far, > 0)
  std::vector<double> gains;       // l_1..l_r (levant: β_1..β_{r−1}, α; linear/pd: k_1..k_r)
  double c = 1.0;                  // hm (and the inner law of the switched laws when inner = hm)
  // hong, hm: the stage weights a_i of the Lyapunov function the certificate uses,
  // V_a = Σ a_i W_i^{δ_i} (hosm::StageWeightedLyapunov); empty: the paper's V. The law ignores them.
  std::vector<double> stage_weights;
  LawKind inner = LawKind::hm;     // switched laws: hong | hm for ω̄
  std::optional<double> level;     // switched: A or B; computed from the analysis when absent
  // Robust extension (Theorem 4). When `robust` is false the law is the nominal ω.
  bool robust = false;
  PlantBounds bounds{};
  double P = 1.0, Q = 1.0;
  double tau = 1.0;                // time rescaling (1 = none)
  std::string label;               // display name ("HOSM fixed-time", "PD")
  Discretization discretization = Discretization::explicit_hold;
  // implicit: the nominal gain γ̂ of the prediction (default γ_M: a larger γ̂ is the safe side,
  // discrete.hpp) and whether the prediction carries the last periods' discrepancy.
  std::optional<double> gamma_hat;
  bool estimate_disturbance = false;
  // integrate: the law is of order r + 1 (gains has r + 1 entries) and, when robust, needs the
  // bounds of the (r+1)-chain (φ̄ bounds |φ̇ + γ̇ u|): given in `integrated_bounds`.
  std::optional<PlantBounds> integrated_bounds;
  // Feed-forward added to the command by the plant's drive (a MuJoCo channel with a physical
  // drive; plant/physics_spec.hpp): the nominal gravity current, the nominal R i + k_e ω.
  bool feedforward_gravity = false, feedforward_electrical = false;
  std::optional<CascadeSpec> cascade;  // cascade_pid: filled by the scenario loader
  // Output feedback: this law's own estimator (replaces the scenario's sensing.estimator).
  std::optional<EstimatorSpec> estimator;

  [[nodiscard]] const LawTraits& traits() const noexcept { return hosm::app::traits(kind); }
  /// The homogeneity degree of each branch (far, near), for the adaptive sampling period:
  /// hong/hm: κ; bounded: (−1/r, κ); fixed-time: (κ_far, κ); levant: −1/r; linear: 0.
  [[nodiscard]] std::pair<double, double> branch_kappas() const;
  /// κ as an overlay shows it: "-0.25", "0.25 -> -0.25" for a switched law, "0 (linear)".
  [[nodiscard]] std::string kappa_text() const;
};

/// What the factory built: the law to run and, where the law has one, its Lyapunov function.
struct BuiltLaw {
  std::shared_ptr<const Law> law;          // the law to apply (robust-wrapped when asked);
                                           // for `integrate`, the law of order r + 1
  std::shared_ptr<const Law> nominal;      // ω before the robust wrapping
  std::shared_ptr<const Lyapunov> lyapunov;  // may be null (and is for `integrate`)
  std::string description;
  int order = 0;                           // r of the chain the controller acts on
  std::optional<double> level;             // the switching level used (switched laws)
  Discretization discretization = Discretization::explicit_hold;
  double gamma_hat = 1.0;                  // implicit: γ̂
  bool estimate_disturbance = false;
  std::shared_ptr<const CascadePid> cascade;  // cascade_pid (then law, nominal and lyapunov are null)
  std::string tuning;                          // cascade_pid: the rule and its numbers
  /// The per-run controller at control period h (fresh state). Throws std::invalid_argument
  /// ("discretization: ...") when the discretisation does not fit the period.
  [[nodiscard]] std::unique_ptr<Controller> make_controller(double h) const;
  /// The memoryless law sampled at each update (what a chain or a callback records V and the
  /// branch of), null for `integrate`.
  [[nodiscard]] const Law* sampled_law() const noexcept {
    return discretization == Discretization::integrate ? nullptr : law.get();
  }
  /// The controller's own description (the law's, or the cascade's configuration).
  [[nodiscard]] std::string describe() const { return description; }
};

/// Builds the law; throws std::invalid_argument with a message "key: why" naming the key
/// (kappa, gains, c, level, ...) on bad input.
[[nodiscard]] BuiltLaw build_law(const LawSpec& spec);

}  // namespace hosm::app
