// Hong's law ω^H_κ (Theorem 2), the modified law ω^HM_κ (Theorem 3) and their Lyapunov
// functions: homogeneity under the dilation, agreement with the formulas as printed,
// exact gradients, the special members κ = 0 and κ = −1/r, values worked by hand, and
// finiteness at extreme inputs.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cfloat>
#include <cmath>

#include "hosm/baselines.hpp"
#include "hosm/homogeneity.hpp"
#include "hosm/hong.hpp"
#include "support/reference.hpp"
#include "controller/test_laws_support.hpp"

using namespace hosm;
using hosm::testing::close;
using hosm::testing::uniform;

namespace {

struct Case {
  int r;
  double kappa;
  std::vector<double> l, z;
};

// r up to 12: orders 1..8 run unrolled instantiations of the stage loop, larger ones the
// generic loop, and both must agree with the paper's recursion. κ is uniform in its range, or,
// half of the time, one of the values people choose (−1/4, −1/6, −1/3, ...), whose exponents
// take ChainPower's exact kinds (square roots, squares, linear terms).
rc::Gen<Case> hong_case(bool nonpositive_kappa = false) {
  return rc::gen::mapcat(rc::gen::inRange(1, 13), [=](int r) {
    const double lo = -1.0 / r, hi = nonpositive_kappa ? 0.0 : 1.0 / r;
    std::vector<double> chosen;
    for (double k : {-0.5, -1.0 / 3.0, -0.25, -1.0 / 6.0, -0.125, -1.0 / 12.0, 1.0 / 6.0, 0.25, 0.5})
      if (k >= lo && k <= hi) chosen.push_back(k);
    return rc::gen::apply(
        [r](double k, std::vector<double> l, std::vector<double> z) { return Case{r, k, l, z}; },
        rc::gen::oneOf(uniform(lo, hi), rc::gen::elementOf(chosen)), hosm::testing::gains(r), hosm::testing::state(r));
  });
}

}  // namespace

// ω(ζ_ε z) = ε^{p_r+κ} ω(z) and V(ζ_ε z) = ε^{2+κ} V(z) (Theorem 2).
RC_GTEST_PROP(HongLaw, IsHomogeneousOfDegreePrPlusKappa, ()) {
  const Case c = *hong_case();
  const double eps = std::pow(10.0, *uniform(-2, 2));
  const HongLaw h(c.r, c.kappa, c.l);
  std::vector<double> zd(c.z.size());
  dilate(h.weights(), eps, c.z, zd);
  const double du = h.weights().control_degree();
  RC_ASSERT(close(h.control(zd), std::pow(eps, du) * h.control(c.z), 1e-7, 1e-250));
  RC_ASSERT(close(h.value(zd), std::pow(eps, 2.0 + c.kappa) * h.value(c.z), 1e-9, 1e-250));
}

RC_GTEST_PROP(HongModifiedLaw, IsHomogeneous, ()) {
  const Case c = *hong_case(true);
  const double cc = *uniform(1.0, 4.0);
  const double eps = std::pow(10.0, *uniform(-2, 2));
  const HongModifiedLaw h(c.r, c.kappa, c.l, cc);
  std::vector<double> zd(c.z.size());
  dilate(h.weights(), eps, c.z, zd);
  RC_ASSERT(close(h.control(zd), std::pow(eps, h.weights().control_degree()) * h.control(c.z), 1e-7, 1e-250));
  RC_ASSERT(close(h.value(zd), std::pow(eps, cc + 1.0) * h.value(c.z), 1e-9, 1e-250));
}

// The fast log-domain evaluation equals Theorem 2's recursion evaluated term by term.
RC_GTEST_PROP(HongLaw, AgreesWithThePrintedRecursion, ()) {
  const Case c = *hong_case();
  const HongLaw h(c.r, c.kappa, c.l);
  RC_ASSERT(close(h.control(c.z), reference::hong(c.z, c.kappa, c.l), 1e-9, 1e-200));
  RC_ASSERT(close(h.value(c.z), reference::hong_V(c.z, c.kappa, c.l), 1e-7, 1e-200));
}

