#pragma once
/// @file
/// What the board does each control sample (Section 5.2 and eq. (4.1)), once, for every user:
///
///   ADC counts -> angles (drive/adc.hpp) -> speed estimate (difference, Levant's differentiator or the
///     alpha-beta filter, then the low-pass; drive/velocity.hpp)
///     -> the law (any JointController; ISMC eq. (3.3)-(3.4) on the board)
///     -> duty d = u / u_s + qd / w_nl clipped to [-1, 1] (drive/motor_duty.hpp, eq. (4.1))
///     -> the fault rules and the safety gate (link/safety.hpp: sample_fault, trip, gate).
///
/// Two layers:
/// - Sensing<S, N>: the calibration and the speed estimator, usable alone. Counts in (from_counts, the board)
///   or angles in (from_angles, a simulator without a converter, with the simulator's optional ADC rounding
///   and one-sample delay). Speed either measured (the given speed passes, optionally low-passed) or from
///   the angles: their difference, Levant's differentiator or the alpha-beta filter (each optionally
///   low-passed).
/// - SamplePipeline<C>: Sensing + controller + motor line + the fault rules, gated through a
///   link::SafetyMonitor the caller owns. step() returns an Outcome; the caller reports a trip its own way
///   (the firmware sends a fault frame, a PIL host twin stops). An optional timing hook is called at the end
///   of each phase (the firmware's cost counters).
///
/// Users: firmware/app/firmware.hpp (Firmware::step is a thin wrapper: timing hook, PWM, fault report), the
/// host twin of processor-in-the-loop runs (src/pil/pil_run.cpp) and the simulator's sensor chain
/// (Sensing<double, N>). A simulation that claims to show the board runs this code.
///
/// A PIL host twin, which behaves as the firmware in PIL mode (Firmware::pil_sample) - it stops computing and
/// reports zero duty from the first fault on:
///
///     const Model<float, 6> model(iust6r::params<float>());   // the firmware's model; outlives the pipeline
///     pipeline::SamplePipeline<Law> pipe(model, params, calibration);
///     pipe.controller().set_torque_split(false);              // as on the target
///     pipe.configure(period_s, pipeline::SpeedMode::difference, cutoff_hz);
///     link::SafetyMonitor safety;                              // PIL mode: armed, then running; no link,
///     safety.rearm();                                          // so never poll() (no link timeout) and
///     safety.start(0, 1);                                      // the timeout value is never looked at
///     // each sample:
///     if (safety.outputs_enabled()) {                          // running: one step; else nothing is
///       const pipeline::Outcome o = pipe.step(counts, ref, safety);   // computed and the reply's duties
///       // reply: o.status, pipe.duty() (zero once o.tripped()),      // stay zero
///       // pipe.output().tau, pipe.input().qd, pipe.output().s; ++sample
///     }
///     // reply: safety.state(), safety.fault() (link::to_string(fault) names it)
/// The calibration is the one the host sends to a real target: drive::default_calibration(plant_model,
/// range_min, range_max, adc_bits) in float.
///
/// MCU-safe: header-only, no heap, no exceptions, no I/O; float on the firmware.

#include <cmath>
#include <cstdint>

#include "ismc/control/controller.hpp"
#include "ismc/core/status.hpp"
#include "ismc/core/types.hpp"
#include "ismc/drive/adc.hpp"
#include "ismc/drive/motor_duty.hpp"
#include "ismc/drive/velocity.hpp"
#include "ismc/link/safety.hpp"
#include "ismc/model/model.hpp"

