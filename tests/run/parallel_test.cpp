// The host's thread pool (run/parallel.hpp): every job runs once with a worker index no running job shares,
// as many threads as asked run at once (also more than the machine has), the first exception comes back
// after the others stopped and later jobs are skipped, progress is serialised, and the interrupt flag stops
// the jobs and throws Interrupted.
#include "ismc/run/parallel.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

TEST(Parallel, EveryJobRunsOnceWithAWorkerIndexNoRunningJobShares) {
  for (const int threads : {1, 2, 3, 8}) {
    const std::size_t n = 200;
    std::vector<std::atomic<int>> runs(n);
    std::vector<std::atomic<int>> busy(static_cast<std::size_t>(threads));
    std::atomic<bool> shared{false}, out_of_range{false};
    ismc::run_parallel(n, threads, [&](std::size_t i, int w) {
      if (w < 0 || w >= threads) {
        out_of_range = true;
        return;
      }
      if (busy[static_cast<std::size_t>(w)].fetch_add(1) != 0) shared = true;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      ++runs[i];
      busy[static_cast<std::size_t>(w)].fetch_sub(1);
    });
    EXPECT_FALSE(out_of_range) << threads;
    EXPECT_FALSE(shared) << threads;
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << "job " << i << ", " << threads << " threads";
  }
}

TEST(Parallel, OneThreadRunsEveryJobOnTheCallingThreadInOrder) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::size_t> order;
  ismc::run_parallel(5, 1, [&](std::size_t i, int w) {
    EXPECT_EQ(w, 0);
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  ismc::run_parallel(0, 4, [&](std::size_t, int) { ADD_FAILURE() << "no job to run"; });
}

TEST(Parallel, AsManyThreadsAsAskedRunAtOnce) {
  // Each job waits until all have started: that only ends if `threads` of them run at the same time, here
  // twice the hardware threads. The wait is bounded so that a failure does not hang the test.
  const int threads = 2 * ismc::resolve_threads(0);
  std::mutex mu;
  std::condition_variable cv;
  int arrived = 0;
  std::atomic<int> met{0};
  ismc::run_parallel(static_cast<std::size_t>(threads), threads, [&](std::size_t, int) {
    std::unique_lock<std::mutex> lock(mu);
    ++arrived;
    cv.notify_all();
    if (cv.wait_for(lock, std::chrono::seconds(20), [&] { return arrived == threads; })) ++met;
  });
  EXPECT_EQ(met.load(), threads);
}

TEST(Parallel, TheFirstExceptionIsRethrownAndLaterJobsAreSkipped) {
  for (const int threads : {1, 4}) {
    std::atomic<int> after{0};
    try {
      ismc::run_parallel(1000, threads, [&](std::size_t i, int) {
        if (i == 3) throw std::runtime_error("job 3");
        if (i > 100) ++after;
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      });
      ADD_FAILURE() << "expected the exception of job 3";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "job 3");
    }
    // Jobs are started in index order and none is started after the failure: with one thread none beyond
    // it runs, with more only those already under way.
    if (threads == 1) {
      EXPECT_EQ(after.load(), 0);
    }
    EXPECT_LT(after.load(), 100) << threads;
  }
}

TEST(Parallel, ProgressIsCalledOncePerJobOneCallAtATime) {
  std::atomic<int> inside{0};
  std::vector<std::size_t> done_seen;
  std::vector<int> indices(50, 0);
  ismc::run_parallel(
      50, 4, [](std::size_t, int) { std::this_thread::sleep_for(std::chrono::microseconds(300)); },
      [&](std::size_t done, std::size_t total, std::size_t index) {
        EXPECT_EQ(inside.fetch_add(1), 0);
        EXPECT_EQ(total, 50u);
        done_seen.push_back(done);
        ++indices[index];
        inside.fetch_sub(1);
      });
  ASSERT_EQ(done_seen.size(), 50u);
  for (std::size_t k = 0; k < done_seen.size(); ++k) EXPECT_EQ(done_seen[k], k + 1);
  for (const int n : indices) EXPECT_EQ(n, 1);
}

TEST(ParallelDeathTest, TheInterruptFlagStopsTheJobsAndThrowsInterrupted) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // In a child process: the flag, once set by the handler, cannot be cleared.
  EXPECT_EXIT(
      {
        ismc::install_interrupt_handler();
        if (ismc::interrupted()) std::_Exit(10);
        std::atomic<int> ran{0};
        try {
          ismc::run_parallel(100, 2, [&](std::size_t i, int) {
            // The handler only sets the flag (and wakes the watcher, which would stop the process 0.5 s later).
            // The other jobs take 1 ms each, so that the other thread cannot run them all before the flag is set.
            if (i == 0) {
              ::raise(SIGINT);
            } else {
              std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            ++ran;
          });
          std::_Exit(11);
        } catch (const ismc::Interrupted&) {
        }
        if (!ismc::interrupted()) std::_Exit(12);
        try {
          ismc::check_interrupted();
          std::_Exit(13);
        } catch (const ismc::Interrupted&) {
        }
        std::_Exit(ran.load() < 100 ? 0 : 14);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
