// The Q-format helpers of core/fixed_point.hpp against the float and double arithmetic they replace:
// from_float is round(x 2^q) (half away from zero) within the limit and refuses NaN, infinities and what is at
// or beyond the limit; to_float is the correctly rounded (ties to even) float of v 2^-q; narrow<Sh> rounds to
// nearest.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ismc/core/fixed_point.hpp"

namespace ismc {
namespace {

TEST(FixedPoint, FromFloatRoundsAndRefusesWhatIsOutside) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> ue(-30, 8);
  for (int k = 0; k < 200000; ++k) {
    const float x = std::ldexp(u(rng), ue(rng));
    for (const int q : {15, 16, 24, 26, 30}) {
      const double exact = std::round(static_cast<double>(x) * std::ldexp(1.0, q));  // half away from zero
      fixed::i32 v = 12345;
      const bool in = std::fabs(exact) < 1073741824.0;  // limit 2^30
      ASSERT_EQ(fixed::from_float(x, q, fixed::u32{1} << 30, v), in) << x << " q " << q;
      if (in) {
        ASSERT_EQ(v, static_cast<fixed::i32>(exact)) << x << " q " << q;
      }
    }
  }
  fixed::i32 v = 7;
  EXPECT_FALSE(fixed::from_float(std::numeric_limits<float>::quiet_NaN(), 16, 1u << 30, v));
  EXPECT_FALSE(fixed::from_float(std::numeric_limits<float>::infinity(), 16, 1u << 30, v));
  EXPECT_FALSE(fixed::from_float(-std::numeric_limits<float>::infinity(), 16, 1u << 30, v));
  EXPECT_FALSE(fixed::from_float(1024.0f, 16, 1u << 26, v));  // at the limit
  EXPECT_EQ(v, 7);
  EXPECT_TRUE(fixed::from_float(-0.0f, 16, 1u << 26, v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(fixed::from_float(1e-40f, 30, 1u << 26, v));  // subnormal
  EXPECT_EQ(v, 0);
}

TEST(FixedPoint, ToFloatIsCorrectlyRounded) {
  std::mt19937 rng(6);
  std::uniform_int_distribution<fixed::i32> u(std::numeric_limits<fixed::i32>::min() + 1, std::numeric_limits<fixed::i32>::max());
  for (int k = 0; k < 200000; ++k) {
    const fixed::i32 v = k < 100 ? k - 50 : u(rng) >> (k % 31);
    for (const int q : {0, 15, 24, 30}) {
      // The double holds v 2^-q exactly; rounding it to float is the correctly rounded result.
      const float expect = static_cast<float>(std::ldexp(static_cast<double>(v), -q));
      ASSERT_EQ(fixed::to_float(v, q), expect) << v << " q " << q;
    }
  }
}

TEST(FixedPoint, NarrowRoundsToNearest) {
  EXPECT_EQ(fixed::narrow<4>(fixed::mul(3, 8)), 2);    // 1.5 -> 2 (ties up)
  EXPECT_EQ(fixed::narrow<4>(fixed::mul(-3, 8)), -1);  // -1.5 -> -1 (ties up)
  EXPECT_EQ(fixed::narrow<30>(fixed::mul(1 << 30, -(1 << 29))), -(1 << 29));
  EXPECT_EQ(fixed::narrow<32>(fixed::mul(0x7FFFFFFF, 0x7FFFFFFF)), 0x3FFFFFFF);
}

}  // namespace
}  // namespace ismc
