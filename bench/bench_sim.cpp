// Closed-loop simulation speed: examples/iust6r_track.yaml (the paper's 6R tracking case, ISMC with the
// Table 6 gains, 1 ms control, RK4 at the scenario's substep, metrics computed), with and without writing
// trajectory.csv. Counter real_time_factor = simulated seconds per wall-clock second. The file-output cost
// is reported against the run without files measured in the same process (file_cost_ratio on the CSV run).
// The accuracy of the timed run (RK4 at 1 ms) is reported beside its speed: q_dev_vs_dopri and qd_dev_vs_dopri,
// the largest difference over the 4001 samples from the same scenario under Dormand-Prince 5(4) at rtol 1e-13,
// atol 1e-15 (rad, rad/s), computed once, untimed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "ismc/io/scenario.hpp"
#include "ismc/io/trajectory_csv.hpp"

namespace {

const ismc::Scenario& scenario() {
  static const ismc::Scenario s = ismc::load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml");
  return s;
}

/// Largest |a - b| over the samples of columns prefix1..prefixN of two traces of the same scenario.
double max_deviation(const ismc::Trace& a, const ismc::Trace& b, const char* prefix) {
  double d = 0.0;
  for (int j = 1; j <= a.dof(); ++j) {
    const std::string name = prefix + std::to_string(j);
    const auto ca = a.column(name), cb = b.column(name);
    for (std::size_t k = 0; k < std::min(ca.size(), cb.size()); ++k) d = std::max(d, std::abs(ca[k] - cb[k]));
  }
  return d;
}

/// The timed run's state against Dormand-Prince at tight tolerances: {q, qd} deviations.
std::pair<double, double> deviation_from_dopri() {
  static const std::pair<double, double> dev = [] {
    ismc::Scenario tight = scenario();
    tight.integrator = ismc::Integrator::dopri5;
    tight.rtol = 1e-13;
    tight.atol = 1e-15;
    ismc::Trace fixed, adaptive;
    (void)ismc::run_scenario(scenario(), &fixed);
    (void)ismc::run_scenario(tight, &adaptive);
    return std::pair<double, double>{max_deviation(fixed, adaptive, "q"), max_deviation(fixed, adaptive, "qd")};
  }();
  return dev;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// with_csv: 0 no file, 1 a new trajectory.csv each run (the file is removed between runs, untimed), 2 the
// run replaces the trajectory.csv of the run before (through a temporary file and a rename, as always).
// The runs with a file also run the same scenario without one in every iteration (untimed by the benchmark's
// own clock, timed here), so that file_cost_ratio = (time with the file - time without) / time without
// compares runs made moments apart on the same machine state.
void run(benchmark::State& state, int with_csv) {
  const ismc::Scenario& s = scenario();
  const std::string csv = (std::filesystem::temp_directory_path() / "ismc_bench_trajectory.csv").string();
  double wall = 0.0, wall_reference = 0.0;
  ismc::Trace trace;  // the run's trace in memory, reused from run to run
  long runs = 0;
  for (auto _ : state) {
    if (with_csv != 0) {
      state.PauseTiming();
      const auto t0 = std::chrono::steady_clock::now();
      const ismc::ScenarioResult r = ismc::run_scenario(s);
      wall_reference += seconds_since(t0);
      benchmark::DoNotOptimize(r.max_ee_error);
      state.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    ismc::ScenarioResult r;
    if (with_csv != 0) {
      r = ismc::run_scenario(s, &trace);
      ismc::write_trajectory_csv(csv, trace);
    } else {
      r = ismc::run_scenario(s);
    }
    wall += seconds_since(t0);
    ++runs;
    if (!r.ok) state.SkipWithError(("simulation failed: " + r.status).c_str());
    benchmark::DoNotOptimize(r.max_ee_error);
    if (with_csv == 1) {
      state.PauseTiming();
      std::remove(csv.c_str());
      state.ResumeTiming();
    }
  }
  const double per_run = wall / static_cast<double>(runs > 0 ? runs : 1);
  state.counters["real_time_factor"] = s.duration_s / per_run;
  state.counters["simulated_s"] = s.duration_s;
  if (with_csv == 0) {
    const auto [dq, dqd] = deviation_from_dopri();
    state.counters["q_dev_vs_dopri"] = dq;
    state.counters["qd_dev_vs_dopri"] = dqd;
  }
  if (with_csv != 0 && wall_reference > 0) state.counters["file_cost_ratio"] = (wall - wall_reference) / wall_reference;
  std::remove(csv.c_str());
}

void BM_sim_iust6r_track_ismc(benchmark::State& state) { run(state, 0); }
void BM_sim_iust6r_track_ismc_csv(benchmark::State& state) { run(state, 1); }
void BM_sim_iust6r_track_ismc_csv_replace(benchmark::State& state) { run(state, 2); }

BENCHMARK(BM_sim_iust6r_track_ismc)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_sim_iust6r_track_ismc_csv)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_sim_iust6r_track_ismc_csv_replace)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
