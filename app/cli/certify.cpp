// hosm certify SCENARIO.yaml...: the measured settling time of each (perturbed-chain) scenario
// against its certified bound from the Lyapunov analysis, from the scenario's z0 and, with
// --sweep N, from N more initial conditions. The measured time must never exceed the bound;
// the report says how tight the bound is (measured / bound).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "analysis/certificate.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "report/atomic_file.hpp"
#include "report/progress.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain.hpp"

namespace hosm::app {
namespace {

using nlohmann::json;

struct CertifyOptions {
  std::vector<std::string> scenarios;
  int sweep = 0;
  std::uint64_t seed = 1;
  int samples = 20000;
  std::string out;
};

// Initial conditions for the sweep: magnitudes 10^[−2, 3] along random directions.
std::vector<std::vector<double>> sweep_points(int r, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<std::vector<double>> pts;
  for (int k = 0; k < n; ++k) {
    std::vector<double> z(static_cast<std::size_t>(r));
    double norm = 0;
    for (auto& x : z) {
      x = 2 * u01() - 1;
      norm += x * x;
    }
    const double mag = std::pow(10.0, -2.0 + 5.0 * (n > 1 ? static_cast<double>(k) / (n - 1) : 0.5));
    for (auto& x : z) x *= mag / std::sqrt(std::max(norm, 1e-300));
    pts.push_back(z);
  }
  return pts;
}

json certify_one(const std::string& file, const CertifyOptions& o) {
  ChainScenario sc = load_chain_scenario(file);
  if (sc.plant_type != "chain") throw InputError(file + ": certify handles perturbed-chain scenarios (plant.type: chain)");
  BuiltLaw law = build_scenario_law(sc);
  attach_law(sc, law);
  sc.sim.record = false;
  LevelSetOptions lo;
  lo.samples = o.samples;
  Certificate cert;
  try {
    cert = certify_law(sc.law, sc.z0, lo);
  } catch (const std::invalid_argument& e) {
    throw InputError(file + ": key 'law': " + e.what());
  }
  json rep;
  rep["scenario"] = sc.name;
  rep["file"] = file;
  rep["law"] = law.description;
  rep["certified"] = cert.certified;
  rep["basis"] = cert.reason;
  rep["analysis"] = cert.details;
  rep["threshold"] = sc.sim.threshold;
  std::vector<std::vector<double>> starts{sc.z0};
  if (o.sweep > 0)
    for (auto& z : sweep_points(sc.plant.r, o.sweep, o.seed)) starts.push_back(z);
  std::vector<json> rows(starts.size());
  Progress progress("certify " + sc.name, static_cast<double>(starts.size()));
  tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t k) {
    ChainSimOptions sim = sc.sim;
    sim.on_progress = nullptr;
    if (cert.certified) sim.duration = std::max(sim.duration, 1.2 * cert.bound_at(starts[k]) + 1.0);
    const ChainRunResult res = simulate_chain(*law.law, sc.plant, starts[k], sim);
    json row;
    row["z0"] = starts[k];
    row["measured"] = res.settling_time ? json(*res.settling_time) : json(nullptr);
    row["status"] = to_string(res.status);
    if (cert.certified) {
      const double b = cert.bound_at(starts[k]);
      row["bound"] = b;
      row["holds"] = res.settling_time.has_value() && *res.settling_time <= b;
      if (res.settling_time) row["ratio"] = *res.settling_time / b;
    }
    rows[k] = row;
    progress.add(1.0);
  });
  progress.finish();
  rep["runs"] = rows;
  if (cert.certified) {
    double worst = 0, best = 1e300;
    bool all = true;
    for (const auto& row : rows) {
      all = all && row["holds"].get<bool>();
      if (row.contains("ratio")) {
        worst = std::max(worst, row["ratio"].get<double>());
        best = std::min(best, row["ratio"].get<double>());
      }
    }
    rep["all_hold"] = all;
    rep["max_ratio"] = worst;
    rep["min_ratio"] = best;
  }
  return rep;
}

}  // namespace

void add_certify_command(CLI::App& app) {
  auto o = std::make_shared<CertifyOptions>();
  auto* cmd = app.add_subcommand("certify", "Measured settling time of perturbed-chain scenarios against the "
                                            "certified bound of the Lyapunov analysis (JSON on stdout, a table on stderr)");
  cmd->add_option("scenarios", o->scenarios, "scenario files (plant.type: chain)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--sweep", o->sweep, "also run N initial conditions, |z0| from 1e-2 to 1e3")->check(CLI::Range(0, 100000));
  cmd->add_option("--seed", o->seed, "seed of the sweep's directions")->capture_default_str();
  cmd->add_option("--samples", o->samples, "points per level-set check")->check(CLI::Range(100, 10000000))->capture_default_str();
  cmd->add_option("--out", o->out, "also write the JSON report to this file");
  cmd->callback([o] {
    json all = json::array();
    bool violated = false;
    for (const auto& f : o->scenarios) {
      json rep = certify_one(f, *o);
      violated = violated || (rep["certified"].get<bool>() && !rep["all_hold"].get<bool>());
      all.push_back(rep);
    }
    const std::string text = all.dump(2) + "\n";
    if (!o->out.empty()) write_atomically(o->out, [&](std::ostream& os) { os << text; });
    std::cout << text;
    std::cerr << std::left << std::setw(28) << "scenario" << std::setw(12) << "bound [s]" << std::setw(12)
              << "measured" << std::setw(10) << "ratio" << "verdict\n";
    for (const auto& rep : all) {
      const auto& first = rep["runs"][0];
      std::ostringstream bound, meas, ratio;
      if (first.contains("bound")) bound << std::setprecision(4) << first["bound"].get<double>();
      else bound << "none";
      if (first["measured"].is_null()) meas << "never";
      else meas << std::setprecision(4) << first["measured"].get<double>();
      if (first.contains("ratio")) ratio << std::setprecision(3) << first["ratio"].get<double>();
      std::string verdict = rep["certified"].get<bool>()
                                ? (rep["all_hold"].get<bool>() ? "holds" : "VIOLATED") +
                                      std::string(rep["runs"].size() > 1 ? " on all " + std::to_string(rep["runs"].size()) +
                                                                               " starts, ratio <= " +
                                                                               std::to_string(rep["max_ratio"].get<double>())
                                                                         : "")
                                : "not certified: " + rep["basis"].get<std::string>();
      std::cerr << std::setw(28) << rep["scenario"].get<std::string>() << std::setw(12) << bound.str() << std::setw(12)
                << meas.str() << std::setw(10) << ratio.str() << verdict << "\n";
    }
    if (violated) throw std::runtime_error("certify: a measured settling time exceeded its certified bound");
  });
}

}  // namespace hosm::app
