#pragma once
// `hosm compare` and `hosm check`: several laws on the same N draws of a MuJoCo plant.
//
// A compare scenario is a MuJoCo scenario (scenario/mujoco_scenario.hpp) with, instead of (or
// besides) `law:`, a list of laws, and optionally a `compare:` and an `expect:` section:
//
//   laws:
//     - {type: fixed-time, kappa_far: 1/4, kappa: -1/4, gains: [1, 2], tau: 4, label: HOSM fixed-time}
//     - {type: hong, kappa: -1/4, gains: [1, 2], tau: 4, label: HOSM Hong}
//     - {type: pd, rule: same_peak_u, against: HOSM Hong, label: PD}        # gains from a rule
//     - {type: pd, gains: [6, 0.5], robust: false, label: PD hand-tuned}     # or given
//   compare: {draws: 20, band: 0.02, steady_window: 0.2}
//   expect:                                # `hosm check`: every draw of every law must meet these
//     draws: 8
//     settling_time_max: 3.0               # to |s| < sim.threshold; a run that never settles violates it
//     steady_error_max: 1e-3               # max |s| over the last steady_window of the run
//     per_law:                             # a law listed here uses ONLY its own expectations
//       PD: {steady_error_min: 5e-3, band_time_max: 1.5}
//
// Quantities for expectations (each with _min and/or _max): settling_time, band_time,
// steady_error, peak_abs_u, tv_u_per_s; and `converged: true|false`.
//
// Baseline rules (the gains of a `rule:` entry, type pd or linear, never robust):
//   u = −Σ k_i z_i with k_i = C(r, i−1) λ^{r−i+1} / b̂: every closed-loop pole of the nominal
//   chain s^(r) = b̂ u at −λ, b̂ the nominal plant's mean input gain (midpoint of its γ range).
//   λ is found by bisection (in log λ) on the nominal plant so that
//     same_peak_u            peak |u| of the baseline = peak |u| of the `against` law
//     same_nominal_settling  time to |s| < compare.band = that of the `against` law
//   `against` defaults to the first law that is not pd/linear and has no rule.
//
// Draw i of the plant uses the seed draw_seed(seed, i) only, and every law runs on the same
// draws, so results do not depend on the number of threads nor on which laws are listed.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "laws/law_spec.hpp"
#include "scenario/mujoco_scenario.hpp"
#include "scenario/yaml_util.hpp"
#include "sim/mujoco_plant.hpp"
#include "sim/mujoco_run.hpp"
#include "sim/trajectory.hpp"

