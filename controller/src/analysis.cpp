#include "hosm/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hosm/homogeneity.hpp"

namespace hosm {
namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }
using Vec = std::vector<double>;

// Halton point k (k ≥ 1) in [−1, 1]^r: deterministic, low-discrepancy directions.
void halton(long k, int r, Vec& out) {
  static constexpr int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  for (int d = 0; d < r; ++d) {
    double f = 1.0, x = 0.0;
    for (long i = k; i > 0; i /= primes[d]) {
      f /= primes[d];
      x += f * static_cast<double>(i % primes[d]);
    }
    out[ix(d)] = 2.0 * x - 1.0;
  }
}

// Moves y along its dilation ray onto {V = level}: ζ_s y with V(ζ_s y) = s^{deg} V(y) = level.
bool to_level(const Lyapunov& V, const Weights& w, double level, const Vec& y, Vec& z) {
  const double v = V.value(y);
  if (!(v > 0.0) || !std::isfinite(v)) return false;
  const double s = std::pow(level / v, 1.0 / V.degree());
  dilate(w, s, y, z);
  return true;
}

// Maximises f over directions y (scale-free objectives): Halton samples, then a pattern
// search from the best few. f returns −inf where undefined.
struct Search {
  double best = -std::numeric_limits<double>::infinity();
  Vec arg;
  long evals = 0;
};

Search maximise(int r, const std::function<double(const Vec&)>& f, const LevelSetOptions& opt) {
  Search out;
  Vec y(ix(r));
  std::vector<std::pair<double, Vec>> top;  // the best `refine` samples
  for (long k = 1; k <= opt.samples; ++k) {
    halton(k, r, y);
    const double v = f(y);
    ++out.evals;
    if (!(v > -std::numeric_limits<double>::infinity())) continue;
    if (static_cast<int>(top.size()) < opt.refine || v > top.back().first) {
      top.emplace_back(v, y);
      std::sort(top.begin(), top.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      if (static_cast<int>(top.size()) > opt.refine) top.pop_back();
    }
  }
  for (auto& [v0, y0] : top) {
    double fv = v0;
    Vec x = y0, trial(ix(r));
    double step = 0.05;
    for (int it = 0; it < opt.max_iter && step > 1e-10; ++it) {
      bool moved = false;
      for (int d = 0; d < r && !moved; ++d)
        for (double sgn : {1.0, -1.0}) {
          trial = x;
          trial[ix(d)] += sgn * step * std::max(1e-3, std::fabs(x[ix(d)]) + 0.1);
          const double tv = f(trial);
          ++out.evals;
          if (tv > fv) {
            fv = tv;
            x = trial;
            moved = true;
            break;
          }
        }
      if (!moved) step *= 0.5;
    }
    if (fv > out.best) {
      out.best = fv;
      out.arg = x;
    }
  }
  return out;
}

}  // namespace

double vdot_pure(const Law& law, const Lyapunov& V, State z) {
  const int r = law.order();
  std::array<double, kMaxOrder> g{};
  V.gradient(z, std::span<double>(g.data(), ix(r)));
  double vd = 0.0;
  for (int j = 0; j + 1 < r; ++j) vd += g[ix(j)] * z[ix(j + 1)];  // Σ ∂V/∂z_j z_{j+1}
  return vd + g[ix(r - 1)] * law.control(z);                      // + ∂V/∂z_r ω(z)
}

