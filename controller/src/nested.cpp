// The nested signed-power construction shared by Hong's law (Theorem 2) and the modified law
// (Theorem 3); see hong.hpp for the formulas.
//
// Numerics. control() is on the hot path: it works in the log domain so that each stage costs
// one log of |z_i|, the two powers ⌊z_i⌉^{m_i}, ⌊v_{i−1}⌉^{m_i} and one log of |w_i|, with
// log|v_i| = log l_i + q_i log|w_i| carried to the next stage (no pow, no v_i itself).
// Finite outputs for every finite input come from the homogeneity itself: when the
// homogeneous size ρ = max_i |z_i|^{1/p_i} is far from 1 (where powers would overflow or
// underflow), the law is evaluated at the normalised point ζ_{1/ρ} z and scaled back by
// ρ^{deg} (ω(ζ_ρ y) = ρ^{p_r+κ} ω(y)), clamping to ±DBL_MAX only when the true value is
// beyond the largest double.
#include <algorithm>
#include <cmath>

#include "hosm/detail/numeric.hpp"
#include "hosm/hong.hpp"
#include "hosm/sig.hpp"

namespace hosm {
namespace {

inline std::size_t ix(int i) { return static_cast<std::size_t>(i); }

using detail::exponent_of;
using detail::scale_pow2;

// g(x) = ((1+x)^n − 1 − n x)/n for |x| < 0.1 by its series Σ_{k≥2} C(n,k) x^k / n.
inline double w_series(double x, double n) {
  double term = (n - 1.0) * x * x / 2.0;  // C(n,2)/n x²
  double sum = term;
  for (int k = 3; k < 40; ++k) {
    term *= (n - (k - 1)) * x / k;
    sum += term;
    if (std::fabs(term) <= 1e-17 * std::fabs(sum)) break;
  }
  return sum;
}

// W = ∫_v^z (⌊s⌉^m − ⌊v⌉^m) ds ≥ 0 (eq. f_W) from the powers the stage already has:
// az = |z|, aA = |z|^m, av = |v|, aB = |v|^m, so |z|^{m+1} = az·aA and |v|^{m+1} = av·aB.
// Near z = v the closed form cancels; with z = v(1 + x) the series of g keeps it exact.
inline double stage_W(double z, double v, double m, double aA, double aB) {
  const double n = m + 1.0, az = std::fabs(z), av = std::fabs(v);
  if (v == 0.0) return az * aA / n;
  if (z == v) return 0.0;
  const double x = (z - v) / v;
  if (std::fabs(x) < 0.1) return av * aB * std::max(0.0, w_series(x, n));
  return std::max(0.0, (az * aA - av * aB) / n - std::copysign(aB, v) * (z - v));
}

}  // namespace

void NestedChain::finalize() {
  bounded = q[ix(r)] == 0.0 || (r == 1 && m[1] * q[1] == 0.0);
  linear = true;
  for (int i = 1; i <= r; ++i) linear = linear && m[ix(i)] == 1.0 && q[ix(i)] == 1.0;
  double dmax = std::max({1.0, degree_v, std::fabs(degree_u)});
  double gain_margin = 0.0;
  for (int i = 1; i <= r; ++i) {
    log_l[ix(i)] = std::log(l[ix(i)]);
    inv_p[ix(i)] = 1.0 / weights.p(i);
    dmax = std::max(dmax, weights.p(i) * (m[ix(i)] + 1.0));
    if (i >= 2) gain_margin = std::max(gain_margin, m[ix(i)] * std::fabs(std::log2(l[ix(i - 1)])));
  }
  // Intermediates are ~ 2^{±(size·dmax + gain_margin)}: keep them inside [2^-900, 2^900].
  safe_log2 = static_cast<int>(std::max(1.0, (900.0 - gain_margin) / (dmax + 1.0)));
}

int NestedChain::size_log2(State z, bool& all_zero) const noexcept {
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

double NestedChain::control_direct(const double* z) const noexcept {
  if (linear) {  // κ = 0: v_i = −l_i (z_i − v_{i−1}), evaluated without logarithms
    double v = 0.0;
    for (int i = 1; i <= r; ++i) v = -l[ix(i)] * (z[ix(i - 1)] - v);
    return v;
  }
  // Stage 1: v_0 = 0, so w_1 = ⌊z_1⌉^{m_1} and log|w_1| = m_1 log|z_1|.
  double sv = -sign0(z[0]);
  double lv = 0.0;
  if (sv != 0.0) lv = log_l[1] + q[1] * (m[1] * std::log(std::fabs(z[0])));
  for (int i = 2; i <= r; ++i) {
    const double zi = z[ix(i - 1)];
    const double mi = m[ix(i)];
    const double A = zi == 0.0 ? 0.0 : std::copysign(std::exp(mi * std::log(std::fabs(zi))), zi);
    const double B = sv == 0.0 ? 0.0 : sv * std::exp(mi * lv);
    const double w = A - B;  // w_i = ⌊z_i⌉^{m_i} − ⌊v_{i−1}⌉^{m_i}
    sv = -sign0(w);          // v_i = −l_i ⌊w_i⌉^{q_i}
    if (sv != 0.0) lv = log_l[ix(i)] + q[ix(i)] * std::log(std::fabs(w));
  }
  if (sv == 0.0) return 0.0;
  return bounded ? sv * l[ix(r)] : sv * std::exp(lv);  // κ = −1/r: exactly ±l_r
}

double NestedChain::control(State z) const noexcept {
  bool zero = false;
  const int k = size_log2(z, zero);
  if (zero) return 0.0;
  if (k >= -safe_log2 && k <= safe_log2) return control_direct(z.data());
  // Homogeneity: ω(z) = ρ^{deg u} ω(ζ_{1/ρ} z) with ρ = 2^k.
  std::array<double, kMaxOrder> y{};
  for (int i = 1; i <= r; ++i) y[ix(i - 1)] = scale_pow2(z[ix(i - 1)], -k * weights.p(i));
  return scale_pow2(control_direct(y.data()), k * degree_u);
}

double NestedChain::evaluate_direct(const double* z, double* u, double stop_above) const noexcept {
  double V = 0.0;
  if (linear) {  // κ = 0: W_i = (z_i − v_{i−1})²/2 and v_i = −l_i (z_i − v_{i−1}), exactly
    double v = 0.0;
    for (int i = 1; i <= r; ++i) {
      const double d = z[ix(i - 1)] - v;
      V += 0.5 * d * d;
      v = -l[ix(i)] * d;
    }
    if (u) *u = v;
    return V;
  }
  // The stages of control_direct, plus W_i = ∫_{v_{i−1}}^{z_i} (⌊s⌉^{m_i} − ⌊v_{i−1}⌉^{m_i}) ds
  // from the same powers: |z|^{m+1} = |z||A| and |v|^{m+1} = |v||B| cost nothing more.
  double sv = 0.0, lv = 0.0;  // sign and log|v_{i−1}| (sv = 0: v_{i−1} = 0)
  for (int i = 1; i <= r; ++i) {
    const double zi = z[ix(i - 1)], mi = m[ix(i)];
    const double az = std::fabs(zi);
    const double aA = zi == 0.0 ? 0.0 : std::exp(mi * std::log(az));  // |A| = |z_i|^{m_i}
    double av = 0.0, aB = 0.0;                                          // |v_{i−1}|, |B| = |v_{i−1}|^{m_i}
    if (sv != 0.0) {
      av = std::exp(lv);
      aB = std::exp(mi * lv);
    }
    const double A = std::copysign(aA, zi), B = sv * aB, v = sv * av;
    const double W = stage_W(zi, v, mi, aA, aB);
    V += delta[ix(i)] == 1.0 ? W : (W > 0.0 ? std::exp(delta[ix(i)] * std::log(W)) : 0.0);  // Σ W_i^{δ_i}
    if (V > stop_above) return V;  // every W_i ≥ 0: V already exceeds the caller's level
    if (i == 1) {  // as in control_direct, so that u is bit-identical to control()
      sv = -sign0(zi);
      if (sv != 0.0) lv = log_l[1] + q[1] * (mi * std::log(az));
      continue;
    }
    const double w = A - B;
    sv = -sign0(w);
    if (sv != 0.0) lv = log_l[ix(i)] + q[ix(i)] * std::log(std::fabs(w));
  }
  if (u) *u = sv == 0.0 ? 0.0 : (bounded ? sv * l[ix(r)] : sv * std::exp(lv));
  return V;
}

double NestedChain::evaluate(State z, double* u, double stop_above) const noexcept {
  bool zero = false;
  const int k = size_log2(z, zero);
  if (zero) {
    if (u) *u = 0.0;
    return 0.0;
  }
  if (k >= -safe_log2 && k <= safe_log2) return evaluate_direct(z.data(), u, stop_above);
  // Homogeneity: V(z) = ρ^{deg V} V(ζ_{1/ρ} z), ω(z) = ρ^{deg u} ω(ζ_{1/ρ} z), ρ = 2^k.
  std::array<double, kMaxOrder> y{};
  for (int i = 1; i <= r; ++i) y[ix(i - 1)] = scale_pow2(z[ix(i - 1)], -k * weights.p(i));
  const double V = evaluate_direct(y.data(), u, INFINITY);  // (no early stop on this rare path)
  if (u) *u = scale_pow2(*u, k * degree_u);
  return scale_pow2(V, k * degree_v);
}

void NestedChain::gradient(State z, std::span<double> grad) const noexcept {
  // Forward pass: w_i, v_i, W_i and d_i = ∂(W_i^{δ_i})/∂W_i.
  std::array<double, kMaxOrder + 1> w{}, v{}, d{};
  double vprev = 0.0;
  for (int i = 1; i <= r; ++i) {
    const double zi = z[ix(i - 1)], mi = m[ix(i)];
    w[ix(i)] = sig(zi, mi) - sig(vprev, mi);
    v[ix(i)] = -l[ix(i)] * sig(w[ix(i)], q[ix(i)]);
    const double Wi = stage_W(zi, vprev, mi, std::fabs(sig(zi, mi)), std::fabs(sig(vprev, mi)));
    const double di = delta[ix(i)];
    d[ix(i)] = di == 1.0 ? 1.0 : (Wi == 0.0 ? (di > 1.0 ? 0.0 : INFINITY) : di * std::pow(Wi, di - 1.0));
    vprev = v[ix(i)];
  }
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
