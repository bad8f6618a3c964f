#include "sim/mujoco_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "render/plant_video.hpp"
#include "report/atomic_file.hpp"

namespace hosm::app {

namespace {

using json = nlohmann::json;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool is_switched(const LawSpec& s) { return s.type == "bounded" || s.type == "fixed-time"; }

// κ as the overlay shows it: one degree, or far/near for the switched laws.
std::string kappa_text(const LawSpec& s) {
  if (s.type == "hong" || s.type == "hm") return num(s.kappa);
  if (s.type == "fixed-time") return num(s.kappa_far) + " -> " + num(s.kappa);
  if (s.type == "bounded") return num(-1.0 / s.r) + " -> " + num(s.kappa);
  if (s.type == "levant") return num(-1.0 / s.r);
  return "0 (linear)";
}

// The settling criterion is on the output s alone: with a sign-type robust term the
// derivatives chatter at an amplitude set by φ̄ and the control period, not by the threshold.
Trajectory output_only(const Trajectory& tr) {
  Trajectory s;
  s.r = 1;
  s.samples.reserve(tr.samples.size());
  for (const auto& x : tr.samples) {
    Sample y;
    y.t = x.t;
    y.z = {x.z.empty() ? NAN : x.z[0]};
    y.u = x.u;
    s.samples.push_back(std::move(y));
  }
  return s;
}

json params_json(const PlantParams& p) {
  return {{"frictionloss", p.frictionloss}, {"damping", p.damping}, {"armature", p.armature},
          {"mass", p.mass},                 {"gain", p.gain}};
}

json ranges_json(const ParamRanges& r) {
  json j = json::object();
  auto put = [&](const char* k, const std::optional<Range>& v) {
    if (v) j[k] = {v->lo, v->hi};
  };
  put("frictionloss", r.frictionloss);
  put("damping", r.damping);
  put("armature", r.armature);
  put("mass", r.mass);
  put("gain", r.gain);
  return j;
}

json bounds_json(const PlantBounds& b) { return {{"gamma_m", b.gamma_m}, {"gamma_M", b.gamma_M}, {"phibar", b.phibar}}; }

json opt_number(std::optional<double> v) { return v ? json(*v) : json(nullptr); }

json run_json(const ScenarioLaw& law, const PlantRunResult& r, double threshold) {
  const auto ts = settling_time(output_only(r.trajectory), threshold);
  const auto tz = settling_time(r.trajectory, threshold);
  json j;
  j["label"] = law.label;
  j["law"] = law.built.description;
  j["type"] = law.spec.type;
  j["kappa"] = law.kappa_text;
  j["robust"] = law.spec.robust;
  j["tau"] = law.spec.tau;
  if (law.built.level) j["switching_level"] = *law.built.level;
  j["settling_time"] = opt_number(r.diverged ? std::nullopt : ts);
  j["settling_time_all_z"] = opt_number(r.diverged ? std::nullopt : tz);
  j["converged"] = !r.diverged && ts.has_value();
  j["max_abs_u"] = max_abs_u(r.trajectory);
  const auto& samples = r.trajectory.samples;
  j["final_abs_u"] = samples.empty() ? 0.0 : std::fabs(samples.back().u);
  json fz = json::array();
  if (!samples.empty())
    for (double z : samples.back().z) fz.push_back(std::fabs(z));
  j["final_abs_z"] = fz;
  const double t_late = r.sim_time * 0.9;
  j["late_max_abs_z"] = max_abs_after(r.trajectory, t_late);
  j["late_window_start"] = t_late;
  j["control_variation_rate"] = control_variation_rate(r.trajectory, t_late);
  j["sim_time"] = r.sim_time;
  j["wall_time"] = r.wall_time;
  j["law_evaluations"] = r.law_evaluations;
  j["diverged"] = r.diverged.has_value();
  j["reason"] = r.diverged ? json(*r.diverged) : json(nullptr);
  return j;
}

void write_json(const std::filesystem::path& path, const json& j) {
  write_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

// gnuplot PNGs of |s| (log scale, with the threshold) and u for each run. Returns an error
// text, empty on success; a missing gnuplot is not an error of the run.
std::string write_plots(const std::filesystem::path& dir, const PreparedScenario& p,
                        const std::vector<std::filesystem::path>& csvs) {
  const std::vector<std::pair<std::string, std::string>> plots = {
      {"plot_s.png", "abs($2)"}, {"plot_u.png", "$" + std::to_string(p.sc.layout.order + 2)}};
  for (const auto& [name, column] : plots) {
    const auto target = dir / name;
    const auto tmp = temporary_beside(target);
    std::ostringstream script;
    script << "set terminal pngcairo size 900,420 noenhanced\n"
           << "set output '" << tmp.string() << "'\n"
           << "set datafile separator ','\nset grid\nset xlabel 't [s]'\n"
           << "set title '" << p.sc.name << ": " << (name == "plot_s.png" ? "|s|" : "u") << "'\n";
    if (name == "plot_s.png") script << "set logscale y\nset format y '%.0e'\nset yrange [1e-7:*]\n";
    script << "plot ";
    for (std::size_t i = 0; i < csvs.size(); ++i)
      script << (i ? ", " : "") << "'" << csvs[i].string() << "' skip 1 using 1:(" << column << ") with lines lw 2 title '"
             << p.laws[i].label << "'";
    if (name == "plot_s.png") script << ", " << p.sc.sim.threshold << " with lines dt 2 lc 'gray' title 'threshold'";
    script << "\n";
    FILE* gp = ::popen("gnuplot 2>/dev/null", "w");
    if (gp == nullptr) return "cannot start gnuplot";
    const std::string text = script.str();
    std::fwrite(text.data(), 1, text.size(), gp);
    const int status = ::pclose(gp);
    std::error_code ec;
    if (status != 0 || !std::filesystem::exists(tmp)) {
      std::filesystem::remove(tmp, ec);
      return "gnuplot failed (is gnuplot installed?)";
    }
    std::filesystem::rename(tmp, target);
  }
  return {};
}

void print_result(const PreparedScenario& p, const std::vector<PlantRunResult>& runs, const std::filesystem::path& dir) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto ts = settling_time(output_only(r.trajectory), p.sc.sim.threshold);
    std::cout << p.sc.name << " [" << p.laws[i].label << "]: ";
    if (r.diverged) std::cout << "DIVERGED: " << *r.diverged;
    else if (ts) std::cout << "settled |s| < " << p.sc.sim.threshold << " at t = " << num(*ts) << " s";
    else std::cout << "did not settle to |s| < " << p.sc.sim.threshold << " (final |s| = "
                   << num(r.trajectory.samples.empty() ? NAN : std::fabs(r.trajectory.samples.back().z[0])) << ")";
    std::cout << ", max |u| = " << num(max_abs_u(r.trajectory)) << "\n";
  }
  std::cout << "wrote " << dir.string() << "/\n";
}

}  // namespace

