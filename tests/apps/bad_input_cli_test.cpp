// Bad input at the command line, each case exactly as a user would give it (docs/reliability.md, "The inputs
// that were let through"): refused up front with a message naming where and what and its own exit code, or run
// to an output folder that holds one run's files, whole.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "program.hpp"

namespace {

namespace fs = std::filesystem;
using ismc::test::Outcome;
using ismc::test::slurp;

class BadInputCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_bad_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs ismc; also the wall time it took (s).
  Outcome ismc(const std::vector<std::string>& args, double* seconds = nullptr) const {
    const auto t0 = std::chrono::steady_clock::now();
    Outcome r = ismc::test::run_program(ISMC_BINARY, args, dir_);
    if (seconds != nullptr) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  static std::string example(const char* name) { return std::string(ISMC_SOURCE_DIR) + "/examples/" + name; }
  static bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

  fs::path dir_;
};

TEST_F(BadInputCli, DynamicsRefusesResultsThatOverflow) {
  Outcome r = ismc({"dynamics", "--model", "two_link", "--q", "0,0", "--qd", "1e200,1e200"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(has(r.err, "c is not finite")) << r.err;
  r = ismc({"dynamics", "--model", "two_link", "--q", "0.3,0.2", "--payload", "1e308"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_FALSE(has(r.out, "null")) << r.out;
  // A payload com of 1e200 m, in a model file.
  const fs::path model = dir_ / "far_payload.yaml";
  std::string text = ismc({"model", "show", "two_link"}).out;
  const std::string from = "payload: {mass: 0.5, com: [0, 0, 0]}";
  ASSERT_TRUE(has(text, from)) << text;
  text.replace(text.find(from), from.size(), "payload: {mass: 0.5, com: [1e200, 0, 0]}");
  std::ofstream(model) << text;
  r = ismc({"dynamics", "--model", model.string(), "--q", "0.1,0.2", "--qd", "1,1"});
  EXPECT_EQ(r.code, 4) << r.err << r.out;
  // A finite result stays exit 0 (the check refuses only what overflowed).
  EXPECT_EQ(ismc({"dynamics", "--model", "two_link", "--q", "0.1,0.2", "--qd", "1,1"}).code, 0);
}

TEST_F(BadInputCli, AnEmptyValueIsAUsageError) {
  const std::vector<std::vector<std::string>> cases{
      {"dynamics", "--model", "two_link", "--q", ""},
      {"dynamics", "--model", "two_link", "--q", "0,0", "--qd", ""},
      {"ik", "--model", "two_link", "--xyz", "1,1,0", "--seed", ""},
      {"simulate", example("two_link_table3_smc.yaml"), "--out", ""},
      {"dlcc", example("two_link_table3_smc.yaml"), "--out", ""},
      {"reproduce", "--out", ""},
  };
  for (const auto& args : cases) {
    const Outcome r = ismc(args);
    EXPECT_EQ(r.code, 2) << args[0] << " " << args[args.size() - 2] << ": " << r.err;
    EXPECT_TRUE(has(r.err, "empty")) << r.err;
  }
}

TEST_F(BadInputCli, IkStartsInsideLimitsThatExcludeZero) {
  std::string text = ismc({"model", "show", "two_link"}).out;
  // Joint 1 limited to [0.5, 2] rad: the old default seed 0 was outside.
  const std::string from = "    viscous: 0\n    coulomb: 0\n";
  ASSERT_TRUE(has(text, from));
  text.replace(text.find(from), from.size(), from + "    q_limits: [0.5, 2]\n");
  const fs::path model = dir_ / "limited.yaml";
  std::ofstream(model) << text;
  // The tool at q = (1, 0.5): x = cos 1 + cos 1.5, y = sin 1 + sin 1.5.
  const Outcome r = ismc({"ik", "--model", model.string(), "--xyz", "0.61104,1.83897,0"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(has(r.err, "--seed")) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_LT(j["residual"].get<double>(), 1e-5);
  EXPECT_GE(j["q"][0].get<double>(), 0.5);
}

TEST_F(BadInputCli, DlccNamesTheRealCauseAndRefusesAToleranceBelowDoubleSpacing) {
  double seconds = 0.0;
  Outcome r = ismc({"dlcc", example("iust6r_ptp.yaml"), "--tolerance", "1e-16"}, &seconds);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--tolerance")) << r.err;
  EXPECT_LT(seconds, 10.0);  // refused before any run (it used to search for ever)
  r = ismc({"dlcc", example("two_link_table3_ismc.yaml"), "--set", "sim.duration=0"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "sim.duration")) << r.err;
  EXPECT_FALSE(has(r.err, "--window")) << r.err;
}

TEST_F(BadInputCli, TheClikGainAndPeriodPairIsNamed) {
  const Outcome r =
      ismc({"simulate", example("two_link_table3_ismc.yaml"), "--set", "sim.period=0.05", "--set", "sim.substep=0.05"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "clik_gain")) << r.err;
  EXPECT_FALSE(has(r.err, "settings the path builder refuses")) << r.err;
}

TEST_F(BadInputCli, UnreasonableWorkIsRefusedUpFrontWithTheFigure) {
  double seconds = 0.0;
  Outcome r = ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", (dir_ / "o").string(), "--set",
                    "sim.substep=1e-9"},
                   &seconds);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "plant steps")) << r.err;
  EXPECT_LT(seconds, 10.0);
  // The documented maximum duration (5e7 periods) with trajectory.csv: more memory than half of any machine
  // this runs on (5e7 x (8 x 6 + 7) x 20.5 bytes = 56 GB).
  r = ismc({"simulate", example("iust6r_ptp.yaml"), "--out", (dir_ / "o").string(), "--set", "sim.duration=5e4"},
           &seconds);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "GiB")) << r.err;
  EXPECT_LT(seconds, 10.0);
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  // Dormand-Prince at a tolerance double precision cannot resolve.
  r = ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", (dir_ / "o").string(), "--set",
            "sim.integrator=dopri5", "--set", "sim.rtol=1e-300", "--set", "sim.atol=1e-300"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "sim.rtol")) << r.err;
}

