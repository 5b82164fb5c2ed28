#pragma once
/// @file
/// Closed-loop metrics, accumulated sample by sample without allocation (docs/metrics.md):
/// per joint max |u|, max |correction|, max and RMS joint error, chattering index, fraction of samples at an
/// eq. (4.1) bound; end effector max, RMS and final position error; energy integrals of |u . qd| and |u|^2.
/// A time window [window_start, window_end] restricts the DLCC criteria (first bound touch, max path error).

#include <cmath>
#include <limits>

#include "ismc/core/types.hpp"

namespace ismc {

template <typename S, int N> struct Metrics {
  VecN<S, N> max_abs_torque = VecN<S, N>::Zero();      ///< max_k |u_cmd,i| (N m): the controller's command
  VecN<S, N> max_abs_applied = VecN<S, N>::Zero();     ///< max_k |u_i| after the eq. (4.1) clip (N m)
  VecN<S, N> max_abs_correction = VecN<S, N>::Zero();  ///< max_k |tau_corr,i| (N m)
  /// Total variation of the command per second: sum_k |u_cmd,i(k) - u_cmd,i(k-1)| / duration (N m/s).
  VecN<S, N> chattering_index = VecN<S, N>::Zero();
  VecN<S, N> max_joint_error = VecN<S, N>::Zero();     ///< max_k |q_i - q_des,i| (rad)
  VecN<S, N> rms_joint_error = VecN<S, N>::Zero();     ///< rad
  VecN<S, N> saturated_fraction = VecN<S, N>::Zero();  ///< fraction of samples with u_cmd at or beyond a bound
  S max_ee_error = S(0);      ///< max_k |p(q) - p_des| (m)
  S rms_ee_error = S(0);      ///< m
  S final_ee_error = S(0);    ///< at the last sample (m)
  S energy_abs_power = S(0);  ///< integral of sum_i |u_i qd_i| dt (J), applied torque
  S energy_torque_sq = S(0);  ///< integral of sum_i u_i^2 dt (N^2 m^2 s), applied torque
  S duration = S(0);          ///< s
  long samples = 0;

  // Inside the window only (the DLCC criteria of Section 4).
  S window_start = S(0), window_end = std::numeric_limits<S>::infinity();
  S window_max_ee_error = S(0);  ///< m
  S window_max_ee_error_time = S(0);  ///< s
  int first_bound_joint = -1;    ///< joint (0-based) whose command first reached an eq. (4.1) bound, or -1
  S first_bound_time = S(0);     ///< s
  bool first_bound_upper = false;  ///< which bound: upper (true) or lower
};

template <typename S, int N> class MetricsAccumulator {
 public:
  MetricsAccumulator(S window_start = S(0), S window_end = std::numeric_limits<S>::infinity()) {
    m_.window_start = window_start;
    m_.window_end = window_end;
  }

  /// One sample at time t: command, applied torque, correction, joint error, true speed, tool error (m),
  /// and whether each joint's command is at or beyond its lower/upper eq. (4.1) bound.
  void add(S t, const VecN<S, N>& u_cmd, const VecN<S, N>& u, const VecN<S, N>& corr, const VecN<S, N>& e,
           const VecN<S, N>& qd, S ee_error, const VecN<S, N>& lower, const VecN<S, N>& upper, S dt) noexcept {
    m_.max_abs_torque = m_.max_abs_torque.cwiseMax(u_cmd.cwiseAbs());
    m_.max_abs_applied = m_.max_abs_applied.cwiseMax(u.cwiseAbs());
    m_.max_abs_correction = m_.max_abs_correction.cwiseMax(corr.cwiseAbs());
    if (m_.samples > 0) tv_ += (u_cmd - prev_u_).cwiseAbs();
    prev_u_ = u_cmd;
    m_.max_joint_error = m_.max_joint_error.cwiseMax(e.cwiseAbs());
    e2_ += e.cwiseAbs2();
    const bool in_window = t >= m_.window_start - S(1e-12) && t <= m_.window_end + S(1e-12);
    for (int i = 0; i < N; ++i) {
      const bool lo = u_cmd(i) <= lower(i), hi = u_cmd(i) >= upper(i);
      if (lo || hi) {
        sat_(i) += S(1);
        if (in_window && m_.first_bound_joint < 0) {
          m_.first_bound_joint = i;
          m_.first_bound_time = t;
          m_.first_bound_upper = hi;
        }
      }
    }
    if (ee_error > m_.max_ee_error) m_.max_ee_error = ee_error;
    if (in_window && ee_error > m_.window_max_ee_error) {
      m_.window_max_ee_error = ee_error;
      m_.window_max_ee_error_time = t;
    }
    ee2_ += ee_error * ee_error;
    m_.final_ee_error = ee_error;
    // Rectangle rule with the torque held over the period that starts at this sample.
    m_.energy_abs_power += u.cwiseProduct(qd).cwiseAbs().sum() * dt;
    m_.energy_torque_sq += u.squaredNorm() * dt;
    ++m_.samples;
    m_.duration = t;
  }

  /// The metrics so far (RMS values and rates computed on the fly).
  Metrics<S, N> result() const noexcept {
    Metrics<S, N> r = m_;
    const S n = S(m_.samples > 0 ? m_.samples : 1);
    r.rms_joint_error = (e2_ / n).cwiseSqrt();
    r.rms_ee_error = std::sqrt(ee2_ / n);
    r.saturated_fraction = sat_ / n;
    r.chattering_index = m_.duration > S(0) ? VecN<S, N>(tv_ / m_.duration) : VecN<S, N>::Zero();
    return r;
  }

 private:
  Metrics<S, N> m_{};
  VecN<S, N> tv_ = VecN<S, N>::Zero(), prev_u_ = VecN<S, N>::Zero(), e2_ = VecN<S, N>::Zero();
  VecN<S, N> sat_ = VecN<S, N>::Zero();
  S ee2_ = S(0);
};

}  // namespace ismc
