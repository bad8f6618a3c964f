// The signed power ⌊a⌉^α (Definition 1) and its selection sign(0) = 0.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "hosm/sig.hpp"
#include "controller/test_laws_support.hpp"

using hosm::sig;
using hosm::sign0;
using hosm::testing::uniform;

TEST(Sig, ZeroSelectionIsZero) {
  EXPECT_EQ(sign0(0.0), 0.0);
  EXPECT_EQ(sig(0.0, 0.0), 0.0);
  EXPECT_EQ(sig(0.0, 0.5), 0.0);
  EXPECT_EQ(sig(-0.0, 2.0), 0.0);
}

TEST(Sig, AlphaZeroIsSign) {
  EXPECT_EQ(sig(-3.0, 0.0), -1.0);
  EXPECT_EQ(sig(1e-300, 0.0), 1.0);
}

TEST(Sig, HandValues) {
  EXPECT_DOUBLE_EQ(sig(-4.0, 0.5), -2.0);
  EXPECT_DOUBLE_EQ(sig(8.0, 1.0 / 3.0), 2.0);
  EXPECT_DOUBLE_EQ(sig(-2.0, 3.0), -8.0);
}

RC_GTEST_PROP(Sig, IsOdd, ()) {
  const double a = *hosm::testing::signed_magnitude(-5, 5);
  const double alpha = *uniform(0.0, 4.0);
  RC_ASSERT(sig(-a, alpha) == -sig(a, alpha));
}

// Definition 1: sign(⌊a⌉^α − ⌊b⌉^α) = sign(a − b) for α > 0 (what makes Levant's r = 2 law
// and Hong's κ = −1/2 law the same).
RC_GTEST_PROP(Sig, PreservesOrder, ()) {
  const double a = *uniform(-10, 10), b = *uniform(-10, 10), alpha = *uniform(0.01, 5.0);
  RC_ASSERT(sign0(sig(a, alpha) - sig(b, alpha)) == sign0(a - b));
}
