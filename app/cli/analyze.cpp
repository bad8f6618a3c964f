// hosm analyze / hosm tune: the Lyapunov analysis of a law (decay constant, the sampled level-set
// check and the interval check, levels A and E, settling-time bounds) and the gain search (the
// joint method, app/tuning/joint_tune.hpp, or the induction, hosm::tune_gains).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/certificate.hpp"
#include "analysis/input_limit.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "hosm/analysis.hpp"
#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "ground/format.hpp"
#include "ground/output_folder.hpp"
#include "tuning/joint_tune.hpp"

namespace hosm::app {
namespace {

using nlohmann::json;

json vec_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return a;
}
json jnum(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

struct Nested {
  std::unique_ptr<NestedLaw> n;
  std::unique_ptr<StageWeightedLyapunov> sw;  // --stage-weights: V_a instead of the paper's V
  [[nodiscard]] const Law& law() const { return *n; }
  [[nodiscard]] const Lyapunov& V() const { return sw ? static_cast<const Lyapunov&>(*sw) : *n; }
  [[nodiscard]] std::span<const double> stage_weights() const {  // empty: the paper's V
    return sw ? sw->stage_weights() : std::span<const double>{};
  }
  [[nodiscard]] const Weights& weights() const { return n->weights(); }
  [[nodiscard]] const NestedChain& chain() const { return n->chain(); }
  [[nodiscard]] double alpha() const { return n->decay_exponent(); }
  [[nodiscard]] HomogeneousPair pair() const { return {law(), V(), weights(), alpha()}; }
};

Nested make(LawKind kind, int r, double kappa, const std::vector<double>& l, double c,
            const std::vector<double>& stage_weights = {}) {
  Nested n;
  try {
    if (kind == LawKind::hong) n.n = std::make_unique<HongLaw>(r, kappa, l);
    else n.n = std::make_unique<HongModifiedLaw>(r, kappa, l, c);
    if (!stage_weights.empty()) n.sw = std::make_unique<StageWeightedLyapunov>(*n.n, stage_weights);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  return n;
}

// When the interval check runs (--interval-check): auto runs it up to `auto_order`.
struct IntervalChoice {
  std::string mode = "auto";  // auto, on, off
  int auto_order = 3;
  long boxes = 2'000'000;
  [[nodiscard]] bool runs(int r) const { return mode == "on" || (mode == "auto" && r <= auto_order); }
};

// The interval check's verdict as JSON (and the C a bound may use: its lower bound when proved).
json interval_json(const NestedLaw& law, const IntervalChoice& ic, bool smooth, std::span<const double> stage_weights) {
  json j;
  const int r = law.order();
  if (!smooth) {
    j["verdict"] = "not run";
    j["reason"] = "V is not C1";
  } else if (!ic.runs(r)) {
    j["verdict"] = "not run";
    j["reason"] = ic.mode == "off" ? "--interval-check off"
                                   : "r = " + std::to_string(r) + " > " + std::to_string(ic.auto_order) +
                                         " (--interval-check on runs it; its cost grows quickly with r)";
  } else {
    IntervalCheckOptions io;
    io.max_boxes = ic.boxes;
    const IntervalVerdict v = interval_check(law, io, stage_weights);
    j["verdict"] = v.verdict;
    j["boxes"] = v.boxes;
    j["message"] = v.message;
    if (v.verdict == "refuted") j["counterexample"] = vec_json(v.counterexample);
    else {
      j["C_lower"] = jnum(v.C_lower);
      j["C_upper"] = jnum(v.C_upper);
    }
  }
  return j;
}

// The analysis of one homogeneous law: smoothness, decay on {V = 1}, Theorem 4 with the bounds.
json analyse_nested(const Nested& n, const std::string& name, const LawSpec& spec, const LevelSetOptions& lo,
                    const IntervalChoice& ic) {
  json j;
  j["law"] = name;
  j["description"] = n.law().describe();
  j["kappa"] = n.weights().kappa();
  j["alpha"] = n.alpha();
  j["degree_V"] = n.V().degree();
  j["degree_u"] = n.weights().control_degree();
  // The Lyapunov function the certificate is for: the paper's V, or V_a with stage weights.
  j["stage_weights"] = n.sw ? vec_json({n.stage_weights().begin(), n.stage_weights().end()}) : json(nullptr);
  const auto smooth = smoothness_failure(n.chain());
  j["C1"] = !smooth.has_value();
  if (smooth) j["C1_failure"] = *smooth;
  const DecayReport d = check_decay(n.pair(), lo);
  j["decreasing"] = d.decreasing;
  j["C"] = jnum(d.C);
  j["worst_vdot_on_unit_level"] = jnum(d.worst_vdot);
  j["worst_point"] = vec_json(d.worst_point);
  j["geometric_condition"] = d.geometric_condition;
  if (!d.geometric_condition) j["geometric_violation"] = vec_json(d.geometric_violation);
  j["evaluations"] = d.evaluations;
  j["sampled_claim"] = d.claim;
  j["resolved_at_local_maxima"] = d.resolved;  // the interval enclosure of V̇ at the local maxima is < 0
  j["vdot_upper_at_local_maxima"] = jnum(d.vdot_upper);
  const json iv = interval_json(*n.n, ic, !smooth, n.stage_weights());
  j["interval_check"] = iv;
  // The C a bound may use: the interval check's rigorous lower bound where it proved V̇ < 0,
  // else the sampled C (an upper estimate of the true C: evidence, not proof).
  const bool proved = iv["verdict"] == "proved";
  j["C_for_bounds"] = proved ? iv["C_lower"] : jnum(d.C);
  j["C_source"] = proved ? "interval lower bound" : "sampled";
  // Theorem 1 needs C > 0 and a C¹ V; say which assumption fails instead of printing a bound.
  std::string why;
  if (iv["verdict"] == "refuted") why = "the interval check refutes dV/dt < 0 on the unit level set (counterexample given)";
  else if (!d.decreasing) why = "V does not decrease on the unit level set (C <= 0) at the worst point";
  else if (smooth) why = "V is not continuously differentiable: " + *smooth;
  j["certified"] = why.empty();
  if (!why.empty()) j["not_certified_because"] = why;
  if (spec.robust) {
    const RobustLaw robust(std::shared_ptr<const Law>(&n.law(), [](const Law*) {}), spec.bounds, spec.P, spec.Q);
    const RobustReport rr = check_robust(n.pair(), robust, lo);
    j["robust"] = {{"ok", rr.ok}, {"worst_excess_over_pure", jnum(rr.worst_excess)},
                   {"worst_vdot_over_V_alpha", jnum(rr.worst_ratio)}, {"worst_point", vec_json(rr.worst_point)},
                   {"evaluations", rr.evaluations}};
  }
  return j;
}

void print_table(const json& j, std::ostream& os) {
  os << std::left;
  auto row = [&](const std::string& k, const std::string& v) { os << "  " << std::setw(28) << k << v << "\n"; };
  auto fmt = [](const json& x) { return x.is_null() ? std::string("n/a") : x.dump(); };
  for (const auto& part : j["laws"]) {
    os << part["description"].get<std::string>() << "\n";
    row("alpha (V' <= -C V^alpha)", fmt(part["alpha"]));
    row("C on {V = 1} (sampled)", fmt(part["C"]));
    if (part.contains("interval_check")) {
      const json& iv = part["interval_check"];
      const std::string v = iv["verdict"].get<std::string>();
      std::string text = v;
      if (v == "proved" || v == "undecided") text += ", C in [" + fmt(iv["C_lower"]) + ", " + fmt(iv["C_upper"]) + "]";
      if (v == "refuted") text += " at " + iv["counterexample"].dump();
      if (v == "not run") text += " (" + iv["reason"].get<std::string>() + ")";
      row("interval check", text);
    }
    row("V decreasing on {V = 1}", part["decreasing"].get<bool>() ? "yes" : "NO, worst at " + part["worst_point"].dump());
    row("V continuously diff.", part["C1"].get<bool>() ? "yes" : "NO: " + part["C1_failure"].get<std::string>());
    row("dV/dz_r * omega <= 0", part["geometric_condition"].get<bool>() ? "yes" : "NO");
    if (part.contains("robust")) row("perturbed chain (Thm 4)", part["robust"]["ok"].get<bool>() ? "V' <= V'_pure everywhere examined" : "FAILS");
    row("certified", part["certified"].get<bool>() ? "yes" : "no: " + part["not_certified_because"].get<std::string>());
  }
  for (const auto& [k, v] : j["bounds"].items()) row(k, fmt(v));
  if (j.contains("input_limit")) {
    const auto& il = j["input_limit"];
    row("input limit |u| <=", fmt(il["limit"]));
    row("max |u| on the region", fmt(il["max_abs_u_on_region"]) + " (" + il["region"].get<std::string>() + ")");
    row("stays inside the limit", il["within_limit"].get<bool>() ? "yes" : "NO");
    row("largest tau inside it", fmt(il["tau_max"]));
  }
}

struct AnalyzeOptions {
  LawOptions law;
  std::vector<double> stage_weights;
  std::vector<double> state;
  int samples = 20000;
  std::string out;
  bool quiet = false;
  std::optional<double> input_limit;
  IntervalChoice interval;
};

json input_limit_json(const InputLimitReport& r) {
  json j = {{"limit", r.limit},
            {"region", r.region},
            {"V0", jnum(r.V0)},
            {"max_abs_u_on_region", jnum(r.bound)},
            {"within_limit", r.within},
            {"robust_term", r.robust_floor},
            {"tau_max", r.tau_max ? json(*r.tau_max) : json(nullptr)},
            {"notes", r.notes}};
  return j;
}

// --input-limit: whether the law stays inside |u| <= U from the region {V <= V(z0)}, and the
// largest tau that does (analysis/input_limit.hpp).
json input_limit_part(const LawSpec& spec, const std::vector<double>& z0, double U, const LevelSetOptions& lo) {
  try {
    return input_limit_json(input_limit_report(spec, z0, U, lo));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void add_interval_options(CLI::App& cmd, IntervalChoice& ic, const std::string& auto_text) {
  cmd.add_option("--interval-check", ic.mode, "the interval check (rigorous within floating point) of V' < 0 and of C: "
                                               "auto (" + auto_text + "), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd.add_option("--interval-boxes", ic.boxes, "box budget of the interval check (undecided when spent)")
      ->check(CLI::Range(1L, 1'000'000'000L))
      ->capture_default_str();
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand("analyze", "Lyapunov analysis: C, the level-set check, A, E and the settling-time "
                                            "bounds (JSON on stdout, a table on stderr)");
  add_law_options(*cmd, o->law);
  cmd->add_option("--state", o->state, "z0 for the settling-time bound (default: (1, 0, ..., 0))")->delimiter(',');
  cmd->add_option("--samples", o->samples, "points examined on each level set")->check(CLI::Range(100, 10000000))->capture_default_str();
  cmd->add_option("--out", o->out, "also write the JSON report to this file");
  cmd->add_flag("--quiet", o->quiet, "no table on stderr");
  cmd->add_option("--input-limit", o->input_limit,
                  "an actuator limit U: report whether |u| <= U along every trajectory from {V <= V(z0)} (z0 from --state), "
                  "and the largest tau that keeps it")
      ->check(positive_number());
  cmd->add_option("--stage-weights", o->stage_weights,
                  "hong, hm: certify with V_a = sum a_i W_i^delta_i instead of the paper's V (a_1..a_r > 0; the law is unchanged)");
  add_interval_options(*cmd, o->interval, "r <= 3");
  cmd->callback([o] {
    const LawSpec spec = to_spec(o->law);
    if (!o->stage_weights.empty()) {
      if (spec.kind != LawKind::hong && spec.kind != LawKind::hm)
        throw UsageError("--stage-weights: only for --law hong or hm (the Lyapunov function of the nested laws)");
      if (static_cast<int>(o->stage_weights.size()) != spec.r)
        throw UsageError("--stage-weights: expected " + std::to_string(spec.r) + " values for --r " + std::to_string(spec.r) +
                         ", got " + std::to_string(o->stage_weights.size()));
      for (double a : o->stage_weights)
        if (!(a > 0.0) || !std::isfinite(a)) throw UsageError("--stage-weights: every a_i must be positive and finite");
      if (o->input_limit)  // its region {V <= V(z0)} is invariant for the V that is certified, the paper's
        throw UsageError("--input-limit: not with --stage-weights (the region it bounds is a level set of the paper's V)");
    }
    if (!o->out.empty()) check_writable_file(o->out, "--out");
    const int r = spec.r;
    std::vector<double> z0 = o->state;
    if (z0.empty()) {
      z0.assign(static_cast<std::size_t>(r), 0.0);
      z0[0] = 1.0;
    }
    if (static_cast<int>(z0.size()) != r) throw UsageError("--state: expected " + std::to_string(r) + " values");
    for (double x : z0)
      if (!std::isfinite(x)) throw UsageError("--state: entries must be finite numbers");
    LevelSetOptions lo;
    lo.samples = o->samples;
    json rep;
    rep["r"] = r;
    rep["law"] = name_of(spec.kind);
    rep["z0"] = vec_json(z0);
    if (spec.robust) rep["plant_bounds"] = {{"gamma_m", spec.bounds.gamma_m}, {"gamma_M", spec.bounds.gamma_M}, {"phibar", spec.bounds.phibar}};
    rep["laws"] = json::array();
    json bounds = json::object();
    const State zs(z0.data(), z0.size());
    if (spec.kind == LawKind::hong || spec.kind == LawKind::hm) {
      const Nested n = make(spec.kind, r, spec.kappa, spec.gains, spec.c, o->stage_weights);
      json part = analyse_nested(n, name_of(spec.kind), spec, lo, o->interval);
      const double C = part["C_for_bounds"].is_null() ? NAN : part["C_for_bounds"].get<double>();
      const double a = n.alpha(), V0 = n.V().value(zs);
      bounds["V(z0)"] = V0;
      if (!part["certified"].get<bool>()) {
        bounds["settling_time_bound"] = nullptr;
        bounds["settling_time_bound_note"] = part["not_certified_because"];
      } else if (a < 1.0) {
        bounds["settling_time_bound"] = jnum(finite_time_bound(V0, C, a));  // Theorem 1
      } else if (a == 1.0) {
        bounds["settling_time_bound"] = nullptr;
        bounds["settling_time_bound_note"] = "kappa = 0: exponential, V(t) <= V(z0) exp(-C t)";
      } else {
        bounds["settling_time_bound"] = nullptr;
        bounds["time_to_V_le_1_from_anywhere"] = jnum(fixed_time_reach_bound(1.0, C, a));
        bounds["settling_time_bound_note"] = "kappa > 0: asymptotic only; {V <= eps} is reached in fixed time";
      }
      if (spec.kind == LawKind::hm || spec.kappa < 0.0) {
        if (spec.kappa > -1.0 / r && spec.kappa < 0.0)
          bounds["level_A"] = jnum(level_A(n.pair(), spec.gains.back(), lo));
      }
      rep["laws"].push_back(part);
    } else if (spec.kind == LawKind::bounded) {
      const Nested outer = make(spec.inner, r, -1.0 / r, spec.gains, spec.c);
      const Nested inner = make(spec.inner, r, spec.kappa, spec.gains, spec.c);
      rep["laws"].push_back(analyse_nested(outer, "outer", spec, lo, o->interval));
      rep["laws"].push_back(analyse_nested(inner, "inner", spec, lo, o->interval));
      const double A = level_A(inner.pair(), spec.gains.back(), lo);
      bounds["level_A"] = jnum(A);
      bounds["max_abs_omega_inner_on_V_le_A"] = spec.gains.back();
      bounds["u_limit_at_origin"] = spec.bounds.phibar / spec.bounds.gamma_m;
      bounds["u_bound_everywhere"] = (spec.gains.back() + spec.bounds.phibar) / spec.bounds.gamma_m;
    } else if (spec.kind == LawKind::fixed_time) {
      const Nested far = make(LawKind::hong, r, spec.kappa_far, spec.gains, spec.c);
      const Nested near = make(spec.inner, r, spec.kappa, spec.gains, spec.c);
      json pf = analyse_nested(far, "far", spec, lo, o->interval), pn = analyse_nested(near, "near", spec, lo, o->interval);
      // The bound itself comes from the one set of certification rules (analysis/certificate).
      IntervalCheckOptions io;
      io.max_order = o->interval.mode == "off" ? 0 : (o->interval.mode == "on" ? kMaxOrder : o->interval.auto_order);
      io.max_boxes = o->interval.boxes;
      const Certificate cert = certify_law(spec, z0, lo, io);
      bounds["level_B"] = spec.level.value_or(1.0);
      bounds["E"] = cert.E ? json(*cert.E) : json(nullptr);
      bounds["T_u"] = cert.T_u ? json(*cert.T_u) : json(nullptr);
      bounds["T_f"] = cert.T_f ? json(*cert.T_f) : json(nullptr);
      bounds["fixed_time_bound"] = cert.certified ? json(cert.bound) : json(nullptr);
      bounds["fixed_time_bound_note"] = cert.reason;
      rep["laws"].push_back(pf);
      rep["laws"].push_back(pn);
    } else if (spec.traits().baseline) {
      const LinearFeedback lin(spec.gains);
      json part;
      part["law"] = name_of(spec.kind);
      part["description"] = lin.describe();
      part["hurwitz"] = lin.hurwitz();
      if (lin.hurwitz()) {
        const QuadraticLyapunov V(lin);
        Weights w(r, 0.0);
        const DecayReport d = check_decay({lin, V, w, 1.0}, lo);
        part["alpha"] = 1.0;
        part["C"] = jnum(d.C);
        part["decreasing"] = d.decreasing;
        part["worst_point"] = vec_json(d.worst_point);
        part["C1"] = true;
        part["geometric_condition"] = d.geometric_condition;
        part["certified"] = d.decreasing;
        if (!d.decreasing) part["not_certified_because"] = "V does not decrease";
        bounds["note"] = "linear feedback converges exponentially, never in finite time";
      } else {
        part["certified"] = false;
        part["not_certified_because"] = "the closed loop is not Hurwitz";
      }
      rep["laws"].push_back(part);
    } else {
      throw UsageError("--law: levant has no Lyapunov function in this library; nothing to analyse");
    }
    rep["bounds"] = bounds;
    if (o->input_limit) rep["input_limit"] = input_limit_part(spec, z0, *o->input_limit, lo);
    const std::string text = rep.dump(2) + "\n";
    if (!o->out.empty()) write_file_atomically(o->out, [&](std::ostream& os) { os << text; });
    std::cout << text;
    if (!o->quiet) print_table(rep, std::cerr);
  });
}

void add_tune_command(CLI::App& app) {
  struct TuneCli {
    std::string method = "joint";
    std::string kind = "hong";
    int r = 3;
    std::vector<std::string> kappas;
    double c = 1.0, l1 = 1.0;
    std::optional<double> margin, l_max, start_margin;
    std::optional<int> samples;
    int max_evaluations = 60, kappa_steps = 0, weight_decades = 24;
    std::string start = "auto";
    double time_budget = 0.0;
    bool quiet = false;
    IntervalChoice interval{"auto", 4, 2'000'000};
    std::string out;
    std::optional<double> input_limit;
    std::vector<double> state;
    double gamma_m = 1.0, phibar = 0.0, P = 1.0, Q = 1.0;
  };
  auto o = std::make_shared<TuneCli>();
  auto* cmd = app.add_subcommand(
      "tune", "Search gains l_1..l_r that make V decrease on its unit level set for every kappa given (JSON on stdout, "
              "progress on stderr). --method joint (the default) optimises all gains at once for the least peak |u| on "
              "{V = 1} subject to C >= --margin, by a continuation in kappa from the exact linear design at kappa = 0; "
              "at r >= 4 it needs far smaller gains than --method induction, the stage-by-stage search of Theorem 3's "
              "proof, which there fails or needs l_r beyond 1e5. --method weighted is that induction with a weight per "
              "stage in the Lyapunov function (the certificate's V_a; the law is unchanged): it certifies r = 5, 6 at "
              "kappa = -1/(r+1), where the other two find no gains <= 1e12");
  cmd->add_option("--method", o->method, "joint, induction, or weighted (the induction with a weight per stage in V, "
                                         "one kappa; reaches r = 5, 6 at kappa = -1/(r+1))")
      ->check(CLI::IsMember({"joint", "induction", "weighted"}))
      ->capture_default_str();
  cmd->add_option("--law", o->kind, "hong or hm")->check(CLI::IsMember({"hong", "hm"}))->capture_default_str();
  cmd->add_option("--r", o->r, "order")->required()->check(CLI::Range(1, kMaxOrder));
  cmd->add_option("--kappa", o->kappas, "one or more kappa (comma separated, fractions allowed); the gains must "
                                        "pass for all")->required()->delimiter(',');
  cmd->add_option("--c", o->c, "c of the modified law (the joint method needs c = 1)")->capture_default_str();
  cmd->add_option("--margin", o->margin, "joint: the least C on the search sample (default 0.2; 0.05 from --start "
                                         "weighted); weighted: the same at every order (default 0.05); induction: l_i = margin x the least passing l_i (default 1.5)");
  cmd->add_option("--start-margin", o->start_margin, "joint: the C of the exact kappa = 0 design the continuation "
                                                     "starts from (default: --margin; above it leaves room for the first steps)")
      ->check(CLI::Range(1e-6, 1e6));
  cmd->add_option("--start", o->start, "joint: where the optimisation starts: kappa0 (the exact kappa = 0 design, then a "
                                       "continuation in kappa), weighted (the weighted method's certified gains at the target "
                                       "kappa, and its stage weights for every check), auto (kappa0 for r <= 4, weighted for "
                                       "r >= 5, where the continuation stalls)")
      ->check(CLI::IsMember({"auto", "kappa0", "weighted"}))
      ->capture_default_str();
  cmd->add_option("--l1", o->l1, "l_1 (fixed: it sets the time scale)")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--l-max", o->l_max, "largest gain tried (default: joint 1e12, beyond which dV/dt is not resolved in "
                                       "doubles; induction 1e6)");
  cmd->add_option("--samples", o->samples, "Halton points over {V = 1} per check during the search (default: joint "
                                           "1500, weighted and induction 4000); the final re-check uses 20000")
      ->check(CLI::Range(100, 1000000));
  cmd->add_option("--max-evaluations", o->max_evaluations, "joint: optimiser evaluations per kappa step")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--kappa-steps", o->kappa_steps, "joint: steps of the continuation from kappa = 0 (0: r + 1)")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  cmd->add_option("--time-budget", o->time_budget, "joint: stop after this many seconds with what was found (0: none)")
      ->check(CLI::Range(0.0, 1e7))->capture_default_str();
  cmd->add_option("--weight-decades", o->weight_decades, "weighted: trial weights a_i = a_(i-1) 10^-k, k = 0..this")
      ->check(CLI::Range(0, 100))->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  add_interval_options(*cmd, o->interval, "r <= 4, within the box budget");
  cmd->add_option("--out", o->out, "write the gains as a YAML law snippet usable in a scenario");
  cmd->add_option("--input-limit", o->input_limit,
                  "an actuator limit U: for each kappa, the largest tau whose law (robust with --gamma-m, --phibar when "
                  "phibar > 0) keeps |u| <= U from {V <= V(z0)}")
      ->check(positive_number());
  cmd->add_option("--state", o->state, "z0 of the region {V <= V(z0)} for --input-limit (default: (1, 0, ..., 0))")->delimiter(',');
  cmd->add_option("--gamma-m", o->gamma_m, "gamma_m of the robust law for --input-limit")->check(positive_number())->capture_default_str();
  cmd->add_option("--phibar", o->phibar, "phibar of the robust law for --input-limit (0: the nominal law)")
      ->check(non_negative_number())->capture_default_str();
  cmd->add_option("--P", o->P, "Theorem 4's P for --input-limit")->check(CLI::Range(1.0, 1e6))->capture_default_str();
  cmd->add_option("--Q", o->Q, "Theorem 4's Q for --input-limit")->check(CLI::Range(1.0, 1e6))->capture_default_str();
  cmd->callback([o, cmd] {
    const bool joint_from_weighted =
        o->method == "joint" && (o->start == "weighted" || (o->start == "auto" && o->r >= 5));
    if (o->method != "joint" && cmd->count("--start") > 0) throw UsageError("--start: only for the joint method");
    const bool weighted = o->method == "weighted";
    const bool joint = o->method == "joint" || weighted;  // both take a C margin and kappa <= 0
    const NestedKind nk = o->kind == "hong" ? NestedKind::hong : NestedKind::modified;
    if (!o->input_limit)
      for (const char* k : {"--state", "--gamma-m", "--phibar", "--P", "--Q"})
        if (cmd->count(k) > 0) throw UsageError(std::string(k) + ": only with --input-limit");
    std::vector<double> z0 = o->state;
    if (z0.empty()) {
      z0.assign(static_cast<std::size_t>(o->r), 0.0);
      z0[0] = 1.0;
    }
    if (static_cast<int>(z0.size()) != o->r) throw UsageError("--state: expected " + std::to_string(o->r) + " values");
    for (double x : z0)
      if (!std::isfinite(x)) throw UsageError("--state: entries must be finite numbers");
    const LawKind kind = o->kind == "hong" ? LawKind::hong : LawKind::hm;
    std::vector<double> kappas;
    for (const auto& k : o->kappas) kappas.push_back(parse_option_number(k, "--kappa"));
    for (double k : kappas) (void)make(kind, o->r, k, std::vector<double>(static_cast<std::size_t>(o->r), 1.0), o->c);
    const double margin = o->margin.value_or(weighted || joint_from_weighted ? 0.05 : joint ? 0.2 : 1.5);
    if (joint && !(margin > 0.0 && margin < 1e6)) throw UsageError("--margin: the joint method needs a C margin in (0, 1e6)");
    if (!joint && !(margin >= 1.0 && margin <= 1e6)) throw UsageError("--margin: the induction needs a factor in [1, 1e6]");
    const double l_max = o->l_max.value_or(joint ? 1e12 : 1e6);
    if (!(l_max > 1.0 && l_max <= 1e15)) throw UsageError("--l-max: must be in (1, 1e15]");
    if (!(l_max > o->l1)) throw UsageError("--l-max: must exceed --l1");
    if ((!joint || weighted || joint_from_weighted) && o->start_margin)
      throw UsageError("--start-margin: only the joint method from --start kappa0 starts from a kappa = 0 design");
    if (joint_from_weighted) {
      if (kappas.size() != 1) throw UsageError("--kappa: the joint method from --start weighted takes one kappa");
      if (!(kappas[0] < 0.0)) throw UsageError("--kappa: the joint method from --start weighted needs kappa < 0");
      if (o->input_limit)
        throw UsageError("--input-limit: not with --start weighted (the certificate is for V_a, not the paper's V)");
      if (cmd->count("--kappa-steps") > 0) throw UsageError("--kappa-steps: there is no continuation from --start weighted");
    }
    if (weighted) {
      if (kappas.size() != 1) throw UsageError("--kappa: the weighted method takes one kappa");
      if (!(kappas[0] < 0.0)) throw UsageError("--kappa: the weighted method needs kappa < 0");
      if (o->r < 2) throw UsageError("--r: the weighted method needs r >= 2");
      for (const char* k : {"--max-evaluations", "--kappa-steps"})
        if (cmd->count(k) > 0) throw UsageError(std::string(k) + ": only for the joint method");
      if (o->input_limit)  // its region {V <= V(z0)} is a level set of the paper's V, which is not the one certified
        throw UsageError("--input-limit: not with --method weighted (the certificate is for V_a, not the paper's V)");
    } else if (!joint_from_weighted) {
      if (cmd->count("--weight-decades") > 0)
        throw UsageError("--weight-decades: only for the weighted method (or the joint method from --start weighted)");
    }
    if (joint && !weighted) {
      for (double k : kappas)
        if (k > 0.0) throw UsageError("--kappa: the joint method needs kappa <= 0 (Hong's V is not C1 for kappa > 0)");
      if (kind == LawKind::hm && o->c != 1.0)
        throw UsageError("--c: the joint method needs c = 1 (it starts from the linear law at kappa = 0)");
    }
    if (!o->out.empty()) check_writable_file(o->out, "--out");
    const auto t0 = std::chrono::steady_clock::now();
    json rep;
    rep["method"] = o->method;
    rep["method_note"] = joint_from_weighted
                             ? "joint from --start weighted: the weighted method's certified gains and stage weights at the "
                               "target kappa, then all gains at once (least peak |u| on the paper's {V = 1} subject to the "
                               "sampled C of V_a >= margin)"
                         : weighted ? "weighted: stage by stage with a weight a_i per stage in V_a = sum a_i W_i^delta_i "
                                    "(least l_i over trial weights with the sampled C >= margin at every order, then the "
                                    "weights polished for the largest C); the law is the paper's, only its certificate uses V_a"
                         : joint ? "joint: all gains at once (continuation in kappa from the exact kappa = 0 design; "
                                 "least peak |u| on {V = 1} subject to the sampled C >= margin)"
                               : "induction: stage by stage, the least passing l_i times the margin (Theorem 3's proof)";
    rep["law"] = o->kind;
    rep["r"] = o->r;
    rep["kappas"] = vec_json(kappas);
    rep["margin"] = margin;
    if (joint && !weighted && !joint_from_weighted) rep["start_margin"] = o->start_margin.value_or(margin);
    if (o->method == "joint") rep["start"] = joint_from_weighted ? "weighted" : "kappa0";
    std::vector<double> gains, stage_weights;
    bool ok = false;
    std::string message;
    long samples = 0;
    if (weighted || joint_from_weighted) {
      WeightedTuneOptions wo;
      wo.kind = nk;
      wo.kappa = kappas[0];
      wo.c = o->c;
      wo.l1 = o->l1;
      wo.min_decay = margin;
      wo.gain_max = l_max;
      if (o->samples) wo.search.samples = *o->samples;
      wo.time_budget = o->time_budget;
      wo.max_weight_decades = o->weight_decades;
      if (!o->quiet) wo.progress = [](const std::string& line) { std::cerr << line << "\n" << std::flush; };
      WeightedTuneResult wr;
      try {
        wr = weighted_tune(o->r, wo);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--") + e.what());
      }
      gains = wr.gains;
      stage_weights = wr.stage_weights;
      ok = wr.ok;
      message = wr.message;
      samples = wr.samples;
      rep["checks"] = wr.checks;
      rep["C_search"] = jnum(wr.C_search);
      json st = json::array();
      for (const WeightedStage& w : wr.stages)
        st.push_back({{"order", w.order}, {"gains", vec_json(w.gains)}, {"stage_weights", vec_json(w.stage_weights)}, {"C", jnum(w.C)}});
      rep["stages"] = st;
    }
    if (joint_from_weighted && !ok) {
      message = "the weighted start failed: " + message;
    } else if (joint && !weighted) {
      JointTuneOptions jo;
      if (joint_from_weighted) {  // all gains at once from the weighted method's certified gains, with its V_a
        jo.start_gains = gains;
        jo.stage_weights = stage_weights;
      }
      jo.kind = nk;
      jo.kappas = kappas;
      jo.c = o->c;
      jo.l1 = o->l1;
      jo.min_decay = margin;
      jo.start_decay = o->start_margin.value_or(margin);
      jo.gain_max = l_max;
      if (joint_from_weighted) jo.search.samples = 4000;  // the weighted method's sample (1500 failed at r = 6)
      if (o->samples) jo.search.samples = *o->samples;
      jo.max_evaluations = o->max_evaluations;
      jo.kappa_steps = o->kappa_steps;
      jo.time_budget = o->time_budget;
      if (!o->quiet) jo.progress = [](const std::string& line) { std::cerr << line << "\n" << std::flush; };
      JointTuneResult jr;
      if (!o->quiet && joint_from_weighted) std::cerr << "joint r=" << o->r << ": all gains at once from the weighted start...\n" << std::flush;
      try {
        jr = joint_tune(o->r, jo);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--") + e.what());
      }
      gains = jr.gains;
      ok = jr.ok;
      message = jr.message;
      samples += jr.samples;  // plus the weighted start's, when it ran
      rep["kappa_reached"] = jr.kappa_reached;
      rep["evaluations"] = jr.evaluations;
      rep["checks"] = jr.checks + (joint_from_weighted ? rep.value("checks", 0L) : 0L);
      rep["C_search"] = vec_json(jr.C);
      json path = json::array();
      for (const KappaStep& st : jr.path)
        path.push_back({{"kappa", st.kappa}, {"gains", vec_json(st.gains)}, {"C", jnum(st.C)}, {"peak_abs_u", jnum(st.peak_control)}});
      rep["path"] = path;
    } else if (!joint) {
      TuneOptions t;
      t.kind = nk;
      t.kappas = kappas;
      t.c = o->c;
      t.margin = margin;
      t.l1 = o->l1;
      t.l_max = l_max;
      if (o->samples) t.level.samples = *o->samples;
      if (!o->quiet) std::cerr << "induction r=" << o->r << ": stage by stage...\n" << std::flush;
      const TuneResult res = tune_gains(o->r, t);
      gains = res.gains;
      ok = res.ok;
      message = res.message;
      samples = res.samples;
      rep["least_passing"] = vec_json(res.minimal);
      if (res.failed_stage > 0) rep["failed_stage"] = res.failed_stage;
    }
    const double tune_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep["ok"] = ok;
    rep["message"] = message;
    rep["gains"] = vec_json(gains);
    rep["l_r"] = gains.size() == static_cast<std::size_t>(o->r) ? jnum(gains.back()) : json(nullptr);
    // The Lyapunov function the certificate is for: null = the paper's V.
    rep["stage_weights"] = stage_weights.empty() ? json(nullptr) : vec_json(stage_weights);
    if (gains.size() != static_cast<std::size_t>(o->r)) stage_weights.clear();
    rep["per_kappa"] = json::array();
    double peak = 0.0;
    if (gains.size() == static_cast<std::size_t>(o->r)) {
      // The same yardstick for both methods: check_decay with its defaults, and the interval check.
      LevelSetOptions lo;
      for (double k : kappas) {
        const Nested n = make(kind, o->r, k, gains, o->c, stage_weights);
        const DecayReport d = check_decay(n.pair(), lo);
        samples += d.evaluations;
        // The peak on the paper's {V = 1} for every method (a property of the law, comparable across rows).
        peak = std::max(peak, max_abs_control_on_level({n.law(), *n.n, n.weights(), n.alpha()}, lo));
        json e{{"kappa", k}, {"C_sampled", jnum(d.C)}, {"decreasing", d.decreasing}, {"alpha", n.alpha()},
               {"resolved_at_local_maxima", d.resolved}, {"vdot_upper_at_local_maxima", jnum(d.vdot_upper)},
               {"sampled_points", d.evaluations}, {"sampled_claim", d.claim}};
        const auto smooth = smoothness_failure(n.chain());
        e["C1"] = !smooth.has_value();
        if (!o->quiet && o->interval.runs(o->r) && !smooth) std::cerr << "interval check at kappa = " << k << "...\n" << std::flush;
        const json iv = interval_json(*n.n, o->interval, !smooth, n.stage_weights());
        e["interval_check"] = iv;
        const bool proved = iv["verdict"] == "proved";
        const double C = proved ? iv["C_lower"].get<double>() : d.C;
        e["C_for_bounds"] = jnum(C);
        e["C_source"] = proved ? "interval lower bound" : "sampled";
        if (iv["verdict"] == "refuted") {
          ok = false;
          message = "the interval check refutes dV/dt < 0 at kappa = " + num(k);
        } else if (!d.decreasing && ok) {
          ok = false;
          message = d.resolved ? "the dense re-check finds dV/dt >= 0 at kappa = " + num(k)
                               : "dV/dt at the worst sampled points is not resolved in doubles at kappa = " + num(k);
        }
        std::vector<double> e1(static_cast<std::size_t>(o->r), 0.0);
        e1[0] = 1.0;
        if (d.decreasing && !smooth && n.alpha() < 1.0 && iv["verdict"] != "refuted")
          e["settling_time_bound_from_e1"] = jnum(finite_time_bound(n.V().value(State(e1.data(), e1.size())), C, n.alpha()));
        if (o->input_limit) {
          LawSpec spec;
          spec.kind = kind;
          spec.r = o->r;
          spec.kappa = k;
          spec.gains = gains;
          spec.c = o->c;
          spec.robust = o->phibar > 0;
          spec.bounds = {o->gamma_m, o->gamma_m, o->phibar};
          spec.P = o->P;
          spec.Q = o->Q;
          e["input_limit"] = input_limit_part(spec, z0, *o->input_limit, lo);
        }
        rep["per_kappa"].push_back(e);
      }
      rep["ok"] = ok;
      rep["message"] = message;
    }
    rep["peak_abs_u_on_unit_level"] = jnum(peak);
    rep["samples"] = samples;
    rep["tune_seconds"] = tune_seconds;
    rep["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ok && !o->out.empty()) {
      write_file_atomically(o->out, [&](std::ostream& os) {
        os << "# gains from `hosm tune --method " << o->method << " --law " << o->kind << " --r " << o->r << " --kappa ";
        for (std::size_t i = 0; i < o->kappas.size(); ++i) os << (i ? "," : "") << o->kappas[i];
        os << "` (margin " << margin << ")\n";
        os << "type: " << o->kind << "\ngains: [";
        for (std::size_t i = 0; i < gains.size(); ++i) os << (i ? ", " : "") << num_exact(gains[i]);
        os << "]\n";
        if (o->kind == "hm") os << "c: " << o->c << "\n";
        if (!stage_weights.empty()) {  // the certificate's V_a (hosm certify and expect: use it; the law does not)
          os << "stage_weights: [";
          for (std::size_t i = 0; i < stage_weights.size(); ++i) os << (i ? ", " : "") << num_exact(stage_weights[i]);
          os << "]  # V_a = sum a_i W_i^delta_i, the Lyapunov function of the certificate\n";
        }
      });
    }
    std::cout << rep.dump(2) << "\n";
    if (!ok) throw std::runtime_error("tune: " + message);
  });
}

}  // namespace hosm::app
