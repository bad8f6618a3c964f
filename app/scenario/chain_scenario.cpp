#include "scenario/chain_scenario.hpp"

#include <cctype>
#include <cmath>
#include <algorithm>
#include <filesystem>
#include <sstream>

#include "laws/law_yaml.hpp"

namespace hosm::app {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_signal_range(ChainScenario& sc, const std::string& what, const SignalSpec& s, double lo, double hi) {
  if (s.lower() < lo - 1e-12 || s.upper() > hi + 1e-12)
    sc.warnings.push_back(what + " = " + s.describe() + " ranges over [" + num(s.lower()) + ", " + num(s.upper()) +
                          "], outside the declared bounds [" + num(lo) + ", " + num(hi) +
                          "]: the robust law's guarantee (Theorem 4) does not cover this run");
}

}  // namespace

std::pair<double, double> law_period_kappas(const LawSpec& spec) {
  const double r = spec.r > 0 ? spec.r : 1;
  if (spec.type == "hong" || spec.type == "hm") return {spec.kappa, spec.kappa};
  if (spec.type == "bounded") return {-1.0 / r, spec.kappa};
  if (spec.type == "fixed-time") return {spec.kappa_far, spec.kappa};
  if (spec.type == "levant") return {-1.0 / r, -1.0 / r};
  return {0.0, 0.0};
}

bool law_is_switched(const LawSpec& spec) { return spec.type == "bounded" || spec.type == "fixed-time"; }

