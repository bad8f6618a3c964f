#include "hosm/analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hosm/homogeneity.hpp"
#include "hosm/rigorous.hpp"
#include "hosm/sig.hpp"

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

// The v_i(z_1..z_i) of a nested law by its recursion as printed (hong.hpp): v_0 = 0,
// w_j = ⌊z_j⌉^{m_j} − ⌊v_{j−1}⌉^{m_j}, v_j = −l_j ⌊w_j⌉^{q_j}. Only for placing samples on the
// sliding surfaces, so std::pow per term (not the fast evaluation) is what we want.
double nested_v(const NestedChain& ch, int i, const Vec& z) {
  double v = 0.0;
  for (int j = 1; j <= i; ++j) {
    const double w = sig(z[ix(j - 1)], ch.m[ix(j)]) - sig(v, ch.m[ix(j)]);
    v = -ch.l[ix(j)] * sig(w, ch.q[ix(j)]);
  }
  return v;
}

// The families of directions a search examines. Family 0 is the whole space (y = x). For a
// nested law, every other family is a non-empty set S of its sliding surfaces w_i = 0
// (i ∈ [2, r], i.e. z_i = v_{i−1}(z_1..z_{i−1})), as bits of the family number (bit i − 2), in
// coordinates that follow them: y = x except y_i = v_{i−1}(y_1..y_{i−1}) + x_i for i ∈ S (in
// increasing i), so x_i = 0 is on the surface and a local search moves along it or a little
// off it. (Dilation keeps a point on every surface: w_i is homogeneous.) On w_i = 0 the
// dissipation of stage i vanishes while the factor L_i = l_i^{m_{i+1}} of the next stage can be
// large; with a large l_r the largest V̇ lies in a band ~1e-5 wide around such a surface, which
// uniform directions miss (the interval check of rigorous.hpp found it on w_3 = 0 for r = 3).
// The intersections matter from r = 4: the modified law at κ = −1/6 with l = (1, 1.584, 5.776,
// 1494) has its largest V̇ (+2.9) near w_3 = 0 and w_4 = 0 together (|w_3| ≈ 8e-4, |w_4| ≈ 0.05).
struct Families {
  int r = 0;
  const NestedChain* chain = nullptr;
  std::vector<unsigned> sets{0u};  // family → its set of surfaces (bit i − 2 for w_i = 0)
  Families(int order, const NestedChain* ch) : r(order), chain(ch) {
    if (chain == nullptr || r < 2) return;
    // Every non-empty set up to r = 7 (63 sets); beyond, the runs of consecutive surfaces
    // w_i = .. = w_j = 0 (r(r−1)/2 sets), so that the cost stays polynomial in r.
    if (r <= 7) {
      for (unsigned m = 1; m < (1u << (r - 1)); ++m) sets.push_back(m);
    } else {
      for (int i = 2; i <= r; ++i)
        for (int j = i; j <= r; ++j) sets.push_back(((1u << (j - i + 1)) - 1u) << (i - 2));
    }
  }
  [[nodiscard]] int count() const { return static_cast<int>(sets.size()); }
  [[nodiscard]] bool on(int f, int i) const { return i >= 2 && ((sets[ix(f)] >> (i - 2)) & 1u) != 0; }
  void map(int f, const Vec& x, Vec& y) const {
    y = x;
    for (int i = 2; i <= r; ++i)
      if (on(f, i)) y[ix(i - 1)] = nested_v(*chain, i - 1, y) + x[ix(i - 1)];
  }
  [[nodiscard]] std::vector<int> stages(int f) const {
    std::vector<int> out;
    for (int i = 2; i <= r; ++i)
      if (on(f, i)) out.push_back(i);
    return out;
  }
};

