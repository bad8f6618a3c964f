// hosm compare SCENARIO.yaml [--draws N] [--seed S] [--out DIR] [--threads T]
//   every law of the scenario on the same N plant draws; compare.csv/json/md and plots.
// hosm check SCENARIO.yaml [--draws N] [--seed S] [--threads T]
//   the scenario's `expect:` on every draw: exit 0 when all hold, 1 with one line per
//   violation (stdout), 2 on a bad scenario or option (one line on stderr naming file:line:key).
// The scenario format: compare/compare.hpp.
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "compare/compare.hpp"

namespace hosm::app {

namespace {

struct CompareCliOptions {
  std::string scenario;
  std::string out;
  int draws = 0;
  long long seed = -1;
  int threads = 0;
  bool no_plots = false;
  bool quiet = false;
};

void add_common(CLI::App* cmd, CompareCliOptions& o) {
  cmd->add_option("scenario", o.scenario, "MuJoCo scenario with laws: (see assets/scenarios/compare-*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--draws", o.draws, "number of plant draws (default: compare.draws, or expect.draws for check)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o.seed, "seed of the draws (default: plant.seed)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o.threads, "worker threads (default: every core)")->check(CLI::Range(1, 1024));
  cmd->add_flag("-q,--quiet", o.quiet, "no progress bar");
}

CompareOptions to_options(const CompareCliOptions& o, int default_draws) {
  CompareOptions c;
  c.draws = o.draws > 0 ? o.draws : default_draws;
  if (o.seed >= 0) c.seed = static_cast<std::uint64_t>(o.seed);
  c.threads = o.threads;
  c.progress = !o.quiet;
  return c;
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareCliOptions>();
  auto* cmd = app.add_subcommand("compare",
                                 "run every law of a MuJoCo scenario on the same plant draws (homogeneous laws vs "
                                 "PD baselines): compare.csv, compare.json, compare.md, plots");
  add_common(cmd, *o);
  cmd->add_option("--out", o->out, "output folder (default: renders/<scenario name>)");
  cmd->add_flag("--no-plots", o->no_plots, "skip the gnuplot figures");
  cmd->callback([o] {
    CompareScenario cs = load_compare_scenario(o->scenario);
    const CompareResult res = run_compare(cs, to_options(*o, cs.draws));
    const std::filesystem::path dir = o->out.empty() ? std::filesystem::path("renders") / cs.sc.name : std::filesystem::path(o->out);
    const auto warnings = write_compare_report(cs, res, dir, !o->no_plots);
    for (const auto& w : warnings) std::cerr << "hosm: warning: " << w << "\n";
    std::cout << "compared " << cs.laws.size() << " laws on " << res.draws.size() << " draws in " << res.wall_time
              << " s (" << res.threads << " threads); wrote " << (dir / "compare.md").string() << "\n";
  });
}

void add_check_command(CLI::App& app) {
  auto o = std::make_shared<CompareCliOptions>();
  auto* cmd = app.add_subcommand("check",
                                 "settling-time regression gate: run the scenario's expect: section on its draws; "
                                 "exit 0 if every draw meets it, 1 with one line per violation, 2 on bad input");
  add_common(cmd, *o);
  cmd->callback([o] {
    CompareScenario cs = parse_compare_scenario(load_yaml_file(o->scenario));
    if (!cs.expect) throw InputError(o->scenario + ": no 'expect:' section: nothing to check");
    bool any = !cs.expect->all.empty() || !cs.expect->per_law.empty();
    if (!any) throw InputError(cs.expect->where + ": no expectation given (e.g. settling_time_max: 3)");
    tune_baselines(cs);
    CompareOptions opt = to_options(*o, cs.expect->draws);
    opt.diagnostics = false;
    const CompareResult res = run_compare(cs, opt);
    const auto violations = check_expectations(cs, res);
    for (const auto& v : violations) std::cout << cs.sc.name << ": " << v << "\n";
    const std::size_t runs = cs.laws.size() * res.draws.size();
    // main() prints "hosm: error: <this>" and exits 1.
    if (!violations.empty())
      throw std::runtime_error("check failed: " + std::to_string(violations.size()) + " violation(s) in " +
                               std::to_string(runs) + " runs (" + std::to_string(cs.laws.size()) + " laws x " +
                               std::to_string(res.draws.size()) + " draws, seed " + std::to_string(res.seed) + ")");
    if (!o->quiet)
      std::cout << cs.sc.name << ": ok: " << cs.laws.size() << " laws x " << res.draws.size()
                << " draws meet every expectation (seed " << res.seed << ")\n";
  });
}

}  // namespace hosm::app