// Entries that are exactly zero (they always take the exact path past the fast range test)
// or much smaller than the rest (a velocity crossing zero): still the paper's recursion.
// (1e-12, not smaller: the term-by-term reference itself underflows for tinier entries.)
RC_GTEST_PROP(HongLaw, AgreesWithThePrintedRecursionWithZeroAndTinyEntries, ()) {
  Case c = *hong_case();
  for (auto& x : c.z) {
    const int pick = *rc::gen::inRange(0, 4);
    if (pick == 0) x = 0.0;
    if (pick == 1) x *= 1e-12;
  }
  const HongLaw h(c.r, c.kappa, c.l);
  double u = 0.0;
  const double V = h.value_with_control(c.z, &u);
  RC_ASSERT(u == h.control(c.z));
  RC_ASSERT(close(u, reference::hong(c.z, c.kappa, c.l), 1e-9, 1e-200));
  RC_ASSERT(close(V, reference::hong_V(c.z, c.kappa, c.l), 1e-7, 1e-200));
}

RC_GTEST_PROP(HongModifiedLaw, AgreesWithThePrintedRecursion, ()) {
  const Case c = *hong_case(true);
  const double cc = *uniform(1.0, 4.0);
  const HongModifiedLaw h(c.r, c.kappa, c.l, cc);
  double V = 0;
  const double u = reference::hm(c.z, c.kappa, c.l, cc, &V);
  RC_ASSERT(close(h.control(c.z), u, 1e-9, 1e-200));
  RC_ASSERT(close(h.value(c.z), V, 1e-7, 1e-200));
}

// ∇V by the reverse pass equals central differences (where V is C¹).
void assert_gradient_matches_finite_differences(const Lyapunov& V, const std::vector<double>& z) {
  std::vector<double> g(z.size());
  V.gradient(z, g);
  double gnorm = 0;
  for (double x : g) gnorm = std::max(gnorm, std::fabs(x));
  for (std::size_t i = 0; i < z.size(); ++i) {
    auto zp = z, zm = z;
    const double step = 1e-6 * std::max(1e-3, std::fabs(z[i]));
    zp[i] += step;
    zm[i] -= step;
    const double fd = (V.value(zp) - V.value(zm)) / (2 * step);
    RC_ASSERT(std::fabs(fd - g[i]) <= 1e-4 * std::max(gnorm, 1e-12) + 1e-6 * std::fabs(g[i]));
  }
}

RC_GTEST_PROP(HongLaw, GradientMatchesFiniteDifferences, ()) {
  const Case c = *hong_case(true);  // κ ≤ 0: V^H is C¹
  assert_gradient_matches_finite_differences(HongLaw(c.r, c.kappa, c.l), c.z);
}

RC_GTEST_PROP(HongModifiedLaw, GradientMatchesFiniteDifferences, ()) {
  const Case c = *hong_case(true);
  assert_gradient_matches_finite_differences(HongModifiedLaw(c.r, c.kappa, c.l, 1.5), c.z);
}

// κ = 0 is the linear member of Hong's family: −l_r(z_r + l_{r−1}(z_{r−1} + ...)).
RC_GTEST_PROP(HongLaw, KappaZeroIsLinearFeedback, ()) {
  const Case c = *hong_case();
  const HongLaw h(c.r, 0.0, c.l);
  const LinearFeedback lin = LinearFeedback::from_nested(c.l);
  RC_ASSERT(close(h.control(c.z), lin.control(c.z), 1e-12, 1e-300));
}