PlantRunResult simulate_plant(const PlantRunSetup& s) {
  const auto t0 = clock_type::now();
  DataPtr d(mj_makeData(s.model));
  d->qpos[s.layout.qpos_adr] = s.initial_position;
  d->qvel[s.layout.dof] = s.initial_velocity;
  ControlledRun run(s.model, d.get(), s.layout, s.control);
  run.reserve(s.duration);
  run.start();
  PlantRunResult out;
  if (s.fps > 0) {
    // Frame k shows the state at t = k/fps.
    const long n = std::max(1L, std::lround(s.duration * s.fps));
    out.frames.reserve(static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k) {
      if (!run.step_until(static_cast<double>(k) / s.fps)) break;
      out.frames.push_back(run.snapshot());
    }
  }
  if (!run.diverged()) run.step_until(s.duration);
  out.diverged = run.divergence();
  out.sim_time = d->time;
  out.law_evaluations = run.law_evaluations();
  out.trajectory = run.take_trajectory();
  out.wall_time = seconds_since(t0);
  return out;
}

PreparedScenario prepare_mujoco_scenario(MujocoScenario sc) {
  PreparedScenario p;
  p.sc = std::move(sc);
  const auto& s = p.sc;
  p.drawn = draw_params(s.nominal, s.ranges, s.seed);
  p.drawn_in_ranges = params_in_ranges(p.drawn, s.nominal, s.ranges);
  p.plant = copy_model(s.model.get());
  apply_params(p.plant.get(), s.layout, p.drawn);

  if (s.explicit_bounds) {
    p.bounds = *s.explicit_bounds;
    p.bounds_source = "explicit";
    p.assumptions.push_back("given in plant.bounds by the scenario");
  } else {
    DerivedBounds db = derive_bounds(s.model.get(), s.layout, s.nominal, s.ranges, s.disturbance, s.limits);
    p.bounds = db.bounds;
    p.bounds_source = "derived";
    p.assumptions = std::move(db.assumptions);
  }
  p.drawn_needs = plant_bounds(s.model.get(), s.layout, p.drawn, s.disturbance, s.limits);
  p.inside_bounds = bounds_cover(p.bounds, p.drawn_needs);

  auto add = [&](LawSpec spec, const std::string& where) {
    spec.bounds = p.bounds;
    ScenarioLaw law;
    try {
      law.built = build_law(spec);
    } catch (const std::invalid_argument& e) {
      throw InputError(where + ": " + e.what());
    }
    law.label = spec.label.empty() ? spec.type : spec.label;
    law.kappa_text = kappa_text(spec);
    law.spec = std::move(spec);
    p.laws.push_back(std::move(law));
  };
  add(s.law, s.law_where);
  if (s.compare) add(*s.compare, s.compare_where);
  return p;
}

