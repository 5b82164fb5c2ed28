#pragma once
// The invariants of a PIL soak (docs/pil.md, "Soak"), shared by the QEMU soak (tests/pil) and the host-built
// firmware's soak (tests/firmware). Every equality follows from the injector's definition and the link's
// rules (frame.hpp): a corrupted frame is one frame error; a duplicate and a late (reordered) frame are each
// one out-of-sequence drop; a dropped, corrupted or held-back frame leaves one sequence number skipped when the
// next one is accepted, and its sample unanswered; a silence longer than the link timeout trips it, and each
// trip is recovered once.
#include <gtest/gtest.h>

#include <cstdio>

#include "ismc/link/messages.hpp"
#include "ismc/pil/pil.hpp"

namespace ismc::testing_support {

/// The counts on one line (the docs' table rows come from these).
inline void print_soak(const char* what, const LinkFaultCounts& k, const link::Counters& c) {
  std::printf("%s: samples %ld, frames sent %ld; injected: corrupt %ld, drop %ld, duplicate %ld, reorder %ld, "
              "delay %ld, silences %ld; firmware: frame errors %u, out of sequence %u, seq lost %u, link timeouts %u, "
              "watchdog %u; host: missed %ld (late answers %ld), zero-duty periods %ld, recoveries %ld, answers to bad "
              "frames %ld, extra answers %ld\n",
              what, k.samples, k.frames_sent, k.corrupt, k.drop, k.duplicate, k.reorder, k.delay, k.silences,
              c.crc_errors + c.length_errors + c.oversize, c.seq_dropped, c.seq_lost,
              c.trips[static_cast<int>(link::Fault::link_timeout)], c.trips[static_cast<int>(link::Fault::watchdog_reset)],
              k.missed, k.late_answers, k.zero_duty_periods, k.recoveries, k.answers_to_bad_frames, k.extra_answers);
}

inline void expect_soak_invariants(const LinkFaultCounts& k, const link::Counters& c, long expected_samples) {
  EXPECT_EQ(k.samples, expected_samples);
  // Every kind was injected at least once (the rates and the seed are chosen so).
  EXPECT_GT(k.corrupt, 0);
  EXPECT_GT(k.drop, 0);
  EXPECT_GT(k.duplicate, 0);
  EXPECT_GT(k.reorder, 0);
  EXPECT_GT(k.delay, 0);
  EXPECT_GT(k.silences, 0);
  // Caught by the firmware, one for one.
  EXPECT_EQ(static_cast<long>(c.crc_errors + c.length_errors + c.oversize), k.corrupt);
  EXPECT_EQ(static_cast<long>(c.seq_dropped), k.duplicate + k.reorder);
  EXPECT_EQ(static_cast<long>(c.seq_lost), k.drop + k.corrupt + k.reorder);
  // No duty from a bad frame: none answered, no duplicate answered twice.
  EXPECT_EQ(k.answers_to_bad_frames, 0);
  EXPECT_EQ(k.extra_answers, 0);
  // Each missing answer is one period at zero duty; the intact frames were all answered (some late, if the
  // machine was slow: those periods got zero duty too, and nothing of the late answer was used).
  EXPECT_EQ(k.missed, k.drop + k.corrupt + k.reorder + k.late_answers);
  EXPECT_EQ(k.answered + k.missed, k.samples);
  // Each silence tripped the link timeout (a long run of misses may trip it too), and every trip was
  // recovered once the link was back.
  const long timeouts = static_cast<long>(c.trips[static_cast<int>(link::Fault::link_timeout)]);
  EXPECT_GE(timeouts, k.silences);
  EXPECT_EQ(k.recoveries, timeouts);
  EXPECT_EQ(k.zero_duty_periods, k.missed + k.recoveries);
  // The watchdog never fired.
  EXPECT_EQ(c.trips[static_cast<int>(link::Fault::watchdog_reset)], 0u);
  // Frames written: one per sample but the dropped, plus the second copy of each duplicate.
  EXPECT_GE(k.frames_sent, k.samples - k.drop + k.duplicate - 1);
  EXPECT_LE(k.frames_sent, k.samples - k.drop + k.duplicate);
}

}  // namespace ismc::testing_support
