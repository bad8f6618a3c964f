// The robust extension (Theorem 4), the switched laws of Section 4 and time rescaling.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "hosm/analysis.hpp"
#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "hosm/rescale.hpp"
#include "hosm/robust.hpp"
#include "hosm/sig.hpp"
#include "hosm/switched.hpp"
#include "controller/test_laws_support.hpp"

using namespace hosm;
using hosm::testing::uniform;

RC_GTEST_PROP(RobustLaw, IsTheorem4Formula, ()) {
  const auto l = *hosm::testing::gains(3);
  const auto z = *hosm::testing::state(3);
  const double P = *uniform(1, 3), Q = *uniform(1, 3);
  const PlantBounds b{*uniform(0.5, 2), 5.0, *uniform(0, 2)};
  auto h = std::make_shared<HongLaw>(3, -0.2, l);
  const RobustLaw u(h, b, P, Q);
  const double w = h->control(z);
  RC_ASSERT(hosm::testing::close(u.control(z), P * (w + Q * b.phibar * sign0(w)) / b.gamma_m, 1e-14));
}

TEST(RobustLaw, RejectsBadBounds) {
  const double l[] = {1, 2};
  auto h = std::make_shared<HongLaw>(2, 0.0, l);
  EXPECT_THROW(RobustLaw(h, {0.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(RobustLaw(h, {2.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(RobustLaw(h, {1.0, 1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(RobustLaw(h, {1.0, 1.0, 1.0}, 0.5), std::invalid_argument);
}

// §4.1: the bounded law with minimum discontinuity. |u| ≤ (l_r + φ̄)/γ_m everywhere and
// |u| → φ̄/γ_m = M_min as z → 0 (the inner ω̄_k vanishes at the origin).
TEST(SwitchedLaw, BoundedLawHasMinimumDiscontinuity) {
  const double l[] = {1, 3, 10};
  const PlantBounds b{2.0, 4.0, 1.0};
  auto outer = std::make_shared<HongModifiedLaw>(3, -1.0 / 3, l, 1.0);
  auto inner = std::make_shared<HongModifiedLaw>(3, -0.25, l, 1.0);
  const double A = level_A({*inner, *inner, inner->weights(), inner->decay_exponent()}, l[2]);
  auto sw = std::make_shared<SwitchedLaw>(outer, inner, inner, A, "bounded");
  const RobustLaw u(sw, b);
  for (double scale : {1e6, 1e2, 1.0, 1e-2, 1e-6, 1e-16, 1e-24}) {
    for (auto dir : {std::vector<double>{1, 0, 0}, {0.3, -1, 0.2}, {-0.5, 0.5, 1}}) {
      std::vector<double> z(3);
      dilate(inner->weights(), scale, dir, z);
      EXPECT_LE(std::fabs(u.control(z)), (l[2] + b.phibar) / b.gamma_m * (1 + 1e-12));
      if (scale >= 1e2) EXPECT_EQ(sw->active_branch(z), 0);
      if (scale <= 1e-6) EXPECT_EQ(sw->active_branch(z), 1);
      if (scale <= 1e-16) {  // |ω̄_k| ~ scale^{1+3k} = scale^{1/4}
        EXPECT_NEAR(std::fabs(u.control(z)), b.phibar / b.gamma_m, 1e-2);
      }
    }
  }
}

TEST(SwitchedLaw, PicksTheInnerLawInsideTheLevel) {
  const double l[] = {1, 3};
  auto far = std::make_shared<HongLaw>(2, 0.5, l);
  auto near = std::make_shared<HongLaw>(2, -0.25, l);
  const SwitchedLaw sw(far, near, near, 1.0);
  const double in[] = {0.01, 0.0}, out[] = {10.0, 0.0};
  EXPECT_EQ(sw.control(in), near->control(in));
  EXPECT_EQ(sw.control(out), far->control(out));
  EXPECT_THROW(SwitchedLaw(far, near, near, -1.0), std::invalid_argument);
}

// Remark closing §4: with ω̄(z) = τ^r ω(z_1, z_2/τ, ...), z_i(t) = τ^{i−1} y_i(τ t) where y
// solves the original closed loop, so everything happens τ times faster.
TEST(TimeRescaledLaw, AcceleratesTheClosedLoopByTau) {
  const double l[] = {1, 3, 10};
  auto base = std::make_shared<HongLaw>(3, -0.1, l);
  const double tau = 2.5;
  const TimeRescaledLaw fast(base, tau);
  auto simulate = [](const Law& law, std::vector<double> z, double T, int n) {
    const double dt = T / n;
    for (int k = 0; k < n; ++k) {
      auto f = [&](const std::vector<double>& s) { return std::vector<double>{s[1], s[2], law.control(s)}; };
      auto k1 = f(z);
      std::vector<double> t(3);
      for (int i = 0; i < 3; ++i) t[i] = z[i] + dt / 2 * k1[i];
      auto k2 = f(t);
      for (int i = 0; i < 3; ++i) t[i] = z[i] + dt / 2 * k2[i];
      auto k3 = f(t);
      for (int i = 0; i < 3; ++i) t[i] = z[i] + dt * k3[i];
      auto k4 = f(t);
      for (int i = 0; i < 3; ++i) z[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    return z;
  };
  const std::vector<double> y0{1.0, -0.5, 0.2};
  const auto y = simulate(*base, y0, 2.0, 20000);
  const auto z = simulate(fast, {y0[0], tau * y0[1], tau * tau * y0[2]}, 2.0 / tau, 20000);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(z[static_cast<std::size_t>(i)], std::pow(tau, i) * y[static_cast<std::size_t>(i)], 1e-6);
}

// The fast path (V and the inner control from one pass, stopping once V exceeds the level, or
// deciding from an upper bound of V without the powers W_i^{δ_i} when that bound is already
// below the level) picks the same branch and value as evaluating V and both laws separately.
RC_GTEST_PROP(SwitchedLaw, FastPathEqualsTheDefinition, ()) {
  const int r = *rc::gen::inRange(1, 7);
  const auto l = *hosm::testing::gains(r);
  auto z = *hosm::testing::state(r, -3, 3);
  const double level = std::pow(10.0, *uniform(-3, 3));
  const double c = *rc::gen::element(1.0, 1.5);
  auto far = std::make_shared<HongLaw>(r, 0.5 / r, l);
  auto near = std::make_shared<HongModifiedLaw>(r, -0.5 / r, l, c);
  const SwitchedLaw sw(far, near, near, level);
  const bool inside = near->value(z) <= level;
  const double expect = inside ? near->control(z) : far->control(z);
  RC_ASSERT(sw.control(z) == expect);
  RC_ASSERT(sw.active_branch(z) == (inside ? 1 : 0));
  RC_ASSERT(sw.evaluate(z).u == expect);
  RC_ASSERT(sw.evaluate(z).V == near->value(z));
}
