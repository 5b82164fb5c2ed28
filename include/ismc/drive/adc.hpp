#pragma once
/// @file
/// Potentiometer angle from an ADC count, per joint (Section 5.2: each joint's angle is read by a
/// potentiometer on the LPC1768's 12-bit ADC):
///   q_i = offset_i + gain_i * count_i,
/// valid only for count_min_i <= count_i <= count_max_i: a reading outside that window (a broken wire
/// reads 0, a short full scale, a joint past its end stop) is a fault, never an angle.
/// The default calibration (default_calibration below, the one the firmware boots with and the one a
/// processor-in-the-loop host sends) maps counts 0..2^bits-1 linearly onto [range_min, range_max] (angle =
/// range_min + count * step, the simulator's ADC model) and takes a count as an angle only within the joint
/// limits widened by kAdcMarginRad.
/// MCU-safe: header-only, no heap, no exceptions; float on the firmware.

#include <cmath>
#include <cstdint>

#include "ismc/core/status.hpp"
#include "ismc/core/types.hpp"
#include "ismc/model/model.hpp"

namespace ismc::drive {

template <typename S> struct JointCalibration {
  S offset_rad = S(0);          ///< angle at count 0 (rad)
  S gain_rad_per_count = S(0);  ///< angle per count (rad), non-zero (negative for a reversed pot)
  std::uint16_t count_min = 0;  ///< lowest valid count
  std::uint16_t count_max = 0;  ///< highest valid count

  S angle(std::uint16_t count) const noexcept { return offset_rad + gain_rad_per_count * S(count); }
  bool valid(std::uint16_t count) const noexcept { return count >= count_min && count <= count_max; }
  /// ok, or invalid_parameter (zero gain, count_min > count_max) / non_finite_input.
  Status check() const noexcept {
    if (!std::isfinite(offset_rad) || !std::isfinite(gain_rad_per_count)) return Status::non_finite_input;
    if (gain_rad_per_count == S(0) || count_min > count_max) return Status::invalid_parameter;
    return Status::ok;
  }
};

/// The count whose angle is nearest to q (rounded, clamped to the converter's 0..full_scale): the inverse
/// of JointCalibration::angle, as the host's sensor model produces counts for a PIL run.
template <typename S>
std::uint16_t angle_to_count(const JointCalibration<S>& c, S q, std::uint16_t full_scale) noexcept {
  const S x = std::round((q - c.offset_rad) / c.gain_rad_per_count);
  if (!(x > S(0))) return 0;  // also NaN
  if (x >= S(full_scale)) return full_scale;
  return static_cast<std::uint16_t>(x);
}

/// A converter of `bits` resolution spread linearly over [range_min, range_max] (count 0 at range_min, full
/// scale at range_max); valid counts are those whose angle lies in [valid_min, valid_max] (e.g. the joint
/// limits with a margin), intersected with 0..full scale.
/// Counts are 16 bits wide: for bits > 16 the step is that of `bits` and the valid window is clamped to
/// 0..65535 (such a converter is usable by the angles-in path of pipeline::Sensing, which quantises in S).
template <typename S>
JointCalibration<S> linear_calibration(S range_min, S range_max, int bits, S valid_min, S valid_max) noexcept {
  JointCalibration<S> c;
  const std::uint32_t full_bits = (std::uint32_t{1} << bits) - 1u;
  const auto full = static_cast<std::uint16_t>(full_bits > 0xFFFFu ? 0xFFFFu : full_bits);
  c.offset_rad = range_min;
  c.gain_rad_per_count = (range_max - range_min) / S(full_bits);
  // Counts whose angle is inside [valid_min, valid_max]; with a negative gain the ends swap.
  S lo = (valid_min - range_min) / c.gain_rad_per_count, hi = (valid_max - range_min) / c.gain_rad_per_count;
  if (lo > hi) {
    const S t = lo;
    lo = hi;
    hi = t;
  }
  const S clo = std::ceil(lo), chi = std::floor(hi);
  c.count_min = !(clo > S(0)) ? std::uint16_t{0} : (clo >= S(full) ? full : static_cast<std::uint16_t>(clo));
  c.count_max = !(chi > S(0)) ? std::uint16_t{0} : (chi >= S(full) ? full : static_cast<std::uint16_t>(chi));
  return c;
}

template <typename S, int N> struct AdcCalibration {
  JointCalibration<S> joint[N];

  /// First joint whose calibration fails check(), or -1.
  int check(Status* why = nullptr) const noexcept {
    for (int i = 0; i < N; ++i) {
      const Status st = joint[i].check();
      if (st != Status::ok) {
        if (why != nullptr) *why = st;
        return i;
      }
    }
    return -1;
  }

  /// Angles of all joints; returns the first joint whose count is outside its valid window (its angle is
  /// then not written, nor any after it), or -1 when every count is valid.
  int to_angles(const std::uint16_t* counts, VecN<S, N>& q) const noexcept {
    for (int i = 0; i < N; ++i) {
      if (!joint[i].valid(counts[i])) return i;
      q(i) = joint[i].angle(counts[i]);
    }
    return -1;
  }
};

/// Margin beyond each joint limit inside which an ADC reading is still taken as an angle (rad, 5 degrees): a
/// joint that overshoots its limit a little is still measured; a broken wire or a short is not.
inline constexpr double kAdcMarginRad = 0.0872664626;

/// The default calibration of every joint of `model`: a converter of `bits` (1..24) spread linearly over
/// [range_min(i), range_max(i)] (count 0 at range_min), valid within [q_min - kAdcMarginRad, q_max +
/// kAdcMarginRad] of the model's joint limits. The limits are widened in the model's scalar M and then
/// rounded to S, so the firmware (M = S = float) and a PIL host (M = double, S = float) each get the window
/// they had before this function existed. Used by the firmware's default (firmware/app/config.hpp) and by the
/// calibration a PIL host sends (src/pil/pil_run.cpp).
template <typename S, int N, typename M>
AdcCalibration<S, N> default_calibration(const Model<M, N>& model, const VecN<S, N>& range_min,
                                         const VecN<S, N>& range_max, int bits) noexcept {
  AdcCalibration<S, N> c;
  const M margin = static_cast<M>(kAdcMarginRad);
  for (int i = 0; i < N; ++i) {
    const LinkParams<M>& l = model.link(i);
    c.joint[i] = linear_calibration<S>(range_min(i), range_max(i), bits, static_cast<S>(l.q_min - margin),
                                       static_cast<S>(l.q_max + margin));
  }
  return c;
}

}  // namespace ismc::drive
