// MuJoCo plants: the cost of driving a plant through mjcb_control (callback + sensors + law +
// recording) relative to a bare mj_step of the same model, and rendering + H.264 encoding
// throughput at 640×480. `make bench` runs these with five repetitions (medians reported).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "render/plant_video.hpp"
#include "scenario/mujoco_scenario.hpp"
#include "sim/mujoco_control.hpp"
#include "sim/mujoco_run.hpp"

using namespace hosm::app;

namespace {

PreparedScenario prepared(const char* name) {
  return prepare_mujoco_scenario(
      parse_mujoco_scenario(load_yaml_file(std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/" + name)));
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Each iteration times kSteps bare steps (no control callback at all) and kSteps steps of a
// ControlledRun with the law sampled at every step (control period = timestep, the worst
// case), each from the scenario's initial state. Counters: ns per step of each, and
// overhead = controlled / bare − 1.
void closed_loop_overhead(benchmark::State& state, const char* scenario) {
  PreparedScenario p = prepared(scenario);
  PlantRunSetup setup = run_setup(p, 0, false);
  setup.control.period = p.plant->opt.timestep;
  const int kSteps = 4000;
  const mjModel* m = p.plant.get();
  install_control_callback();
  double bare = 0, controlled = 0;
  long steps = 0;
  for (auto _ : state) {
    DataPtr d(mj_makeData(m));
    d->qpos[setup.layout.qpos_adr] = setup.initial_position;
    auto* saved = mjcb_control;
    mjcb_control = nullptr;  // truly bare
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kSteps; ++k) {
      d->ctrl[0] = 0.1;
      mj_step(m, d.get());
    }
    bare += seconds(t0);
    mjcb_control = saved;

    DataPtr d2(mj_makeData(m));
    d2->qpos[setup.layout.qpos_adr] = setup.initial_position;
    ControlledRun run(m, d2.get(), setup.layout, setup.control);
    run.reserve(kSteps * m->opt.timestep);
    run.start();
    t0 = std::chrono::steady_clock::now();
    run.step_until(kSteps * m->opt.timestep);
    controlled += seconds(t0);
    benchmark::DoNotOptimize(run.held_u());
    steps += kSteps;
  }
  state.counters["bare_ns_per_step"] = 1e9 * bare / static_cast<double>(steps);
  state.counters["controlled_ns_per_step"] = 1e9 * controlled / static_cast<double>(steps);
  state.counters["overhead_ratio"] = controlled / bare - 1.0;
}

void BM_ArmClosedLoopOverhead(benchmark::State& s) { closed_loop_overhead(s, "arm-fixed-time.yaml"); }
void BM_CartClosedLoopOverhead(benchmark::State& s) { closed_loop_overhead(s, "cart-fixed-time.yaml"); }
BENCHMARK(BM_ArmClosedLoopOverhead)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CartClosedLoopOverhead)->Unit(benchmark::kMillisecond);

// Renders and encodes 2 s of video at 640×480, 30 fps (60 frames) per iteration: one panel
// (cart-fixed-time) or the demo's two side-by-side panels. Counter: video frames per second.
void render_encode(benchmark::State& state, const char* scenario) {
  MujocoScenario sc = parse_mujoco_scenario(load_yaml_file(std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/" + scenario));
  sc.sim.duration = 2.0;
  PreparedScenario p = prepare_mujoco_scenario(std::move(sc));
  std::vector<PlantRunResult> runs;
  for (std::size_t i = 0; i < p.laws.size(); ++i) runs.push_back(simulate_plant(run_setup(p, i, true)));
  std::vector<VideoPanel> panels(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    panels[i].model = p.plant.get();
    panels[i].layout = p.sc.layout;
    panels[i].frames = &runs[i].frames;
    panels[i].trajectory = &runs[i].trajectory;
    panels[i].law_label = p.laws[i].label;
    panels[i].kappa_text = p.laws[i].kappa_text;
    panels[i].reference = p.sc.reference;
    panels[i].duration = 2.0;
  }
  VideoSettings vs;
  vs.width = 640;
  vs.height = 480;
  vs.fps = 30;
  vs.video = std::filesystem::temp_directory_path() / ("hosm_bench_" + std::to_string(::getpid()) + ".mp4");
  vs.progress = false;
  long frames = 0;
  double wall = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const VideoReport rep = render_video(panels, vs);
    wall += seconds(t0);
    frames += rep.frames;
  }
  std::filesystem::remove(vs.video);
  state.counters["video_fps"] = static_cast<double>(frames) / wall;
}

void BM_RenderEncode640x480(benchmark::State& s) { render_encode(s, "cart-fixed-time.yaml"); }
void BM_RenderEncode640x480SideBySide(benchmark::State& s) { render_encode(s, "demo.yaml"); }
BENCHMARK(BM_RenderEncode640x480)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RenderEncode640x480SideBySide)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
