#pragma once
// A scenario file for `hosm run` / `hosm sweep`:
//
//   name: paper-fixed-time              # output folder renders/<name>/
//   description: free text               (optional)
//   paper: what the paper claims / which figure (optional, copied to the summary)
//   plant:
//     type: chain                        # or mujoco (handled by the MuJoCo plants)
//     r: 3
//     z0: [1, 0, 0]
//     phi:   {type: sin, amplitude: 1, omega: 1}             # see sim/signals.hpp
//     gamma: {type: cos, amplitude: 1, omega: 1, offset: 3}
//     bounds: {gamma_m: 2, gamma_M: 4, phibar: 1}            # (H1), used by the robust law
//   law: {...}                           # parse_law (laws/law_yaml.hpp); bounds come from plant
//   sim:
//     duration: 20
//     control_period: 1e-3               # fixed hold period, or h_0 of the adaptive rule
//     adaptive: {min_period: 2e-6, max_period: 1e-2}   # or false / absent: fixed period
//     threshold: 1e-4                    # settling band |z_i| < threshold
//     state_limit: 1e12                  # divergence
//     stop_after_settled: 0              # > 0: end the run after this long in the band
//     late_fraction: 0.9                 # "near the end" = t ≥ late_fraction·duration
//     max_rows: 100000                   # trajectory.csv decimation
//   expect:                              # optional checks, reported in summary.json
//     converged: true
//     settling_time_max: 8.5
//     max_abs_u_max: 5.5                 # |u| never above
//     abs_u: 5.5                         # |u| equals this at every nonzero update
//     late_abs_u: 0.5                    # |u| near the end (max over the late window) ...
//     late_abs_u_rtol: 0.02              # ... within this relative tolerance
//
// Unknown keys are errors that name the file, the line and the key.
#include <optional>
#include <string>
#include <vector>

#include "laws/law_spec.hpp"
#include "scenario/yaml_util.hpp"
#include "sim/chain.hpp"

namespace hosm::app {

struct ChainExpect {
  std::optional<bool> converged;
  std::optional<double> settling_time_max;
  std::optional<double> max_abs_u_max;
  std::optional<double> abs_u;
  std::optional<double> late_abs_u;
  double late_abs_u_rtol = 0.02;
};

struct ChainScenario {
  std::string file;
  std::string name;
  std::string description;
  std::string paper;
  std::string plant_type = "chain";  // "chain" or "mujoco"
  YamlRef root;                      // the whole file (the MuJoCo loader reads it again)
  ChainPlant plant;
  std::vector<double> z0;
  PlantBounds bounds;
  LawSpec law;
  ChainSimOptions sim;  // lyapunov/switched/on_progress are set by the caller
  ChainExpect expect;
  std::vector<std::string> warnings;  // e.g. φ or γ leaving the declared bounds
};

/// Loads and validates a scenario. For plant.type = mujoco only name/plant.type are read (the
/// rest belongs to the MuJoCo plant loader). Throws InputError naming file, line and key.
[[nodiscard]] ChainScenario load_chain_scenario(const std::string& file);

/// Parses an already loaded YAML document (file is used in messages).
[[nodiscard]] ChainScenario parse_chain_scenario(const YamlRef& root);

/// The homogeneity degrees of the law by branch (far, near) for the adaptive period rule:
/// hong/hm: κ; bounded: (−1/r, κ); fixed-time: (κ_far, κ); levant: −1/r; others 0.
[[nodiscard]] std::pair<double, double> law_period_kappas(const LawSpec& spec);

/// Whether the law switches between two branches (bounded, fixed-time).
[[nodiscard]] bool law_is_switched(const LawSpec& spec);

/// build_law() for the scenario; a library error becomes an InputError naming file and 'law'.
[[nodiscard]] BuiltLaw build_scenario_law(const ChainScenario& sc);

/// Points the simulator options at the built law (Lyapunov function recorded as V, active
/// branch recorded for switched laws) and caps the recorded rows so trajectory.csv stays
/// under about 20 MB whatever r is.
void attach_law(ChainScenario& sc, const BuiltLaw& law);

}  // namespace hosm::app
