#pragma once
/// @file
/// Joint speed from the measured angles, as the paper's board computed it (Section 5.2): the difference of
/// two consecutive samples over the sample time,
///   v_k = (q_k - q_{k-1}) / T,
/// then an optional first-order low-pass filter, discretised exactly for an input held over the period,
///   qd_k = a qd_{k-1} + (1 - a) v_k,   a = exp(-2 pi f_c T)   (f_c = 0: no filter, qd_k = v_k).
/// The first sample after reset() has no predecessor: its speed is 0 and it seeds the filter. This is the
/// same chain as the simulator's sensor model (sim/sensors.hpp with velocity_from_difference and
/// lowpass_cutoff_hz), so a PIL run and the host simulation see the same speeds up to rounding.
/// Cost per sample: N subtractions and multiplications (1/T is precomputed), plus 3N operations with the
/// filter; no division, no exp (a is computed by configure()).

#include <cmath>

#include "ismc/core/types.hpp"

namespace ismc::drive {

template <typename S, int N> class VelocityEstimator {
 public:
  /// Sample period T (> 0, s) and cutoff f_c (>= 0, Hz). Returns false (and changes nothing) otherwise.
  bool configure(S period_s, S cutoff_hz) noexcept {
    if (!(period_s > S(0)) || !std::isfinite(period_s) || !(cutoff_hz >= S(0)) || !std::isfinite(cutoff_hz))
      return false;
    inv_period_ = S(1) / period_s;
    filtered_ = cutoff_hz > S(0);
    // In double, then rounded: the host and the target (different libm) get the same coefficient.
    a_ = filtered_ ? static_cast<S>(std::exp(-2.0 * 3.14159265358979323846 * static_cast<double>(cutoff_hz) *
                                             static_cast<double>(period_s)))
                   : S(0);
    reset();
    return true;
  }

  void reset() noexcept {
    primed_ = false;
    qd_.setZero();
  }

  /// One sample: the measured angles in, the speed estimate out (also kept as speed()).
  const VecN<S, N>& update(const VecN<S, N>& q) noexcept {
    if (primed_) {
      const VecN<S, N> v = (q - prev_) * inv_period_;
      qd_ = filtered_ ? VecN<S, N>(a_ * qd_ + (S(1) - a_) * v) : v;
    } else {
      qd_.setZero();
      primed_ = true;
    }
    prev_ = q;
    return qd_;
  }

  const VecN<S, N>& speed() const noexcept { return qd_; }
  /// The filter coefficient a (0 without a filter).
  S coefficient() const noexcept { return a_; }

 private:
  S inv_period_ = S(1000);
  S a_ = S(0);
  bool filtered_ = false;
  bool primed_ = false;
  VecN<S, N> prev_ = VecN<S, N>::Zero();
  VecN<S, N> qd_ = VecN<S, N>::Zero();
};

}  // namespace ismc::drive
