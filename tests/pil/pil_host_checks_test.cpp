// What the PIL host refuses (pil/pil.hpp, link/message_check.hpp, docs/pil.md "What the host refuses"):
// a firmware frame with a good CRC and length but a field no firmware sends (tau = inf, duty = NaN or out of
// [-1, 1], a state off the list) ends the run as a firmware fault naming the frame's sequence number and the
// field, and a scenario the firmware cannot run is refused at the file and line of the key concerned.
// The target here is a scripted firmware on a socket pair: it speaks the protocol (acks every command,
// answers hello, counters and samples) and poisons one answer.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <thread>

#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/link/frame.hpp"
#include "ismc/link/message_check.hpp"
#include "ismc/link/messages.hpp"
#include "ismc/pil/pil.hpp"

namespace ismc {
namespace {

using namespace ismc::link;

/// A firmware that answers every frame as the protocol says, running, zero duties; `poison` may alter the
/// pil_duties of the k-th sample (1-based) before they are framed with a good CRC.
class ScriptedFirmware {
 public:
  using Poison = std::function<void(int sample, PilDuties&)>;
  ScriptedFirmware(int fd, Poison poison) : fd_(fd), poison_(std::move(poison)), thread_([this] { serve(); }) {}
  ~ScriptedFirmware() {
    thread_.join();
    ::close(fd_);
  }
  int samples() const { return samples_; }

 private:
  template <typename M> void reply(const M& m, std::uint16_t seq) {
    std::uint8_t w[kMaxWireFrame];
    const std::size_t n = encode_message(m, seq, w, sizeof w);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t k = ::write(fd_, w + done, n - done);
      if (k <= 0) return;
      done += static_cast<std::size_t>(k);
    }
  }
  void serve() {
    FrameDecoder dec;
    std::uint16_t out_seq = 1;
    std::uint8_t buf[512];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) return;  // the host closed its end
      for (ssize_t i = 0; i < n; ++i) {
        if (!dec.push(buf[i])) continue;
        const FrameView& f = dec.frame();
        switch (static_cast<MsgType>(f.type)) {
          case MsgType::hello: {
            HelloReply h;
            h.board = 1;
            h.cost_unit = CostUnit::instructions;
            link::detail::set_name(h.controller, sizeof h.controller, "ismc");
            h.law = static_cast<std::uint8_t>(ControllerType::ismc);
            reply(h, out_seq++);
            break;
          }
          case MsgType::get_counters: reply(Counters{}, out_seq++); break;
          case MsgType::pil_sample: {
            PilDuties d;
            d.sample_seq = f.seq;
            d.state = static_cast<std::uint8_t>(SafetyState::running);
            d.sample = static_cast<std::uint32_t>(++samples_);
            if (poison_) poison_(samples_, d);
            reply(d, out_seq++);
            break;
          }
          default: {
            Ack a;
            a.command = f.type;
            a.command_seq = f.seq;
            reply(a, out_seq++);
          }
        }
      }
    }
  }

  int fd_;
  Poison poison_;
  int samples_ = 0;
  std::thread thread_;
};

const std::string kTrack = std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml";

/// run_pil of 50 ms of the tracking case against the scripted firmware; the error message if it throws
/// InputError(firmware), "ok" if the run completes, another text otherwise.
std::string run_against(const ScriptedFirmware::Poison& poison, int* samples_seen = nullptr) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return "socketpair failed";
  const Scenario sc = load_scenario(kTrack, {"sim.duration=0.05"});
  std::string outcome;
  {
    ScriptedFirmware fw(sv[1], poison);
    PilOptions o;
    o.target = PilTarget::stream;
    o.stream_fd = sv[0];
    o.exchange_timeout_s = 2.0;
    try {
      const PilResult r = run_pil(sc, o);
      outcome = r.result.ok ? "ok" : "status " + r.result.status;
    } catch (const InputError& e) {
      outcome = e.kind() == ErrorKind::firmware ? std::string(e.what()) : "another kind: " + std::string(e.what());
    }
    // run_pil's link has closed sv[0] by now: the scripted firmware sees the end and stops.
    if (samples_seen != nullptr) *samples_seen = fw.samples();
  }
  return outcome;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(PilHostChecks, AScriptedFirmwareWithoutPoisonRunsToTheEnd) {
  // The fixture itself: 50 ms at 1 kHz is 51 samples, all answered.
  int samples = 0;
  EXPECT_EQ(run_against(nullptr, &samples), "ok");
  EXPECT_EQ(samples, 51);
}

TEST(PilHostChecks, AnInfiniteTorqueWithAGoodCrcIsAFirmwareFaultNamingTheFrameAndTheField) {
  const std::string e = run_against([](int k, PilDuties& d) {
    if (k == 7) d.tau[2] = std::numeric_limits<float>::infinity();
  });
  EXPECT_TRUE(contains(e, "a firmware fault: pil_duties frame seq")) << e;
  EXPECT_TRUE(contains(e, "tau[2] (joint 3) = inf, expected a finite value")) << e;
}

