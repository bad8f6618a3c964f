// hosm run SCENARIO.yaml [--out DIR]: one closed-loop run of a scenario.
//   plant.type chain  → the perturbed integrator chain (sim/chain.hpp): trajectory.csv,
//                       summary.json, u.png z.png logz.png (+ their .gp scripts)
//   plant.type mujoco → the MuJoCo plants (sim/mujoco_run.hpp)
// Exit codes: 0 done (converged or not: see summary.json), 1 the run diverged or an output
// failed (the outputs describing the diverged run are still written), 2 bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "report/plot.hpp"
#include "report/progress.hpp"
#include "report/summary.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain.hpp"

#include "sim/mujoco_run.hpp"

namespace hosm::app {

namespace {


struct RunOptions {
  std::string scenario;
  std::string out;
  double period = 0;      // > 0 overrides sim.control_period
  bool fixed = false;     // turn the adaptive period off
  double min_period = 0;  // > 0 overrides sim.adaptive.min_period
  double max_period = 0;  // > 0 overrides sim.adaptive.max_period
  double duration = 0;    // > 0 overrides sim.duration
  bool no_plots = false;
  bool no_analysis = false;
  bool no_video = false;
  bool quiet = false;
};

std::string fmt(double v, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

void apply_overrides(ChainScenario& sc, const RunOptions& o) {
  auto& p = sc.sim.period;
  if (o.duration > 0) sc.sim.duration = o.duration;
  if (o.period > 0) p.base = o.period;
  if (o.fixed) p.adaptive = false;
  if (o.min_period > 0 || o.max_period > 0) {
    if (!p.adaptive && !o.fixed && (o.min_period > 0 && o.max_period > 0)) p.adaptive = true;
    if (!p.adaptive) throw UsageError("--min-period/--max-period: the scenario's period is fixed (give both to turn "
                                      "the adaptive rule on)");
    if (o.min_period > 0) p.min_period = o.min_period;
    if (o.max_period > 0) p.max_period = o.max_period;
    if (p.min_period > p.max_period)
      throw UsageError("--min-period: " + fmt(p.min_period) + " is above the max period " + fmt(p.max_period));
  }
  if (p.base > sc.sim.duration) throw UsageError("--period: longer than the duration " + fmt(sc.sim.duration));
}

int run_mujoco(const RunOptions& o, const YamlRef& root) {
  MujocoRunOptions mo;
  if (!o.out.empty()) mo.out_dir = o.out;
  if (o.no_video) mo.video = false;
  mo.progress = !o.quiet;
  mo.quiet = o.quiet;
  return run_mujoco_scenario(root, mo);
}

void run_chain(const RunOptions& o, ChainScenario sc) {
  apply_overrides(sc, o);
  const BuiltLaw law = build_scenario_law(sc);
  attach_law(sc, law);
  for (const auto& w : sc.warnings) std::cerr << "hosm run: warning: " << sc.file << ": " << w << "\n";
  const std::filesystem::path dir = o.out.empty() ? std::filesystem::path("renders") / sc.name : std::filesystem::path(o.out);

  ChainRunResult res;
  {
    Progress progress("run " + sc.name, sc.sim.duration, !o.quiet);
    sc.sim.on_progress = [&](double t) { progress.set(t); };
    res = simulate_chain(*law.law, sc.plant, sc.z0, sc.sim);
    progress.set(res.sim_time);
  }
  sc.sim.on_progress = nullptr;

  std::optional<FixedTimeEstimate> ft;
  if (sc.law.type == "fixed-time" && !o.no_analysis) ft = estimate_fixed_time_bound(sc.law);

  std::vector<std::string> warnings;
  write_trajectory_csv(res.trajectory, dir / "trajectory.csv");
  std::vector<std::filesystem::path> pngs;
  if (!o.no_plots) {
    TrajectoryPlotInfo info;
    info.title = sc.name + ": " + law.law->describe();
    info.threshold = sc.sim.threshold;
    for (const auto& [t, a] : res.switches) info.switch_times.push_back(t);
    pngs = plot_trajectory(res.trajectory, dir, info, warnings);
  }
  nlohmann::json summary = run_summary(sc, law, res, ft);
  if (!warnings.empty()) summary["output_warnings"] = warnings;
  nlohmann::json files = nlohmann::json::array({"trajectory.csv", "summary.json"});
  for (const auto& p : pngs) files.push_back(p.filename().string());
  summary["files"] = files;
  write_json(dir / "summary.json", summary);

  for (const auto& w : warnings) std::cerr << "hosm run: warning: " << w << "\n";
  if (!o.quiet) {
    std::ostringstream s;
    s << sc.name << ": " << to_string(res.status);
    if (res.status != RunStatus::diverged) {
      if (res.settling_time)
        s << ", settled at t = " << fmt(*res.settling_time) << " s (|z_i| < " << fmt(sc.sim.threshold) << ")";
      else
        s << ", not settled within " << fmt(res.sim_time) << " s (final max|z_i| = "
          << fmt(*std::max_element(res.late_max_abs_z.begin(), res.late_max_abs_z.end())) << " over the last "
          << fmt(res.sim_time - res.late_from) << " s)";
      s << ", max|u| = " << fmt(res.max_abs_u) << ", |u| near the end <= " << fmt(res.late_max_abs_u);
    }
    s << ", " << res.steps << " steps in " << fmt(res.wall_time, 3) << " s\n";
    for (const auto& c : summary["claims"]) {
      const auto& h = c["holds"];
      s << "  [" << (h.is_null() ? "info" : (h.get<bool>() ? "ok" : "FAILS")) << "] " << c["claim"].get<std::string>()
        << "\n";
    }
    for (const auto& c : summary["expectations"])
      s << "  [" << (c["holds"].get<bool>() ? "ok" : "FAILS") << "] expect: " << c["claim"].get<std::string>() << "\n";
    s << "wrote " << dir.string() << "/{trajectory.csv, summary.json";
    for (const auto& p : pngs) s << ", " << p.filename().string();
    s << "}\n";
    std::cout << s.str();
  }
  if (res.status == RunStatus::diverged)
    throw std::runtime_error(sc.file + ": " + res.message + " (summary: " + (dir / "summary.json").string() + ")");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Run a scenario (perturbed chain or MuJoCo plant); writes trajectory.csv, "
                                        "summary.json and plots into renders/<name>/");
  cmd->add_option("scenario", o->scenario, "scenario YAML file (e.g. assets/scenarios/paper-fixed-time.yaml)")->required();
  cmd->add_option("--out", o->out, "output folder (default renders/<scenario name>/)");
  cmd->add_option("--period", o->period, "control period h_0 (overrides sim.control_period)")->check(positive_number());
  cmd->add_flag("--fixed-period", o->fixed, "hold the period fixed at h_0 (turns sim.adaptive off)");
  cmd->add_option("--min-period", o->min_period, "adaptive rule: smallest period")->check(positive_number());
  cmd->add_option("--max-period", o->max_period, "adaptive rule: largest period")->check(positive_number());
  cmd->add_option("--duration", o->duration, "simulated time (overrides sim.duration)")->check(positive_number());
  cmd->add_flag("--no-plots", o->no_plots, "do not draw the PNG plots");
  cmd->add_flag("--no-analysis", o->no_analysis, "fixed-time law: skip computing the bound T_u + T_f");
  cmd->add_flag("--no-video", o->no_video, "MuJoCo plants: no video");
  cmd->add_flag("--quiet", o->quiet, "no progress, no result lines");
  cmd->callback([o] {
    const YamlRef root = load_yaml_file(o->scenario);
    const ChainScenario sc = parse_chain_scenario(root);
    if (sc.plant_type == "mujoco") {
      const int rc = run_mujoco(*o, root);
      if (rc != 0) throw std::runtime_error(o->scenario + ": the MuJoCo run failed or diverged (see its summary.json)");
      return;
    }
    run_chain(*o, sc);
  });
}

}  // namespace hosm::app
