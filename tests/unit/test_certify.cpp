// Certified gains: the measured settling time of the perturbed chain never exceeds the bound
// of the Lyapunov analysis, and laws whose assumptions fail are reported as not certified.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/certificate.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulate.hpp"

using namespace hosm;
using namespace hosm::app;

namespace {

std::string scenario(const std::string& name) { return std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/" + name; }

}  // namespace

TEST(Certify, MeasuredSettlingNeverExceedsTheCertifiedBound) {
  for (const char* file : {"certified-hong-k-0.25.yaml", "certified-hm-k-0.25.yaml"}) {
    const Scenario sc = load_scenario(scenario(file));
    const BuiltEntry law = build_entry(sc.laws[0]);
    RunRequest req;
    req.record = false;
    ChainRunSetup setup = chain_setup(sc, law, req);
    const Certificate cert = certify_law(law.specs[0], sc.chain.z0);
    ASSERT_TRUE(cert.certified) << file << ": " << cert.reason;
    for (const std::vector<double>& z0 : {sc.chain.z0, {0.02, -0.1, 0.3}, {-5.0, 2.0, 1.0}}) {
      const double bound = cert.bound_at(z0);
      setup.duration = bound + 1.0;
      setup.z0 = z0;
      const RunRecord res = simulate_chain(setup);
      const auto ts = res.channels[0].stats.settling_time();
      ASSERT_TRUE(ts.has_value()) << file;
      EXPECT_LE(*ts, bound) << file << " from " << z0[0] << "," << z0[1] << "," << z0[2];
      EXPECT_GT(*ts, 0.05 * bound) << "a bound 20x too loose would be suspicious";
    }
  }
}

TEST(Certify, ThePapersGainsAndTheFarFixedTimeLawAreNotCertified) {
  const Scenario paper = load_scenario(scenario("paper-hong-k-0.25.yaml"));
  const Certificate c1 = certify_law(paper.laws[0].channels[0], paper.chain.z0, {4000, 4, 200});
  EXPECT_FALSE(c1.certified);
  // r = 3: the interval check runs and gives the rigorous reason (a point where V̇ ≥ 0).
  EXPECT_NE(c1.reason.find("the interval check refutes dV/dt < 0"), std::string::npos) << c1.reason;
  const Scenario ft = load_scenario(scenario("certified-fixed-time.yaml"));
  const Certificate c2 = certify_law(ft.laws[0].channels[0], ft.chain.z0, {4000, 4, 200});
  EXPECT_FALSE(c2.certified);
  EXPECT_NE(c2.reason.find("not C1"), std::string::npos) << c2.reason;
  LawSpec pd;
  pd.kind = LawKind::pd;
  pd.r = 2;
  pd.gains = {4, 4};
  const double z0[] = {1, 0};
  EXPECT_FALSE(certify_law(pd, z0).certified);
}

// Property: a bound rests on a C that is not overestimated: where the interval check runs
// (r ≤ 3) and proves V̇ < 0, the certificate uses its rigorous lower bound of C (below the
// sampled C, which is an upper estimate) and says so; beyond r = 3 it uses the sampled C and
// says that it is sampled evidence.
TEST(Certify, TheBoundUsesTheIntervalLowerBoundOfCWhereItRuns) {
  const Scenario sc = load_scenario(scenario("certified-hong-k-0.25.yaml"));
  const Certificate cert = certify_law(sc.laws[0].channels[0], sc.chain.z0);
  ASSERT_TRUE(cert.certified) << cert.reason;
  ASSERT_EQ(cert.checks.size(), 1u);
  const LawCheck& k = cert.checks[0];
  EXPECT_EQ(k.interval_check, "proved");
  EXPECT_EQ(k.C_source, "interval lower bound");
  ASSERT_TRUE(k.C_lower.has_value());
  EXPECT_EQ(k.C, *k.C_lower);
  EXPECT_LT(k.C, k.C_sampled);
  EXPECT_NE(cert.reason.find("rigorous lower bound"), std::string::npos) << cert.reason;
  const double V0 = *cert.V0;
  EXPECT_NEAR(cert.bound, std::pow(V0, 1 - k.alpha) / (k.C * (1 - k.alpha)), 1e-9 * cert.bound);

  LawSpec r4 = sc.laws[0].channels[0];  // the same law at r = 4 with gains the joint method found
  r4.kind = LawKind::hm;
  r4.r = 4;
  r4.kappa = -0.2;
  r4.c = 1.0;
  r4.robust = false;
  r4.gains = {1, 1.2674511130116262, 3.8316340614094435, 1900.9515646442023};
  const double z4[] = {1, 0, 0, 0};
  const Certificate c4 = certify_law(r4, z4, {4000, 4, 200, 1000});
  ASSERT_EQ(c4.checks.size(), 1u);
  EXPECT_EQ(c4.checks[0].C_source, "sampled");
  EXPECT_NE(c4.checks[0].interval_check.find("not run"), std::string::npos);
  if (c4.certified) EXPECT_NE(c4.reason.find("sampled evidence"), std::string::npos) << c4.reason;
}

// Property: at r = 5 the gains of the weighted tuner are certified only with their stage-weighted
// V (the scenario's stage_weights), and the perturbed chain settles within that bound; without
// the weights (the paper's V) the same law is not certified.
TEST(Certify, OrderFiveIsCertifiedWithItsStageWeightsAndSettlesWithinTheBound) {
  const Scenario sc = load_scenario(scenario("certified-hm-r5.yaml"));
  const BuiltEntry law = build_entry(sc.laws[0]);
  const LawSpec& spec = law.specs[0];
  ASSERT_EQ(spec.stage_weights.size(), 5u);
  const Certificate cert = certify_law(spec, sc.chain.z0);
  ASSERT_TRUE(cert.certified) << cert.reason;
  EXPECT_NE(cert.reason.find("stage-weighted"), std::string::npos) << cert.reason;
  RunRequest req;
  req.record = false;
  const ChainRunSetup setup = chain_setup(sc, law, req);  // 20 s at a 1e-6 s hold period
  const RunRecord res = simulate_chain(setup);
  const auto ts = res.channels[0].stats.settling_time();
  ASSERT_TRUE(ts.has_value());
  EXPECT_LE(*ts, cert.bound);
  LawSpec plain = spec;
  plain.stage_weights.clear();
  EXPECT_FALSE(certify_law(plain, sc.chain.z0, {4000, 4, 200}).certified);
}
