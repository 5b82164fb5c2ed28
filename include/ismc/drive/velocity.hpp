#pragma once
/// @file
/// Joint speed estimate, the one implementation of it (the firmware, a PIL host twin and the simulator's
/// sensor chain use it through pipeline::Sensing, pipeline/sample_pipeline.hpp). The raw speed v_k is either
/// - difference: as the paper's board computed it (Section 5.2), the difference of two consecutive samples
///   of the measured angles over the sample time, v_k = (q_k - q_{k-1}) / T; the first sample after reset()
///   has no predecessor and gives 0;
/// - measured: a given speed (a simulator's true speed, a tachometer) passes through;
/// - levant: Levant's robust exact differentiator of order 1 or 2 of the measured angles;
/// - alpha_beta: the alpha-beta filter of the measured angles (both in drive/speed_estimators.hpp, with
///   their parameters SpeedEstimatorParams; 0 at the first sample after reset(), as difference).
/// Then an optional first-order low-pass filter, discretised exactly for an input held over the period,
///   qd_k = a qd_{k-1} + (1 - a) v_k,   a = exp(-2 pi f_c T)   (f_c = 0: no filter, qd_k = v_k);
/// the first sample after reset() passes v_0 unfiltered and seeds the filter.
///
/// Rounding: in float the difference is (q_k - q_{k-1}) * (1/T) with 1/T computed by configure() (a
/// soft-float division costs the Cortex-M3 about a hundred instructions per joint); in double it is
/// (q_k - q_{k-1}) / T, the host simulator's arithmetic. The coefficient a is computed in double and rounded
/// to S once, so the host and the target (different libm) get the same a.
/// Cost per sample on the board: N subtractions and multiplications, plus 3N operations with the filter; no
/// division, no exp (levant and alpha_beta: drive/speed_estimators.hpp).
///
/// MCU-safe: header-only, no heap, no exceptions.

#include <cmath>
#include <cstdint>

#include "ismc/core/types.hpp"
#include "ismc/drive/speed_estimators.hpp"

