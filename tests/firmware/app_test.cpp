// The firmware application (firmware/app/firmware.hpp) on the host, against a fake board: frames in, frames
// out, as a PIL host would see it. Checks the protocol's promises: commands answered, a PIL sample gives the
// duties of eq. (4.1) for the controller's torque, and every fault of the safety list (stop, link timeout,
// ADC out of range, NaN gain, non-finite reference) ends in zero duty with the matching fault code until an
// explicit rearm and start; corrupt, truncated and out-of-order frames are counted and never acted upon.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <limits>
#include <memory>
#include <vector>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "../../firmware/app/app.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/pil/pil.hpp"
#include "pil_soak_checks.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/drive/motor_duty.hpp"

// --- fake board -------------------------------------------------------------------------------------------
namespace {
struct FakeBoard {
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  std::uint32_t us = 0;
  std::uint32_t cost = 0;
  std::uint16_t adc[6] = {};
  float pwm[6] = {};
  int pwm_writes = 0;
};
FakeBoard g_board;
const ismc::hal::BoardInfo kFakeInfo{"fake", 1, 25000000, 25000000, 5, 8, true, false, 4095};
}  // namespace

namespace ismc::hal {
void init() noexcept {}
const BoardInfo& info() noexcept { return kFakeInfo; }
ResetCause reset_cause() noexcept { return ResetCause::power_on; }
std::uint32_t micros() noexcept { return g_board.us; }
std::uint32_t cost_now() noexcept { return g_board.cost += 8; }  // every read costs 5 instructions
bool tick_start(std::uint32_t) noexcept { return true; }
void tick_stop() noexcept {}
std::uint32_t tick_count() noexcept { return 0; }
bool adc_read(std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) counts[i] = g_board.adc[i];
  return true;
}
void adc_inject(const std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) g_board.adc[i] = counts[i];
}
void pwm_write(const float duty[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) g_board.pwm[i] = duty[i];
  ++g_board.pwm_writes;
}
void pwm_off() noexcept {
  for (float& d : g_board.pwm) d = 0.0f;
}
void pwm_read(float duty[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) duty[i] = g_board.pwm[i];
}
std::size_t uart_read(std::uint8_t* dst, std::size_t cap) noexcept {
  std::size_t n = 0;
  while (n < cap && !g_board.rx.empty()) {
    dst[n++] = g_board.rx.front();
    g_board.rx.pop_front();
  }
  return n;
}
bool uart_write(const std::uint8_t* src, std::size_t n) noexcept {
  g_board.tx.insert(g_board.tx.end(), src, src + n);
  return true;
}
std::uint32_t uart_rx_overflows() noexcept { return 0; }
void watchdog_start(std::uint32_t) noexcept {}
void watchdog_feed() noexcept {}
void debug_write(const char*) noexcept {}
bool selftest_requested() noexcept { return false; }
[[noreturn]] void exit(int) noexcept { std::abort(); }
void idle(std::uint32_t) noexcept {}
void irq_disable() noexcept {}
void irq_enable() noexcept {}
}  // namespace ismc::hal

namespace ismc::firmware {
namespace {

using namespace ismc::link;

/// A host end of the link: frames commands with increasing sequence numbers, decodes the answers.
class Host {
 public:
  Host() {
    g_board = FakeBoard{};
    app_ = std::make_unique<App>(model_, default_params(), default_calibration(model_));
    app_->boot();
  }
  App& app() { return *app_; }

  template <typename M> void send(const M& m, std::uint16_t seq) {
    std::uint8_t w[kMaxWireFrame];
    const std::size_t n = encode_message(m, seq, w, sizeof w);
    raw(std::vector<std::uint8_t>(w, w + n));
  }
  template <typename M> void send(const M& m) { send(m, seq_++); }
  void raw(const std::vector<std::uint8_t>& bytes) { g_board.rx.insert(g_board.rx.end(), bytes.begin(), bytes.end()); }
  template <typename M> std::vector<std::uint8_t> encode(const M& m) {
    std::uint8_t w[kMaxWireFrame];
    const std::size_t n = encode_message(m, seq_++, w, sizeof w);
    return std::vector<std::uint8_t>(w, w + n);
  }