DecayReport check_decay(const HomogeneousPair& pair, const LevelSetOptions& opt) {
  const int r = pair.law.order();
  DecayReport rep;
  rep.alpha = pair.alpha;
  Vec z(ix(r));
  std::array<double, kMaxOrder> g{};
  auto f = [&](const Vec& y) {
    if (!to_level(pair.V, pair.weights, 1.0, y, z)) return -std::numeric_limits<double>::infinity();
    pair.V.gradient(z, std::span<double>(g.data(), ix(r)));
    for (int j = 0; j < r; ++j)
      if (!std::isfinite(g[ix(j)])) {
        if (rep.differentiable) {
          rep.differentiable = false;
          rep.nondiff_point = z;
          std::ostringstream s;
          s << "dV/dz_" << j + 1 << " is not finite here";
          rep.nondiff_reason = s.str();
        }
        return -std::numeric_limits<double>::infinity();
      }
    const double u = pair.law.control(z);
    if (g[ix(r - 1)] * u > 1e-12 * (std::fabs(g[ix(r - 1)] * u) + 1.0) && rep.geometric_condition) {
      rep.geometric_condition = false;  // Theorem 4 needs ∂V/∂z_r ω ≤ 0
      rep.geometric_violation = z;
    }
    return vdot_pure(pair.law, pair.V, z);
  };
  const Search s = maximise(r, f, opt);
  rep.evaluations = s.evals;
  rep.worst_vdot = s.best;
  if (!s.arg.empty() && to_level(pair.V, pair.weights, 1.0, s.arg, z)) rep.worst_point = z;
  rep.C = -s.best;
  rep.decreasing = std::isfinite(s.best) && s.best < 0.0;
  return rep;
}

RobustReport check_robust(const HomogeneousPair& pair, const RobustLaw& robust, const LevelSetOptions& opt) {
  const int r = pair.law.order();
  const PlantBounds& b = robust.bounds();
  RobustReport rep;
  rep.worst_ratio = -std::numeric_limits<double>::infinity();
  rep.worst_excess = -std::numeric_limits<double>::infinity();
  Vec z(ix(r));
  std::array<double, kMaxOrder> g{};
  LevelSetOptions o = opt;
  o.samples = std::max(200, opt.samples / 13);
  for (int e = -6; e <= 6; ++e) {
    const double level = std::pow(10.0, e);
    auto f = [&](const Vec& y) {
      if (!to_level(pair.V, pair.weights, level, y, z)) return -std::numeric_limits<double>::infinity();
      pair.V.gradient(z, std::span<double>(g.data(), ix(r)));
      double drift = 0.0;
      for (int j = 0; j + 1 < r; ++j) drift += g[ix(j)] * z[ix(j + 1)];
      const double gr = g[ix(r - 1)];
      if (!std::isfinite(drift) || !std::isfinite(gr)) return -std::numeric_limits<double>::infinity();
      const double u = robust.control(z);
      double worst = -std::numeric_limits<double>::infinity();
      for (double phi : {-b.phibar, b.phibar})
        for (double gamma : {b.gamma_m, b.gamma_M}) worst = std::max(worst, drift + gr * (phi + gamma * u));
      const double pure = drift + gr * pair.law.control(z);
      const double excess = (worst - pure) / std::pow(level, pair.alpha);
      if (excess > rep.worst_excess) rep.worst_excess = excess;
      return worst / std::pow(level, pair.alpha);
    };
    const Search s = maximise(r, f, o);
    rep.evaluations += s.evals;
    if (s.best > rep.worst_ratio) {
      rep.worst_ratio = s.best;
      if (!s.arg.empty() && to_level(pair.V, pair.weights, level, s.arg, z)) rep.worst_point = z;
    }
  }
  rep.ok = rep.worst_excess <= 1e-9 && rep.worst_ratio < 0.0;
  return rep;
}