// κ = −1/r: p_{r+1} = 0, so |ω| = l_r wherever w_r ≠ 0 (Section 4.1), for both laws.
RC_GTEST_PROP(HongLaw, KappaMinusOneOverRIsBounded, ()) {
  const Case c = *hong_case();
  const HongLaw h(c.r, -1.0 / c.r, c.l);
  const HongModifiedLaw hm(c.r, -1.0 / c.r, c.l, 2.0);
  RC_ASSERT(std::fabs(h.control(c.z)) == c.l.back());
  RC_ASSERT(std::fabs(hm.control(c.z)) == c.l.back());
}

// Both laws are odd: ω(−z) = −ω(z), V(−z) = V(z).
RC_GTEST_PROP(HongLaw, IsOdd, ()) {
  const Case c = *hong_case();
  const HongLaw h(c.r, c.kappa, c.l);
  auto mz = c.z;
  for (auto& x : mz) x = -x;
  RC_ASSERT(h.control(mz) == -h.control(c.z));
  RC_ASSERT(close(h.value(mz), h.value(c.z), 1e-14));
}

// Hand-worked values.
TEST(HongLaw, OrderOneByHand) {
  // r = 1: v_1 = −l_1 ⌊z_1⌉^{1+κ}; V = |z_1|^{2+κ}/(2+κ).
  const double l[] = {2.0};
  const HongLaw h(1, -0.5, l);
  const double z[] = {4.0};
  EXPECT_DOUBLE_EQ(h.control(z), -2.0 * 2.0);  // −2 · 4^{1/2}
  EXPECT_DOUBLE_EQ(h.value(z), std::pow(4.0, 1.5) / 1.5);
  const HongLaw sliding(1, -1.0, l);  // κ = −1: the first-order sliding mode −l_1 sign(z_1)
  const double zn[] = {-0.01};
  EXPECT_EQ(sliding.control(zn), 2.0);
  EXPECT_DOUBLE_EQ(sliding.value(zn), 0.01);
}

TEST(HongLaw, OrderTwoByHand) {
  // r = 2, κ = −1/2: p = (1, 1/2), β_0 = 1/2, β_1 = 2, exponents q = (1, 0):
  // u = −l_2 sign(⌊z_2⌉² − ⌊v_1⌉²) with v_1 = −l_1 |z_1|^{1/2} sign z_1.
  const double l[] = {1.0, 3.0};
  const HongLaw h(2, -0.5, l);
  EXPECT_DOUBLE_EQ(h.beta(0), 0.5);
  EXPECT_DOUBLE_EQ(h.beta(1), 2.0);
  const double z[] = {4.0, -1.0};  // v_1 = −2, w_2 = 1 − 4 < 0  ⇒ ... sign(z_2 − v_1) = sign(1) > 0
  EXPECT_EQ(h.control(z), -3.0);
  // V = W_1 + W_2 = |z_1|^{3/2}/(3/2) + ∫_{v_1}^{z_2} (⌊s⌉² − ⌊v_1⌉²) ds
  //   = 8/1.5 + [(|−1|³ − |−2|³)/3 − (−4)(−1 + 2)] = 16/3 + (−7/3 + 4).
  EXPECT_NEAR(h.value(z), 16.0 / 3.0 - 7.0 / 3.0 + 4.0, 1e-12);
  // κ = 1/2: p = (1, 3/2), β_0 = 3/2, β_1 = 5/3 − 1 = 2/3, q_2 = 2/(3/2 · 2/3) = 2.
  const HongLaw hp(2, 0.5, l);
  const double z2[] = {1.0, 0.0};  // v_1 = −1, w_2 = 0 − (−1) = 1, u = −3
  EXPECT_DOUBLE_EQ(hp.control(z2), -3.0);
}

