// Gain design (campaign/tune.hpp) on the two-link Table 3 ISMC, shortened to 2 s: determinism of the history,
// the search box, the budgets checked against independent re-runs, the set's aggregates recomputed from the
// members' own runs, and `ismc tune` as a user runs it (tuned.yaml re-simulated by `ismc simulate`, refused
// input with its exit code and message, nothing written for a refused run).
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

#include "ismc/campaign/tune.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/run/run.hpp"
#include "program.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;
using ismc::test::Outcome;
using ismc::test::quote;
using ismc::test::slurp;

const std::string kExample = std::string(ISMC_SOURCE_DIR) + "/examples/two_link_table3_ismc.yaml";
// The board's sensing of the report's section 7 (ADC counts, difference speed, 20 Hz low-pass).
const std::string kBoard = "sensors={quantize: true, velocity: difference, lowpass_hz: 20}";
const std::string kShort = "sim.duration=2";

Scenario board_scenario(const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {kShort, kBoard};
  sets.insert(sets.end(), more.begin(), more.end());
  return load_scenario(kExample, sets);
}

double max_of(const Eigen::VectorXd& v) { return v.maxCoeff(); }

TEST(Tune, SameInputsAndSeedGiveTheSameHistoryBitForBit) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "rms_ee_error";
  o.budgets = {{"chattering_index", 5000.0}};
  o.max_evals = 12;
  const TuneResult a = tune(sc, {}, o), b = tune(sc, {}, o);
  ASSERT_EQ(a.history.size(), 12u);
  EXPECT_EQ(tune_history_csv(a), tune_history_csv(b));
  // A random algorithm: the seed makes it repeatable, and another seed draws other points.
  o.algorithm = "crs2";
  o.params = {"lambda", "f_b"};
  o.max_evals = 15;
  o.seed = 7;
  const TuneResult c = tune(sc, {}, o), d = tune(sc, {}, o);
  EXPECT_EQ(tune_history_csv(c), tune_history_csv(d));
  o.seed = 8;
  const TuneResult e = tune(sc, {}, o);
  EXPECT_NE(tune_history_csv(c), tune_history_csv(e));
}

TEST(Tune, EveryEvaluationStaysInsideTheBox) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "max_ee_error";
  o.params = {"lambda", "f_b", "eps"};
  o.ranges = {{"lambda", {1.0, 3.0}}, {"f_b", {100.0, 400.0}}};
  o.max_evals = 25;
  const TuneResult r = tune(sc, {}, o);
  ASSERT_EQ(r.variables.size(), 3u);
  // The box: --range as given; eps from the table's (0, 1e6] with the lower end three decades below the start.
  EXPECT_EQ(r.variables[0].lower, 1.0);
  EXPECT_EQ(r.variables[0].upper, 3.0);
  EXPECT_FALSE(r.variables[0].log_space);  // less than two decades
  EXPECT_EQ(r.variables[2].lower, 0.5e-3);
  EXPECT_EQ(r.variables[2].upper, 1e6);
  EXPECT_TRUE(r.variables[2].log_space);
  // The start is the file's values exactly.
  EXPECT_EQ(r.history.front().x, (std::vector<double>{2.0, 250.0, 0.5}));
  bool moved = false;
  for (const TuneEval& e : r.history) {
    for (std::size_t i = 0; i < e.x.size(); ++i) {
      EXPECT_GE(e.x[i], r.variables[i].lower) << "eval " << e.eval;
      EXPECT_LE(e.x[i], r.variables[i].upper) << "eval " << e.eval;
    }
    moved = moved || e.x != r.history.front().x;
  }
  EXPECT_TRUE(moved);
}

TEST(Tune, TheBestMeetsItsBudgetOnAnIndependentReRun) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "rms_ee_error";
  o.budgets = {{"chattering_index", 5000.0}, {"torque_bounds", 0.0}};
  o.max_evals = 30;
  const TuneResult r = tune(sc, {}, o);
  ASSERT_GE(r.best, 0) << tune_history_csv(r);
  const TuneEval& best = r.history[static_cast<std::size_t>(r.best)];
  // The default gains do not meet the budget; the tuned ones do, run again from the scenario with the gains.
  EXPECT_GT(max_of(r.history.front().nominal.chattering_index), 5000.0);
  const ScenarioResult again = run_scenario(with_gains(sc, r.variables, best.x));
  ASSERT_TRUE(again.ok);
  EXPECT_LE(max_of(again.chattering_index), 5000.0);
  EXPECT_EQ(max_of(again.saturated_fraction), 0.0);
  EXPECT_EQ(again.rms_ee_error, best.objective);
  // The best is the smallest objective of the feasible evaluations, and every row's feasibility is its budgets.
  for (const TuneEval& e : r.history) {
    const bool meets = e.status == "ok" && e.constraints[0] <= 5000.0 && e.constraints[1] <= 0.0;
    EXPECT_EQ(e.feasible, meets) << "eval " << e.eval;
    if (e.feasible) {
      EXPECT_GE(e.objective, best.objective);
    }
  }
}