std::optional<std::string> smoothness_failure(const NestedChain& ch) {
  // ∇V (see NestedChain::gradient) holds the factors |z_i|^{m_i−1} (i ≥ 2, at z_i = 0 with
  // v_{i−1} ≠ 0), |w_i|^{q_i m_{i+1}−1} (2 ≤ i < r, at z_i = v_{i−1} ≠ 0) and, at stage 1 where
  // w_1 and z_1 vanish together, |z_1|^{m_1 q_1 m_2 − 1}. V is C¹ iff none has a negative power.
  std::ostringstream s;
  for (int i = 2; i <= ch.r; ++i)
    if (ch.m[ix(i)] < 1.0 - 1e-12) {
      s << "dV/dz_" << i << " is unbounded near the hyperplane z_" << i << " = 0 (exponent m_" << i << " - 1 = "
        << ch.m[ix(i)] - 1.0 << " < 0)";
      if (i < ch.r) s << "; dV/dt then contains dV/dz_" << i << " z_" << i + 1 << ", unbounded above there";
      return s.str();
    }
  if (ch.r >= 2 && ch.m[1] * ch.q[1] * ch.m[2] < 1.0 - 1e-12) {
    s << "dV/dz_1 is unbounded near z_1 = 0 (exponent " << ch.m[1] * ch.q[1] * ch.m[2] - 1.0 << " < 0)";
    return s.str();
  }
  for (int i = 2; i < ch.r; ++i)
    if (ch.q[ix(i)] * ch.m[ix(i + 1)] < 1.0 - 1e-12) {
      s << "dV/dz is unbounded near the surface z_" << i << " = v_" << i - 1 << "(z_1..z_" << i - 1
        << ") (exponent q_" << i << " m_" << i + 1 << " - 1 = " << ch.q[ix(i)] * ch.m[ix(i + 1)] - 1.0 << " < 0)";
      return s.str();
    }
  return std::nullopt;
}

