// The host end of the firmware link (pil/pil.hpp): QEMU as a child process with its UART on a Unix socket,
// or a serial device; frames out, frames in, timeouts.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/link/message_check.hpp"
#include "ismc/pil/pil.hpp"
#include "ismc/run/interrupt.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

[[noreturn]] void fail_firmware(const std::string& what) { throw InputError(ErrorKind::firmware, what); }

/// The wire name of a target -> host message type.
const char* type_name(std::uint8_t t) {
  switch (static_cast<link::MsgType>(t)) {
    case link::MsgType::ack: return "ack";
    case link::MsgType::hello_reply: return "hello_reply";
    case link::MsgType::telemetry: return "telemetry";
    case link::MsgType::fault_report: return "fault_report";
    case link::MsgType::pil_duties: return "pil_duties";
    case link::MsgType::counters: return "counters";
    default: return "frame";
  }
}

bool on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
  return false;
}

/// -icount: exact instruction counts (shift=6: 64 ns of emulated time per instruction, SysTick 1.6 ticks per
/// instruction); align=off, sleep=off: emulated time never waits for the wall clock (docs/pil.md).
/// $ISMC_QEMU_ICOUNT overrides it.
std::string icount_option() {
  const char* env = std::getenv("ISMC_QEMU_ICOUNT");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("shift=6,align=off,sleep=off");
}

/// The private folders of `ismc pil --qemu` are named ismc-pil-<pid of ismc>-XXXXXX in the temporary folder.
/// They exist only while the emulator starts (until its socket accepts the connection; the socket and the log
/// are unlinked then), so only a SIGKILL of ismc in that second leaves one; the next start removes every such
/// folder of this user whose ismc process is gone (docs/pil.md, "Signals").
void sweep_stale_folders(const fs::path& tmp) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(tmp, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("ismc-pil-", 0) != 0) continue;
    const std::size_t dash = name.find('-', 9);
    if (dash == std::string::npos) continue;
    const long pid = std::strtol(name.substr(9, dash - 9).c_str(), nullptr, 10);
    struct stat st {};
    if (pid <= 0 || ::lstat(e.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // its ismc still runs
    fs::remove_all(e.path(), ec);
  }
}

/// Kills and reaps the emulator (SIGTERM, then SIGKILL after 0.5 s).
void stop_emulator(pid_t pid) {
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
  }
}

