// Sweep throughput: a Monte Carlo set of examples/iust6r_ptp.yaml (40 runs: payload mass uniform on [0, 1.5] kg,
// ISMC lambda uniform on [1.5, 3], seed 7, the set of the acceptance check) through run_sweep(), the whole of
// `ismc sweep` (records, runs.csv, summary.json) into a fresh folder each iteration, on K threads. Counter
// runs_per_s; speedup = the K-thread rate over the 1-thread rate measured in the same iteration, so both see the
// same machine state (the 1-thread sweep of each iteration is timed here, outside the benchmark's clock).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "ismc/campaign/sweep.hpp"

namespace {

namespace fs = std::filesystem;

const ismc::SweepSpec& spec() {
  static const ismc::SweepSpec s = [] {
    const fs::path p = fs::temp_directory_path() / "ismc_bench_sweep_spec.yaml";
    std::ofstream(p) << "scenario: " << ISMC_SOURCE_DIR << "/examples/iust6r_ptp.yaml\nseed: 7\nruns: 40\n"
                     << "random: {plant.payload.mass: {uniform: [0, 1.5]}, controller.lambda: {uniform: [1.5, 3]}}\n";
    return ismc::load_sweep_spec(p.string());
  }();
  return s;
}

double sweep_seconds(int threads, const fs::path& out) {
  fs::remove_all(out);
  ismc::SweepOptions o;
  o.out = out.string();
  o.threads = threads;
  const ismc::MpiSession mpi;
  const auto t0 = std::chrono::steady_clock::now();
  const ismc::SweepReport r = ismc::run_sweep(spec(), o, mpi);
  benchmark::DoNotOptimize(r.ok);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_sweep_iust6r_ptp_40(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const fs::path out = fs::temp_directory_path() / "ismc_bench_sweep";
  double wall = 0.0, wall_one = 0.0;
  for (auto _ : state) {
    if (threads != 1) {
      state.PauseTiming();
      wall_one += sweep_seconds(1, out);
      state.ResumeTiming();
    }
    wall += sweep_seconds(threads, out);
  }
  fs::remove_all(out);
  const double runs = static_cast<double>(spec().run_count()) * static_cast<double>(state.iterations());
  state.counters["runs_per_s"] = runs / wall;
  state.counters["threads"] = threads;
  if (threads != 1) {
    state.counters["speedup"] = wall_one / wall;
    state.counters["time_ratio"] = wall / wall_one;
  }
}

}  // namespace

BENCHMARK(BM_sweep_iust6r_ptp_40)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

BENCHMARK_MAIN();
