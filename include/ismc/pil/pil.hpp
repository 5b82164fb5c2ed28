#pragma once
/// @file
/// Processor-in-the-loop (docs/pil.md): the host simulates the plant of a scenario, the firmware computes the
/// control. Every sample, in lockstep:
///   plant angles -> ADC counts (the firmware's calibration, drive::angle_to_count)
///   -> pil_sample frame -> the target: counts to angles, speed estimate, controller, duty of eq. (4.1)
///   -> pil_duties frame -> torque u = u_s (d - qd / w_nl) at the plant's actual speed (drive::duty_to_torque)
///   -> the plant integrated over the sample period with u held (the simulator's RK4 or Dormand-Prince).
/// Targets: the mps2-an385 image in QEMU (`qemu-system-arm -icount`, its UART on a Unix socket), a real
/// board on a serial device, or the twin: the firmware's per-sample pipeline (the same drive/ and control/
/// headers, in float) run on the host, which is what a PIL run is compared against.
/// The result has the columns and metrics of `ismc simulate` (io/trajectory_csv.hpp) plus the firmware's
/// counters and its cost per step.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ismc/run/run.hpp"
#include "ismc/run/scenario.hpp"
#include "ismc/run/trace.hpp"
#include "ismc/link/message_check.hpp"
#include "ismc/link/messages.hpp"

namespace ismc {

/// stream: an already connected byte stream (PilOptions::stream_fd) with a target at its other end, e.g. a
/// test's scripted firmware.
enum class PilTarget { qemu, serial, twin, stream };

/// Faults the host injects into its own pil_sample frames (a PIL soak, docs/pil.md "Soak"): each sample frame
/// is, with these probabilities drawn from one seeded generator, corrupted (one bit of one byte between the
/// delimiters flipped, never into a delimiter), dropped, duplicated (sent twice), reordered (held back and
/// sent after the next intact sample frame; one held at a time) or delayed (sent after delay_s); and every silence_every samples the
/// host goes silent for silence_s (no frame at all). All zero: no injection, the ordinary run.
struct LinkFaults {
  double corrupt = 0, drop = 0, duplicate = 0, reorder = 0, delay = 0;
  double delay_s = 0.02;     ///< a delayed frame waits this long (below miss_timeout_s: it is still answered)
  long silence_every = 0;    ///< samples between silences (0: none)
  double silence_s = 0.0;    ///< wall time of one silence
  double miss_timeout_s = 0.25;  ///< a sample frame not answered within this is a missed sample
  std::uint64_t seed = 14;
  bool enabled() const noexcept {
    return corrupt > 0 || drop > 0 || duplicate > 0 || reorder > 0 || delay > 0 || (silence_every > 0 && silence_s > 0);
  }
};

/// What a soak injected and what caught it.
struct LinkFaultCounts {
  long samples = 0;          ///< sample frames the host made (one per sample of the run)
  long frames_sent = 0;      ///< pil_sample frames written (duplicates and late copies included)
  long corrupt = 0, drop = 0, duplicate = 0, reorder = 0, delay = 0, silences = 0;
  long answered = 0;         ///< samples answered with pil_duties
  long missed = 0;           ///< samples without an answer within miss_timeout_s: zero duty for their period
  long zero_duty_periods = 0;  ///< periods the plant got zero duty (missed, or answered while not running)
  long recoveries = 0;       ///< rearm + start after the firmware's link timeout tripped, acknowledged ok
  long answers_to_bad_frames = 0;  ///< pil_duties whose seq is that of a corrupted, dropped or late frame (must be 0)
  long extra_answers = 0;    ///< more than one pil_duties for one seq (a duplicate acted upon; must be 0)
  long late_answers = 0;     ///< answers to intact frames that came after the miss timeout (a slow host or target)
};

struct PilOptions {
  PilTarget target = PilTarget::qemu;
  std::string elf;                     ///< qemu: the ismc-mps2.elf image (empty: default_firmware_image())
  std::string qemu = "qemu-system-arm";  ///< qemu: the emulator
  std::string serial;                  ///< serial: the device, e.g. /dev/ttyUSB0
  int baud = 115200;                   ///< serial: the firmware's UART0 rate
  int stream_fd = -1;                  ///< stream: the connected descriptor (the link closes it)
  double connect_timeout_s = 20.0;     ///< until the emulator's socket accepts / the first hello answers
  double exchange_timeout_s = 5.0;     ///< one request to its answer (the first one gets 3 tries)
  /// The firmware's link timeout while running, in the target's ms. Under QEMU emulated time runs 2 to 5 times
  /// faster than the wall clock while the firmware waits for the host (docs/pil.md), so 30 s there is a pause
  /// of 6 to 15 s of the host.
  std::uint16_t link_timeout_ms = 30000;
  /// A soak: faults injected into the host's sample frames (qemu, serial, stream targets; the twin has no wire).
  LinkFaults faults;
};

/// The image `ismc pil --qemu` uses by default: $ISMC_FIRMWARE_ELF, else ../firmware/ismc-mps2.elf beside the
/// running program (build/bin/ismc -> build/firmware/ismc-mps2.elf).
std::string default_firmware_image();

/// One connection to a target speaking the link protocol of docs/firmware-protocol.md: starts QEMU or opens
/// the serial device, frames commands with increasing sequence numbers, collects the answers. Also the way
/// the fault tests talk to the firmware. Throws InputError(ErrorKind::firmware) on a failed start, a lost
/// link or a timeout, naming what it waited for.
class PilLink {
 public:
  virtual ~PilLink();
  static std::unique_ptr<PilLink> open(const PilOptions& options);