PlantRunSetup run_setup(const PreparedScenario& p, std::size_t i, bool with_frames) {
  const auto& law = p.laws.at(i);
  PlantRunSetup s;
  s.model = p.plant.get();
  s.layout = p.sc.layout;
  s.initial_position = p.sc.initial_position;
  s.initial_velocity = p.sc.initial_velocity;
  s.control.law = law.built.law.get();
  s.control.lyapunov = law.built.lyapunov.get();
  s.control.switched = is_switched(law.spec);
  s.control.period = p.sc.sim.control_period;
  s.control.record_every = std::max(1, static_cast<int>(std::lround(p.sc.sim.record_period / p.sc.sim.control_period)));
  s.control.reference = p.sc.reference;
  s.control.disturbance = p.sc.disturbance;
  s.control.limits = p.sc.limits;
  s.duration = p.sc.sim.duration;
  s.fps = with_frames ? p.sc.video.fps : 0;
  return s;
}

int run_mujoco_scenario(const YamlRef& root, const MujocoRunOptions& opt) {
  const auto t0 = clock_type::now();
  PreparedScenario p = prepare_mujoco_scenario(parse_mujoco_scenario(root));
  const auto& sc = p.sc;
  const bool video = opt.video.value_or(sc.video.enabled);
  const std::filesystem::path dir = opt.out_dir.empty() ? std::filesystem::path("renders") / sc.name : opt.out_dir;
  std::filesystem::create_directories(dir);

  // The two laws run on the same draw in parallel: each run has its own mjData and the
  // control callback dispatches per thread.
  std::vector<PlantRunResult> runs(p.laws.size());
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(p.laws.size());
  for (std::size_t i = 0; i < p.laws.size(); ++i)
    workers.emplace_back([&, i] {
      try {
        runs[i] = simulate_plant(run_setup(p, i, video));
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  for (auto& w : workers) w.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  int status = 0;
  for (const auto& r : runs)
    if (r.diverged) status = 1;

  std::vector<std::filesystem::path> csvs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    csvs.push_back(dir / (i == 0 ? "trajectory.csv" : "trajectory_compare.csv"));
    write_trajectory_csv(runs[i].trajectory, csvs.back());
  }

  json summary;
  summary["scenario"] = sc.name;
  summary["file"] = sc.file;
  if (!sc.description.empty()) summary["description"] = sc.description;
  summary["model"] = sc.model_path.string();
  summary["order"] = sc.layout.order;
  summary["reference"] = sc.reference;
  summary["threshold"] = sc.sim.threshold;
  summary["settling_criterion"] = "last entry into |s| < threshold after which it stays there until the end";
  summary["control_period"] = sc.sim.control_period;
  summary["record_period"] = sc.sim.control_period * run_setup(p, 0, false).control.record_every;
  summary["timestep"] = p.plant->opt.timestep;
  summary["duration"] = sc.sim.duration;
  json plant;
  plant["nominal"] = params_json(sc.nominal);
  plant["ranges"] = ranges_json(sc.ranges);
  plant["seed"] = sc.seed;
  plant["drawn"] = params_json(p.drawn);
  plant["drawn_in_ranges"] = p.drawn_in_ranges;
  plant["disturbance"] = {{"phi", sc.disturbance.phi.describe()}, {"gamma", sc.disturbance.gamma.describe()},
                          {"applied_as", "ctrl = gamma(t) * u + phi(t)"}};
  plant["limits"] = {{"position", sc.limits.position}, {"velocity", sc.limits.velocity},
                     {"acceleration", sc.limits.acceleration}, {"control", sc.limits.control}};
  summary["plant"] = plant;
  json bounds = bounds_json(p.bounds);
  bounds["source"] = p.bounds_source;
  bounds["assumptions"] = p.assumptions;
  summary["bounds"] = bounds;
  summary["drawn_plant_needs"] = bounds_json(p.drawn_needs);
  summary["inside_bounds"] = p.inside_bounds;

  json runs_json = json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) runs_json.push_back(run_json(p.laws[i], runs[i], sc.sim.threshold));
  // The first law's figures at the top level, as for every scenario summary.
  for (const auto& [k, v] : runs_json[0].items()) summary[k] = v;
  summary["runs"] = runs_json;
  json files = {{"trajectory", csvs[0].filename().string()}};
  if (csvs.size() > 1) files["trajectory_compare"] = csvs[1].filename().string();

  if (video) {
    std::vector<VideoPanel> panels;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].frames.empty()) continue;
      VideoPanel vp;
      vp.model = p.plant.get();
      vp.layout = sc.layout;
      vp.frames = &runs[i].frames;
      vp.trajectory = &runs[i].trajectory;
      vp.law_label = p.laws[i].label;
      vp.kappa_text = p.laws[i].kappa_text;
      vp.reference = sc.reference;
      vp.threshold = sc.sim.threshold;
      vp.duration = sc.sim.duration;
      vp.status = runs[i].diverged ? "DIVERGED" : "";
      panels.push_back(std::move(vp));
    }
    VideoSettings vs;
    vs.width = sc.video.width;
    vs.height = sc.video.height;
    vs.fps = sc.video.fps;
    vs.video = dir / "video.mp4";
    if (sc.video.frames) vs.frames_dir = dir / "frames";
    vs.progress = opt.progress;
    try {
      if (panels.empty()) throw std::runtime_error("no frame to render");
      const VideoReport rep = render_video(panels, vs);
      files["video"] = "video.mp4";
      if (sc.video.frames) files["frames"] = "frames/";
      summary["video"] = {{"frames", rep.frames},     {"fps", vs.fps},          {"width", vs.width},
                          {"height", vs.height},      {"codec", rep.codec},     {"gl_renderer", rep.renderer},
                          {"render_wall_time", rep.wall_time}, {"side_by_side", panels.size() == 2}};
    } catch (const std::exception& e) {
      std::cerr << "hosm: error: video: " << e.what() << "\n";
      summary["video"] = {{"error", e.what()}};
      status = 1;
    }
  }
  if (sc.plots) {
    const std::string err = write_plots(dir, p, csvs);
    if (err.empty()) files["plots"] = {"plot_s.png", "plot_u.png"};
    else summary["plots_error"] = err;
  }
  summary["files"] = files;
  summary["total_wall_time"] = seconds_since(t0);
  write_json(dir / "summary.json", summary);

  if (!opt.quiet) print_result(p, runs, dir);
  for (const auto& r : runs)
    if (r.diverged) std::cerr << "hosm: error: " << sc.name << ": the run diverged: " << *r.diverged << "\n";
  return status;
}

int run_mujoco_scenario_file(const std::string& file, const MujocoRunOptions& opt) {
  return run_mujoco_scenario(load_yaml_file(file), opt);
}

}  // namespace hosm::app
