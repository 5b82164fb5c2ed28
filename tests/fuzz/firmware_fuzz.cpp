// The firmware application's command handling (firmware/app/firmware.hpp) compiled for the host against a
// fake board, as tests/firmware/app_test.cpp does. The input is a sequence of records, each one of: raw bytes
// on the serial line; a well-framed command of any type and payload, with a fresh or a repeated sequence
// number; a command whose CRC is wrong; time passing (and control ticks, one or two at once); rearm + start;
// a PIL sample with counts on the converter's scale. After every record the main loop runs once and these are
// checked (abort on a violation):
//  - a record in which no frame passed its checks (COBS, length, CRC, sequence; tracked by a second decoder
//    fed the same bytes) changes nothing: no PWM write, no answer, the same safety state, fault and trips;
//  - every PWM write is finite and within [-1, 1], and not zero only while the safety state is running;
//  - outside running the PWM outputs are zero;
//  - the safety state machine: a valid state; armed or running only with no latched fault; disarmed -> armed
//    only by a rearm frame, -> running only by a start frame, accepted in that record; trips never decrease;
//  - every PilDuties answer carries duties within [-1, 1], not zero only when it reports running.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <memory>
#include <vector>

#include "firmware/app/app.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

struct FakeBoard {
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  std::uint32_t us = 0;
  std::uint32_t cost = 0;
  std::uint32_t ticks = 0;
  std::uint16_t adc[6] = {};
  float pwm[6] = {};
  int pwm_writes = 0;
};
FakeBoard g_board;
const ismc::hal::BoardInfo kFakeInfo{"fake", 1, 25000000, 25000000, 5, 8, true, false, 4095};
const ismc::firmware::App* g_app = nullptr;

}  // namespace

