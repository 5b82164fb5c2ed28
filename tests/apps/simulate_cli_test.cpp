// `ismc simulate` and `ismc compare` as a user runs them (the built program, ISMC_BINARY): the files it
// writes, the torque bounds of eq. (4.1) recomputed from its own CSV, and the exit codes of refused runs.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "program.hpp"

namespace {

namespace fs = std::filesystem;
using ismc::test::Outcome;
using ismc::test::quote;
using ismc::test::slurp;

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs the ismc program with args; stdout and stderr are captured.
  Outcome ismc(const std::vector<std::string>& args) const {
    return ismc::test::run_program(ISMC_BINARY, args, dir_);
  }

  static std::string example(const char* name) {
    return std::string(ISMC_SOURCE_DIR) + "/examples/" + name + ".yaml";
  }

  fs::path dir_;
};

/// "prefix" followed by the joint number.
std::string name(const char* prefix, int joint) {
  std::string s(prefix);
  s += std::to_string(joint);
  return s;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  if (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.header.push_back(cell);
  }
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    c.rows.push_back(std::move(row));
  }
  return c;
}

std::vector<std::string> expected_header(int n) {
  std::vector<std::string> h = {"t"};
  for (const char* p : {"q", "qd", "qdes", "qddes", "ucmd", "u", "corr", "s"})
    for (int i = 1; i <= n; ++i) h.push_back(name(p, i));
  for (const char* e : {"ee_x", "ee_y", "ee_z", "ee_x_des", "ee_y_des", "ee_z_des"}) h.emplace_back(e);
  return h;
}

const char* const kSummaryKeys[] = {"status",          "max_abs_torque",   "max_abs_correction", "chattering_index",
                                    "max_joint_error", "rms_joint_error",  "max_ee_error",       "rms_ee_error",
                                    "final_ee_error",  "energy_abs_power", "energy_torque_sq",   "saturated_fraction"};

/// Checks every row of the CSV against eq. (4.1) for motors (u_s, w_nl): u inside
/// [-u_s - (u_s/w_nl) qd, u_s - (u_s/w_nl) qd] at the row's own qd, and u the command clipped to those bounds.
/// Returns the number of (row, joint) pairs whose command was clipped.
long check_bounds(const Csv& c, const std::vector<double>& us, const std::vector<double>& wnl) {
  long clipped = 0;
  const int n = static_cast<int>(us.size());
  for (const std::vector<double>& r : c.rows) {
    for (int i = 1; i <= n; ++i) {
      const double qd = r[static_cast<std::size_t>(c.col(name("qd", i)))];
      const double u = r[static_cast<std::size_t>(c.col(name("u", i)))];
      const double cmd = r[static_cast<std::size_t>(c.col(name("ucmd", i)))];
      const double s = us[static_cast<std::size_t>(i - 1)], w = wnl[static_cast<std::size_t>(i - 1)];
      const double hi = s - s / w * qd, lo = -s - s / w * qd;
      EXPECT_LE(u, hi + 1e-12 * s) << "t = " << r[0] << ", joint " << i;
      EXPECT_GE(u, lo - 1e-12 * s) << "t = " << r[0] << ", joint " << i;
      EXPECT_NEAR(u, std::clamp(cmd, lo, hi), 1e-12 * s) << "t = " << r[0] << ", joint " << i;
      if (cmd > hi || cmd < lo) ++clipped;
    }
  }
  return clipped;
}