TEST(HongLaw, RejectsBadParameters) {
  const double l3[] = {1, 3, 10};
  EXPECT_THROW(HongLaw(3, 0.34, l3), std::invalid_argument);
  EXPECT_THROW(HongLaw(3, -0.34, l3), std::invalid_argument);
  EXPECT_THROW(HongLaw(2, 0.0, l3), std::invalid_argument);
  const double bad[] = {1, -3, 10};
  EXPECT_THROW(HongLaw(3, 0.0, bad), std::invalid_argument);
  EXPECT_THROW(HongModifiedLaw(3, 0.1, l3, 1.0), std::invalid_argument);
  EXPECT_THROW(HongModifiedLaw(3, -0.1, l3, 0.5), std::invalid_argument);
  EXPECT_NO_THROW(HongLaw(3, -1.0 / 3.0, l3));
}

// Every output finite for every finite input, zeros, 1e-300 and 1e300 included.
TEST(HongLaw, FiniteAtExtremeInputs) {
  const double vals[] = {0.0, 1e-300, -1e-300, 1e300, -1e300, 1.0, DBL_MAX, -DBL_MAX, 4.9e-324};
  const double l[] = {1, 3, 10, 20};
  for (double kappa : {-0.25, -0.1, 0.0, 0.1, 0.25}) {
    const HongLaw h(4, kappa, l);
    for (double a : vals)
      for (double b : vals)
        for (double c : vals)
          for (double d : {0.0, 1e300, -1e-300}) {
            const double z[] = {a, b, c, d};
            EXPECT_TRUE(std::isfinite(h.control(z))) << kappa << " " << a << " " << b << " " << c << " " << d;
            EXPECT_TRUE(std::isfinite(h.value(z))) << kappa << " " << a << " " << b << " " << c << " " << d;
            if (kappa <= 0) {
              const HongModifiedLaw hm(4, kappa, l, 1.5);
              EXPECT_TRUE(std::isfinite(hm.control(z)));
              EXPECT_TRUE(std::isfinite(hm.value(z)));
            }
          }
  }
}

// Far from 1 the law is evaluated through its homogeneity; it must still be exact there.
TEST(HongLaw, ExactAtExtremeScalesThroughHomogeneity) {
  const double l[] = {1, 3, 10};
  const HongLaw h(3, -0.25, l);
  const double z1[] = {0.3, -0.7, 1.1};
  for (double eps : {1e-80, 1e-40, 1e40, 1e80}) {
    double zd[3];
    dilate(h.weights(), eps, z1, zd);
    EXPECT_TRUE(close(h.control(zd), std::pow(eps, h.weights().control_degree()) * h.control(z1), 1e-9)) << eps;
    EXPECT_TRUE(close(h.value(zd), std::pow(eps, 2 - 0.25) * h.value(z1), 1e-9)) << eps;
  }
  const double zero[] = {0, 0, 0};
  EXPECT_EQ(h.control(zero), 0.0);
  EXPECT_EQ(h.value(zero), 0.0);
}

// Near z_i = v_{i−1} the closed form of W_i cancels; the series keeps V exact (V ≥ 0 and
// smooth in the distance to the surface: W ≈ (m/2)|v|^{m−1} (z − v)²).
TEST(HongLaw, LyapunovAccurateNearTheSlidingSurfaces) {
  const double l[] = {1, 3};
  const HongLaw h(2, -0.25, l);
  const double z1 = 0.81, v1 = -l[0] * std::pow(z1, 0.75), m = h.beta(1);
  const double W1 = std::pow(z1, 1.75) / 1.75;
  for (double d : {1e-2, 1e-3, 1e-4}) {
    const double z[] = {z1, v1 + d};
    const double W2 = 0.5 * m * std::pow(std::fabs(v1), m - 1) * d * d;
    EXPECT_NEAR((h.value(z) - W1) / W2, 1.0, 1e-2 + 10 * d) << d;
  }
}