/// QEMU's mps2-an385 running the image, its UART0 on a Unix socket in a private temporary folder.
class QemuLink final : public PilLink {
 public:
  static std::unique_ptr<PilLink> start(const PilOptions& o) {
    const std::string elf = o.elf.empty() ? default_firmware_image() : o.elf;
    if (!fs::is_regular_file(elf))
      fail_firmware(fmt::format("{}: no firmware image (build it with `make firmware`, or give --elf)", elf));
    if (!on_path(o.qemu))
      fail_firmware(fmt::format("{}: not found (Debian package qemu-system-arm; scripts/install-deps installs it)",
                                o.qemu));
    const fs::path tmp = fs::temp_directory_path();
    sweep_stale_folders(tmp);
    std::string tmpl = (tmp / fmt::format("ismc-pil-{}-XXXXXX", ::getpid())).string();
    // Made and registered under the stop lock: a signal the host does not get to handle itself removes it
    // (run/interrupt.hpp).
    RemoveOnStop dir_guard;
    {
      const std::unique_lock<std::recursive_mutex> lock = stop_lock();
      if (::mkdtemp(tmpl.data()) == nullptr)
        fail_firmware(fmt::format("cannot create a folder for the emulator: {}", std::strerror(errno)));
      dir_guard.reset(tmpl);
    }
    const fs::path dir = tmpl;
    const std::string sock = (dir / "uart0.sock").string();
    const std::string log = (dir / "qemu.log").string();
    // The log is opened here and kept open: it stays readable after its folder is removed.
    const int log_fd = ::open(log.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (log_fd < 0) {
      const int err = errno;
      fs::remove_all(dir);
      fail_firmware(fmt::format("{}: cannot create the emulator's log: {}", log, std::strerror(err)));
    }
    const std::vector<std::string> args = {o.qemu,
                                           "-M",
                                           "mps2-an385",
                                           "-nographic",
                                           "-monitor",
                                           "none",
                                           "-semihosting-config",
                                           "enable=on,target=native",
                                           "-icount",
                                           icount_option(),
                                           "-chardev",
                                           "socket,id=uart0,path=" + sock + ",server=on,wait=on",
                                           "-serial",
                                           "chardev:uart0",
                                           "-kernel",
                                           elf};
    std::vector<std::string> argv_all = args;
    // $ISMC_QEMU_ARGS: extra emulator arguments, split at spaces (e.g. "-d int -D /tmp/qemu-int.log").
    if (const char* extra = std::getenv("ISMC_QEMU_ARGS"); extra != nullptr) {
      std::stringstream ss(extra);
      for (std::string w; ss >> w;) argv_all.push_back(w);
    }
    const auto cleanup = [&] {
      ::close(log_fd);
      std::error_code ec;
      fs::remove_all(dir, ec);
    };
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      cleanup();
      fail_firmware(fmt::format("cannot start {}: {}", o.qemu, std::strerror(err)));
    }
    if (pid == 0) {
      // Child: the emulator, its output into the log, no terminal input. Its own process group keeps a
      // terminal's Ctrl-C away from it (the host stops it itself); the parent-death signal ends it if the host
      // dies without doing so (SIGKILL), and the getppid() check closes the race of a parent gone before it.
      ::setpgid(0, 0);
      if (!set_death_signal(parent)) ::_exit(126);
      const int in = ::open("/dev/null", O_RDONLY);
      if (in >= 0) ::dup2(in, 0);
      ::dup2(log_fd, 1);
      ::dup2(log_fd, 2);
      std::vector<char*> argv;
      for (const std::string& a : argv_all) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    // Parent: connect once QEMU listens (it waits for us before it starts the CPU). From here until the link is
    // closed a stop by the watcher kills the emulator's process group.
    auto stop_guard = std::make_unique<KillOnStop>(pid, true);
    const auto t0 = Clock::now();
    int fd = -1;
    while (fd < 0) {
      int status = 0;
      if (interrupted()) {
        stop_emulator(pid);
        cleanup();
        throw Interrupted();
      }
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        const std::string text = slurp_fd(log_fd);
        cleanup();
        fail_firmware(fmt::format("{} exited before its UART connected (status {}): {}", o.qemu, status, text));
      }
      fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
      if (fd >= 0 && ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        ::close(fd);
        fd = -1;
      }
      if (fd < 0) {
        if (seconds_since(t0) > o.connect_timeout_s) {
          stop_emulator(pid);
          const std::string text = slurp_fd(log_fd);
          cleanup();
          fail_firmware(fmt::format("{}: its UART socket did not accept a connection within {} s: {}", o.qemu,
                                    o.connect_timeout_s, text));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    // Connected: the folder has served its purpose (the emulator keeps its listening socket and its log open).
    ::unlink(sock.c_str());
    ::unlink(log.c_str());
    std::error_code ec;
    fs::remove_all(dir, ec);
    dir_guard.release();
    return std::unique_ptr<PilLink>(new QemuLink(fd, pid, log_fd, o, std::move(stop_guard)));
  }

  ~QemuLink() override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    stop_emulator(pid_);
    ::close(log_fd_);
  }

  std::string log() const override { return slurp_fd(log_fd_); }

  /// The emulator's output so far, from the start of its log.
  static std::string slurp_fd(int fd) {
    std::string s;
    char buf[4096];
    for (off_t at = 0;;) {
      const ssize_t n = ::pread(fd, buf, sizeof buf, at);
      if (n <= 0) break;
      s.append(buf, static_cast<std::size_t>(n));
      at += n;
      if (s.size() > (1u << 20)) break;
    }
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s.empty() ? std::string("(no output)") : s;
  }

 private:
  QemuLink(int fd, pid_t pid, int log_fd, const PilOptions& o, std::unique_ptr<KillOnStop> stop_guard)
      : PilLink(fd, fmt::format("QEMU mps2-an385 ({})", o.elf.empty() ? default_firmware_image() : o.elf),
                o.exchange_timeout_s),
        pid_(pid),
        log_fd_(log_fd),
        stop_guard_(std::move(stop_guard)) {}

  pid_t pid_;
  int log_fd_;
  std::unique_ptr<KillOnStop> stop_guard_;
};

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}

/// A real board on a serial device, raw 8N1.
class SerialLink final : public PilLink {
 public:
  static std::unique_ptr<PilLink> start(const PilOptions& o) {
    const speed_t sp = baud_constant(o.baud);
    if (sp == B0) throw InputError(ErrorKind::usage, fmt::format("--baud: {} is not a supported rate", o.baud));
    const int fd = ::open(o.serial.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) fail_firmware(fmt::format("{}: cannot open: {}", o.serial, std::strerror(errno)));
    termios t{};
    if (::tcgetattr(fd, &t) != 0) {
      const int err = errno;
      ::close(fd);
      fail_firmware(fmt::format("{}: not a serial device: {}", o.serial, std::strerror(err)));
    }
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    ::cfsetispeed(&t, sp);
    ::cfsetospeed(&t, sp);
    if (::tcsetattr(fd, TCSANOW, &t) != 0) {
      const int err = errno;
      ::close(fd);
      fail_firmware(fmt::format("{}: cannot configure {} 8N1: {}", o.serial, o.baud, std::strerror(err)));
    }
    ::tcflush(fd, TCIOFLUSH);
    return std::unique_ptr<PilLink>(new SerialLink(fd, o));
  }
  ~SerialLink() override {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  SerialLink(int fd, const PilOptions& o) : PilLink(fd, o.serial, o.exchange_timeout_s) {}
};

/// A connected descriptor given by the caller (PilTarget::stream).
class StreamLink final : public PilLink {
 public:
  explicit StreamLink(const PilOptions& o) : PilLink(o.stream_fd, "the target on the stream", o.exchange_timeout_s) {}
  ~StreamLink() override {
    if (fd_ >= 0) ::close(fd_);
  }
};

}  // namespace

std::string default_firmware_image() {
  if (const char* env = std::getenv("ISMC_FIRMWARE_ELF"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "build/firmware/ismc-mps2.elf";
  return (exe.parent_path().parent_path() / "firmware" / "ismc-mps2.elf").string();
}

PilLink::PilLink(int fd, std::string what, double exchange_timeout_s)
    : fd_(fd), what_(std::move(what)), exchange_timeout_s_(exchange_timeout_s) {}

PilLink::~PilLink() = default;

std::unique_ptr<PilLink> PilLink::open(const PilOptions& o) {
  ::signal(SIGPIPE, SIG_IGN);  // a dead emulator is a failed write, not the end of the host
  switch (o.target) {
    case PilTarget::qemu: return QemuLink::start(o);
    case PilTarget::serial: return SerialLink::start(o);
    case PilTarget::stream:
      if (o.stream_fd < 0) throw InputError(ErrorKind::usage, "the stream target needs a connected descriptor");
      return std::unique_ptr<PilLink>(new StreamLink(o));
    case PilTarget::twin: break;
  }
  throw InputError(ErrorKind::usage, "the twin target runs on the host and has no link");
}

void PilLink::fail(const std::string& what) const {
  const std::string lg = log();
  fail_firmware(lg.empty() ? fmt::format("{}: {}", what_, what) : fmt::format("{}: {} (emulator: {})", what_, what, lg));
}

void PilLink::write_bytes(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  const auto t0 = Clock::now();
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EINTR && errno != EAGAIN) fail(fmt::format("write failed: {}", std::strerror(errno)));
    check_interrupted();
    if (seconds_since(t0) > exchange_timeout_s_) fail("write timed out");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, 10);
  }
}

