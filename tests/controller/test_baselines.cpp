// Baselines: linear feedback and its quadratic Lyapunov function, Levant's arbitrary-order
// controller, and the equivalence with Hong's κ = −1/r law that Section 4.1 claims for r ≤ 2.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cfloat>
#include <cmath>

#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "hosm/robust.hpp"
#include "hosm/sig.hpp"
#include "controller/test_laws_support.hpp"

using namespace hosm;
using hosm::testing::uniform;

TEST(LinearFeedback, FromNestedGains) {
  const double l[] = {1, 3, 10};
  const auto lin = LinearFeedback::from_nested(l);
  EXPECT_DOUBLE_EQ(lin.k(1), 30.0);
  EXPECT_DOUBLE_EQ(lin.k(2), 30.0);
  EXPECT_DOUBLE_EQ(lin.k(3), 10.0);
  EXPECT_TRUE(lin.hurwitz());
}

TEST(LinearFeedback, RepeatedPole) {
  const auto pd = LinearFeedback::repeated_pole(2, 3.0);  // (s+3)² = s² + 6s + 9
  EXPECT_DOUBLE_EQ(pd.k(1), 9.0);
  EXPECT_DOUBLE_EQ(pd.k(2), 6.0);
  const double bad[] = {-1.0, 1.0};
  EXPECT_FALSE(LinearFeedback(bad).hurwitz());
  EXPECT_THROW(QuadraticLyapunov(LinearFeedback(bad)), std::invalid_argument);
}

// V = zᵀPz with AᵀP + PA = −I: along the closed loop V̇ = −|z|².
RC_GTEST_PROP(QuadraticLyapunov, SolvesTheLyapunovEquation, ()) {
  const int r = *rc::gen::inRange(1, 6);
  const double lambda = *uniform(0.5, 4.0);
  const auto lin = LinearFeedback::repeated_pole(r, lambda);
  const QuadraticLyapunov V(lin);
  const auto z = *hosm::testing::state(r, -1, 1);
  std::vector<double> g(static_cast<std::size_t>(r));
  V.gradient(z, g);
  double vdot = 0, n2 = 0;
  for (int j = 0; j + 1 < r; ++j) vdot += g[static_cast<std::size_t>(j)] * z[static_cast<std::size_t>(j + 1)];
  vdot += g.back() * lin.control(z);
  for (double x : z) n2 += x * x;
  RC_ASSERT(std::fabs(vdot + n2) <= 1e-6 * n2);
}

TEST(LevantLaw, PublishedExamples) {
  // r = 3: u = −α sign(s̈ + 2(|ṡ|³ + |s|²)^{1/6} sign(ṡ + |s|^{2/3} sign s)).
  const auto l3 = LevantLaw::published(3, 5.0);
  for (auto z : {std::vector<double>{1, 0, 0}, {-0.3, 2.0, -1.5}, {0.2, -0.1, 0.05}}) {
    const double inner = z[1] + std::cbrt(std::fabs(z[0]) * std::fabs(z[0])) * (z[0] > 0 ? 1 : -1);
    const double N2 = std::pow(std::pow(std::fabs(z[1]), 3) + z[0] * z[0], 1.0 / 6);
    const double expect = -5.0 * sign0(z[2] + 2 * N2 * sign0(inner));
    EXPECT_EQ(l3.control(z), expect);
  }
  // r = 4: β = (0.5, 1, 3).
  EXPECT_EQ(LevantLaw::published_betas(4), (std::vector<double>{0.5, 1.0, 3.0}));
  EXPECT_THROW(LevantLaw::published(5, 1.0), std::invalid_argument);
}

TEST(LevantLaw, FiniteAtExtremeInputs) {
  const auto l4 = LevantLaw::published(4, 2.0);
  for (double a : {0.0, 1e-300, -1e300, DBL_MAX})
    for (double b : {0.0, -1e-300, 1e300})
      for (double c : {0.0, 1e300, -1e-300}) {
        const double z[] = {a, b, c, -a};
        EXPECT_TRUE(std::isfinite(l4.control(z)));
      }
}

// Section 4.1: with κ = −1/r the robust law is (l_r + φ̄)/γ_m sign(ω(z)), identical to
// Levant's for r = 1 (u = −α sign z_1) and r = 2 (u = −α sign(z_2 + β_1 ⌊z_1⌉^{1/2})) with
// β_1 = l_1, α = (l_r + φ̄)/γ_m.
RC_GTEST_PROP(LevantEquivalence, HoldsForOrdersOneAndTwo, ()) {
  const int r = *rc::gen::inRange(1, 3);
  const auto l = *hosm::testing::gains(r);
  const auto z = *hosm::testing::state(r, -4, 4);
  const PlantBounds b{2.0, 4.0, 1.0};
  const auto hong = std::make_shared<HongLaw>(r, -1.0 / r, l);
  const auto hm = std::make_shared<HongModifiedLaw>(r, -1.0 / r, l, 1.7);
  const RobustLaw uh(hong, b), um(hm, b);
  std::vector<double> g(l.begin(), l.end() - 1);
  g.push_back((l.back() + b.phibar) / b.gamma_m);
  const LevantLaw lev(r, g);
  RC_ASSERT(uh.control(z) == lev.control(z));
  RC_ASSERT(um.control(z) == lev.control(z));
}

// For r = 3 the paper says the equivalence stops; we find it does: Hong's κ = −1/3 switching
// surface z_3 = −l_2 ⌊⌊z_2⌉^{3/2} + l_1^{3/2} z_1⌉^{1/3} differs from Levant's
// z_3 = −β_2 (|z_2|³ + z_1²)^{1/6} sign(z_2 + β_1 ⌊z_1⌉^{2/3}) for any gains.
TEST(LevantEquivalence, FailsForOrderThree) {
  const double l[] = {1, 2, 10};
  const auto hong = std::make_shared<HongLaw>(3, -1.0 / 3, l);
  const RobustLaw u(hong, {2.0, 4.0, 1.0});
  const double g[] = {1, 2, 5.5};
  const LevantLaw lev(3, g);
  int differ = 0, n = 0;
  for (double a = -1; a <= 1; a += 0.1)
    for (double b = -1; b <= 1; b += 0.1)
      for (double c = -3; c <= 3; c += 0.25, ++n) {
        const double z[] = {a, b, c};
        differ += u.control(z) != lev.control(z);
      }
  EXPECT_GT(differ, n / 100);  // a few percent of the box lies between the two surfaces
  EXPECT_LT(differ, n / 2);
}
