// The stage-weighted Lyapunov function V_a = Σ a_i W_i^{δ_i} of the nested laws
// (StageWeightedLyapunov, hong.hpp): with unit weights it is the paper's V, it is linear in the
// weights and homogeneous of the paper's degree, its gradient is its derivative, the interval
// enclosures of rigorous.hpp contain its values, and the interval check proves a weighted r = 3
// certificate that `hosm tune --method weighted` found, with a larger C than the paper's V allows.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "controller/test_laws_support.hpp"
#include "hosm/analysis.hpp"
#include "hosm/hong.hpp"
#include "hosm/rigorous.hpp"

using namespace hosm;
using hosm::testing::close;
using hosm::testing::uniform;

namespace {

std::unique_ptr<NestedLaw> make_law(bool hong, int r, double kappa, const std::vector<double>& l) {
  if (hong) return std::make_unique<HongLaw>(r, kappa, l);
  return std::make_unique<HongModifiedLaw>(r, kappa, l, 1.0);
}

rc::Gen<double> kappa_gen(int r) { return rc::gen::element(-1.0 / r, -1.0 / (r + 1), -0.1, 0.0); }

rc::Gen<std::vector<double>> weights_gen(int r) {
  return rc::gen::container<std::vector<double>>(static_cast<std::size_t>(r), rc::gen::map(uniform(-6.0, 3.0), [](double e) {
                                                   return std::pow(10.0, e);
                                                 }));
}

std::vector<double> state_gen(int r) {
  std::vector<double> z(static_cast<std::size_t>(r));
  for (auto& x : z) x = *uniform(-2.0, 2.0);
  return z;
}

}  // namespace

// Property: every a_i = 1 gives the paper's V and its gradient.
RC_GTEST_PROP(StageWeights, UnitWeightsAreThePapersV, ()) {
  const int r = *rc::gen::inRange(2, 7);
  const bool hong = *rc::gen::arbitrary<bool>();
  const auto law = make_law(hong, r, *kappa_gen(r), *hosm::testing::gains(r));
  const std::vector<double> ones(static_cast<std::size_t>(r), 1.0);
  const StageWeightedLyapunov V(*law, ones);
  const auto z = state_gen(r);
  RC_ASSERT(close(V.value(z), law->value(z), 1e-11, 1e-300));
  std::vector<double> g(z.size()), h(z.size());
  V.gradient(z, g);
  law->gradient(z, h);
  for (std::size_t j = 0; j < z.size(); ++j) RC_ASSERT(g[j] == h[j]);
}

// Property: V_a is linear in a (V_{a+b} = V_a + V_b) and homogeneous of the paper's degree
// (V_a(ζ_ε z) = ε^{deg V} V_a(z)), so it is a homogeneous Lyapunov candidate like V.
RC_GTEST_PROP(StageWeights, LinearInTheWeightsAndHomogeneous, ()) {
  const int r = *rc::gen::inRange(2, 7);
  const bool hong = *rc::gen::arbitrary<bool>();
  const auto law = make_law(hong, r, *kappa_gen(r), *hosm::testing::gains(r));
  const auto a = *weights_gen(r), b = *weights_gen(r);
  std::vector<double> ab(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) ab[i] = a[i] + b[i];
  const StageWeightedLyapunov Va(*law, a), Vb(*law, b), Vab(*law, ab);
  const auto z = state_gen(r);
  RC_ASSERT(close(Vab.value(z), Va.value(z) + Vb.value(z), 1e-11, 1e-300));
  const double eps = *uniform(0.05, 20.0);
  std::vector<double> y(z.size());
  for (int i = 1; i <= r; ++i) y[static_cast<std::size_t>(i - 1)] = std::pow(eps, law->weights().p(i)) * z[static_cast<std::size_t>(i - 1)];
  RC_ASSERT(close(Va.value(y), std::pow(eps, law->degree()) * Va.value(z), 1e-9, 1e-300));
}