ChainScenario parse_chain_scenario(const YamlRef& root) {
  ChainScenario sc;
  sc.file = root.file;
  sc.root = root;
  if (!root.node.IsMap()) root.fail("a scenario file is a map with keys name, plant, law, sim");
  const YamlRef plant = root.child("plant");
  sc.plant_type = plant.get_string("type", std::string("chain"));
  if (sc.plant_type != "chain" && sc.plant_type != "mujoco")
    plant.child("type").fail("unknown plant type '" + sc.plant_type + "' (known: chain, mujoco)");

  sc.name = root.get_string("name", std::filesystem::path(root.file).stem().string());
  for (char c : sc.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      root.child("name").fail("use letters, digits, '-', '_' and '.' only (it names the output folder), got '" +
                              sc.name + "'");
  if (sc.name.empty() || sc.name == "." || sc.name == "..") root.fail("the scenario name is empty");
  sc.description = root.get_string("description", std::string());
  sc.paper = root.get_string("paper", std::string());
  if (sc.plant_type == "mujoco") return sc;  // the MuJoCo loader validates the rest

  root.check_keys({"name", "description", "paper", "plant", "law", "sim", "expect"});
  plant.check_keys({"type", "r", "z0", "phi", "gamma", "bounds"});
  const int r = plant.get_int("r");
  if (r < 1 || r > kMaxOrder) plant.child("r").fail("the chain order must be in 1.." + std::to_string(kMaxOrder));
  sc.plant.r = r;
  sc.z0 = plant.get_doubles("z0");
  if (static_cast<int>(sc.z0.size()) != r)
    plant.child("z0").fail("expected " + std::to_string(r) + " numbers (r = " + std::to_string(r) + "), got " +
                           std::to_string(sc.z0.size()));
  if (auto n = plant.maybe("phi")) sc.plant.phi = parse_signal(*n);
  if (auto n = plant.maybe("gamma")) sc.plant.gamma = parse_signal(*n);

  const YamlRef bounds = plant.child("bounds");
  bounds.check_keys({"gamma_m", "gamma_M", "phibar"});
  sc.bounds.gamma_m = get_positive(bounds, "gamma_m", std::nullopt);
  sc.bounds.gamma_M = get_positive(bounds, "gamma_M", std::nullopt);
  sc.bounds.phibar = bounds.get_double("phibar");
  if (sc.bounds.gamma_M < sc.bounds.gamma_m)
    bounds.child("gamma_M").fail("must be ≥ gamma_m = " + num(sc.bounds.gamma_m));
  if (sc.bounds.phibar < 0) bounds.child("phibar").fail("must be ≥ 0");
  check_signal_range(sc, "phi", sc.plant.phi, -sc.bounds.phibar, sc.bounds.phibar);
  check_signal_range(sc, "gamma", sc.plant.gamma, sc.bounds.gamma_m, sc.bounds.gamma_M);
  if (sc.plant.gamma.lower() <= 0)
    sc.warnings.push_back("gamma can reach " + num(sc.plant.gamma.lower()) + " ≤ 0: the control direction is lost");

  const YamlRef law = root.child("law");
  sc.law = parse_law(law, r);
  sc.law.r = r;
  sc.law.bounds = sc.bounds;

  const YamlRef sim = root.child("sim");
  sim.check_keys({"duration", "control_period", "adaptive", "threshold", "state_limit", "stop_after_settled",
                  "late_fraction", "max_rows"});
  ChainSimOptions& o = sc.sim;
  o.duration = get_positive(sim, "duration", std::nullopt);
  o.period.base = get_positive(sim, "control_period", std::nullopt);
  if (o.period.base > o.duration) sim.child("control_period").fail("is longer than the duration");
  o.period.r = r;
  const auto [kfar, knear] = law_period_kappas(sc.law);
  o.period.kappa[0] = kfar;
  o.period.kappa[1] = knear;
  o.period.time_scale = sc.law.tau > 0 ? sc.law.tau : 1.0;
  if (auto a = sim.maybe("adaptive")) {
    if (a->node.IsScalar()) {
      o.period.adaptive = a->as_bool();
      if (o.period.adaptive) a->fail("give {min_period: ..., max_period: ...} to turn the adaptive period on");
    } else {
      a->check_keys({"min_period", "max_period"});
      o.period.adaptive = true;
      o.period.min_period = get_positive(*a, "min_period", std::nullopt);
      o.period.max_period = get_positive(*a, "max_period", std::nullopt);
      if (o.period.max_period < o.period.min_period)
        a->child("max_period").fail("must be ≥ min_period = " + num(o.period.min_period));
      if (o.period.max_period > o.duration) a->child("max_period").fail("is longer than the duration");
    }
  }
  o.threshold = get_positive(sim, "threshold", 1e-4);
  o.state_limit = get_positive(sim, "state_limit", 1e12);
  o.stop_after_settled = sim.get_double("stop_after_settled", 0.0);
  if (o.stop_after_settled < 0) sim.child("stop_after_settled").fail("must be ≥ 0");
  o.late_fraction = sim.get_double("late_fraction", 0.9);
  if (!(o.late_fraction >= 0 && o.late_fraction < 1)) sim.child("late_fraction").fail("must be in [0, 1)");
  const int rows = sim.get_int("max_rows", 100000);
  if (rows < 10 || rows > 2000000) sim.child("max_rows").fail("must be in 10..2000000");
  o.max_rows = static_cast<std::size_t>(rows);
  for (std::size_t i = 0; i < sc.z0.size(); ++i)
    if (std::fabs(sc.z0[i]) > o.state_limit)
      plant.child("z0").fail("|z0_" + std::to_string(i + 1) + "| exceeds sim.state_limit = " + num(o.state_limit));

  if (auto e = root.maybe("expect")) {
    e->check_keys({"converged", "settling_time_max", "max_abs_u_max", "abs_u", "late_abs_u", "late_abs_u_rtol"});
    if (auto n = e->maybe("converged")) sc.expect.converged = n->as_bool();
    if (auto n = e->maybe("settling_time_max")) sc.expect.settling_time_max = n->as_double();
    if (auto n = e->maybe("max_abs_u_max")) sc.expect.max_abs_u_max = n->as_double();
    if (auto n = e->maybe("abs_u")) sc.expect.abs_u = n->as_double();
    if (auto n = e->maybe("late_abs_u")) sc.expect.late_abs_u = n->as_double();
    sc.expect.late_abs_u_rtol = e->get_double("late_abs_u_rtol", 0.02);
  }
  return sc;
}

BuiltLaw build_scenario_law(const ChainScenario& sc) {
  try {
    return build_law(sc.law);
  } catch (const std::invalid_argument& e) {
    const auto law = sc.root.maybe("law");
    if (law) law->fail(e.what());
    throw InputError(sc.file + ": key 'law': " + e.what());
  }
}

void attach_law(ChainScenario& sc, const BuiltLaw& law) {
  sc.sim.lyapunov = law.lyapunov.get();
  sc.sim.switched = law_is_switched(sc.law);
  // A row is about 24 characters per number: t, z_1..z_r, u, V, active.
  const std::size_t row = 24u * static_cast<std::size_t>(sc.plant.r + 4);
  sc.sim.max_rows = std::min(sc.sim.max_rows, std::size_t{18'000'000} / row);
}

ChainScenario load_chain_scenario(const std::string& file) { return parse_chain_scenario(load_yaml_file(file)); }

}  // namespace hosm::app
