// Messages: every type survives encode -> frame -> decode unchanged; a payload of the wrong length or a
// frame of another type is refused; and the byte layout of two messages matches the tables of
// docs/firmware-protocol.md byte for byte.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "ismc/link/messages.hpp"

namespace ismc::link {
namespace {

template <typename M> M round_trip(const M& m, std::uint16_t seq = 77) {
  std::uint8_t wire[kMaxWireFrame];
  const std::size_t n = encode_message(m, seq, wire, sizeof wire);
  EXPECT_GT(n, 0u);
  FrameDecoder d;
  bool got = false;
  for (std::size_t i = 0; i < n; ++i) got = d.push(wire[i]) || got;
  EXPECT_TRUE(got);
  EXPECT_EQ(d.frame().seq, seq);
  EXPECT_EQ(d.frame().len, M::kSize);
  M out{};
  EXPECT_TRUE(decode_message(d.frame(), out));
  return out;
}

template <typename T, std::size_t K> void expect_same(const T (&a)[K], const T (&b)[K]) {
  for (std::size_t i = 0; i < K; ++i) EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(T)), 0) << "index " << i;
}

TEST(Messages, SizesFitOneFrame) {
  static_assert(PilSample::kSize == 84 && PilDuties::kSize == 120 && Telemetry::kSize == 156);
  static_assert(Counters::kSize == 96 && SetParam::kSize == 41 && HelloReply::kSize == 24);
  static_assert(Telemetry::kSize <= kMaxPayload);
}

TEST(Messages, PilSampleRoundTrip) {
  PilSample m;
  for (int i = 0; i < kJoints; ++i) {
    m.counts[i] = static_cast<std::uint16_t>(1000 * i + 4095);
    m.q_des[i] = 0.1f * static_cast<float>(i) - 0.3f;
    m.qd_des[i] = -1.5e-3f * static_cast<float>(i);
    m.qdd_des[i] = 12.5f / static_cast<float>(i + 1);
  }
  m.qd_des[2] = -0.0f;  // sign of zero kept
  m.qdd_des[5] = std::numeric_limits<float>::quiet_NaN();  // NaN is carried (and refused later, not here)
  const PilSample r = round_trip(m);
  expect_same(r.counts, m.counts);
  expect_same(r.q_des, m.q_des);
  expect_same(r.qd_des, m.qd_des);
  expect_same(r.qdd_des, m.qdd_des);
}

TEST(Messages, PilDutiesRoundTrip) {
  PilDuties m;
  m.sample_seq = 65535;
  m.state = 2;
  m.fault = 0;
  m.status = 0;
  for (int i = 0; i < kJoints; ++i) {
    m.duty[i] = -1.0f + 0.4f * static_cast<float>(i);
    m.tau[i] = 30.0f * static_cast<float>(i) - 70.0f;
    m.qd[i] = 1e-3f * static_cast<float>(i);
    m.s[i] = -0.25f * static_cast<float>(i) + 0.125f;
  }
  m.cost_sensor = 1234;
  m.cost_control = 45678;
  m.cost_output = 999;
  m.sample = 0xDEADBEEF;
  const PilDuties r = round_trip(m);
  EXPECT_EQ(r.sample_seq, m.sample_seq);
  EXPECT_EQ(r.state, m.state);
  expect_same(r.duty, m.duty);
  expect_same(r.tau, m.tau);
  expect_same(r.qd, m.qd);
  expect_same(r.s, m.s);
  EXPECT_EQ(r.cost(), 1234u + 45678u + 999u);
  EXPECT_EQ(r.sample, 0xDEADBEEFu);
}

TEST(Messages, CommandRoundTrips) {
  SetParam p;
  p.set_name("f_b");
  p.joint_mask = 0x2A;
  for (int i = 0; i < kJoints; ++i) p.value[i] = 100.0f + static_cast<float>(i);
  const SetParam pr = round_trip(p);
  EXPECT_EQ(pr.name_view(), "f_b");
  EXPECT_EQ(pr.joint_mask, 0x2A);
  expect_same(pr.value, p.value);

  Start s;
  s.mode = RunMode::pil;
  s.rate_hz = 500;
  s.link_timeout_ms = 2500;
  s.telemetry_every = 10;
  s.velocity_cutoff_hz = 40.0f;
  const Start sr = round_trip(s);
  EXPECT_EQ(sr.mode, RunMode::pil);
  EXPECT_EQ(sr.rate_hz, 500);
  EXPECT_EQ(sr.link_timeout_ms, 2500);
  EXPECT_EQ(sr.telemetry_every, 10);
  EXPECT_EQ(sr.velocity_cutoff_hz, 40.0f);

  SetCalibration c;
  c.joint = 3;
  c.count_min = 12;
  c.count_max = 4000;
  c.offset_rad = -3.14159274f;
  c.gain_rad_per_count = 1.5343e-3f;
  const SetCalibration cr = round_trip(c);
  EXPECT_EQ(cr.joint, 3);
  EXPECT_EQ(cr.count_min, 12);
  EXPECT_EQ(cr.count_max, 4000);
  EXPECT_EQ(cr.offset_rad, c.offset_rad);
  EXPECT_EQ(cr.gain_rad_per_count, c.gain_rad_per_count);

  SetTrajectory t;
  for (int i = 0; i < kJoints; ++i) t.q_goal[i] = 0.25f * static_cast<float>(i);
  t.duration_s = 2.5f;
  const SetTrajectory tr = round_trip(t);
  expect_same(tr.q_goal, t.q_goal);
  EXPECT_EQ(tr.duration_s, 2.5f);

  round_trip(Stop{});
  round_trip(Rearm{});
  round_trip(Hello{});
  round_trip(Heartbeat{});
  round_trip(GetCounters{});
}