  /// Runs the main loop once and returns the frames the firmware sent.
  std::vector<std::vector<std::uint8_t>> poll() {
    app_->poll();
    std::vector<std::vector<std::uint8_t>> out;
    for (std::uint8_t b : g_board.tx)
      if (dec_.push(b)) {
        const FrameView& f = dec_.frame();
        std::vector<std::uint8_t> v{f.type};
        v.insert(v.end(), f.payload, f.payload + f.len);
        out.push_back(v);
        frames_.push_back(f.type);
      }
    g_board.tx.clear();
    return out;
  }
  template <typename M> static bool as(const std::vector<std::uint8_t>& v, M& m) {
    const FrameView f{v[0], 0, static_cast<std::uint8_t>(v.size() - 1), v.data() + 1};
    return decode_message(f, m);
  }
  template <typename M> static bool find(const std::vector<std::vector<std::uint8_t>>& frames, M& m) {
    for (const auto& v : frames)
      if (as(v, m)) return true;
    return false;
  }

  /// rearm + start in PIL mode; true if both were acknowledged ok.
  bool start_pil(std::uint16_t timeout_ms = 100) {
    send(Rearm{});
    Start s;
    s.mode = RunMode::pil;
    s.rate_hz = 1000;
    s.link_timeout_ms = timeout_ms;
    send(s);
    int ok = 0;
    for (const auto& v : poll()) {
      Ack a;
      if (as(v, a) && a.result == Result::ok) ++ok;
    }
    return ok == 2 && app_->safety().state() == SafetyState::running;
  }

  PilSample sample_at(const float (&q)[6]) {
    PilSample p;
    for (int i = 0; i < 6; ++i) {
      p.counts[i] = drive::angle_to_count(app_->calibration().joint[i], q[i], 4095);
      p.q_des[i] = q[i] + 0.01f;
    }
    return p;
  }
  PilDuties pil(const PilSample& p) {
    send(p);
    PilDuties d;
    EXPECT_TRUE(find(poll(), d));
    return d;
  }

 private:
  const Model<float, 6> model_{model_params()};  // the application and its controller refer to it
  std::unique_ptr<App> app_;
  FrameDecoder dec_;
  std::uint16_t seq_ = 1;
  std::vector<std::uint8_t> frames_;
};

constexpr float kPose[6] = {0.3f, -0.5f, 0.8f, 0.2f, -0.4f, 0.6f};

bool all_zero(const float (&d)[6]) {
  for (float v : d)
    if (v != 0.0f) return false;
  return true;
}

TEST(FirmwareApp, HelloReportsTheImage) {
  Host h;
  h.send(Hello{});
  HelloReply r;
  ASSERT_TRUE(Host::find(h.poll(), r));
  EXPECT_EQ(r.protocol_version, kProtocolVersion);
  EXPECT_EQ(r.dof, 6);
  EXPECT_STREQ(r.controller, "ismc");
  EXPECT_EQ(r.cost_unit, CostUnit::instructions);
  EXPECT_EQ(r.state, static_cast<std::uint8_t>(SafetyState::disarmed));
}

TEST(FirmwareApp, StartNeedsRearmFirst) {
  Host h;
  Start s;
  s.mode = RunMode::pil;
  h.send(s);
  Ack a;
  ASSERT_TRUE(Host::find(h.poll(), a));
  EXPECT_EQ(a.result, Result::wrong_state);
  EXPECT_EQ(h.app().safety().state(), SafetyState::disarmed);
}

TEST(FirmwareApp, PilSampleGivesTheControllersDutiesThroughEq41) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  // Two samples (the second has a speed estimate from the difference).
  h.pil(h.sample_at(kPose));
  float q2[6];
  for (int i = 0; i < 6; ++i) q2[i] = kPose[i] + 0.003f;
  const PilSample p = h.sample_at(q2);
  const PilDuties d = h.pil(p);
  EXPECT_EQ(d.state, static_cast<std::uint8_t>(SafetyState::running));
  EXPECT_EQ(d.fault, 0);
  EXPECT_EQ(d.status, 0);
  EXPECT_EQ(d.sample, 2u);
  EXPECT_GT(d.cost(), 0u);
  // An independent evaluation: the same float controller on the same input, then eq. (4.1).
  const Model<float, 6> m(model_params());
  Controller c(m, default_params());
  const drive::AdcCalibration<float, 6> cal = default_calibration(m);
  ControlInput<float, 6> in;
  for (int i = 0; i < 6; ++i) {
    in.q(i) = cal.joint[i].angle(p.counts[i]);
    in.qd(i) = d.qd[i];
    in.q_des(i) = p.q_des[i];
  }
  ControlOutput<float, 6> out;
  ASSERT_EQ(c.update(in, out), Status::ok);
  const drive::MotorLine<float, 6> line = drive::MotorLine<float, 6>::from_model(m);
  VecN<float, 6> duty;
  drive::torque_to_duty(line, out.tau, in.qd, duty);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(d.tau[i], out.tau(i), 1e-4f * (1.0f + std::abs(out.tau(i)))) << i;
    EXPECT_NEAR(d.duty[i], duty(i), 1e-5f) << i;
    EXPECT_EQ(g_board.pwm[i], d.duty[i]);  // the simulated PWM holds what was reported
  }
  // The speed estimate is the difference of the two angles over the period.
  for (int i = 0; i < 6; ++i) {
    const float dq = cal.joint[i].angle(p.counts[i]) - cal.joint[i].angle(h.sample_at(kPose).counts[i]);
    EXPECT_NEAR(d.qd[i], dq * 1000.0f, 1e-3f) << i;
  }
}

