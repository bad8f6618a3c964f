// hosm sweep SCENARIO.yaml [MORE.yaml ...]: Figure 6 — settling time against |z0|.
// Each scenario is run from the same set of initial conditions (sim/chain_sweep.hpp), in
// parallel on every core. One scenario writes sweep.csv, sweep.json, sweep.gp, sweep.png into
// renders/<name>/; several write sweep-<name>.csv each and one overlaid sweep.png into
// renders/sweep-<name1>+<name2>.../ (or --out).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>

#include <tbb/info.h>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "report/stats.hpp"
#include "report/atomic_file.hpp"
#include "report/plot.hpp"
#include "report/progress.hpp"
#include "report/summary.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain_sweep.hpp"

namespace hosm::app {

namespace {


using nlohmann::json;

struct SweepOptions {
  std::vector<std::string> scenarios;
  std::string out;
  std::uint64_t seed = 1;
  int count = 200;
  int threads = 0;
  double min_mag = 1e-2, max_mag = 1e8;
  double duration = 0;
  double stop_after = -1;  // < 0: the scenario's sim.stop_after_settled, or 2 s when it is 0
  bool no_plots = false;
  bool quiet = false;
};

constexpr double kDefaultStopAfter = 2.0;

std::string fmt(double v, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

// Spearman rank correlation between |z0| and the settling time (not settled = big, ranked last).
double spearman_norm_settling(const std::vector<SweepRun>& runs, double big) {
  std::vector<double> norm, settle;
  for (const auto& run : runs) {
    norm.push_back(run.norm);
    settle.push_back(run.settling_time.value_or(big));
  }
  return spearman(norm, settle);
}

void write_sweep_csv(const std::filesystem::path& path, int r, const std::vector<SweepRun>& runs) {
  write_atomically(path, [&](std::ostream& o) {
    for (int i = 1; i <= r; ++i) o << "z0_" << i << ",";
    o << "norm,settling_time,converged,status\n";
    char buf[40];
    auto num = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      o << buf;
    };
    for (const auto& s : runs) {
      for (double x : s.z0) num(x), o << ',';
      num(s.norm);
      o << ',';
      if (s.settling_time) num(*s.settling_time);
      o << ',' << (s.converged ? 1 : 0) << ',' << to_string(s.status) << '\n';
    }
  });
}

json sweep_stats(const ChainScenario& sc, const BuiltLaw& law, const std::vector<SweepRun>& runs, double wall,
                 double stop_after) {
  json j;
  j["scenario"] = sc.name;
  j["file"] = sc.file;
  j["law"] = law.law->describe();
  j["duration"] = sc.sim.duration;
  j["threshold"] = sc.sim.threshold;
  j["stop_after_settled"] = stop_after;
  j["count"] = runs.size();
  std::size_t conv = 0, div = 0;
  double tmax = 0, tmin = INFINITY, steps = 0;
  std::vector<double> ts;
  double norm_max_settled = 0;
  for (const auto& s : runs) {
    steps += static_cast<double>(s.steps);
    if (s.status == RunStatus::diverged) ++div;
    if (s.converged && s.settling_time) {
      ++conv;
      ts.push_back(*s.settling_time);
      tmax = std::max(tmax, *s.settling_time);
      tmin = std::min(tmin, *s.settling_time);
      norm_max_settled = std::max(norm_max_settled, s.norm);
    }
  }
  std::sort(ts.begin(), ts.end());
  j["converged"] = conv;
  j["not_settled"] = runs.size() - conv - div;
  j["diverged"] = div;
  j["settling_time_max"] = conv ? json(tmax) : json(nullptr);
  j["settling_time_min"] = conv ? json(tmin) : json(nullptr);
  j["settling_time_median"] = conv ? json(ts[ts.size() / 2]) : json(nullptr);
  j["largest_settled_norm"] = norm_max_settled;
  const double rho = spearman_norm_settling(runs, 1e300);
  j["spearman_norm_vs_settling"] = json_or_null(rho);
  j["steps_total"] = steps;
  j["wall_time"] = wall;
  json claims = json::array();
  if (sc.law.type == "fixed-time") {
    json c;
    c["claim"] = "the convergence time never exceeds 8.5 s, for any initial condition (fixed time)";
    c["source"] = "Section 5, Figure 6";
    c["expected"] = kPaperFixedTimeBound;
    c["measured"] = {{"settling_time_max", conv ? json(tmax) : json(nullptr)}, {"converged", conv},
                     {"count", runs.size()}};
    c["holds"] = conv == runs.size() && tmax <= kPaperFixedTimeBound;
    claims.push_back(c);
  } else if ((sc.law.type == "hong" || sc.law.type == "hm") && sc.law.kappa < 0) {
    json c;
    c["claim"] = "finite time but not fixed time: the settling time grows with |z0|";
    c["source"] = "Theorem 1 (T <= V0^(1-alpha)/(C(1-alpha)) grows with V0)";
    c["expected"] = "positive rank correlation between |z0| and the settling time";
    c["measured"] = {{"spearman", json_or_null(rho)}, {"settling_time_max", conv ? json(tmax) : json(nullptr)},
                     {"not_settled", runs.size() - conv - div}};
    c["holds"] = std::isfinite(rho) && rho > 0.5;
    claims.push_back(c);
  }
  j["claims"] = claims;
  return j;
}

void run_sweeps(const SweepOptions& o) {
  if (o.scenarios.empty()) throw UsageError("sweep: give at least one scenario file");
  if (!(o.max_mag >= o.min_mag)) throw UsageError("--max-mag: must be >= --min-mag");
  std::vector<ChainScenario> scs;
  std::vector<BuiltLaw> laws;
  for (const auto& f : o.scenarios) {
    ChainScenario sc = load_chain_scenario(f);
    if (sc.plant_type != "chain")
      throw InputError(f + ": plant.type " + sc.plant_type + ": hosm sweep runs perturbed chains only");
    if (o.duration > 0) sc.sim.duration = o.duration;
    if (sc.sim.period.base > sc.sim.duration) throw UsageError("--duration: shorter than the scenario's control period");
    if (o.stop_after >= 0) sc.sim.stop_after_settled = o.stop_after;
    else if (sc.sim.stop_after_settled <= 0) sc.sim.stop_after_settled = kDefaultStopAfter;
    if (o.max_mag * 1.0000001 > sc.sim.state_limit)
      throw UsageError("--max-mag: " + fmt(o.max_mag) + " reaches the state limit " + fmt(sc.sim.state_limit) + " of " + f +
                       " (raise sim.state_limit)");
    laws.push_back(build_scenario_law(sc));
    for (const auto& w : sc.warnings) std::cerr << "hosm sweep: warning: " << f << ": " << w << "\n";
    scs.push_back(std::move(sc));
  }
  for (std::size_t k = 1; k < scs.size(); ++k)
    if (scs[k].plant.r != scs[0].plant.r)
      throw InputError(scs[k].file + ": plant.r = " + std::to_string(scs[k].plant.r) + " differs from " + scs[0].file +
                       " (r = " + std::to_string(scs[0].plant.r) + "): overlaid sweeps need the same chain order");
  std::filesystem::path dir;
  if (!o.out.empty()) dir = o.out;
  else if (scs.size() == 1) dir = std::filesystem::path("renders") / scs[0].name;
  else {
    std::string n = "sweep";
    for (std::size_t k = 0; k < scs.size(); ++k) n += (k ? "+" : "-") + scs[k].name;
    dir = std::filesystem::path("renders") / n;
  }
  const int r = scs[0].plant.r;
  SweepSpec spec;
  spec.count = o.count;
  spec.seed = o.seed;
  spec.lg_min = std::log10(o.min_mag);
  spec.lg_max = std::log10(o.max_mag);
  const auto z0s = sweep_initial_conditions(r, spec);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();

  json doc;
  doc["seed"] = o.seed;
  doc["count"] = o.count;
  doc["magnitudes"] = {o.min_mag, o.max_mag};
  doc["threads"] = threads;
  doc["initial_conditions"] =
      "run k: |z0| = 10^(lg_min + (lg_max-lg_min) k/(N-1)); direction e_(k mod (r+1)+1) for k mod (r+1) < r, else a "
      "seeded random unit vector";
  doc["scenarios"] = json::array();
  std::vector<SweepSeries> series;
  std::vector<std::pair<double, std::string>> hlines;
  bool any_fixed = false;
  for (std::size_t k = 0; k < scs.size(); ++k) {
    const auto& sc = scs[k];
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<SweepRun> runs;
    {
      Progress progress("sweep " + sc.name, static_cast<double>(z0s.size()), !o.quiet, 0.5);
      runs = run_sweep(*laws[k].law, sc.plant, z0s, sc.sim, threads, &progress);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string csv = scs.size() == 1 ? "sweep.csv" : "sweep-" + sc.name + ".csv";
    write_sweep_csv(dir / csv, r, runs);
    json st = sweep_stats(sc, laws[k], runs, wall, sc.sim.stop_after_settled);
    st["csv"] = csv;
    doc["scenarios"].push_back(st);
    series.push_back({csv, sc.name, r, sc.sim.duration});
    any_fixed = any_fixed || sc.law.type == "fixed-time";
    if (!o.quiet) {
      std::ostringstream s;
      s << sc.name << ": " << st["converged"].get<std::size_t>() << "/" << runs.size() << " settled";
      if (!st["settling_time_max"].is_null())
        s << ", settling time " << fmt(st["settling_time_min"].get<double>(), 4) << " .. "
          << fmt(st["settling_time_max"].get<double>(), 4) << " s";
      s << ", |z0| up to " << fmt(st["largest_settled_norm"].get<double>(), 3) << " settled";
      s << " (" << fmt(wall, 3) << " s wall, " << threads << " threads)\n";
      for (const auto& c : st["claims"])
        s << "  [" << (c["holds"].get<bool>() ? "ok" : "FAILS") << "] " << c["claim"].get<std::string>() << "\n";
      std::cout << s.str();
    }
  }
  if (any_fixed) hlines.emplace_back(kPaperFixedTimeBound, "paper: 8.5 s (Figure 6)");
  std::vector<std::string> warnings;
  std::vector<std::filesystem::path> pngs;
  if (!o.no_plots) {
    std::string title = "settling time (|z_i| < " + fmt(scs[0].sim.threshold) + ") against |z_0|";
    pngs = plot_sweep(series, dir, title, hlines, warnings);
  }
  if (!warnings.empty()) doc["output_warnings"] = warnings;
  write_json(dir / "sweep.json", doc);
  for (const auto& w : warnings) std::cerr << "hosm sweep: warning: " << w << "\n";
  if (!o.quiet) {
    std::cout << "wrote " << dir.string() << "/{";
    for (const auto& s : series) std::cout << s.csv << ", ";
    std::cout << "sweep.json";
    for (const auto& p : pngs) std::cout << ", " << p.filename().string();
    std::cout << "}\n";
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "Settling time against the initial condition (Figure 6): runs each scenario "
                                          "from many z0 in parallel; several scenarios are overlaid in one plot");
  cmd->add_option("scenarios", o->scenarios, "scenario YAML file(s) (perturbed chains of the same order)")->required();
  cmd->add_option("--out", o->out, "output folder (default renders/<name>/, or renders/sweep-<a>+<b>/ for several)");
  cmd->add_option("--seed", o->seed, "seed of the random directions")->capture_default_str();
  cmd->add_option("--count", o->count, "number of initial conditions")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads (0 = every core)")->check(CLI::Range(0, 4096))->capture_default_str();
  cmd->add_option("--min-mag", o->min_mag, "smallest |z0|")->check(positive_number())->capture_default_str();
  cmd->add_option("--max-mag", o->max_mag, "largest |z0|")->check(positive_number())->capture_default_str();
  cmd->add_option("--duration", o->duration, "simulated time per run (overrides sim.duration)")->check(positive_number());
  cmd->add_option("--stop-after-settled", o->stop_after,
                  "end a run once it has stayed in the band this long (0 = run the full duration; default: the "
                  "scenario's sim.stop_after_settled, or 2 s)")
      ->check(non_negative_number());
  cmd->add_flag("--no-plots", o->no_plots, "do not draw sweep.png");
  cmd->add_flag("--quiet", o->quiet, "no progress, no result lines");
  cmd->callback([o] { run_sweeps(*o); });
}

}  // namespace hosm::app
