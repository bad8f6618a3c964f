// Joint tuning of the nested laws' gains (see joint_tune.hpp for the method).
//
// Decisions, each from a check that was run:
//  - l_1 fixed (default 1): the earlier version measured that with l_1 free the optimiser lowers
//    l_1 and the peak |ω| at the same C = C_min, moving towards a slower law until the margin
//    binds. l_1 is not an exact time scale here (a time scaling maps the pair (law, V) to the
//    law with other gains and a V with stage weights λ^{(i−1)(m_i+1)}), but at κ = 0 the least
//    l_r/l_1 for C/l_1 ≥ 0.05 at r = 6 was smallest at l_1 = 1 among l_1 ∈ {0.1, 0.3, 1, 3, 10}.
//  - The κ = 0 start (linear_start): with l_1 = 1, min_decay = 0.2 the exact design needs
//    l_r = 2.21, 5.96, 325, 7.7e7 at r = 3, 4, 5, 6: the gains must grow doubly exponentially
//    even for the linear member.
//  - The profile in l_r (joint_tune.hpp, point 3): at r = 4, modified law, κ = −1/5, min_decay =
//    0.2, it reached l_4 = 1902 through the continuation, where Subplex on an exact penalty in
//    all log-gains reached 3224 and the induction 1.8e5.
//  - Continuation in κ, not in r: starting order r from the order-(r−1) result with a large l_r
//    (the earlier version) needs the subsystem's C well above the margin, which at κ = −1/6 puts
//    l_4 near 190 for the modified law at r = 5 and then no l_5 ≤ 1e12 passes.
//  - The same Halton points at every evaluation (check_decay is deterministic), so the objective
//    is a deterministic function of the gains.
#include "tuning/joint_tune.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "ground/errors.hpp"
#include "ground/interrupt.hpp"
#include "hosm/hong.hpp"

namespace hosm::app {
namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }
using Vec = std::vector<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<NestedLaw> make_law(NestedKind kind, int r, double kappa, double c, const Vec& gains) {
  if (kind == NestedKind::hong) return std::make_unique<HongLaw>(r, kappa, gains);
  return std::make_unique<HongModifiedLaw>(r, kappa, gains, c);
}

std::string gains_text(const Vec& l) {
  std::ostringstream s;
  s << std::setprecision(4) << "(";
  for (std::size_t i = 0; i < l.size(); ++i) s << (i ? ", " : "") << l[i];
  s << ")";
  return s.str();
}

// The least x ∈ [lo, hi] (log l_r) with ok(x), for ok non-decreasing in x, to within tol, with
// a bracket started around the guess g. Returns +inf if ok(hi) fails.
template <class F>
double least_passing(F&& ok, double lo, double hi, double g, double tol) {
  g = std::clamp(g, lo, hi);
  double a = std::max(lo, g - 0.25), b = std::min(hi, g + 0.25);
  // Upwards in steps of e^0.7 ≈ 2, not growing: the passing l_r can be a window, closed above
  // where V̇ stops being resolved in doubles, and a growing step jumped over it.
  while (!ok(b)) {
    if (b >= hi) return kInf;
    a = b;
    b = std::min(hi, b + 0.7);
  }
  for (double step = 0.5; a > lo && ok(a); step *= 2.0) {
    b = a;
    a = std::max(lo, a - step);
  }
  if (a <= lo && ok(a)) return lo;
  while (b - a > tol) {
    const double m = 0.5 * (a + b);
    (ok(m) ? b : a) = m;
  }
  return b;
}

// The sampled C of a law on {V = 1} (a: stage weights of V_a; empty: the paper's V), or −inf when
// the check is unresolved (the interval enclosure of V̇ at a local maximum reaches 0: no evidence
// at all); counts the points and the check into samples, checks, and hands the report to *rep.
double sampled_C(const NestedLaw& law, std::span<const double> a, const LevelSetOptions& lo, long& samples, long& checks,
                 DecayReport* rep) {
  std::unique_ptr<StageWeightedLyapunov> Va;
  if (!a.empty()) Va = std::make_unique<StageWeightedLyapunov>(law, a);
  const Lyapunov& V = Va ? static_cast<const Lyapunov&>(*Va) : law;
  DecayReport d = check_decay({law, V, law.weights(), law.decay_exponent()}, lo);
  samples += d.evaluations;
  ++checks;
  const double C = std::isfinite(d.C) && d.resolved ? d.C : -kInf;
  if (rep) *rep = std::move(d);
  return C;
}

