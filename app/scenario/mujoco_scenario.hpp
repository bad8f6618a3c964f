#pragma once
// A scenario whose plant is a MuJoCo model (plant.type: mujoco):
//
//   name: cart-fixed-time                # output folder renders/<name>/
//   description: free text               (optional)
//   plant:
//     type: mujoco
//     model: models/cart.xml             # relative to the scenario's folder or the repo root
//     reference: 0.4                     # q_ref (rad for a hinge, m for a slide)
//     initial: {position: 0, velocity: 0}
//     nominal: {frictionloss: 0.3, damping: 0.5, armature: 0.1, mass: 1, gain: 1}  # default: the model's
//     ranges:  {frictionloss: [0.2, 0.5], mass: [0.8, 1.2], gain: [0.8, 1.2], ...} # the true plant
//     seed: 7                            # draw of the true plant in the ranges
//     disturbance:                       # ctrl = gamma(t)·u + phi(t), signals of sim/signals.hpp
//       phi:   {type: sin, amplitude: 0.2, omega: 1}
//       gamma: {type: cos, amplitude: 0.2, omega: 1, offset: 1}
//     limits: {position: 2, velocity: 10, acceleration: 50, control: 1e6}   # divergence, and φ̄
//     bounds: {gamma_m: .., gamma_M: .., phibar: ..}   # optional: else derived from the ranges
//   law: {...}                           # parse_law (laws/law_yaml.hpp), the bounds come from here
//   compare_with: {...}                  # optional second law, same plant draw, side by side
//   sim: {duration: 6, control_period: 1e-3, timestep: 1e-3, threshold: 1e-3, record_period: 1e-3}
//   video: {enabled: true, width: 640, height: 480, fps: 30, frames: false}
//   plots: false                         # PNG plots of |s| and u with gnuplot
//
// Every error names the file, the line and the key; unknown keys are errors.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "laws/law_spec.hpp"
#include "scenario/yaml_util.hpp"
#include "sim/mujoco_plant.hpp"

namespace hosm::app {

struct MujocoSimSpec {
  double duration = 5.0;
  double control_period = 1e-3;
  double timestep = 0;  // 0: the model's
  double threshold = 1e-3;
  double record_period = 1e-3;  // trajectory.csv resolution (a multiple of control_period)
};

struct VideoSpec {
  bool enabled = true;
  int width = 640, height = 480, fps = 30;
  bool frames = false;
};

struct MujocoScenario {
  std::string file;
  std::string name;
  std::string description;
  std::filesystem::path model_path;
  ModelPtr model;  // as loaded (timestep from sim applied)
  PlantLayout layout;
  double reference = 0;
  double initial_position = 0, initial_velocity = 0;
  PlantParams nominal;
  ParamRanges ranges;
  std::uint64_t seed = 0;
  InputDisturbance disturbance;
  StateLimits limits;
  std::optional<PlantBounds> explicit_bounds;
  LawSpec law;
  std::optional<LawSpec> compare;
  std::string law_where, compare_where;  // "file:line: key 'law'" for build errors
  MujocoSimSpec sim;
  VideoSpec video;
  bool plots = false;
};

/// Whether a loaded scenario file is for a MuJoCo plant (plant.type == mujoco).
[[nodiscard]] bool is_mujoco_scenario(const YamlRef& root);

/// Parses and validates; loads the model (its relative degree fixes the laws' order).
/// Throws InputError naming file, line and key.
[[nodiscard]] MujocoScenario parse_mujoco_scenario(const YamlRef& root);

/// Where a scenario's model path points: the scenario's folder first, then HOSM_SOURCE_DIR.
[[nodiscard]] std::filesystem::path resolve_model_path(const std::string& model, const std::string& scenario_file);

}  // namespace hosm::app