// One pass for V and u (used by the switched laws) gives the same u as control() and the
// same V as value() computed alone: for c = 1, where stage 2 needs no power of z_1, and for
// another c; and for Hong's law, where that shortcut always applies.
RC_GTEST_PROP(HongModifiedLaw, FusedEvaluationMatches, ()) {
  const Case c = *hong_case(true);
  const double cc = *rc::gen::element(1.0, 1.3, 1.5, 2.0);  // 1, 1.5, 2 make exact exponents too
  const HongModifiedLaw h(c.r, c.kappa, c.l, cc);
  double u = 0.0;
  const double V = h.value_with_control(c.z, &u);
  RC_ASSERT(u == h.control(c.z));
  RC_ASSERT(V == h.value(c.z));
  double V_ref = 0;
  const double u_ref = reference::hm(c.z, c.kappa, c.l, cc, &V_ref);
  RC_ASSERT(close(V, V_ref, 1e-7, 1e-200));
  RC_ASSERT(close(u, u_ref, 1e-9, 1e-200));
}

RC_GTEST_PROP(HongLaw, FusedEvaluationMatches, ()) {
  const Case c = *hong_case();
  const HongLaw h(c.r, c.kappa, c.l);
  double u = 0.0;
  const double V = h.value_with_control(c.z, &u);
  RC_ASSERT(u == h.control(c.z));
  RC_ASSERT(V == h.value(c.z));
  RC_ASSERT(close(V, reference::hong_V(c.z, c.kappa, c.l), 1e-7, 1e-200));
}

// The size bound behind the switched laws' power-free "inside" test: V ≤ 2^b N^{deg V} with
// N = max_i |z_i|^{1/p_i} (NestedChain::log2_size_bound), for both laws.
RC_GTEST_PROP(NestedChain, LyapunovIsBoundedByTheHomogeneousSize, ()) {
  const Case c = *hong_case(true);
  const double cc = *uniform(1.0, 3.0);
  const HongLaw h(c.r, c.kappa, c.l);
  const HongModifiedLaw hm(c.r, c.kappa, c.l, cc);
  for (const NestedChain* n : {&h.chain(), &hm.chain()}) {
    double N = 0;
    for (int i = 1; i <= c.r; ++i)
      N = std::max(N, std::pow(std::fabs(c.z[static_cast<std::size_t>(i - 1)]), 1.0 / n->weights.p(i)));
    const double bound = std::exp2(n->log2_size_bound) * std::pow(N, n->degree_v);
    RC_ASSERT(n->lyapunov(c.z) <= bound);
  }
}

// Definition 6: Γ_{i,c}(ζ_ε z) = ε Γ_{i,c}(z), for every i ≤ r and c ≥ max p_j.
RC_GTEST_PROP(HomogeneousNorm, IsHomogeneousOfDegreeOne, ()) {
  const Case c = *hong_case(true);
  const Weights w(c.r, c.kappa);
  const double cc = *uniform(1.0, 4.0), eps = std::pow(10.0, *uniform(-2, 2));
  const int i = *rc::gen::inRange(1, c.r + 1);
  std::vector<double> zd(c.z.size());
  dilate(w, eps, c.z, zd);
  RC_ASSERT(close(homogeneous_norm(w, cc, zd, i), eps * homogeneous_norm(w, cc, c.z, i), 1e-10));
}

// ChainPower: coef·x^e with the special exponents taken exactly (sqrt and products) and the
// rest as exp2(log2 coef + e log2 x); both agree with std::pow to rounding, over a wide range.
RC_GTEST_PROP(ChainPower, EqualsCoefTimesPow, ()) {
  const double e = *rc::gen::element(0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0 / 6.0, 6.0 / 5.0, 0.6, 1.25);
  const double coef = *uniform(0.1, 30.0);
  const double x = std::pow(2.0, *uniform(-60.0, 60.0)) * *uniform(1.0, 2.0);
  const ChainPower p = ChainPower::of(e, coef, std::log2(coef));
  double lx = 0.0;
  bool have = false;
  const double got = p(x, lx, have);
  const double want = coef * std::pow(x, e);
  // general kind: the error of exp2 grows with |e log2 x| (≤ 60 here); exact kinds: a few ulp
  const double tol = p.kind == ChainPower::Kind::general ? 4e-14 : 4e-16;
  RC_ASSERT(close(got, want, tol));
  RC_ASSERT(p.special(x) == got || p.kind == ChainPower::Kind::general);
}

