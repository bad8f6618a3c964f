#include "compare/compare.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <sstream>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "hosm/baselines.hpp"
#include "laws/law_yaml.hpp"
#include "report/progress.hpp"

namespace hosm::app {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

const std::vector<std::string> kQuantities = {"settling_time", "band_time", "steady_error", "peak_abs_u",
                                              "tv_u_per_s"};

Expectation parse_expectation(const YamlRef& node, bool allow_draws_and_per_law) {
  std::vector<std::string> known;
  for (const auto& q : kQuantities) {
    known.push_back(q + "_min");
    known.push_back(q + "_max");
  }
  known.push_back("converged");
  if (allow_draws_and_per_law) {
    known.push_back("draws");
    known.push_back("per_law");
  }
  if (!node.node.IsMap()) node.fail("expected a map of expectations such as {settling_time_max: 3}");
  node.check_keys(known);
  Expectation e;
  e.where = node.where();
  auto get = [&](const std::string& key, std::optional<double>& out) {
    if (!node.has(key)) return;
    const double v = node.get_double(key);
    if (v < 0) node.child(key).fail("must be >= 0, got " + num(v));
    out = v;
  };
  get("settling_time_min", e.settling_time_min);
  get("settling_time_max", e.settling_time_max);
  get("band_time_min", e.band_time_min);
  get("band_time_max", e.band_time_max);
  get("steady_error_min", e.steady_error_min);
  get("steady_error_max", e.steady_error_max);
  get("peak_abs_u_min", e.peak_abs_u_min);
  get("peak_abs_u_max", e.peak_abs_u_max);
  get("tv_u_per_s_min", e.tv_u_per_s_min);
  get("tv_u_per_s_max", e.tv_u_per_s_max);
  if (node.has("converged")) e.converged = node.get_bool("converged");
  for (const auto& q : kQuantities) {
    if (node.has(q + "_min") && node.has(q + "_max") && node.get_double(q + "_min") > node.get_double(q + "_max"))
      node.child(q + "_min").fail("is above " + q + "_max");
  }
  return e;
}

// A `rule:` entry: the gains come from the rule, not from the file.
CompareLaw parse_rule_law(const YamlRef& node, int r) {
  node.check_keys({"type", "rule", "against", "label", "lambda_range"});
  CompareLaw law;
  law.where = node.where();
  law.spec.r = r;
  law.spec.type = node.get_string("type");
  if (law.spec.type != "pd" && law.spec.type != "linear")
    node.child("type").fail("a law with a 'rule' is a baseline: expected pd or linear, got '" + law.spec.type + "'");
  law.spec.robust = false;
  BaselineRule rule;
  rule.name = node.get_string("rule");
  if (rule.name != "same_peak_u" && rule.name != "same_nominal_settling")
    node.child("rule").fail("expected same_peak_u or same_nominal_settling, got '" + rule.name + "'");
  rule.against = node.get_string("against", std::string());
  if (auto lr = node.maybe("lambda_range")) {
    const auto v = lr->as_doubles();
    if (v.size() != 2 || !(v[0] > 0) || !(v[1] > v[0])) lr->fail("expected [lo, hi] with 0 < lo < hi");
    rule.lambda_lo = v[0];
    rule.lambda_hi = v[1];
  }
  law.spec.label = node.get_string("label", law.spec.type);
  law.label = law.spec.label;
  law.rule = rule;
  return law;
}

void build(CompareLaw& law, const PlantBounds& bounds) {
  law.spec.bounds = bounds;
  try {
    law.built = build_law(law.spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(law.where + ": " + e.what());
  }
  if (law.label.empty()) law.label = law.spec.label.empty() ? law.spec.type : law.spec.label;
}

double quantity_for_rule(const CompareScenario& cs, const CompareLaw& law, const std::string& rule,
                         const PlantParams& nominal) {
  const PlantRunResult run = run_law_on(cs, law, nominal);
  const RunMetrics m = measure_run(run, cs.sc.sim.threshold, cs.band, cs.sc.sim.duration, cs.steady_window);
  if (rule == "same_peak_u") return m.peak_abs_u;
  return m.band_time.value_or(std::numeric_limits<double>::infinity());
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

bool Expectation::empty() const {
  return !settling_time_min && !settling_time_max && !band_time_min && !band_time_max && !steady_error_min &&
         !steady_error_max && !peak_abs_u_min && !peak_abs_u_max && !tv_u_per_s_min && !tv_u_per_s_max && !converged;
}

const Expectation& ExpectSpec::of(const std::string& label) const {
  for (const auto& [l, e] : per_law)
    if (l == label) return e;
  return all;
}

std::string BaselineRule::quantity() const {
  return name == "same_peak_u" ? "peak |u| on the nominal plant" : "time to |s| < band on the nominal plant";
}

bool CompareLaw::homogeneous() const {
  const auto& t = spec.type;
  return t == "hong" || t == "hm" || t == "bounded" || t == "fixed-time";
}

std::uint64_t draw_seed(std::uint64_t seed, std::size_t i) {
  return splitmix64(splitmix64(seed) ^ splitmix64(0x5eedULL + static_cast<std::uint64_t>(i)));
}

CompareScenario parse_compare_scenario(const YamlRef& root) {
  CompareScenario cs;
  cs.sc = parse_mujoco_scenario(root);
  const int r = cs.sc.layout.order;

  // Bounds the robust laws assume: as `hosm run` does (explicit, or derived from the ranges).
  if (cs.sc.explicit_bounds) {
    cs.bounds = *cs.sc.explicit_bounds;
    cs.bounds_source = "explicit";
    cs.assumptions.push_back("given in plant.bounds by the scenario");
  } else {
    DerivedBounds db = derive_bounds(cs.sc.model.get(), cs.sc.layout, cs.sc.nominal, cs.sc.ranges,
                                     cs.sc.disturbance, cs.sc.limits);
    cs.bounds = db.bounds;
    cs.bounds_source = "derived";
    cs.assumptions = std::move(db.assumptions);
  }

  if (auto laws = root.maybe("laws")) {
    if (!laws->node.IsSequence() || laws->node.size() == 0)
      laws->fail("expected a list of laws: [{type: hong, ...}, {type: pd, rule: same_peak_u, ...}]");
    for (std::size_t i = 0; i < laws->node.size(); ++i) {
      YamlRef item{laws->node[i], root.file, laws->path + "[" + std::to_string(i) + "]"};
      if (!item.node.IsMap()) item.fail("expected a law: {type: ..., ...}");
      if (root.has("law")) root.child("law").fail("give either 'law' (+ 'compare_with') or 'laws', not both");
      CompareLaw law;
      if (item.has("rule")) {
        law = parse_rule_law(item, r);
      } else {
        law.where = item.where();
        law.spec = parse_law(item, r);
        law.spec.r = r;
        law.label = law.spec.label.empty() ? law.spec.type : law.spec.label;
      }
      cs.laws.push_back(std::move(law));
    }
  } else {
    CompareLaw a;
    a.spec = cs.sc.law;
    a.where = cs.sc.law_where;
    a.label = a.spec.label.empty() ? a.spec.type : a.spec.label;
    cs.laws.push_back(std::move(a));
    if (cs.sc.compare) {
      CompareLaw b;
      b.spec = *cs.sc.compare;
      b.where = cs.sc.compare_where;
      b.label = b.spec.label.empty() ? b.spec.type : b.spec.label;
      cs.laws.push_back(std::move(b));
    }
  }
  // Labels name the laws in the outputs and in expect.per_law: they must be unique (and fit a CSV field).
  for (const auto& law : cs.laws)
    if (law.label.find_first_of(",\"\n") != std::string::npos)
      throw InputError(law.where + ": label '" + law.label + "': no commas, quotes or line breaks (it is a CSV field)");
  for (std::size_t i = 0; i < cs.laws.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (cs.laws[i].label == cs.laws[j].label)
        throw InputError(cs.laws[i].where + ": the label '" + cs.laws[i].label +
                         "' is used twice (give each law its own 'label')");
  for (auto& law : cs.laws) {
    if (!law.rule) {
      build(law, cs.bounds);
      continue;
    }
    auto& rule = *law.rule;
    if (rule.against.empty()) {
      for (const auto& other : cs.laws)
        if (!other.rule && !other.baseline()) {
          rule.against = other.label;
          break;
        }
      if (rule.against.empty())
        throw InputError(law.where + ": rule " + rule.name + " needs a reference law: add 'against: <label>'");
    }
    const auto it = std::find_if(cs.laws.begin(), cs.laws.end(), [&](const CompareLaw& o) { return o.label == rule.against; });
    if (it == cs.laws.end() || it->rule)
      throw InputError(law.where + ": against: no law without a rule is labelled '" + rule.against + "'");
  }

  if (auto c = root.maybe("compare")) {
    c->check_keys({"draws", "band", "steady_window"});
    cs.draws = c->get_int("draws", cs.draws);
    if (cs.draws < 1 || cs.draws > 100000) c->child("draws").fail("must be in 1..100000");
    cs.band = c->get_double("band", cs.band);
    if (!(cs.band > 0)) c->child("band").fail("must be > 0");
    cs.steady_window = c->get_double("steady_window", cs.steady_window);
    if (!(cs.steady_window > 0 && cs.steady_window <= 1)) c->child("steady_window").fail("must be in (0, 1]");
  }
  if (cs.band < cs.sc.sim.threshold)
    throw InputError(root.file + ": key 'compare.band': the band " + num(cs.band) + " is below sim.threshold " +
                     num(cs.sc.sim.threshold));

  if (auto e = root.maybe("expect")) {
    ExpectSpec x;
    x.where = e->where();
    x.all = parse_expectation(*e, true);
    x.draws = e->get_int("draws", std::min(cs.draws, 10));
    if (x.draws < 1 || x.draws > 100000) e->child("draws").fail("must be in 1..100000");
    if (auto pl = e->maybe("per_law")) {
      if (!pl->node.IsMap()) pl->fail("expected a map from law label to expectations");
      for (const auto& kv : pl->node) {
        const std::string label = kv.first.as<std::string>();
        const YamlRef sub = pl->child(label);
        if (std::none_of(cs.laws.begin(), cs.laws.end(), [&](const CompareLaw& l) { return l.label == label; })) {
          std::string labels;
          for (const auto& l : cs.laws) labels += (labels.empty() ? "" : ", ") + ("'" + l.label + "'");
          sub.fail("no law is labelled '" + label + "' (the laws are " + labels + ")");
        }
        Expectation ex = parse_expectation(sub, false);
        if (ex.empty()) sub.fail("no expectation given");
        x.per_law.emplace_back(label, std::move(ex));
      }
    }
    cs.expect = std::move(x);
  }
  return cs;
}

CompareScenario load_compare_scenario(const std::string& file) {
  CompareScenario cs = parse_compare_scenario(load_yaml_file(file));
  tune_baselines(cs);
  return cs;
}

void tune_baselines(CompareScenario& cs) {
  const int r = cs.sc.layout.order;
  const PlantParams& nominal = cs.sc.nominal;
  const PlantBounds nb = plant_bounds(cs.sc.model.get(), cs.sc.layout, nominal, cs.sc.disturbance, cs.sc.limits);
  const double b_hat = 0.5 * (nb.gamma_m + nb.gamma_M);
  for (auto& law : cs.laws) {
    if (!law.rule || law.built.law) continue;
    auto& rule = *law.rule;
    const auto ref = std::find_if(cs.laws.begin(), cs.laws.end(), [&](const CompareLaw& o) { return o.label == rule.against; });
    rule.b_hat = b_hat;
    rule.target = quantity_for_rule(cs, *ref, rule.name, nominal);
    if (!std::isfinite(rule.target))
      throw InputError(law.where + ": rule " + rule.name + ": the reference law '" + rule.against +
                       "' never enters |s| < band on the nominal plant, there is nothing to match");
    auto set_lambda = [&](double lambda) {
      const LinearFeedback pole = LinearFeedback::repeated_pole(r, lambda);
      law.spec.gains.assign(static_cast<std::size_t>(r), 0.0);
      for (int i = 0; i < r; ++i) law.spec.gains[static_cast<std::size_t>(i)] = pole.k(i + 1) / b_hat;
      build(law, cs.bounds);
      return quantity_for_rule(cs, law, rule.name, nominal);
    };
    // peak |u| grows with λ, the band time falls with it: f(λ) = ±(value − target) increases.
    const double sgn = rule.name == "same_peak_u" ? 1.0 : -1.0;
    auto f = [&](double lambda) { return sgn * (set_lambda(lambda) - rule.target); };
    // The smallest λ that meets the target: scan a log grid for the first crossing (a λ too
    // large for the control period makes the loop unstable, so f need not stay >= 0 beyond
    // it), then bisect inside that cell.
    constexpr int kGrid = 20;
    const double g0 = std::log(rule.lambda_lo), g1 = std::log(rule.lambda_hi);
    double lo = g0, hi = g0;
    bool found = false;
    double prev = f(std::exp(g0));
    if (prev >= 0)
      throw InputError(law.where + ": rule " + rule.name + ": already lambda = " + num(rule.lambda_lo) +
                       " exceeds the " + rule.quantity() + " of '" + rule.against + "' (" + num(rule.target) +
                       "); lower lambda_range");
    for (int k = 1; k <= kGrid && !found; ++k) {
      const double x = g0 + (g1 - g0) * k / kGrid;
      const double fx = f(std::exp(x));
      if (prev < 0 && fx >= 0) {
        lo = x - (g1 - g0) / kGrid;
        hi = x;
        found = true;
      }
      prev = fx;
    }
    if (!found)
      throw InputError(law.where + ": rule " + rule.name + ": no lambda in [" + num(rule.lambda_lo) + ", " +
                       num(rule.lambda_hi) + "] matches the " + rule.quantity() + " of '" + rule.against + "' (" +
                       num(rule.target) + "); widen lambda_range");
    int it = 0;
    for (; it < 60 && hi - lo > 1e-7; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double fm = f(std::exp(mid));
      if (fm < 0) lo = mid;
      else hi = mid;
      if (std::isfinite(fm) && std::fabs(fm) <= 1e-4 * rule.target) {
        lo = hi = mid;
        break;
      }
    }
    // hi meets the target (f >= 0); where the quantity jumps (a friction stall just outside the
    // band), it is the smallest λ that meets it and `achieved` differs from `target`.
    rule.lambda = std::exp(hi);
    rule.achieved = set_lambda(rule.lambda);
    rule.iterations = it;
    law.spec.robust = false;
  }
}

RunMetrics measure_run(const PlantRunResult& r, double threshold, double band, double duration, double steady_window) {
  RunMetrics m;
  const auto& S = r.trajectory.samples;
  m.diverged = r.diverged.has_value();
  if (m.diverged) m.reason = *r.diverged;
  if (S.empty()) return m;
  auto entry = [&](double level) -> std::optional<double> {
    std::size_t k = S.size();
    if (!(std::fabs(S[k - 1].z[0]) < level)) return std::nullopt;
    while (k > 0 && std::fabs(S[k - 1].z[0]) < level) --k;
    return S[k].t;
  };
  if (!m.diverged) {
    m.settling_time = entry(threshold);
    m.band_time = entry(band);
  }
  const double t_late = (1.0 - steady_window) * duration;
  double tv = 0, tv_late = 0, t_late0 = NAN;
  for (std::size_t k = 0; k < S.size(); ++k) {
    const double s = std::fabs(S[k].z[0]);
    m.peak_abs_u = std::max(m.peak_abs_u, std::fabs(S[k].u));
    if (S[k].t >= t_late) {
      m.steady_error = std::max(m.steady_error, s);
      if (std::isnan(t_late0)) t_late0 = S[k].t;
    }
    if (k > 0) {
      const double du = std::fabs(S[k].u - S[k - 1].u);
      tv += du;
      if (S[k - 1].t >= t_late) tv_late += du;
    }
  }
  const double span = S.back().t - S.front().t;
  m.tv_u_per_s = span > 0 ? tv / span : 0.0;
  const double late_span = std::isnan(t_late0) ? 0.0 : S.back().t - t_late0;
  m.tv_u_per_s_late = late_span > 0 ? tv_late / late_span : 0.0;
  m.final_abs_s = std::fabs(S.back().z[0]);
  // A run stopped early (diverged) never reached the steady window: its error is its last one.
  if (m.diverged) m.steady_error = std::max(m.steady_error, m.final_abs_s);
  return m;
}

PlantRunResult run_law_on(const CompareScenario& cs, const CompareLaw& law, const PlantParams& p) {
  ModelPtr model = copy_model(cs.sc.model.get());
  apply_params(model.get(), cs.sc.layout, p);
  PlantRunSetup s;
  s.model = model.get();
  s.layout = cs.sc.layout;
  s.initial_position = cs.sc.initial_position;
  s.initial_velocity = cs.sc.initial_velocity;
  s.control.law = law.built.law.get();
  // The measurements need s and u at every control update (record_every = 1), not V or the
  // active branch (they cost as much as the law: left out).
  s.control.lyapunov = nullptr;
  s.control.switched = false;
  s.control.record_every = 1;
  s.control.period = cs.sc.sim.control_period;
  s.control.reference = cs.sc.reference;
  s.control.disturbance = cs.sc.disturbance;
  s.control.limits = cs.sc.limits;
  s.duration = cs.sc.sim.duration;
  s.fps = 0;
  return simulate_plant(s);
}

CompareResult run_compare(const CompareScenario& cs, const CompareOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& law : cs.laws)
    if (!law.built.law) throw std::logic_error("run_compare: law '" + law.label + "' is not built (tune_baselines)");
  CompareResult res;
  const int n = opt.draws > 0 ? opt.draws : cs.draws;
  res.seed = opt.seed.value_or(cs.sc.seed);
  res.threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
  res.draws.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < res.draws.size(); ++i)
    res.draws[i] = draw_params(cs.sc.nominal, cs.sc.ranges, draw_seed(res.seed, i));
  const std::size_t L = cs.laws.size(), N = res.draws.size();
  res.runs.assign(L, std::vector<RunMetrics>(N));
  const std::size_t D = opt.diagnostics ? 4 : 0;  // diagnostic runs per law
  if (D) res.diagnostics.resize(L);
  const auto& nom = cs.sc.nominal;
  const double g_lo = cs.sc.ranges.gain ? cs.sc.ranges.gain->lo : nom.gain;
  const double g_hi = cs.sc.ranges.gain ? cs.sc.ranges.gain->hi : nom.gain;
  auto diag_params = [&](std::size_t which) {
    PlantParams p = nom;
    if (which == 1) p.frictionloss = 0;
    if (which == 2) p.gain = g_lo;
    if (which == 3) p.gain = g_hi;
    return p;
  };
  auto diag_slot = [&](std::size_t law, std::size_t which) -> RunMetrics& {
    auto& d = res.diagnostics[law];
    return which == 0 ? d.nominal : which == 1 ? d.no_friction : which == 2 ? d.gain_lo : d.gain_hi;
  };
  for (auto& d : res.diagnostics) d.gain_lo_value = g_lo, d.gain_hi_value = g_hi;
  const std::size_t total = L * N + L * D;

  Progress progress("compare " + cs.sc.name, static_cast<double>(total), opt.progress, 0.5);
  std::vector<std::exception_ptr> errors(total);
  tbb::task_arena arena(res.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, total, 1), [&](const tbb::blocked_range<std::size_t>& rg) {
      for (std::size_t k = rg.begin(); k != rg.end(); ++k) {
        try {
          if (k < L * N) {
            const std::size_t draw = k / L, law = k % L;
            const PlantRunResult run = run_law_on(cs, cs.laws[law], res.draws[draw]);
            res.runs[law][draw] =
                measure_run(run, cs.sc.sim.threshold, cs.band, cs.sc.sim.duration, cs.steady_window);
          } else {
            const std::size_t j = k - L * N, law = j / D, which = j % D;
            const PlantRunResult run = run_law_on(cs, cs.laws[law], diag_params(which));
            diag_slot(law, which) =
                measure_run(run, cs.sc.sim.threshold, cs.band, cs.sc.sim.duration, cs.steady_window);
          }
        } catch (...) {
          errors[k] = std::current_exception();
        }
        progress.add(1.0);
      }
    });
  });
  progress.finish();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::vector<std::string> check_expectations(const CompareScenario& cs, const CompareResult& res) {
  std::vector<std::string> out;
  if (!cs.expect) return out;
  for (std::size_t l = 0; l < cs.laws.size(); ++l) {
    const Expectation& e = cs.expect->of(cs.laws[l].label);
    for (std::size_t d = 0; d < res.runs[l].size(); ++d) {
      const RunMetrics& m = res.runs[l][d];
      const std::string who = cs.laws[l].label + " draw " + std::to_string(d) + ": ";
      if (m.diverged) {
        out.push_back(who + "diverged (" + m.reason + ")");
        continue;
      }
      auto time_check = [&](const char* name, const std::optional<double>& v, const std::optional<double>& lo,
                            const std::optional<double>& hi, double level) {
        if (!lo && !hi) return;
        if (!v) {
          out.push_back(who + name + " never (|s| did not stay below " + num(level) + " until the end, final |s| = " +
                        num(m.final_abs_s) + "); allowed " + (hi ? "<= " + num(*hi) + " s" : ">= " + num(*lo) + " s"));
          return;
        }
        if (hi && *v > *hi) out.push_back(who + name + " " + num(*v) + " s > max " + num(*hi) + " s");
        if (lo && *v < *lo) out.push_back(who + name + " " + num(*v) + " s < min " + num(*lo) + " s");
      };
      auto value_check = [&](const char* name, double v, const std::optional<double>& lo,
                             const std::optional<double>& hi) {
        if (hi && v > *hi) out.push_back(who + name + " " + num(v) + " > max " + num(*hi));
        if (lo && v < *lo) out.push_back(who + name + " " + num(v) + " < min " + num(*lo));
      };
      time_check("settling_time", m.settling_time, e.settling_time_min, e.settling_time_max, cs.sc.sim.threshold);
      time_check("band_time", m.band_time, e.band_time_min, e.band_time_max, cs.band);
      value_check("steady_error", m.steady_error, e.steady_error_min, e.steady_error_max);
      value_check("peak_abs_u", m.peak_abs_u, e.peak_abs_u_min, e.peak_abs_u_max);
      value_check("tv_u_per_s", m.tv_u_per_s, e.tv_u_per_s_min, e.tv_u_per_s_max);
      if (e.converged && m.converged() != *e.converged)
        out.push_back(who + "converged " + (m.converged() ? "true" : "false") + ", expected " +
                      (*e.converged ? "true" : "false"));
    }
  }
  return out;
}

}  // namespace hosm::app