TEST(Tune, PenaltyAlgorithmsAlsoHonourTheBudget) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "rms_ee_error";
  o.budgets = {{"chattering_index", 5000.0}};
  o.algorithm = "sbplx";
  o.max_evals = 40;
  const TuneResult r = tune(sc, {}, o);
  EXPECT_FALSE(r.native_constraints);
  ASSERT_GE(r.best, 0) << tune_history_csv(r);
  const ScenarioResult again = run_scenario(with_gains(sc, r.variables, r.history[static_cast<std::size_t>(r.best)].x));
  EXPECT_LE(max_of(again.chattering_index), 5000.0);
}

TEST(Tune, SetAggregatesAreTheMembersRunsWorstMeanAndPercentile) {
  // Three payloads; the aggregate of each evaluation against the members' own runs with its gains.
  std::vector<Scenario> set;
  for (const char* m : {"plant.payload.mass=0.5", "plant.payload.mass=0.6", "plant.payload.mass=0.8"})
    set.push_back(board_scenario({m}));
  const Scenario sc = board_scenario();
  for (TuneAggregate agg : {TuneAggregate::worst, TuneAggregate::mean, TuneAggregate::p90}) {
    TuneOptions o;
    o.objective = "max_ee_error";
    o.budgets = {{"chattering_index", 1e9}};
    o.params = {"lambda"};
    o.aggregate = agg;
    o.max_evals = 3;
    o.threads = 2;
    const TuneResult r = tune(sc, set, o);
    ASSERT_EQ(r.history.size(), 3u);
    o.threads = 1;  // the set's runs on one thread give the same history
    EXPECT_EQ(tune_history_csv(tune(sc, set, o)), tune_history_csv(r));
    EXPECT_EQ(r.set_size, 3);
    for (const TuneEval& e : r.history) {
      std::vector<double> f, c;
      for (const Scenario& s : set) {
        const ScenarioResult x = run_scenario(with_gains(s, r.variables, e.x));
        f.push_back(x.max_ee_error);
        c.push_back(max_of(x.chattering_index));
      }
      std::sort(f.begin(), f.end());
      std::sort(c.begin(), c.end());
      double want_f = f[2], want_c = c[2];
      if (agg == TuneAggregate::mean) {
        want_f = (f[0] + f[1] + f[2]) / 3.0;
        want_c = (c[0] + c[1] + c[2]) / 3.0;
      } else if (agg == TuneAggregate::p90) {  // position 0.9 (n - 1) = 1.8 of the sorted three
        want_f = f[1] + 0.8 * (f[2] - f[1]);
        want_c = c[1] + 0.8 * (c[2] - c[1]);
      }
      EXPECT_NEAR(e.objective, want_f, 1e-15 * std::abs(want_f)) << to_string(agg) << " eval " << e.eval;
      EXPECT_NEAR(e.constraints[0], want_c, 1e-12 * std::abs(want_c)) << to_string(agg) << " eval " << e.eval;
    }
  }
}

TEST(Tune, RefusesUnknownKeysAndParameters) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "smallest_error";
  EXPECT_NE(check_tune_options(sc, o).find("objective"), std::string::npos);
  o.objective = "rms_ee_error";
  o.params = {"kappa"};
  try {
    tune_variables(sc, o);
    ADD_FAILURE() << "an unknown parameter was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("lambda, f_b, alpha, beta, gamma, eps"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'kappa'"), std::string::npos) << e.what();
  }
  o.params = {"discretization"};  // a choice row, not a gain
  EXPECT_THROW(tune_variables(sc, o), InputError);
  o.params = {};
  o.ranges = {{"lambda", {0.0, 3.0}}};  // the table's lambda is > 0
  EXPECT_THROW(tune_variables(sc, o), InputError);
  EXPECT_THROW(parse_budget("chattering_index"), InputError);
  EXPECT_THROW(parse_budget("chattering_index=-1"), InputError);
  EXPECT_THROW(parse_budget("chattering_index=2e3x"), InputError);
  EXPECT_THROW(parse_budget("jerk=1"), InputError);
  EXPECT_THROW(parse_budget("torque_bounds=1"), InputError);
  EXPECT_EQ(parse_budget("torque_bounds").limit, 0.0);
  EXPECT_EQ(parse_budget("chattering_index=2e3").limit, 2000.0);
}