// Subplex on f from x (in place), within [lo, hi]; f's best point is kept by the caller.
void subplex(Vec& x, double lo, double hi, int max_eval, double step, const std::function<double(const Vec&)>& f) {
  if (x.empty()) return;
  struct Ctx {
    const std::function<double(const Vec&)>* f;
  } ctx{&f};
  nlopt::opt o(nlopt::LN_SBPLX, static_cast<unsigned>(x.size()));
  o.set_lower_bounds(lo);
  o.set_upper_bounds(hi);
  o.set_min_objective([](const Vec& xv, Vec&, void* d) { return (*static_cast<Ctx*>(d)->f)(xv); }, &ctx);
  o.set_initial_step(step);
  o.set_xtol_rel(1e-4);
  o.set_maxeval(max_eval);
  double fmin = 0.0;
  try {
    (void)o.optimize(x, fmin);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception&) {
    // roundoff_limited and the like: the caller keeps the best point it saw
  }
}

}  // namespace

Vec linear_start(int r, double l1, double min_decay, double gain_max) {
  Vec l(ix(r), l1);
  if (r == 1) return l;
  const double lo = std::log(1e-2 * l1), hi = std::log(gain_max);
  // For given l_2..l_{r−1}: the least l_r with C ≥ min_decay (V̇ = wᵀMw has −l_r w_r² as its
  // only l_r term, so C is non-decreasing in l_r).
  auto least_lr = [&](const Vec& x, double guess) {
    Vec g = l;
    for (int i = 1; i + 1 < r; ++i) g[ix(i)] = std::exp(x[ix(i - 1)]);
    auto ok = [&](double y) {
      g.back() = std::exp(y);
      return linear_decay_constant(g) >= min_decay;
    };
    return least_passing(ok, lo, hi, guess, 1e-4);
  };
  // Start from the order-(r−1) design with its last gain × 1.5 (the optimum at order r keeps
  // l_2..l_{r−2} close and raises l_{r−1}: at r = 5, l = (1, 1.39, 2.25, 7.55, 325) against
  // (1, 1.34, 2.25, 5.96) at r = 4, min_decay = 0.2).
  Vec x(ix(r - 2));
  if (r >= 3) {
    const Vec sub = linear_start(r - 1, l1, min_decay, gain_max);
    for (int i = 1; i + 1 < r; ++i) x[ix(i - 1)] = std::log(sub[ix(i)]) + (i + 2 == r ? std::log(1.5) : 0.0);
  }
  double guess = std::log(l1) + 2.0;
  double best = kInf;
  Vec best_x = x;
  auto f = [&](const Vec& xv) {
    const double y = least_lr(xv, guess);
    if (y < best) {
      best = y;
      best_x = xv;
      guess = y;
    }
    if (std::isfinite(y)) return y;
    Vec g = l;  // infeasible up to gain_max: lead back by the C there
    for (int i = 1; i + 1 < r; ++i) g[ix(i)] = std::exp(xv[ix(i - 1)]);
    g.back() = gain_max;
    return hi + 10.0 + 10.0 * std::min(10.0, (min_decay - linear_decay_constant(g)) / min_decay);
  };
  (void)f(x);
  subplex(x, lo, hi, 2000, 0.3, f);
  for (int i = 1; i + 1 < r; ++i) l[ix(i)] = std::exp(best_x[ix(i - 1)]);
  l.back() = std::isfinite(best) ? std::exp(best) : gain_max;
  return l;
}

