// core::binomial: C(n, k) by the running product, in double and long double.
#include "resotherm/core/binomial.hpp"

#include <gtest/gtest.h>

namespace {

using resotherm::core::binomial;

TEST(Binomial, PascalsTriangle) {
  EXPECT_EQ(binomial(0, 0), 1.0);
  EXPECT_EQ(binomial(5, 0), 1.0);
  EXPECT_EQ(binomial(5, 5), 1.0);
  EXPECT_EQ(binomial(4, 2), 6.0);
  EXPECT_EQ(binomial(7, 3), 35.0);
  for (int n = 1; n <= 30; ++n)
    for (int k = 1; k < n; ++k) EXPECT_EQ(binomial(n, k), binomial(n - 1, k - 1) + binomial(n - 1, k)) << n << " " << k;
  static_assert(binomial(6, 3) == 20.0);
}

TEST(Binomial, LongDoubleAgreesWhereDoubleIsExact) {
  EXPECT_EQ(binomial<long double>(40, 20), 137846528820.0L);
  EXPECT_EQ(static_cast<long double>(binomial(40, 20)), binomial<long double>(40, 20));
}

}  // namespace