void PilLink::check(std::uint8_t type, std::uint16_t seq, const link::FieldError& e) const {
  if (!e) return;
  const std::string field = e.joint >= 0 ? fmt::format("{}[{}] (joint {})", e.field, e.joint, e.joint + 1) : e.field;
  fail(fmt::format("a firmware fault: {} frame seq {} has {} = {}, expected {} (its CRC and length are good, its "
                   "content is not what the firmware sends); refused, nothing of it applied",
                   type_name(type), seq, field, e.value, e.expected));
}

void PilLink::dispatch(const link::FrameView& f) {
  Pending p{f.type, 0, std::vector<std::uint8_t>(f.payload, f.payload + f.len)};
  if (f.type == static_cast<std::uint8_t>(link::MsgType::fault_report)) {
    link::FaultReport r;
    if (link::decode_message(f, r)) {
      check(f.type, f.seq, link::check_fields(r));
      faults_.push_back(r);
    }
    return;
  }
  if (f.type == static_cast<std::uint8_t>(link::MsgType::ack)) {
    link::Ack a;
    if (link::decode_message(f, a)) p.seq = a.command_seq;
  } else if (f.type == static_cast<std::uint8_t>(link::MsgType::pil_duties)) {
    link::PilDuties d;
    if (link::decode_message(f, d)) {
      p.seq = d.sample_seq;
      // A soak's bookkeeping: an answer to a frame that must not be acted upon, or a second answer.
      std::uint8_t& st = seq_state_[d.sample_seq];
      if (st == 2) {
        ++bad_answers_;
        return;
      }
      if (st == 3) {
        ++extra_answers_;
        return;
      }
      if (st == 4) {  // its period already ran with zero duty
        ++late_answers_;
        st = 3;
        return;
      }
      if (st == 1) st = 3;
    }
  }
  inbox_.push_back(std::move(p));
}

