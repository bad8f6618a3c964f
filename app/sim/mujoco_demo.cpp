// `hosm demo`: the cart (r = 3) under the robust fixed-time law beside a PD baseline, with
// friction and gain variations, into renders/demo/ (video, CSV, summary, plots).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "cli/commands.hpp"
#include "sim/mujoco_run.hpp"

#ifndef HOSM_SOURCE_DIR
#define HOSM_SOURCE_DIR "."
#endif

namespace hosm::app {

struct DemoOptions {
  std::string scenario = std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/demo.yaml";
  std::filesystem::path out_dir = "renders/demo";
  bool video = true;
};

int run_demo(const DemoOptions& o) {
  MujocoRunOptions run;
  run.out_dir = o.out_dir;
  run.video = o.video;
  return run_mujoco_scenario_file(o.scenario, run);
}

void add_demo_command(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "The cart (relative degree 3) under the fixed-time law beside PD, with unknown friction and gain: "
              "writes video.mp4, CSV, summary.json and plots into renders/demo/");
  cmd->add_option("--scenario", opts->scenario, "scenario file")->capture_default_str();
  cmd->add_option("--out", opts->out_dir, "output folder")->capture_default_str();
  cmd->add_flag("!--no-video", opts->video, "skip the video");
  cmd->callback([opts] {
    const int rc = run_demo(*opts);
    // main() turns an exception into exit code 1; the reason was printed already.
    if (rc != 0) throw std::runtime_error("demo: a run diverged or an output failed (see summary.json)");
  });
}

}  // namespace hosm::app