// Property: the gradient is the derivative of the value (central differences, away from the
// surfaces where V is only C¹).
RC_GTEST_PROP(StageWeights, GradientIsTheDerivative, ()) {
  const int r = *rc::gen::inRange(2, 6);
  const bool hong = *rc::gen::arbitrary<bool>();
  const auto law = make_law(hong, r, *kappa_gen(r), *hosm::testing::gains(r));
  const StageWeightedLyapunov V(*law, *weights_gen(r));
  const auto z = state_gen(r);
  std::vector<double> g(z.size());
  V.gradient(z, g);
  for (std::size_t j = 0; j < z.size(); ++j) {
    const double h = 1e-6 * (1.0 + std::fabs(z[j]));
    auto at = [&](double dz) {
      auto y = z;
      y[j] += dz;
      return V.value(y);
    };
    const double fd = (at(h) - at(-h)) / (2.0 * h);
    const double scale = std::fabs(g[j]) + std::fabs(V.value(z)) + 1e-12;
    RC_ASSERT(std::fabs(fd - g[j]) <= 1e-4 * scale);
  }
}

// Property: the interval enclosures with stage weights contain the sampled V_a and V̇_a.
RC_GTEST_PROP(StageWeights, IntervalEnclosuresContainTheWeightedValues, ()) {
  const int r = *rc::gen::inRange(2, 5);
  const bool hong = *rc::gen::arbitrary<bool>();
  const double kappa = *rc::gen::element(-1.0 / r, -1.0 / (r + 1), -0.25, -0.2, 0.0);
  const auto law = make_law(hong, r, kappa, *hosm::testing::gains(r));
  const auto a = *weights_gen(r);
  const StageWeightedLyapunov V(*law, a);
  ExactNestedLaw ex = hong ? exact_law(static_cast<const HongLaw&>(*law)) : exact_law(static_cast<const HongModifiedLaw&>(*law));
  ex.stage_weights = a;
  const IntervalChain chain(ex);
  const auto z = state_gen(r);
  const double h = *rc::gen::element(0.0, 1e-3);
  std::vector<Interval> box(z.size());
  for (std::size_t j = 0; j < z.size(); ++j) box[j] = Interval(z[j] - h, z[j] + h);
  const auto e = chain.enclose(box);
  const double vd = vdot_pure(*law, V, z), v = V.value(z);
  RC_ASSERT(e.vdot.lo - 1e-9 * (1.0 + std::fabs(vd)) <= vd && vd <= e.vdot.hi + 1e-9 * (1.0 + std::fabs(vd)));
  RC_ASSERT(e.V.lo - 1e-11 * (1.0 + v) <= v && v <= e.V.hi + 1e-11 * (1.0 + v));
}

TEST(StageWeights, RejectsWrongWeights) {
  const HongLaw law(3, -0.25, std::vector<double>{1, 2, 10});
  EXPECT_THROW(StageWeightedLyapunov(law, std::vector<double>{1, 1}), std::invalid_argument);
  EXPECT_THROW(StageWeightedLyapunov(law, std::vector<double>{1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(StageWeightedLyapunov(law, std::vector<double>{1, NAN, 1}), std::invalid_argument);
  ExactNestedLaw ex = exact_law(law);
  ex.stage_weights = {1, -1, 1};
  EXPECT_THROW(IntervalChain{ex}, std::invalid_argument);
}

// The modified law at r = 3, κ = −1/4 with the gains and weights `hosm tune --method weighted
// --law hm --r 3 --kappa=-1/4` returns: the interval check proves V̇_a < 0 on the whole level
// set, and its lower bound of C is below the sampled C (which is an upper estimate).
TEST(StageWeights, IntervalCheckProvesAWeightedCertificate) {
  const std::vector<double> gains = {1.0,1.1691184461695043,9.607076861806503}, weights = {1.0,13.499614544972474,5.52215093246171};
  const HongModifiedLaw law(3, -0.25, gains, 1.0);
  ExactNestedLaw ex = exact_law(law);
  ex.stage_weights = weights;
  const ProofReport p = prove_decay(ex);
  EXPECT_EQ(p.verdict, ProofVerdict::proved) << p.message;
  EXPECT_GT(p.C_lower, 0.3);
  const StageWeightedLyapunov V(law, weights);
  const DecayReport d = check_decay({law, V, law.weights(), law.decay_exponent()});
  EXPECT_TRUE(d.decreasing);
  EXPECT_LE(p.C_lower, d.C * (1.0 + 1e-9));
  // The same law with the paper's V: a rigorous upper bound of its C lies below the weighted
  // V's rigorous lower bound (measured: C ≤ 0.066 against C ≥ 0.38).
  const ProofReport plain = prove_decay(exact_law(law));
  EXPECT_LT(plain.C_upper, p.C_lower);
}
