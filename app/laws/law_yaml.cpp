#include "laws/law_yaml.hpp"

#include "ground/format.hpp"
#include "laws/estimator_spec.hpp"

namespace hosm::app {

std::vector<std::string> law_keys() {
  return {"type", "kappa", "kappa_far", "gains", "c", "stage_weights", "inner", "level", "robust", "P", "Q", "tau", "label",
          "discretization", "gamma_hat", "estimate_disturbance", "integrated_bounds", "feedforward",
          "anti_windup", "a", "separation", "current_bandwidth", "velocity_scale", "velocity_limit", "estimator"};
}

std::vector<std::string> cascade_keys() {
  return {"anti_windup", "a", "separation", "current_bandwidth", "velocity_scale", "velocity_limit"};
}

namespace {

// feedforward: none | gravity | electrical | [gravity, electrical]
void parse_feedforward(const YamlRef& node, LawSpec& s) {
  std::vector<YamlRef> items;
  if (node.is_sequence())
    for (std::size_t i = 0; i < node.size(); ++i) items.push_back(node.item(i));
  else
    items.push_back(node);
  for (const auto& it : items) {
    const std::string v = it.as_string();
    if (v == "gravity") s.feedforward_gravity = true;
    else if (v == "electrical") s.feedforward_electrical = true;
    else if (v == "none" && items.size() == 1) {
    } else
      it.fail("expected none, gravity (a current drive: the nominal gravity current) or electrical (a voltage "
              "drive: the nominal R i + k_e omega), got '" + v + "'");
  }
}

// The cascade's tuning rule (hosm::tune_cascade); the plant and the period come from the scenario.
CascadeSpec parse_cascade(const YamlRef& node) {
  CascadeSpec c;
  if (auto aw = node.maybe("anti_windup")) {
    const std::string v = aw->as_string();
    if (v == "back-calculation") c.rule.anti_windup = AntiWindup::back_calculation;
    else if (v == "conditional") c.rule.anti_windup = AntiWindup::conditional;
    else if (v == "none") c.rule.anti_windup = AntiWindup::none;
    else aw->fail("expected back-calculation, conditional or none, got '" + v + "'");
  }
  c.rule.symmetric_optimum_a = node.get_in("a", 1.0 + 1e-9, 100.0, c.rule.symmetric_optimum_a);
  c.rule.position_separation = node.get_in("separation", 1.0 + 1e-9, 1000.0, c.rule.position_separation);
  c.rule.current_bandwidth = node.get_non_negative("current_bandwidth", 0.0);
  c.rule.velocity_scale = node.get_in("velocity_scale", 1e-3, 1e3, 1.0);
  if (node.has("velocity_limit")) c.velocity_limit = node.get_positive("velocity_limit");
  return c;
}

}  // namespace

LawSpec parse_law(const YamlRef& node, int r, bool gains_required) {
  LawSpec s;
  s.r = r;
  const YamlRef type = node.child("type");
  const auto kind = law_kind_named(type.as_string());
  if (!kind) type.fail("unknown law '" + type.as_string() + "' (known: " + law_kind_list() + ")");
  s.kind = *kind;
  if (auto f = node.maybe("feedforward")) parse_feedforward(*f, s);
  if (s.kind == LawKind::cascade_pid) {
    // The cascade's gains come from its tuning rule, not from the keys of the homogeneous laws.
    for (const char* k : {"kappa", "kappa_far", "gains", "c", "stage_weights", "inner", "level", "robust", "P", "Q", "tau", "gamma_hat",
                          "estimate_disturbance", "integrated_bounds", "discretization"})
      if (node.has(k)) node.child(k).fail("does not apply to cascade-pid (its gains come from its tuning rule)");
    s.cascade = parse_cascade(node);
    s.robust = false;
    s.label = node.get_string("label", name_of(s.kind));
    if (s.label.empty() || s.label.size() > 80) node.child("label").fail("a label has 1 to 80 characters");
    return s;
  }
  for (const auto& k : cascade_keys())
    if (node.has(k)) node.child(k).fail("applies to type cascade-pid only");
  if (auto k = node.maybe("kappa")) s.kappa = k->as_number_or_fraction();
  if (auto k = node.maybe("kappa_far")) s.kappa_far = k->as_number_or_fraction();
  if (auto d = node.maybe("discretization")) {
    const std::string v = d->as_string();
    if (v == "explicit") s.discretization = Discretization::explicit_hold;
    else if (v == "implicit") s.discretization = Discretization::implicit;
    else if (v == "integrate") s.discretization = Discretization::integrate;
    else d->fail("expected explicit, implicit or integrate, got '" + v + "'");
  }
  // integrate: the law is of the (r+1)-chain (z, s^(r)), so it takes r + 1 gains.
  const int n = s.discretization == Discretization::integrate ? r + 1 : r;
  if (gains_required || node.has("gains")) {
    s.gains = node.get_doubles("gains");
    if (static_cast<int>(s.gains.size()) != n)
      node.child("gains").fail("expected " + std::to_string(n) + " gains (" +
                               (n == r ? "a chain of order " + std::to_string(r)
                                       : "discretization: integrate, the chain of order r + 1 = " + std::to_string(n)) +
                               "), got " + std::to_string(s.gains.size()));
  }
  if (auto sw = node.maybe("stage_weights")) {
    if (s.kind != LawKind::hong && s.kind != LawKind::hm)
      sw->fail("applies to hong and hm only (the weights of their Lyapunov function, which the certificate uses)");
    s.stage_weights = node.get_doubles("stage_weights");
    if (static_cast<int>(s.stage_weights.size()) != n)
      sw->fail("expected " + std::to_string(n) + " weights, one per stage, got " + std::to_string(s.stage_weights.size()));
    for (double a : s.stage_weights)
      if (!(a > 0.0) || !std::isfinite(a)) sw->fail("every weight must be positive and finite, got " + num(a));
  }
  if (node.has("gamma_hat")) s.gamma_hat = node.get_positive("gamma_hat");
  s.estimate_disturbance = node.get_bool("estimate_disturbance", false);
  if (auto b = node.maybe("integrated_bounds")) {
    b->check_keys({"gamma_m", "gamma_M", "phibar"});
    PlantBounds pb;
    pb.gamma_m = b->get_positive("gamma_m");
    pb.gamma_M = b->get_positive("gamma_M");
    pb.phibar = b->get_non_negative("phibar");
    if (pb.gamma_M < pb.gamma_m) b->child("gamma_M").fail("must be >= gamma_m = " + num(pb.gamma_m));
    s.integrated_bounds = pb;
  }
  if (auto e = node.maybe("estimator")) s.estimator = parse_estimator(*e, r);
  s.c = node.get_double("c", 1.0);
  if (auto in = node.maybe("inner")) {
    const auto k = law_kind_named(in->as_string());
    if (!k || (*k != LawKind::hong && *k != LawKind::hm)) in->fail("expected hong or hm, got '" + in->as_string() + "'");
    s.inner = *k;
  }
  if (auto lv = node.maybe("level")) {
    s.level = lv->as_double();
    if (!(*s.level > 0)) lv->fail("the switching level must be > 0, got " + num(*s.level));
  }
  s.robust = node.get_bool("robust", s.traits().robust_default);
  s.P = node.get_double("P", 1.0);
  s.Q = node.get_double("Q", 1.0);
  s.tau = node.get_positive("tau", 1.0);
  s.label = node.get_string("label", name_of(s.kind));
  if (s.label.empty() || s.label.size() > 80) node.child("label").fail("a label has 1 to 80 characters");
  return s;
}

}  // namespace hosm::app