// Maximises f over directions y (scale-free objectives): Halton samples over the whole space
// and on each sliding surface, then a pattern search from the best few of each. f returns −inf
// where undefined.
struct Search {
  double best = -std::numeric_limits<double>::infinity();
  Vec arg;
  std::vector<int> surfaces;  // the stages i of the surfaces w_i = 0 the best point was searched from
  long evals = 0;
  long uniform_points = 0, surface_points = 0, searches = 0;
  int families = 1;
  std::vector<std::pair<double, Vec>> maxima;  // the local searches' ends (directions), worst first
};

Search maximise(int r, const std::function<double(const Vec&)>& f, const LevelSetOptions& opt,
                const NestedChain* chain = nullptr) {
  const Families fam{r, chain};
  Search out;
  Vec x(ix(r)), y(ix(r));
  struct Start {
    double v;
    int family;
    Vec x;
  };
  // The best samples of each family: `refine` of the whole space, half as many (at least one)
  // of each surface. One list for all let the surface points crowd out the whole space's, and
  // the worst point is not always on a surface (Hong's law at κ = −1/3: it is near w_2 = 0 but
  // off it, at |w_2| ≈ 2e-3).
  std::vector<std::vector<Start>> top(ix(fam.count()));
  auto keep = [&](int family) { return family == 0 ? opt.refine : (opt.refine > 0 ? std::max(1, opt.refine / 2) : 0); };
  auto offer = [&](int family, const Vec& xs) {
    fam.map(family, xs, y);
    const double v = f(y);
    ++out.evals;
    if (!(v > -std::numeric_limits<double>::infinity())) return;
    auto& t = top[ix(family)];
    if (static_cast<int>(t.size()) < keep(family) || (!t.empty() && v > t.back().v)) {
      t.push_back({v, family, xs});
      std::sort(t.begin(), t.end(), [](const Start& a, const Start& b) { return a.v > b.v; });
      if (static_cast<int>(t.size()) > keep(family)) t.pop_back();
    }
  };
  for (long k = 1; k <= opt.samples; ++k) {
    halton(k, r, x);
    offer(0, x);
    ++out.uniform_points;
  }
  out.families = fam.count();
  for (const Vec& d : opt.extra_directions)
    if (static_cast<int>(d.size()) == r) {
      offer(0, d);
      ++out.uniform_points;
    }
  for (int fi = 1; fi < fam.count(); ++fi)
    for (long k = 1; k <= opt.surface_samples; ++k) {
      halton(opt.samples + k, r, x);
      for (int i : fam.stages(fi)) x[ix(i - 1)] = 0.0;  // on the surfaces
      offer(fi, x);
      ++out.surface_points;
    }
  std::vector<Start> starts;
  for (const auto& t : top) starts.insert(starts.end(), t.begin(), t.end());
  Vec trial(ix(r));
  auto at = [&](int family, const Vec& xs) {
    fam.map(family, xs, y);
    ++out.evals;
    return f(y);
  };
  // Hooke & Jeeves (1961) pattern search: exploratory moves along each coordinate, then moves
  // along the last displacement while they improve. The worst V̇ sits on narrow ridges near the
  // surfaces (at r = 4 along |w_3| ~ 2e-4, |w_4| ~ 1e-2 together), where moves along one
  // coordinate at a time zigzag: with them alone the searches from 1500 + 8 × 200 points ended
  // between C = 0.05 and 0.22 for gains whose dense check found 0.04.
  for (const Start& s0 : starts) {
    ++out.searches;
    double fv = s0.v;
    Vec xs = s0.x;
    double step = 0.05;
    int it = 0;
    // Exploratory moves from (x, f) with the current step; returns the improved value.
    auto explore = [&](Vec& x, double f) {
      ++it;
      for (int d = 0; d < r; ++d)
        for (double sgn : {1.0, -1.0}) {
          trial = x;
          trial[ix(d)] += sgn * step * std::max(1e-3, std::fabs(x[ix(d)]) + 0.1);
          const double tv = at(s0.family, trial);
          if (tv > f) {
            f = tv;
            x = trial;
            break;
          }
        }
      return f;
    };
    while (it < opt.max_iter && step > 1e-10) {
      Vec xe = xs;
      double fe = explore(xe, fv);
      if (!(fe > fv)) {
        step *= 0.5;
        continue;
      }
      while (it < opt.max_iter) {  // pattern moves: xp = xe + (xe − xs)
        Vec xp(ix(r));
        for (int d = 0; d < r; ++d) xp[ix(d)] = 2.0 * xe[ix(d)] - xs[ix(d)];
        xs = xe;
        fv = fe;
        double fp = at(s0.family, xp);
        if (!(fp > -std::numeric_limits<double>::infinity())) break;
        fp = explore(xp, fp);
        if (!(fp > fv)) break;
        xe = xp;
        fe = fp;
      }
    }
    Vec end;
    fam.map(s0.family, xs, end);
    out.maxima.emplace_back(fv, end);
    if (fv > out.best) {
      out.best = fv;
      out.arg = end;
      out.surfaces = fam.stages(s0.family);
    }
  }
  // Largest first, ties in the order found. std::sort on indices with the index as tie-break is
  // exactly std::stable_sort's order; stable_sort itself is avoided because libstdc++ 12's
  // temporary buffer, built with clang, trips ASan's alloc-dealloc check (new vs free).
  std::vector<std::size_t> order(out.maxima.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double fa = out.maxima[a].first, fb = out.maxima[b].first;
    return fa > fb || (!(fb > fa) && a < b);
  });
  std::vector<std::pair<double, Vec>> sorted;
  sorted.reserve(order.size());
  for (std::size_t i : order) sorted.push_back(std::move(out.maxima[i]));
  out.maxima = std::move(sorted);
  return out;
}

