// Closed-loop simulation speed: examples/iust6r_track.yaml (the paper's 6R tracking case, ISMC with the
// Table 6 gains, 1 ms control, RK4 at the scenario's substep, metrics computed), with and without writing
// trajectory.csv. Counter real_time_factor = simulated seconds per wall-clock second. The file-output cost
// is reported against the run without files measured in the same process (file_cost_ratio on the CSV run).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "ismc/io/scenario.hpp"
#include "ismc/io/trajectory_csv.hpp"

namespace {

const ismc::Scenario& scenario() {
  static const ismc::Scenario s = ismc::load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml");
  return s;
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
