#pragma once
/// @file
/// The host's one thread pool: independent jobs (closed-loop runs, DLCC evaluations, gnuplot processes) run
/// on oneTBB's worker threads inside a task arena of the requested size, and the SIGINT/SIGTERM flag that
/// stops them between jobs. Host-side; the interface does not expose oneTBB.

#include <cstddef>
#include <exception>
#include <functional>

namespace ismc {

/// The thread count a request stands for: `threads` if > 0, else the hardware concurrency (at least 1).
int resolve_threads(int threads) noexcept;

/// progress(done, total, index): called after job `index` has finished, `done` jobs having finished so far.
using ParallelProgress = std::function<void(std::size_t done, std::size_t total, std::size_t index)>;

/// Runs body(index, worker) once for each index in [0, count) on min(resolve_threads(threads), count)
/// threads, and returns when every started job has finished. Jobs are started in the order of their index.
/// `worker` is the stable index, in [0, threads), of the thread running the job: no two jobs with the same
/// worker run at the same time, so per-worker state (e.g. one scenario copy per worker) needs no lock. With
/// one thread every job runs on the calling thread with worker 0.
///
/// The first exception a job throws is rethrown once every thread has stopped; jobs not yet started are
/// skipped once a job has failed or interrupted() is set, and in the second case Interrupted is thrown at the
/// end. progress, when given, is called under a lock (one call at a time) after each job that returned.
void run_parallel(std::size_t count, int threads, const std::function<void(std::size_t index, int worker)>& body,
                  const ParallelProgress& progress = {});

/// Set by the SIGINT/SIGTERM/SIGHUP handler of install_interrupt_handler(); checked between jobs.
bool interrupted() noexcept;
/// The signal that set interrupted() (SIGINT if none did).
int interrupt_signal() noexcept;
/// Installs handlers for SIGINT, SIGTERM and SIGHUP that only set the flag and note the signal
/// (async-signal-safe).
void install_interrupt_handler() noexcept;
/// Thrown between jobs once interrupted() is set.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};
/// Throws Interrupted if interrupted() is set.
void check_interrupted();

}  // namespace ismc