template <class L>
std::optional<ExactNestedLaw> exact_law_or_null(const L& law) {
  try {
    return exact_law(law);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // κ (or c) is not a rational with a small denominator: no enclosure
  }
}

// Encloses V̇ at the local maxima of a report (point boxes) and records the largest upper end.
void enclose_maxima(const std::optional<ExactNestedLaw>& exact, DecayReport& rep) {
  if (!exact) return;
  try {
    const IntervalChain chain(*exact);
    std::vector<Interval> box;
    double upper = -std::numeric_limits<double>::infinity();
    for (const Vec& z : rep.local_maxima) {
      box.assign(z.begin(), z.end());
      upper = std::max(upper, chain.enclose(box).vdot.hi);
    }
    if (rep.local_maxima.empty()) return;
    rep.vdot_upper = upper;
    rep.resolved = upper < 0.0;
  } catch (const std::invalid_argument&) {
    // V is not C¹ (Hong's law for κ > 0): the gradient is unbounded, nothing to enclose
  }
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
    // Theorem 4 needs ∂V/∂z_r ω ≤ 0. On a sliding surface w_r = 0 both factors are rounding
    // noise (at κ = −1/r, ω = ±l_r with the sign of a w_r of 1e-15), so the tolerance is set by
    // the size of the terms, |ω| max_j |∂V/∂z_j|, not by the product.
    double gmax = 0.0;
    for (int j = 0; j < r; ++j) gmax = std::max(gmax, std::fabs(g[ix(j)]));
    if (g[ix(r - 1)] * u > 1e-12 * (std::fabs(u) * gmax + 1.0) && rep.geometric_condition) {
      rep.geometric_condition = false;  // Theorem 4 needs ∂V/∂z_r ω ≤ 0
      rep.geometric_violation = z;
    }
    return vdot_pure(pair.law, pair.V, z);
  };
  const Search s = maximise(r, f, opt, pair.law.nested_chain());
  rep.evaluations = s.evals;
  rep.uniform_points = s.uniform_points;
  rep.surface_points = s.surface_points;
  rep.searches = s.searches;
  rep.worst_surfaces = s.surfaces;
  for (const auto& [v, y] : s.maxima)
    if (std::isfinite(v) && to_level(pair.V, pair.weights, 1.0, y, z)) rep.local_maxima.push_back(z);
  rep.families = s.families;
  rep.worst_vdot = s.best;
  if (!s.arg.empty() && to_level(pair.V, pair.weights, 1.0, s.arg, z)) rep.worst_point = z;
  rep.C = -s.best;
  // Is the sampled V̇ at the local maxima resolved in binary64? With large gains V̇ near the
  // surfaces is a small difference of large terms (at r = 5, l_5 = 5.4e11 the worst points'
  // V̇ = −0.15 lies in an enclosure [−0.80, 0.49]), and a sampled "V̇ < 0" there means nothing.
  // For the nested laws the interval arithmetic of rigorous.hpp encloses V̇ at each point.
  const void* v_object = dynamic_cast<const void*>(&pair.V);  // the most derived object (V may be a base of the law)
  const auto* sw = dynamic_cast<const StageWeightedLyapunov*>(&pair.V);
  // The nested law whose own V (or a stage-weighted V of it) is paired with it, if any.
  const void* of_law = sw != nullptr ? dynamic_cast<const void*>(&sw->law()) : v_object;
  auto with_weights = [&](std::optional<ExactNestedLaw> e) {
    if (e && sw != nullptr) e->stage_weights.assign(sw->stage_weights().begin(), sw->stage_weights().end());
    return e;
  };
  if (const auto* h = dynamic_cast<const HongLaw*>(&pair.law); h != nullptr && of_law == dynamic_cast<const void*>(h)) {
    enclose_maxima(with_weights(exact_law_or_null(*h)), rep);
  } else if (const auto* m = dynamic_cast<const HongModifiedLaw*>(&pair.law);
             m != nullptr && of_law == dynamic_cast<const void*>(m)) {
    enclose_maxima(with_weights(exact_law_or_null(*m)), rep);
  }
  rep.decreasing = std::isfinite(s.best) && s.best < 0.0 && rep.resolved;
  rep.claim = sampled_claim(rep, r);
  return rep;
}

