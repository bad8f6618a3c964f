#include "analysis/certificate.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include "hosm/hong.hpp"
#include "hosm/rigorous.hpp"

namespace hosm::app {
namespace {

// One homogeneous law of the nested family with its Lyapunov function.
struct Nested {
  std::unique_ptr<NestedLaw> law_;
  std::unique_ptr<StageWeightedLyapunov> weighted_;  // the scenario's stage_weights: V_a instead of V
  Nested(LawKind kind, int r, double kappa, const std::vector<double>& l, double c, const std::vector<double>& a = {}) {
    if (kind == LawKind::hong) law_ = std::make_unique<HongLaw>(r, kappa, l);
    else law_ = std::make_unique<HongModifiedLaw>(r, kappa, l, c);
    if (!a.empty()) weighted_ = std::make_unique<StageWeightedLyapunov>(*law_, a);
  }
  [[nodiscard]] const Law& law() const { return *law_; }
  [[nodiscard]] const Lyapunov& V() const { return weighted_ ? static_cast<const Lyapunov&>(*weighted_) : *law_; }
  [[nodiscard]] std::span<const double> stage_weights() const {  // empty: the paper's V
    return weighted_ ? weighted_->stage_weights() : std::span<const double>{};
  }
  [[nodiscard]] const NestedChain& chain() const { return law_->chain(); }
  [[nodiscard]] double alpha() const { return law_->decay_exponent(); }
  [[nodiscard]] HomogeneousPair pair() const { return {law(), V(), law_->weights(), alpha()}; }
};

std::string num_text(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

// Checks one law; returns the C the bound may use (> 0), or 0 with the reason filled.
double certified_C(const Nested& n, const LawSpec& spec, const LevelSetOptions& opt, const IntervalCheckOptions& iv,
                   const std::string& name, std::vector<LawCheck>& checks, std::string& reason) {
  LawCheck d;
  d.role = name;
  d.description = n.law().describe();
  d.alpha = n.alpha();
  const auto smooth = smoothness_failure(n.chain());
  const DecayReport rep = check_decay(n.pair(), opt);
  d.C_sampled = std::isfinite(rep.C) ? rep.C : NAN;
  d.C = d.C_sampled;
  d.C_source = "sampled";
  d.decreasing = rep.decreasing;
  d.C1 = !smooth;
  const int r = n.law().order();
  if (smooth) d.interval_check = "not run: V is not C1";
  else if (r > iv.max_order) d.interval_check = "not run: r = " + std::to_string(r) + " > " + std::to_string(iv.max_order);
  else {
    const IntervalVerdict v = interval_check(*n.law_, iv, n.stage_weights());
    d.interval_check = v.verdict;
    if (v.verdict != "refuted") {
      d.C_lower = v.C_lower;
      d.C_upper = v.C_upper;
    }
    if (v.verdict == "proved") {
      d.C = v.C_lower;
      d.C_source = "interval lower bound";
    } else if (v.verdict == "refuted") {
      d.decreasing = false;
      d.counterexample = v.counterexample;
    }
  }
  double C = 0.0;
  if (smooth) reason = name + ": V is not C1: " + *smooth;
  else if (d.interval_check == "refuted") {
    std::string z;
    for (double x : d.counterexample) z += (z.empty() ? "" : ", ") + num_text(x);
    reason = name + ": the interval check refutes dV/dt < 0 on the unit level set (dV/dt >= 0 at z = (" + z + "))";
  } else if (!rep.decreasing) reason = name + ": V does not decrease on its whole unit level set (max dV/dt = " +
                                       std::to_string(rep.worst_vdot) + " > 0)";
  else if (!rep.geometric_condition) reason = name + ": dV/dz_r * omega > 0 somewhere (Theorem 4 does not apply)";
  else C = d.C;
  if (C > 0.0 && spec.robust) {
    const RobustLaw robust(std::shared_ptr<const Law>(&n.law(), [](const Law*) {}), spec.bounds, spec.P, spec.Q);
    LevelSetOptions ro = opt;
    ro.samples = std::max(2000, opt.samples / 4);
    const RobustReport rr = check_robust(n.pair(), robust, ro);
    d.robust_ok = rr.ok;
    if (!rr.ok) {
      reason = name + ": under the worst phi, gamma dV/dt exceeds the pure chain's";
      C = 0.0;
    }
  }
  if (!(n.alpha() < 1.0) && C > 0.0) {
    reason = name + ": alpha >= 1 (kappa >= 0): convergence is not in finite time";
    C = 0.0;
  }
  checks.push_back(d);
  return C;
}

// What the bound's C rests on, for the certificate's reason.
std::string c_basis(const std::vector<LawCheck>& checks) {
  std::string s;
  for (const LawCheck& k : checks) {
    if (!s.empty()) s += "; ";
    s += k.role + ": C = " + num_text(k.C);
    if (k.C_source == "interval lower bound")
      s += " (rigorous lower bound from the interval check, C in [" + num_text(*k.C_lower) + ", " + num_text(*k.C_upper) +
           "]; sampled " + num_text(k.C_sampled) + ")";
    else
      s += " (sampled evidence, not proved; interval check " + k.interval_check + ")";
  }
  return s;
}

double theorem1(double V0, double C, double alpha) { return V0 <= 0.0 ? 0.0 : finite_time_bound(V0, C, alpha); }

}  // namespace

IntervalVerdict interval_check(const NestedLaw& law, const IntervalCheckOptions& opt, std::span<const double> stage_weights) {
  ProofOptions po;
  po.max_boxes = opt.max_boxes;
  po.c_rel_tol = opt.c_rel_tol;
  const auto* h = dynamic_cast<const HongLaw*>(&law);
  ExactNestedLaw exact = h ? exact_law(*h) : exact_law(dynamic_cast<const HongModifiedLaw&>(law));
  exact.stage_weights.assign(stage_weights.begin(), stage_weights.end());
  const ProofReport p = prove_decay(exact, po);
  IntervalVerdict v;
  v.verdict = to_string(p.verdict);
  v.C_lower = p.C_lower;
  v.C_upper = p.C_upper;
  v.boxes = p.boxes;
  v.counterexample = p.counterexample;
  v.message = p.message;
  return v;
}

Certificate certify_law(const LawSpec& spec, std::span<const double> z0, const LevelSetOptions& opt,
                        const IntervalCheckOptions& iv) {
  Certificate cert;
  const int r = spec.r;
  if (spec.tau != 1.0) {
    cert.reason = "time-rescaled laws are not certified here (divide the unscaled bound by tau)";
    return cert;
  }
  const State z(z0.data(), z0.size());
  std::string reason;
  switch (spec.traits().certifies) {
  case Certifies::theorem1: {
    const Nested n(spec.kind, r, spec.kappa, spec.gains, spec.c, spec.stage_weights);
    const double C = certified_C(n, spec, opt, iv, "law", cert.checks, reason);
    if (C > 0.0) {
      cert.certified = true;
      cert.bound_at = [spec, C](State y) {
        const Nested m(spec.kind, spec.r, spec.kappa, spec.gains, spec.c, spec.stage_weights);
        return theorem1(m.V().value(y), C, m.alpha());
      };
      cert.bound = cert.bound_at(z);
      cert.V0 = n.V().value(z);
      cert.reason = std::string("Theorem 1: V(z0)^(1-alpha) / (C (1-alpha))") +
                    (spec.stage_weights.empty() ? "" : " with V = V_a, the stage-weighted V of the scenario's stage_weights") +
                    "; " + c_basis(cert.checks);
    }
    break;
  }
  case Certifies::outer_inner: {
    const Nested outer(spec.inner, r, -1.0 / r, spec.gains, spec.c);
    const Nested inner(spec.inner, r, spec.kappa, spec.gains, spec.c);
    const double Co = certified_C(outer, spec, opt, iv, "outer", cert.checks, reason);
    const double Ci = reason.empty() ? certified_C(inner, spec, opt, iv, "inner", cert.checks, reason) : 0.0;
    if (Co > 0.0 && Ci > 0.0) {
      const double A = spec.level ? *spec.level : level_A(inner.pair(), spec.gains.back(), opt);
      cert.A = A;
      cert.bound_at = [spec, A, Co, Ci](State y) {
        const int rr = spec.r;
        const Nested o(spec.inner, rr, -1.0 / rr, spec.gains, spec.c), i(spec.inner, rr, spec.kappa, spec.gains, spec.c);
        const double Vi = i.V().value(y);
        const double T_in = theorem1(std::min(Vi, A), Ci, i.alpha());
        return Vi <= A ? T_in : theorem1(o.V().value(y), Co, o.alpha()) + T_in;
      };
      cert.bound = cert.bound_at(z);
      cert.T_inner_from_A = theorem1(A, Ci, inner.alpha());
      cert.certified = std::isfinite(cert.bound) && A > 0.0;
      cert.reason = "T_outer(z0) + T_inner(A) (Theorem 1 for each law); " + c_basis(cert.checks);
      if (!cert.certified) reason = "the level A could not be computed";
    }
    break;
  }
  case Certifies::fixed_time: {
    const Nested far(LawKind::hong, r, spec.kappa_far, spec.gains, spec.c);
    const Nested near(spec.inner, r, spec.kappa, spec.gains, spec.c);
    // The far law has κ1 > 0 (α > 1): its own check, without the finite-time requirement.
    LawCheck d;
    d.role = "far";
    const auto smooth = smoothness_failure(far.chain());
    const DecayReport df = check_decay(far.pair(), opt);
    d.description = far.law().describe();
    d.alpha = far.alpha();
    d.C = std::isfinite(df.C) ? df.C : NAN;
    d.C_sampled = d.C;
    d.C_source = "sampled";
    d.interval_check = smooth ? "not run: V is not C1" : "not run: the far law (kappa > 0) is checked by sampling only";
    d.decreasing = df.decreasing;
    d.C1 = !smooth;
    cert.checks.push_back(d);
    if (smooth) reason = "far: V is not C1: " + *smooth;
    else if (!df.decreasing) reason = "far: V does not decrease on its whole unit level set";
    std::string near_reason;  // the far law's failure, if any, is the one to report
    const double C2 = certified_C(near, spec, opt, iv, "near", cert.checks, near_reason);
    if (reason.empty()) reason = near_reason;
    if (reason.empty() && C2 > 0.0) {
      const double B = spec.level.value_or(1.0);
      const LevelE E = level_E(far.pair(), near.pair(), B, opt);
      const FixedTimeBound b = fixed_time_bound(E.exterior, df.C, spec.kappa_far, B, C2, near.alpha());
      cert.E = E.exterior;
      cert.T_u = b.T_u;
      cert.T_f = b.T_f;
      cert.certified = E.exterior > 0.0 && std::isfinite(b.total());
      cert.bound = b.total();
      const double total = b.total();
      cert.bound_at = [total](State) { return total; };  // uniform in z0
      cert.reason = "T_u + T_f (Section 4.2, T_u with E^(-k1/(2+k1))); " + c_basis(cert.checks);
    }
    break;
  }
  case Certifies::exponential: reason = "linear feedback converges exponentially, never in finite time"; break;
  case Certifies::nothing: reason = "no Lyapunov function for this law in the library"; break;
  }
  if (!cert.certified && cert.reason.empty()) cert.reason = reason;
  else if (!cert.certified) cert.reason = reason.empty() ? cert.reason : reason;
  return cert;
}

}  // namespace hosm::app