TEST_F(BadInputCli, AHugeDisturbanceIsANonFiniteStateNotASingularMatrix) {
  const Outcome r = ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", (dir_ / "o").string(), "--set",
                          "sim.disturbance={constant: [1e10, 1e10]}"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(has(r.err, "non-finite")) << r.err;
  EXPECT_FALSE(has(r.err, "singular")) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "o" / "summary.json"));
  EXPECT_EQ(j["status"], "non_finite_state");
}

TEST_F(BadInputCli, TheOutputFolderHoldsOneRunsFilesWholeOrIsAsBefore) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", out.string()}).code, 0);
  ASSERT_TRUE(fs::exists(out / "trajectory.csv"));
  // A second run without trajectory.csv: the earlier run's CSV does not stay beside the new summary.
  ASSERT_EQ(ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", out.string(), "--set",
                  "output.trajectory_csv=false"})
                .code,
            0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  // summary.json cannot be written (a folder of that name): refused before the run, the folder as it was.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "summary.json");
  std::ofstream(blocked / "trajectory.csv") << "an earlier run's\n";
  const Outcome r = ismc({"simulate", example("two_link_table3_smc.yaml"), "--out", blocked.string()});
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_EQ(slurp(blocked / "trajectory.csv"), "an earlier run's\n");
  EXPECT_TRUE(fs::is_directory(blocked / "summary.json"));
  // dlcc: the same for tried.csv and dlcc.json.
  const fs::path d = dir_ / "dlcc";
  fs::create_directories(d / "dlcc.json");
  EXPECT_EQ(ismc({"dlcc", example("two_link_table3_ismc.yaml"), "--out", d.string()}).code, 6);
  EXPECT_FALSE(fs::exists(d / "tried.csv"));
  // Nothing is left beside the folders.
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find(".tmp-"), std::string::npos) << n;
  }
}

}  // namespace