TEST(PilHostChecks, ANanDutyIsAFirmwareFaultNotASingularMassMatrix) {
  const std::string e = run_against([](int k, PilDuties& d) {
    if (k == 3) d.duty[0] = std::numeric_limits<float>::quiet_NaN();
  });
  EXPECT_TRUE(contains(e, "a firmware fault: pil_duties frame seq")) << e;
  EXPECT_TRUE(contains(e, "duty[0] (joint 1) = nan, expected a finite value in [-1, 1]")) << e;
  EXPECT_FALSE(contains(e, "singular")) << e;
}

TEST(PilHostChecks, EveryFieldOfPilDutiesIsChecked) {
  // Each poisoned field in turn, named in the refusal; the sequence number is the sample's (the 5th sample
  // follows the configuration's commands, so it is never 0).
  struct Case {
    const char* name;
    std::function<void(PilDuties&)> poison;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {
      {"duty[5] (joint 6) = 1.5", [](PilDuties& d) { d.duty[5] = 1.5f; }},
      {"duty[1] (joint 2) = -inf", [&](PilDuties& d) { d.duty[1] = -inf; }},
      {"qd[4] (joint 5) = nan", [&](PilDuties& d) { d.qd[4] = nan; }},
      {"s[3] (joint 4) = inf", [&](PilDuties& d) { d.s[3] = inf; }},
      {"state = 3", [](PilDuties& d) { d.state = 3; }},
      {"fault = 9", [](PilDuties& d) { d.fault = static_cast<std::uint8_t>(kFaultCount); }},
      {"status = 7", [](PilDuties& d) { d.status = 7; }},
  };
  for (const Case& c : cases) {
    const std::string e = run_against([&](int k, PilDuties& d) {
      if (k == 5) c.poison(d);
    });
    EXPECT_TRUE(contains(e, c.name)) << c.name << ": " << e;
    EXPECT_TRUE(contains(e, "pil_duties frame seq")) << e;
  }
}

/// 1-based line of the first line of `path` that starts with `prefix`, 0 if none.
int line_of(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  int n = 0;
  for (std::string l; std::getline(in, l);) {
    ++n;
    if (l.rfind(prefix, 0) == 0) return n;
  }
  return 0;
}

std::string refusal(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    check_pil_scenario(load_scenario(path, sets));
  } catch (const InputError& e) {
    return e.kind() == ErrorKind::bad_file ? e.what() : "another kind";
  }
  return "accepted";
}

TEST(PilHostChecks, CapabilityRefusalsNameTheFileAndTheLineOfTheKey) {
  const std::string dir = std::string(ISMC_SOURCE_DIR) + "/examples/";
  const std::string smc = dir + "two_link_table3_smc.yaml";  // a 2-joint plant, controller smc
  const int model_line = line_of(smc, "  model:");
  ASSERT_GT(model_line, 0);
  EXPECT_EQ(refusal(smc).rfind(smc + ":" + std::to_string(model_line) + ": plant.model: processor-in-the-loop: "
                                   "the firmware drives 6 joints",
                               0),
            0u)
      << refusal(smc);
  const int payload_line = line_of(kTrack, "  nominal_payload:");
  ASSERT_GT(payload_line, 0);
  const std::string p = refusal(kTrack, {"controller.nominal_payload.mass=0.2"});
  EXPECT_EQ(p.rfind(kTrack + ":" + std::to_string(payload_line) + ": controller.nominal_payload: processor-in-the-loop",
                    0),
            0u)
      << p;
  const std::string period = refusal(kTrack, {"sim.period=0.0007", "sim.substep=0.0007"});
  EXPECT_EQ(period.rfind("--set sim.period=0.0007: sim.period: processor-in-the-loop", 0), 0u) << period;
  const std::string delay = refusal(kTrack, {"sensors.delay_samples=1"});
  EXPECT_EQ(delay.rfind("--set sensors.delay_samples=1: sensors.delay_samples", 0), 0u) << delay;
}

TEST(PilHostChecks, AKeyGivenInTheFileIsRefusedAtItsLine) {
  // The tracking case with a nominal payload the firmware's model does not have, written in the file.
  const std::string text_path = ::testing::TempDir() + "pil_payload_in_file.yaml";
  {
    std::ifstream in(kTrack);
    std::ofstream out(text_path);
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("  nominal_payload:", 0) == 0) l = "  nominal_payload: {mass: 0.25}";
      out << l << "\n";
    }
  }
  const int line = line_of(text_path, "  nominal_payload:");
  const std::string e = refusal(text_path);
  EXPECT_EQ(e.rfind(text_path + ":" + std::to_string(line) + ": controller.nominal_payload: processor-in-the-loop", 0),
            0u)
      << e;
}

}  // namespace
}  // namespace ismc
