// Bad input of every kind, across every command: each case must exit with its code (2 for bad
// input), print exactly one line on stderr that names the file:line:key or the option, print
// nothing on stdout, and leave no output behind (the working folder holds only the inputs).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kSrc = HOSM_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scenario(const std::string& name) { return slurp(kSrc + "/assets/scenarios/" + name); }

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' not in the scenario";
  else s.replace(at, from.size(), to);
  return s;
}

// A bomb of 2 KB: nine levels of ten aliases each expand to 10^9 nodes.
std::string alias_bomb() {
  std::string s = "x0: &a0 {type: sum, terms: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}\n";
  for (int i = 1; i <= 8; ++i) {
    s += "x" + std::to_string(i) + ": &a" + std::to_string(i) + " {type: sum, terms: [";
    for (int k = 0; k < 10; ++k) s += (k ? ", *a" : "*a") + std::to_string(i - 1);
    s += "]}\n";
  }
  return s + replace(scenario("paper-hong-k-0.25.yaml"), "  phi: {type: sin, amplitude: 1, omega: 1}", "  phi: *a8");
}

struct Case {
  std::string what;      // for the failure message
  std::string args;      // after `hosm`; {f} is the scenario file, {d} the working folder
  std::string text;      // the input file (written to {f}, s.yaml unless `file` says) — empty: none
  std::vector<std::string> says;  // what the one line on stderr must contain ({f} allowed)
  int code = 2;
  std::string file = "s.yaml";    // the name of the input file {f}
};