TEST_F(SimulateCli, WritesTheCsvAndTheSummaryOfAnExample) {
  const fs::path out = dir_ / "ptp";
  const Outcome r = ismc({"simulate", example("iust6r_ptp"), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json printed = nlohmann::json::parse(r.out);
  const nlohmann::json file = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* k : kSummaryKeys) EXPECT_TRUE(file.contains(k)) << k;
  EXPECT_EQ(printed, file);  // what is printed is what is written
  EXPECT_EQ(file["status"], "ok");
  EXPECT_EQ(file["max_abs_torque"].size(), 6u);
  const Csv c = read_csv(out / "trajectory.csv");
  EXPECT_EQ(c.header, expected_header(6));
  // One row per sample: 7 s at 1 ms, both ends included.
  ASSERT_EQ(c.rows.size(), 7001u);
  EXPECT_EQ(file["samples"], 7001);
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    ASSERT_EQ(c.rows[k].size(), c.header.size());
    ASSERT_NEAR(c.rows[k][0], 1e-3 * static_cast<double>(k), 1e-12);
  }
  // Motors of Table 4 (u_s N m, w_nl rad/s).
  check_bounds(c, {114, 98, 382.2, 40.4, 40.4, 40.4}, {1.3, 1.04, 0.73, 0.9, 0.9, 0.9});
  // The metrics agree with the CSV they summarise.
  double max_u1 = 0.0, max_e = 0.0;
  for (const std::vector<double>& row : c.rows) {
    max_u1 = std::max(max_u1, std::abs(row[static_cast<std::size_t>(c.col("ucmd1"))]));
    const double dx = row[static_cast<std::size_t>(c.col("ee_x"))] - row[static_cast<std::size_t>(c.col("ee_x_des"))];
    const double dy = row[static_cast<std::size_t>(c.col("ee_y"))] - row[static_cast<std::size_t>(c.col("ee_y_des"))];
    const double dz = row[static_cast<std::size_t>(c.col("ee_z"))] - row[static_cast<std::size_t>(c.col("ee_z_des"))];
    max_e = std::max(max_e, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  EXPECT_DOUBLE_EQ(file["max_abs_torque"][0].get<double>(), max_u1);
  EXPECT_NEAR(file["max_ee_error"].get<double>(), max_e, 1e-15);
  // The tool ends at B of Section 6.2.1.
  const std::vector<double>& last = c.rows.back();
  EXPECT_NEAR(last[static_cast<std::size_t>(c.col("ee_x_des"))], 0.5264, 1e-9);
  EXPECT_NEAR(last[static_cast<std::size_t>(c.col("ee_y_des"))], 0.07115, 1e-9);
  EXPECT_NEAR(last[static_cast<std::size_t>(c.col("ee_z_des"))], 0.5885, 1e-9);
}

TEST_F(SimulateCli, AppliedTorqueIsTheCommandClippedToTheMotorLines) {
  // The two-link SMC example on an arm with motors of 20 N m stall torque and 2 rad/s no-load speed: the
  // SMC's switching needs far more than 20 N m, so the drive clips often.
  const fs::path model = dir_ / "motor_arm.yaml";
  std::ofstream(model) << "links:\n"
                          "  - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0],\n"
                          "     inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]],\n"
                          "     motor: {stall_torque: 20, no_load_speed: 2}}\n"
                          "  - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0],\n"
                          "     inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]],\n"
                          "     motor: {stall_torque: 10, no_load_speed: 2}}\n";
  const fs::path out = dir_ / "smc";
  const Outcome r = ismc({"simulate", example("two_link_table3_smc"), "--out", out.string(), "--set",
                      "plant.model=" + model.string(), "--set", "sim.duration=3"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv c = read_csv(out / "trajectory.csv");
  EXPECT_EQ(c.header, expected_header(2));
  ASSERT_EQ(c.rows.size(), 3001u);
  const long clipped = check_bounds(c, {20, 10}, {2, 2});
  EXPECT_GT(clipped, 300);
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_GT(s["saturated_fraction"][0].get<double>(), 0.0);
}

TEST_F(SimulateCli, ABadScenarioExits3AndWritesNoFile) {
  const fs::path bad = dir_ / "bad.yaml";
  std::string text = slurp(example("two_link_table3_ismc"));
  const std::size_t at = text.find("  period: 0.001");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "  period: -0.001");
  std::ofstream(bad) << text;
  const fs::path out = dir_ / "out";
  const Outcome r = ismc({"simulate", bad.string(), "--out", out.string()});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("sim.period: expected a number > 0 s, found -0.001"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(r.out.empty());
  // An unreachable path and an unknown --set key are refused the same way, before anything is written.
  const Outcome far = ismc({"simulate", example("two_link_table3_ismc"), "--out", out.string(), "--set",
                        "trajectory.radius=1.5"});
  EXPECT_EQ(far.code, 3);
  EXPECT_NE(far.err.find("trajectory: expected a path the arm can follow inside its workspace"), std::string::npos)
      << far.err;
  const Outcome unknown = ismc({"simulate", example("two_link_table3_ismc"), "--out", out.string(), "--set", "sim.dt=1"});
  EXPECT_EQ(unknown.code, 3);
  EXPECT_NE(unknown.err.find("--set sim.dt=1: sim.dt: expected one of the keys"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SimulateCli, ANumericalFailureExits4WithItsSummary) {
  // A disturbance torque of 1e300 N m sends the state to infinity in the first period.
  const fs::path out = dir_ / "boom";
  const Outcome r = ismc({"simulate", example("two_link_table3_ismc"), "--out", out.string(), "--set",
                      "sim.disturbance={constant: 1e300}"});
  EXPECT_EQ(r.code, 4) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_NE(s["status"], "ok");
  EXPECT_TRUE(s.contains("fail_time"));
  EXPECT_TRUE(s.contains("fail_quantity"));
  const Csv c = read_csv(out / "trajectory.csv");
  EXPECT_EQ(static_cast<long>(c.rows.size()), s["samples"].get<long>());
  // No temporary file is left beside the outputs: the run's two files and the mark of a folder ismc wrote
  // (io/staged_directory.hpp).
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_TRUE(e.path().filename() == "summary.json" || e.path().filename() == "trajectory.csv" ||
                e.path().filename() == ".ismc-report")
        << e.path();
}

TEST_F(SimulateCli, AnUnwritableOutputExits6) {
  const fs::path file = dir_ / "plain_file";
  std::ofstream(file) << "x";
  const Outcome r = ismc({"simulate", example("two_link_table3_ismc"), "--out", (file / "sub").string()});
  EXPECT_EQ(r.code, 6) << r.err;
}

TEST_F(SimulateCli, CompareRunsEachScenario) {
  const Outcome r = ismc({"compare", example("two_link_table3_smc"), example("two_link_table3_ismc"), "--json", "--set",
                      "sim.duration=2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["controller"], "smc");
  EXPECT_EQ(j[1]["controller"], "ismc");
  for (const nlohmann::json& s : j) EXPECT_EQ(s["samples"], 2001);
  const Outcome t = ismc({"compare", example("two_link_table3_smc"), example("two_link_table3_ismc"), "--set",
                      "sim.duration=2"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("max_abs_torque[2]"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("two_link_table3_ismc"), std::string::npos) << t.out;
}

TEST_F(SimulateCli, Table3SmcNeedsFarMoreTorqueAndChattersFarMoreThanIsmc) {
  // Section 6.1 with the paper's gains (K = 10, lambda = 2 for SMC; Table 3's ISMC): the paper reports the SMC's
  // peak torque at about 18x the ISMC's on joint 1 and 15x on joint 2, and the ISMC's maximum end-effector error
  // (2.3 mm) below the SMC's (5.4 mm). Asserted here: at least 5x on both joints' peak torque, at least 10x on
  // the chattering index (total variation of u per second, where the switching sgn(s) shows most), and an
  // ISMC error not larger than the SMC's.
  nlohmann::json s[2];
  const char* names[2] = {"two_link_table3_smc", "two_link_table3_ismc"};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir_ / names[k];
    const Outcome r = ismc({"simulate", example(names[k]), "--out", out.string()});
    ASSERT_EQ(r.code, 0) << r.err;
    s[k] = nlohmann::json::parse(slurp(out / "summary.json"));
    ASSERT_EQ(s[k]["status"], "ok");
  }
  for (int i = 0; i < 2; ++i) {
    const double smc_u = s[0]["max_abs_torque"][i].get<double>(), ismc_u = s[1]["max_abs_torque"][i].get<double>();
    const double smc_c = s[0]["chattering_index"][i].get<double>(),
                 ismc_c = s[1]["chattering_index"][i].get<double>();
    EXPECT_GT(smc_u, 5.0 * ismc_u) << "joint " << i + 1;
    EXPECT_GT(smc_c, 10.0 * ismc_c) << "joint " << i + 1;
  }
  EXPECT_LE(s[1]["max_ee_error"].get<double>(), s[0]["max_ee_error"].get<double>());
}

TEST_F(SimulateCli, ImplicitIsmcAtFiveMillisecondsRemovesTheExplicitLawsChattering) {
  // Table 3's ISMC at T = 5 ms with ideal sensors: T (f_b/eps + gamma) = 2.55 > 2, so the explicit sampled law
  // overshoots the surface every sample; the implicit (backward-Euler) one cannot (controller.hpp). Asserted: peak
  // |u1| and the chattering index of u1 at least 10x lower with implicit, the maximum tool error no larger.
  nlohmann::json s[2];
  const char* ways[2] = {"explicit", "implicit"};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir_ / ways[k];
    const Outcome r = ismc({"simulate", example("two_link_table3_ismc"), "--out", out.string(), "--set",
                            "sim.period=0.005", "--set", std::string("controller.discretization=") + ways[k]});
    ASSERT_EQ(r.code, 0) << r.err;
    s[k] = nlohmann::json::parse(slurp(out / "summary.json"));
    ASSERT_EQ(s[k]["status"], "ok");
  }
  EXPECT_GT(s[0]["max_abs_torque"][0].get<double>(), 10.0 * s[1]["max_abs_torque"][0].get<double>());
  EXPECT_GT(s[0]["chattering_index"][0].get<double>(), 10.0 * s[1]["chattering_index"][0].get<double>());
  EXPECT_LE(s[1]["max_ee_error"].get<double>(), s[0]["max_ee_error"].get<double>());
}

}  // namespace
