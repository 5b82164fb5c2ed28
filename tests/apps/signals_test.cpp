// Kill safety of the long commands (docs/reliability.md): SIGINT, SIGTERM or SIGHUP at a random point of
// `ismc simulate`, `compare`, `dlcc`, `sweep`, `tune`, `reproduce` and `pil --twin` stops the command within a
// second of the grace (run/interrupt.hpp), ends it as the signal would, leaves its output folder as it was
// before the command (or, if it had finished, whole), leaves no staging folder or temporary file beside it, and
// leaves no child process behind. The test process is a child subreaper, so an orphan of ismc would become its
// child and be seen.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "processes.hpp"
#include "program.hpp"

namespace {

namespace fs = std::filesystem;

/// Every entry under dir (relative path -> bytes; folders as "<dir>").
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    m[rel] = e.is_directory() ? std::string("<dir>") : ismc::test::slurp(e.path());
  }
  return m;
}

void reap_zombies() {
  while (::waitpid(-1, nullptr, WNOHANG) > 0) {
  }
}

struct Case {
  std::string name;
  std::vector<std::string> args;  ///< after the program; "{OUT}" stands for the output folder
  std::vector<std::string> earlier_files;  ///< an earlier run's files put in the output folder first
  double latest_s;                         ///< signals fall in [0.05 s, latest_s]
  bool resumable = false;  ///< a sweep: finished records stay (each whole); the rest must be as before
};

/// For a resumable folder: the entries of `after` that were not in `before` are whole JSON records.
void expect_whole_records(const std::map<std::string, std::string>& before,
                          const std::map<std::string, std::string>& after, const std::string& what) {
  for (const auto& [name, bytes] : after) {
    const auto it = before.find(name);
    if (it != before.end()) {
      EXPECT_EQ(bytes, it->second) << what << ": " << name << " changed";
      continue;
    }
    if (bytes == "<dir>") continue;
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << what << ": left " << name;
    EXPECT_TRUE(nlohmann::json::accept(bytes)) << what << ": " << name << " is not whole";
  }
}

std::string src(const std::string& rel) { return std::string(ISMC_SOURCE_DIR) + "/" + rel; }

class Signals : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::prctl(PR_SET_CHILD_SUBREAPER, 1); }
};

void run_case(const Case& c, const fs::path& work, std::mt19937& rng) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path parent = work / (c.name + "_" + std::to_string(sig));
    fs::remove_all(parent);
    fs::create_directories(parent);
    const fs::path out = parent / "out";
    if (!c.earlier_files.empty()) {
      fs::create_directories(out);
      for (const std::string& f : c.earlier_files) std::ofstream(out / f) << "an earlier run's " << f << "\n";
    }
    const std::map<std::string, std::string> before = snapshot(out);
    std::vector<std::string> args{ISMC_BINARY};
    for (const std::string& a : c.args) args.push_back(a == "{OUT}" ? out.string() : a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::uniform_real_distribution<double> when(0.05, c.latest_s);
    const double delay = when(rng);
    std::fflush(stdout);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string log = (parent / "log.txt").string();
      std::freopen(log.c_str(), "w", stdout);
      std::freopen(log.c_str(), "a", stderr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    const auto t0 = std::chrono::steady_clock::now();
    ::kill(pid, sig);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string what = c.name + " with signal " + std::to_string(sig) + " after " + std::to_string(delay) +
                             " s: " + ismc::test::slurp(parent / "log.txt");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    reap_zombies();
    // Orphans of a killed ismc are re-parented to this process, a subreaper.
    const std::vector<pid_t> orphans = ismc::test::live_children(::getpid());
    EXPECT_TRUE(orphans.empty()) << what << ": " << orphans.size() << " child process(es) outlived ismc";
    for (const pid_t o : orphans) ::kill(o, SIGKILL);
    reap_zombies();
    if (WIFEXITED(status)) {
      // It had finished before the signal: then it succeeded, and its output is whole and new. (An exit after
      // the signal other than by the signal, e.g. an internal error, fails here.)
      EXPECT_EQ(WEXITSTATUS(status), 0) << what;
      if (!c.earlier_files.empty() && !c.resumable) {
        for (const auto& [name, bytes] : snapshot(out)) {
          EXPECT_EQ(bytes.find("an earlier run's"), std::string::npos) << what << ": " << name << " is the earlier run's";
        }
      }
    } else {
      ASSERT_TRUE(WIFSIGNALED(status)) << what;
      EXPECT_EQ(WTERMSIG(status), sig) << what;
      // The grace is 0.5 s and the stop takes milliseconds (docs/reliability.md has the figures); 3 s leaves room
      // for a machine loaded by a parallel build, where a thread may wait that long for a core.
      EXPECT_LT(took, 3.0) << what;
      if (c.resumable) {
        expect_whole_records(before, snapshot(out), what);
      } else {
        EXPECT_EQ(snapshot(out), before) << what << ": the output folder changed";
      }
    }
    // Nothing beside the output folder: no OUT.tmp-*, OUT.old-*, *.stopped.
    for (const auto& e : fs::directory_iterator(parent)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(n == "out" || n == "log.txt") << what << ": left " << n;
    }
    std::printf("%s: signal %d after %.3f s, stopped in %.3f s (%s)\n", c.name.c_str(), sig, delay, took,
                WIFSIGNALED(status) ? "by the signal" : "had exited");
    fs::remove_all(parent);
  }
}

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ismc_signals_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A slow simulation: 100 RK4 steps a sample, with trajectory.csv.
const std::vector<std::string> kSlowSim{"--set", "sim.duration=20", "--set", "sim.substep=1e-5"};

