// Stopping on a signal: the flag, the watcher thread and the registry of what a stop removes and kills
// (run/interrupt.hpp).
#include "ismc/run/interrupt.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <utility>

namespace ismc {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");
int g_wake[2] = {-1, -1};  // the handler writes a byte to [1]; the watcher reads [0]

/// How long a command has to end itself after the signal before the watcher stops it.
constexpr int kGraceMs = 500;

struct Child {
  pid_t pid;
  bool group;
};

struct Registry {
  std::recursive_mutex mu;
  long next = 1;
  std::map<long, fs::path> paths;
  std::map<long, Child> children;
};

/// Never destroyed: the watcher may use it while static destructors run at exit.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

extern "C" void on_signal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
  g_interrupted.store(true);
  const unsigned char b = 1;
  const ssize_t n = ::write(g_wake[1], &b, 1);  // non-blocking: a full pipe already wakes the watcher
  (void)n;
}

[[noreturn]] void stop_process(int sig) {
  Registry& r = registry();
  r.mu.lock();  // kept: the process ends holding it, so no output is renamed into place after this point
  for (const auto& [id, c] : r.children) {
    ::kill(c.group ? -c.pid : c.pid, SIGKILL);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  int removed = 0;
  for (const auto& [id, p] : r.paths) {
    std::error_code ec;
    // Renamed first: a thread still writing by the old name cannot put a new file into what is being removed.
    fs::path doomed = p;
    doomed += ".stopped";
    if (fs::exists(fs::symlink_status(p, ec))) {
      fs::rename(p, doomed, ec);
      fs::remove_all(ec ? p : doomed, ec);
      ++removed;
    }
  }
  std::fprintf(stderr, "\nismc: stopped by %s (%d staging file%s or folder%s removed, %zu child process%s killed); "
                       "the outputs are as they were before the command\n",
               sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "a signal", removed,
               removed == 1 ? "" : "s", removed == 1 ? "" : "s", r.children.size(),
               r.children.size() == 1 ? "" : "es");
  std::fflush(stderr);
  ::signal(sig, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::kill(::getpid(), sig);
  ::pause();
  ::_exit(128 + sig);
}

void watch() {
  unsigned char b = 0;
  while (::read(g_wake[0], &b, 1) < 0 && errno == EINTR) {
  }
  // The grace: the command ends itself if it checks the flag; a second signal ends the wait.
  pollfd p{g_wake[0], POLLIN, 0};
  while (::poll(&p, 1, kGraceMs) < 0 && errno == EINTR) {
  }
  stop_process(g_signal.load());
}

long add_path(fs::path path) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mu);
  const long id = r.next++;
  r.paths.emplace(id, std::move(path));
  return id;
}

}  // namespace

bool interrupted() noexcept { return g_interrupted.load(); }

int interrupt_signal() noexcept { return g_signal.load(); }

void install_interrupt_handler() noexcept {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::pipe2(g_wake, O_CLOEXEC) != 0) return;
    ::fcntl(g_wake[1], F_SETFL, ::fcntl(g_wake[1], F_GETFL) | O_NONBLOCK);
    try {
      std::thread(watch).detach();
    } catch (...) {
      return;  // no watcher: the signals keep their default action
    }
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  });
}

void check_interrupted() {
  if (interrupted()) throw Interrupted();
}

RemoveOnStop::RemoveOnStop(fs::path path) : id_(add_path(std::move(path))) {}

RemoveOnStop::~RemoveOnStop() { release(); }

void RemoveOnStop::reset(fs::path path) {
  release();
  id_ = add_path(std::move(path));
}

void RemoveOnStop::release() noexcept {
  if (id_ == 0) return;
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mu);
  r.paths.erase(id_);
  id_ = 0;
}

KillOnStop::KillOnStop(pid_t pid, bool group) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mu);
  id_ = r.next++;
  r.children.emplace(id_, Child{pid, group});
}

KillOnStop::~KillOnStop() {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mu);
  r.children.erase(id_);
}

std::unique_lock<std::recursive_mutex> stop_lock() { return std::unique_lock<std::recursive_mutex>(registry().mu); }

bool set_death_signal(pid_t parent) noexcept {
  if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0) return false;
  if (::getppid() != parent) return false;  // the parent died before the death signal was set
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &sa, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  return true;
}

}  // namespace ismc
