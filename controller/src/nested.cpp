// The nested signed-power construction shared by Hong's law (Theorem 2) and the modified law
// (Theorem 3); see hong.hpp for the formulas.
//
// Numerics. control() is on the hot path, and runs between physics steps, where its latency is
// what counts. Each stage takes two powers, |z_i|^{m_i} and |v_{i−1}|^{m_i}, the second one
// straight from t_{i−1} = |w_{i−1}| (|v_{i−1}| = l_{i−1} t_{i−1}^{q_{i−1}}, so no v_i is formed
// and no pow is called). A power is a product or a square root when its exponent allows
// (ChainPower: every |v_{i−1}|^{m_i} of the modified law is linear in t_{i−1}, stage 2 of
// Hong's law too, and κ = −1/4 or −1/6 give square roots), and exp2(log2 coef + e log2 x)
// otherwise, with base-2 logarithms taken at most once per magnitude.
// Finite outputs for every finite input come from the homogeneity itself: when the
// homogeneous size ρ = max_i |z_i|^{1/p_i} is far from 1 (where powers would overflow or
// underflow), the law is evaluated at the normalised point ζ_{1/ρ} z and scaled back by
// ρ^{deg} (ω(ζ_ρ y) = ρ^{p_r+κ} ω(y)), clamping to ±DBL_MAX only when the true value is
// beyond the largest double.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hosm/detail/numeric.hpp"
#include "hosm/hong.hpp"
#include "hosm/sig.hpp"