namespace ismc::pipeline {

/// Where the joint speed comes from (drive/velocity.hpp): measured or difference.
using SpeedMode = drive::SpeedMode;

/// Calibration and speed estimator. Per sample, in this order:
///   1. angles: from counts through the calibration (counts outside a joint's window are a fault), or the
///      given angles, optionally rounded to the converter's count grid (set_angle_quantization);
///   2. speed (drive::VelocityEstimator): measured (given), difference (q_k - q_{k-1}) / T, Levant's
///      differentiator or the alpha-beta filter (drive/speed_estimators.hpp), then the optional first-order
///      low-pass qd_k = a qd_{k-1} + (1 - a) v_k, a = exp(-2 pi f_c T); the first
///      sample after reset() has speed 0 in difference mode, and passes unfiltered and seeds the filter;
///   3. angles-in path only: an optional one-sample delay (the caller sees the previous sample's q and qd;
///      the first sample sees its own).
/// These are the semantics of the simulator's own sensor chain (quantisation, measured or difference speed,
/// low-pass, delay; sim/sensors.hpp until the simulator switches to this class): Sensing<double, N>::
/// from_angles gives its numbers bit for bit (tests/pipeline/sensing_matches_sim_sensors_test.cpp), and
/// Sensing<float, N>::from_counts is the firmware's sensing.
///
/// A simulator builds it from its sensor options as that test does: per joint
///   cal.joint[i] = drive::linear_calibration<double>(range_min(i), range_max(i), bits, range_min(i), range_max(i));
///   Sensing<double, N> s(cal);
///   s.configure(T, mode, lowpass_hz, estimator_params);
///   s.set_angle_quantization(quantize ? bits : 0);
///   s.set_delay(delay_one_sample);
/// then each sample s.from_angles(q, qd, q_m, qd_m), and s.reset() at the start of a run.
template <typename S, int N> class Sensing {
 public:
  using Scalar = S;
  static constexpr int dof = N;
  using Vec = VecN<S, N>;
  using Calibration = drive::AdcCalibration<S, N>;

  Sensing() noexcept = default;
  explicit Sensing(const Calibration& cal) noexcept : cal_(cal) { update_count_speed(); }

  /// Parameters of the levant and alpha_beta speed modes (drive/speed_estimators.hpp).
  using EstimatorParams = drive::SpeedEstimatorParams<S, N>;

  /// Sample period T (> 0, s), speed mode, low-pass cutoff f_c (>= 0, Hz; 0 = no filter) and, for the levant
  /// and alpha_beta modes, the estimator's parameters. Returns false (and changes nothing) for a period or
  /// cutoff that is not finite or out of range or parameters the mode refuses. Resets the estimator.
  bool configure(S period_s, SpeedMode mode, S cutoff_hz, const EstimatorParams& params = EstimatorParams{}) noexcept {
    if (!vel_.configure(period_s, cutoff_hz, mode, params)) return false;
    update_count_speed();
    return true;
  }

  /// Angles-in path: round each given angle to the count grid of a converter of `bits` (1..24) through the
  /// calibration's offset and gain, clamped to counts 0..2^bits - 1 (a converter saturates; no window check).
  /// bits = 0 switches the rounding off (the default).
  void set_angle_quantization(int bits) noexcept {
    full_scale_ = bits > 0 ? S((std::uint32_t{1} << bits) - 1u) : S(0);
  }
  /// Angles-in path: the caller sees the previous sample's measurement (off by default).
  void set_delay(bool one_sample) noexcept { delay_ = one_sample; }

  /// Forgets the previous sample: the next one has no predecessor (speed 0 in difference mode) and seeds the
  /// filter. Configuration (calibration, period, mode, cutoff, quantisation, delay) is kept.
  void reset() noexcept { vel_.reset(); }

  /// Board path: angles from the counts, then the speed. Returns the first joint whose count is outside its
  /// calibrated window (q is then written only below that joint, qd not at all and the estimator keeps its
  /// state), or -1. In the angles-only modes qd is written; in measured mode qd holds the measured speed on entry
  /// and the (filtered) estimate on return.
  ///
  /// In float (the board) the difference mode takes the difference of the counts, an exact integer, times
  /// gain / T (one rounding, kept per joint), instead of the difference of two rounded angles: q_k - q_{k-1}
  /// in float loses up to an ulp of q (1e-7 rad), which 1/T = 1000 makes 1e-4 rad/s, and the ISMC correction's
  /// slope f_b / eps (eq. (3.4)) a torque of 0.05 % of the stall torque. Double keeps (q_k - q_{k-1}) / T.
  int from_counts(const std::uint16_t* counts, Vec& q, Vec& qd) noexcept {
    const int bad = cal_.to_angles(counts, q);
    if (bad >= 0) return bad;
    if constexpr (kCountDifference) {
      if (vel_.mode() == SpeedMode::difference) {
        Vec v;
        for (int i = 0; i < N; ++i)
          v(i) = S(static_cast<int>(counts[i]) - static_cast<int>(prev_counts_[i])) * count_speed_(i);
        for (int i = 0; i < N; ++i) prev_counts_[i] = counts[i];
        qd = vel_.update_difference(q, v);
        return bad;
      }
    }
    qd = vel_.update(q, qd);
    return bad;
  }

  /// Simulator path: the true angles and speed of the plant in, the measured (q_m, qd_m) out.
  void from_angles(const Vec& q, const Vec& qd, Vec& q_m, Vec& qd_m) noexcept {
    Vec qa = q;
    if (full_scale_ > S(0))
      for (int i = 0; i < N; ++i) qa(i) = quantize(i, q(i));
    const bool first = !vel_.primed();
    const Vec& v = vel_.update(qa, qd);
    if (delay_) {
      q_m = first ? qa : del_q_;
      qd_m = first ? v : del_qd_;
      del_q_ = qa;
      del_qd_ = v;
    } else {
      q_m = qa;
      qd_m = v;
    }
  }

  /// The ADC rounding of the angles-in path for joint i (set_angle_quantization must be on): the nearest
  /// count of the grid, clamped to 0..full scale, back to radians.
  S quantize(int i, S q) const noexcept {
    const drive::JointCalibration<S>& c = cal_.joint[i];
    S count = std::round((q - c.offset_rad) / c.gain_rad_per_count);
    count = count < S(0) ? S(0) : (count > full_scale_ ? full_scale_ : count);
    return c.offset_rad + count * c.gain_rad_per_count;
  }

  const Calibration& calibration() const noexcept { return cal_; }
  void set_calibration(const Calibration& cal) noexcept {
    cal_ = cal;
    update_count_speed();
  }
  /// Replaces joint i's calibration (0 <= i < N; the caller checks it first, JointCalibration::check()).
  void set_joint_calibration(int i, const drive::JointCalibration<S>& c) noexcept {
    cal_.joint[i] = c;
    update_count_speed();
  }

  const drive::VelocityEstimator<S, N>& velocity() const noexcept { return vel_; }
  S period() const noexcept { return vel_.period(); }
  SpeedMode mode() const noexcept { return vel_.mode(); }
  /// The low-pass coefficient a (0 without a filter).
  S coefficient() const noexcept { return vel_.coefficient(); }
  /// The last speed estimate (before any delay).
  const Vec& speed() const noexcept { return vel_.speed(); }

 private:
  /// The board's difference of counts (from_counts); double keeps the difference of angles.
  static constexpr bool kCountDifference = sizeof(S) <= 4;
  void update_count_speed() noexcept {
    for (int i = 0; i < N; ++i) count_speed_(i) = cal_.joint[i].gain_rad_per_count / vel_.period();
  }

  Calibration cal_{};
  drive::VelocityEstimator<S, N> vel_;
  Vec count_speed_ = Vec::Zero();  ///< gain / T per joint (rad/s per count)
  std::uint16_t prev_counts_[N] = {};
  S full_scale_ = S(0);
  bool delay_ = false;
  Vec del_q_ = Vec::Zero(), del_qd_ = Vec::Zero();
};

/// The reference of one sample.
template <typename S, int N> struct Reference {
  VecN<S, N> q = VecN<S, N>::Zero();    ///< desired angles (rad)
  VecN<S, N> qd = VecN<S, N>::Zero();   ///< desired speeds (rad/s)
  VecN<S, N> qdd = VecN<S, N>::Zero();  ///< desired accelerations (rad/s^2)
};

/// The end of a phase of step(), for the timing hook.
enum class Phase : std::uint8_t {
  sensed = 0,      ///< counts -> angles -> speed done
  controlled = 1,  ///< the law done (or skipped)
  gated = 2,       ///< duty, fault rules and safety gate done
};

/// The default timing hook: nothing.
struct NoTiming {
  constexpr void operator()(Phase) const noexcept {}
};

/// What one step() did.
struct Outcome {
  Status status = Status::ok;             ///< the controller's status (ok when it did not run)
  int bad_joint = -1;                     ///< first joint whose count was outside its window, or -1
  drive::DutyResult duty{};               ///< what the eq. (4.1) conversion found (saturation, non-finite)
  link::Fault fault = link::Fault::none;  ///< the fault this sample tripped, or none
  bool ran = false;                       ///< the controller ran: outputs enabled and every count valid
  bool tripped() const noexcept { return fault != link::Fault::none; }
};

/// Sensing + controller + motor line + fault rules + safety gate. The controller refers to `model` (the
/// same Model as the caller's, no copy), which must outlive the pipeline.
template <JointController C> class SamplePipeline {
 public:
  using Controller = C;
  using Scalar = typename C::Scalar;
  static constexpr int dof = C::dof;
  using S = Scalar;
  static constexpr int N = dof;
  using Vec = VecN<S, N>;
  using Reference = pipeline::Reference<S, N>;
  /// Parameters of the levant and alpha_beta speed modes.
  using EstimatorParams = drive::SpeedEstimatorParams<S, N>;

  SamplePipeline(const Model<S, N>& model, const typename C::Params& params,
                 const drive::AdcCalibration<S, N>& cal)
      : ctrl_(model, params), motor_(drive::MotorLine<S, N>::from_model(model)), sensing_(cal) {}
  /// A temporary model would dangle: the controller keeps a reference.
  SamplePipeline(Model<S, N>&&, const typename C::Params&, const drive::AdcCalibration<S, N>&) = delete;

  /// Sample period, speed mode, cutoff and estimator parameters (Sensing::configure); the controller's dt
  /// follows the period.
  bool configure(S period_s, SpeedMode mode, S cutoff_hz,
                 const drive::SpeedEstimatorParams<S, N>& params = drive::SpeedEstimatorParams<S, N>{}) noexcept {
    if (!sensing_.configure(period_s, mode, cutoff_hz, params)) return false;
    in_.dt = period_s;
    return true;
  }

  /// Start of a run: the estimator forgets the previous sample, the controller its state.
  void reset() noexcept {
    sensing_.reset();
    ctrl_.reset();
  }

  /// One sample: counts (N of them) and the reference in; duties in duty(), zero unless `safety` is running.
  /// 1. Sensing::from_counts (difference mode: the speed from the angles; measured mode: the speed given to
  ///    set_measured_speed() before the step, through the optional low-pass);
  /// 2. the law, only while the outputs are enabled and every count was valid (else a zero output);
  /// 3. duty of eq. (4.1) from the torque and the speed estimate;
  /// 4. the fault of the sample (link::sample_fault: ADC range, controller status, finiteness) trips
  ///    `safety` unless it is already disarmed, and is returned in Outcome::fault;
  /// 5. safety.gate(): every duty zero unless running.
  /// timing(Phase) is called at the end of each phase.
  template <typename Timing = NoTiming>
  Outcome step(const std::uint16_t* counts, const Reference& ref, link::SafetyMonitor& safety,
               Timing&& timing = Timing{}) noexcept {
    const int bad = sensing_.from_counts(counts, in_.q, in_.qd);
    timing(Phase::sensed);
    const bool ran = safety.outputs_enabled() && bad < 0;
    Status st = Status::ok;
    if (ran) {
      in_.q_des = ref.q;
      in_.qd_des = ref.qd;
      in_.qdd_des = ref.qdd;
      st = ctrl_.update(in_, out_);
    } else {
      out_.set_zero();
    }
    timing(Phase::controlled);
    const drive::DutyResult dr = drive::torque_to_duty(motor_, out_.tau, in_.qd, duty_);
    link::Fault f = link::sample_fault(bad < 0, st, dr.ok());
    if (f != link::Fault::none && safety.state() != link::SafetyState::disarmed)
      safety.trip(f);
    else
      f = link::Fault::none;
    safety.gate(duty_.data(), N);
    timing(Phase::gated);
    return Outcome{st, bad, dr, f, ran};
  }

  /// Measured speed mode only: the speed the next step() passes to Sensing::from_counts.
  void set_measured_speed(const Vec& qd) noexcept { in_.qd = qd; }

  const ControlInput<S, N>& input() const noexcept { return in_; }
  const ControlOutput<S, N>& output() const noexcept { return out_; }
  /// The duties of the last step, after the gate (what the output stage applies).
  const Vec& duty() const noexcept { return duty_; }
  const C& controller() const noexcept { return ctrl_; }
  C& controller() noexcept { return ctrl_; }
  const Sensing<S, N>& sensing() const noexcept { return sensing_; }
  Sensing<S, N>& sensing() noexcept { return sensing_; }
  const drive::MotorLine<S, N>& motor() const noexcept { return motor_; }
  /// The model the controller and the motor line were built from.
  const Model<S, N>& model() const noexcept { return ctrl_.nominal(); }

 private:
  C ctrl_;
  drive::MotorLine<S, N> motor_;
  Sensing<S, N> sensing_;
  ControlInput<S, N> in_;
  ControlOutput<S, N> out_;
  Vec duty_ = Vec::Zero();
};

}  // namespace ismc::pipeline