JointTuneResult joint_tune(int r, const JointTuneOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (opt.kappas.empty()) throw std::invalid_argument("kappas: at least one kappa is needed");
  if (r < 1 || r > kMaxOrder) throw std::invalid_argument("r: the order must be in [1, 16]");
  if (!(opt.gain_min > 0.0) || !(opt.gain_max > opt.gain_min) || !std::isfinite(opt.gain_max))
    throw std::invalid_argument("gain_min, gain_max: need 0 < min < max < inf");
  if (!(opt.l1 > 0.0) || !std::isfinite(opt.l1)) throw std::invalid_argument("l1: must be positive and finite");
  if (!(opt.min_decay > 0.0) || !std::isfinite(opt.min_decay)) throw std::invalid_argument("min_decay: must be positive");
  if (!(opt.start_decay >= 0.0) || !std::isfinite(opt.start_decay)) throw std::invalid_argument("start_decay: must be >= 0 and finite");
  if (opt.kind == NestedKind::modified && opt.c != 1.0)
    throw std::invalid_argument("c: the joint method starts from the linear law at kappa = 0, which is the modified law only for c = 1");
  for (double k : opt.kappas) {
    (void)make_law(opt.kind, r, k, opt.c, Vec(ix(r), 1.0));  // validates κ
    if (k > 0.0) throw std::invalid_argument("kappas: the joint method needs kappa <= 0 (V^H is not C1 for kappa > 0)");
  }
  const bool given_start = !opt.start_gains.empty();
  if (given_start && static_cast<int>(opt.start_gains.size()) != r)
    throw std::invalid_argument("start_gains: expected " + std::to_string(r) + " values");
  if (given_start && opt.kappas.size() != 1) throw std::invalid_argument("kappas: a given start needs exactly one kappa");
  if (!opt.stage_weights.empty() && (static_cast<int>(opt.stage_weights.size()) != r || !given_start))
    throw std::invalid_argument("stage_weights: need r values and a given start");
  JointTuneResult res;
  const double target = *std::min_element(opt.kappas.begin(), opt.kappas.end());
  const double lo = std::log(opt.gain_min), hi = std::log(opt.gain_max);

  // The sampled C at κ, and the |ω| peak, for gains l (search sample or a given one).
  LevelSetOptions search = opt.search;
  const bool weighted = !opt.stage_weights.empty();
  auto measure_C = [&](double kappa, const Vec& l, const LevelSetOptions& lo_opt, DecayReport* rep = nullptr) {
    if (kappa == 0.0 && !weighted && (opt.kind == NestedKind::hong || opt.c == 1.0)) return linear_decay_constant(l);  // exact
    return sampled_C(*make_law(opt.kind, r, kappa, opt.c, l), opt.stage_weights, lo_opt, res.samples, res.checks, rep);
  };
  auto measure_peak = [&](double kappa, const Vec& l, const LevelSetOptions& lo_opt) {
    const auto law = make_law(opt.kind, r, kappa, opt.c, l);
    return max_abs_control_on_level({*law, *law, law->weights(), law->decay_exponent()}, lo_opt);
  };
  // The κ in force at a step: the path's κ and every listed κ it has passed.
  auto in_force = [&](double kappa) {
    Vec ks{kappa};
    for (double k : opt.kappas)
      if (k >= kappa && k != kappa) ks.push_back(k);
    return ks;
  };
  auto min_C = [&](const Vec& ks, const Vec& l) {
    double m = kInf;
    for (double k : ks) {
      m = std::min(m, measure_C(k, l, search));
      if (m < opt.min_decay) break;  // enough to know it fails
    }
    return m;
  };
  auto peak_of = [&](const Vec& ks, const Vec& l) {
    double p = 0.0;
    for (double k : ks) p = std::max(p, measure_peak(k, l, search));
    return p;
  };
  auto over_budget = [&] { return opt.time_budget > 0.0 && elapsed() > opt.time_budget; };

  // One κ step: the profile optimisation from the gains l0. Returns the step (feasible or not).
  auto step_at = [&](double kappa, const Vec& l0) {
    const Vec ks = in_force(kappa);
    KappaStep st;
    st.kappa = kappa;
    Vec l = l0;
    double best = kInf, guess = std::log(l0.back());
    Vec best_l;
    auto profile = [&](const Vec& x) {
      throw_if_interrupted();
      if (over_budget() && !best_l.empty()) throw nlopt::forced_stop();
      ++res.evaluations;
      Vec g = l;
      for (int i = 1; i + 1 < r; ++i) g[ix(i)] = std::exp(x[ix(i - 1)]);
      double best_C = -kInf;  // the best (resolved) C seen along l_r
      auto ok = [&](double y) {
        g.back() = std::exp(y);
        const double C = min_C(ks, g);
        best_C = std::max(best_C, C);
        return C >= opt.min_decay;
      };
      const double y = least_passing(ok, lo, hi, guess, 0.02);
      if (!std::isfinite(y))  // infeasible up to gain_max: lead back towards feasibility by the best C seen
        return hi + 10.0 + 10.0 * std::min(10.0, (opt.min_decay - best_C) / opt.min_decay);
      g.back() = std::exp(y);
      const double p = peak_of(ks, g);
      const double obj = std::log(std::max(p, 1e-300));
      if (obj < best) {
        best = obj;
        best_l = g;
        guess = y;
      }
      return obj;
    };
    Vec x;
    for (int i = 1; i + 1 < r; ++i) x.push_back(std::clamp(std::log(l0[ix(i)]), lo, hi));
    (void)profile(x);
    if (r >= 3 && !over_budget()) subplex(x, lo, hi, opt.max_evaluations, 0.2, profile);
    if (!best_l.empty()) {
      st.feasible = true;
      st.gains = best_l;
      st.peak_control = std::exp(best);
      st.C = min_C(ks, best_l);
    } else {
      st.gains = l0;
    }
    return st;
  };

  // 1. κ = 0 (exact), 2. continuation in κ; or the given start at the target.
  Vec gains = given_start ? opt.start_gains
                          : linear_start(r, opt.l1, opt.start_decay > 0.0 ? opt.start_decay : opt.min_decay, opt.gain_max);
  if (given_start) {
    KappaStep s0;
    s0.kappa = target;
    s0.gains = gains;
    s0.C = min_C(in_force(target), gains);
    s0.feasible = s0.C >= opt.min_decay;
    s0.peak_control = peak_of(in_force(target), gains);
    res.path.push_back(s0);
    const KappaStep st = step_at(target, gains);  // all gains at once, from the given start
    if (st.feasible) {
      gains = st.gains;
      res.path.push_back(st);
    }
    if (opt.progress) {
      std::ostringstream s;
      s << "joint r=" << r << ": from the given start at kappa = " << target << ": l = " << gains_text(gains)
        << ", C = " << (st.feasible ? st.C : s0.C) << ", peak |u| = " << (st.feasible ? st.peak_control : s0.peak_control)
        << " (" << std::fixed << std::setprecision(1) << elapsed() << " s)";
      opt.progress(s.str());
    }
  } else {
    KappaStep s0;
    s0.kappa = 0.0;
    s0.gains = gains;
    s0.C = r == 1 ? opt.min_decay : linear_decay_constant(gains);
    s0.feasible = s0.C >= opt.min_decay;
    s0.peak_control = std::sqrt(2.0) * gains.back();  // |ω| = l_r |w_r| ≤ l_r √2 on |w|²/2 = 1
    res.path.push_back(s0);
    if (opt.progress) {
      std::ostringstream s;
      s << "joint r=" << r << ": kappa = 0 (exact): l = " << gains_text(gains) << ", C = " << s0.C;
      opt.progress(s.str());
    }
  }
  const int steps = opt.kappa_steps > 0 ? opt.kappa_steps : r + 1;
  double kappa = given_start ? target : 0.0, h = target / steps;
  int halvings = 0;
  std::string stop;
  while (kappa > target && target < 0.0) {
    if (over_budget()) {
      stop = "time budget spent";
      break;
    }
    const double next = std::max(target, kappa + h);
    const KappaStep st = step_at(next, gains);
    if (!st.feasible) {
      if (halvings < 3) {
        ++halvings;
        h *= 0.5;
        continue;
      }
      std::ostringstream s;
      s << "no gains <= " << opt.gain_max << " give C >= " << opt.min_decay << " at kappa = " << next
        << " (continuing from kappa = " << kappa << ")";
      stop = s.str();
      break;
    }
    kappa = next;
    gains = st.gains;
    if (halvings > 0) {  // the step that failed was a hard stretch: grow back towards the nominal step
      --halvings;
      h *= 2.0;
    }
    res.path.push_back(st);
    if (opt.progress) {
      std::ostringstream s;
      s << "joint r=" << r << ": kappa = " << kappa << ": l = " << gains_text(gains) << ", C = " << st.C
        << ", peak |u| = " << st.peak_control << " (" << std::fixed << std::setprecision(1) << elapsed() << " s)";
      opt.progress(s.str());
    }
  }
  res.kappa_reached = kappa;
  res.gains = gains;
  if (r == 1 || target == 0.0) res.kappa_reached = target;

  // 3. The dense re-check at every listed κ, with cutting planes at the target.
  auto recheck = [&] {
    res.C.clear();
    res.C_recheck.clear();
    res.peak_control = 0.0;
    bool all = true;
    std::vector<Vec> worst;
    for (double k : opt.kappas) {
      DecayReport d;
      res.C.push_back(measure_C(k, res.gains, search));
      const double Cr = measure_C(k, res.gains, opt.recheck, &d);
      res.C_recheck.push_back(Cr);
      if (!d.claim.empty()) res.claim = d.claim;
      res.peak_control = std::max(res.peak_control, measure_peak(k, res.gains, opt.recheck));
      if (!(Cr > 0.0) || !d.decreasing) {
        all = false;
        for (std::size_t j = 0; j < d.local_maxima.size() && j < 3; ++j) worst.push_back(d.local_maxima[j]);
      }
    }
    return std::pair{all, worst};
  };
  const bool reached = stop.empty() && res.kappa_reached == target;
  auto [passed, worst] = recheck();
  for (int round = 1; reached && !passed && round < opt.max_rounds && !over_budget(); ++round) {
    for (Vec& w : worst) search.extra_directions.push_back(std::move(w));
    const KappaStep st = step_at(target, res.gains);
    if (!st.feasible) break;
    res.gains = st.gains;
    res.path.push_back(st);
    std::tie(passed, worst) = recheck();
  }
  bool kept_start = false;
  if (given_start && reached && !passed && res.gains != opt.start_gains) {
    // The optimised gains fail the dense re-check: fall back to the start, which is certified
    // when it passes the same re-check (measured: Hong, r = 6, from the weighted start).
    const auto optimised = std::tuple{res.gains, res.C, res.C_recheck, res.claim, res.peak_control};
    res.gains = opt.start_gains;
    std::tie(passed, worst) = recheck();
    kept_start = passed;
    if (!passed) std::tie(res.gains, res.C, res.C_recheck, res.claim, res.peak_control) = optimised;  // report the optimised
  }
  res.ok = reached && passed;
  if (res.ok && kept_start) res.message = "ok (the given start: the optimised gains failed the dense re-check)";
  else if (res.ok) res.message = "ok";
  else if (!reached) res.message = "the continuation in kappa stopped at kappa = " + std::to_string(res.kappa_reached) + ": " + stop;
  else res.message = "the gains at the target fail the dense re-check (dV/dt >= 0 found, or not resolved in doubles)";
  res.seconds = elapsed();
  return res;
}