double finite_time_bound(double V0, double C, double alpha) {
  if (!(C > 0.0) || !(alpha < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::pow(V0, 1.0 - alpha) / (C * (1.0 - alpha));  // Theorem 1, integrating V̇ = −C V^α
}

double fixed_time_reach_bound(double eps, double C, double alpha) {
  if (!(C > 0.0) || !(alpha > 1.0) || !(eps > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 / (C * (alpha - 1.0) * std::pow(eps, alpha - 1.0));  // proof of Theorem 1
}

double max_abs_control_on_level(const HomogeneousPair& pair, const LevelSetOptions& opt) {
  const int r = pair.law.order();
  Vec z(ix(r));
  auto f = [&](const Vec& y) {
    if (!to_level(pair.V, pair.weights, 1.0, y, z)) return -std::numeric_limits<double>::infinity();
    return std::fabs(pair.law.control(z));
  };
  return maximise(r, f, opt).best;
}

double level_A(const HomogeneousPair& inner, double l_r, const LevelSetOptions& opt) {
  // (Condition_Saturation): max_{V ≤ A} |ω| = M_1 A^{deg ω / deg V} ≤ l_r.
  const double M1 = max_abs_control_on_level(inner, opt);
  const double deg_u = inner.weights.control_degree();
  if (!(M1 > 0.0) || !(deg_u > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::pow(l_r / M1, inner.V.degree() / deg_u);
}

LevelE level_E(const HomogeneousPair& far, const HomogeneousPair& near, double B, const LevelSetOptions& opt) {
  const int r = far.law.order();
  LevelE out;
  Vec z(ix(r)), zs(ix(r));
  // Boundary reading (eq:a): min of V_{k1} on {V_{k2} = B}.
  auto on_boundary = [&](const Vec& y) {
    if (!to_level(near.V, near.weights, B, y, z)) return -std::numeric_limits<double>::infinity();
    return -far.V.value(z);
  };
  const Search sb = maximise(r, on_boundary, opt);
  out.boundary = -sb.best;
  // Exterior reading: along each near-dilation ray beyond the boundary, V_{k1} may first dip.
  auto exterior = [&](const Vec& y) {
    if (!to_level(near.V, near.weights, B, y, z)) return -std::numeric_limits<double>::infinity();
    double best = far.V.value(z);
    for (int k = 1; k <= 48; ++k) {  // s = 2^{k/4}, up to 2^12 beyond the boundary
      dilate(near.weights, std::exp2(k / 4.0), z, zs);
      best = std::min(best, far.V.value(zs));
    }
    return -best;
  };
  const Search se = maximise(r, exterior, opt);
  out.exterior = std::min(out.boundary, -se.best);
  if (!se.arg.empty() && to_level(near.V, near.weights, B, se.arg, z)) out.argmin = z;
  return out;
}

FixedTimeBound fixed_time_bound(double E, double C1, double k1, double B, double C2, double alpha2) {
  FixedTimeBound b;
  b.E = E;
  // T_u: ∫_E^∞ dV/(C1 V^α1), α1 = 1 + k1/(2+k1)  ⇒  (2+k1) E^{−k1/(2+k1)} / (k1 C1).
  b.T_u = (C1 > 0.0 && k1 > 0.0 && E > 0.0) ? (2.0 + k1) * std::pow(E, -k1 / (2.0 + k1)) / (k1 * C1)
                                             : std::numeric_limits<double>::quiet_NaN();
  // T_f: ∫_0^B dV/(C2 V^α2), α2 < 1  ⇒  B^{1−α2} / (C2 (1 − α2)); equals both forms of §4.2.
  b.T_f = finite_time_bound(B, C2, alpha2);
  return b;
}

TuneResult tune_gains(int r, const TuneOptions& opt) {
  TuneResult res;
  if (opt.kappas.empty()) {
    res.message = "no kappa given";
    return res;
  }
  // Hong's V^H for κ > 0 (r ≥ 2) has ∂V/∂z_2 ~ |z_2|^{β_1 − 1} with β_1 = 1/(1+κ) < 1, and
  // V̇ contains ∂V/∂z_2 z_3: it is unbounded above near {z_2 = 0}, so no gains certify it.
  if (opt.kind == NestedKind::hong && r >= 2)
    for (double kappa : opt.kappas)
      if (kappa > 0.0) {
        std::ostringstream s;
        s << "kappa = " << kappa << " > 0: V^H is not C1 and dV/dt is unbounded above near z_2 = 0 "
          << "(dV/dz_2 ~ |z_2|^(1/(1+kappa) - 1) times z_3), so no gains make it decrease on its whole level set";
        res.message = s.str();
        return res;
      }
  std::vector<double> l{opt.l1};
  res.minimal.push_back(opt.l1);
  // Does the order-i chain with gains l (size i) decrease on its unit level set for every κ?
  auto passes = [&](const std::vector<double>& gains) {
    const int i = static_cast<int>(gains.size());
    for (double kappa : opt.kappas) {
      if (opt.kind == NestedKind::hong) {
        HongLaw law(i, kappa, gains);
        if (!check_decay({law, law, law.weights(), law.decay_exponent()}, opt.level).decreasing) return false;
      } else {
        HongModifiedLaw law(i, kappa, gains, opt.c);
        if (!check_decay({law, law, law.weights(), law.decay_exponent()}, opt.level).decreasing) return false;
      }
    }
    return true;
  };
  try {
    for (int i = 2; i <= r; ++i) {
      std::vector<double> trial = l;
      trial.push_back(opt.l_max);
      if (!passes(trial)) {
        std::ostringstream s;
        s << "stage " << i << ": no l_" << i << " <= " << opt.l_max << " makes V_" << i << " decrease";
        res.message = s.str();
        res.gains = l;
        return res;
      }
      double lo = 1e-6, hi = opt.l_max;  // V̇_i is affine and decreasing in l_i: bisect on log l_i
      for (int it = 0; it < 40 && hi / lo > 1.0 + 1e-4; ++it) {
        const double mid = std::sqrt(lo * hi);
        trial.back() = mid;
        (passes(trial) ? hi : lo) = mid;
      }
      res.minimal.push_back(hi);
      l.push_back(opt.margin * hi);
    }
  } catch (const std::invalid_argument& e) {
    res.message = e.what();
    return res;
  }
  res.gains = l;
  // Re-check the final gains on a denser sample than the search used.
  LevelSetOptions dense = opt.level;
  dense.samples *= 5;
  for (double kappa : opt.kappas) {
    const bool ok = opt.kind == NestedKind::hong
                        ? [&] { HongLaw law(r, kappa, l); return check_decay({law, law, law.weights(), law.decay_exponent()}, dense).decreasing; }()
                        : [&] { HongModifiedLaw law(r, kappa, l, opt.c); return check_decay({law, law, law.weights(), law.decay_exponent()}, dense).decreasing; }();
    if (!ok) {
      std::ostringstream s;
      s << "the gains found fail the denser re-check at kappa = " << kappa << "; raise --margin or --samples";
      res.message = s.str();
      return res;
    }
  }
  res.ok = true;
  res.message = "ok";
  return res;
}

}  // namespace hosm
