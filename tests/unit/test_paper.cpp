// The five scenarios of Section 5 (assets/scenarios/paper-*.yaml) reproduce the paper's claims.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "report/summary.hpp"
#include "scenario/chain_scenario.hpp"
#include "sim/chain.hpp"

using namespace hosm;
using namespace hosm::app;

namespace {

std::string scenario_path(const std::string& name) {
  return std::string(HOSM_SOURCE_DIR) + "/assets/scenarios/" + name + ".yaml";
}

struct Ran {
  ChainScenario sc;
  BuiltLaw law;
  ChainRunResult res;
  nlohmann::json summary;
};

Ran run(const std::string& name) {
  Ran r;
  r.sc = load_chain_scenario(scenario_path(name));
  r.law = build_scenario_law(r.sc);
  attach_law(r.sc, r.law);
  r.res = simulate_chain(*r.law.law, r.sc.plant, r.sc.z0, r.sc.sim);
  r.summary = run_summary(r.sc, r.law, r.res, std::nullopt);
  std::printf("%s: %s, settling time %s s, max|u| %.6g, late |u| max %.6g mean %.6g, late max|z| (%.3g %.3g %.3g), "
              "%lld steps, %.2f s\n",
              name.c_str(), to_string(r.res.status),
              r.res.settling_time ? std::to_string(*r.res.settling_time).c_str() : "never", r.res.max_abs_u,
              r.res.late_max_abs_u, r.res.late_mean_abs_u, r.res.late_max_abs_z[0], r.res.late_max_abs_z[1],
              r.res.late_max_abs_z[2], r.res.steps, r.res.wall_time);
  return r;
}

// Every claim with a verdict holds, and every scenario expectation holds.
void expect_claims_hold(const Ran& r) {
  for (const auto& c : r.summary["claims"])
    if (!c["holds"].is_null()) EXPECT_TRUE(c["holds"].get<bool>()) << c.dump(1);
  for (const auto& c : r.summary["expectations"]) EXPECT_TRUE(c["holds"].get<bool>()) << c.dump(1);
}

}  // namespace

TEST(Paper, KappaMinusOneThirdIsBoundedAndSettles) {
  const Ran r = run("paper-hong-k-0.333");
  ASSERT_EQ(r.res.status, RunStatus::completed);
  ASSERT_TRUE(r.res.converged);
  EXPECT_LT(*r.res.settling_time, 6.0);
  // |u| = (l_r + φ̄)/γ_m = (10 + 1)/2 at every update (ω ≠ 0 away from the origin).
  EXPECT_NEAR(r.res.max_abs_u, 5.5, 1e-12);
  EXPECT_NEAR(r.res.min_abs_u, 5.5, 1e-12);
  expect_claims_hold(r);
}

TEST(Paper, KappaMinusOneQuarterSettlesWithMinimalDiscontinuity) {
  const Ran r = run("paper-hong-k-0.25");
  ASSERT_TRUE(r.res.converged);
  EXPECT_LT(*r.res.settling_time, 8.0);
  EXPECT_GT(r.res.max_abs_u, 5.5);                  // unbounded law: larger than 5.5 away from 0
  EXPECT_NEAR(r.res.late_max_abs_u, 0.5, 0.05);     // → φ̄/γ_m near the origin
  EXPECT_GE(r.res.late_mean_abs_u, 0.5 - 1e-12);    // never below the robust term
  expect_claims_hold(r);
}

TEST(Paper, KappaPlusOneQuarterConvergesAsymptotically) {
  // κ > 0: no finite-time claim. From (1, 0, 0) the state reaches a 1e-3 ball within a few
  // seconds and then creeps in; it enters the 1e-4 band only after ~23 s.
  const Ran r = run("paper-hong-k0.25");
  ASSERT_EQ(r.res.status, RunStatus::completed);
  EXPECT_TRUE(r.res.converged);
  ASSERT_TRUE(r.res.settling_time.has_value());
  EXPECT_GT(*r.res.settling_time, 15.0);
  EXPECT_LT(*r.res.settling_time, 28.0);
  for (double m : r.res.late_max_abs_z) EXPECT_LT(m, 1e-4);
  expect_claims_hold(r);
}

TEST(Paper, BoundedSwitchedLawTendsToTheMinimalAmplitude) {
  const Ran r = run("paper-bounded");
  ASSERT_TRUE(r.res.converged);
  EXPECT_LT(*r.res.settling_time, 8.0);
  EXPECT_LE(r.res.max_abs_u, 5.5 + 1e-12);       // |u| ≤ M_min + l_r/γ_m everywhere
  EXPECT_NEAR(r.res.late_max_abs_u, 0.5, 0.05);  // |u| → φ̄/γ_m = 0.5
  EXPECT_FALSE(r.res.switches.empty());          // it did switch from −1/3 to −1/4
  EXPECT_EQ(r.res.switches.back().second, 1);
  expect_claims_hold(r);
}

TEST(Paper, FixedTimeLawSettlesBeforeEightAndAHalfSeconds) {
  const Ran r = run("paper-fixed-time");
  ASSERT_TRUE(r.res.converged);
  EXPECT_LT(*r.res.settling_time, kPaperFixedTimeBound);
  EXPECT_FALSE(r.res.switches.empty());
  EXPECT_EQ(r.summary["active_law"]["switches"][0]["active"], "near");
  expect_claims_hold(r);
}