namespace ismc::drive {

/// Where the joint speed comes from (the numbers are the link's, link::SetSensing).
enum class SpeedMode : std::uint8_t {
  measured = 0,    ///< the given speed passes through (optionally low-passed)
  difference = 1,  ///< (q_k - q_{k-1}) / T of the measured angles, as the paper's board (Section 5.2)
  levant = 2,      ///< Levant's robust exact differentiator of the measured angles (order 1 or 2)
  alpha_beta = 3,  ///< the alpha-beta filter of the measured angles
};
inline constexpr int kSpeedModeCount = 4;

/// The scenario keyword of a mode (sensors.velocity): true, difference, levant, alpha_beta.
constexpr const char* to_string(SpeedMode m) noexcept {
  switch (m) {
    case SpeedMode::measured: return "true";
    case SpeedMode::difference: return "difference";
    case SpeedMode::levant: return "levant";
    case SpeedMode::alpha_beta: return "alpha_beta";
  }
  return "unknown";
}

template <typename S, int N> class VelocityEstimator {
 public:
  using Vec = VecN<S, N>;

  using Params = SpeedEstimatorParams<S, N>;

  /// Sample period T (> 0, s), cutoff f_c (>= 0, Hz), mode and, for levant and alpha_beta, the estimator's
  /// parameters. Returns false (and changes nothing) for a period or cutoff that is not finite or out of
  /// range, an unknown mode, or parameters of the chosen estimator that are not valid. Resets the estimator.
  bool configure(S period_s, S cutoff_hz, SpeedMode mode = SpeedMode::difference,
                 const Params& params = Params{}) noexcept {
    if (!(period_s > S(0)) || !std::isfinite(period_s) || !(cutoff_hz >= S(0)) || !std::isfinite(cutoff_hz))
      return false;
    if (static_cast<int>(mode) >= kSpeedModeCount) return false;
    if (mode == SpeedMode::levant) {
      LevantDifferentiator<S, N> l;
      if (!l.configure(period_s, params.levant_order, params.levant_L, params.levant_lambda,
                       params.levant_discretization))
        return false;
      levant_ = l;
    } else if (mode == SpeedMode::alpha_beta) {
      AlphaBetaFilter<S, N> ab;
      if (!ab.configure(period_s, params.alpha, params.beta)) return false;
      alpha_beta_ = ab;
    }
    period_ = period_s;
    inv_period_ = S(1) / period_s;
    mode_ = mode;
    filtered_ = cutoff_hz > S(0);
    a_ = filtered_ ? static_cast<S>(std::exp(-2.0 * 3.14159265358979323846 * static_cast<double>(cutoff_hz) *
                                             static_cast<double>(period_s)))
                   : S(0);
    reset();
    return true;
  }

  /// Forgets the previous sample (configuration is kept).
  void reset() noexcept {
    primed_ = false;
    qd_.setZero();
    levant_.reset();
    alpha_beta_.reset();
  }

  /// One sample in an angles-only mode (difference, levant, alpha_beta): the measured angles in, the speed
  /// estimate out (also kept as speed()).
  const Vec& update(const Vec& q) noexcept { return update(q, qd_); }

  /// One sample: the measured angles and, in measured mode, the measured speed (ignored in the other
  /// modes) in; the estimate out.
  const Vec& update(const Vec& q, const Vec& qd_measured) noexcept {
    // if/else rather than ?: so that no temporary vector is copied on the Cortex-M3.
    if (mode_ == SpeedMode::levant || mode_ == SpeedMode::alpha_beta) {
      const Vec& v = mode_ == SpeedMode::levant ? levant_.update(q) : alpha_beta_.update(q);
      if (filtered_ && primed_)
        qd_ = a_ * qd_ + (S(1) - a_) * v;
      else
        qd_ = v;
    } else if (mode_ == SpeedMode::difference) {
      if (primed_) {
        const Vec v = difference(q);
        if (filtered_)
          qd_ = a_ * qd_ + (S(1) - a_) * v;  // coefficient-wise: each qd_(i) is read before it is written
        else
          qd_ = v;
      } else {
        qd_.setZero();
      }
    } else if (filtered_ && primed_) {
      qd_ = a_ * qd_ + (S(1) - a_) * qd_measured;
    } else {
      qd_ = qd_measured;
    }
    prev_ = q;
    primed_ = true;
    return qd_;
  }

  /// Difference mode with the raw difference given: v_k computed by the caller (the board's sensing takes it
  /// from the ADC counts, pipeline/sample_pipeline.hpp), then the optional low-pass as update(). The first
  /// sample after reset() has speed 0. Precondition: mode() == difference.
  const Vec& update_difference(const Vec& q, const Vec& v) noexcept {
    if (primed_)
      qd_ = filtered_ ? Vec(a_ * qd_ + (S(1) - a_) * v) : v;
    else
      qd_.setZero();
    prev_ = q;
    primed_ = true;
    return qd_;
  }

  const Vec& speed() const noexcept { return qd_; }
  /// The filter coefficient a (0 without a filter).
  S coefficient() const noexcept { return a_; }
  S period() const noexcept { return period_; }
  SpeedMode mode() const noexcept { return mode_; }
  /// Whether a sample has been seen since reset() (the next difference has a predecessor).
  bool primed() const noexcept { return primed_; }
  /// The differentiator (levant mode; its acceleration() is the order-2 estimate of qdd).
  const LevantDifferentiator<S, N>& levant() const noexcept { return levant_; }
  const AlphaBetaFilter<S, N>& alpha_beta() const noexcept { return alpha_beta_; }

 private:
  static constexpr bool kReciprocalPeriod = sizeof(S) <= 4;

  Vec difference(const Vec& q) const noexcept {
    if constexpr (kReciprocalPeriod)
      return (q - prev_) * inv_period_;
    else
      return (q - prev_) / period_;
  }

  S period_ = S(1e-3);
  S inv_period_ = S(1000);
  S a_ = S(0);
  SpeedMode mode_ = SpeedMode::difference;
  bool filtered_ = false;
  bool primed_ = false;
  Vec prev_ = Vec::Zero();
  Vec qd_ = Vec::Zero();
  LevantDifferentiator<S, N> levant_;
  AlphaBetaFilter<S, N> alpha_beta_;
};

}  // namespace ismc::drive