TEST(Tune, DlccObjectiveIsTheSearchsCapacityWithTheGains) {
  const Scenario sc = board_scenario();
  TuneOptions o;
  o.objective = "dlcc";
  o.params = {"lambda"};
  o.budgets = {{"torque_bounds", 0.0}};
  o.max_evals = 3;
  o.dlcc.criterion = DlccCriterion::tracking;
  o.dlcc.bound_m = 0.005;
  o.dlcc.step_kg = 0.5;
  o.dlcc.tolerance_kg = 0.05;
  o.dlcc.max_kg = 3.0;
  o.dlcc.extra_steps = 0;
  const TuneResult r = tune(sc, {}, o);
  EXPECT_TRUE(r.maximise);
  ASSERT_EQ(r.history.size(), 3u);
  for (const TuneEval& e : r.history) {
    DlccOptions d = o.dlcc;
    d.threads = 1;
    EXPECT_EQ(e.objective, find_dlcc(with_gains(sc, r.variables, e.x), d).dlcc_kg) << "eval " << e.eval;
  }
  ASSERT_GE(r.best, 0);
  for (const TuneEval& e : r.history)
    if (e.feasible) {
      EXPECT_LE(e.objective, r.history[static_cast<std::size_t>(r.best)].objective);
    }
}

// ---- the program --------------------------------------------------------------------------------------------

class TuneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_tune_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome ismc(const std::vector<std::string>& args) const {
    return ismc::test::run_program(ISMC_BINARY, args, dir_);
  }

  std::vector<std::string> base(const fs::path& out) const {
    return {"tune", kExample, "--set", kShort, "--set", kBoard, "--out", out.string()};
  }

  fs::path dir_;
};

TEST_F(TuneCli, TunedYamlReSimulatesToTheReportedNumbers) {
  const fs::path out = dir_ / "t";
  std::vector<std::string> args = base(out);
  for (const char* a : {"--objective", "rms_ee_error", "--budget", "chattering_index=5000", "--max-evals", "30"})
    args.emplace_back(a);
  const Outcome t = ismc(args);
  ASSERT_EQ(t.code, 0) << t.err;
  const nlohmann::json j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j, nlohmann::json::parse(slurp(out / "result.json")));
  ASSERT_TRUE(fs::exists(out / "tuned.yaml"));
  const Outcome s = ismc({"simulate", (out / "tuned.yaml").string(), "--out", (dir_ / "sim").string()});
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json sim = nlohmann::json::parse(s.out);
  const nlohmann::json& m = j["best"]["metrics"];
  for (const char* k : {"max_ee_error", "rms_ee_error", "final_ee_error", "chattering_index", "max_abs_torque",
                        "saturated_fraction", "max_joint_error", "energy_abs_power"})
    EXPECT_EQ(sim[k], m[k]) << k;
  EXPECT_EQ(sim["rms_ee_error"], j["best"]["objective"]);
  EXPECT_LE(sim["chattering_index"][0].get<double>(), 5000.0);
  EXPECT_LE(sim["chattering_index"][1].get<double>(), 5000.0);
  // history.csv: a header and one row per evaluation.
  const std::string h = slurp(out / "history.csv");
  EXPECT_EQ(h.substr(0, h.find('\n')),
            "eval,lambda,f_b,alpha,beta,gamma,eps,objective,chattering_index,feasible,status");
  EXPECT_EQ(static_cast<std::size_t>(std::count(h.begin(), h.end(), '\n')), j["evals"].get<std::size_t>() + 1);
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

