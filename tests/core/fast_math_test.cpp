// The float elementary functions of core/fast_math.hpp (integer arithmetic, the same bits on the host and
// the Cortex-M3) against the double-precision library, whose results rounded to float are correctly
// rounded here: the error of each float result in ulps of the correctly rounded value (in units of the
// smallest subnormal below the normal range).
//
// Measured once over every finite float of both signs (4.3e9 inputs per function, an exhaustive run of
// the same comparison as ErrorOverSampledFloats with stride 1; see docs/PERFORMANCE.md):
//   sin 0.5130 ulp, cos 0.5132 ulp, exp 0.5289 ulp, tanh 0.5278 ulp
// i.e. the final rounding (0.5) plus at most 0.03 ulp of polynomial and fixed-point error. The tests
// below sweep a strided subset of all floats and the joint range densely and assert 0.6 ulp, a margin of
// 0.07 ulp above the exhaustive maximum. Mutations of the header fail them: the 2/pi window one bit off
// (10^7 ulp and more), the reduction without its low word (up to 5000 ulp), log2(e) with 32 bits instead
// of 62 (exp 1.14 ulp), sin's last coefficient 8 % off (0.94 ulp). double goes to std:: unchanged.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

#include "ismc/core/fast_math.hpp"

namespace ismc {
namespace {

constexpr double kUlpBound = 0.6;

/// Error of got against the exact value ref in ulps of the float nearest to ref.
double ulp_error(float got, double ref) {
  if (std::isnan(ref)) return std::isnan(got) ? 0.0 : 1e300;
  const float rf = static_cast<float>(ref);
  if (std::isinf(rf)) return (std::isinf(got) && (got > 0) == (rf > 0)) ? 0.0 : 1e300;
  if (!std::isfinite(got)) return 1e300;
  double ulp;
  if (std::fabs(rf) < std::numeric_limits<float>::min()) {
    ulp = static_cast<double>(std::numeric_limits<float>::denorm_min());
  } else {
    int e = 0;
    std::frexp(rf, &e);
    ulp = std::ldexp(1.0, e - 24);
  }
  return std::fabs(static_cast<double>(got) - ref) / ulp;
}

struct Worst {
  double err = 0.0;
  float at = 0.0f;
  void add(double e, float x) {
    if (!(e <= err)) {
      err = e;
      at = x;
    }
  }
};

struct Errors {
  Worst sin, cos, exp, tanh;
  void add(float x) {
    const double xd = static_cast<double>(x);
    const math::SinCos<float> sc = math::sincos(x);
    sin.add(ulp_error(sc.sin, std::sin(xd)), x);
    cos.add(ulp_error(sc.cos, std::cos(xd)), x);
    exp.add(ulp_error(math::exp(x), std::exp(xd)), x);
    tanh.add(ulp_error(math::tanh(x), std::tanh(xd)), x);
  }
  void expect_within(double bound, const char* where) {
    EXPECT_LE(sin.err, bound) << where << ": sin at " << sin.at;
    EXPECT_LE(cos.err, bound) << where << ": cos at " << cos.at;
    EXPECT_LE(exp.err, bound) << where << ": exp at " << exp.at;
    EXPECT_LE(tanh.err, bound) << where << ": tanh at " << tanh.at;
    std::printf("%s: max error sin %.4f cos %.4f exp %.4f tanh %.4f ulp\n", where, sin.err, cos.err, exp.err,
                tanh.err);
  }
};

TEST(FastMath, ErrorOverSampledFloats) {
  // Every 509th bit pattern of the finite floats, both signs (8.4 million inputs): every exponent, the
  // subnormals, the huge arguments of the sine's Payne-Hanek reduction.
  Errors e;
  for (std::uint64_t b = 0; b < 0x7F800000u; b += 509) {
    const auto u = static_cast<std::uint32_t>(b);
    e.add(std::bit_cast<float>(u));
    e.add(std::bit_cast<float>(u | 0x80000000u));
  }
  e.expect_within(kUlpBound, "all floats, stride 509");
}

TEST(FastMath, ErrorOverTheJointRangeAndTheIsmcArguments) {
  // Densely where the controller evaluates them: joint angles within +-2 pi (every 307th float, 7 million
  // inputs), the arguments of exp(-beta/|s|) and tanh(|s|/eps) (every 97th float in +-[1/8, 100]).
  Errors e;
  const std::uint32_t two_pi = std::bit_cast<std::uint32_t>(6.2831855f);
  for (std::uint32_t b = 0; b <= two_pi; b += 307) {
    e.add(std::bit_cast<float>(b));
    e.add(std::bit_cast<float>(b | 0x80000000u));
  }
  e.expect_within(kUlpBound, "|x| <= 2 pi");
  Errors w;
  for (std::uint32_t b = std::bit_cast<std::uint32_t>(0.125f); b <= std::bit_cast<std::uint32_t>(100.0f); b += 97) {
    w.add(std::bit_cast<float>(b));
    w.add(std::bit_cast<float>(b | 0x80000000u));
  }
  w.expect_within(kUlpBound, "1/8 <= |x| <= 100");
}

TEST(FastMath, SymmetriesAndExactValues) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> bits(0u, 0x7F7FFFFFu);
  for (int k = 0; k < 200000; ++k) {
    const float x = std::bit_cast<float>(bits(rng));
    const math::SinCos<float> p = math::sincos(x), m = math::sincos(-x);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(m.sin), std::bit_cast<std::uint32_t>(-p.sin)) << x;  // odd
    ASSERT_EQ(std::bit_cast<std::uint32_t>(m.cos), std::bit_cast<std::uint32_t>(p.cos)) << x;   // even
    ASSERT_EQ(std::bit_cast<std::uint32_t>(math::tanh(-x)), std::bit_cast<std::uint32_t>(-math::tanh(x))) << x;
    ASSERT_LE(std::fabs(p.sin), 1.0f) << x;
    ASSERT_LE(std::fabs(p.cos), 1.0f) << x;
    ASSERT_LE(math::tanh(x), 1.0f) << x;
    ASSERT_GE(math::exp(x), 1.0f) << x;
    ASSERT_LE(math::exp(-x), 1.0f) << x;
    // sin^2 + cos^2 = 1 within the two roundings of each (and of the sum).
    const double one = static_cast<double>(p.sin) * p.sin + static_cast<double>(p.cos) * p.cos;
    ASSERT_NEAR(one, 1.0, 3e-7) << x;
  }
  // Signed zeros, the identities at 0, the saturations.
  EXPECT_EQ(std::bit_cast<std::uint32_t>(math::sincos(-0.0f).sin), 0x80000000u);
  EXPECT_EQ(math::sincos(0.0f).cos, 1.0f);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(math::tanh(-0.0f)), 0x80000000u);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(math::tanh(0.0f)), 0u);
  EXPECT_EQ(math::exp(0.0f), 1.0f);
  EXPECT_EQ(math::exp(-0.0f), 1.0f);
  // tanh rounds to 1 in float from 13 ln 2 = 9.0109 on; math::tanh is exactly +-1 from 9.125 (every float
  // up to 10, then steps), within the bound before, never above 1.
  for (float x = 8.5f; x < 200.0f; x = x < 10.0f ? std::nextafter(x, 1e9f) : x + 0.37f) {
    if (x < 9.125f)
      ASSERT_LE(ulp_error(math::tanh(x), std::tanh(static_cast<double>(x))), kUlpBound) << x;
    else
      ASSERT_EQ(math::tanh(x), 1.0f) << x;
    ASSERT_LE(math::tanh(x), 1.0f) << x;
    ASSERT_EQ(math::tanh(-x), -math::tanh(x)) << x;
  }
  EXPECT_EQ(math::tanh(9.125f), 1.0f);
  EXPECT_EQ(math::tanh(std::numeric_limits<float>::max()), 1.0f);
  // exp: overflow to +inf above ln(FLT_MAX) = 88.7228, gradual underflow, 0 below -103.97.
  EXPECT_LE(ulp_error(math::exp(88.72283f), std::exp(static_cast<double>(88.72283f))), kUlpBound);
  EXPECT_TRUE(std::isfinite(math::exp(88.72283f)));
  EXPECT_EQ(math::exp(88.7229f), std::numeric_limits<float>::infinity());
  EXPECT_EQ(math::exp(1e30f), std::numeric_limits<float>::infinity());
  EXPECT_LT(math::exp(-100.0f), std::numeric_limits<float>::min());  // subnormal, within the bound
  EXPECT_LE(ulp_error(math::exp(-100.0f), std::exp(-100.0)), kUlpBound);
  EXPECT_EQ(math::exp(-104.0f), 0.0f);
  EXPECT_EQ(math::exp(-1e30f), 0.0f);
}