TEST(FirmwareApp, StopZeroesUntilRearmAndStart) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  EXPECT_FALSE(all_zero(h.pil(h.sample_at(kPose)).duty));
  h.send(Stop{});
  FaultReport f;
  ASSERT_TRUE(Host::find(h.poll(), f));
  EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::stop_command));
  for (int k = 0; k < 3; ++k) {
    const PilDuties d = h.pil(h.sample_at(kPose));
    EXPECT_TRUE(all_zero(d.duty));
    EXPECT_EQ(d.fault, static_cast<std::uint8_t>(Fault::stop_command));
  }
  for (float v : g_board.pwm) EXPECT_EQ(v, 0.0f);
  ASSERT_TRUE(h.start_pil());
  EXPECT_FALSE(all_zero(h.pil(h.sample_at(kPose)).duty));
}

TEST(FirmwareApp, CorruptTruncatedAndOutOfOrderFramesAreNeverActedUpon) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  // A stop with one byte flipped, a stop cut short, and garbage: the firmware keeps running.
  std::vector<std::uint8_t> bad = h.encode(Stop{});
  bad[3] ^= 0x40;
  h.raw(bad);
  std::vector<std::uint8_t> cut = h.encode(Stop{});
  cut.resize(cut.size() - 2);
  h.raw(cut);
  h.raw({0x13, 0x77, 0x00, 0xFF, 0xFE, 0x00});
  // An old frame number (a stop replayed with seq 1, below everything accepted so far).
  h.send(Stop{}, 1);
  const auto out = h.poll();
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(h.app().safety().state(), SafetyState::running);
  EXPECT_FALSE(all_zero(h.pil(h.sample_at(kPose)).duty));
  h.send(GetCounters{});
  Counters c;
  ASSERT_TRUE(Host::find(h.poll(), c));
  EXPECT_GE(c.crc_errors + c.length_errors, 2u);
  EXPECT_EQ(c.seq_dropped, 1u);
  EXPECT_EQ(c.trips[static_cast<int>(Fault::stop_command)], 0u);
}

TEST(FirmwareApp, NanGainIsRefusedAndTrips) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  const Controller::Params before = h.app().controller_if<Controller>()->params();
  SetParam p;
  p.set_name("f_b");
  p.joint_mask = 0x3F;
  for (float& v : p.value) v = 120.0f;
  p.value[2] = std::numeric_limits<float>::quiet_NaN();
  h.send(p);
  const auto out = h.poll();
  Ack a;
  FaultReport f;
  ASSERT_TRUE(Host::find(out, a));
  ASSERT_TRUE(Host::find(out, f));
  EXPECT_EQ(a.result, Result::invalid_value);
  EXPECT_EQ(a.joint, 2);
  EXPECT_EQ(a.status, static_cast<std::uint8_t>(Status::non_finite_input));
  EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::parameter_refused));
  // Nothing else acted upon: the gains are unchanged, the outputs zero.
  EXPECT_EQ(h.app().controller_if<Controller>()->params().f_b, before.f_b);
  const PilDuties d = h.pil(h.sample_at(kPose));
  EXPECT_TRUE(all_zero(d.duty));
  EXPECT_EQ(d.fault, static_cast<std::uint8_t>(Fault::parameter_refused));
}

TEST(FirmwareApp, ValidGainIsApplied) {
  Host h;
  SetParam p;
  p.set_name("lambda");
  p.joint_mask = 0x01;
  p.value[0] = 7.5f;
  h.send(p);
  Ack a;
  ASSERT_TRUE(Host::find(h.poll(), a));
  EXPECT_EQ(a.result, Result::ok);
  EXPECT_EQ(h.app().controller_if<Controller>()->params().lambda(0), 7.5f);
  EXPECT_EQ(h.app().controller_if<Controller>()->params().lambda(1), 10.0f);
  p.set_name("no_such_gain");
  h.send(p);
  ASSERT_TRUE(Host::find(h.poll(), a));
  EXPECT_EQ(a.result, Result::unknown_name);
}