std::vector<Case> cases() {
  const std::string paper = scenario("paper-hong-k-0.25.yaml");
  const std::string arm = scenario("arm-hong.yaml");
  const std::string cmp = scenario("compare-arm-joint.yaml");
  const std::string cart = scenario("compare-cart.yaml");
  const std::string armc = scenario("compare-arm.yaml");
  const std::string arm2 = scenario("compare-arm2.yaml");
  const std::string cart_drive = "drive: {type: voltage, supply_voltage: 24, current_limit: 12}";
  const std::string arm_drive = "drive: {type: current, current_limit: 8, supply_voltage: 24}";
  const std::string cart_friction = "friction: {model: stick, breakaway: 1.5, stribeck_velocity: 0.01, stick_velocity: 5.0e-4}";
  const std::string S = kSrc + "/assets/scenarios/";
  std::vector<Case> c = {
      // eval, analyze, tune: options
      {"unknown law", "eval --law nope --r 3 --gains 1,3,10 --state 1,0,0", "", {"--law"}},
      {"kappa out of range", "eval --law hong --r 3 --kappa 0.5 --gains 1,3,10 --state 1,0,0", "", {"--kappa"}},
      {"kappa not a number", "eval --law hong --r 3 --kappa a/b --gains 1,3,10 --state 1,0,0", "", {"--kappa"}},
      {"gains count", "eval --law hong --r 3 --gains 1,3 --state 1,0,0", "", {"--gains"}},
      {"state count", "eval --law hong --r 3 --gains 1,3,10 --state 1,0", "", {"--state"}},
      {"state NaN", "eval --law hong --r 3 --gains 1,3,10 --state nan,0,0", "", {"--state"}},
      {"level negative", "eval --law fixed-time --r 3 --kappa -1/4 --gains 1,3,10 --state 1,0,0 --level -1", "", {"--level"}},
      {"level zero", "eval --law fixed-time --r 3 --kappa -1/4 --gains 1,3,10 --state 1,0,0 --level 0", "", {"--level"}},
      {"level NaN", "eval --law bounded --r 3 --kappa -1/4 --gains 1,3,10 --state 1,0,0 --level nan", "", {"--level"}},
      {"level on a plain law", "eval --law hong --r 3 --gains 1,3,10 --state 1,0,0 --level 1", "", {"--level"}},
      {"c below max p_i", "eval --law hm --r 3 --kappa -0.2 --c 0.5 --gains 1,3,10 --state 1,0,0", "", {"--c"}},
      {"order zero", "eval --law hong --r 0 --gains 1 --state 1", "", {"--r"}},
      {"gamma_m zero", "eval --law hong --r 2 --gains 1,2 --state 1,0 --robust --gamma-m 0", "", {"--gamma-m"}},
      {"tau negative", "eval --law hong --r 2 --gains 1,2 --state 1,0 --tau -2", "", {"--tau"}},
      {"analyze samples", "analyze --law hong --r 3 --gains 1,3,10 --samples 5", "", {"--samples"}},
      {"analyze unwritable out", "analyze --law hong --r 2 --gains 1,2 --out /proc/nope/a.json", "", {"--out"}},
      {"tune kappa", "tune --law hong --r 3 --kappa 0.9", "", {"--kappa"}},
      {"tune margin", "tune --method induction --law hong --r 3 --kappa -1/4 --margin 0.5", "", {"--margin"}},
      {"tune joint margin", "tune --law hong --r 3 --kappa -1/4 --margin 0", "", {"--margin"}},
      {"tune method", "tune --method guess --law hong --r 3 --kappa -1/4", "", {"--method"}},
      {"tune joint positive kappa", "tune --law hong --r 3 --kappa 1/4", "", {"--kappa"}},
      {"tune joint c", "tune --law hm --r 3 --kappa -1/4 --c 2", "", {"--c"}},
      {"tune l-max", "tune --law hong --r 3 --kappa -1/4 --l-max 1e20", "", {"--l-max"}},
      {"tune samples", "tune --law hong --r 3 --kappa -1/4 --samples 5", "", {"--samples"}},
      {"tune max-evaluations", "tune --law hong --r 3 --kappa -1/4 --max-evaluations 0", "", {"--max-evaluations"}},
      {"tune time-budget", "tune --law hong --r 3 --kappa -1/4 --time-budget -1", "", {"--time-budget"}},
      {"tune kappa-steps", "tune --law hong --r 3 --kappa -1/4 --kappa-steps x", "", {"--kappa-steps"}},
      {"tune start-margin range", "tune --law hong --r 3 --kappa -1/4 --start-margin 0", "", {"--start-margin"}},
      {"tune start-margin induction", "tune --method induction --law hong --r 3 --kappa -1/4 --start-margin 0.3", "", {"--start-margin"}},
      {"tune unwritable out", "tune --law hong --r 2 --kappa -1/3 --out /proc/nope/g.yaml", "", {"--out"}},
      {"analyze interval-check", "analyze --law hong --r 3 --kappa -1/4 --gains 1,3,10 --interval-check maybe", "", {"--interval-check"}},
      {"analyze interval-boxes", "analyze --law hong --r 3 --kappa -1/4 --gains 1,3,10 --interval-boxes 0", "", {"--interval-boxes"}},
      {"stage weights count", "analyze --law hong --r 3 --kappa -1/4 --gains 1,3,10 --stage-weights 1 1", "", {"--stage-weights"}},
      {"stage weight zero", "analyze --law hm --r 3 --kappa -1/4 --gains 1,3,10 --stage-weights 1 0 1", "", {"--stage-weights"}},
      {"stage weights on levant", "analyze --law levant --r 2 --gains 1,2 --stage-weights 1 1", "", {"--stage-weights"}},
      {"stage weights with input limit",
       "analyze --law hm --r 2 --kappa -1/3 --gains 1,2 --stage-weights 1 2 --input-limit 5", "", {"--input-limit"}},
      {"weighted tune two kappas", "tune --method weighted --law hm --r 3 --kappa -1/4,-1/3", "", {"--kappa"}},
      {"weighted tune kappa zero", "tune --method weighted --law hm --r 3 --kappa 0", "", {"--kappa"}},
      {"weighted tune kappa-steps", "tune --method weighted --law hm --r 3 --kappa -1/4 --kappa-steps 3", "", {"--kappa-steps"}},
      {"weight decades on joint", "tune --law hm --r 3 --kappa -1/4 --weight-decades 3", "", {"--weight-decades"}},
      {"start on the induction", "tune --method induction --law hm --r 3 --kappa -1/4 --start weighted", "", {"--start"}},
      {"start unknown", "tune --law hm --r 3 --kappa -1/4 --start middle", "", {"--start"}},
      {"weighted start two kappas", "tune --law hm --r 5 --kappa -1/6,-1/7", "", {"--kappa"}},
      {"weighted start and start-margin", "tune --law hm --r 3 --kappa -1/4 --start weighted --start-margin 0.3", "",
       {"--start-margin"}},
      // files
      {"missing scenario", "run {d}/missing.yaml", "", {"missing.yaml", "no such file"}},
      {"a folder as the scenario", "run " + kSrc + "/assets/scenarios", "", {"is a folder"}},
      {"YAML syntax", "run {f}", "name: x\nplant: {type: chain\n  r: [\n", {"{f}:", "YAML syntax error"}},
      {"empty file", "run {f}", "\n", {"{f}", "empty"}},
      {"not a map", "run {f}", "- 1\n- 2\n", {"{f}", "expected a map"}},
      {"duplicate key", "run {f}", replace(paper, "  duration: 20", "  duration: 20\n  duration: 5"),
       {"{f}:", "duplicate key 'duration'"}},
      {"second document", "run {f}", paper + "---\nname: other\n", {"{f}:", "second YAML document"}},
      {"non-scalar key", "run {f}", "name: a\n? [x, y]\n: 3\n", {"{f}:2", "plain name"}},
      {"alias bomb", "run {f}", alias_bomb(), {"{f}", "expands to more than"}},
      {"unknown key", "run {f}", replace(paper, "  kappa: -1/4", "  kapa: -1/4"), {"{f}:", "law.kapa", "unknown key"}},
      {"long name", "run {f}", replace(paper, "name: paper-hong-k-0.25", "name: " + std::string(300, 'a')),
       {"{f}:", "key 'name'", "300 characters"}},
      {"name with a path", "run {f}", replace(paper, "name: paper-hong-k-0.25", "name: ../evil"), {"{f}:", "key 'name'"}},
      {"square period 1e-20", "run {f}",
       replace(paper, "  phi: {type: sin, amplitude: 1, omega: 1}", "  phi: {type: square, amplitude: 1, period: 1e-20}"),
       {"{f}:", "plant.phi.period"}},
      {"jumps within a period", "run {f}",
       replace(paper, "  phi: {type: sin, amplitude: 1, omega: 1}", "  phi: {type: square, amplitude: 1, period: 1e-8}"),
       {"{f}", "plant.phi", "64 times"}},
      {"noise hold", "run {f}",
       replace(paper, "  phi: {type: sin, amplitude: 1, omega: 1}", "  phi: {type: noise, amplitude: 1, hold: 1e-12}"),
       {"{f}:", "plant.phi.hold"}},
      {"huge duration", "run {f}", replace(paper, "  duration: 20", "  duration: 1e9"), {"{f}:", "sim.duration"}},
      {"period longer than the run", "run {f}", replace(paper, "  control_period: 1e-3", "  control_period: 30"),
       {"{f}:", "sim.control_period"}},
      {"phibar missing", "run {f}", replace(paper, "gamma_M: 4, phibar: 1}", "gamma_M: 4}"),
       {"{f}:", "plant.bounds", "phibar"}},
      {"gains count in file", "run {f}", replace(paper, "gains: [1, 3, 10]", "gains: [1, 3]"), {"{f}:", "law.gains"}},
      {"stage weights count in file", "run {f}", replace(paper, "gains: [1, 3, 10]", "gains: [1, 3, 10]\n  stage_weights: [1, 1]"),
       {"{f}:", "law.stage_weights", "3 weights"}},
      {"stage weight negative in file", "run {f}",
       replace(paper, "gains: [1, 3, 10]", "gains: [1, 3, 10]\n  stage_weights: [1, -2, 1]"), {"{f}:", "law.stage_weights"}},
      {"NaN in file", "run {f}", replace(paper, "z0: [1, 0, 0]", "z0: [.nan, 0, 0]"), {"{f}:", "plant.z0"}},
      {"draws on a chain", "run {f}", paper + "compare: {draws: 5}\n", {"{f}:", "nothing to draw"}},
      {"late_abs_u_rtol alone", "run {f}",
       replace(scenario("paper-fixed-time.yaml"), "  converged: true", "  converged: true\n  late_abs_u_rtol: 0.1"),
       {"{f}:", "needs late_abs_u"}},
      {"video on a chain", "run {f}", paper + "video: {enabled: true}\n", {"{f}:", "key 'video'", "MuJoCo"}},
      // options that change the scenario
      {"--set unknown key", "run {f} --set sim.durtion=2", paper, {"--set sim.durtion=2", "sim.durtion"}},
      {"--set without =", "run {f} --set sim.duration", paper, {"--set"}},
      {"--set bad value", "run {f} --set sim.duration=abc", paper, {"--set sim.duration=abc", "expected a finite number"}},
      {"--period negative", "run {f} --period -1", paper, {"--period"}},
      {"--min-period on MuJoCo", "run " + S + "arm-hong.yaml --min-period 1e-4", "", {"--min-period", "chain"}},
      {"--period not a multiple of the timestep", "run " + S + "arm-hong.yaml --period 3e-4", "",
       {"--period", "multiple of the physics timestep"}},
      // output folders
      {"--out uncreatable", "run {f} --out /proc/nope/x", paper, {"--out"}},
      {"--out name too long", "run {f} --out {d}/" + std::string(300, 'b'), paper, {"--out", "longer than"}},
      {"--out is a folder of the user's", "run {f} --out {d}/mine", paper, {"--out", "refusing to replace"}},
      {"--out is .", "run {f} --out .", paper, {"--out"}},
      // MuJoCo scenarios
      {"missing model", "run {f}", replace(arm, "model: models/arm_joint.xml", "model: models/nope.xml"), {"{f}:", "plant.model", "nope.xml"}},
      {"unknown actuator", "run {f}", replace(arm, "  type: mujoco", "  type: mujoco\n  actuator: nope"),
       {"{f}:", "no actuator named 'nope'"}},
      {"reference NaN", "run {f}", replace(arm, "reference: 1.0", "reference: .nan"), {"{f}:", "plant.reference"}},
      {"bad range", "run {f}", replace(cmp, "mass: [0.8, 1.2]", "mass: [1.2, 0.8]"), {"{f}:", "plant.ranges.mass"}},
      // physical drives (plant/physics_spec.hpp)
      {"drive key typo", "run {f}", replace(cart, cart_drive, "drive: {type: voltage, suply_voltage: 24}"),
       {"{f}:", "plant.drive", "suply_voltage"}},
      {"drive type unknown", "run {f}", replace(cart, cart_drive, "drive: {type: hydraulic}"), {"{f}:", "plant.drive.type", "hydraulic"}},
      {"voltage drive on a current actuator", "run {f}", replace(armc, arm_drive, "drive: {type: voltage}"),
       {"{f}:", "plant.drive.type", "not a DC motor"}},
      {"current drive on a DC motor", "run {f}", replace(cart, cart_drive, "drive: {type: current, current_limit: 5}"),
       {"{f}:", "plant.drive.type", "its drive is voltage"}},
      {"supply negative", "run {f}", replace(cart, "supply_voltage: 24", "supply_voltage: -24"),
       {"{f}:", "plant.drive.supply_voltage"}},
      {"current limit zero", "run {f}", replace(armc, "current_limit: 8", "current_limit: 0"), {"{f}:", "plant.drive.current_limit"}},
      {"friction model unknown", "run {f}", replace(cart, "model: stick", "model: sticky"), {"{f}:", "plant.friction.model", "sticky"}},
      {"breakaway below Coulomb", "run {f}", replace(cart, "breakaway: 1.5", "breakaway: 0.5"), {"{f}:", "plant.friction.breakaway"}},
      {"stick key on MuJoCo friction", "run {f}", replace(cart, cart_friction, "friction: {model: mujoco, breakaway: 1.5}"),
       {"{f}:", "plant.friction.breakaway", "stick only"}},
      {"stick band above the Stribeck velocity", "run {f}", replace(cart, "stick_velocity: 5.0e-4", "stick_velocity: 0.05"),
       {"{f}:", "plant.friction", "stick_velocity must be below"}},
      {"load key typo", "run {f}", replace(cart, "  seed: 7", "  seed: 7\n  load: {stepp: {time: 1, value: 2}}"),
       {"{f}:", "plant.load", "stepp"}},
      {"cogging periods zero", "run {f}", replace(cart, "  seed: 7", "  seed: 7\n  load: {cogging: {amplitude: 0.01, periods: 0}}"),
       {"{f}:", "plant.load.cogging.periods"}},
      {"payload body missing", "run {f}", replace(armc, "payload: {body: payload", "payload: {body: nope"),
       {"{f}:", "plant.payload.body", "no body named 'nope'"}},
      {"payload range without its mass", "run {f}", replace(armc, "range: [0, 1]", "range: [0.6, 1]"),
       {"{f}:", "plant.payload.range", "nominal mass"}},
      {"payload change typo", "run {f}", replace(armc, "change: {time: 2.5, mass: 1.0}", "change: {time: 2.5, mas: 1.0}"),
       {"{f}:", "plant.payload.change", "mas"}},
      {"resistance without a drive", "run {f}", replace(arm, "mass: 1.0, gain: 1.0}", "mass: 1.0, gain: 1.0, resistance: 0.5}"),
       {"{f}:", "plant.nominal.resistance", "drive"}},
      {"inductance of a current drive", "run {f}", replace(armc, "gain: 1.0, resistance: 0.5}", "gain: 1.0, resistance: 0.5, inductance: 1e-3}"),
       {"{f}:", "plant.nominal.inductance", "current drive"}},
      {"input disturbance with derived physical bounds", "run {f}", replace(armc, "  seed: 21", "  seed: 21\n  disturbance: {phi: 1}"),
       {"{f}:", "plant.disturbance", "derived without"}},
      {"mass range on the current arm", "run {f}", replace(armc, "gain: [0.9, 1.1]", "gain: [0.9, 1.1]\n    mass: [0.8, 1.2]"),
       {"{f}:", "ranges.mass"}},
      {"feedforward gravity on a voltage drive", "run {f}",
       replace(cart, "    feedforward: electrical\n    discretization: implicit\n    label: HOSM Hong implicit",
               "    feedforward: gravity\n    discretization: implicit\n    label: HOSM Hong implicit"),
       {"{f}:", "laws[0].feedforward", "current drive"}},
      {"feedforward electrical on a current drive", "run {f}", replace(armc, "feedforward: gravity", "feedforward: electrical"),
       {"{f}:", "laws[2].feedforward", "voltage drive"}},
      {"feedforward unknown", "run {f}", replace(armc, "feedforward: gravity", "feedforward: magic"), {"{f}:", "laws[2].feedforward", "magic"}},
      {"feedforward without a drive", "run {f}", replace(arm, "  label: HOSM Hong", "  label: HOSM Hong\n  feedforward: gravity"),
       {"{f}:", "law.feedforward", "ideal actuator"}},
      {"cascade with gains", "run {f}", replace(armc, "  - type: cascade-pid\n", "  - type: cascade-pid\n    gains: [1, 2]\n"),
       {"{f}:", "laws[2]", "gains"}},
      {"cascade key on a homogeneous law", "run {f}", replace(armc, "    tau: 2\n    label: HOSM Hong\n", "    tau: 2\n    a: 3\n    label: HOSM Hong\n"),
       {"{f}:", "laws[1].a", "cascade-pid only"}},
      {"cascade without a drive", "run {f}", replace(arm, "  type: hong\n  kappa: -1/4\n  gains: [1, 2]\n  tau: 4\n  robust: true\n", "  type: cascade-pid\n"),
       {"{f}:", "law.type", "drive"}},
      {"cascade anti-windup unknown", "run {f}", replace(armc, "  - type: cascade-pid\n", "  - type: cascade-pid\n    anti_windup: magic\n"),
       {"{f}:", "laws[2].anti_windup", "magic"}},
      {"cascade symmetric optimum a <= 1", "run {f}", replace(armc, "  - type: cascade-pid\n", "  - type: cascade-pid\n    a: 1\n"),
       {"{f}:", "laws[2].a"}},
      {"same_peak_command without drives", "run {f}", replace(cmp, "rule: same_peak_u", "rule: same_peak_command"),
       {"{f}:", "laws[2].rule", "drives"}},
      {"a channel without a drive beside one with", "run {f}",
       replace(arm2,
               "      drive: {type: current, current_limit: 8, supply_voltage: 24}\n      friction: {model: stick}\n"
               "      nominal: {resistance: 0.5}\n"
               "      ranges: {frictionloss: [0.3, 0.7], damping: [0.2, 0.4], gain: [0.9, 1.1], resistance: [0.4, 0.6]}",
               "      bounds: {gamma_m: 1, gamma_M: 2, phibar: 1}"),
       {"{f}:", "plant", "every channel"}},
      {"coupled channels with different feed-forward", "run {f}",
       replace(arm2, "      - {type: hong, kappa: -1/4, gains: [1, 2], tau: 2, discretization: implicit}",
               "      - {type: hong, kappa: -1/4, gains: [1, 2], tau: 2, discretization: implicit, feedforward: gravity}"),
       {"{f}:", "laws[0].channels[1]", "same feedforward"}},
      {"negative drive quantity in expect", "run {f}", scenario("demo.yaml") + "expect: {saturated_time_max: -1}\n", {"{f}:", "expect.saturated_time_max"}},
      {"--input-limit zero", "analyze --law hong --r 2 --kappa -1/4 --gains 1,2 --input-limit 0", "", {"--input-limit"}},
      {"tune --state without --input-limit", "tune --law hong --r 2 --kappa -1/4 --state 1,0", "", {"--state", "--input-limit"}},
      {"tune --input-limit state count", "tune --law hong --r 2 --kappa -1/4 --input-limit 5 --state 1,0,0", "", {"--state"}},
      // sweep, certify, compare, check, demo
      {"sensing on a chain", "run {f}", paper + "sensing: {velocity: {}}\n", {"{f}:", "key 'sensing'", "MuJoCo"}},
      {"sensing leaves the velocity unknown", "run {f}", arm + "sensing: {position: {quantization: 1e-4}}\n",
       {"{f}:", "key 'sensing'", "neither measured nor estimated"}},
      {"sensed electrical feed-forward without a current sensor", "run {f}",
       cart + "sensing: {estimator: {type: levant, order: 2, lipschitz: 4.2e4}}\n",
       {"{f}:", "key 'sensing'", "feedforward: electrical", "current sensor"}},
      {"sensing delay too long", "run {f}", arm + "sensing: {position: {delay: 1000}, velocity: {}}\n",
       {"{f}:", "sensing.position.delay"}},
      {"sensing estimator unknown", "compare {f}", cmp + "sensing: {estimator: {type: kalman, order: 1}}\n",
       {"{f}:", "sensing.estimator.type"}},
      {"sensing estimator order 0", "run {f}", arm + "sensing: {estimator: {type: levant, order: 0, lipschitz: 5}}\n",
       {"{f}:", "sensing.estimator.order"}},
      {"current-aided acceleration on an r = 2 chain", "run {f}",
       arm + "sensing: {current: {}, estimator: {type: levant, order: 1, lipschitz: 5, acceleration_from_current: {bandwidth: 10}}}\n",
       {"{f}:", "sensing.estimator.acceleration_from_current", "order 2"}},
      {"current-aided acceleration bandwidth 0", "run {f}",
       cart + "sensing: {current: {}, estimator: {type: levant, order: 2, lipschitz: 4.2e4, acceleration_from_current: {bandwidth: 0}}}\n",
       {"{f}:", "sensing.estimator.acceleration_from_current.bandwidth"}},
      {"current-aided acceleration unknown key", "run {f}",
       cart + "sensing: {current: {}, estimator: {type: levant, order: 2, lipschitz: 4.2e4, acceleration_from_current: {bandwith: 5}}}\n",
       {"{f}:", "bandwith"}},
      {"current-aided acceleration gain 0", "run {f}",
       cart + "sensing: {current: {}, estimator: {type: levant, order: 2, lipschitz: 4.2e4, acceleration_from_current: {bandwidth: 5, gain: 0}}}\n",
       {"{f}:", "sensing.estimator.acceleration_from_current.gain"}},
      {"current-aided acceleration of order 1", "run {f}",
       cart + "sensing: {current: {}, estimator: {type: levant, order: 1, lipschitz: 4.2e4, acceleration_from_current: {bandwidth: 5}}}\n",
       {"{f}:", "sensing.estimator.acceleration_from_current", "order >= 2"}},
      {"--set sensing noise negative", "run {f} --set sensing.position.noise=-1",
       arm + "sensing: {velocity: {}}\n", {"--set sensing.position.noise=-1"}},
      {"sweep count", "sweep {f} --count 0", paper, {"--count"}},
      {"sweep a MuJoCo plant", "sweep " + S + "arm-hong.yaml", "", {"plant.type"}},
      {"sweep beyond the state limit", "sweep {f} --max-mag 1e20", paper, {"--max-mag"}},
      {"certify a MuJoCo plant", "certify " + S + "arm-hong.yaml", "", {"plant.type"}},
      {"compare draws", "compare {f} --draws 0", cmp, {"--draws"}},
      {"compare threads", "compare {f} --threads 0", cmp, {"--threads"}},
      {"check without expect", "check " + S + "arm-hong.yaml", "", {"no 'expect:'"}},
      {"check per_law label", "check {f}", replace(cmp, "    PD (same peak u):", "    PD typo:"),
       {"{f}:", "no law is labelled 'PD typo'"}},
      {"check rule name", "check {f}", replace(cmp, "rule: same_peak_u", "rule: same_peek_u"), {"{f}:", "laws[2].rule"}},
      // scan: the keys, the values, the laws (every value is loaded before anything runs)
      {"scan unknown key", "scan {f} --key sim.durtion --values 1,2", paper, {"--key sim.durtion=1", "sim.durtion"}},
      {"scan key with a value", "scan {f} --key sim.duration=2 --values 1,2", paper, {"--key", "dotted path"}},
      {"scan without a key", "scan {f} --values 1,2", paper, {"--key"}},
      {"scan values not numbers", "scan {f} --key sim.duration --values 1,abc", paper, {"--values", "'abc'"}},
      {"scan value not positive", "scan {f} --key sim.duration --values 1,0", paper, {"--values", "> 0"}},
      {"scan value negative", "scan {f} --key sim.duration --values 2,-1", paper, {"--values", "> 0"}},
      {"scan one value", "scan {f} --key sim.duration --values 2", paper, {"--values", "at least 2"}},
      {"scan value twice", "scan {f} --key sim.duration --values 2,2.0", paper, {"--values", "twice"}},
      {"scan value the loader refuses", "scan {f} --key sim.control_period --values 1e-3,30", paper,
       {"--key sim.control_period=30", "sim.control_period"}},
      {"scan value a law refuses", "scan {f} --key law.P --values 0.5,1", paper, {"--key law.P=0.5"}},
      {"scan unknown law", "scan {f} --key sim.duration --values 1,2 --law nope", paper, {"--law", "'nope'"}},
      {"scan draws on a chain", "scan {f} --key sim.duration --values 1,2 --draws 3", paper, {"--draws", "chain"}},
      {"scan seed without draws", "scan " + S + "arm-hong.yaml --key sim.duration --values 1,2 --seed 3", "",
       {"--seed", "--draws"}},
      {"scan out uncreatable", "scan {f} --key sim.duration --values 1,2 --out /proc/nope/x", paper, {"--out"}},
      // quantile claims of expect: (scenario/expect.hpp)
      {"quantile p100", "check {f}", replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p100_max: 2\n"),
       {"{f}:", "expect.settling_time_p100_max", "p50 to p99"}},
      {"quantile p5", "check {f}", replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  band_time_p5_max: 2\n"),
       {"{f}:", "expect.band_time_p5_max", "p50 to p99"}},
      {"quantile p99.5", "check {f}", replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p99.5_max: 2\n"),
       {"{f}:", "settling_time_p99.5_max", "p50 to p99"}},
      {"quantile bound negative", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p99_max: -1\n"),
       {"{f}:", "expect.settling_time_p99_max"}},
      {"quantile min above max", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n",
               "  steady_error_max: 1.0e-3\n  settling_time_p90_min: 3\n  settling_time_p90_max: 2\n"),
       {"{f}:", "expect.settling_time_p90_min", "is above settling_time_p90_max"}},
      {"confidence above 1", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p99_max: 2\n  confidence: 1.5\n"),
       {"{f}:", "expect.confidence", "strictly between 0 and 1"}},
      {"confidence 1", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p99_max: 2\n  confidence: 1\n"),
       {"{f}:", "expect.confidence", "strictly between 0 and 1"}},
      {"confidence 0", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  settling_time_p99_max: 2\n  confidence: 0\n"),
       {"{f}:", "expect.confidence", "strictly between 0 and 1"}},
      {"confidence without a quantile", "check {f}",
       replace(cmp, "  steady_error_max: 1.0e-3\n", "  steady_error_max: 1.0e-3\n  confidence: 0.9\n"),
       {"{f}:", "expect.confidence", "needs a quantile expectation"}},
      {"demo scenario missing", "demo --scenario {d}/none.yaml", "", {"none.yaml", "no such file"}},
      // differentiate: the CSV log and the options
      {"differentiate: no y column", "differentiate {f} --order 2 --lipschitz 1", "t,x\n0,1\n", {"{f}:1:", "no column 'y'"}, 2, "log.csv"},
      {"differentiate: t repeated", "differentiate {f} --order 2 --lipschitz 1", "t,y\n0,1\n0,2\n", {"{f}:3:", "does not increase"}, 2, "log.csv"},
      {"differentiate: t decreasing", "differentiate {f} --order 2 --lipschitz 1", "t,y\r\n0,1\r\n2,2\r\n1,3\r\n",
       {"{f}:4:", "does not increase"}, 2, "log.csv"},
      {"differentiate: NaN", "differentiate {f} --order 2 --lipschitz 1", "t,y\n0,nan\n", {"{f}:2:", "column 'y'"}, 2, "log.csv"},
      {"differentiate: not a number", "differentiate {f} --order 2 --lipschitz 1", "y,t\n1,0\nx,1\n", {"{f}:3:", "column 'y'"}, 2, "log.csv"},
      {"differentiate: too few cells", "differentiate {f} --order 2 --lipschitz 1", "t,y,z\n0,1\n", {"{f}:2:", "2 cells"}, 2, "log.csv"},
      {"differentiate: empty file", "differentiate {f} --order 2 --lipschitz 1", "\n", {"{f}", "empty file"}, 2, "log.csv"},
      {"differentiate: header only", "differentiate {f} --order 2 --lipschitz 1", "t,y\n", {"{f}", "no data rows"}, 2, "log.csv"},
      {"differentiate: missing file", "differentiate {d}/none.csv --order 2 --lipschitz 1", "", {"none.csv", "no such file"}},
      {"differentiate: a folder", "differentiate {d} --order 2 --lipschitz 1", "", {"is a folder"}},
      {"differentiate: too large", "differentiate {f} --order 2 --lipschitz 1 --max-input-mb 1", "t,y\n" + std::string(1100000, '\n'),
       {"{f}", "more than the limit"}, 2, "log.csv"},
      {"differentiate: order", "differentiate {f} --order 0 --lipschitz 1", "t,y\n0,1\n", {"--order"}, 2, "log.csv"},
      {"differentiate: L", "differentiate {f} --order 2 --lipschitz 0", "t,y\n0,1\n", {"--lipschitz"}, 2, "log.csv"},
      {"differentiate: gains", "differentiate {f} --order 2 --lipschitz 1 --gains 1,2", "t,y\n0,1\n", {"--gains"}, 2, "log.csv"},
      {"differentiate: scheme", "differentiate {f} --order 2 --lipschitz 1 --scheme rk4", "t,y\n0,1\n", {"--scheme"}, 2, "log.csv"},
      {"differentiate: --out", "differentiate {f} --order 2 --lipschitz 1 --out /proc/nope/d.csv", "t,y\n0,1\n", {"--out"}, 2, "log.csv"},
      {"no command", "", "", {"subcommand"}},
      {"unknown option", "run {f} --bogus", paper, {"--bogus"}},
  };
  return c;
}

