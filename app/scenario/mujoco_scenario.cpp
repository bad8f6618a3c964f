#include "scenario/mujoco_scenario.hpp"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "laws/law_yaml.hpp"

#ifndef HOSM_SOURCE_DIR
#define HOSM_SOURCE_DIR "."
#endif

namespace hosm::app {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

const std::vector<std::string> kParamKeys = {"frictionloss", "damping", "armature", "mass", "gain"};

// nominal: absent keys keep the model's value; mass and gain must stay positive.
PlantParams parse_nominal(const std::optional<YamlRef>& node, PlantParams p) {
  if (!node) return p;
  node->check_keys(kParamKeys);
  p.frictionloss = get_non_negative(*node, "frictionloss", p.frictionloss);
  p.damping = get_non_negative(*node, "damping", p.damping);
  p.armature = get_non_negative(*node, "armature", p.armature);
  p.mass = get_positive(*node, "mass", p.mass);
  p.gain = get_positive(*node, "gain", p.gain);
  return p;
}

std::optional<Range> parse_range(const YamlRef& parent, const std::string& key, bool strictly_positive) {
  const auto node = parent.maybe(key);
  if (!node) return std::nullopt;
  const std::vector<double> v = node->as_doubles();
  if (v.size() != 2) node->fail("expected [min, max]");
  if (v[0] > v[1]) node->fail("min " + num(v[0]) + " is above max " + num(v[1]));
  if (strictly_positive ? !(v[0] > 0) : v[0] < 0) node->fail(strictly_positive ? "must be > 0" : "must be >= 0");
  return Range{v[0], v[1]};
}

ParamRanges parse_ranges(const std::optional<YamlRef>& node) {
  ParamRanges r;
  if (!node) return r;
  node->check_keys(kParamKeys);
  r.frictionloss = parse_range(*node, "frictionloss", false);
  r.damping = parse_range(*node, "damping", false);
  r.armature = parse_range(*node, "armature", false);
  r.mass = parse_range(*node, "mass", true);
  r.gain = parse_range(*node, "gain", true);
  return r;
}

StateLimits parse_limits(const std::optional<YamlRef>& node) {
  StateLimits l;
  if (!node) return l;
  node->check_keys({"position", "velocity", "acceleration", "control"});
  l.position = get_positive(*node, "position", l.position);
  l.velocity = get_positive(*node, "velocity", l.velocity);
  l.acceleration = get_positive(*node, "acceleration", l.acceleration);
  l.control = get_positive(*node, "control", l.control);
  return l;
}

PlantBounds parse_bounds(const YamlRef& node) {
  node.check_keys({"gamma_m", "gamma_M", "phibar"});
  PlantBounds b;
  b.gamma_m = get_positive(node, "gamma_m", std::nullopt);
  b.gamma_M = get_positive(node, "gamma_M", std::nullopt);
  b.phibar = get_non_negative(node, "phibar", 0.0);
  if (b.gamma_M < b.gamma_m) node.child("gamma_M").fail("must be >= gamma_m = " + num(b.gamma_m));
  return b;
}

std::string scenario_name(const YamlRef& root) {
  const std::string name = root.get_string("name", std::filesystem::path(root.file).stem().string());
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      root.child("name").fail("use letters, digits, '-', '_' and '.' only (it names the output folder), got '" + name +
                              "'");
  if (name.empty() || name == "." || name == "..") root.fail("the scenario name is empty");
  return name;
}

void parse_sim(const YamlRef& root, MujocoScenario& sc) {
  const auto sim = root.maybe("sim");
  if (!sim) return;
  sim->check_keys({"duration", "control_period", "timestep", "threshold", "record_period"});
  auto& s = sc.sim;
  s.duration = get_positive(*sim, "duration", s.duration);
  s.control_period = get_positive(*sim, "control_period", s.control_period);
  s.threshold = get_positive(*sim, "threshold", s.threshold);
  if (sim->has("timestep")) s.timestep = get_positive(*sim, "timestep", std::nullopt);
  if (s.timestep > 0) sc.model->opt.timestep = s.timestep;
  const double h = sc.model->opt.timestep;
  // The hold is sampled at step starts: the period has to be a whole number of steps.
  const double steps = s.control_period / h;
  if (std::fabs(steps - std::round(steps)) > 1e-6 * steps || std::round(steps) < 1)
    sim->child("control_period").fail("must be a multiple of the physics timestep " + num(h) + " s");
  if (s.duration > 600) sim->child("duration").fail("at most 600 s");
  // Recorded samples are every n-th control update; the default keeps the CSV at 1 kHz.
  s.record_period = std::max(s.control_period, sim->has("record_period") ? get_positive(*sim, "record_period", std::nullopt)
                                                                          : s.record_period);
}

void parse_video(const YamlRef& root, MujocoScenario& sc) {
  const auto v = root.maybe("video");
  if (!v) return;
  if (v->node.IsScalar()) {
    sc.video.enabled = v->as_bool();
    return;
  }
  v->check_keys({"enabled", "width", "height", "fps", "frames"});
  auto& o = sc.video;
  o.enabled = v->get_bool("enabled", true);
  o.width = v->get_int("width", o.width);
  o.height = v->get_int("height", o.height);
  o.fps = v->get_int("fps", o.fps);
  o.frames = v->get_bool("frames", false);
  auto even_in = [&](const char* key, int value, int lo, int hi) {
    if (value < lo || value > hi || value % 2 != 0)
      v->child(key).fail("must be an even number in " + std::to_string(lo) + ".." + std::to_string(hi));
  };
  even_in("width", o.width, 64, 3840);
  even_in("height", o.height, 64, 2160);
  if (o.fps < 1 || o.fps > 240) v->child("fps").fail("must be in 1..240");
}

LawSpec parse_one_law(const YamlRef& node, int r, std::string& where) {
  where = node.where();
  LawSpec spec = parse_law(node, r);
  spec.r = r;
  return spec;
}

}  // namespace