  /// hello (up to 3 tries: the first exchange after QEMU connects may stall about a second).
  link::HelloReply hello();
  /// Sends m and waits for its ack.
  template <typename M> link::Ack command(const M& m) {
    const std::uint16_t seq = send(m);
    return wait_ack(static_cast<std::uint8_t>(M::kType), seq);
  }
  /// Sends m, expects no answer.
  template <typename M> std::uint16_t send(const M& m) {
    std::uint8_t wire[link::kMaxWireFrame];
    const std::size_t n = link::encode_message(m, seq_, wire, sizeof wire);
    write_bytes(wire, n);
    return seq_++;
  }
  /// One PIL sample and its pil_duties (matched by sequence number).
  link::PilDuties sample(const link::PilSample& s);
  /// One PIL sample through the fault injector (LinkFaults): false if it went unanswered within the miss
  /// timeout (the period then gets zero duty); counts what it injected and saw in `counts`.
  bool sample_with_faults(const link::PilSample& s, const LinkFaults& f, LinkFaultCounts& counts, link::PilDuties& out);
  /// The answers a soak saw so far to bad frames, extra and late ones (into counts).
  void tally_answers(LinkFaultCounts& counts) const noexcept {
    counts.answers_to_bad_frames = bad_answers_;
    counts.extra_answers = extra_answers_;
    counts.late_answers = late_answers_;
  }
  link::Counters counters();
  /// Bytes as they are (fault tests: corrupt frames, garbage).
  void write_bytes(const std::uint8_t* data, std::size_t n);
  /// The next sequence number send() will use (fault tests frame their own).
  std::uint16_t next_seq() const noexcept { return seq_; }
  void skip_seq(std::uint16_t n) noexcept { seq_ = static_cast<std::uint16_t>(seq_ + n); }
  /// Reads for up to timeout_s, decoding and keeping what arrives (fault reports, acks, duties).
  void drain(double timeout_s);
  /// Every fault report received so far, in order.
  const std::vector<link::FaultReport>& fault_reports() const noexcept { return faults_; }
  /// Every pil_duties received so far that no sample() call consumed (late or unexpected answers).
  const std::vector<link::PilDuties>& unclaimed_duties() const noexcept { return unclaimed_; }
  /// The emulator's log (empty for a serial device).
  virtual std::string log() const { return {}; }
  const std::string& description() const noexcept { return what_; }

 protected:
  PilLink(int fd, std::string what, double exchange_timeout_s);
  int fd_ = -1;

 private:
  link::Ack wait_ack(std::uint8_t type, std::uint16_t seq);
  /// Reads and decodes until a frame of type `type` (and, for acks and duties, the sequence number) is there
  /// or timeout_s passes; returns the frame's payload in out.
  bool wait_frame(std::uint8_t type, int seq, double timeout_s, std::vector<std::uint8_t>& out);
  void dispatch(const link::FrameView& f);
  [[noreturn]] void fail(const std::string& what) const;
  /// Refuses a decoded message with a field outside the protocol (link/message_check.hpp), naming the
  /// message, its sequence number, the field, the joint and the value.
  void check(std::uint8_t type, std::uint16_t seq, const link::FieldError& e) const;