bool PilLink::wait_frame(std::uint8_t type, int seq, double timeout_s, std::vector<std::uint8_t>& out) {
  const auto t0 = Clock::now();
  for (;;) {
    for (std::size_t i = 0; i < inbox_.size(); ++i) {
      if (inbox_[i].type == type && (seq < 0 || inbox_[i].seq == static_cast<std::uint16_t>(seq))) {
        out = std::move(inbox_[i].payload);
        inbox_.erase(inbox_.begin() + static_cast<std::ptrdiff_t>(i));
        return true;
      }
    }
    check_interrupted();  // a SIGINT, SIGTERM or SIGHUP (run/parallel.hpp) ends the wait within 0.1 s
    const double left = timeout_s - seconds_since(t0);
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, std::min(100, static_cast<int>(left * 1000.0) + 1));
    if (r < 0 && errno != EINTR) fail(fmt::format("poll failed: {}", std::strerror(errno)));
    if (r <= 0) continue;
    std::uint8_t buf[512];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n == 0 || (p.revents & (POLLHUP | POLLERR)) != 0) {
      if (n <= 0) fail("the link closed (the target stopped)");
    }
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      fail(fmt::format("read failed: {}", std::strerror(errno)));
    }
    for (ssize_t i = 0; i < n; ++i)
      if (decoder_.push(buf[i])) dispatch(decoder_.frame());
  }
}

void PilLink::drain(double timeout_s) {
  std::vector<std::uint8_t> none;
  wait_frame(0xFF, -1, timeout_s, none);  // no frame has type 0xFF: reads until the time is up
  for (Pending& p : inbox_) {
    if (p.type != static_cast<std::uint8_t>(link::MsgType::pil_duties)) continue;
    link::PilDuties d;
    const link::FrameView f{p.type, 0, static_cast<std::uint8_t>(p.payload.size()), p.payload.data()};
    if (link::decode_message(f, d)) {
      check(p.type, p.seq, link::check_fields(d));
      unclaimed_.push_back(d);
    }
  }
  std::erase_if(inbox_, [](const Pending& p) { return p.type == static_cast<std::uint8_t>(link::MsgType::pil_duties); });
}