TEST(FirmwareApp, AdcOutOfRangeTripsWithItsJoint) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  PilSample p = h.sample_at(kPose);
  p.counts[4] = 0;  // a broken potentiometer wire reads 0
  h.send(p);
  const auto out = h.poll();
  FaultReport f;
  PilDuties d;
  ASSERT_TRUE(Host::find(out, f));
  ASSERT_TRUE(Host::find(out, d));
  EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::adc_range));
  EXPECT_EQ(f.joint, 4);
  EXPECT_EQ(f.count, 0);
  EXPECT_TRUE(all_zero(d.duty));
  EXPECT_TRUE(all_zero(h.pil(h.sample_at(kPose)).duty));  // stays off with good readings
}

TEST(FirmwareApp, NonFiniteReferenceTrips) {
  Host h;
  ASSERT_TRUE(h.start_pil());
  PilSample p = h.sample_at(kPose);
  p.qdd_des[1] = std::numeric_limits<float>::infinity();
  const PilDuties d = h.pil(p);
  EXPECT_TRUE(all_zero(d.duty));
  EXPECT_EQ(d.fault, static_cast<std::uint8_t>(Fault::non_finite));
  EXPECT_EQ(d.status, static_cast<std::uint8_t>(Status::non_finite_input));
}

TEST(FirmwareApp, SilentHostTimesOut) {
  Host h;
  ASSERT_TRUE(h.start_pil(50));
  h.pil(h.sample_at(kPose));
  g_board.us += 50000;  // exactly the time-out: still alive
  EXPECT_TRUE(h.poll().empty());
  EXPECT_EQ(h.app().safety().state(), SafetyState::running);
  g_board.us += 1000;
  FaultReport f;
  ASSERT_TRUE(Host::find(h.poll(), f));
  EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::link_timeout));
  const PilDuties d = h.pil(h.sample_at(kPose));
  EXPECT_TRUE(all_zero(d.duty));
  EXPECT_EQ(d.fault, static_cast<std::uint8_t>(Fault::link_timeout));
}

TEST(FirmwareApp, InvalidStartConfigurationIsRefused) {
  Host h;
  h.send(Rearm{});
  Start s;
  s.mode = RunMode::pil;
  s.link_timeout_ms = 0;  // the time-out cannot be switched off
  h.send(s);
  const auto out = h.poll();
  FaultReport f;
  ASSERT_TRUE(Host::find(out, f));
  EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::parameter_refused));
  EXPECT_EQ(h.app().safety().state(), SafetyState::disarmed);
}

/// A set_sensing with Levant's differentiator on every joint (order 2, L = 40 rad/s^3).
SetSensing levant_sensing() {
  SetSensing m;
  m.mode = static_cast<std::uint8_t>(drive::SpeedMode::levant);
  m.levant_order = 2;
  for (int i = 0; i < 6; ++i) {
    m.levant_L[i] = 40.0f;
    m.alpha[i] = 0.3f;
    m.beta[i] = 0.05f;
  }
  return m;
}

TEST(FirmwareApp, SetSensingRunsTheChosenEstimatorThroughThePipeline) {
  Host h;
  h.send(levant_sensing());
  Ack a;
  ASSERT_TRUE(Host::find(h.poll(), a));
  EXPECT_EQ(a.result, Result::ok);
  ASSERT_TRUE(h.start_pil());
  // The same estimator on the host, fed with the calibrated angles of the counts sent.
  const Model<float, 6> m(model_params());
  const drive::AdcCalibration<float, 6> cal = default_calibration(m);
  drive::LevantDifferentiator<float, 6> ref;
  const float lambda[3] = {1.1f, 1.5f, 2.0f};
  ASSERT_TRUE(ref.configure(1.0f / 1000.0f, 2, VecN<float, 6>::Constant(40.0f), lambda));
  for (int k = 0; k < 50; ++k) {
    float q[6];
    for (int i = 0; i < 6; ++i) q[i] = kPose[i] + 0.002f * static_cast<float>(k * (i + 1));
    const PilSample p = h.sample_at(q);
    VecN<float, 6> angles;
    for (int i = 0; i < 6; ++i) angles(i) = cal.joint[i].angle(p.counts[i]);
    const VecN<float, 6>& expect = ref.update(angles);
    const PilDuties d = h.pil(p);
    for (int i = 0; i < 6; ++i) ASSERT_EQ(d.qd[i], expect(i)) << "sample " << k << " joint " << i;
  }
  // Not while running.
  h.send(levant_sensing());
  ASSERT_TRUE(Host::find(h.poll(), a));
  EXPECT_EQ(a.result, Result::wrong_state);
}