TEST(FastMath, NonFiniteArguments) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float snan = std::numeric_limits<float>::signaling_NaN();
  for (float x : {nan, -nan, snan}) {
    EXPECT_TRUE(std::isnan(math::sincos(x).sin));
    EXPECT_TRUE(std::isnan(math::sincos(x).cos));
    EXPECT_TRUE(std::isnan(math::exp(x)));
    EXPECT_TRUE(std::isnan(math::tanh(x)));
    // Quiet NaNs out, the payload kept.
    EXPECT_NE(std::bit_cast<std::uint32_t>(math::exp(x)) & 0x00400000u, 0u);
  }
  for (float x : {inf, -inf}) {
    EXPECT_TRUE(std::isnan(math::sincos(x).sin));
    EXPECT_TRUE(std::isnan(math::sincos(x).cos));
    EXPECT_EQ(math::tanh(x), x > 0 ? 1.0f : -1.0f);
  }
  EXPECT_EQ(math::exp(inf), inf);
  EXPECT_EQ(math::exp(-inf), 0.0f);
}

TEST(FastMath, HardArgumentsOfTheReduction) {
  // Reduction: the float nearest to a multiple of pi/2 over the whole range (x = 0x1.921fb6p+0 * 2^k
  // families and large arguments), where sin or cos is tiny and every bit of 2/pi counts.
  for (float x : {3.14159274f, 6.28318548f, 1.57079637f, 4.71238899f, 1e4f, 2.2e7f, 1.0e20f, 3.0e38f,
                  std::numeric_limits<float>::max(), 0x1.6a5d6p+82f, 0x1.921fb6p+100f, 0x1.2d97c8p+3f}) {
    const math::SinCos<float> sc = math::sincos(x);
    EXPECT_LE(ulp_error(sc.sin, std::sin(static_cast<double>(x))), kUlpBound) << x;
    EXPECT_LE(ulp_error(sc.cos, std::cos(static_cast<double>(x))), kUlpBound) << x;
  }
}