TEST(Messages, ReportRoundTrips) {
  Counters c;
  c.frames_ok = 1;
  c.crc_errors = 2;
  c.length_errors = 3;
  c.oversize = 4;
  c.seq_dropped = 5;
  c.seq_lost = 6;
  c.malformed = 7;
  c.refused = 8;
  c.rx_overflow = 9;
  c.tx_overflow = 10;
  c.samples = 11;
  c.cost_last = 12;
  c.cost_max = 13;
  c.cost_sum_lo = 14;
  c.cost_sum_hi = 15;
  for (int i = 0; i < Counters::kFaults; ++i) c.trips[i] = 100u + static_cast<std::uint32_t>(i);
  const Counters r = round_trip(c);
  EXPECT_EQ(r.frames_ok, 1u);
  EXPECT_EQ(r.oversize, 4u);
  EXPECT_EQ(r.tx_overflow, 10u);
  EXPECT_EQ(r.cost_sum_hi, 15u);
  expect_same(r.trips, c.trips);

  FaultReport f;
  f.fault = static_cast<std::uint8_t>(Fault::adc_range);
  f.joint = 4;
  f.count = 4095;
  f.sample = 321;
  const FaultReport fr = round_trip(f);
  EXPECT_EQ(fr.fault, f.fault);
  EXPECT_EQ(fr.joint, 4);
  EXPECT_EQ(fr.count, 4095);
  EXPECT_EQ(fr.sample, 321u);

  HelloReply h;
  h.board = 1;
  h.cost_unit = CostUnit::instructions;
  std::memcpy(h.controller, "ismc", 5);
  h.core_hz = 25000000;
  const HelloReply hr = round_trip(h);
  EXPECT_STREQ(hr.controller, "ismc");
  EXPECT_EQ(hr.core_hz, 25000000u);
  EXPECT_EQ(hr.cost_unit, CostUnit::instructions);

  Telemetry t;
  t.sample = 9;
  t.s[5] = -2.0f;
  t.cost = 40000;
  const Telemetry tr = round_trip(t);
  EXPECT_EQ(tr.sample, 9u);
  EXPECT_EQ(tr.s[5], -2.0f);
  EXPECT_EQ(tr.cost, 40000u);
}

TEST(Messages, WrongLengthOrTypeIsRefused) {
  Stop s;
  std::uint8_t payload[1] = {0};
  FrameView f{static_cast<std::uint8_t>(MsgType::stop), 1, 1, payload};
  EXPECT_FALSE(decode_message(f, s));  // a stop carries no payload
  f.len = 0;
  EXPECT_TRUE(decode_message(f, s));
  Rearm r;
  EXPECT_FALSE(decode_message(f, r));  // type mismatch
  PilSample p;
  std::uint8_t short_payload[PilSample::kSize - 1] = {};
  const FrameView g{static_cast<std::uint8_t>(MsgType::pil_sample), 1, PilSample::kSize - 1, short_payload};
  EXPECT_FALSE(decode_message(g, p));
}

TEST(Messages, ByteLayoutMatchesTheProtocolDocument) {
  // docs/firmware-protocol.md, "ack": command u8, command_seq u16 LE, result u8, joint i8, status u8.
  Ack a;
  a.command = 0x02;
  a.command_seq = 0x1234;
  a.result = Result::invalid_value;
  a.joint = -1;
  a.status = 1;
  std::uint8_t buf[Ack::kSize];
  ByteWriter w(buf, sizeof buf);
  a.write(w);
  const std::vector<std::uint8_t> ack(buf, buf + sizeof buf);
  EXPECT_EQ(ack, (std::vector<std::uint8_t>{0x02, 0x34, 0x12, 0x04, 0xFF, 0x01}));
  // A complete frame of "stop" with sequence number 1: raw 06 01 00 00 + CRC (LE) of those four bytes,
  // stuffed: 0x00 code 0x03 06 01, code 0x01 (zero), code 0x03 crc_lo crc_hi, 0x00 (no zero in the CRC).
  const std::uint8_t raw[4] = {0x06, 0x01, 0x00, 0x00};
  const std::uint16_t crc = crc16(raw, 4);
  ASSERT_NE(crc & 0xFF, 0);
  ASSERT_NE(crc >> 8, 0);
  std::uint8_t wire[kMaxWireFrame];
  const std::size_t n = encode_message(Stop{}, 1, wire, sizeof wire);
  const std::vector<std::uint8_t> got(wire, wire + n);
  const std::vector<std::uint8_t> want = {0x00, 0x03, 0x06, 0x01, 0x01, 0x03, static_cast<std::uint8_t>(crc & 0xFF),
                                          static_cast<std::uint8_t>(crc >> 8), 0x00};
  EXPECT_EQ(got, want);
}

}  // namespace
}  // namespace ismc::link