TEST(FirmwareApp, InvalidSensingIsRefusedAndTrips) {
  for (int which = 0; which < 3; ++which) {
    Host h;
    SetSensing m = levant_sensing();
    if (which == 0) m.mode = 0;  // a measured speed: the board has none
    if (which == 1) m.levant_L[3] = -1.0f;
    if (which == 2) {
      m.mode = static_cast<std::uint8_t>(drive::SpeedMode::alpha_beta);
      m.beta[1] = 4.0f;  // outside the stability triangle
    }
    h.send(m);
    const auto out = h.poll();
    Ack a;
    ASSERT_TRUE(Host::find(out, a)) << which;
    EXPECT_EQ(a.result, Result::invalid_value) << which;
    FaultReport f;
    ASSERT_TRUE(Host::find(out, f)) << which;
    EXPECT_EQ(f.fault, static_cast<std::uint8_t>(Fault::parameter_refused)) << which;
  }
}

// --- a PIL soak against the firmware's own code on the host (docs/pil.md, "Soak") ----------------------------
// The application on the fake board behind a socket pair, its clock the host's steady clock: `ismc pil`'s
// host end (run_pil, PilTarget::stream) drives it with faults injected into its sample frames. The same
// invariants as the QEMU soak (tests/support/pil_soak_checks.hpp), in a fraction of the time.

/// Serves the application on fd until the other end closes: bytes in, one main-loop pass, bytes out; the
/// board's microseconds follow the steady clock.
void serve_firmware(int fd, App& app) {
  const auto t0 = std::chrono::steady_clock::now();
  std::uint8_t buf[512];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 1) > 0) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) return;
      g_board.rx.insert(g_board.rx.end(), buf, buf + n);
    }
    g_board.us = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count());
    app.poll();
    std::size_t done = 0;
    while (done < g_board.tx.size()) {
      const ssize_t w = ::write(fd, g_board.tx.data() + done, g_board.tx.size() - done);
      if (w <= 0) return;
      done += static_cast<std::size_t>(w);
    }
    g_board.tx.clear();
  }
}

TEST(FirmwareSoak, TheHostBuiltFirmwareCatchesEveryInjectedFaultAndRecoversFromSilence) {
  g_board = FakeBoard{};
  const Model<float, 6> model{model_params()};
  App app(model, default_params(), default_calibration(model));
  app.boot();
  int sv[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv), 0);
  std::thread board([&] { serve_firmware(sv[1], app); });
  // $ISMC_SOAK_SECONDS: a long soak of that many simulated seconds at a fifth of the rates (docs/pil.md).
  const char* long_soak = std::getenv("ISMC_SOAK_SECONDS");
  const std::string duration = long_soak != nullptr ? long_soak : "1";
  const double rate = long_soak != nullptr ? 0.006 : 0.03;
  const Scenario sc =
      load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml", {"sim.duration=" + duration});
  PilOptions o;
  o.target = PilTarget::stream;
  o.stream_fd = sv[0];
  o.link_timeout_ms = 200;  // the board's clock is the wall clock: 0.3 s of silence exceeds it, a miss does not
  o.faults.corrupt = o.faults.drop = o.faults.duplicate = o.faults.reorder = o.faults.delay = rate;
  o.faults.delay_s = 0.005;
  o.faults.miss_timeout_s = 0.02;
  o.faults.silence_every = long_soak != nullptr ? 60000 : 300;
  o.faults.silence_s = 0.3;
  o.faults.seed = 14;
  PilResult r;
  try {
    r = run_pil(sc, o);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  board.join();
  ::close(sv[1]);
  EXPECT_TRUE(r.result.ok) << r.result.status << " " << r.fault;
  ismc::testing_support::print_soak("host-built firmware soak", r.link_faults, r.firmware.counters);
  ismc::testing_support::expect_soak_invariants(r.link_faults, r.firmware.counters, sc.expected_samples());
  // Every silence (0.3 s of wall time against 0.2 s) tripped the link timeout: with the board on the wall
  // clock, a run of misses (at most a few times 0.02 s) cannot.
  EXPECT_EQ(static_cast<long>(r.firmware.counters.trips[static_cast<int>(Fault::link_timeout)]), r.link_faults.silences);
}

}  // namespace
}  // namespace ismc::firmware