std::string fill(std::string s, const fs::path& f, const fs::path& d) {
  for (auto [key, value] : {std::pair<std::string, std::string>{"{f}", f.string()}, {"{d}", d.string()}})
    for (auto at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) s.replace(at, key.size(), value);
  return s;
}

std::set<std::string> listing(const fs::path& d) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) out.insert(fs::relative(e.path(), d).string());
  return out;
}

}  // namespace

TEST(BadInput, EveryCaseExitsWithOneLineNamingTheCauseAndWritesNothing) {
  const auto all = cases();
  ASSERT_GE(all.size(), 40u);
  for (const Case& c : all) {
    SCOPED_TRACE(c.what + ": hosm " + c.args);
    const fs::path d = fs::temp_directory_path() / ("hosm_bad_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d / "mine");
    std::ofstream(d / "mine" / "notes.txt") << "a folder of the user's\n";
    const fs::path f = d / c.file;
    if (!c.text.empty()) std::ofstream(f) << c.text;
    const auto before = listing(d);
    const std::string cmd = "cd '" + d.string() + "' && '" + std::string(HOSM_BINARY) + "' " + fill(c.args, f, d) +
                            " >'" + (d / ".out").string() + "' 2>'" + (d / ".err").string() + "'";
    const int st = std::system(cmd.c_str());
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    const std::string out = slurp(d / ".out"), err = slurp(d / ".err");
    fs::remove(d / ".out");
    fs::remove(d / ".err");
    EXPECT_EQ(code, c.code) << err;
    EXPECT_EQ(out, "");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    for (const auto& part : c.says) EXPECT_NE(err.find(fill(part, f, d)), std::string::npos) << "'" << part << "' not in: " << err;
    EXPECT_EQ(listing(d), before) << "the command left files behind";
    EXPECT_EQ(slurp(d / "mine" / "notes.txt"), "a folder of the user's\n");
    fs::remove_all(d);
  }
}
