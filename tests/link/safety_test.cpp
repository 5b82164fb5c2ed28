// The safety state machine: outputs only in `running`, every fault drops to zero duty and stays there until
// an explicit rearm (and a separate start), the first fault is latched, the link timeout is exact and
// wrap-safe, and the sample checks map to the documented faults in the documented order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "ismc/link/safety.hpp"

namespace ismc::link {
namespace {

constexpr Fault kTrippingFaults[] = {Fault::stop_command,      Fault::link_timeout,      Fault::adc_range,
                                     Fault::non_finite,        Fault::controller_status, Fault::parameter_refused,
                                     Fault::deadline_miss,     Fault::watchdog_reset};

bool all_zero(const float (&d)[6]) {
  for (float v : d)
    if (v != 0.0f) return false;
  return true;
}

TEST(Safety, StartsDisarmedAndNeedsRearmThenStart) {
  SafetyMonitor s;
  EXPECT_EQ(s.state(), SafetyState::disarmed);
  EXPECT_FALSE(s.outputs_enabled());
  EXPECT_FALSE(s.start(0, 100));  // not armed
  EXPECT_TRUE(s.rearm());
  EXPECT_EQ(s.state(), SafetyState::armed);
  EXPECT_FALSE(s.outputs_enabled());  // rearm alone never drives the outputs
  EXPECT_FALSE(s.start(0, 0));        // the link timeout cannot be switched off
  EXPECT_TRUE(s.start(0, 100));
  EXPECT_TRUE(s.outputs_enabled());
  EXPECT_FALSE(s.start(0, 100));      // already running
  EXPECT_FALSE(s.rearm());            // rearm while running is refused and changes nothing
  EXPECT_TRUE(s.outputs_enabled());
}

TEST(Safety, EveryFaultZeroesTheOutputsUntilRearmAndStart) {
  for (Fault f : kTrippingFaults) {
    SafetyMonitor s;
    ASSERT_TRUE(s.rearm());
    ASSERT_TRUE(s.start(10, 100));
    float d[6] = {0.5f, -0.5f, 1.0f, -1.0f, 0.1f, 0.2f};
    s.gate(d, 6);
    EXPECT_FALSE(all_zero(d));
    s.trip(f);
    EXPECT_EQ(s.state(), SafetyState::disarmed) << to_string(f);
    EXPECT_EQ(s.fault(), f);
    EXPECT_EQ(s.trips(f), 1u);
    // Stays at zero: through samples, polls, link activity and start attempts.
    for (int k = 0; k < 5; ++k) {
      float e[6] = {0.5f, -0.5f, 1.0f, -1.0f, 0.1f, 0.2f};
      s.link_alive(20u + static_cast<std::uint32_t>(k));
      s.poll(20u + static_cast<std::uint32_t>(k));
      EXPECT_FALSE(s.start(20, 100));
      s.gate(e, 6);
      EXPECT_TRUE(all_zero(e)) << to_string(f);
    }
    EXPECT_TRUE(s.rearm());
    EXPECT_EQ(s.fault(), Fault::none);
    float e[6] = {0.5f, -0.5f, 1.0f, -1.0f, 0.1f, 0.2f};
    s.gate(e, 6);
    EXPECT_TRUE(all_zero(e));  // armed is not running
    EXPECT_TRUE(s.start(30, 100));
    EXPECT_TRUE(s.outputs_enabled());
  }
}

TEST(Safety, FirstFaultIsLatchedLaterOnesCounted) {
  SafetyMonitor s;
  s.rearm();
  s.start(0, 100);
  s.trip(Fault::adc_range);
  s.trip(Fault::link_timeout);
  s.stop();
  EXPECT_EQ(s.fault(), Fault::adc_range);
  EXPECT_EQ(s.trips(Fault::link_timeout), 1u);
  EXPECT_EQ(s.trips(Fault::stop_command), 1u);
  EXPECT_EQ(s.total_trips(), 3u);
  s.trip(Fault::none);  // not a fault
  EXPECT_EQ(s.total_trips(), 3u);
}

TEST(Safety, StopFromArmedAlsoDisarms) {
  SafetyMonitor s;
  s.rearm();
  s.stop();
  EXPECT_EQ(s.state(), SafetyState::disarmed);
  EXPECT_EQ(s.fault(), Fault::stop_command);
  EXPECT_FALSE(s.start(0, 100));
}

TEST(Safety, LinkTimeoutIsExactAndWrapSafe) {
  for (std::uint32_t t0 : {0u, 1000u, 0xFFFFFFFFu - 50u}) {
    SafetyMonitor s;
    s.rearm();
    ASSERT_TRUE(s.start(t0, 100));
    EXPECT_FALSE(s.poll(t0 + 100));  // exactly the timeout: still alive
    s.link_alive(t0 + 100);
    EXPECT_FALSE(s.poll(t0 + 200));
    EXPECT_TRUE(s.poll(t0 + 201));   // one millisecond more without a frame
    EXPECT_EQ(s.fault(), Fault::link_timeout);
    EXPECT_FALSE(s.poll(t0 + 5000)); // already disarmed: no second trip
    EXPECT_EQ(s.trips(Fault::link_timeout), 1u);
  }
}

TEST(Safety, NoTimeoutWhileNotRunning) {
  SafetyMonitor s;
  EXPECT_FALSE(s.poll(1000000));
  s.rearm();
  EXPECT_FALSE(s.poll(2000000));
  EXPECT_EQ(s.total_trips(), 0u);
}

TEST(Safety, SampleFaultOrder) {
  EXPECT_EQ(sample_fault(true, Status::ok, true), Fault::none);
  EXPECT_EQ(sample_fault(false, Status::non_finite_input, false), Fault::adc_range);
  EXPECT_EQ(sample_fault(true, Status::non_finite_input, true), Fault::non_finite);
  EXPECT_EQ(sample_fault(true, Status::non_finite_output, true), Fault::non_finite);
  EXPECT_EQ(sample_fault(true, Status::invalid_parameter, true), Fault::controller_status);
  EXPECT_EQ(sample_fault(true, Status::singular_matrix, false), Fault::controller_status);
  EXPECT_EQ(sample_fault(true, Status::ok, false), Fault::non_finite);
}

TEST(Safety, FaultNamesAreDistinct) {
  for (int i = 0; i < kFaultCount; ++i)
    for (int j = i + 1; j < kFaultCount; ++j)
      EXPECT_STRNE(to_string(static_cast<Fault>(i)), to_string(static_cast<Fault>(j)));
}

// The names are part of the PIL summary (its `fault` value and the keys of `firmware.faults`, docs/pil.md):
// written out here as documented, in wire order.
TEST(Safety, FaultNamesAreTheDocumentedWords) {
  constexpr const char* kNames[kFaultCount] = {"none",       "stop_command",      "link_timeout",
                                               "adc_range",  "non_finite",        "controller_status",
                                               "parameter_refused", "deadline_miss", "watchdog_reset"};
  for (int i = 0; i < kFaultCount; ++i) EXPECT_STREQ(to_string(static_cast<Fault>(i)), kNames[i]) << i;
  EXPECT_STREQ(to_string(static_cast<Fault>(kFaultCount)), "unknown");
  EXPECT_STREQ(to_string(static_cast<Fault>(255)), "unknown");
  static_assert(to_string(Fault::adc_range)[0] == 'a', "to_string(Fault) is constexpr");
}

TEST(Safety, GateZeroesDutiesOfAnyScalar) {
  SafetyMonitor s;
  double d[3] = {0.5, -0.25, 1.0};
  s.gate(d, 3);
  for (double v : d) EXPECT_EQ(v, 0.0);
  s.rearm();
  s.start(0, 10);
  float f[2] = {0.5f, -0.5f};
  s.gate(f, 2);
  EXPECT_EQ(f[0], 0.5f);
  EXPECT_EQ(f[1], -0.5f);
}

}  // namespace
}  // namespace ismc::link