namespace hosm {
namespace {

inline std::size_t ix(int i) { return static_cast<std::size_t>(i); }

using detail::exponent_of;
using detail::scale_pow2;

// g(x) = ((1+x)^n − 1 − n x)/n for |x| < 0.1 by its series Σ_{k≥2} c_k x^k, c_k = C(n,k)/n
// (NestedChain::w_coef). The coefficients are precomputed, so the only loop-carried work is one
// multiplication and one addition per term (no division in the chain).
inline double w_series(double x, const double* c) {
  double xk = x * x;
  double sum = c[2] * xk;
  for (int k = 3; k < NestedChain::kSeriesTerms; ++k) {
    xk *= x;
    const double term = c[k] * xk;
    sum += term;
    if (std::fabs(term) <= 1e-17 * std::fabs(sum)) break;
  }
  return sum;
}

// The same series when c_2..c_17 are enough for every |x| < 0.1 (NestedChain::w_fixed):
// Estrin's scheme, four levels of independent products, no loop and no exit test.
inline double w_series_fixed(double x, const double* c) {
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  const double* a = c + 2;  // a_j = c_{j+2}, j = 0..15
  const double b0 = a[0] + a[1] * x, b1 = a[2] + a[3] * x, b2 = a[4] + a[5] * x, b3 = a[6] + a[7] * x;
  const double b4 = a[8] + a[9] * x, b5 = a[10] + a[11] * x, b6 = a[12] + a[13] * x, b7 = a[14] + a[15] * x;
  const double d0 = b0 + b1 * x2, d1 = b2 + b3 * x2, d2 = b4 + b5 * x2, d3 = b6 + b7 * x2;
  const double e0 = d0 + d1 * x4, e1 = d2 + d3 * x4;
  return x2 * (e0 + e1 * x8);
}

// W = ∫_v^z (⌊s⌉^m − ⌊v⌉^m) ds ≥ 0 (eq. f_W) from the powers the stage already has:
// az = |z|, aA = |z|^m, av = |v|, aB = |v|^m, so |z|^{m+1} = az·aA and |v|^{m+1} = av·aB;
// inv_n = 1/(m+1) and c the series coefficients of the stage.
// Near z = v the closed form cancels; with z = v(1 + x) the series of g keeps it exact.
inline double stage_W(double z, double v, double inv_n, const double* c, bool fixed, double aA, double aB) {
  const double az = std::fabs(z), av = std::fabs(v);
  if (v == 0.0) return az * aA * inv_n;
  if (z == v) return 0.0;
  if (std::fabs(z - v) < 0.1 * av) {  // |x| < 0.1 for x = (z − v)/v (the division only here)
    const double x = (z - v) / v;
    return av * aB * std::max(0.0, fixed ? w_series_fixed(x, c) : w_series(x, c));
  }
  return std::max(0.0, (az * aA - av * aB) * inv_n - std::copysign(aB, v) * (z - v));
}

// −sign0(x) without a branch on the sign, which is random along a trajectory (only the
// exact-zero test branches, and it is almost never taken).
inline double neg_sign(double x) { return x == 0.0 ? 0.0 : std::copysign(1.0, -x); }

// The stages of hong.hpp one after another, plainly (no fast path, for the analysis):
// f(i, w_i, v_i, W_i) with w_i = ⌊z_i⌉^{m_i} − ⌊v_{i−1}⌉^{m_i}, v_i = −l_i ⌊w_i⌉^{q_i} and W_i of eq. f_W.
template <class F>
void for_each_stage(const NestedChain& c, const double* z, F&& f) {
  double vprev = 0.0;
  for (int i = 1; i <= c.r; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double zi = z[k - 1], mi = c.m[k];
    const double A = sig(zi, mi), B = sig(vprev, mi);
    const double w = A - B;
    const double v = -c.l[k] * sig(w, c.q[k]);
    f(i, w, v, stage_W(zi, vprev, c.inv_n[k], c.w_coef[k].data(), c.w_fixed[k], std::fabs(A), std::fabs(B)));
    vprev = v;
  }
}

}  // namespace

ChainPower ChainPower::of(double e, double coef, double log2_coef) {
  ChainPower p;
  p.coef = coef;
  p.log2_coef = log2_coef;
  struct Special {
    double e;
    Kind kind;
  };
  static constexpr Special specials[] = {{0.0, Kind::one},         {1.0, Kind::linear},
                                         {2.0, Kind::square},      {3.0, Kind::cube},
                                         {0.5, Kind::root2},       {1.5, Kind::linear_root2},
                                         {0.25, Kind::root4},      {0.75, Kind::root2_root4}};
  p.e = e;
  for (const Special& s : specials)
    if (std::fabs(e - s.e) <= 1e-14) {
      p.e = s.e;
      p.kind = s.kind;
    }
  return p;
}

double ChainPower::special(double x) const noexcept {
  switch (kind) {
    case Kind::one: return coef;
    case Kind::linear: return coef * x;
    case Kind::square: return coef * (x * x);
    case Kind::cube: return coef * (x * x * x);
    case Kind::root2: return coef * std::sqrt(x);
    case Kind::linear_root2: return coef * (x * std::sqrt(x));
    case Kind::root4: return coef * std::sqrt(std::sqrt(x));
    case Kind::root2_root4: {
      const double s = std::sqrt(x);
      return coef * (s * std::sqrt(s));
    }
    case Kind::general: break;
  }
  return std::exp2(log2_coef + e * std::log2(x));
}

void NestedChain::finalize() {
  linear = true;
  for (int i = 1; i <= r; ++i) linear = linear && m[ix(i)] == 1.0 && q[ix(i)] == 1.0;
  double dmax = std::max({1.0, degree_v, std::fabs(degree_u)});
  double gain_margin = 0.0;
  for (int i = 1; i <= r; ++i) {
    log2_l[ix(i)] = std::log2(l[ix(i)]);
    inv_p[ix(i)] = 1.0 / weights.p(i);
    const double n = m[ix(i)] + 1.0;  // W_i's series: c_k = C(n,k)/n, c_2 = (n − 1)/2, c_k = c_{k−1}(n − k + 1)/k
    inv_n[ix(i)] = 1.0 / n;
    w_coef[ix(i)][2] = (n - 1.0) / 2.0;
    for (int k = 3; k < kSeriesTerms; ++k) w_coef[ix(i)][ix(k)] = w_coef[ix(i)][ix(k - 1)] * (n - (k - 1)) / k;
    // Is the fixed polynomial enough? For |x| ≤ 0.1 the neglected terms are at most
    // x² Σ_{k>17} |c_k| 0.1^{k−2}, and g(x) ≥ x² min_{|x|≤0.1} g(x)/x² (on a fine grid, with
    // every coefficient): their ratio must stay below 2^-56.
    {
      const auto& c = w_coef[ix(i)];
      double tail = 0.0, p = std::pow(0.1, kFixedSeriesTerms);  // 0.1^{k−2} at k = 18
      for (int k = kFixedSeriesTerms + 2; k < kSeriesTerms; ++k, p *= 0.1) tail += std::fabs(c[ix(k)]) * p;
      double gmin = INFINITY;
      for (int j = -200; j <= 200; ++j) {
        const double x = 0.1 * j / 200.0;
        double s = 0.0, xp = 1.0;
        for (int k = 2; k < kSeriesTerms; ++k, xp *= x) s += c[ix(k)] * xp;
        gmin = std::min(gmin, s);
      }
      w_fixed[ix(i)] = gmin > 0.0 && tail <= 0x1p-56 * gmin;
    }
    dmax = std::max(dmax, weights.p(i) * (m[ix(i)] + 1.0));
    if (i >= 2) gain_margin = std::max(gain_margin, m[ix(i)] * std::fabs(std::log2(l[ix(i - 1)])));
  }
  // The powers of one pass. |v_i| = l_i t_i^{vq_i} with t_1 = |z_1|, |w_1| = t_1^{m_1} (so
  // vq_1 = m_1 q_1) and t_i = |w_i|, vq_i = q_i; then |B_i| = l_{i−1}^{m_i} t_{i−1}^{vq_{i−1} m_i}.
  // Exponents the laws make exact: vq_{i−1} m_i = q_{i−1} m_i = (p_i/c)(c/p_i) = 1 for the modified
  // law (i ≥ 3), and m_1 q_1 m_2 = 1 for Hong's law ((β_1 + 1) p_2 = β_0 + 1, m_1 q_1 = β_0 = p_2)
  // and for the modified law at c = 1; q_r = 0 at κ = −1/r (u = ±l_r). Every such exponent comes
  // out of the arithmetic a few ulp from its value, and ChainPower::of snaps it (checked by the
  // tests against std::pow).
  auto vq = [&](int i) { return i == 1 ? m[1] * q[1] : q[ix(i)]; };
  for (int i = 1; i <= r; ++i) {
    pow_z[ix(i)] = ChainPower::of(m[ix(i)], 1.0, 0.0);
    pow_v[ix(i)] = ChainPower::of(vq(i), l[ix(i)], log2_l[ix(i)]);
    if (i >= 2)
      pow_b[ix(i)] = ChainPower::of(vq(i - 1) * m[ix(i)], std::pow(l[ix(i - 1)], m[ix(i)]), m[ix(i)] * log2_l[ix(i - 1)]);
  }
  // A bound of V by the homogeneous size alone, for a switched law's test V ≤ level deep inside
  // the level set without any power. With N = max_i |z_i|^{1/p_i}: |v_i| ≤ L_i N^{p_{i+1}},
  // L_0 = 0, L_i = l_i (1 + L_{i−1}^{m_i})^{q_i} (|w_i| ≤ |z_i|^{m_i} + |v_{i−1}|^{m_i} and
  // p_i m_i q_i = p_{i+1}); the integrand of W_i is at most |z_i|^{m_i} + 2|v_{i−1}|^{m_i} over a
  // length ≤ |z_i| + |v_{i−1}|, so W_i ≤ (1 + L_{i−1})(1 + 2 L_{i−1}^{m_i}) N^{p_i(1+m_i)}, and
  // V ≤ Σ_i [that constant]^{δ_i} N^{deg V}. Computed in log2 (gains can be large), with 1 %
  // added for rounding.
  {
    auto log2_sum = [](double a, double b) {  // log2(2^a + 2^b)
      const double hi = std::max(a, b), lo = std::min(a, b);
      return hi + std::log2(1.0 + std::exp2(lo - hi));
    };
    const double minus_inf = -INFINITY;
    double log2_L = minus_inf, total = minus_inf;
    for (int i = 1; i <= r; ++i) {
      const double mi = m[ix(i)];
      const double log2_Lm = log2_L == minus_inf ? minus_inf : mi * log2_L;  // log2 L_{i−1}^{m_i}
      const double log2_K = log2_sum(0.0, log2_L) + log2_sum(0.0, log2_Lm == minus_inf ? minus_inf : 1.0 + log2_Lm);
      total = total == minus_inf ? delta[ix(i)] * log2_K : log2_sum(total, delta[ix(i)] * log2_K);
      log2_L = log2_l[ix(i)] + q[ix(i)] * log2_sum(0.0, log2_Lm);
    }
    log2_size_bound = total + std::log2(1.01);
  }
  // Intermediates are ~ 2^{±(size·dmax + gain_margin)}: keep them inside [2^-900, 2^900].
  safe_log2 = static_cast<int>(std::max(1.0, (900.0 - gain_margin) / (dmax + 1.0)));
  for (int i = 1; i <= r; ++i) {  // biased exponents of z_i with |log2|z_i|| ≤ safe_log2 · p_i
    const int half = static_cast<int>(std::floor(safe_log2 * weights.p(i)));
    exp_lo[ix(i)] = static_cast<std::uint32_t>(1023 - half);
    exp_span[ix(i)] = static_cast<std::uint32_t>(2 * half);
  }
}

int NestedChain::size_log2(const double* z, bool& all_zero) const noexcept {
  all_zero = true;
  double best = -1e300;
  for (int i = 1; i <= r; ++i) {
    const double zi = z[ix(i - 1)];
    if (zi == 0.0) continue;
    all_zero = false;
    best = std::max(best, exponent_of(zi) * inv_p[ix(i)]);
  }
  return all_zero ? 0 : static_cast<int>(best + (best >= 0.0 ? 0.5 : -0.5));  // round, no libm call
}

// The hot-path test for "no intermediate can overflow or underflow", on the biased exponent
// bits alone (no conversion, no branch per entry): every |z_i| within 2^{±safe_log2·p_i}.
// That implies the homogeneous size is within 2^{±safe_log2}, the condition finalize()
// derives. Zeros, subnormals and entries far from the rest fail it and take the exact path
// (control_scaled / evaluate_scaled), which measures the size itself.
template <int R>
bool NestedChain::in_safe_range(const double* z) const noexcept {
  const int n = R > 0 ? R : r;
  bool ok = true;
  for (int i = 1; i <= n; ++i) {
    ok &= detail::biased_exponent(z[ix(i - 1)]) - exp_lo[ix(i)] <= exp_span[ix(i)];
  }
  return ok;
}

// V(z) ≤ level, decided from the exponent bits alone by the size bound of finalize():
// |z_i| < 2^{E_i − 1022} (E_i the biased exponent; zeros and subnormals too), so
// N < 2^t with t = max_i (E_i − 1022)/p_i, and level ≥ 2^{E_level − 1023}.
template <int R>
bool NestedChain::surely_at_most(const double* z, double level) const noexcept {
  if (!(level > 0.0) || !(level < INFINITY)) return false;
  const int n = R > 0 ? R : r;
  double t = -2048.0;
  for (int i = 1; i <= n; ++i) t = std::max(t, (exponent_of(z[ix(i - 1)]) + 1) * inv_p[ix(i)]);
  return log2_size_bound + degree_v * t <= exponent_of(level);
}

// One pass through the stages (z within the safe range). Only sign(v_{i−1}) and t_{i−1} are
// carried between stages, with |v_{i−1}| = l_{i−1} t_{i−1}^{vq} (t_1 = |z_1|, t_i = |w_i|), so that
// A_i = ⌊z_i⌉^{m_i} and B_i = ⌊v_{i−1}⌉^{m_i} = sign(v_{i−1}) l_{i−1}^{m_i} t_{i−1}^{vq m_i} are one
// ChainPower each (pow_z, pow_b), log2 t_{i−1} taken only if a general power needs it. kWithV adds
// V = Σ W_i^{δ_i} from the same powers (|z|^{m+1} = |z||A|, |v|^{m+1} = |v||B|), stopping early
// once V exceeds stop_above. The u computations are the same instructions in both
// instantiations, so evaluate() returns bit for bit the u of control().
template <bool kWithV, int R>
double NestedChain::pass(const double* z, double* u, double stop_above) const noexcept {
  const int r = R > 0 ? R : this->r;  // R > 0: the order known at compile time (unrolled stages)
  // With a finite stop_above the caller only wants to know on which side of that level V is
  // (a switched law). A term with W_i ≤ 1 and 1 < δ_i ≤ 2 then waits: W_i² ≤ W_i^{δ_i} ≤ W_i,
  // so the exact terms plus those W_i bound V from above and plus those W_i² from below; when
  // either bound already decides the side, no power of W_i is taken (deep inside the level
  // set, and on the way in from outside). Otherwise the waiting terms are computed at the end
  // and V is exact. (δ_i = (c+1)/(c+p_i) ≤ 2 for the modified law, as c ≥ max p_i ≥ p_i.)
  const bool decide_only = kWithV && stop_above < INFINITY;
  double V = 0.0;         // Σ of the exact terms: V itself, or a lower bound while terms wait
  double waiting = 0.0;   // Σ W_i of the waiting terms (≥ their W_i^{δ_i})
  double waiting_lo = 0.0;  // Σ W_i² of the waiting terms (≤ their W_i^{δ_i})
  std::array<double, (R > 0 ? R : kMaxOrder) + 1> W_wait{};
  auto power = [&](int i, double W) { return std::exp2(delta[ix(i)] * std::log2(W)); };
  auto add_W = [&](int i, double W) {  // V += W_i^{δ_i}
    const double d = delta[ix(i)];
    if (d == 1.0 || !(W > 0.0)) {
      V += d == 1.0 ? W : 0.0;
    } else if (decide_only && d > 1.0 && d <= 2.0 && W <= 1.0) {
      W_wait[ix(i)] = W;
      waiting += W;
      waiting_lo += W * W;
    } else {
      V += power(i, W);
    }
  };
  if (linear) {  // κ = 0: v_i = −l_i (z_i − v_{i−1}) and W_i = (z_i − v_{i−1})²/2, exactly
    double v = 0.0;
#pragma GCC unroll 1
    for (int i = 1; i <= r; ++i) {
      const double d = z[ix(i - 1)] - v;
      if constexpr (kWithV) {
        V += 0.5 * d * d;
        if (V > stop_above) return V;
      }
      v = -l[ix(i)] * d;
    }
    if (u) *u = v;
    return V;
  }
  // Stage 1: v_0 = 0, w_1 = ⌊z_1⌉^{m_1}, v_1 = −l_1 ⌊w_1⌉^{q_1}. Carried from stage to stage:
  // sv = sign(v_{i−1}) and t = t_{i−1} (|v_{i−1}| = l_{i−1} t^{vq_{i−1}}), with lt = log2 t
  // taken only if a general power of t needs it.
  const double z1 = z[0];
  double sv = neg_sign(z1);  // sign(v_1)
  double t = std::fabs(z1);  // t_1
  double lt = 0.0;
  bool have_lt = false;
  if constexpr (kWithV) {  // W_1 = |z_1|^{m_1+1}/(m_1+1)
    const double aA = sv == 0.0 ? 0.0 : pow_z[1](t, lt, have_lt);
    add_W(1, stage_W(z1, 0.0, inv_n[1], w_coef[1].data(), w_fixed[1], aA, 0.0));
    if (V + waiting_lo > stop_above) return V + waiting_lo;  // a lower bound of V exceeds the caller's level
  }
  std::array<double, (R > 0 ? R : kMaxOrder) + 1> pz;  // |z_i|^{m_i}: independent of the chain, computed first
#pragma GCC unroll 1
  for (int i = 2; i <= r; ++i) {
    const double zi = z[ix(i - 1)];
    double lz = 0.0;
    bool have_lz = false;
    pz[ix(i)] = zi == 0.0 ? 0.0 : pow_z[ix(i)](std::fabs(zi), lz, have_lz);
  }
#pragma GCC unroll 1
  for (int i = 2; i <= r; ++i) {
    const double zi = z[ix(i - 1)];
    const double aA = pz[ix(i)];
    const double aB = sv == 0.0 ? 0.0 : pow_b[ix(i)](t, lt, have_lt);  // |v_{i−1}|^{m_i}
    const double A = std::copysign(aA, zi), B = sv * aB;
    if constexpr (kWithV) {
      const double av = sv == 0.0 ? 0.0 : pow_v[ix(i - 1)](t, lt, have_lt);  // |v_{i−1}|
      add_W(i, stage_W(zi, sv * av, inv_n[ix(i)], w_coef[ix(i)].data(), w_fixed[ix(i)], aA, aB));
      if (V + waiting_lo > stop_above) return V + waiting_lo;
    }
    const double w = A - B;  // w_i = ⌊z_i⌉^{m_i} − ⌊v_{i−1}⌉^{m_i}
    sv = neg_sign(w);        // v_i = −l_i ⌊w_i⌉^{q_i}
    t = std::fabs(w);
    have_lt = false;
  }
  auto set_u = [&] {  // u = v_r = sign(v_r) l_r t_r^{vq_r} (κ = −1/r: exactly ±l_r)
    if (u) *u = sv == 0.0 ? 0.0 : sv * pow_v[ix(r)](t, lt, have_lt);
  };
  if constexpr (kWithV) {
    if (waiting > 0.0) {
      if (V + waiting <= stop_above) {  // an upper bound of V, and ≤ the level: inside
        set_u();
        return V + waiting;
      }
      for (int i = 1; i <= r; ++i)
        if (W_wait[ix(i)] > 0.0) V += power(i, W_wait[ix(i)]);
    }
    if (V > stop_above) return V;  // outside: the caller's outer law acts, u is not wanted
  }
  set_u();
  return V;
}

template <int R>
double NestedChain::control_r(const double* z) const noexcept {
  if (!in_safe_range<R>(z)) return control_scaled(z);
  double u = 0.0;
  (void)pass<false, R>(z, &u, INFINITY);
  if (!std::isfinite(u)) [[unlikely]]  // gains so large that a unit state overflows
    (void)evaluate_wide(State(z, ix(r)), &u);
  return u;
}

double NestedChain::control_scaled(const double* z) const noexcept {
  bool zero = false;
  const int k = size_log2(z, zero);
  if (zero) return 0.0;
  if (k >= -safe_log2 && k <= safe_log2) {  // (rounding put it just inside)
    double u = 0.0;
    (void)pass<false, 0>(z, &u, INFINITY);
    if (!std::isfinite(u)) (void)evaluate_wide(State(z, ix(r)), &u);
    return u;
  }
  // Homogeneity: ω(z) = ρ^{deg u} ω(ζ_{1/ρ} z) with ρ = 2^k.
  std::array<double, kMaxOrder> y{};
  for (int i = 1; i <= r; ++i) y[ix(i - 1)] = scale_pow2(z[ix(i - 1)], -k * weights.p(i));
  double u = 0.0;
  (void)pass<false, 0>(y.data(), &u, INFINITY);
  if (!std::isfinite(u)) (void)evaluate_wide(State(z, ix(r)), &u);
  else u = scale_pow2(u, k * degree_u);
  return u;
}

template <int R>
double NestedChain::evaluate_r(const double* z, double* u, double stop_above) const noexcept {
  // Only the side of stop_above is wanted and the size alone puts V below it: stop_above is
  // then an upper bound of V that is ≤ stop_above (Lyapunov::value_with_control), and only u
  // is computed (the settled phase of a switched law).
  if (stop_above < INFINITY && surely_at_most<R>(z, stop_above)) {
    if (u) *u = control_r<R>(z);
    return stop_above;
  }
  if (!in_safe_range<R>(z)) return evaluate_scaled(z, u, stop_above);
  const double V = pass<true, R>(z, u, stop_above);
  if (!std::isfinite(V) || (u && !std::isfinite(*u))) [[unlikely]]
    return evaluate_wide(State(z, ix(r)), u);
  return V;
}

double NestedChain::evaluate_scaled(const double* z, double* u, double stop_above) const noexcept {
  bool zero = false;
  const int k = size_log2(z, zero);
  if (zero) {
    if (u) *u = 0.0;
    return 0.0;
  }
  if (k >= -safe_log2 && k <= safe_log2) {  // (rounding put it just inside)
    const double V = pass<true, 0>(z, u, stop_above);
    if (!std::isfinite(V) || (u && !std::isfinite(*u))) return evaluate_wide(State(z, ix(r)), u);
    return V;
  }
  // Homogeneity: V(z) = ρ^{deg V} V(ζ_{1/ρ} z), ω(z) = ρ^{deg u} ω(ζ_{1/ρ} z), ρ = 2^k.
  std::array<double, kMaxOrder> y{};
  for (int i = 1; i <= r; ++i) y[ix(i - 1)] = scale_pow2(z[ix(i - 1)], -k * weights.p(i));
  const double V = pass<true, 0>(y.data(), u, INFINITY);  // (no early stop on this rare path)
  if (!std::isfinite(V) || (u && !std::isfinite(*u))) return evaluate_wide(State(z, ix(r)), u);
  if (u) *u = scale_pow2(*u, k * degree_u);
  return scale_pow2(V, k * degree_v);
}

namespace {

// A signed number as sign s ∈ {−1, 0, +1} and L = log2|x| (meaningless when s = 0).
struct LogNum {
  double s = 0.0, L = 0.0;
};

// log2(2^a + 2^b) and log2(2^a − 2^b) for a ≥ b, without forming the powers.
double log2_add(double a, double b) { return a + std::log1p(std::exp2(b - a)) / std::log(2.0); }
double log2_sub(double a, double b) { return a + std::log1p(-std::exp2(b - a)) / std::log(2.0); }

// x − y on signed logarithms.
LogNum log_sub(LogNum x, LogNum y) {
  if (y.s == 0.0) return x;
  if (x.s == 0.0) return {-y.s, y.L};
  if (x.s != y.s) return {x.s, x.L >= y.L ? log2_add(x.L, y.L) : log2_add(y.L, x.L)};
  if (x.L == y.L) return {};
  return x.L > y.L ? LogNum{x.s, log2_sub(x.L, y.L)} : LogNum{-x.s, log2_sub(y.L, x.L)};
}

// sign · 2^L, clamped to ±DBL_MAX beyond the largest double.
double from_log(LogNum x) {
  if (x.s == 0.0) return 0.0;
  return x.L >= 1024.0 ? x.s * DBL_MAX : x.s * std::exp2(x.L);
}

}  // namespace

double NestedChain::evaluate_wide(State zs, double* u) const noexcept {
  // The stages of hong.hpp on (sign, log2 magnitude): w_i = ⌊z_i⌉^{m_i} − ⌊v_{i−1}⌉^{m_i},
  // v_i = −l_i ⌊w_i⌉^{q_i}. W_i = |v_{i−1}|^{m_i+1} G(z_i/v_{i−1}) with
  // G(ρ) = (|ρ|^{m+1} − 1)/(m+1) − (ρ − 1) (eq. f_W divided by |v|^{m+1}, W(z, v) = W(−z, −v)),
  // G evaluated by stage_W at (ρ, 1) where ρ is representable, by its dominant term elsewhere.
  const double* z = zs.data();
  LogNum v;  // v_0 = 0
  double logV = -INFINITY;
  for (int i = 1; i <= r; ++i) {
    const double zi = z[ix(i - 1)], mi = m[ix(i)];
    const LogNum lz = zi == 0.0 ? LogNum{} : LogNum{zi > 0.0 ? 1.0 : -1.0, std::log2(std::fabs(zi))};
    // W_i in log2.
    double logW = -INFINITY;
    if (v.s == 0.0) {
      if (lz.s != 0.0) logW = (mi + 1.0) * lz.L + std::log2(inv_n[ix(i)]);
    } else if (lz.s == 0.0) {
      logW = (mi + 1.0) * v.L + std::log2(mi * inv_n[ix(i)]);  // G(0) = m/(m+1)
    } else {
      const double d = lz.L - v.L;  // log2 |ρ|
      if (d > 60.0) {
        logW = (mi + 1.0) * lz.L + std::log2(inv_n[ix(i)]);
      } else if (d < -60.0) {
        logW = (mi + 1.0) * v.L + std::log2(mi * inv_n[ix(i)]);
      } else {
        const double rho = lz.s * v.s * std::exp2(d);
        const double G = stage_W(rho, 1.0, inv_n[ix(i)], w_coef[ix(i)].data(), w_fixed[ix(i)],
                                 std::exp2(mi * d), 1.0);
        if (G > 0.0) logW = (mi + 1.0) * v.L + std::log2(G);
      }
    }
    if (logW > -INFINITY) {
      const double t = delta[ix(i)] * logW;
      logV = logV == -INFINITY ? t : (logV >= t ? log2_add(logV, t) : log2_add(t, logV));
    }
    // w_i and v_i.
    const LogNum A = lz.s == 0.0 ? LogNum{} : LogNum{lz.s, mi == 0.0 ? 0.0 : mi * lz.L};
    const LogNum B = v.s == 0.0 ? LogNum{} : LogNum{v.s, mi == 0.0 ? 0.0 : mi * v.L};
    const LogNum w = log_sub(A, B);
    v = w.s == 0.0 ? LogNum{} : LogNum{-w.s, log2_l[ix(i)] + (q[ix(i)] == 0.0 ? 0.0 : q[ix(i)] * w.L)};
  }
  if (u) *u = from_log(v);
  return logV == -INFINITY ? 0.0 : from_log({1.0, logV});
}

// The orders people use get their own unrolled instantiation; the rest share the generic loop.
#define HOSM_BY_ORDER(CALL)         \
  switch (r) {                      \
    case 1: return CALL(1);         \
    case 2: return CALL(2);         \
    case 3: return CALL(3);         \
    case 4: return CALL(4);         \
    case 5: return CALL(5);         \
    case 6: return CALL(6);         \
    case 7: return CALL(7);         \
    case 8: return CALL(8);         \
    default: return CALL(0);        \
  }

double NestedChain::control(State z) const noexcept {
#define HOSM_CONTROL(R) control_r<R>(z.data())
  HOSM_BY_ORDER(HOSM_CONTROL)
#undef HOSM_CONTROL
}

double NestedChain::evaluate(State z, double* u, double stop_above) const noexcept {
#define HOSM_EVALUATE(R) evaluate_r<R>(z.data(), u, stop_above)
  HOSM_BY_ORDER(HOSM_EVALUATE)
#undef HOSM_EVALUATE
}
#undef HOSM_BY_ORDER

double NestedChain::lyapunov_weighted(State zs, std::span<const double> a) const noexcept {
  // ρ = max_i |z_i|^{1/p_i}; V_a(z) = ρ^{deg V} V_a(ζ_{1/ρ} z) (each term has degree deg V).
  std::array<double, kMaxOrder> y{};
  double logrho = -INFINITY;
  for (int i = 1; i <= r; ++i) {
    const double zi = zs[ix(i - 1)];
    if (zi != 0.0) logrho = std::max(logrho, std::log2(std::fabs(zi)) / weights.p(i));
  }
  if (logrho == -INFINITY) return 0.0;
  for (int i = 1; i <= r; ++i) y[ix(i - 1)] = zs[ix(i - 1)] * std::exp2(-logrho * weights.p(i));
  double V = 0.0;
  for_each_stage(*this, y.data(), [&](int i, double, double, double W) {
    const double di = delta[ix(i)];
    V += a[ix(i - 1)] * (di == 1.0 || W == 0.0 ? W : std::pow(W, di));
  });
  return std::exp2(std::log2(V) + degree_v * logrho);
}

void require_stage_weights(std::span<const double> a, int r) {
  if (static_cast<int>(a.size()) != r) throw std::invalid_argument("stage_weights: expected " + std::to_string(r) + " values");
  for (double x : a)
    if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument("stage_weights: every a_i must be positive and finite");
}

StageWeightedLyapunov::StageWeightedLyapunov(const NestedLaw& law, std::span<const double> a) : law_(law) {
  require_stage_weights(a, law.order());
  std::copy(a.begin(), a.end(), a_.begin());
}

double StageWeightedLyapunov::value(State z) const noexcept { return law_.chain().lyapunov_weighted(z, stage_weights()); }

void StageWeightedLyapunov::gradient(State z, std::span<double> g) const noexcept {
  law_.chain().gradient(z, g, stage_weights());
}

void NestedChain::gradient(State z, std::span<double> grad, std::span<const double> a) const noexcept {
  // Forward pass: w_i, v_i, W_i and d_i = ∂(W_i^{δ_i})/∂W_i.
  std::array<double, kMaxOrder + 1> w{}, v{}, d{};
  for_each_stage(*this, z.data(), [&](int i, double wi, double vi, double Wi) {
    w[ix(i)] = wi;
    v[ix(i)] = vi;
    const double di = delta[ix(i)];
    d[ix(i)] = di == 1.0 ? 1.0 : (Wi == 0.0 ? (di > 1.0 ? 0.0 : INFINITY) : di * std::pow(Wi, di - 1.0));
    if (!a.empty()) d[ix(i)] *= a[ix(i - 1)];  // ∂V_a/∂W_i = a_i δ_i W_i^{δ_i − 1}
  });
  // |x|^e with the conventions 0^0 = 1, 0^{e<0} = inf.
  auto apow = [](double x, double e) { return std::pow(std::fabs(x), e); };
  // Reverse pass. G = ∂V/∂w_i through v_i (and everything downstream); G_r = 0.
  double G = 0.0;
  for (int i = r; i >= 1; --i) {
    const double zi = z[ix(i - 1)], mi = m[ix(i)];
    const double dwdz = mi == 0.0 ? 0.0 : mi * apow(zi, mi - 1.0);  // ∂w_i/∂z_i
    grad[ix(i - 1)] = d[ix(i)] * w[ix(i)] + (G == 0.0 ? 0.0 : G * dwdz);
    if (i >= 2) {
      const double vp = v[ix(i - 1)];
      const double H = d[ix(i)] * (zi - vp) + G;
      // ∂V/∂v_{i−1} = −m_i |v_{i−1}|^{m_i−1} H and ∂v_{i−1}/∂w_{i−1} = −l q |w|^{q−1};
      // with |v_{i−1}| = l |w_{i−1}|^{q} their product is m_i q l^{m_i} |w_{i−1}|^{q m_i − 1} H.
      const double qm = q[ix(i - 1)] * mi;
      G = (H == 0.0 || qm == 0.0) ? 0.0
                                  : mi * q[ix(i - 1)] * std::pow(l[ix(i - 1)], mi) * apow(w[ix(i - 1)], qm - 1.0) * H;
    }
  }
}

}  // namespace hosm
