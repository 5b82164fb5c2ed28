#pragma once
/// @file
/// Field checks of the target -> host messages: a frame with a good CRC and the right length can still carry
/// a value no firmware of this protocol sends (an infinite torque, a NaN duty, a state or fault off its list).
/// The host checks every field of every message it decodes with these before using it and refuses the frame
/// as a firmware fault naming the field (pil/pil_link.cpp; docs/pil.md, "What the host refuses").
/// MCU-safe: header-only, no heap, no exceptions.

#include <cmath>
#include <cstdint>

#include "ismc/core/status.hpp"
#include "ismc/link/messages.hpp"
#include "ismc/link/safety.hpp"

namespace ismc::link {

/// The first field of a message outside what the protocol allows: its name (nullptr: every field is valid),
/// the joint of a per-joint array (-1 otherwise) and, for a float, the value found.
struct FieldError {
  const char* field = nullptr;
  int joint = -1;
  float value = 0.0f;
  const char* expected = "a value on the protocol's list";
  explicit operator bool() const noexcept { return field != nullptr; }
};

namespace detail {
inline constexpr std::uint8_t kLastStatus = static_cast<std::uint8_t>(Status::invalid_parameter);
inline constexpr std::uint8_t kLastResult = static_cast<std::uint8_t>(Result::unknown_name);
inline constexpr std::uint8_t kLastState = static_cast<std::uint8_t>(SafetyState::running);

/// Every element finite and, when bounded, within [-bound, bound].
inline FieldError check_array(const char* name, const float (&a)[kJoints], float bound = 0.0f) noexcept {
  for (int i = 0; i < kJoints; ++i)
    if (!std::isfinite(a[i]) || (bound > 0.0f && !(std::fabs(a[i]) <= bound)))
      return {name, i, a[i], bound > 0.0f ? "a finite value in [-1, 1]" : "a finite value"};
  return {};
}
}  // namespace detail

/// pil_duties: duty finite in [-1, 1] (eq. (4.1) clips it there), tau, qd and s finite, state, fault and the
/// controller status on their lists.
inline FieldError check_fields(const PilDuties& d) noexcept {
  if (d.state > detail::kLastState) return {"state", -1, static_cast<float>(d.state)};
  if (d.fault >= kFaultCount) return {"fault", -1, static_cast<float>(d.fault)};
  if (d.status > detail::kLastStatus) return {"status", -1, static_cast<float>(d.status)};
  if (FieldError e = detail::check_array("duty", d.duty, 1.0f)) return e;
  if (FieldError e = detail::check_array("tau", d.tau)) return e;
  if (FieldError e = detail::check_array("qd", d.qd)) return e;
  if (FieldError e = detail::check_array("s", d.s)) return e;
  return {};
}

/// ack: result on its list, joint -1 or a joint of the protocol, status on its list.
inline FieldError check_fields(const Ack& a) noexcept {
  if (static_cast<std::uint8_t>(a.result) > detail::kLastResult)
    return {"result", -1, static_cast<float>(static_cast<std::uint8_t>(a.result))};
  if (a.joint < -1 || a.joint >= kJoints) return {"joint", -1, static_cast<float>(a.joint)};
  if (a.status > detail::kLastStatus) return {"status", -1, static_cast<float>(a.status)};
  return {};
}

/// hello_reply: board, cost unit, state and fault on their lists, the controller's name NUL-terminated and
/// printable. (Protocol version, joint count and the law's index are compared with what the host expects by
/// the caller.)
inline FieldError check_fields(const HelloReply& h) noexcept {
  if (h.board > 1) return {"board", -1, static_cast<float>(h.board)};
  if (static_cast<std::uint8_t>(h.cost_unit) > 1)
    return {"cost_unit", -1, static_cast<float>(static_cast<std::uint8_t>(h.cost_unit))};
  if (h.state > detail::kLastState) return {"state", -1, static_cast<float>(h.state)};
  if (h.fault >= kFaultCount) return {"fault", -1, static_cast<float>(h.fault)};
  bool ended = false;
  for (char c : h.controller) {
    if (c == '\0') ended = true;
    else if (ended || static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)
      return {"controller", -1, static_cast<float>(static_cast<unsigned char>(c)), "printable characters, NUL-padded"};
  }
  if (!ended) return {"controller", -1, 0.0f, "a NUL-terminated name"};
  return {};
}

/// fault_report: a fault other than none on the list, the state after a trip (disarmed), joint -1 or a joint,
/// the status on its list.
inline FieldError check_fields(const FaultReport& r) noexcept {
  if (r.fault == 0 || r.fault >= kFaultCount) return {"fault", -1, static_cast<float>(r.fault)};
  if (r.state != static_cast<std::uint8_t>(SafetyState::disarmed))
    return {"state", -1, static_cast<float>(r.state), "disarmed (0), the state after a trip"};
  if (r.joint < -1 || r.joint >= kJoints) return {"joint", -1, static_cast<float>(r.joint)};
  if (r.status > detail::kLastStatus) return {"status", -1, static_cast<float>(r.status)};
  return {};
}

/// counters: every field is a count (any u32); nothing to refuse.
inline FieldError check_fields(const Counters&) noexcept { return {}; }

}  // namespace ismc::link