TEST_F(TuneCli, OverASweepSpecTheWorstOfTheSetIsWhatIsmcSweepMeasures) {
  const fs::path spec = dir_ / "spec.yaml";
  std::ofstream(spec) << "scenario: " << kExample << "\nseed: 3\nruns: 4\nset: [" << kShort
                      << "]\nrandom: {plant.payload.mass: {uniform: [0.5, 0.9]}}\n";
  const fs::path out = dir_ / "t";
  std::vector<std::string> args = base(out);
  for (const char* a : {"--objective", "rms_ee_error", "--budget", "chattering_index=5000", "--max-evals", "40",
                        "--threads", "2"})
    args.emplace_back(a);
  args.push_back("--over");
  args.push_back(spec.string());
  const Outcome t = ismc(args);
  ASSERT_EQ(t.code, 0) << t.err;
  const nlohmann::json j = nlohmann::json::parse(t.out);
  EXPECT_EQ(j["set"]["runs"], 4);
  // The spec's runs with the tuned gains, made by `ismc sweep`: the worst RMS error is the reported objective,
  // and every run's chattering index is inside the budget.
  std::vector<std::string> sweep = {"sweep", spec.string(), "--out", (dir_ / "sweep").string(), "--quiet",
                                    "--set", kBoard};
  for (const auto& v : j["variables"]) {
    const std::string x = v["best"].dump();
    sweep.push_back("--set");
    sweep.push_back("controller." + v["param"].get<std::string>() + "=[" + x + ", " + x + "]");
  }
  const Outcome s = ismc(sweep);
  ASSERT_EQ(s.code, 0) << s.err;
  std::stringstream csv(slurp(dir_ / "sweep" / "runs.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split_csv_line(line);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  double worst = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> c = split_csv_line(line);
    worst = std::max(worst, std::strtod(c[col("rms_ee_error")].c_str(), nullptr));
    EXPECT_LE(std::strtod(c[col("chattering_index_1")].c_str(), nullptr), 5000.0);
    EXPECT_LE(std::strtod(c[col("chattering_index_2")].c_str(), nullptr), 5000.0);
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(worst, j["best"]["objective"].get<double>());
  // An axis of the spec on a tuned parameter is refused.
  std::ofstream(spec) << "scenario: " << kExample << "\nruns: 2\nrandom: {controller.f_b: {uniform: [100, 300]}}\n";
  const Outcome bad = ismc(args);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("expected no axis on a tuned parameter, found controller.f_b"), std::string::npos) << bad.err;
}

TEST_F(TuneCli, RefusedInputNamesTheOptionAndWritesNothing) {
  struct Case {
    std::vector<std::string> extra;
    const char* message;
  };
  const std::vector<Case> cases = {
      {{"--objective", "smallest_error"}, "--objective: expected one of rms_ee_error"},
      {{"--objective", "rms_ee_error", "--params", "lambda,kappa"}, "--params: expected numeric parameters of the law ismc"},
      {{"--objective", "rms_ee_error", "--budget", "chattering_index=lots"}, "--budget chattering_index=lots"},
      {{"--objective", "rms_ee_error", "--budget", "jerk=3"}, "expected a key among chattering_index"},
      {{"--objective", "rms_ee_error", "--range", "lambda=5:1"}, "--range lambda=5:1"},
      {{"--objective", "rms_ee_error", "--joints", "3"}, "--joints: expected joints 1 to 2"},
      {{"--objective", "rms_ee_error", "--algorithm", "simplex"}, "--algorithm: expected one of cobyla"},
      {{"--objective", "rms_ee_error", "--max-evals", "1"}, "--max-evals: expected at least 2"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir_ / "refused";
    std::vector<std::string> args = base(out);
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const Outcome r = ismc(args);
    EXPECT_EQ(r.code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
}

TEST_F(TuneCli, NoFeasibleGainsExitsWithCodeFiveAndNoTunedScenario) {
  const fs::path out = dir_ / "none";
  std::vector<std::string> args = base(out);
  for (const char* a : {"--objective", "rms_ee_error", "--budget", "max_ee_error=1e-9", "--max-evals", "4"})
    args.emplace_back(a);
  const Outcome r = ismc(args);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("no feasible gains in 4 evaluations"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "tuned.yaml"));
  const std::string h = slurp(out / "history.csv");
  EXPECT_EQ(std::count(h.begin(), h.end(), '\n'), 5);
  EXPECT_TRUE(nlohmann::json::parse(r.out)["best"].is_null());
}

}  // namespace
}  // namespace ismc
