// The hosm program's contract for eval/analyze/tune: JSON on stdout with 17 significant
// digits, and for bad input one line on stderr naming the option, exit code 2, empty stdout.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/run_hosm.hpp"

namespace {

using Result = hosm::testing::RunResult;
Result run(const std::string& args) { return hosm::testing::run_hosm(args); }

}  // namespace

TEST(Cli, EvalPrintsJsonWithSeventeenDigits) {
  const Result r = run("eval --law hong --r 3 --kappa -1/3 --gains 1,3,10 --state 1,0,0 --robust --gamma-m 2 --phibar 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["u"].get<double>(), -5.5);  // (l_r + φ̄)/γ_m
  EXPECT_NEAR(j["V"].get<double>(), 195.6, 1e-9);
  const Result r2 = run("eval --law hong --r 2 --kappa 0.25 --gains 1,3 --state 0.3,0.7");
  const auto u = nlohmann::json::parse(r2.out)["u"].get<double>();
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", u);
  EXPECT_NE(r2.out.find(buf), std::string::npos) << r2.out;
}

TEST(Cli, EvalCoversEveryLaw) {
  for (const char* args : {"--law hm --r 3 --kappa -0.25 --gains 1,3,10 --c 1.5 --state 1,2,3",
                           "--law levant --r 3 --gains 1,2,5 --state 1,0,0",
                           "--law linear --r 2 --gains 2,3 --state 1,1",
                           "--law bounded --r 3 --kappa -0.25 --gains 1,3,10 --state 0.001,0,0 --robust --gamma-m 2 --phibar 1",
                           "--law fixed-time --r 3 --kappa -0.25 --kappa-far 0.25 --gains 1,3,10 --state 100,0,0"}) {
    const Result r = run(std::string("eval ") + args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.contains("u") && j["u"].is_number()) << args;
  }
  const auto lin = nlohmann::json::parse(run("eval --law linear --r 2 --gains 2,3 --state 1,1").out);
  EXPECT_EQ(lin["u"].get<double>(), -5.0);
}

TEST(Cli, BadInputNamesTheOptionAndExitsTwo) {
  const std::pair<const char*, const char*> cases[] = {
      {"eval --law nope --r 3 --gains 1,3,10 --state 1,0,0", "--law"},
      {"eval --law hong --r 3 --kappa 0.5 --gains 1,3,10 --state 1,0,0", "--kappa"},
      {"eval --law hm --r 3 --kappa 0.1 --gains 1,3,10 --state 1,0,0", "--kappa"},
      {"eval --law hong --r 3 --gains 1,3 --state 1,0,0", "--gains"},
      {"eval --law hong --r 3 --gains 1,3,10 --state 1,0", "--state"},
      {"eval --law hong --r 3 --gains 1,x,10 --state 1,0,0", "--gains"},
      {"eval --law hong --r 3 --gains 1,3,10 --state nan,0,0", "--state"},
      {"eval --law hong --r 3 --kappa abc --gains 1,3,10 --state 1,0,0", "--kappa"},
      {"eval --law hm --r 3 --kappa -0.2 --c 0.5 --gains 1,3,10 --state 1,0,0", "--c"},
      {"eval --law hong --r 0 --gains 1 --state 1", "--r"},
      {"analyze --law hong --r 3 --gains 1,3,10 --samples 5", "--samples"},
      {"tune --law hong --r 3 --kappa 0.9", "--kappa"},
  };
  for (const auto& [args, option] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args << " printed: " << r.out;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << " said: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << " said: " << r.err;
  }
}

TEST(Cli, AnalyzeReportsThePaperGainsAndTuneFixesThem) {
  const Result bad = run("analyze --law hong --r 3 --kappa -1/4 --gains 1,3,10 --quiet --samples 4000");
  ASSERT_EQ(bad.code, 0) << bad.err;
  const auto jb = nlohmann::json::parse(bad.out);
  EXPECT_FALSE(jb["laws"][0]["decreasing"].get<bool>());
  EXPECT_TRUE(jb["bounds"]["settling_time_bound"].is_null());
  const std::string yaml = ::testing::TempDir() + "tuned_" + std::to_string(::getpid()) + ".yaml";
  const Result t = run("tune --method induction --law hong --r 3 --kappa -1/3,-1/4 --quiet --out " + yaml);
  ASSERT_EQ(t.code, 0) << t.err;
  const auto jt = nlohmann::json::parse(t.out);
  EXPECT_EQ(jt["method"], "induction");
  ASSERT_EQ(jt["per_kappa"].size(), 2u);
  for (const auto& e : jt["per_kappa"]) {
    EXPECT_EQ(e["interval_check"]["verdict"], "proved") << e.dump();  // r = 3: the interval check runs by default
    EXPECT_EQ(e["C_source"], "interval lower bound");
    EXPECT_LE(e["C_for_bounds"].get<double>(), e["C_sampled"].get<double>());
  }
  std::string gains;
  for (const auto& g : jt["gains"]) gains += (gains.empty() ? "" : ",") + std::to_string(g.get<double>());
  const Result good = run("analyze --law hong --r 3 --kappa -1/4 --gains " + gains + " --quiet --robust --gamma-m 2 --gamma-M 4 --phibar 1");
  const auto jg = nlohmann::json::parse(good.out);
  EXPECT_TRUE(jg["laws"][0]["decreasing"].get<bool>());
  EXPECT_TRUE(jg["laws"][0]["certified"].get<bool>());
  EXPECT_TRUE(jg["laws"][0]["robust"]["ok"].get<bool>());
  EXPECT_GT(jg["bounds"]["settling_time_bound"].get<double>(), 0.0);
  std::ifstream in(yaml);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("gains: ["), std::string::npos);
}

