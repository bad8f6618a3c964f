#pragma once
// summary.json of `hosm run`: what was run, what was measured, and — side by side — what the
// paper claims for that law and whether the measurement agrees.
//
// Claims (derived from the law, P = Q = 1 in the paper):
//   every robust law          finite-time convergence (κ ≤ 0), asymptotic for κ > 0
//   hong/hm with κ = −1/r     |u| = P (l_r + Q φ̄)/γ_m at every update with ω ≠ 0   (§4, eq. toto0)
//   hong/hm with −1/r < κ < 0 |u| → P Q φ̄/γ_m as z → 0 (the minimal discontinuity, Remark after Thm 4)
//   bounded (§4.1)            |u| ≤ M_min + l_r/γ_m everywhere, |u| → M_min = φ̄/γ_m near the origin
//   fixed-time (§4.2)         T ≤ T_u + T_f (from the analysis), and Figure 6: T ≤ 8.5 s
// "Near the end" is the window t ≥ late_fraction·duration.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "laws/law_spec.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain.hpp"

namespace hosm::app {

/// The §4.2 bound T_u + T_f computed with the analysis (decay constants on the unit level
/// sets, the level E), or the reason it is unavailable.
struct FixedTimeEstimate {
  bool available = false;
  std::string reason;  // when not available, or a caveat when it is
  double T_u = 0, T_f = 0, E = 0, B = 0, C1 = 0, C2 = 0;
  [[nodiscard]] double total() const { return T_u + T_f; }
};

/// For a fixed-time LawSpec; samples = level-set points per check (the analysis default is 20000).
[[nodiscard]] FixedTimeEstimate estimate_fixed_time_bound(const LawSpec& spec, int samples = 20000);

/// Paper time bound for Figure 6 (the paper: "the convergence time will not exceed 8.5 sec").
inline constexpr double kPaperFixedTimeBound = 8.5;

/// The claims of the paper for this law with the run's measurements (a JSON array of
/// {claim, source, expected, measured, holds}).
[[nodiscard]] nlohmann::json paper_claims(const ChainScenario& sc, const ChainRunResult& res,
                                          const std::optional<FixedTimeEstimate>& ft);

/// The scenario's own `expect:` checks (JSON array, same shape as the claims).
[[nodiscard]] nlohmann::json expectation_checks(const ChainScenario& sc, const ChainRunResult& res);

/// The whole summary.json document.
[[nodiscard]] nlohmann::json run_summary(const ChainScenario& sc, const BuiltLaw& law, const ChainRunResult& res,
                                         const std::optional<FixedTimeEstimate>& ft);

/// Writes JSON (2-space indent) atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

/// A finite number, or null.
[[nodiscard]] nlohmann::json json_or_null(double x);

}  // namespace hosm::app
