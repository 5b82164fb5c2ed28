#pragma once
/// @file
/// The elementary functions of the control path (sin and cos of the joint angles, exp and tanh of the ISMC
/// correction, eq. (3.4)) and cheap finiteness tests, written once for the host and the Cortex-M3.
///
/// `double` goes to std::sin, std::cos, std::exp, std::tanh unchanged (the host's double dynamics are
/// checked against Orocos KDL to 1e-9). `float` is computed here in 32- and 64-bit integer arithmetic: the
/// argument is unpacked into its 24-bit mantissa and exponent, reduced exactly in fixed point, a short
/// polynomial is evaluated in Q32 with 32x32->64 multiplies (UMULL on the Cortex-M3, which has no FPU), and
/// the result is rounded once into a float. No libm call, no float operation, no FMA: the host's float
/// controller computes bit for bit what the chip computes, and on the chip each call costs about a hundred
/// instructions instead of the 1,000-2,200 of newlib's soft-float sinf/cosf/expf/tanhf.
///
/// Accuracy (measured against the double functions by tests/core/fast_math_test.cpp, which sweeps the
/// inputs and asserts these bounds with margin; the figures are in the test and in docs/PERFORMANCE.md):
/// every result is within 1 ulp of the exact value (the polynomial and fixed-point errors are a few
/// hundredths of an ulp, the rest is the final rounding), for every finite input:
/// - sincos: exact reduction by pi/2 for any finite x (Payne-Hanek with 96 bits of 2/pi, in integers);
///   sin odd and cos even exactly; |x| < 2^-12 gives (x, 1), which is the correctly rounded result.
/// - exp: overflow to +inf above ln(FLT_MAX), gradual underflow to the subnormals and then 0 below.
/// - tanh: odd, tanh(+-0) = +-0, exactly +-1 from |x| = 9.125 on (where tanh rounds to 1 in float), never
///   above 1 in magnitude, no overflow.
/// NaN in gives NaN out (quieted, sign and payload kept); sin(+-inf) = cos(+-inf) = NaN, exp(+inf) = +inf,
/// exp(-inf) = 0, tanh(+-inf) = +-1.

#include <bit>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace ismc::math {

template <typename S> struct SinCos {
  S sin, cos;
};