TEST(Cli, AnalyzeFlagsTheNonSmoothLyapunovFunctionForPositiveKappa) {
  const Result r = run("analyze --law hong --r 3 --kappa 0.25 --gains 1,2.0053134304177767,180.867097661157 --quiet --samples 4000");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["laws"][0]["C1"].get<bool>());
  EXPECT_FALSE(j["laws"][0]["certified"].get<bool>());
}

// The joint method through the CLI (r = 2, fast): the JSON states the method, the gains, the
// sampled C and the interval check's verdict and bounds, the peak |u|, the samples and the time;
// the bound uses the interval check's lower bound of C.
TEST(Cli, TuneJointReportsTheMethodTheChecksAndTheCost) {
  const Result t = run("tune --law hm --r 2 --kappa -1/3 --quiet --max-evaluations 10");
  ASSERT_EQ(t.code, 0) << t.err;
  const auto j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["method"], "joint");
  EXPECT_TRUE(j["ok"].get<bool>());
  ASSERT_EQ(j["gains"].size(), 2u);
  EXPECT_EQ(j["gains"][0].get<double>(), 1.0);
  EXPECT_GT(j["peak_abs_u_on_unit_level"].get<double>(), 0.0);
  EXPECT_GT(j["samples"].get<long>(), 0);
  EXPECT_GE(j["seconds"].get<double>(), j["tune_seconds"].get<double>());
  EXPECT_GE(j["path"].size(), 2u);
  const auto& e = j["per_kappa"][0];
  EXPECT_GT(e["C_sampled"].get<double>(), 0.0);
  EXPECT_EQ(e["interval_check"]["verdict"], "proved");
  EXPECT_EQ(e["C_for_bounds"], e["interval_check"]["C_lower"]);
  EXPECT_NE(e["sampled_claim"].get<std::string>().find("not proved"), std::string::npos);
}

// The weighted method through the CLI (r = 3, fast): the JSON gives the stage weights, the
// interval check proves V̇_a < 0 with them, --out writes the gains and the weights (law keys),
// and `analyze --stage-weights` with those numbers reaches the same verdict.
TEST(Cli, TuneWeightedGivesTheStageWeightsAndAnalyzeChecksThem) {
  const std::string yaml = ::testing::TempDir() + "weighted_" + std::to_string(::getpid()) + ".yaml";
  const Result t = run("tune --method weighted --law hm --r 3 --kappa -1/4 --weight-decades 6 --quiet --out " + yaml);
  ASSERT_EQ(t.code, 0) << t.err;
  const auto j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["method"], "weighted");
  ASSERT_EQ(j["stage_weights"].size(), 3u);
  EXPECT_EQ(j["per_kappa"][0]["interval_check"]["verdict"], "proved");
  std::string gains, weights;
  for (const auto& g : j["gains"]) gains += (gains.empty() ? "" : ",") + nlohmann::json(g.get<double>()).dump();
  for (const auto& a : j["stage_weights"]) weights += (weights.empty() ? "" : " ") + nlohmann::json(a.get<double>()).dump();
  const Result a = run("analyze --law hm --r 3 --kappa -1/4 --gains " + gains + " --stage-weights " + weights + " --quiet");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_TRUE(ja["laws"][0]["certified"].get<bool>());
  EXPECT_EQ(ja["laws"][0]["interval_check"]["verdict"], "proved");
  EXPECT_EQ(ja["laws"][0]["stage_weights"].size(), 3u);
  std::ifstream in(yaml);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("stage_weights: ["), std::string::npos) << ss.str();
}

// analyze reports the interval check beside the sampled C, and the settling-time bound rests on
// its rigorous lower bound of C (the shipped Hong gains: sampled C = 1.186, proved C >= 1.128).
TEST(Cli, AnalyzeReportsTheIntervalCheckAndBoundsWithItsLowerBound) {
  const std::string g = "--law hong --r 3 --kappa -1/4 --gains 1,2.0053134304177767,180.867097661157 --quiet";
  const auto j = nlohmann::json::parse(run("analyze " + g).out);
  const auto& law = j["laws"][0];
  EXPECT_EQ(law["interval_check"]["verdict"], "proved");
  const double lo = law["interval_check"]["C_lower"].get<double>(), up = law["interval_check"]["C_upper"].get<double>();
  const double C = law["C"].get<double>();
  EXPECT_LE(lo, C);
  EXPECT_LE(C, up * (1 + 1e-6));  // the surface samples find the dip: the sampled C is within the bounds
  EXPECT_EQ(law["C_for_bounds"].get<double>(), lo);
  const double V0 = j["bounds"]["V(z0)"].get<double>(), a = law["alpha"].get<double>();
  EXPECT_NEAR(j["bounds"]["settling_time_bound"].get<double>(), std::pow(V0, 1 - a) / (lo * (1 - a)), 1e-9);
  const auto off = nlohmann::json::parse(run("analyze " + g + " --interval-check off").out);
  EXPECT_EQ(off["laws"][0]["interval_check"]["verdict"], "not run");
  EXPECT_EQ(off["laws"][0]["C_source"], "sampled");
}
