// No heap allocation inside a control evaluation: counted with a replaced global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "hosm/baselines.hpp"
#include "hosm/hong.hpp"
#include "hosm/rescale.hpp"
#include "hosm/robust.hpp"
#include "hosm/switched.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(NoAllocation, ControlEvaluationsNeverAllocate) {
  using namespace hosm;
  const double l[] = {1, 3, 10};
  auto hong = std::make_shared<HongLaw>(3, -0.25, l);
  auto far = std::make_shared<HongLaw>(3, 0.25, l);
  auto hm = std::make_shared<HongModifiedLaw>(3, -0.25, l, 1.0);
  auto sw = std::make_shared<SwitchedLaw>(far, hm, hm, 1.0);
  const RobustLaw robust(sw, {2, 4, 1});
  const TimeRescaledLaw fast(hong, 2.0);
  const auto lev = LevantLaw::published(3, 5.0);
  const auto lin = LinearFeedback::from_nested(l);
  const Law* laws[] = {hong.get(), far.get(), hm.get(), sw.get(), &robust, &fast, &lev, &lin};
  const double states[][3] = {{1, 0, 0}, {1e300, -1e-300, 0}, {0, 0, 0}, {-0.3, 2, 1e-8}};
  double values[8][4][3];
  const long before = g_allocations.load();
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) {
      values[i][j][0] = laws[i]->control(states[j]);
      values[i][j][1] = hong->value(states[j]);
      values[i][j][2] = hm->value(states[j]);
    }
  EXPECT_EQ(g_allocations.load() - before, 0);
  for (auto& a : values)
    for (auto& b : a)
      for (double v : b) EXPECT_TRUE(std::isfinite(v));
}