WeightedTuneResult weighted_tune(int r, const WeightedTuneOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (r < 2 || r > kMaxOrder) throw std::invalid_argument("r: the weighted induction needs an order in [2, 16]");
  if (!(opt.kappa < 0.0)) throw std::invalid_argument("kappa: the weighted induction needs kappa < 0");
  (void)make_law(opt.kind, r, opt.kappa, opt.c, Vec(ix(r), 1.0));  // validates κ and c
  if (!(opt.l1 > 0.0) || !std::isfinite(opt.l1)) throw std::invalid_argument("l1: must be positive and finite");
  if (!(opt.min_decay > 0.0) || !std::isfinite(opt.min_decay)) throw std::invalid_argument("min_decay: must be positive");
  if (!(opt.gain_max > opt.l1) || !std::isfinite(opt.gain_max)) throw std::invalid_argument("gain_max: must exceed l1");
  WeightedTuneResult res;
  LevelSetOptions search = opt.search;
  auto over_budget = [&] { return opt.time_budget > 0.0 && elapsed() > opt.time_budget; };
  // The sampled C of the order-i chain (gains l, weights a: both of size i), −inf when unresolved.
  auto measure = [&](const Vec& l, const Vec& a, const LevelSetOptions& lo, DecayReport* rep = nullptr) {
    throw_if_interrupted();
    const auto law = make_law(opt.kind, static_cast<int>(l.size()), opt.kappa, opt.c, l);
    return sampled_C(*law, a, lo, res.samples, res.checks, rep);
  };
  Vec l{opt.l1}, a{1.0};
  double C_prev = kInf;
  auto report = [&](int i, double C) {
    res.stages.push_back({i, l, a, C});
    if (opt.progress) {
      std::ostringstream s;
      s << "weighted r=" << r << ": order " << i << ": l = " << gains_text(l) << ", a = " << gains_text(a) << ", C = " << C
        << " (" << std::fixed << std::setprecision(1) << elapsed() << " s)";
      opt.progress(s.str());
    }
  };
  // Appends stage i to (l, a): the least l_i over the trial weights; false if none passes.
  auto append = [&](int i) {
    const double lo = std::log(std::max(opt.l1, l.back())), hi = std::log(opt.gain_max);
    double best_y = kInf, best_a = 0.0;
    for (int k = 0; k <= (i == 2 ? 0 : opt.max_weight_decades); ++k) {
      if (over_budget()) break;
      const double ai = a.back() * std::pow(10.0, -k);
      Vec lt = l, at = a;
      lt.push_back(0.0);
      at.push_back(ai);
      auto ok = [&](double y) {
        lt.back() = std::exp(y);
        return measure(lt, at, search) >= opt.min_decay;
      };
      const double y = least_passing(ok, lo, hi, std::isfinite(best_y) ? best_y : lo + 1.0, 0.05);
      if (y < best_y - 1e-9) {
        best_y = y;
        best_a = ai;
      }
    }
    if (!std::isfinite(best_y)) return false;
    l.push_back(std::exp(best_y));
    a.push_back(best_a);
    return true;
  };
  // Raises the order-i chain's C by moving log a_2..a_i (gains fixed).
  auto polish = [&] {
    if (a.size() < 2 || opt.polish_evaluations <= 0 || over_budget()) return measure(l, a, search);
    Vec x;
    for (std::size_t j = 1; j < a.size(); ++j) x.push_back(std::log(a[j]));
    double best = measure(l, a, search);
    Vec best_a = a;
    auto f = [&](const Vec& xv) {
      if (over_budget()) throw nlopt::forced_stop();
      Vec at = a;
      for (std::size_t j = 1; j < at.size(); ++j) at[j] = std::exp(xv[j - 1]);
      const double C = measure(l, at, search);
      if (C > best) {
        best = C;
        best_a = at;
      }
      return std::isfinite(C) ? -C : 1e300;
    };
    subplex(x, std::log(1e-300), std::log(1e300), opt.polish_evaluations, 1.0, f);
    a = best_a;
    return best;
  };
  std::string stop;
  for (int i = 2; i <= r; ++i) {
    if (over_budget()) {
      stop = "time budget spent at order " + std::to_string(i);
      break;
    }
    if (!append(i)) {
      std::ostringstream s;
      s << "order " << i << ": no l_" << i << " <= " << opt.gain_max << " gives C >= " << opt.min_decay
        << " for any trial weight (the order-" << i - 1 << " chain has C = " << C_prev << ")";
      stop = s.str();
      break;
    }
    C_prev = polish();
    report(i, C_prev);
  }
  res.gains = l;
  res.stage_weights = a;
  const bool reached = stop.empty() && static_cast<int>(l.size()) == r;
  if (reached) {
    for (int round = 0; round < opt.max_rounds; ++round) {
      DecayReport d;
      res.C_search = measure(l, a, search);
      res.C_recheck = measure(l, a, opt.recheck, &d);
      res.claim = d.claim;
      if (d.decreasing && res.C_recheck > 0.0) {
        res.ok = true;
        break;
      }
      if (round + 1 == opt.max_rounds || over_budget()) break;
      // Cutting planes: the re-check's worst points join the search sample; redo the last stage.
      for (std::size_t j = 0; j < d.local_maxima.size() && j < 3; ++j) search.extra_directions.push_back(d.local_maxima[j]);
      l.pop_back();
      a.pop_back();
      if (!append(r)) {
        stop = "order " + std::to_string(r) + ": no gains pass after the re-check's worst points joined the sample";
        break;
      }
      (void)polish();
      res.gains = l;
      res.stage_weights = a;
      report(r, measure(l, a, search));
    }
  }
  res.seconds = elapsed();
  if (res.ok) res.message = "ok";
  else if (!stop.empty()) res.message = stop;
  else res.message = "the gains fail the dense re-check (dV/dt >= 0 found, or not resolved in doubles)";
  return res;
}

}  // namespace hosm::app
