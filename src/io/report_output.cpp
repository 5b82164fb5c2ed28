// The report's output folder (built beside the target, then renamed over it), parallel tasks and the
// interrupt flag (io/report.hpp).
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/report.hpp"

namespace ismc::report {

namespace fs = std::filesystem;

namespace {

fs::path normalised_target(fs::path target) {
  if (target.empty()) throw InputError(ErrorKind::usage, "--out: expected a folder name, found an empty text");
  std::error_code ec;
  fs::path abs = fs::absolute(target, ec);
  if (ec) throw InputError(ErrorKind::output, fmt::format("--out {}: {}", target.string(), ec.message()));
  abs = abs.lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();  // "out/" -> "out"
  if (abs == abs.root_path()) throw InputError(ErrorKind::output, "--out: refusing to write the report over /");
  return abs;
}

/// mkdtemp on "<prefix>XXXXXX"; throws InputError(output) on failure.
fs::path make_temp_dir(const std::string& prefix) {
  std::string tmpl = prefix + "XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr)
    throw InputError(ErrorKind::output, fmt::format("cannot create {}: {}", tmpl, std::strerror(errno)));
  return fs::path(tmpl);
}

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_interrupt(int) { g_interrupted.store(true); }

}  // namespace

StagedDirectory::StagedDirectory(fs::path target) : target_(normalised_target(std::move(target))) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw InputError(ErrorKind::output, fmt::format("--out {}: exists and is not a folder", target_.string()));
    const bool empty = fs::is_empty(target_, ec);
    if (!empty && !fs::exists(target_ / kReportMark, ec))
      throw InputError(ErrorKind::output,
                       fmt::format("--out {}: a folder that is not empty and was not written by `ismc reproduce` "
                                   "(no {} in it); refusing to replace it",
                                   target_.string(), kReportMark));
  }
  fs::create_directories(target_.parent_path(), ec);
  if (ec)
    throw InputError(ErrorKind::output,
                     fmt::format("cannot create {}: {}", target_.parent_path().string(), ec.message()));
  staging_ = make_temp_dir(target_.string() + ".tmp-");
}

StagedDirectory::~StagedDirectory() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  write_text(staging_ / kReportMark, "written by `ismc reproduce`; the folder is replaced by its next run\n");
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    // rename(2) replaces an empty folder: move the old report onto a fresh empty one, then remove it.
    old = make_temp_dir(target_.string() + ".old-");
    fs::rename(target_, old, ec);
    if (ec) {
      fs::remove(old);
      throw InputError(ErrorKind::output,
                       fmt::format("cannot move the old {} aside: {}", target_.string(), ec.message()));
    }
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code ec2;
    if (!old.empty()) fs::rename(old, target_, ec2);
    throw InputError(ErrorKind::output, fmt::format("cannot rename {} to {}: {}", staging_.string(),
                                                    target_.string(), ec.message()));
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void run_tasks(std::vector<Task>& tasks, int threads,
               const std::function<void(int, int, const std::string&)>& progress) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, tasks.size())));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::exception_ptr first;
  int done = 0;
  const int total = static_cast<int>(tasks.size());
  const auto worker = [&] {
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= tasks.size() || failed.load() || interrupted()) return;
      try {
        tasks[k].run();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!first) first = std::current_exception();
        failed.store(true);
        return;
      }
      const std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, total, tasks[k].label);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (first) std::rethrow_exception(first);
  check_interrupted();
}

bool interrupted() noexcept { return g_interrupted.load(); }

void install_interrupt_handler() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

void check_interrupted() {
  if (interrupted()) throw Interrupted();
}

}  // namespace ismc::report
