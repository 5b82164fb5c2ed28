// Sweeps (campaign/sweep.hpp, docs/sweeps.md): runs.csv is the same on any number of threads, each row is the
// run that `--set` of its values gives, a resumed sweep keeps its finished runs and ends with the same file,
// a folder of something else is refused, and summary.json's statistics are those of runs.csv's columns.
#include "ismc/campaign/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ismc/analysis/dlcc.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/run/run.hpp"
#include "csv_text.hpp"
#include "program.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;
using test::column_index;
using test::parse_csv;
using test::slurp;

std::string fmt_name(const std::string& name) { return "ismc-sweep-test-" + name + "-" + std::to_string(::getpid()); }

std::string fmt_record(int run) {
  std::string n = std::to_string(run);
  return std::string(7 - n.size(), '0') + n + ".json";
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt_name(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A spec over the two-link Table 3 ISMC case, shortened: a grid of lambda, a payload draw and a per-joint
/// draw of f_b (12 runs).
fs::path write_spec(const fs::path& dir, const std::string& extra = "") {
  const fs::path p = dir / "spec.yaml";
  std::ofstream(p) << "scenario: " << ISMC_SOURCE_DIR << "/examples/two_link_table3_ismc.yaml\n"
                   << "seed: 5\nruns: 4\nset: [sim.duration=0.4, output.trajectory_csv=false]\n"
                   << "grid: {controller.lambda: [2, 4, [3, 5]]}\n"
                   << "random: {plant.payload.mass: {uniform: [0, 1]}, controller.f_b: {uniform: [5, 20], "
                      "per_joint: true}}\n"
                   << extra;
  return p;
}

SweepReport sweep(const fs::path& spec, const fs::path& out, int threads, bool fresh = false) {
  SweepOptions o;
  o.out = out.string();
  o.threads = threads;
  o.fresh = fresh;
  const MpiSession mpi;
  return run_sweep(load_sweep_spec(spec.string()), o, mpi);
}

TEST(Sweep, RunsCsvIsTheSameOnOneAndThreeThreadsAndEachRowIsItsRun) {
  const fs::path d = scratch("threads");
  const fs::path spec = write_spec(d);
  const SweepReport a = sweep(spec, d / "t1", 1);
  const SweepReport b = sweep(spec, d / "t3", 3);
  EXPECT_EQ(a.runs, 12u);
  EXPECT_EQ(a.made, 12u);
  EXPECT_EQ(a.ok, 12u);
  EXPECT_EQ(b.threads, 3);
  const std::string csv = slurp(a.runs_csv);
  EXPECT_EQ(csv, slurp(b.runs_csv));

  const auto rows = parse_csv(csv);
  ASSERT_EQ(rows.size(), 13u);
  const std::vector<std::string>& head = rows[0];
  EXPECT_EQ(head[0], "run");
  EXPECT_EQ(head[1], "controller.lambda");
  EXPECT_EQ(head[2], "plant.payload.mass");
  EXPECT_EQ(head[3], "controller.f_b_1");
  EXPECT_EQ(head[4], "controller.f_b_2");
  EXPECT_EQ(head[5], "status");
  // Row 9 (grid point 2, lambda [3, 5]) given back as --set overrides is the same run.
  const std::vector<std::string>& r = rows[10];
  EXPECT_EQ(r[0], "9");
  EXPECT_EQ(r[1], "[3, 5]");
  const Scenario sc = load_scenario(ISMC_SOURCE_DIR "/examples/two_link_table3_ismc.yaml",
                                    {"sim.duration=0.4", "output.trajectory_csv=false", "controller.lambda=" + r[1],
                                     "plant.payload.mass=" + r[2], "controller.f_b=[" + r[3] + "," + r[4] + "]"});
  const ScenarioResult direct = run_scenario(sc);
  EXPECT_EQ(std::stod(r[column_index(head, "max_ee_error")]), direct.max_ee_error);
  EXPECT_EQ(std::stod(r[column_index(head, "rms_ee_error")]), direct.rms_ee_error);
  EXPECT_EQ(std::stod(r[column_index(head, "chattering_index_2")]), direct.chattering_index(1));
  EXPECT_EQ(std::stod(r[column_index(head, "max_abs_torque_1")]), direct.max_abs_torque(0));

  // summary.json: the median and the 95 % point of a metric are those of its column (linear interpolation).
  const nlohmann::json s = nlohmann::json::parse(slurp(a.summary_json));
  std::vector<double> v;
  for (std::size_t i = 1; i < rows.size(); ++i) v.push_back(std::stod(rows[i][column_index(head, "rms_ee_error")]));
  std::sort(v.begin(), v.end());
  const double median = 0.5 * (v[5] + v[6]);
  const double p95 = v[10] + 0.45 * (v[11] - v[10]);  // position 0.95 * 11 = 10.45
  EXPECT_DOUBLE_EQ(s["metrics"]["rms_ee_error"]["p50"].get<double>(), median);
  EXPECT_DOUBLE_EQ(s["metrics"]["rms_ee_error"]["p95"].get<double>(), p95);
  EXPECT_EQ(s["metrics"]["rms_ee_error"]["count"].get<int>(), 12);
  EXPECT_EQ(s["status_counts"]["ok"].get<int>(), 12);
}

TEST(Sweep, AResumedSweepMakesOnlyTheMissingRunsAndWritesTheSameRunsCsv) {
  const fs::path d = scratch("resume");
  const fs::path spec = write_spec(d);
  const SweepReport full = sweep(spec, d / "full", 2);
  const std::string csv = slurp(full.runs_csv);
  // A sweep stopped after some runs: their records are there, runs.csv is not, a temporary file was left.
  fs::copy(d / "full", d / "cut", fs::copy_options::recursive);
  fs::remove(d / "cut" / "runs.csv");
  fs::remove(d / "cut" / "summary.json");
  for (const int r : {0, 3, 4, 11}) fs::remove(d / "cut" / "runs" / fmt_record(r));
  std::ofstream(d / "cut" / "runs" / "0000003.json.tmp-abcdef") << "{\"run\": 3, \"stat";
  const SweepReport resumed = sweep(spec, d / "cut", 2);
  EXPECT_EQ(resumed.made, 4u);
  EXPECT_EQ(resumed.resumed, 8u);
  EXPECT_EQ(slurp(resumed.runs_csv), csv);
  EXPECT_FALSE(fs::exists(d / "cut" / "runs" / "0000003.json.tmp-abcdef"));
  // Run again on a finished folder: nothing to make.
  EXPECT_EQ(sweep(spec, d / "cut", 2).made, 0u);
  EXPECT_EQ(sweep(spec, d / "cut", 2, true).made, 12u);
}

TEST(Sweep, RefusesAFolderItDidNotWriteAndOneOfAnotherSpec) {
  const fs::path d = scratch("refuse");
  const fs::path spec = write_spec(d);
  fs::create_directories(d / "other");
  std::ofstream(d / "other" / "notes.txt") << "mine";
  try {
    sweep(spec, d / "other", 1);
    ADD_FAILURE() << "a foreign folder was used";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find("no .ismc-sweep mark"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(d / "other" / "notes.txt"), "mine");
  sweep(spec, d / "out", 2);
  fs::create_directories(d / "b");
  const fs::path spec2 = write_spec(d / "b", "traces: true\n");
  try {
    sweep(spec2, d / "out", 1);
    ADD_FAILURE() << "the folder of another spec was used";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find("another sweep"), std::string::npos) << e.what();
  }
  // --fresh starts over, and traces: true writes every run's trajectory.
  const SweepReport r = sweep(spec2, d / "out", 2, true);
  EXPECT_EQ(r.made, 12u);
  EXPECT_TRUE(fs::exists(d / "out" / "traces" / "run-0000011.csv"));
}

TEST(Sweep, ARunTheReaderRefusesIsARowWithItsStatusAndTheOthersRun) {
  const fs::path d = scratch("refused");
  const fs::path spec = d / "spec.yaml";
  // A normal draw of the payload mass around 0 is negative about half the time: the reader refuses it.
  std::ofstream(spec) << "scenario: " << ISMC_SOURCE_DIR << "/examples/two_link_table3_ismc.yaml\n"
                      << "runs: 10\nset: [sim.duration=0.2]\nrandom: {plant.payload.mass: {normal: [0, 1]}}\n";
  const SweepReport r = sweep(spec, d / "out", 2);
  const auto rows = parse_csv(slurp(r.runs_csv));
  std::size_t refused = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const bool negative = std::stod(rows[i][1]) < 0.0;
    EXPECT_EQ(rows[i][2], negative ? "refused" : "ok") << rows[i][1];
    refused += negative;
  }
  EXPECT_GT(refused, 0u);
  EXPECT_EQ(r.ok, 10u - refused);
  EXPECT_NE(r.first_refusal.find("plant.payload.mass"), std::string::npos) << r.first_refusal;
}

}  // namespace
}  // namespace ismc

