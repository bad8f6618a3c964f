// The rigorous level-set check (see rigorous.hpp for the reduction to the faces of the
// homogeneous cube and for how the nested structure keeps the enclosures tight).
//
// Notation (hong.hpp): A_i = ⌊z_i⌉^{m_i}, B_1 = 0, w_i = A_i − B_i, v_i = −l_i ⌊w_i⌉^{q_i},
// B_{i+1} = ⌊v_i⌉^{m_{i+1}}, W_i = ∫_{v_{i−1}}^{z_i} (⌊s⌉^{m_i} − B_i) ds, V = Σ W_i^{δ_i}.
// With x_1 = z_1 and x_i = w_i (i ≥ 2):
//   v_i = −l_i ⌊x_i⌉^{f_i},  f_1 = m_1 q_1, f_i = q_i;
//   B_{i+1} = −L_i ⌊x_i⌉^{e_i},  L_i = l_i^{m_{i+1}},  e_1 = m_1 q_1 m_2,  e_i = q_i m_{i+1}.
// W_i as a function of (z_i, B_i): ∂W_i/∂z_i = w_i and ∂W_i/∂B_i = −(z_i − v_{i−1}) (from
// W = |z|^{m+1}/(m+1) − B z + (m/(m+1)) |B|^{(m+1)/m}, smooth in B). With D_i = δ_i W_i^{δ_i−1}
// and S_{i+1} = −∂V/∂B_{i+1}, the reverse pass is
//   S_{i+1} = D_{i+1} (z_{i+1} − v_i) + G_{i+1},  G_i = ∂V/∂x_i = L_i e_i |x_i|^{e_i−1} S_{i+1}
//   (G_r = 0),  ∂V/∂z_1 = D_1 w_1 + G_1,  ∂V/∂z_i = D_i w_i + G_i m_i |z_i|^{m_i−1} (i ≥ 2),
// and V̇ = Σ_{j<r} ∂V/∂z_j z_{j+1} − l_r D_r |w_r|^{1+q_r}.
// V is C¹ iff every exponent here is ≥ 0: m_i ≥ 1 (i ≥ 2), e_i ≥ 1, δ_i ≥ 1 (the constructor
// checks them exactly, in rationals).
#include "hosm/rigorous.hpp"

#include <algorithm>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "hosm/law.hpp"

namespace hosm {
namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }

Rational rat(std::int64_t n, std::int64_t d = 1) { return Rational::of(n, d); }