namespace ismc::hal {
void init() noexcept {}
const BoardInfo& info() noexcept { return kFakeInfo; }
ResetCause reset_cause() noexcept { return ResetCause::power_on; }
std::uint32_t micros() noexcept { return g_board.us; }
std::uint32_t cost_now() noexcept { return g_board.cost += 8; }
bool tick_start(std::uint32_t) noexcept { return true; }
void tick_stop() noexcept {}
std::uint32_t tick_count() noexcept { return g_board.ticks; }
bool adc_read(std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) counts[i] = g_board.adc[i];
  return true;
}
void adc_inject(const std::uint16_t counts[kJoints]) noexcept {
  for (int i = 0; i < kJoints; ++i) g_board.adc[i] = counts[i];
}
void pwm_write(const float duty[kJoints]) noexcept {
  const bool running = g_app != nullptr && g_app->safety().state() == link::SafetyState::running;
  for (int i = 0; i < kJoints; ++i) {
    ISMC_FUZZ_CHECK(std::isfinite(duty[i]) && duty[i] >= -1.0f && duty[i] <= 1.0f, "duty[%d] = %g", i,
                    static_cast<double>(duty[i]));
    ISMC_FUZZ_CHECK(duty[i] == 0.0f || running, "duty[%d] = %g written while not running", i,
                    static_cast<double>(duty[i]));
    g_board.pwm[i] = duty[i];
  }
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

namespace {

using namespace ismc;
using namespace ismc::link;

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  float f32() {
    std::uint32_t u = u16();
    u |= static_cast<std::uint32_t>(u16()) << 16;
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
};

/// The host end: frames what it sends, and follows which frames the firmware accepts with a decoder and a
/// sequence filter of its own fed the same bytes.
struct Host {
  std::uint16_t seq = 1;
  FrameDecoder mirror;
  SequenceFilter mirror_seq;
  std::vector<std::uint8_t> accepted_types;  // frames of this record that passed every check

  void bytes(const std::uint8_t* b, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      g_board.rx.push_back(b[i]);
      if (mirror.push(b[i]) && mirror_seq.accept(mirror.frame().seq)) {
        const FrameView& f = mirror.frame();
        // A type is only acted on with its exact size; record it as (type, size matches).
        accepted_types.push_back(f.type);
        accepted_lens.push_back(f.len);
      }
    }
  }
  void frame(std::uint8_t type, std::uint16_t s, const std::uint8_t* payload, std::size_t len) {
    std::uint8_t w[kMaxWireFrame];
    const std::size_t n = encode_frame(type, s, payload, len, w, sizeof w);
    if (n > 0) bytes(w, n);
  }
  template <typename M> void send(const M& m) {
    std::uint8_t w[kMaxWireFrame];
    const std::size_t n = encode_message(m, seq++, w, sizeof w);
    bytes(w, n);
  }
  /// A frame of this type and payload whose CRC is wrong (every other field right).
  void bad_crc(std::uint8_t type, const std::uint8_t* payload, std::size_t len, std::uint16_t flip) {
    std::uint8_t raw[kMaxRawFrame], w[kMaxWireFrame];
    raw[0] = type;
    raw[1] = static_cast<std::uint8_t>(seq & 0xFF);
    raw[2] = static_cast<std::uint8_t>(seq >> 8);
    raw[3] = static_cast<std::uint8_t>(len);
    std::memcpy(raw + kHeaderBytes, payload, len);
    const std::uint16_t crc = crc16(raw, kHeaderBytes + len) ^ (flip == 0 ? 1 : flip);
    raw[kHeaderBytes + len] = static_cast<std::uint8_t>(crc & 0xFF);
    raw[kHeaderBytes + len + 1] = static_cast<std::uint8_t>(crc >> 8);
    w[0] = 0;
    const std::size_t n = cobs_encode(raw, kHeaderBytes + len + kCrcBytes, w + 1, sizeof w - 2);
    w[n + 1] = 0;
    bytes(w, n + 2);
  }
  bool accepted(MsgType t, std::size_t size) const {
    for (std::size_t i = 0; i < accepted_types.size(); ++i)
      if (accepted_types[i] == static_cast<std::uint8_t>(t) && accepted_lens[i] == size) return true;
    return false;
  }
  std::vector<std::uint8_t> accepted_lens;
};

constexpr std::uint8_t kTypes[] = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x80};
std::size_t size_of(std::uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::hello: return Hello::kSize;
    case MsgType::set_param: return SetParam::kSize;
    case MsgType::set_reference: return SetReference::kSize;
    case MsgType::set_trajectory: return SetTrajectory::kSize;
    case MsgType::start: return Start::kSize;
    case MsgType::stop: return Stop::kSize;
    case MsgType::rearm: return Rearm::kSize;
    case MsgType::pil_sample: return PilSample::kSize;
    case MsgType::set_calibration: return SetCalibration::kSize;
    case MsgType::get_counters: return GetCounters::kSize;
    case MsgType::heartbeat: return Heartbeat::kSize;
    case MsgType::select_law: return SelectLaw::kSize;
    case MsgType::set_sensing: return SetSensing::kSize;
    default: return 0;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  g_board = FakeBoard{};
  static const Model<float, 6> model{firmware::model_params()};
  auto app = std::make_unique<firmware::App>(model, firmware::default_params(), firmware::default_calibration(model));
  g_app = app.get();
  app->boot();
  Host host;
  FrameDecoder answers;
  Input in{data, size};
  std::uint8_t payload[kMaxPayload];
  while (!in.empty()) {
    const SafetyMonitor before = app->safety();
    const int writes_before = g_board.pwm_writes;
    host.accepted_types.clear();
    host.accepted_lens.clear();
    const std::uint8_t op = in.u8() % 7;
    switch (op) {
      case 0: {  // raw bytes
        const std::size_t n = in.u8();
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint8_t b = in.u8();
          host.bytes(&b, 1);
        }
        break;
      }
      case 1: {  // a well-framed command, any type and length; a fresh or a repeated sequence number
        const std::uint8_t type = in.u8();
        const std::uint8_t how = in.u8();
        const std::size_t len = in.u8() % (kMaxPayload + 1);
        for (std::size_t i = 0; i < len; ++i) payload[i] = in.u8();
        const std::uint16_t s = (how & 1) ? static_cast<std::uint16_t>(host.seq - 1 - (how >> 1)) : host.seq++;
        host.frame(type, s, payload, len);
        break;
      }
      case 2: {  // a command of a known type with its exact size, fresh sequence number
        const std::uint8_t type = kTypes[in.u8() % sizeof kTypes];
        const std::size_t len = size_of(type);
        for (std::size_t i = 0; i < len; ++i) payload[i] = in.u8();
        host.frame(type, host.seq++, payload, len);
        break;
      }
      case 3: {  // the same with a wrong CRC
        const std::uint8_t type = kTypes[in.u8() % sizeof kTypes];
        const std::size_t len = size_of(type);
        for (std::size_t i = 0; i < len; ++i) payload[i] = in.u8();
        host.bad_crc(type, payload, len, in.u16());
        break;
      }
      case 4: {  // time passes; control ticks (two at once: a missed deadline)
        g_board.us += (static_cast<std::uint32_t>(in.u8()) + 1) * 250u;
        g_board.ticks += in.u8() % 3;
        break;
      }
      case 5: {  // rearm, then start
        host.send(Rearm{});
        const std::uint8_t b = in.u8();
        Start s;
        s.mode = (b & 1) ? RunMode::pil : RunMode::hardware;
        s.rate_hz = 1000;
        s.link_timeout_ms = static_cast<std::uint16_t>(20 + in.u8());
        s.telemetry_every = static_cast<std::uint16_t>((b >> 1) & 3);
        host.send(s);
        break;
      }
      case 6: {  // a PIL sample on the converter's scale
        PilSample p;
        for (std::uint16_t& c : p.counts) c = static_cast<std::uint16_t>(in.u16() % 4096);
        for (float& q : p.q_des) q = static_cast<float>(static_cast<std::int8_t>(in.u8())) / 64.0f;
        host.send(p);
        break;
      }
    }
    app->poll();

    // Answers: every PilDuties within range, not zero only when running.
    const bool answered = !g_board.tx.empty();
    for (std::uint8_t b : g_board.tx)
      if (answers.push(b)) {
        PilDuties d;
        if (decode_message(answers.frame(), d))
          for (int i = 0; i < kJoints; ++i) {
            ISMC_FUZZ_CHECK(std::isfinite(d.duty[i]) && d.duty[i] >= -1.0f && d.duty[i] <= 1.0f, "answer duty %g",
                            static_cast<double>(d.duty[i]));
            ISMC_FUZZ_CHECK(d.duty[i] == 0.0f || d.state == static_cast<std::uint8_t>(SafetyState::running),
                            "answer duty %g in state %u", static_cast<double>(d.duty[i]), d.state);
          }
      }
    g_board.tx.clear();

    const SafetyMonitor& now = app->safety();
    const SafetyState st = now.state();
    ISMC_FUZZ_CHECK(st == SafetyState::disarmed || st == SafetyState::armed || st == SafetyState::running,
                    "state %u", static_cast<unsigned>(st));
    ISMC_FUZZ_CHECK(st == SafetyState::disarmed || now.fault() == Fault::none, "state %s with fault %s",
                    to_string(st), to_string(now.fault()));
    ISMC_FUZZ_CHECK(now.total_trips() >= before.total_trips(), "trips went down");
    if (st != SafetyState::running)
      for (int i = 0; i < kJoints; ++i)
        ISMC_FUZZ_CHECK(g_board.pwm[i] == 0.0f, "PWM %d at %g in state %s (fault %s)", i,
                        static_cast<double>(g_board.pwm[i]), to_string(st), to_string(now.fault()));
    if (before.state() == SafetyState::disarmed && st != SafetyState::disarmed)
      ISMC_FUZZ_CHECK(host.accepted(MsgType::rearm, Rearm::kSize), "left disarmed without a rearm frame");
    if (before.state() != SafetyState::running && st == SafetyState::running)
      ISMC_FUZZ_CHECK(host.accepted(MsgType::start, Start::kSize), "started without a start frame");
    if (host.accepted_types.empty() && op != 4) {
      ISMC_FUZZ_CHECK(g_board.pwm_writes == writes_before, "a PWM write from a record without a valid frame");
      ISMC_FUZZ_CHECK(!answered, "an answer to a record without a valid frame");
      ISMC_FUZZ_CHECK(st == before.state() && now.fault() == before.fault() &&
                          now.total_trips() == before.total_trips(),
                      "the safety state changed on a record without a valid frame");
    }
  }
  g_app = nullptr;
  return 0;
}
