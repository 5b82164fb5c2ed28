// Stopping on a signal (run/interrupt.hpp): a command that does not end itself is stopped by the watcher, which
// removes what was registered, kills the registered children and ends the process as the signal would.
#include "ismc/run/interrupt.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

/// Forks; the child runs body and then spins (a command that never checks the flag). Returns the child's pid.
template <typename F> pid_t spawn(F body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    while (true) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

/// Waits for pid; returns its status and the time it took (s).
int wait_for(pid_t pid, double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return status;
}

TEST(Interrupt, AProcessThatDoesNotEndItselfIsStoppedAndItsRegistrationsUndone) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path dir = fs::temp_directory_path() / ("ismc_interrupt_" + std::to_string(::getpid()) + "_" +
                                                      std::to_string(sig));
    fs::remove_all(dir);
    fs::create_directories(dir / "staging");
    std::ofstream(dir / "staging" / "half.csv") << "t,q1\n0,";
    std::ofstream(dir / "kept.txt") << "not registered\n";
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t pid = spawn([&] {
      ismc::install_interrupt_handler();
      static ismc::RemoveOnStop staging(dir / "staging");
      // A child of the command: a process that would run for a minute. No death signal here: only the
      // registration can end it.
      const pid_t sleeper = ::fork();
      if (sleeper == 0) {
        ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      static ismc::KillOnStop child(sleeper, false);
      const std::string text = std::to_string(sleeper) + "\n";
      (void)!::write(pipe_fds[1], text.data(), text.size());
      ::raise(sig);
    });
    ASSERT_GT(pid, 0);
    ::close(pipe_fds[1]);
    char buf[32] = {};
    ASSERT_GT(::read(pipe_fds[0], buf, sizeof buf - 1), 0);
    ::close(pipe_fds[0]);
    const pid_t sleeper = static_cast<pid_t>(std::atol(buf));
    double seconds = 0.0;
    const int status = wait_for(pid, seconds);
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig << ": status " << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    // The grace is 0.5 s; the stop itself takes a few milliseconds.
    EXPECT_LT(seconds, 2.0) << "signal " << sig;
    EXPECT_FALSE(fs::exists(dir / "staging")) << "signal " << sig;
    EXPECT_FALSE(fs::exists(dir / "staging.stopped")) << "signal " << sig;
    EXPECT_TRUE(fs::exists(dir / "kept.txt"));
    // The child was killed and reaped by the stopped process: its pid names no process any more.
    EXPECT_NE(::kill(sleeper, 0), 0) << "signal " << sig << ": the child " << sleeper << " outlived the stop";
    if (::kill(sleeper, 0) == 0) ::kill(sleeper, SIGKILL);
    fs::remove_all(dir);
  }
}

TEST(Interrupt, ARegistrationReleasedBeforeTheSignalIsLeftAlone) {
  const fs::path dir = fs::temp_directory_path() / ("ismc_interrupt_released_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "committed");
  const pid_t pid = spawn([&] {
    ismc::install_interrupt_handler();
    static ismc::RemoveOnStop guard(dir / "committed");
    guard.release();  // renamed into place: now the user's output
    ::raise(SIGTERM);
  });
  double seconds = 0.0;
  const int status = wait_for(pid, seconds);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(fs::exists(dir / "committed"));
  fs::remove_all(dir);
}

TEST(Interrupt, AChildDiesWithItsParentEvenOnSigkill) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = spawn([&] {
    const pid_t parent = ::getpid();
    const pid_t sleeper = ::fork();
    if (sleeper == 0) {
      if (!ismc::set_death_signal(parent)) ::_exit(125);
      ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const std::string text = std::to_string(sleeper) + "\n";
    (void)!::write(pipe_fds[1], text.data(), text.size());
  });
  ::close(pipe_fds[1]);
  char buf[32] = {};
  ASSERT_GT(::read(pipe_fds[0], buf, sizeof buf - 1), 0);
  ::close(pipe_fds[0]);
  const pid_t sleeper = static_cast<pid_t>(std::atol(buf));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the sleeper has exec'd
  ASSERT_EQ(::kill(sleeper, 0), 0);
  ::kill(pid, SIGKILL);
  double seconds = 0.0;
  wait_for(pid, seconds);
  // Orphaned, the sleeper gets SIGKILL at once; it is reaped by init (or a subreaper), so poll for its end.
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    std::ifstream stat("/proc/" + std::to_string(sleeper) + "/stat");
    std::string line;
    std::getline(stat, line);
    // Gone, or a zombie waiting for its new parent to reap it.
    gone = !stat || line.find(") Z ") != std::string::npos;
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the child " << sleeper << " outlived its parent";
}

}  // namespace
