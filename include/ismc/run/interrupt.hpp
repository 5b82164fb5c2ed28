#pragma once
/// @file
/// Stopping on a signal. install_interrupt_handler() makes SIGINT, SIGTERM and SIGHUP set a flag (checked between
/// jobs: interrupted(), check_interrupted()) and wake a watcher thread. A command that checks the flag ends
/// itself (Interrupted, then apps' end_interrupted); if it has not ended 0.5 s after the signal (a long
/// simulation, a search, a file being written) the watcher stops the process: it kills the registered child
/// processes, removes the registered staging folders and temporary files, and ends the process as the signal
/// would (the shell sees 128 + the signal). Either way nothing half-written and no child outlives the command.
///
/// The registrations are RAII guards. A staged output is renamed into place under stop_lock(), so a stop sees
/// the output either before the rename (and removes the staging folder) or after it (the new output, whole).
/// Children are also made to die with the process on SIGKILL (set_death_signal() in the forked child), which no
/// handler can catch. Host-only.

#include <sys/types.h>

#include <exception>
#include <filesystem>
#include <mutex>

namespace ismc {

/// Set once SIGINT, SIGTERM or SIGHUP has arrived after install_interrupt_handler().
bool interrupted() noexcept;
/// The first of those signals that arrived, 0 if none.
int interrupt_signal() noexcept;
/// Installs the handlers (idempotent) and starts the watcher thread on the first call.
void install_interrupt_handler() noexcept;
/// Thrown between jobs once interrupted() is set.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};
/// Throws Interrupted if interrupted() is set.
void check_interrupted();

/// While alive, `path` (a file or a folder) is removed if a signal stops the process. release() forgets it
/// (the path has been renamed into place or removed by its owner).
class RemoveOnStop {
 public:
  RemoveOnStop() = default;
  explicit RemoveOnStop(std::filesystem::path path);
  ~RemoveOnStop();
  /// Registers `path` (after forgetting any earlier one).
  void reset(std::filesystem::path path);
  RemoveOnStop(const RemoveOnStop&) = delete;
  RemoveOnStop& operator=(const RemoveOnStop&) = delete;
  void release() noexcept;

 private:
  long id_ = 0;
};

/// While alive, the child `pid` (and its process group when `group`) is killed with SIGKILL and reaped if a
/// signal stops the process.
class KillOnStop {
 public:
  KillOnStop(pid_t pid, bool group);
  ~KillOnStop();
  KillOnStop(const KillOnStop&) = delete;
  KillOnStop& operator=(const KillOnStop&) = delete;

 private:
  long id_ = 0;
};

/// Held while an output is made and registered, or renamed into place; a stop waits for it. Recursive: the
/// registrations may be made while it is held.
std::unique_lock<std::recursive_mutex> stop_lock();

/// In a forked child before exec (async-signal-safe): SIGKILL when the parent dies, and the signal mask and
/// the dispositions of SIGINT, SIGTERM, SIGHUP and SIGPIPE of a fresh process. `parent` is getpid() of the
/// parent taken before fork(). Returns false if the parent is already gone (the child should _exit). Linux
/// sends the death signal when the thread that forked ends, so fork from a thread that outlives the child
/// (the main thread or a pool worker, which live as long as the process).
bool set_death_signal(pid_t parent) noexcept;

}  // namespace ismc