namespace detail {

using u32 = std::uint32_t;
using u64 = std::uint64_t;
using i64 = std::int64_t;

/// High word of the 64-bit product: one UMULL on the Cortex-M3.
constexpr u32 umulh(u32 a, u32 b) noexcept { return static_cast<u32>((static_cast<u64>(a) * b) >> 32); }

/// Bits of the float nearest to m * 2^e (m != 0; rounding half away from zero on the bits of m, which
/// are an approximation anyway), with overflow to +inf and gradual underflow. Positive results only.
constexpr u32 pack(u64 m, int e) noexcept {
  const int lz = std::countl_zero(m);
  m <<= lz;
  const u32 hi = static_cast<u32>(m >> 32);  // bit 31 set: the value is hi * 2^(e - lz + 32)
  const int be = e - lz + 190;               // biased exponent of the leading bit
  if (be <= 0) [[unlikely]] {
    // Subnormal: the mantissa field is value / 2^-149 = hi * 2^(be - 9).
    const int sh = 9 - be;  // >= 9
    if (sh > 32) return 0u;
    const u64 h = hi;
    return static_cast<u32>((h >> sh) + ((h >> (sh - 1)) & 1u));  // may round up to the smallest normal
  }
  if (be >= 255) return 0x7F800000u;
  const u32 mant = (hi >> 8) + ((hi >> 7) & 1u);  // 2^23 .. 2^24 (a carry moves into the exponent)
  return (static_cast<u32>(be - 1) << 23) + mant;
}

constexpr u32 quiet_nan(u32 u) noexcept { return u | 0x00400000u; }

// Coefficients (Q32) of near-minimax polynomials (Chebyshev fits, computed in 300-bit arithmetic with
// mpmath; see tests/core/fast_math_test.cpp for the measured errors).
// (2^f - 1) / f on f in [0, 1], degree 6, in Q31 (its value reaches 1): 2^f = 1 + f * Q(f).
inline constexpr u32 kExp2[7] = {1488522236u, 515882451u, 119194876u, 20650546u, 2875277u, 313739u, 44521u};
// (1 - sin(r)/r) / r^2 on r^2 in [0, 0.7854^2], degree 3 (alternating signs, magnitudes here).
inline constexpr u32 kSin[4] = {715827883u, 35791388u, 852125u, 11704u};
// (1 - cos r) / r^2 on the same interval, degree 3.
inline constexpr u32 kCos[4] = {2147483647u, 178956902u, 5964674u, 105071u};
// (1 - tanh(x)/x) / x^2 on x^2 in [0, 1/16], degree 3.
inline constexpr u32 kTanh[4] = {1431655761u, 572660095u, 231614212u, 89331229u};

/// c0 - z (c1 - z (c2 - z c3)) in Q32 (z in Q32, every partial result positive).
constexpr u32 alt3(const u32 (&c)[4], u32 z) noexcept {
  u32 p = c[2] - umulh(z, c[3]);
  p = c[1] - umulh(z, p);
  return c[0] - umulh(z, p);
}

/// 2^f for f = fq / 2^32 in [0, 1), in Q31: [2^31, 2^32].
constexpr u64 exp2_q31(u32 fq) noexcept {
  u32 p = kExp2[6];
  for (int j = 5; j >= 0; --j) p = kExp2[j] + umulh(p, fq);
  return (u64{1} << 31) + umulh(p, fq);
}

/// log2(e) in Q62, split into 32-bit halves.
inline constexpr u32 kLog2eHi = 0x5C551D94u, kLog2eLo = 0xAE0BF85Eu;
/// pi/2 in Q31.
inline constexpr u32 kPio2Q31 = 3373259426u;
/// Bits of 2/pi: word i holds bits 32 i - 31 .. 32 i after the binary point (word 0: the integer part, 0).
inline constexpr u32 kTwoOverPi[8] = {0x00000000u, 0xA2F9836Eu, 0x4E441529u, 0xFC2757D1u,
                                      0xF534DDC0u, 0xDB629599u, 0x3C439041u, 0xFE5163ABu};

/// |x| log2(e) in Q32 for the float of biased exponent e (102 <= e <= 133) and mantissa m (with the
/// implicit bit), i.e. |x| < 128. Error below 2^-31.
constexpr u64 log2e_q32(u32 m, int e) noexcept {
  const u64 t = static_cast<u64>(m) * kLog2eHi + ((static_cast<u64>(m) * kLog2eLo) >> 32);  // m log2(e) 2^30
  return t >> (148 - e);  // |x| = m 2^(e - 150)
}

/// 2^-t (t = tq / 2^32 >= 0) as (k, 2^f in Q31) with -t = k + f, f in [0, 1).
struct Exp2Split {
  int k;
  u64 p;
};
constexpr Exp2Split exp2_neg(u64 tq) noexcept {
  const u32 lo = static_cast<u32>(tq);
  const int k = -static_cast<int>(tq >> 32) - (lo != 0u ? 1 : 0);
  return {k, exp2_q31(0u - lo)};
}

}  // namespace detail

