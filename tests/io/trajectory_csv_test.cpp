// trajectory.csv writer (io/trajectory_csv.hpp): the file equals the single-threaded text byte for byte
// whether or not the rows were split between two threads, every number reads back to the same double, and a
// failed write leaves nothing behind.
#include "ismc/io/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/sim/simulator.hpp"
#include "program.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;
using test::slurp;

std::vector<SimTraceRow<3>> random_rows(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-300, 300);
  // Mantissas over the whole range and exponents from 1e-300 to 1e300: the shortest form changes length.
  const auto value = [&] { return u(rng) * std::pow(10.0, ex(rng)); };
  std::vector<SimTraceRow<3>> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    SimTraceRow<3>& r = rows[k];
    r.t = 1e-3 * static_cast<double>(k);
    for (VecN<double, 3>* v : {&r.q, &r.qd, &r.q_des, &r.qd_des, &r.qdd_des, &r.u_cmd, &r.u, &r.corr, &r.s})
      for (int i = 0; i < 3; ++i) (*v)(i) = value();
    for (int i = 0; i < 3; ++i) {
      r.ee(i) = value();
      r.ee_des(i) = value();
    }
  }
  rows.front().q(0) = -0.0;
  rows.back().u(2) = std::numeric_limits<double>::denorm_min();
  return rows;
}

/// The rows as a run's trace (run/trace.hpp), through the recorder the runs use.
Trace to_trace(const std::vector<SimTraceRow<3>>& rows) {
  Trace trace;
  trace.reset(3, rows.size());
  TraceRecorder<3> rec(trace);
  for (const SimTraceRow<3>& r : rows) {
    StageOutput<3> o;
    o.u_cmd = r.u_cmd;
    o.u = r.u;
    o.corr = r.corr;
    o.s = r.s;
    rec.on_sample({r.t, r.q, r.qd, r.q_des, r.qd_des, r.qdd_des, &o, r.ee, r.ee_des});
  }
  return trace;
}

class TrajectoryCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ismc_csv_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TrajectoryCsv, FileEqualsTheSingleThreadedTextForShortAndLongRuns) {
  // 10 rows stay on one thread; 4001 rows (the 6R tracking run's count) are split.
  for (const std::size_t n : {std::size_t{1}, std::size_t{10}, std::size_t{999}, std::size_t{1000}, std::size_t{4001}}) {
    const std::vector<SimTraceRow<3>> rows = random_rows(n, static_cast<unsigned>(n));
    std::string text;
    format_trajectory_csv(text, to_trace(rows));
    const fs::path p = dir_ / "trajectory.csv";
    write_trajectory_csv(p.string(), to_trace(rows));
    EXPECT_EQ(slurp(p), text) << n << " rows";
  }
}

TEST_F(TrajectoryCsv, EveryNumberReadsBackExactlyInColumnOrder) {
  const std::vector<SimTraceRow<3>> rows = random_rows(1500, 7);
  const fs::path p = dir_ / "trajectory.csv";
  write_trajectory_csv(p.string(), to_trace(rows));
  std::ifstream in(p);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  EXPECT_EQ(header, trajectory_csv_columns(3));
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, rows.size());
    const SimTraceRow<3>& r = rows[k];
    std::vector<double> expect = {r.t};
    // qddes is the reference speed qd_des (the acceleration is not a column).
    for (const VecN<double, 3>* v : {&r.q, &r.qd, &r.q_des, &r.qd_des, &r.u_cmd, &r.u, &r.corr, &r.s})
      for (int i = 0; i < 3; ++i) expect.push_back((*v)(i));
    for (int i = 0; i < 3; ++i) expect.push_back(r.ee(i));
    for (int i = 0; i < 3; ++i) expect.push_back(r.ee_des(i));
    std::stringstream ss(line);
    std::string cell;
    std::size_t c = 0;
    while (std::getline(ss, cell, ',')) {
      ASSERT_LT(c, expect.size()) << "row " << k;
      const double back = std::strtod(cell.c_str(), nullptr);
      ASSERT_EQ(std::signbit(back), std::signbit(expect[c])) << "row " << k << " column " << header[c];
      ASSERT_EQ(back, expect[c]) << "row " << k << " column " << header[c] << ": " << cell;
      ++c;
    }
    ASSERT_EQ(c, expect.size()) << "row " << k;
    ++k;
  }
  EXPECT_EQ(k, rows.size());
}

TEST_F(TrajectoryCsv, AFailedWriteLeavesNoFileAndNamesThePath) {
  const fs::path p = dir_ / "no_such_folder" / "trajectory.csv";
  try {
    write_trajectory_csv(p.string(), to_trace(random_rows(2000, 3)));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST(SummaryJson, RecordsThePlantPerturbationOnlyWhenThereIsOne) {
  const std::string text =
      "plant: {model: two_link, payload: {mass: 0.6}}\ncontroller: {type: smc}\n"
      "trajectory: {type: line, from: [1.5, 0, 0], to: [1.0, 0.5, 0], duration: 1}\nsim: {period: 0.001}\n";
  const ScenarioResult r;
  EXPECT_FALSE(summary_json(parse_scenario(text, "s.yaml", ".", {}), r).contains("plant_perturbation"));
  const nlohmann::json j =
      summary_json(parse_scenario(text, "s.yaml", ".", {"plant.perturb={mass_scale: [1.1, 0.9], com_scale: 1.3}"}), r);
  ASSERT_TRUE(j.contains("plant_perturbation"));
  EXPECT_EQ(j["plant_perturbation"]["mass_scale"], nlohmann::json::parse("[1.1, 0.9]"));
  EXPECT_EQ(j["plant_perturbation"]["com_scale"], nlohmann::json::parse("[1.3, 1.3]"));
  EXPECT_FALSE(j["plant_perturbation"].contains("armature_tau_m"));
  // With a time constant, the plant's armature it gives: tau_m u_s / w_nl of Table 4 (joint 1: 114 N m, 1.3 rad/s).
  const nlohmann::json a = summary_json(
      load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_ptp.yaml", {"plant.perturb.armature_tau_m=0.02"}), r);
  EXPECT_EQ(a["plant_perturbation"]["armature_tau_m"].size(), 6u);
  EXPECT_NEAR(a["plant_perturbation"]["plant_armature"][0].get<double>(), 0.02 * 114 / 1.3, 1e-12);
}

}  // namespace
}  // namespace ismc
