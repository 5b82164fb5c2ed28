// The host's thread pool on oneTBB, and the interrupt flag (run/parallel.hpp).
#include "ismc/run/parallel.hpp"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

namespace ismc {

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

std::atomic<int> g_signal{SIGINT};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free signal number");

extern "C" void on_interrupt(int sig) {
  g_signal.store(sig);
  g_interrupted.store(true);
}

/// What the threads of one run_parallel() call share.
class Jobs {
 public:
  Jobs(std::size_t count, const std::function<void(std::size_t, int)>& body, const ParallelProgress& progress)
      : count_(count), body_(body), progress_(progress) {}

  /// Takes jobs in the order of their index until none is left, one failed or the flag is set.
  void work(int worker) {
    while (true) {
      const std::size_t k = next_.fetch_add(1);
      if (k >= count_ || failed_.load() || interrupted()) return;
      try {
        body_(k, worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu_);
        if (!first_) first_ = std::current_exception();
        failed_.store(true);
        return;
      }
      if (progress_) {
        const std::lock_guard<std::mutex> lock(mu_);
        progress_(++done_, count_, k);
      }
    }
  }

  /// After every thread has stopped: the first exception, else Interrupted if the flag was set.
  void finish() const {
    if (first_) std::rethrow_exception(first_);
    check_interrupted();
  }

 private:
  const std::size_t count_;
  const std::function<void(std::size_t, int)>& body_;
  const ParallelProgress& progress_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::mutex mu_;
  std::exception_ptr first_;
  std::size_t done_ = 0;
};

}  // namespace

int resolve_threads(int threads) noexcept {
  return threads > 0 ? threads : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

void run_parallel(std::size_t count, int threads, const std::function<void(std::size_t, int)>& body,
                  const ParallelProgress& progress) {
  Jobs jobs(count, body, progress);
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(threads)),
                                                       std::max<std::size_t>(count, 1)));
  if (n == 1) {
    jobs.work(0);
    jobs.finish();
    return;
  }
  // oneTBB starts as many workers as the machine has hardware threads; a larger request (e.g. for jobs that
  // wait on gnuplot processes) raises that limit for the duration of the call.
  std::optional<tbb::global_control> limit;
  if (n > tbb::info::default_concurrency()) limit.emplace(tbb::global_control::max_allowed_parallelism, n);
  tbb::task_arena arena(n);
  arena.execute([&] {
    tbb::task_group group;
    for (int i = 0; i < n; ++i)
      group.run([&] {
        // Isolated: while this job waits inside a nested parallel call, its thread takes no other job of
        // this call, so its slot index is a worker index no other running job has.
        tbb::this_task_arena::isolate([&] { jobs.work(tbb::this_task_arena::current_thread_index()); });
      });
    group.wait();
  });
  jobs.finish();
}

bool interrupted() noexcept { return g_interrupted.load(); }

int interrupt_signal() noexcept { return g_signal.load(); }

void install_interrupt_handler() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGHUP, &sa, nullptr);
}

void check_interrupted() {
  if (interrupted()) throw Interrupted();
}

}  // namespace ismc
