// The joint gain optimiser (app/tuning/joint_tune.hpp): its κ = 0 start is the least l_r of the
// exact linear design, its r = 3 result is certified (sampled, and proved by the interval check)
// with less peak |ω| than the induction's, it says how far the continuation got when it cannot
// reach the target, it is deterministic, and it rejects unusable options.
#include <gtest/gtest.h>

#include <stdexcept>

#include "hosm/analysis.hpp"
#include "hosm/hong.hpp"
#include "hosm/rigorous.hpp"
#include "tuning/joint_tune.hpp"

using namespace hosm;
using namespace hosm::app;

namespace {

// A small budget: the properties below do not need the table's accuracy.
JointTuneOptions fast_options(NestedKind kind, double kappa) {
  JointTuneOptions o;
  o.kind = kind;
  o.kappas = {kappa};
  o.kappa_steps = 2;
  o.max_evaluations = 15;
  o.search = {800, 2, 40, 100};
  o.recheck = {4000, 4, 150, 800};
  return o;
}

double peak_of(const NestedLaw& law) {
  return max_abs_control_on_level({law, law, law.weights(), law.decay_exponent()}, {4000, 4, 150, 800});
}

}  // namespace

// Property: the κ = 0 design meets the margin exactly (C is an eigenvalue there) and its l_r is
// the least that does for its l_2..l_{r−1}: 2 % less fails.
TEST(JointTune, LinearStartIsTheLeastLrMeetingTheMarginAtKappaZero) {
  for (int r : {2, 3, 4, 5}) {
    const std::vector<double> l = linear_start(r, 1.0, 0.2, 1e12);
    ASSERT_EQ(l.size(), static_cast<std::size_t>(r));
    EXPECT_EQ(l[0], 1.0);
    EXPECT_GE(linear_decay_constant(l), 0.2) << r;
    std::vector<double> less = l;
    less.back() *= 0.98;
    EXPECT_LT(linear_decay_constant(less), 0.2) << r;
  }
}

// Property: start_decay sets the C of the κ = 0 design (above the margin: room for the first
// κ steps) and costs a larger l_r than the margin alone; the default (0) is the margin.
TEST(JointTune, StartDecaySetsTheCOfTheKappaZeroDesign) {
  JointTuneOptions o = fast_options(NestedKind::hong, 0.0);
  const JointTuneResult plain = joint_tune(4, o);
  o.start_decay = 0.3;
  const JointTuneResult raised = joint_tune(4, o);
  ASSERT_FALSE(plain.path.empty());
  ASSERT_FALSE(raised.path.empty());
  EXPECT_GE(plain.path.front().C, 0.2);
  EXPECT_LT(plain.path.front().C, 0.25);
  EXPECT_GE(raised.path.front().C, 0.3);
  EXPECT_GT(raised.path.front().gains.back(), plain.path.front().gains.back());
}

// Property: at r = 3, κ = −1/4, the modified law, the result passes the sampled check with the
// margin and the dense re-check, the interval check proves V̇ < 0 for it, and its peak |ω| on
// {V = 1} and its l_3 are below the induction's (the same yardstick for both).
TEST(JointTune, CertifiedAtOrderThreeWithLessPeakControlThanTheInduction) {
  const JointTuneOptions o = fast_options(NestedKind::modified, -0.25);
  const JointTuneResult joint = joint_tune(3, o);
  ASSERT_TRUE(joint.ok) << joint.message;
  ASSERT_EQ(joint.gains.size(), 3u);
  EXPECT_EQ(joint.gains[0], 1.0);  // l_1 fixed
  EXPECT_EQ(joint.kappa_reached, -0.25);
  EXPECT_GE(joint.C[0], o.min_decay);
  EXPECT_GT(joint.C_recheck[0], 0.0);
  EXPECT_GT(joint.samples, 0);
  EXPECT_GE(joint.path.size(), 3u);  // κ = 0 and two steps
  EXPECT_NE(joint.claim.find("sampled, not proved"), std::string::npos);
  const HongModifiedLaw lj(3, -0.25, joint.gains, 1.0);
  const ProofReport p = prove_decay(exact_law(lj));
  EXPECT_EQ(p.verdict, ProofVerdict::proved) << p.message;

  TuneOptions t;
  t.kind = NestedKind::modified;
  t.kappas = {-0.25};
  const TuneResult induction = tune_gains(3, t);
  ASSERT_TRUE(induction.ok) << induction.message;
  const HongModifiedLaw li(3, -0.25, induction.gains, 1.0);
  EXPECT_LT(peak_of(lj), peak_of(li)) << "joint l_3 = " << joint.gains[2] << ", induction l_3 = " << induction.gains[2];
  EXPECT_LT(joint.gains[2], induction.gains[2]);
}

// Property: when no gains up to gain_max meet the margin at some κ, the run stops there and says
// so, with the gains of the last κ it reached (which meet the margin there).
TEST(JointTune, ReportsTheKappaReachedWhenItCannotContinue) {
  JointTuneOptions o = fast_options(NestedKind::modified, -0.2);
  o.gain_max = 30.0;  // l_4 must reach about 1900 at κ = −1/5
  o.kappa_steps = 4;
  const JointTuneResult res = joint_tune(4, o);
  EXPECT_FALSE(res.ok);
  EXPECT_GT(res.kappa_reached, -0.2);
  EXPECT_LT(res.kappa_reached, 0.0);
  EXPECT_NE(res.message.find("stopped at kappa"), std::string::npos) << res.message;
  ASSERT_EQ(res.gains.size(), 4u);
  EXPECT_LE(res.gains.back(), 30.0);
  EXPECT_GE(res.path.back().C, o.min_decay);
}