TEST(ChainPower, SnapsOnlyWithinRounding) {
  EXPECT_EQ(ChainPower::of(0.5 + 3e-16, 1.0, 0.0).kind, ChainPower::Kind::root2);
  EXPECT_EQ(ChainPower::of(0.5 + 3e-16, 1.0, 0.0).e, 0.5);
  EXPECT_EQ(ChainPower::of(1.0 - 2e-16, 1.0, 0.0).kind, ChainPower::Kind::linear);
  EXPECT_EQ(ChainPower::of(0.5 + 1e-12, 1.0, 0.0).kind, ChainPower::Kind::general);
  EXPECT_EQ(ChainPower::of(1.0 / 3.0, 1.0, 0.0).kind, ChainPower::Kind::general);
}

// The algebra the fast pass relies on: for the modified law q_{i−1} m_i = (p_i/c)(c/p_i) = 1,
// so every B_i (i ≥ 3) is linear in t_{i−1} = |w_{i−1}|, for every κ and c; and m_1 q_1 m_2 = 1
// makes B_2 linear in |z_1| for Hong's law and for the modified law at c = 1.
RC_GTEST_PROP(NestedChain, ExactExponentsTakeTheLinearKind, ()) {
  const Case c = *hong_case(true);
  RC_PRE(c.r >= 2);
  const double cc = *rc::gen::element(1.0, *uniform(1.0, 4.0));
  const HongModifiedLaw hm(c.r, c.kappa, c.l, cc);
  const HongLaw h(c.r, c.kappa, c.l);
  for (int i = 3; i <= c.r; ++i) RC_ASSERT(hm.chain().pow_b[static_cast<std::size_t>(i)].kind == ChainPower::Kind::linear);
  RC_ASSERT(h.chain().pow_b[2].kind == ChainPower::Kind::linear);
  if (cc == 1.0) RC_ASSERT(hm.chain().pow_b[2].kind == ChainPower::Kind::linear);
}

// Near a sliding surface (z_2 = v_1 (1 + x), |x| < 0.1) W_2 = |v_1|^{n} g(x) with
// g(x) = ((1+x)^n − 1 − n x)/n, n = m_2 + 1, is taken from its series (a fixed Estrin
// polynomial or the adaptive loop): it matches g summed to 80 terms in long double.
RC_GTEST_PROP(HongLaw, LyapunovSeriesNearTheSlidingSurfaceIsExact, ()) {
  const double kappa = *uniform(-0.5, 0.5);
  const double x = *uniform(-0.0999, 0.0999);
  RC_PRE(x != 0.0);
  const double l[] = {16.0, 3.0};  // a power of two: v_1 = −16 exactly, W_2 dominates V
  const HongLaw h(2, kappa, l);
  const double m1 = h.beta(0), m2 = h.beta(1), n = m2 + 1.0;
  const double v1 = -l[0];  // z_1 = 1
  const double z[] = {1.0, v1 * (1.0 + x)};
  const long double xe = (static_cast<long double>(z[1]) - v1) / v1;  // the x that z_2 represents
  long double g = 0.0L, c = (n - 1.0L) / 2.0L, xp = xe * xe;
  for (int k = 2; k < 80; ++k) {
    g += c * xp;
    c *= (n - k) / (k + 1.0L);
    xp *= xe;
  }
  const long double W2 = std::pow(static_cast<long double>(l[0]), static_cast<long double>(n)) * g;
  const long double W1 = 1.0L / (m1 + 1.0L);
  // to a few ulp of V (a wrong coefficient or a truncated tail would be off by ~|x| W_2)
  RC_ASSERT(close(h.value(z), static_cast<double>(W1 + W2), 4e-15));
}