double linear_decay_constant(std::span<const double> gains) {
  const int r = static_cast<int>(gains.size());
  if (r < 1 || r > kMaxOrder) throw std::invalid_argument("gains: expected 1 to 16 values");
  for (double l : gains)
    if (!(l > 0.0) || !std::isfinite(l)) throw std::invalid_argument("gains: every l_i must be positive and finite");
  // Row i of M: ẇ_i = w_{i+1} − l_i w_i + l_{i−1} ẇ_{i−1} (w_{r+1} = 0), from w_i = z_i + l_{i−1} w_{i−1},
  // ż_i = z_{i+1} = w_{i+1} − l_i w_i and ż_r = −l_r w_r.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < r; ++i) {
    M(i, i) -= gains[ix(i)];
    if (i + 1 < r) M(i, i + 1) += 1.0;
    if (i > 0) M.row(i) += gains[ix(i - 1)] * M.row(i - 1);
  }
  const Eigen::MatrixXd S = 0.5 * (M + M.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::EigenvaluesOnly);
  return -2.0 * eig.eigenvalues().maxCoeff();
}

std::string sampled_claim(const DecayReport& d, int r) {
  std::ostringstream s;
  s << "sampled, not proved: max dV/dt = " << d.worst_vdot << " over " << d.evaluations << " points of {V = 1} ("
    << d.uniform_points << " Halton directions over the level set";
  if (d.surface_points > 0)
    s << ", " << d.surface_points / std::max(1, d.families - 1) << " on each of the " << d.families - 1
      << " intersections of the sliding surfaces w_i = 0, i = 2.." << r;
  s << ", " << d.searches << " local searches from the worst)";
  if (!d.worst_surfaces.empty()) {
    s << "; the worst was found searching from";
    for (std::size_t k = 0; k < d.worst_surfaces.size(); ++k) s << (k ? " and" : "") << " w_" << d.worst_surfaces[k] << " = 0";
  }
  if (std::isfinite(d.vdot_upper))
    s << "; at the " << d.local_maxima.size() << " local maxima dV/dt <= " << d.vdot_upper
      << (d.resolved ? " (interval arithmetic: the values are resolved)" : " by interval arithmetic: NOT resolved in doubles, the sampled values there are rounding noise");
  s << "; a narrower dip between the points is not excluded";
  return s.str();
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
    const Search s = maximise(r, f, o, pair.law.nested_chain());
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
  return maximise(r, f, opt, pair.law.nested_chain()).best;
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
  auto check = [&](int i, double kappa, const std::vector<double>& gains, const LevelSetOptions& lo) {
    const std::unique_ptr<NestedLaw> law =
        opt.kind == NestedKind::hong ? std::unique_ptr<NestedLaw>(std::make_unique<HongLaw>(i, kappa, gains))
                                     : std::make_unique<HongModifiedLaw>(i, kappa, gains, opt.c);
    DecayReport d = check_decay({*law, *law, law->weights(), law->decay_exponent()}, lo);
    res.samples += d.evaluations;
    return d;
  };
  // Does the order-i chain with gains l (size i) decrease on its sampled unit level set for every κ?
  // (On failure, the report of the failing κ.)
  auto passes = [&](const std::vector<double>& gains, DecayReport* failure = nullptr) {
    const int i = static_cast<int>(gains.size());
    for (double kappa : opt.kappas) {
      DecayReport d = check(i, kappa, gains, opt.level);
      if (!d.decreasing) {
        if (failure) *failure = std::move(d);
        return false;
      }
    }
    return true;
  };
  auto point_text = [](const std::vector<double>& z) {
    std::ostringstream s;
    s << "(";
    for (std::size_t j = 0; j < z.size(); ++j) s << (j ? ", " : "") << z[j];
    s << ")";
    return s.str();
  };
  try {
    for (int i = 2; i <= r; ++i) {
      std::vector<double> trial = l;
      trial.push_back(opt.l_max);
      DecayReport fail;
      if (!passes(trial, &fail)) {
        std::ostringstream s;
        s << "stage " << i << ": no l_" << i << " <= " << opt.l_max << " makes V_" << i
          << " decrease on the sampled level set (at l_" << i << " = " << opt.l_max << " max dV/dt = " << fail.worst_vdot
          << " at z = " << point_text(fail.worst_point) << "); the induction cannot continue from l_1..l_" << i - 1
          << " = " << point_text(l);
        res.message = s.str();
        res.failed_stage = i;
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
      // The sampled check is not monotone in l_i (the local searches move with it), so the
      // gain with the margin is checked itself, and raised by the margin again until it passes.
      trial.back() = std::min(opt.l_max, opt.margin * hi);
      while (!passes(trial) && trial.back() < opt.l_max) trial.back() = std::min(opt.l_max, trial.back() * std::max(opt.margin, 1.1));
      l.push_back(trial.back());
    }
  } catch (const std::invalid_argument& e) {
    res.message = e.what();
    return res;
  }
  res.gains = l;
  // Re-check the final gains on a denser sample than the search used.
  LevelSetOptions dense = opt.level;
  dense.samples *= 5;
  dense.surface_samples *= 5;
  for (double kappa : opt.kappas) {
    const DecayReport d = check(r, kappa, l, dense);
    res.C.push_back(d.C);
    res.claim = d.claim;
    if (!d.decreasing) {
      std::ostringstream s;
      s << "the gains found fail the denser re-check at kappa = " << kappa << " (max dV/dt = " << d.worst_vdot
        << " at z = " << point_text(d.worst_point) << "); raise --margin or --samples";
      res.message = s.str();
      return res;
    }
  }
  res.ok = true;
  res.message = "ok";
  return res;
}

}  // namespace hosm