namespace ismc {
namespace {

TEST(Sweep, MeasureDlccGivesEachDrawTheCapacityOfItsOwnSearch) {
  const fs::path d = scratch("dlcc");
  const fs::path spec = d / "spec.yaml";
  std::ofstream(spec) << "scenario: " << ISMC_SOURCE_DIR << "/examples/two_link_table3_ismc.yaml\n"
                      << "seed: 9\nruns: 3\nset: [sim.duration=2, output.trajectory_csv=false]\nmeasure: dlcc\n"
                      << "dlcc: {criterion: tracking, step: 2, tolerance: 0.05, max: 100}\n"
                      << "random: {plant.perturb.mass_scale: {uniform: [0.7, 1.3], per_joint: true}}\n";
  const SweepReport r = sweep(spec, d / "out", 2);
  ASSERT_EQ(r.ok, 3u);
  const auto rows = parse_csv(slurp(r.runs_csv));
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string>& head = rows[0];
  const std::vector<std::string>& row = rows[2];
  const Scenario sc = load_scenario(
      ISMC_SOURCE_DIR "/examples/two_link_table3_ismc.yaml",
      {"sim.duration=2", "output.trajectory_csv=false",
       "plant.perturb.mass_scale=[" + row[column_index(head, "plant.perturb.mass_scale_1")] + ", " +
           row[column_index(head, "plant.perturb.mass_scale_2")] + "]"});
  DlccOptions o;
  o.criterion = DlccCriterion::tracking;
  o.bound_m = default_bound_m(o.criterion);
  o.step_kg = 2.0;
  o.tolerance_kg = 0.05;
  o.max_kg = 100.0;
  o.threads = 1;
  const DlccResult direct = find_dlcc(sc, o);
  EXPECT_EQ(std::stod(row[column_index(head, "dlcc_kg")]), direct.dlcc_kg);
  EXPECT_EQ(std::stoi(row[column_index(head, "iterations")]), direct.iterations);
  EXPECT_EQ(row[column_index(head, "binding")], to_string(direct.binding.constraint));
  EXPECT_EQ(row[column_index(head, "bracketed")], "1");
  // The drawn plants differ, and so do their capacities.
  EXPECT_NE(rows[1][column_index(head, "plant.perturb.mass_scale_1")], rows[2][column_index(head, "plant.perturb.mass_scale_1")]);
  EXPECT_NE(rows[1][column_index(head, "dlcc_kg")], rows[2][column_index(head, "dlcc_kg")]);
}

}  // namespace
}  // namespace ismc