namespace hosm::app {

/// Bounds on the measured quantities of every draw of a law (absent = not checked).
struct Expectation {
  std::optional<double> settling_time_min, settling_time_max;
  std::optional<double> band_time_min, band_time_max;
  std::optional<double> steady_error_min, steady_error_max;
  std::optional<double> peak_abs_u_min, peak_abs_u_max;
  std::optional<double> tv_u_per_s_min, tv_u_per_s_max;
  std::optional<bool> converged;
  std::string where;  // "file:line: key 'expect...'"
  [[nodiscard]] bool empty() const;
};

struct ExpectSpec {
  int draws = 10;
  Expectation all;                                          // laws not listed in per_law
  std::vector<std::pair<std::string, Expectation>> per_law;  // by label
  std::string where;
  /// The expectations of the law with this label.
  [[nodiscard]] const Expectation& of(const std::string& label) const;
};

/// How a baseline's gains were obtained.
struct BaselineRule {
  std::string name;     // same_peak_u | same_nominal_settling
  std::string against;  // label of the reference law
  double lambda_lo = 0.05, lambda_hi = 2000;
  // Filled by tune_baselines():
  double lambda = 0;
  double b_hat = 0;       // nominal input gain used to normalise the gains
  double target = 0;      // the reference law's value on the nominal plant
  double achieved = 0;    // the baseline's value with the chosen λ
  int iterations = 0;
  [[nodiscard]] std::string quantity() const;  // "peak |u|" or "time to |s| < band"
};

struct CompareLaw {
  LawSpec spec;
  BuiltLaw built;  // empty until the rule is tuned (tune_baselines)
  std::string label;
  std::string where;  // for messages
  std::optional<BaselineRule> rule;
  [[nodiscard]] bool baseline() const { return spec.type == "pd" || spec.type == "linear"; }
  [[nodiscard]] bool homogeneous() const;  // hong, hm, bounded, fixed-time
};

struct CompareScenario {
  MujocoScenario sc;
  std::vector<CompareLaw> laws;
  int draws = 20;
  double band = 0.02;          // coarse band |s| < band: its entry time is the sensitivity measure
  double steady_window = 0.2;  // steady_error = max |s| over the last steady_window × duration
  std::optional<ExpectSpec> expect;
  PlantBounds bounds;          // what the robust laws assume (explicit or derived from the ranges)
  std::string bounds_source;
  std::vector<std::string> assumptions;
};

/// Parses a compare scenario (a MuJoCo scenario with `laws:`, or with `law:` [+ `compare_with:`])
/// and builds the laws that have no rule. Throws InputError naming file, line and key.
[[nodiscard]] CompareScenario parse_compare_scenario(const YamlRef& root);
[[nodiscard]] CompareScenario load_compare_scenario(const std::string& file);

/// Chooses λ for every `rule:` baseline on the nominal plant and builds it. Throws InputError
/// (naming the law) when the rule cannot be met within [lambda_lo, lambda_hi].
void tune_baselines(CompareScenario& cs);

/// The seed of draw i: a SplitMix64 mix of (seed, i) — independent of threads and of N.
[[nodiscard]] std::uint64_t draw_seed(std::uint64_t seed, std::size_t i);

/// What one run measured (on the output s = z_1, as the MuJoCo summaries do).
struct RunMetrics {
  std::optional<double> settling_time;  // last entry into |s| < threshold, staying until the end
  std::optional<double> band_time;      // same for |s| < band
  double steady_error = 0;              // max |s| over the last steady_window of the run
  double peak_abs_u = 0;                // max |u| (the law's output)
  double tv_u_per_s = 0;                // total variation of u per second, whole run
  double tv_u_per_s_late = 0;           // same over the steady window (chattering at rest)
  double final_abs_s = 0;
  bool diverged = false;
  std::string reason;
  [[nodiscard]] bool converged() const { return !diverged && settling_time.has_value(); }
};

[[nodiscard]] RunMetrics measure_run(const PlantRunResult& r, double threshold, double band, double duration,
                                     double steady_window);

/// One run of law `law` on a plant with parameters p (its own model copy and mjData: thread-safe).
[[nodiscard]] PlantRunResult run_law_on(const CompareScenario& cs, const CompareLaw& law, const PlantParams& p);

struct CompareOptions {
  int draws = 0;                      // 0: the scenario's compare.draws
  std::optional<std::uint64_t> seed;  // default: plant.seed
  int threads = 0;                    // 0: every core
  bool progress = true;
  bool diagnostics = true;            // the nominal one-at-a-time runs (4 per law)
};

/// One-at-a-time runs on the nominal plant that attribute what the draws show: the same
/// plant without Coulomb friction, and at both ends of the gain range (others nominal).
struct LawDiagnostics {
  RunMetrics nominal, no_friction, gain_lo, gain_hi;
  double gain_lo_value = 1, gain_hi_value = 1;
};

struct CompareResult {
  std::uint64_t seed = 0;
  int threads = 0;
  std::vector<PlantParams> draws;              // [draw]
  std::vector<std::vector<RunMetrics>> runs;   // [law][draw]
  std::vector<LawDiagnostics> diagnostics;     // [law] (when CompareOptions::diagnostics)
  double wall_time = 0;
};

/// Runs every law on every draw in parallel (TBB); results are stored by index.
[[nodiscard]] CompareResult run_compare(const CompareScenario& cs, const CompareOptions& opt);

/// compare.csv, compare.json, compare.md and the plots (settling.png, worst_s.png and their
/// .gp scripts and data) into dir, each under a temporary name renamed when complete.
/// Returns warnings (a plot that could not be drawn).
std::vector<std::string> write_compare_report(const CompareScenario& cs, const CompareResult& res,
                                              const std::filesystem::path& dir, bool plots = true);

/// compare.csv alone (as text), for tests: one row per law and draw.
[[nodiscard]] std::string compare_csv(const CompareScenario& cs, const CompareResult& res);

/// One line per violated expectation ("HOSM Hong draw 3: settling_time 3.2 s > max 3 s").
[[nodiscard]] std::vector<std::string> check_expectations(const CompareScenario& cs, const CompareResult& res);

}  // namespace hosm::app