// Property: the same options give the same gains (fixed Halton points, deterministic optimiser).
TEST(JointTune, IsDeterministic) {
  JointTuneOptions o = fast_options(NestedKind::hong, -1.0 / 3);
  const JointTuneResult a = joint_tune(2, o), b = joint_tune(2, o);
  ASSERT_TRUE(a.ok) << a.message;
  EXPECT_EQ(a.gains, b.gains);
  EXPECT_EQ(a.samples, b.samples);
}

// Property: unusable options are rejected naming the option.
TEST(JointTune, RejectsUnusableOptions) {
  auto throws_naming = [](JointTuneOptions o, int r, const std::string& name) {
    try {
      (void)joint_tune(r, o);
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  JointTuneOptions o = fast_options(NestedKind::hong, -0.25);
  o.kappas = {};
  throws_naming(o, 3, "kappas");
  o.kappas = {0.2};
  throws_naming(o, 3, "kappa");
  o = fast_options(NestedKind::modified, -0.25);
  o.c = 2.0;
  throws_naming(o, 3, "c");
  o = fast_options(NestedKind::hong, -0.25);
  o.gain_max = 1e-3;
  throws_naming(o, 3, "gain_max");
  o = fast_options(NestedKind::hong, -0.25);
  o.min_decay = 0.0;
  throws_naming(o, 3, "min_decay");
  o = fast_options(NestedKind::hong, -0.25);
  o.start_decay = -1.0;
  throws_naming(o, 3, "start_decay");
}

// Property: the stage-weighted induction certifies the modified law at r = 4, κ = −1/5 with an
// l_4 far below the joint method's (2656 in the README table) and the induction's (1.9e5): the
// dense re-check with V_a passes, an independent check with other sample counts agrees, and
// every order met the margin on the way.
TEST(WeightedTune, CertifiesOrderFourWithASmallLastGain) {
  WeightedTuneOptions o;
  o.kind = NestedKind::modified;
  o.kappa = -0.2;
  o.search = {1500, 2, 60, 200};  // a smaller budget than the defaults: enough at r = 4
  o.max_weight_decades = 12;
  const WeightedTuneResult w = weighted_tune(4, o);
  ASSERT_TRUE(w.ok) << w.message;
  ASSERT_EQ(w.gains.size(), 4u);
  ASSERT_EQ(w.stage_weights.size(), 4u);
  EXPECT_LT(w.gains.back(), 1000.0);
  EXPECT_GE(w.C_search, o.min_decay);
  for (const WeightedStage& s : w.stages) EXPECT_GE(s.C, o.min_decay) << "order " << s.order;
  const HongModifiedLaw law(4, -0.2, w.gains, 1.0);
  const StageWeightedLyapunov V(law, w.stage_weights);
  const DecayReport d = check_decay({law, V, law.weights(), law.decay_exponent()}, {30000, 10, 400, 6000});
  EXPECT_TRUE(d.decreasing) << d.claim;
  EXPECT_GT(d.C, 0.0);
}

TEST(WeightedTune, RejectsUnusableOptions) {
  WeightedTuneOptions o;
  o.kappa = 0.0;
  EXPECT_THROW((void)weighted_tune(3, o), std::invalid_argument);  // κ < 0 needed
  o.kappa = -0.25;
  EXPECT_THROW((void)weighted_tune(1, o), std::invalid_argument);  // r ≥ 2
  o.min_decay = 0.0;
  EXPECT_THROW((void)weighted_tune(3, o), std::invalid_argument);
  o.min_decay = 0.05;
  o.kind = NestedKind::modified;
  o.kappa = 0.1;
  EXPECT_THROW((void)weighted_tune(3, o), std::invalid_argument);
}

// Property: the joint method from a given start (the weighted method's certified gains and its
// stage weights, what `hosm tune` does at r >= 5) keeps the certificate with V_a and does not
// raise the peak |ω| on the paper's {V = 1} above the start's.
TEST(JointTune, FromTheWeightedStartKeepsTheCertificateAndLowersThePeak) {
  WeightedTuneOptions wo;
  wo.kind = NestedKind::modified;
  wo.kappa = -0.2;
  wo.search = {1500, 2, 60, 200};
  wo.max_weight_decades = 12;
  const WeightedTuneResult w = weighted_tune(4, wo);
  ASSERT_TRUE(w.ok) << w.message;
  JointTuneOptions o = fast_options(NestedKind::modified, -0.2);
  o.min_decay = 0.05;
  o.start_gains = w.gains;
  o.stage_weights = w.stage_weights;
  const JointTuneResult j = joint_tune(4, o);
  ASSERT_TRUE(j.ok) << j.message;
  EXPECT_EQ(j.kappa_reached, -0.2);
  const HongModifiedLaw start(4, -0.2, w.gains, 1.0), tuned(4, -0.2, j.gains, 1.0);
  EXPECT_LE(peak_of(tuned), peak_of(start) * 1.01);
  const StageWeightedLyapunov V(tuned, w.stage_weights);
  const DecayReport d = check_decay({tuned, V, tuned.weights(), tuned.decay_exponent()}, {30000, 10, 400, 6000});
  EXPECT_TRUE(d.decreasing) << d.claim;
  // A given start needs one kappa; weights need a given start.
  o.kappas = {-0.2, -0.25};
  EXPECT_THROW((void)joint_tune(4, o), std::invalid_argument);
  o.kappas = {-0.2};
  o.start_gains.clear();
  EXPECT_THROW((void)joint_tune(4, o), std::invalid_argument);
}
