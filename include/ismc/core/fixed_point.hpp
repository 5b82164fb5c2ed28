#pragma once
/// @file
/// Q-format fixed-point helpers for the board's arithmetic (the Cortex-M3 has no FPU but a single-cycle
/// 32 x 32 multiply and SMULL/SMLAL for 64-bit products): a value x in format Qk is the int32 round(x 2^k).
/// Products of two int32 are taken in 64 bits (one SMULL, sums of them one SMLAL each) and brought back to
/// int32 by narrow<Sh>() (rounding to nearest, ties upward). Conversions to and from float work on the bits
/// (no soft-float call), so the host and the chip compute the same integers and the same floats.
/// Used by dynamics/rnea_fixed.hpp (eq. (3.3)'s model-based torque on the board).
///
/// MCU-safe: header-only, no heap, no exceptions, no I/O.

#include <bit>
#include <cstdint>

namespace ismc::fixed {

using i32 = std::int32_t;
using i64 = std::int64_t;
using u32 = std::uint32_t;

/// The exact 64-bit product (SMULL).
constexpr i64 mul(i32 a, i32 b) noexcept { return static_cast<i64>(a) * b; }

/// x 2^-Sh rounded to nearest (ties toward +inf), as int32. Precondition: the result fits in int32 (the
/// caller's format proves it; dynamics/rnea_fixed.hpp checks its bounds when it is built).
template <int Sh> constexpr i32 narrow(i64 x) noexcept {
  static_assert(Sh > 0 && Sh < 63, "shift out of range");
  return static_cast<i32>((x + (i64{1} << (Sh - 1))) >> Sh);
}

/// round(x 2^q) into out when |x| 2^q < limit (1 <= limit <= 2^31), from the bits of x (round half away from
/// zero; zero and subnormals give 0). Returns false, leaving out alone, for a NaN, an infinity or a value
/// outside the limit: the caller falls back to float.
inline bool from_float(float x, int q, u32 limit, i32& out) noexcept {
  const u32 b = std::bit_cast<u32>(x);
  const int e = static_cast<int>((b >> 23) & 0xFFu);
  if (e == 0xFF) return false;
  if (e == 0) {
    out = 0;
    return true;
  }
  const u32 m = (b & 0x7FFFFFu) | 0x800000u;  // x = m 2^(e - 150)
  const int sh = e - 150 + q;
  u32 v;
  if (sh >= 0) {
    if (sh > 7) return false;  // m << 8 may not fit below 2^31
    v = m << sh;
  } else if (sh < -25) {
    v = 0;
  } else {
    v = (m + (u32{1} << (-sh - 1))) >> (-sh);
  }
  if (v >= limit) return false;
  out = (b >> 31) != 0 ? -static_cast<i32>(v) : static_cast<i32>(v);
  return true;
}

/// The float nearest to v 2^-q (ties to even), from the bits (no soft-float call). Precondition: 0 <= q <= 60
/// (the result is then a normal float or zero).
inline float to_float(i32 v, int q) noexcept {
  if (v == 0) return 0.0f;
  const u32 sign = v < 0 ? 0x80000000u : 0u;
  u32 u = v < 0 ? 0u - static_cast<u32>(v) : static_cast<u32>(v);
  const int lz = std::countl_zero(u);
  u <<= lz;  // leading bit at 31
  u32 m = u >> 8;
  const u32 rem = u & 0xFFu;
  int e = 127 + 31 - lz - q;
  if (rem > 0x80u || (rem == 0x80u && (m & 1u) != 0)) {
    ++m;
    if (m == 0x1000000u) {
      m >>= 1;
      ++e;
    }
  }
  return std::bit_cast<float>(sign | (static_cast<u32>(e) << 23) | (m & 0x7FFFFFu));
}

}  // namespace ismc::fixed