TEST_F(Signals, SimulateAndCompareStopWholeAndLeaveNoChild) {
  const fs::path w = work_dir("simulate");
  std::mt19937 rng(14);
  std::vector<std::string> a{"simulate", src("examples/iust6r_ptp.yaml"), "--out", "{OUT}"};
  a.insert(a.end(), kSlowSim.begin(), kSlowSim.end());
  run_case({"simulate", a, {"trajectory.csv", "summary.json"}, 2.0}, w, rng);
  std::vector<std::string> b{"compare", src("examples/iust6r_ptp.yaml"), src("examples/iust6r_track.yaml")};
  b.insert(b.end(), kSlowSim.begin(), kSlowSim.end());
  run_case({"compare", b, {}, 2.0}, w, rng);
  fs::remove_all(w);
}

TEST_F(Signals, DlccAndTuneStopWholeAndLeaveNoChild) {
  const fs::path w = work_dir("dlcc");
  std::mt19937 rng(15);
  run_case({"dlcc",
            {"dlcc", src("examples/two_link_table3_ismc.yaml"), "--out", "{OUT}", "--threads", "2"},
            {"tried.csv", "dlcc.json"},
            1.5},
           w, rng);
  run_case({"tune",
            {"tune", src("examples/two_link_table3_ismc.yaml"), "--objective", "rms_ee_error", "--max-evals", "400",
             "--out", "{OUT}"},
            {"history.csv", "result.json", "tuned.yaml"},
            1.5},
           w, rng);
  fs::remove_all(w);
}

TEST_F(Signals, SweepReproduceAndPilStopAndLeaveNoChild) {
  const fs::path w = work_dir("sweep");
  std::mt19937 rng(16);
  const fs::path spec = w / "spec.yaml";
  std::ofstream(spec) << "scenario: " << src("examples/two_link_table3_ismc.yaml")
                      << "\nseed: 2\nruns: 400\nset: [sim.duration=2.0, output.trajectory_csv=false]\n"
                         "random: {plant.payload.mass: {uniform: [0, 1]}}\n";
  // A sweep keeps its finished runs (each record whole) by design, to resume from them.
  run_case({"sweep", {"sweep", spec.string(), "--out", "{OUT}", "--threads", "2"}, {}, 2.0, true}, w, rng);
  run_case({"reproduce", {"reproduce", "--out", "{OUT}", "--threads", "2"}, {".ismc-report", "report.md"}, 3.0}, w,
           rng);
  run_case({"pil",
            {"pil", src("examples/iust6r_ptp.yaml"), "--twin", "--out", "{OUT}", "--set", "sim.duration=300", "--set",
             "output.trajectory_csv=false"},
            {"trajectory.csv", "summary.json"},
            2.0},
           w, rng);
  fs::remove_all(w);
}

}  // namespace