/// sin and cos of x (float: integer arithmetic, see the file comment).
inline SinCos<float> sincos(float x) noexcept {
  using namespace detail;
  const u32 u = std::bit_cast<u32>(x), ua = u & 0x7FFFFFFFu;
  if (ua >= 0x7F800000u) {  // inf -> NaN, NaN -> NaN
    const float n = std::bit_cast<float>(ua == 0x7F800000u ? 0x7FC00000u : quiet_nan(u));
    return {n, n};
  }
  if (ua < 0x39800000u) return {x, 1.0f};  // |x| < 2^-12: sin x = x, cos x = 1 once rounded
  const int e = static_cast<int>(ua >> 23);
  const u32 m = (ua & 0x007FFFFFu) | 0x00800000u;
  // |r| = mr 2^-sr (mr with bit 31 set), r = |x| - n pi/2 in [-pi/4, pi/4].
  u32 mr;
  int sr;
  unsigned n = 0;
  bool rneg = false;
  if (ua <= 0x3F490FDBu) {  // |x| <= pi/4 (rounded up): no reduction
    mr = m << 8;
    sr = 158 - e;
  } else {
    // y = |x| 2/pi mod 4 in Q62, from the 96 bits of 2/pi whose weights matter for this exponent:
    // |x| = m 2^(e-150); bit j of 2/pi has weight 2^(e - 88 - j) in (2^62 2/pi 2^(e-150)) / m.
    // Window: bits j = e - 151 .. e - 56 (2^63 .. 2^-32); table index t = j + 31.
    const int t = e - 120;  // 6 .. 134
    const int i = t >> 5, b = t & 31;
    const auto win = [&](int w) noexcept {
      const u64 two = (static_cast<u64>(kTwoOverPi[w]) << 32) | (w + 1 < 8 ? kTwoOverPi[w + 1] : 0u);
      return static_cast<u32>((two << b) >> 32);
    };
    const u32 hi = win(i), mid = win(i + 1), lo = win(i + 2);
    const u64 y = (static_cast<u64>(m * hi) << 32) + static_cast<u64>(m) * mid +
                  ((static_cast<u64>(m) * lo) >> 32);
    n = static_cast<unsigned>((y + (u64{1} << 61)) >> 62);
    const i64 d = static_cast<i64>(y - (static_cast<u64>(n) << 62));  // (y - n) in Q62, |d| <= 2^61
    rneg = d < 0;
    const u64 ad = rneg ? static_cast<u64>(-d) : static_cast<u64>(d);
    if (ad == 0u) [[unlikely]] {  // r == 0 (not reached by any float, kept for completeness)
      mr = 0u;
      sr = 0;
    } else {
      const int lz = std::countl_zero(ad);  // >= 2
      const u32 dh = static_cast<u32>((ad << lz) >> 32);
      const u64 prod = static_cast<u64>(dh) * kPio2Q31;  // r = prod 2^(-61 - lz)
      if (prod >> 63) {
        mr = static_cast<u32>(prod >> 32);
        sr = 29 + lz;
      } else {
        mr = static_cast<u32>(prod >> 31);
        sr = 30 + lz;
      }
    }
  }
  u32 sb, cb;  // bits of sin|r| and cos r
  if (mr == 0u) [[unlikely]] {
    sb = 0u;
    cb = 0x3F800000u;
  } else {
    const int zs = 2 * sr - 32;  // r^2 in Q32 = mr^2 >> zs, zs >= 30
    const u64 mr2 = static_cast<u64>(mr) * mr;
    const u32 z = zs < 64 ? static_cast<u32>(mr2 >> zs) : 0u;
    const u32 ts = umulh(z, alt3(kSin, z));  // 1 - sin(r)/r, Q32
    const u32 tc = umulh(z, alt3(kCos, z));  // 1 - cos r, Q32
    sb = pack((static_cast<u64>(mr) << 32) - static_cast<u64>(mr) * ts, -sr - 32);
    cb = pack((u64{1} << 32) - tc, -32);
  }
  if (rneg) sb |= 0x80000000u;
  u32 s, c;
  switch (n & 3u) {
    case 0: s = sb; c = cb; break;
    case 1: s = cb; c = sb ^ 0x80000000u; break;
    case 2: s = sb ^ 0x80000000u; c = cb ^ 0x80000000u; break;
    default: s = cb ^ 0x80000000u; c = sb; break;
  }
  s ^= u & 0x80000000u;  // sin(-x) = -sin(x)
  return {std::bit_cast<float>(s), std::bit_cast<float>(c)};
}

/// e^x (float: integer arithmetic).
inline float exp(float x) noexcept {
  using namespace detail;
  const u32 u = std::bit_cast<u32>(x), ua = u & 0x7FFFFFFFu;
  if (ua >= 0x43000000u) {  // |x| >= 128, inf, NaN
    if (ua > 0x7F800000u) return std::bit_cast<float>(quiet_nan(u));
    return (u >> 31) != 0u ? 0.0f : std::bit_cast<float>(0x7F800000u);
  }
  if (ua < 0x33000000u) return 1.0f;  // |x| < 2^-25: rounds to 1
  const int e = static_cast<int>(ua >> 23);
  const u32 m = (ua & 0x007FFFFFu) | 0x00800000u;
  const u64 tq = log2e_q32(m, e);  // |x| log2(e), Q32
  if ((u >> 31) != 0u) {
    const Exp2Split r = exp2_neg(tq);
    return std::bit_cast<float>(pack(r.p, r.k - 31));
  }
  return std::bit_cast<float>(pack(exp2_q31(static_cast<u32>(tq)), static_cast<int>(tq >> 32) - 31));
}

