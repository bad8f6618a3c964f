#include "laws/law_spec.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hosm/analysis.hpp"
#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "hosm/rescale.hpp"
#include "hosm/switched.hpp"

namespace hosm::app {
namespace {

struct Homogeneous {
  std::shared_ptr<const Law> law;
  std::shared_ptr<const Lyapunov> V;
  Weights weights{1, 0.0};
  double alpha = 0;
};

Homogeneous make_nested(const std::string& kind, int r, double kappa, const std::vector<double>& gains, double c) {
  if (kind == "hong") {
    auto h = std::make_shared<HongLaw>(r, kappa, gains);
    return {h, h, h->weights(), h->decay_exponent()};
  }
  if (kind == "hm") {
    auto h = std::make_shared<HongModifiedLaw>(r, kappa, gains, c);
    return {h, h, h->weights(), h->decay_exponent()};
  }
  throw std::invalid_argument("inner: expected hong or hm, got '" + kind + "'");
}

}  // namespace

BuiltLaw build_law(const LawSpec& spec) {
  const int r = spec.r;
  if (r < 1 || r > kMaxOrder) throw std::invalid_argument("r: the order must be in [1, " + std::to_string(kMaxOrder) + "]");
  BuiltLaw out;
  const std::string& t = spec.type;
  if (t == "hong" || t == "hm") {
    auto h = make_nested(t, r, spec.kappa, spec.gains, spec.c);
    out.nominal = h.law;
    out.lyapunov = h.V;
  } else if (t == "linear" || t == "pd") {
    auto lin = std::make_shared<LinearFeedback>(spec.gains);
    if (lin->order() != r)
      throw std::invalid_argument("gains: expected " + std::to_string(r) + " values, got " + std::to_string(lin->order()));
    out.nominal = lin;
    if (lin->hurwitz()) out.lyapunov = std::make_shared<QuadraticLyapunov>(*lin);
  } else if (t == "levant") {
    out.nominal = std::make_shared<LevantLaw>(r, spec.gains);
  } else if (t == "bounded") {
    // §4.1: ω_{−1/r} while V̄_k > A, ω̄_k inside; A from (Condition_Saturation).
    if (!(spec.kappa > -1.0 / r && spec.kappa < 0.0))
      throw std::invalid_argument("kappa: the bounded switched law needs k in (-1/r, 0)");
    auto outer = make_nested(spec.inner, r, -1.0 / r, spec.gains, spec.c);
    auto inner = make_nested(spec.inner, r, spec.kappa, spec.gains, spec.c);
    const double A = spec.level ? *spec.level
                                : level_A({*inner.law, *inner.V, inner.weights, inner.alpha}, spec.gains.back());
    if (!(A > 0.0) || !std::isfinite(A)) throw std::invalid_argument("level: could not compute the level A");
    out.nominal = std::make_shared<SwitchedLaw>(outer.law, inner.law, inner.V, A, "bounded");
    out.lyapunov = inner.V;
    out.level = A;
  } else if (t == "fixed-time") {
    // §4.2: ω^H_{k1} (k1 > 0) while V_{k2} > B, ω̄_{k2} (k2 < 0) inside.
    if (!(spec.kappa_far > 0.0 && spec.kappa_far <= 1.0 / r))
      throw std::invalid_argument("kappa_far: the fixed-time law needs k1 in (0, 1/r]");
    if (!(spec.kappa >= -1.0 / r && spec.kappa < 0.0))
      throw std::invalid_argument("kappa: the fixed-time law needs k2 in [-1/r, 0)");
    auto far = make_nested("hong", r, spec.kappa_far, spec.gains, spec.c);
    auto near = make_nested(spec.inner, r, spec.kappa, spec.gains, spec.c);
    const double B = spec.level.value_or(1.0);
    if (!(B > 0.0) || !std::isfinite(B)) throw std::invalid_argument("level: B must be positive");
    out.nominal = std::make_shared<SwitchedLaw>(far.law, near.law, near.V, B, "fixed-time");
    out.lyapunov = near.V;
    out.level = B;
  } else {
    throw std::invalid_argument("law: unknown type '" + t + "' (expected hong, hm, levant, linear, pd, bounded, fixed-time)");
  }
  if (spec.tau != 1.0) {
    out.nominal = std::make_shared<TimeRescaledLaw>(out.nominal, spec.tau);
    if (out.lyapunov) out.lyapunov = std::make_shared<TimeRescaledLyapunov>(out.lyapunov, spec.tau);
  }
  out.law = spec.robust ? std::make_shared<RobustLaw>(out.nominal, spec.bounds, spec.P, spec.Q) : out.nominal;
  out.description = out.law->describe();
  return out;
}

}  // namespace hosm::app