bool is_mujoco_scenario(const YamlRef& root) {
  if (!root.node.IsMap() || !root.has("plant")) return false;
  const YAML::Node plant = root.node["plant"];
  return plant.IsMap() && plant["type"] && plant["type"].IsScalar() && plant["type"].Scalar() == "mujoco";
}

std::filesystem::path resolve_model_path(const std::string& model, const std::string& scenario_file) {
  const std::filesystem::path p(model);
  if (p.is_absolute()) return p;
  const auto beside = std::filesystem::path(scenario_file).parent_path() / p;
  if (std::filesystem::exists(beside)) return beside;
  return std::filesystem::path(HOSM_SOURCE_DIR) / p;
}

MujocoScenario parse_mujoco_scenario(const YamlRef& root) {
  if (!root.node.IsMap()) root.fail("a scenario file is a map with keys name, plant, law, sim");
  // laws, compare, expect: read by `hosm compare` / `hosm check` (app/compare/compare.hpp).
  root.check_keys({"name", "description", "paper", "plant", "law", "compare_with", "sim", "video", "plots", "laws",
                   "compare", "expect"});
  MujocoScenario sc;
  sc.file = root.file;
  sc.name = scenario_name(root);
  sc.description = root.get_string("description", std::string());

  const YamlRef plant = root.child("plant");
  plant.check_keys({"type", "model", "reference", "initial", "nominal", "ranges", "seed", "disturbance", "limits",
                    "bounds"});
  if (plant.get_string("type") != "mujoco") plant.child("type").fail("expected 'mujoco' for a MuJoCo plant");
  const YamlRef model = plant.child("model");
  sc.model_path = resolve_model_path(model.as_string(), root.file);
  if (!std::filesystem::exists(sc.model_path))
    model.fail("model file not found: '" + model.as_string() + "' (looked beside the scenario and in " +
               std::string(HOSM_SOURCE_DIR) + ")");
  try {
    sc.model = load_model(sc.model_path);
    sc.layout = inspect_plant(sc.model.get(), sc.model_path.string());
  } catch (const InputError& e) {
    model.fail(e.what());
  }
  sc.reference = plant.get_double("reference", 0.0);
  if (auto init = plant.maybe("initial")) {
    init->check_keys({"position", "velocity"});
    sc.initial_position = init->get_double("position", 0.0);
    sc.initial_velocity = init->get_double("velocity", 0.0);
  }
  sc.nominal = parse_nominal(plant.maybe("nominal"), model_params(sc.model.get(), sc.layout));
  sc.ranges = parse_ranges(plant.maybe("ranges"));
  const int seed = plant.get_int("seed", 0);
  if (seed < 0) plant.child("seed").fail("must be >= 0");
  sc.seed = static_cast<std::uint64_t>(seed);
  if (auto dist = plant.maybe("disturbance")) {
    dist->check_keys({"phi", "gamma"});
    if (auto n = dist->maybe("phi")) sc.disturbance.phi = parse_signal(*n);
    if (auto n = dist->maybe("gamma")) {
      sc.disturbance.gamma = parse_signal(*n);
      if (sc.disturbance.gamma.lower() <= 0)
        n->fail("the input gain must stay positive, it can reach " + num(sc.disturbance.gamma.lower()));
    }
  }
  sc.limits = parse_limits(plant.maybe("limits"));
  if (auto b = plant.maybe("bounds")) sc.explicit_bounds = parse_bounds(*b);
  if (std::fabs(sc.initial_position - sc.reference) > sc.limits.position)
    plant.child("initial").fail("the initial |s| is beyond limits.position");

  const int r = sc.layout.order;
  if (root.has("law") || !root.has("laws")) sc.law = parse_one_law(root.child("law"), r, sc.law_where);
  else sc.law_where = root.child("laws").where() + " (a scenario with 'laws:' runs with `hosm compare` or `hosm check`)";
  if (auto c = root.maybe("compare_with")) sc.compare = parse_one_law(*c, r, sc.compare_where);
  parse_sim(root, sc);
  parse_video(root, sc);
  sc.plots = root.get_bool("plots", false);
  return sc;
}

}  // namespace hosm::app