// Exact rationals of κ and c for the laws' typed doubles.
Rational exact(double x, const char* name) {
  try {
    return rational_near(x);
  } catch (const std::invalid_argument&) {
    std::ostringstream s;
    s << name << ": " << x << " is not a rational with denominator <= 10000 (within 1e-12)";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

ExactNestedLaw exact_law(const HongLaw& law) {
  ExactNestedLaw e;
  e.kind = NestedKind::hong;
  e.r = law.order();
  e.kappa = exact(law.kappa(), "kappa");
  for (int i = 1; i <= e.r; ++i) e.gains.push_back(law.gain(i));
  return e;
}

ExactNestedLaw exact_law(const HongModifiedLaw& law) {
  ExactNestedLaw e;
  e.kind = NestedKind::modified;
  e.r = law.order();
  e.kappa = exact(law.kappa(), "kappa");
  e.c = exact(law.c(), "c");
  for (int i = 1; i <= e.r; ++i) e.gains.push_back(law.gain(i));
  return e;
}

struct IntervalChain::Forward {
  std::array<Interval, kMaxOrder + 2> A, w, v, B, W, D;
};

IntervalChain::IntervalChain(const ExactNestedLaw& law) : r_(law.r) {
  const int r = law.r;
  if (r < 1 || r > kMaxOrder) throw std::invalid_argument("r: the order must be in [1, " + std::to_string(kMaxOrder) + "]");
  if (static_cast<int>(law.gains.size()) != r)
    throw std::invalid_argument("gains: expected " + std::to_string(r) + " values");
  for (double l : law.gains)
    if (!(l > 0.0) || !std::isfinite(l)) throw std::invalid_argument("gains: every l_i must be positive and finite");
  if (!law.stage_weights.empty()) require_stage_weights(law.stage_weights, r);
  const Rational k = law.kappa, one = rat(1), zero = rat(0);
  const Rational lo = rat(-1, r), hi = law.kind == NestedKind::hong ? rat(1, r) : zero;
  if (k < lo || hi < k) throw std::invalid_argument("kappa: " + k.text() + " is outside the law's range");
  if (law.kind == NestedKind::modified && law.c < one) throw std::invalid_argument("c: the modified law needs c >= 1");
  std::vector<Rational> p(ix(r + 2));
  for (int i = 1; i <= r + 1; ++i) p[ix(i)] = one + rat(i - 1) * k;
  for (int i = 1; i <= r; ++i)
    if (!(zero < p[ix(i)])) throw std::invalid_argument("kappa: the weight p_" + std::to_string(i) + " must be positive");
  std::vector<Rational> m(ix(r + 2)), q(ix(r + 2)), d(ix(r + 2));
  Rational degV;
  if (law.kind == NestedKind::hong) {
    for (int i = 1; i <= r; ++i) {
      m[ix(i)] = i == 1 ? p[2] : (rat(2) + k) / p[ix(i)] - one;  // β_{i−1}
      q[ix(i)] = i == 1 ? one : p[ix(i + 1)] / (p[ix(i)] * m[ix(i)]);
      d[ix(i)] = one;
    }
    degV = rat(2) + k;
  } else {
    for (int i = 1; i <= r; ++i) {
      m[ix(i)] = law.c / p[ix(i)];
      q[ix(i)] = p[ix(i + 1)] / law.c;
      d[ix(i)] = (law.c + one) / (law.c + p[ix(i)]);
    }
    degV = law.c + one;
  }
  alpha_ = (degV + k) / degV;
  alpha_e_ = Exponent::of(alpha_);
  st_.resize(ix(r + 1));
  for (int i = 1; i <= r; ++i) {
    Stage& s = st_[ix(i)];
    const Rational f = i == 1 ? m[1] * q[1] : q[ix(i)];
    s.m = Exponent::of(m[ix(i)]);
    s.mp1 = Exponent::of(m[ix(i)] + one);
    s.mm1 = Exponent::of(m[ix(i)] - one);
    s.f = Exponent::of(f);
    s.delta = Exponent::of(d[ix(i)]);
    s.dm1 = Exponent::of(d[ix(i)] - one);
    s.delta_one = d[ix(i)] == one;
    s.l = Interval(law.gains[ix(i - 1)]);
    if (!law.stage_weights.empty() && law.stage_weights[ix(i - 1)] != 1.0) {
      s.a = Interval(law.stage_weights[ix(i - 1)]);
      s.a_one = false;
    }
    s.m_val = Interval::of(m[ix(i)]);
    s.delta_val = Interval::of(d[ix(i)]);
    s.inv_mp1 = Interval::of(one / (m[ix(i)] + one));
    if (i >= 2 && m[ix(i)] < one)
      throw std::invalid_argument("kappa: V is not C1 (m_" + std::to_string(i) + " = " + m[ix(i)].text() + " < 1)");
    if (d[ix(i)] < one) throw std::invalid_argument("c: V is not C1 (delta_" + std::to_string(i) + " < 1)");
    if (i < r) {
      const Rational e = f * m[ix(i + 1)];
      if (e < one) throw std::invalid_argument("kappa: V is not C1 (e_" + std::to_string(i) + " = " + e.text() + " < 1)");
      s.e = Exponent::of(e);
      s.em1 = Exponent::of(e - one);
      s.e_val = Interval::of(e);
      s.L = pow(s.l, Exponent::of(m[ix(i + 1)]));
    }
  }
  u_exp_ = Exponent::of(one + (r == 1 ? q[1] : q[ix(r)]));
}

Interval IntervalChain::stage_W(int i, Interval z, Interval v) const noexcept {
  const Stage& s = st_[ix(i)];
  auto corner = [&](double zc, double vc) {
    const Interval pz = pow_point(std::fabs(zc), s.mp1), pv = pow_point(std::fabs(vc), s.mp1);
    const Interval Bv = sig(Interval(vc), s.m);
    return clamp_nonnegative((pz - pv) * s.inv_mp1 - Bv * (Interval(zc) - Interval(vc)));
  };
  // Convex in z, quasi-convex in v (∂W/∂v = −m|v|^{m−1}(z − v)): the maximum is at a corner;
  // the minimum is 0 where z = v is possible, else at the corner nearest to the diagonal.
  double top = 0.0;
  const double zs[2] = {z.lo, z.hi}, vs[2] = {v.lo, v.hi};
  const int nz = z.is_point() ? 1 : 2, nv = v.is_point() ? 1 : 2;
  double bottom = 0.0;
  for (int a = 0; a < nz; ++a)
    for (int b = 0; b < nv; ++b) {
      const Interval c = corner(zs[a], vs[b]);
      top = std::max(top, c.hi);
      if (nz == 1 && nv == 1) bottom = c.lo;
    }
  if (nz > 1 || nv > 1) {
    if (z.hi < v.lo) bottom = corner(z.hi, v.lo).lo;
    else if (z.lo > v.hi) bottom = corner(z.lo, v.hi).lo;
  }
  return {bottom, top};
}

void IntervalChain::forward(std::span<const Interval> Z, Forward& f) const noexcept {
  const int r = r_;
  for (int i = 1; i <= r; ++i) f.A[ix(i)] = sig(Z[ix(i - 1)], st_[ix(i)].m);
  f.w[1] = f.A[1];
  if (r >= 2) {
    f.v[1] = -(st_[1].l * sig(Z[0], st_[1].f));
    f.B[2] = -(st_[1].L * sig(Z[0], st_[1].e));
  }
  for (int i = 2; i <= r; ++i) {
    f.w[ix(i)] = f.A[ix(i)] - f.B[ix(i)];  // A_i and B_i depend on disjoint coordinates: an exact range
    if (i < r) {
      f.v[ix(i)] = -(st_[ix(i)].l * sig(f.w[ix(i)], st_[ix(i)].f));
      f.B[ix(i + 1)] = -(st_[ix(i)].L * sig(f.w[ix(i)], st_[ix(i)].e));
    }
  }
  f.W[1] = pow(abs(Z[0]), st_[1].mp1) * st_[1].inv_mp1;
  for (int i = 2; i <= r; ++i) f.W[ix(i)] = stage_W(i, Z[ix(i - 1)], f.v[ix(i - 1)]);
  for (int i = 1; i <= r; ++i) {
    const Stage& s = st_[ix(i)];
    // D_i = ∂V_a/∂W_i = a_i δ_i W_i^{δ_i − 1}: the stage weight enters V̇ only through D_i.
    const Interval d = s.delta_one ? Interval(1.0) : s.delta_val * pow(f.W[ix(i)], s.dm1);
    f.D[ix(i)] = s.a_one ? d : s.a * d;
  }
}

namespace {
// The reverse pass shared by gradient() and enclose().
template <class F, class St>
void reverse_pass(int r, std::span<const Interval> Z, const F& f, const St& st, Interval* g) {
  Interval G = 0.0;  // ∂V/∂x_i through B_{i+1} (G_r = 0)
  g[r - 1] = f.D[ix(r)] * f.w[ix(r)];
  for (int i = r - 1; i >= 1; --i) {
    const auto& s = st[ix(i)];
    const Interval S = f.D[ix(i + 1)] * (Z[ix(i)] - f.v[ix(i)]) + G;  // −∂V/∂B_{i+1}
    const Interval x = i == 1 ? Z[0] : f.w[ix(i)];
    G = s.L * s.e_val * pow(abs(x), s.em1) * S;
    g[i - 1] = f.D[ix(i)] * f.w[ix(i)] + (i == 1 ? G : G * s.m_val * pow(abs(Z[ix(i - 1)]), s.mm1));
  }
}
}  // namespace

void IntervalChain::gradient(std::span<const Interval> box, std::span<Interval> grad) const noexcept {
  Forward f;
  forward(box, f);
  reverse_pass(r_, box, f, st_, grad.data());
}

IntervalChain::Enclosure IntervalChain::enclose(std::span<const Interval> box) const noexcept {
  Forward f;
  forward(box, f);
  std::array<Interval, kMaxOrder> g;
  reverse_pass(r_, box, f, st_, g.data());
  Enclosure e;
  Interval vd = -(st_[ix(r_)].l * f.D[ix(r_)] * pow(abs(f.w[ix(r_)]), u_exp_));  // ∂V/∂z_r ω ≤ 0
  for (int j = 1; j < r_; ++j) vd = vd + g[ix(j - 1)] * box[ix(j)];
  e.vdot = vd;
  Interval V = 0.0;
  for (int i = 1; i <= r_; ++i) {
    const Stage& s = st_[ix(i)];
    const Interval term = s.delta_one ? f.W[ix(i)] : pow(f.W[ix(i)], s.delta);
    V = V + (s.a_one ? term : s.a * term);
  }
  e.V = V;
  return e;
}

const char* to_string(ProofVerdict v) noexcept {
  switch (v) {
    case ProofVerdict::proved: return "proved";
    case ProofVerdict::refuted: return "refuted";
    case ProofVerdict::undecided: return "undecided";
  }
  return "?";
}

ProofReport prove_decay(const ExactNestedLaw& law, const ProofOptions& opt) {
  const IntervalChain chain(law);
  const int r = chain.order();
  const Exponent& ae = chain.alpha_exponent();
  ProofReport rep;
  rep.alpha = chain.alpha();
  rep.C_upper = std::numeric_limits<double>::infinity();
  rep.min_width = 2.0;
  // Boxes live in one arena (r intervals each), recycled through a free list; the queue holds
  // (key, sequence, slot) with the least key first, ties in order of creation (deterministic).
  // key: a lower bound of −V̇/V^α on the box when V̇ < 0 is proved there, else −sup V̇ ≤ 0,
  // so every unproved box comes before every proved one.
  std::vector<Interval> arena;
  std::vector<std::size_t> free_slots;
  struct Item {
    double key;
    long seq;
    std::size_t slot;
  };
  auto later = [](const Item& a, const Item& b) { return a.key > b.key || (a.key == b.key && a.seq > b.seq); };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> queue(later);
  long seq = 0;
  const std::size_t R = ix(r);
  auto key_of = [&](const IntervalChain::Enclosure& e) {
    if (!(e.vdot.hi < 0.0)) return -e.vdot.hi;  // not proved here (≤ 0; NaN cannot occur)
    const double Va = pow(Interval(e.V.hi), ae).hi;  // ≥ V^α on the box
    const double k = (Interval(-e.vdot.hi) / Interval(Va)).lo;
    return k > 0.0 ? k : 0x1p-1074;  // proved: keep it positive
  };
  auto push = [&](std::span<const Interval> box) {
    const IntervalChain::Enclosure e = chain.enclose(box);
    ++rep.boxes;
    std::size_t slot;
    if (!free_slots.empty()) {
      slot = free_slots.back();
      free_slots.pop_back();
    } else {
      slot = arena.size();
      arena.resize(arena.size() + R);
    }
    std::copy(box.begin(), box.end(), arena.begin() + static_cast<std::ptrdiff_t>(slot));
    queue.push({key_of(e), seq++, slot});
  };
  std::vector<Interval> box(R), half(R), centre(R);
  for (int k = 0; k < r; ++k) {  // the faces z_k = +1 (V̇ is even)
    for (int j = 0; j < r; ++j) box[ix(j)] = j == k ? Interval(1.0) : Interval(-1.0, 1.0);
    push(box);
  }
  // Boxes that cannot be split further (a point, r = 1) and are proved: their least key.
  double final_key = std::numeric_limits<double>::infinity();
  long finals = 0;
  auto finish_proved = [&](double key, const char* msg) {
    rep.verdict = ProofVerdict::proved;
    rep.C_lower = std::min(key, final_key);
    rep.message = msg;
  };
  for (;;) {
    if (queue.empty()) {
      if (finals > 0) finish_proved(final_key, "every box proved");
      else rep.verdict = ProofVerdict::undecided;
      break;
    }
    const Item it = queue.top();
    const double least = std::min(it.key, final_key);
    if (it.key > 0.0 && (opt.c_rel_tol >= 1.0 || least >= (1.0 - opt.c_rel_tol) * rep.C_upper)) {
      finish_proved(it.key, "every box proved; the bound of C is within the tolerance");
      break;
    }
    if (rep.boxes >= opt.max_boxes) {
      if (it.key > 0.0) finish_proved(it.key, "every box proved; box budget exhausted while refining the bound of C");
      else {
        rep.verdict = ProofVerdict::undecided;
        rep.message = "box budget exhausted with boxes where dV/dt < 0 is not proved";
      }
      break;
    }
    queue.pop();
    std::copy_n(arena.begin() + static_cast<std::ptrdiff_t>(it.slot), R, box.begin());
    free_slots.push_back(it.slot);
    // The centre: a counterexample if V̇ ≥ 0 there, and an upper bound of C.
    for (std::size_t j = 0; j < R; ++j) centre[j] = Interval(box[j].mid());
    const IntervalChain::Enclosure ec = chain.enclose(centre);
    ++rep.points;
    if (ec.vdot.lo >= 0.0) {
      rep.verdict = ProofVerdict::refuted;
      for (const Interval& c : centre) rep.counterexample.push_back(c.lo);
      rep.vdot_at_counterexample = ec.vdot;
      rep.message = "dV/dt >= 0 at a point of the cube's boundary";
      break;
    }
    if (ec.V.lo > 0.0) {
      const Interval Va = pow(ec.V, ae);
      const double up = (Interval(-ec.vdot.lo) / Interval(Va.lo)).hi;
      if (up < rep.C_upper) {
        rep.C_upper = up;
        rep.C_upper_point.assign(centre.size(), 0.0);
        for (std::size_t j = 0; j < R; ++j) rep.C_upper_point[j] = centre[j].lo;
      }
    }
    std::size_t d = 0;
    for (std::size_t j = 1; j < R; ++j)
      if (box[j].width() > box[d].width()) d = j;
    const double m = box[d].mid();
    if (!(m > box[d].lo && m < box[d].hi)) {  // cannot be split (a point, or two adjacent doubles)
      if (it.key > 0.0) {
        final_key = std::min(final_key, it.key);
        ++finals;
        continue;
      }
      rep.verdict = ProofVerdict::undecided;
      rep.message = "a box that cannot be split whose enclosure of dV/dt contains 0";
      break;
    }
    rep.min_width = std::min(rep.min_width, 0.5 * box[d].width());
    half = box;
    half[d].hi = m;
    push(half);
    half[d] = Interval(m, box[d].hi);
    push(half);
  }
  rep.leaves = static_cast<long>(queue.size()) + finals;
  return rep;
}

}  // namespace hosm