  std::string what_;
  double exchange_timeout_s_;
  std::uint16_t seq_ = 1;
  link::FrameDecoder decoder_;
  struct Pending {
    std::uint8_t type;
    std::uint16_t seq;  ///< acks: the command's seq; duties: the sample's seq; others: 0
    std::vector<std::uint8_t> payload;
  };
  std::vector<Pending> inbox_;
  std::vector<link::FaultReport> faults_;
  std::vector<link::PilDuties> unclaimed_;
  // The soak's injector state: its generator, a frame held back for reordering, the seqs of frames that must
  // never be answered, and the answers seen per seq.
  std::uint64_t rng_ = 0;
  bool rng_seeded_ = false;
  std::vector<std::uint8_t> held_;
  /// Per sequence number (reset when the number is used again): 0 not a sample, 1 sent intact, 2 corrupted,
  /// dropped or late (never to be answered), 3 answered, 4 intact but not answered within the miss timeout.
  std::vector<std::uint8_t> seq_state_ = std::vector<std::uint8_t>(65536, 0);
  long bad_answers_ = 0, extra_answers_ = 0, late_answers_ = 0;
  std::uint64_t next_random();
  double uniform() { return static_cast<double>(next_random() >> 11) * 0x1.0p-53; }
};

/// The firmware's side of a run, as reported over the link.
struct PilFirmwareReport {
  bool present = false;  ///< false for the twin
  std::string board;     ///< "lpc1768" or "mps2-an385"
  std::string controller;
  std::string cost_unit;  ///< "instructions" (QEMU -icount) or "cycles" (DWT->CYCCNT on the LPC1768)
  link::Counters counters{};
  /// Per sample run while running: the step's cost (sensor processing + controller + output) and its parts.
  std::uint64_t steps = 0;
  double cost_mean = 0.0, sensor_mean = 0.0, control_mean = 0.0, output_mean = 0.0;
  std::uint32_t cost_max = 0, sensor_max = 0, control_max = 0, output_max = 0;
};

/// The target's torque command against the double-precision host controller on the same counts
/// (the scenario's law and sensing pipeline in double): per joint, the largest |tau_target - tau_double| over the
/// samples both ran, in N m and as a fraction of the joint motor's stall torque u_s (Table 4).
struct PilTorqueVsDouble {
  bool present = false;
  std::array<double, 6> max_abs_nm{};
  std::array<double, 6> max_fraction_of_stall{};
  long samples = 0;
};

struct PilResult {
  LinkFaultCounts link_faults;      ///< a soak's counts (PilOptions::faults enabled)
  ScenarioResult result;            ///< status "ok", a simulator status, or "firmware_fault" / "link_error"
  std::string fault;                ///< the firmware's fault name when it stopped the run
  PilFirmwareReport firmware;
  PilTorqueVsDouble torque_vs_double;  ///< filled for every target (the twin too)
  std::string target;               ///< "qemu", "serial" or "twin"
  double velocity_cutoff_hz = 0.0;  ///< the speed filter the firmware ran with
  int adc_bits = 12;
};

/// Checks that a scenario can run against the firmware: 6 joints, the plant model the firmware carries
/// (built-in iust6r), the firmware's controller law (ISMC), no nominal payload. Throws InputError(bad_file)
/// naming the field.
void check_pil_scenario(const Scenario& scenario);

/// The PIL run: the simulator's closed loop (sim/closed_loop.hpp) with the target as its sample stage; the
/// trace, if given, as for run_scenario(). A link failure is thrown (ErrorKind::firmware); a fault the
/// firmware reports ends the run with status "firmware_fault" and the metrics up to there.
PilResult run_pil(const Scenario& scenario, const PilOptions& options, Trace* trace = nullptr);

/// summary.json of a PIL run: summary_json() plus "target", "sensors" and "firmware" (frames received and
/// dropped, faults, instructions_per_step {mean, max} or cycles_per_step, the breakdown).
nlohmann::json pil_summary_json(const Scenario& scenario, const PilResult& result);

}  // namespace ismc