link::Ack PilLink::wait_ack(std::uint8_t type, std::uint16_t seq) {
  std::vector<std::uint8_t> payload;
  if (!wait_frame(static_cast<std::uint8_t>(link::MsgType::ack), seq, exchange_timeout_s_, payload))
    fail(fmt::format("no answer to command 0x{:02x} (seq {}) within {} s", type, seq, exchange_timeout_s_));
  link::Ack a;
  const link::FrameView f{static_cast<std::uint8_t>(link::MsgType::ack), seq, static_cast<std::uint8_t>(payload.size()),
                          payload.data()};
  if (!link::decode_message(f, a)) fail("malformed ack");
  check(f.type, seq, link::check_fields(a));
  return a;
}

link::HelloReply PilLink::hello() {
  std::vector<std::uint8_t> payload;
  for (int attempt = 0; attempt < 3; ++attempt) {
    send(link::Hello{});
    if (wait_frame(static_cast<std::uint8_t>(link::MsgType::hello_reply), -1, exchange_timeout_s_, payload)) {
      link::HelloReply h;
      const link::FrameView f{static_cast<std::uint8_t>(link::MsgType::hello_reply), 0,
                              static_cast<std::uint8_t>(payload.size()), payload.data()};
      if (!link::decode_message(f, h)) fail("malformed hello_reply");
      check(f.type, 0, link::check_fields(h));
      return h;
    }
  }
  fail(fmt::format("no hello_reply in 3 tries of {} s", exchange_timeout_s_));
}

link::PilDuties PilLink::sample(const link::PilSample& s) {
  const std::uint16_t seq = send(s);
  std::vector<std::uint8_t> payload;
  if (!wait_frame(static_cast<std::uint8_t>(link::MsgType::pil_duties), seq, exchange_timeout_s_, payload)) {
    // Say what the firmware saw, if it still answers.
    std::string seen;
    send(link::GetCounters{});
    std::vector<std::uint8_t> cp;
    link::Counters c;
    if (wait_frame(static_cast<std::uint8_t>(link::MsgType::counters), -1, 1.0, cp) &&
        link::decode_message(link::FrameView{static_cast<std::uint8_t>(link::MsgType::counters), 0,
                                             static_cast<std::uint8_t>(cp.size()), cp.data()},
                             c))
      seen = fmt::format("; the firmware counts {} frames, {} CRC errors, {} length errors, {} oversize, {} out of "
                         "sequence, {} receive overflows, {} transmit overflows, {} samples",
                         c.frames_ok, c.crc_errors, c.length_errors, c.oversize, c.seq_dropped, c.rx_overflow,
                         c.tx_overflow, c.samples);
    else
      seen = "; the firmware does not answer get_counters either";
    fail(fmt::format("no pil_duties for sample seq {} within {} s{}", seq, exchange_timeout_s_, seen));
  }
  link::PilDuties d;
  const link::FrameView f{static_cast<std::uint8_t>(link::MsgType::pil_duties), seq,
                          static_cast<std::uint8_t>(payload.size()), payload.data()};
  if (!link::decode_message(f, d)) fail("malformed pil_duties");
  check(f.type, seq, link::check_fields(d));
  return d;
}

