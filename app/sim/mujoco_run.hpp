#pragma once
// `hosm run SCENARIO.yaml` for plant.type = mujoco: draw the true plant, derive the bounds
// the robust law assumes, run the law (and optionally a second one on the same draw) in
// closed loop through mjcb_control, and write into the output folder
//   trajectory.csv [trajectory_compare.csv] summary.json video.mp4 [frames/] [plot_*.png]
// each under a temporary name renamed when complete.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "laws/law_spec.hpp"
#include "scenario/mujoco_scenario.hpp"
#include "scenario/yaml_util.hpp"
#include "sim/mujoco_control.hpp"
#include "sim/mujoco_plant.hpp"
#include "sim/trajectory.hpp"

namespace hosm::app {

struct MujocoRunOptions {
  std::filesystem::path out_dir;  // empty: renders/<scenario name> under the working directory
  std::optional<bool> video;      // overrides video.enabled
  bool progress = true;           // progress line on stderr while rendering
  bool quiet = false;             // no result lines on stdout
};

/// Runs a MuJoCo scenario (root from load_yaml_file). Returns 0 when every run completed
/// (converged or not: see summary.json), 1 when a run diverged or an output failed.
/// Throws InputError (file, line, key) on a bad scenario.
int run_mujoco_scenario(const YamlRef& root, const MujocoRunOptions& opt);
/// Same, loading the file first.
int run_mujoco_scenario_file(const std::string& file, const MujocoRunOptions& opt);

// ---- The steps, for tests and benchmarks -------------------------------------------------

/// One closed-loop run of a plant.
struct PlantRunSetup {
  const mjModel* model = nullptr;
  PlantLayout layout;
  double initial_position = 0, initial_velocity = 0;
  ControlConfig control;
  double duration = 1.0;
  int fps = 0;  // > 0: a snapshot at every k/fps for the video
};

struct PlantRunResult {
  Trajectory trajectory;
  std::vector<Snapshot> frames;
  std::optional<std::string> diverged;
  double sim_time = 0;   // simulated seconds reached
  double wall_time = 0;  // seconds spent
  long law_evaluations = 0;
};

/// Runs one plant with its own mjData (thread-safe: several may run in parallel on one model).
[[nodiscard]] PlantRunResult simulate_plant(const PlantRunSetup& setup);

/// A law of the scenario, built.
struct ScenarioLaw {
  LawSpec spec;
  BuiltLaw built;
  std::string label;
  std::string kappa_text;  // for the overlay
};

/// The scenario with its plant drawn and its laws built.
struct PreparedScenario {
  MujocoScenario sc;
  PlantParams drawn;
  ModelPtr plant;                    // the drawn plant (a modified copy of the loaded model)
  PlantBounds bounds;                // what the robust laws assume
  std::string bounds_source;         // "derived" or "explicit"
  std::vector<std::string> assumptions;
  PlantBounds drawn_needs;           // the tightest bounds of the drawn plant
  bool drawn_in_ranges = true;
  bool inside_bounds = true;         // drawn_needs ⊂ bounds
  std::vector<ScenarioLaw> laws;     // law, then compare_with
};

/// Draws the plant and builds the laws. Throws InputError naming the law key on a bad law.
[[nodiscard]] PreparedScenario prepare_mujoco_scenario(MujocoScenario sc);

/// The setup of law i of a prepared scenario (fps = 0 when `with_frames` is false).
[[nodiscard]] PlantRunSetup run_setup(const PreparedScenario& p, std::size_t law, bool with_frames);

}  // namespace hosm::app