/// tanh x (float: integer arithmetic).
inline float tanh(float x) noexcept {
  using namespace detail;
  const u32 u = std::bit_cast<u32>(x), ua = u & 0x7FFFFFFFu, sg = u & 0x80000000u;
  if (ua >= 0x41120000u) {  // |x| >= 9.125: 1 - tanh|x| < 2^-25 rounds to 1; inf; NaN
    if (ua > 0x7F800000u) return std::bit_cast<float>(quiet_nan(u));
    return std::bit_cast<float>(sg | 0x3F800000u);
  }
  if (ua < 0x39800000u) return x;  // |x| < 2^-12: tanh x = x once rounded (also +-0, subnormals)
  const int e = static_cast<int>(ua >> 23);
  const u32 m = (ua & 0x007FFFFFu) | 0x00800000u;
  u32 bits;
  if (ua < 0x3E800000u) {
    // |x| < 1/4: x (1 - x^2 Q(x^2)), no cancellation.
    const u32 mx = m << 8;
    const int sx = 158 - e;  // |x| = mx 2^-sx, 34 <= sx <= 43
    const u32 z = static_cast<u32>((static_cast<u64>(mx) * mx) >> (2 * sx - 32));
    const u32 tt = umulh(z, alt3(kTanh, z));
    bits = pack((static_cast<u64>(mx) << 32) - static_cast<u64>(mx) * tt, -sx - 32);
  } else {
    // |x| >= 1/4: (1 - E) / (1 + E) with E = e^(-2|x|) <= e^(-1/2), so 1 - E >= 0.39 (no cancellation).
    const Exp2Split r = exp2_neg(log2e_q32(m, e + 1));  // 2|x| log2(e); k <= -1
    const u64 eq = r.p >> (-r.k - 1);                  // E in Q32, < 2^32
    const u64 num = (u64{1} << 32) - eq;               // Q32, (0.39, 1]
    const u32 den = static_cast<u32>(((u64{1} << 32) + eq) >> 1);  // Q31, [1, 1.61)
    // 1/den: a 16-bit quotient from the hardware divider, then one Newton step (2^-15 -> 2^-30).
    const u32 y0 = (0xFFFFFFFFu / (den >> 15)) << 15;  // Q31
    const u32 dy = static_cast<u32>((static_cast<u64>(den) * y0) >> 31);                  // ~2^31
    const u32 y1 = static_cast<u32>((static_cast<u64>(y0) * ((u64{1} << 32) - dy)) >> 31);  // Q31
    bits = pack(num * y1, -63);
    if (bits > 0x3F800000u) bits = 0x3F800000u;
  }
  return std::bit_cast<float>(bits | sg);
}

// double: the standard library, unchanged.
inline SinCos<double> sincos(double x) noexcept { return {std::sin(x), std::cos(x)}; }
inline double exp(double x) noexcept { return std::exp(x); }
inline double tanh(double x) noexcept { return std::tanh(x); }

/// x is neither infinite nor NaN: an exponent test on the bits (a soft-float isfinite or Eigen's
/// allFinite, which computes x - x, costs tens of instructions per number on the Cortex-M3).
inline bool is_finite(float x) noexcept { return (std::bit_cast<std::uint32_t>(x) & 0x7F800000u) != 0x7F800000u; }
inline bool is_finite(double x) noexcept {
  return (std::bit_cast<std::uint64_t>(x) & 0x7FF0000000000000u) != 0x7FF0000000000000u;
}

/// For finite x: x clipped to [-1, 1] (the sign kept), and whether |x| > 1, from the bits (for finite
/// IEEE numbers |x| > 1 exactly when the magnitude bits exceed those of 1; no soft-float comparisons).
inline float clip_unit(float x, bool& clipped) noexcept {
  const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  clipped = (b & 0x7FFFFFFFu) > 0x3F800000u;
  return clipped ? std::bit_cast<float>((b & 0x80000000u) | 0x3F800000u) : x;
}
inline double clip_unit(double x, bool& clipped) noexcept {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  clipped = (b & 0x7FFFFFFFFFFFFFFFu) > 0x3FF0000000000000u;
  return clipped ? std::bit_cast<double>((b & 0x8000000000000000u) | 0x3FF0000000000000u) : x;
}

/// Every coefficient of a float or double matrix is finite (as Eigen's allFinite()).
template <typename Derived> bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  const auto& d = m.derived();
  bool ok = true;
  for (Eigen::Index j = 0; j < d.cols(); ++j)
    for (Eigen::Index i = 0; i < d.rows(); ++i) ok &= is_finite(d.coeff(i, j));
  return ok;
}

}  // namespace ismc::math
