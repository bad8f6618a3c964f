// One evaluation of ω^H for r = 3 by the library against the straightforward std::pow-per-term
// evaluation of Theorem 2 (tests/support/reference.hpp), measured side by side in one run.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "hosm/robust.hpp"
#include "hosm/switched.hpp"
#include "support/reference.hpp"

namespace {

constexpr std::size_t kStates = 1024;

// The same pseudo-random states for every benchmark (magnitudes 1e-3..1e3, both signs).
const std::vector<std::array<double, 3>>& states() {
  static const auto s = [] {
    std::vector<std::array<double, 3>> v(kStates);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> e(-3, 3);
    std::bernoulli_distribution neg(0.5);
    for (auto& z : v)
      for (auto& x : z) x = (neg(rng) ? -1 : 1) * std::pow(10.0, e(rng));
    return v;
  }();
  return s;
}

const double kGains[] = {1, 3, 10};

void BM_HongLibrary(benchmark::State& st) {
  const hosm::HongLaw law(3, st.range(0) / 100.0, kGains);
  const auto& zs = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(law.control(zs[k]));
    k = (k + 1) & (kStates - 1);
  }
}

void BM_HongStraightforwardPow(benchmark::State& st) {
  const double kappa = st.range(0) / 100.0;
  const auto& zs = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(hosm::reference::hong(zs[k], kappa, kGains));
    k = (k + 1) & (kStates - 1);
  }
}

void BM_HongLyapunov(benchmark::State& st) {
  const hosm::HongLaw law(3, st.range(0) / 100.0, kGains);
  const auto& zs = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(law.value(zs[k]));
    k = (k + 1) & (kStates - 1);
  }
}

void BM_FixedTimeRobust(benchmark::State& st) {
  auto far = std::make_shared<hosm::HongLaw>(3, 0.25, kGains);
  auto near = std::make_shared<hosm::HongModifiedLaw>(3, -0.25, kGains, 1.0);
  auto sw = std::make_shared<hosm::SwitchedLaw>(far, near, near, 1.0);
  const hosm::RobustLaw u(sw, {2, 4, 1});
  const auto& zs = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(u.control(zs[k]));
    k = (k + 1) & (kStates - 1);
  }
}

void BM_Levant(benchmark::State& st) {
  const auto law = hosm::LevantLaw::published(3, 5.0);
  const auto& zs = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(law.control(zs[k]));
    k = (k + 1) & (kStates - 1);
  }
}

}  // namespace

// Argument: 100 κ (−25 → κ = −1/4, 25 → κ = 1/4).
BENCHMARK(BM_HongLibrary)->Arg(-25)->Arg(25);
BENCHMARK(BM_HongStraightforwardPow)->Arg(-25)->Arg(25);
BENCHMARK(BM_HongLyapunov)->Arg(-25);
BENCHMARK(BM_FixedTimeRobust);
BENCHMARK(BM_Levant);

