// Certified gains: the measured settling time of the perturbed chain never exceeds the bound
// of the Lyapunov analysis, and laws whose assumptions fail are reported as not certified.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/certificate.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain.hpp"

using namespace hosm;
using namespace hosm::app;

namespace {

std::string scenario(const std::string& name) { return std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/" + name; }

}  // namespace

TEST(Certify, MeasuredSettlingNeverExceedsTheCertifiedBound) {
  for (const char* file : {"certified-hong-k-0.25.yaml", "certified-hm-k-0.25.yaml"}) {
    ChainScenario sc = load_chain_scenario(scenario(file));
    const BuiltLaw law = build_scenario_law(sc);
    attach_law(sc, law);
    sc.sim.record = false;
    const Certificate cert = certify_law(sc.law, sc.z0);
    ASSERT_TRUE(cert.certified) << file << ": " << cert.reason;
    for (const std::vector<double>& z0 : {sc.z0, {0.02, -0.1, 0.3}, {-5.0, 2.0, 1.0}}) {
      const double bound = cert.bound_at(z0);
      sc.sim.duration = bound + 1.0;
      const ChainRunResult res = simulate_chain(*law.law, sc.plant, z0, sc.sim);
      ASSERT_TRUE(res.settling_time.has_value()) << file;
      EXPECT_LE(*res.settling_time, bound) << file << " from " << z0[0] << "," << z0[1] << "," << z0[2];
      EXPECT_GT(*res.settling_time, 0.05 * bound) << "a bound 20x too loose would be suspicious";
    }
  }
}

TEST(Certify, ThePapersGainsAndTheFarFixedTimeLawAreNotCertified) {
  const ChainScenario paper = load_chain_scenario(scenario("paper-hong-k-0.25.yaml"));
  const Certificate c1 = certify_law(paper.law, paper.z0, {4000, 4, 200});
  EXPECT_FALSE(c1.certified);
  EXPECT_NE(c1.reason.find("does not decrease"), std::string::npos) << c1.reason;
  const ChainScenario ft = load_chain_scenario(scenario("certified-fixed-time.yaml"));
  const Certificate c2 = certify_law(ft.law, ft.z0, {4000, 4, 200});
  EXPECT_FALSE(c2.certified);
  EXPECT_NE(c2.reason.find("not C1"), std::string::npos) << c2.reason;
  LawSpec pd;
  pd.type = "pd";
  pd.r = 2;
  pd.gains = {4, 4};
  const double z0[] = {1, 0};
  EXPECT_FALSE(certify_law(pd, z0).certified);
}