std::uint64_t PilLink::next_random() {
  // splitmix64 (Steele, Lea, Flood 2014): a small generator with a fixed seed, the same faults on every run.
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {
/// Sleeps for s seconds, ending early (Interrupted) on SIGINT, SIGTERM or SIGHUP.
void interruptible_sleep(double s) {
  const auto t0 = Clock::now();
  while (seconds_since(t0) < s) {
    check_interrupted();
    std::this_thread::sleep_for(std::chrono::milliseconds(std::clamp(static_cast<int>((s - seconds_since(t0)) * 1000.0), 1, 50)));
  }
}
}  // namespace

bool PilLink::sample_with_faults(const link::PilSample& s, const LinkFaults& f, LinkFaultCounts& c, link::PilDuties& out) {
  if (!rng_seeded_) {
    rng_ = f.seed;
    rng_seeded_ = true;
  }
  ++c.samples;
  if (f.silence_every > 0 && f.silence_s > 0 && c.samples % f.silence_every == 0) {
    ++c.silences;
    interruptible_sleep(f.silence_s);
  }
  const std::uint16_t seq = seq_++;
  std::uint8_t wire[link::kMaxWireFrame];
  const std::size_t n = link::encode_message(s, seq, wire, sizeof wire);
  seq_state_[seq] = 1;
  const double r = uniform();
  double edge = f.corrupt;
  const auto send_now = [&](const std::uint8_t* w, std::size_t k) {
    write_bytes(w, k);
    ++c.frames_sent;
  };
  if (r < edge) {
    // One bit of one byte between the delimiters; a flip that would make a 0x00 flips the next bit instead
    // (a delimiter would split the frame in two: two errors for one fault).
    ++c.corrupt;
    const std::size_t at = 1 + static_cast<std::size_t>(next_random() % (n - 2));
    int bit = static_cast<int>(next_random() % 8);
    if ((wire[at] ^ (1u << bit)) == 0) bit = (bit + 1) % 8;
    wire[at] = static_cast<std::uint8_t>(wire[at] ^ (1u << bit));
    seq_state_[seq] = 2;
    send_now(wire, n);
  } else if (r < (edge += f.drop)) {
    ++c.drop;
    seq_state_[seq] = 2;
  } else if (r < (edge += f.duplicate)) {
    ++c.duplicate;
    send_now(wire, n);
    send_now(wire, n);
  } else if (r < (edge += f.reorder) && held_.empty()) {
    // Held back: it goes out after the next intact sample frame, late and out of order. (One at a time: while
    // a frame is held, a frame drawn for reordering goes out intact, so the late one always follows a newer.)
    ++c.reorder;
    seq_state_[seq] = 2;
    held_.assign(wire, wire + n);
  } else if (r < edge) {
    send_now(wire, n);
  } else if (r < (edge += f.delay)) {
    ++c.delay;
    interruptible_sleep(f.delay_s);
    send_now(wire, n);
  } else {
    send_now(wire, n);
  }
  if (!held_.empty() && seq_state_[seq] != 2) {
    send_now(held_.data(), held_.size());
    held_.clear();
  }
  std::vector<std::uint8_t> payload;
  const bool got = wait_frame(static_cast<std::uint8_t>(link::MsgType::pil_duties), seq, f.miss_timeout_s, payload);
  c.answers_to_bad_frames = bad_answers_;
  c.extra_answers = extra_answers_;
  c.late_answers = late_answers_;
  if (!got) {
    if (seq_state_[seq] == 1) seq_state_[seq] = 4;
    ++c.missed;
    return false;
  }
  const link::FrameView fv{static_cast<std::uint8_t>(link::MsgType::pil_duties), seq,
                           static_cast<std::uint8_t>(payload.size()), payload.data()};
  if (!link::decode_message(fv, out)) fail("malformed pil_duties");
  check(fv.type, seq, link::check_fields(out));
  ++c.answered;
  return true;
}

link::Counters PilLink::counters() {
  send(link::GetCounters{});
  std::vector<std::uint8_t> payload;
  if (!wait_frame(static_cast<std::uint8_t>(link::MsgType::counters), -1, exchange_timeout_s_, payload))
    fail(fmt::format("no counters within {} s", exchange_timeout_s_));
  link::Counters c;
  const link::FrameView f{static_cast<std::uint8_t>(link::MsgType::counters), 0,
                          static_cast<std::uint8_t>(payload.size()), payload.data()};
  if (!link::decode_message(f, c)) fail("malformed counters");
  check(f.type, 0, link::check_fields(c));
  return c;
}

}  // namespace ismc
