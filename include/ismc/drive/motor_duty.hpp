#pragma once
/// @file
/// Torque to PWM duty through the motor line of eq. (4.1). A DC motor driven at duty d in [-1, 1] (the
/// H-bridge's sign and the PWM's ratio) gives, at joint speed qd, the torque
///   u = u_s (d - qd / w_nl),
/// whose extremes d = +-1 are the bounds u_max, u_min of eq. (4.1). Solved for the duty:
///   d = u / u_s + qd / w_nl,   clipped to [-1, 1]
/// (the clip is exactly the torque limit of eq. (4.1) at that speed). u_s is the stall torque and w_nl the
/// no-load speed at the joint (LinkParams::stall_torque, no_load_speed; Table 4 for the 6R arm). A joint
/// without a motor (infinite u_s) gets duty 0.
/// Per joint: two multiplications and an add (the reciprocals are precomputed), no division.

#include <cmath>
#include <cstdint>

#include "ismc/core/fast_math.hpp"
#include "ismc/core/types.hpp"
#include "ismc/model/model.hpp"

namespace ismc::drive {

template <typename S, int N> struct MotorLine {
  VecN<S, N> stall_torque = VecN<S, N>::Zero();    ///< u_s (N m), 0 for a joint without motor
  VecN<S, N> no_load_speed = VecN<S, N>::Zero();   ///< w_nl (rad/s), 0 for a joint without motor
  VecN<S, N> inv_stall_torque = VecN<S, N>::Zero();
  VecN<S, N> inv_no_load_speed = VecN<S, N>::Zero();

  static MotorLine from_model(const Model<S, N>& m) noexcept {
    MotorLine l;
    for (int i = 0; i < N; ++i) {
      const LinkParams<S>& k = m.link(i);
      if (!k.has_motor()) continue;
      l.stall_torque(i) = k.stall_torque;
      l.no_load_speed(i) = k.no_load_speed;
      l.inv_stall_torque(i) = S(1) / k.stall_torque;
      l.inv_no_load_speed(i) = S(1) / k.no_load_speed;
    }
    return l;
  }
};

/// What torque_to_duty found.
struct DutyResult {
  std::uint32_t saturated = 0;  ///< bit i: joint i's duty was clipped to +-1 (the eq. (4.1) bound binds)
  int non_finite_joint = -1;    ///< first joint whose torque or speed was not finite (its duty is 0), or -1
  bool ok() const noexcept { return non_finite_joint < 0; }
};

/// d_i = u_i / u_s,i + qd_i / w_nl,i clipped to [-1, 1]; a non-finite input gives duty 0 and is reported.
template <typename S, int N>
DutyResult torque_to_duty(const MotorLine<S, N>& m, const VecN<S, N>& tau, const VecN<S, N>& qd,
                          VecN<S, N>& duty) noexcept {
  DutyResult r;
  for (int i = 0; i < N; ++i) {
    const S d = tau(i) * m.inv_stall_torque(i) + qd(i) * m.inv_no_load_speed(i);
    // Finiteness and the clip from the bits (math::is_finite, math::clip_unit): the same decisions as
    // isfinite(d) and d > 1, d < -1, without four soft-float comparisons per joint on the Cortex-M3.
    if (!math::is_finite(d)) {
      duty(i) = S(0);
      if (r.non_finite_joint < 0) r.non_finite_joint = i;
      continue;
    }
    bool clipped = false;
    duty(i) = math::clip_unit(d, clipped);
    if (clipped) r.saturated |= std::uint32_t{1} << i;
  }
  return r;
}

/// The motor's torque at duty d and joint speed qd: u = u_s (d - qd / w_nl) (what the plant receives; the
/// host side of a PIL run applies the firmware's duties through it).
template <typename S, int N>
VecN<S, N> duty_to_torque(const MotorLine<S, N>& m, const VecN<S, N>& duty, const VecN<S, N>& qd) noexcept {
  VecN<S, N> u;
  for (int i = 0; i < N; ++i) u(i) = m.stall_torque(i) * (duty(i) - qd(i) * m.inv_no_load_speed(i));
  return u;
}

}  // namespace ismc::drive
