#pragma once
/// @file
/// The firmware's safety state machine (docs/firmware-protocol.md, "Safety"). Three states:
///
///   disarmed --rearm--> armed --start--> running
///      ^                  |                 |
///      +------ trip(fault) or stop ---------+
///
/// Only `running` lets the controller's duties through; in every other state the outputs are zero. A trip
/// (stop command, link timeout, ADC reading outside the calibrated range, non-finite control value,
/// controller status error, a refused parameter, a missed sample deadline, a watchdog reset) drops to
/// `disarmed` from any state and latches the first fault; nothing but an explicit rearm() leaves
/// `disarmed`, and rearm() never starts the outputs by itself (start() is a second, separate command).
/// Pure logic with no hardware access: the firmware feeds it the time and the events, the host tests it (and
/// a PIL host twin runs one of its own, pipeline/sample_pipeline.hpp).
/// MCU-safe: header-only, no heap, no exceptions.

#include <cstdint>

#include "ismc/core/status.hpp"

namespace ismc::link {

enum class SafetyState : std::uint8_t {
  disarmed = 0,  ///< outputs zero; a fault may be latched; waits for rearm
  armed = 1,     ///< outputs zero; waits for start
  running = 2,   ///< outputs follow the controller
};

/// Why the outputs went to zero (wire values of the protocol; keep them stable).
enum class Fault : std::uint8_t {
  none = 0,
  stop_command = 1,       ///< the host sent stop
  link_timeout = 2,       ///< no valid frame for longer than the configured timeout while running
  adc_range = 3,          ///< an ADC reading outside its joint's calibrated count range
  non_finite = 4,         ///< a non-finite angle, speed, torque or duty
  controller_status = 5,  ///< the controller's update returned a status other than ok
  parameter_refused = 6,  ///< a parameter or configuration from the link failed validation
  deadline_miss = 7,      ///< a control sample started more than one period late
  watchdog_reset = 8,     ///< the last reset came from the watchdog (a hung loop)
};
inline constexpr int kFaultCount = 9;

/// The fault's name, the one list of them: the PIL summary's `fault` and `firmware.faults` keys
/// (docs/pil.md) and the firmware's documentation use these words. "unknown" for a value off the list.
constexpr const char* to_string(Fault f) noexcept {
  switch (f) {
    case Fault::none: return "none";
    case Fault::stop_command: return "stop_command";
    case Fault::link_timeout: return "link_timeout";
    case Fault::adc_range: return "adc_range";
    case Fault::non_finite: return "non_finite";
    case Fault::controller_status: return "controller_status";
    case Fault::parameter_refused: return "parameter_refused";
    case Fault::deadline_miss: return "deadline_miss";
    case Fault::watchdog_reset: return "watchdog_reset";
  }
  return "unknown";
}

constexpr const char* to_string(SafetyState s) noexcept {
  switch (s) {
    case SafetyState::disarmed: return "disarmed";
    case SafetyState::armed: return "armed";
    case SafetyState::running: return "running";
  }
  return "unknown";
}

/// The fault a control sample raises, checked in this order: ADC range, then the controller's status (a
/// non-finite input or output is reported by the controller as non_finite_input / non_finite_output and
/// mapped to Fault::non_finite), then the finiteness of the duties. Fault::none when the sample is good.
constexpr Fault sample_fault(bool counts_in_range, Status controller_status, bool duties_finite) noexcept {
  if (!counts_in_range) return Fault::adc_range;
  if (controller_status == Status::non_finite_input || controller_status == Status::non_finite_output)
    return Fault::non_finite;
  if (controller_status != Status::ok) return Fault::controller_status;
  if (!duties_finite) return Fault::non_finite;
  return Fault::none;
}

class SafetyMonitor {
 public:
  SafetyState state() const noexcept { return state_; }
  /// The first fault since the last rearm (none if there was none).
  Fault fault() const noexcept { return fault_; }
  bool outputs_enabled() const noexcept { return state_ == SafetyState::running; }
  /// How many times each fault tripped (including trips while already disarmed).
  std::uint32_t trips(Fault f) const noexcept { return trips_[static_cast<int>(f) % kFaultCount]; }
  std::uint32_t total_trips() const noexcept {
    std::uint32_t t = 0;
    for (int i = 1; i < kFaultCount; ++i) t += trips_[i];
    return t;
  }

  /// disarmed -> armed; clears the latched fault. Refused (false) while running; a no-op when armed.
  bool rearm() noexcept {
    if (state_ == SafetyState::running) return false;
    state_ = SafetyState::armed;
    fault_ = Fault::none;
    return true;
  }

  /// armed -> running, with a link timeout of timeout_ms (> 0) counted from now_ms. Refused (false) in
  /// any other state or with a zero timeout (the timeout cannot be switched off).
  bool start(std::uint32_t now_ms, std::uint32_t timeout_ms) noexcept {
    if (state_ != SafetyState::armed || timeout_ms == 0) return false;
    state_ = SafetyState::running;
    timeout_ms_ = timeout_ms;
    last_frame_ms_ = now_ms;
    return true;
  }

  /// Any state -> disarmed. The first fault since the last rearm stays latched; later ones are counted.
  void trip(Fault f) noexcept {
    if (f == Fault::none) return;
    ++trips_[static_cast<int>(f) % kFaultCount];
    if (fault_ == Fault::none) fault_ = f;
    state_ = SafetyState::disarmed;
  }
  void stop() noexcept { trip(Fault::stop_command); }

  /// A valid, in-sequence frame arrived at now_ms: the link is alive.
  void link_alive(std::uint32_t now_ms) noexcept { last_frame_ms_ = now_ms; }

  /// Trips on a link timeout (running only); true if it tripped now. Wrap-safe in now_ms.
  bool poll(std::uint32_t now_ms) noexcept {
    if (state_ != SafetyState::running) return false;
    if (now_ms - last_frame_ms_ <= timeout_ms_) return false;
    trip(Fault::link_timeout);
    return true;
  }

  /// Zeroes the n duties unless running (what the output stage applies, whatever the controller said).
  template <typename T> void gate(T* duty, int n) const noexcept {
    if (outputs_enabled()) return;
    for (int i = 0; i < n; ++i) duty[i] = T(0);
  }

 private:
  SafetyState state_ = SafetyState::disarmed;
  Fault fault_ = Fault::none;
  std::uint32_t timeout_ms_ = 0;
  std::uint32_t last_frame_ms_ = 0;
  std::uint32_t trips_[kFaultCount] = {};
};

}  // namespace ismc::link