TEST(FastMath, DoubleIsTheStandardLibrary) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 10000; ++k) {
    const double x = u(rng);
    ASSERT_EQ(math::sincos(x).sin, std::sin(x));
    ASSERT_EQ(math::sincos(x).cos, std::cos(x));
    ASSERT_EQ(math::exp(x), std::exp(x));
    ASSERT_EQ(math::tanh(x), std::tanh(x));
  }
}

TEST(FastMath, FinitenessAndClipFromTheBits) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float x : {0.0f, -0.0f, 1.0f, -1e38f, std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min()})
    EXPECT_TRUE(math::is_finite(x)) << x;
  for (float x : {inf, -inf, nan, -nan}) EXPECT_FALSE(math::is_finite(x)) << x;
  for (double x : {0.0, -1e308, std::numeric_limits<double>::max()}) EXPECT_TRUE(math::is_finite(x)) << x;
  for (double x : {static_cast<double>(inf), -static_cast<double>(inf), static_cast<double>(nan)})
    EXPECT_FALSE(math::is_finite(x)) << x;
  Eigen::Matrix<float, 6, 1> v = Eigen::Matrix<float, 6, 1>::Constant(2.0f);
  EXPECT_TRUE(math::all_finite(v));
  for (int i = 0; i < 6; ++i) {
    v(i) = i % 2 == 0 ? nan : -inf;
    EXPECT_FALSE(math::all_finite(v)) << i;
    v(i) = 2.0f;
  }
  // clip_unit decides as x > 1 and x < -1 do, for every finite float tried.
  std::mt19937 rng(9);
  std::uniform_int_distribution<std::uint32_t> bits(0u, 0xFFFFFFFFu);
  for (int k = 0; k < 200000; ++k) {
    float x = std::bit_cast<float>(bits(rng));
    if (k < 1000) x = (k - 500) / 250.0f;  // also around +-1
    if (!std::isfinite(x)) continue;
    bool clipped = false;
    const float c = math::clip_unit(x, clipped);
    ASSERT_EQ(clipped, x > 1.0f || x < -1.0f) << x;
    ASSERT_EQ(c, x > 1.0f ? 1.0f : (x < -1.0f ? -1.0f : x)) << x;
    const double xd = static_cast<double>(x);
    const double cd = math::clip_unit(xd, clipped);
    ASSERT_EQ(clipped, xd > 1.0 || xd < -1.0) << x;
    ASSERT_EQ(cd, xd > 1.0 ? 1.0 : (xd < -1.0 ? -1.0 : xd)) << x;
  }
}

}  // namespace
}  // namespace ismc
