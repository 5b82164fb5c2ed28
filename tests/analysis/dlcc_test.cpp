// The DLCC search of Section 4 / Fig. 4 (analysis/dlcc.hpp):
// - the search logic against evaluations with a known answer (a threshold, a non-monotonic pass set);
// - on a vertical two-link arm with 30 N m, 3 rad/s motors (eq. (4.1)), the capacity found by the search
//   against a brute-force scan in steps of the tolerance, for both criteria;
// - through the programs: `ismc dlcc` writes its files, and the payloads just below and just above the capacity
//   pass and fail when re-run through `ismc simulate` (its summary.json and its trajectory.csv, the eq. (4.1)
//   bounds recomputed from the CSV's own joint speeds);
// - the tracking criterion re-evaluated from trajectory.csv over the reported window (torque bounds from t = 0,
//   path error from the window's start): the shipped iust6r_track_on_path passes 3 % below its DLCC and fails
//   3 % above it, and the window's start is the same for every payload;
// - from an off-path start: the zero-payload reading, and the path window opened at the zero-payload run's
//   first sample within the bound (the same for every payload), or never (off_path);
// - refused arguments (a tracking window that would open after the motion ends among them).
#include "ismc/analysis/dlcc.hpp"
#include "ismc/io/scenario.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "program.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::quote;
using test::slurp;

// ---- the search logic, on evaluations with a known answer ------------------------------------------------

DlccTrial verdict(bool pass) {
  DlccTrial t;
  t.pass = pass;
  t.constraint = pass ? DlccConstraint::none : DlccConstraint::final_error;
  return t;
}

DlccOptions search_options(int threads) {
  DlccOptions o;
  o.step_kg = 0.1;
  o.tolerance_kg = 0.001;
  o.max_kg = 5.0;
  o.threads = threads;
  return o;
}

TEST(DlccSearch, BracketsAThresholdToTheTolerance) {
  const double threshold = 0.8437;  // passes up to and including this mass
  for (int threads : {1, 2, 3}) {
    const DlccOptions o = search_options(threads);
    const DlccResult r = search_dlcc(o, [&](int, double m) { return verdict(m <= threshold); });
    EXPECT_TRUE(r.bracketed);
    EXPECT_FALSE(r.non_monotonic);
    EXPECT_FALSE(r.zero_payload_fails);
    EXPECT_LE(r.dlcc_kg, threshold) << threads;
    EXPECT_GT(r.first_fail_kg, threshold) << threads;
    EXPECT_LE(r.first_fail_kg - r.dlcc_kg, o.tolerance_kg + 1e-15) << threads;
    EXPECT_DOUBLE_EQ(r.binding.mass_kg, r.first_fail_kg);
    EXPECT_FALSE(r.binding.pass);
    EXPECT_EQ(r.iterations, static_cast<int>(r.tried.size()));
    EXPECT_TRUE(std::is_sorted(r.tried.begin(), r.tried.end(),
                               [](const DlccTrial& a, const DlccTrial& b) { return a.mass_kg < b.mass_kg; }));
    // Rounds of a P-section: the bracket shrinks by P + 1 per round, from the step to the tolerance.
    const int P = threads;
    EXPECT_EQ(r.refine_rounds, static_cast<int>(std::ceil(std::log(o.step_kg / o.tolerance_kg) / std::log(P + 1.0))))
        << threads;
  }
}

TEST(DlccSearch, FlagsAPassAboveTheFirstFailure) {
  // Passes below 0.5 kg and again in [0.7, 0.8): the scan (step 0.1, 3 steps beyond the first failure) sees 0.7.
  const auto pass = [](double m) { return m < 0.5 - 1e-9 || (m > 0.7 - 1e-9 && m < 0.8 - 1e-9); };
  const DlccResult r = search_dlcc(search_options(2), [&](int, double m) { return verdict(pass(m)); });
  EXPECT_TRUE(r.non_monotonic);
  ASSERT_EQ(r.passes_above_failure_kg.size(), 1u);
  EXPECT_NEAR(r.passes_above_failure_kg[0], 0.7, 1e-12);
  // The capacity stays the one below the first failure.
  EXPECT_LT(r.dlcc_kg, 0.5);
  EXPECT_GE(r.dlcc_kg, 0.5 - 0.001 - 1e-12);
  EXPECT_GE(r.first_fail_kg, 0.5 - 1e-9);
}

TEST(DlccSearch, ZeroPayloadFailingAndNothingFailing) {
  const DlccResult none = search_dlcc(search_options(1), [](int, double) { return verdict(false); });
  EXPECT_TRUE(none.zero_payload_fails);
  EXPECT_TRUE(none.bracketed);
  EXPECT_EQ(none.dlcc_kg, 0.0);
  EXPECT_EQ(none.binding.mass_kg, 0.0);
  EXPECT_EQ(none.iterations, 1 + 3);  // 0 kg and the 3 steps beyond it (one thread: nothing else in flight)

  DlccOptions o = search_options(2);
  o.max_kg = 0.35;  // not on the grid: scanned as the last point
  const DlccResult all = search_dlcc(o, [](int, double) { return verdict(true); });
  EXPECT_FALSE(all.bracketed);
  EXPECT_DOUBLE_EQ(all.dlcc_kg, 0.35);
  EXPECT_EQ(all.iterations, 5);  // 0, 0.1, 0.2, 0.3, 0.35
}

TEST(DlccSearch, RefusesOptionsThatCannotRun) {
  const auto refused = [](auto change) {
    DlccOptions o;
    change(o);
    return !check_dlcc_options(o).empty();
  };
  EXPECT_FALSE(refused([](DlccOptions&) {}));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.bound_m = 0.0; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.bound_m = -0.01; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.bound_m = std::nan(""); }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.step_kg = -0.1; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.step_kg = 0.0; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.tolerance_kg = 0.0; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.max_kg = -1.0; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.window_end_s = 0.0; }));
  EXPECT_TRUE(refused([](DlccOptions& o) { o.criterion = static_cast<DlccCriterion>(7); }));
  DlccOptions bad;
  bad.step_kg = -0.1;
  int calls = 0;
  try {
    search_dlcc(bad, [&](int, double) {
      ++calls;
      return verdict(true);
    });
    ADD_FAILURE() << "a negative step was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
  EXPECT_EQ(calls, 0);
  DlccCriterion c;
  EXPECT_FALSE(parse_criterion("tracking ", c));
  EXPECT_FALSE(parse_criterion("PTP", c));
  EXPECT_TRUE(parse_criterion("tracking", c) && c == DlccCriterion::tracking);
}

// ---- the vertical two-link arm with motors ----------------------------------------------------------------

// Table 2's links in a vertical plane (gravity along -y), each joint driven by a motor of u_s = 30 N m and
// w_nl = 3 rad/s; the payload sits at the tip. Holding the tip payload m at the final pose of the PTP move
// takes 9.81 (2.626 + 1.497 m) N m at joint 1, so the motor holds at most about 0.29 kg there.
const char* const kModel = R"(
    name: two_link_vertical
    gravity: [0, -9.81, 0]
    payload: {mass: 0, com: [0, 0, 0]}
    links:
      - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0], inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]],
         motor: {stall_torque: 30, no_load_speed: 3}}
      - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0], inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]],
         motor: {stall_torque: 30, no_load_speed: 3}}
)";
constexpr double kStall = 30.0, kNoLoad = 3.0;

std::string scenario_text(const std::string& name, const std::string& trajectory, double duration) {
  std::ostringstream s;
  s << "name: " << name << "\nplant:\n  model:" << kModel << "  payload: {mass: 0}\n  friction: false\n"
    << "  actuator_limits: true\ncontroller:\n  type: ismc\n  lambda: 5\n  nominal_payload: {mass: 0}\n"
    << "trajectory:\n" << trajectory << "sim:\n  period: 0.001\n  duration: " << duration << "\n"
    << "output:\n  trajectory_csv: true\n";
  return s.str();
}

// From hanging straight down to 0.6 rad up at both joints in `move` s, then 1 s holding.
std::string ptp_text(double move = 1.5) {
  return scenario_text("dlcc_ptp",
                       "  type: joint_quintic\n  q_start: [-1.5707963267948966, 0]\n"
                       "  q_end: [-0.9707963267948966, 0.6]\n  duration: " + std::to_string(move) + "\n",
                       move + 1.0);
}

// A straight line of the tip in 1 s from the tip at q = (-2, 1) rad, then 0.5 s holding; the arm starts at
// initial_q (on the path's start for (-2, 1)).
std::string line_text(const std::string& initial_q) {
  return scenario_text("dlcc_line",
                       "  type: line\n  from: [0.12415546932099736, -1.7507684116335782, 0]\n"
                       "  to: [0.8, -1.2, 0]\n  duration: 1\n  start_q: [-2.0, 1.0]\n  initial_q: " +
                           initial_q + "\n",
                       1.5);
}

Scenario parse(const std::string& text) { return parse_scenario(text, "dlcc_test.yaml", "."); }

/// Brute force: payloads 0, h, 2h, ... until the first failure; returns the last passing one (-1 if 0 fails).
double fine_scan(const Scenario& sc, const DlccOptions& o, double h, double max) {
  double last = -1.0;
  for (int k = 0; k * h <= max + 1e-12; ++k) {
    const double m = k * h;
    if (!evaluate_payload(sc, m, o).pass) return last;
    last = m;
  }
  ADD_FAILURE() << "no failure up to " << max << " kg";
  return last;
}

/// With tolerance h, a monotonic response puts the search's bracket [dlcc, first_fail] over the brute
/// force's step (last pass, last pass + h].
void expect_agrees(const DlccResult& r, double last_pass, double h) {
  EXPECT_TRUE(r.bracketed);
  EXPECT_FALSE(r.non_monotonic);
  EXPECT_GT(r.dlcc_kg, last_pass - h - 1e-12);
  EXPECT_LT(r.dlcc_kg, last_pass + h);
  EXPECT_GT(r.first_fail_kg, last_pass);
  EXPECT_LE(r.first_fail_kg - r.dlcc_kg, h + 1e-12);
}

constexpr double kTol = 0.01;  // kg, the tolerance of the searches below and the brute-force step

TEST(DlccTwoLink, PtpCapacityAgreesWithAFineScan) {
  const Scenario sc = parse(ptp_text());
  ASSERT_EQ(default_criterion(sc), DlccCriterion::ptp);
  DlccOptions o;
  o.criterion = DlccCriterion::ptp;
  o.bound_m = 0.02;
  o.step_kg = 0.1;
  o.tolerance_kg = kTol;
  o.max_kg = 1.0;
  const DlccResult r = find_dlcc(sc, o);
  const double last = fine_scan(sc, o, kTol, 1.0);
  ASSERT_GE(last, 0.0) << "the arm must carry no payload within the bound";
  expect_agrees(r, last, kTol);
  EXPECT_EQ(r.binding.constraint, DlccConstraint::final_error);
  EXPECT_GT(r.binding.value, o.bound_m);
  EXPECT_EQ(r.binding.joint, 1);  // the joint whose command sat at a bound longest
  EXPECT_EQ(r.binding.bound, "upper");
  EXPECT_DOUBLE_EQ(r.window_end_s, 2.5);
}

TEST(DlccTwoLink, TheNonMonotonicFlagMatchesTheScannedPayloads) {
  // The same move in 1 s: joint 1 sits at its bound for a third of the run already without payload, and
  // whether the arm arrives depends on the payload in a way that need not be monotonic.
  const Scenario sc = parse(ptp_text(1.0));
  DlccOptions o;
  o.criterion = DlccCriterion::ptp;
  o.bound_m = 0.02;
  o.step_kg = 0.05;
  o.tolerance_kg = 0.01;
  o.max_kg = 0.5;
  o.extra_steps = 3;
  o.threads = 1;  // exactly the scan points up to the first failure and 3 beyond
  const DlccResult r = find_dlcc(sc, o);
  ASSERT_TRUE(r.bracketed);
  // Brute force on the scan grid: the first failure and every pass within 3 steps above it.
  int first = -1;
  std::vector<double> passes;
  for (int k = 0; k <= 10 && (first < 0 || k <= first + 3); ++k) {
    const bool pass = evaluate_payload(sc, k * o.step_kg, o).pass;
    if (!pass && first < 0) first = k;
    if (pass && first >= 0) passes.push_back(k * o.step_kg);
  }
  ASSERT_GT(first, 0);
  EXPECT_EQ(r.non_monotonic, !passes.empty());
  std::vector<double> flagged;
  for (double m : r.passes_above_failure_kg)
    if (m > first * o.step_kg) flagged.push_back(m);
  ASSERT_EQ(flagged.size(), passes.size());
  for (std::size_t i = 0; i < passes.size(); ++i) EXPECT_NEAR(flagged[i], passes[i], 1e-12);
  EXPECT_LT(r.dlcc_kg, first * o.step_kg);
  EXPECT_GE(r.dlcc_kg, (first - 1) * o.step_kg);
  std::printf("[ info ] 1 s move: first failure on the scan at %.2f kg, passes above it at %zu payloads\n",
              first * o.step_kg, passes.size());
}

TEST(DlccTwoLink, TrackingCapacityAgreesWithAFineScan) {
  const Scenario sc = parse(line_text("[-2.0, 1.0]"));
  ASSERT_EQ(default_criterion(sc), DlccCriterion::tracking);
  DlccOptions o;
  o.criterion = DlccCriterion::tracking;
  o.bound_m = 0.010;
  o.step_kg = 0.1;
  o.tolerance_kg = kTol;
  o.max_kg = 2.0;
  const DlccResult r = find_dlcc(sc, o);
  const double last = fine_scan(sc, o, kTol, 2.0);
  ASSERT_GE(last, 0.0);
  expect_agrees(r, last, kTol);
  EXPECT_EQ(r.binding.constraint, DlccConstraint::torque_bound);
  EXPECT_GE(r.binding.joint, 1);
  EXPECT_LE(r.binding.joint, 2);
  EXPECT_TRUE(r.binding.bound == "upper" || r.binding.bound == "lower");
  EXPECT_GT(r.binding.time_s, 0.0);
  EXPECT_LT(r.binding.time_s, 1.0);  // during the motion
}

TEST(DlccTwoLink, AnotherLawKeepsOnlyParametersOfTheSameNameAndUnit) {
  Scenario sc = parse(ptp_text());
  sc.controller_params.push_back(ControllerSetting{"beta", {10.0, 10.0}});  // ISMC's rad/s, SMC's ratio
  sc.controller_params.push_back(ControllerSetting{"f_b", {100.0, 100.0}});
  std::vector<std::string> kept;
  const Scenario smc = with_controller(sc, ControllerType::smc, &kept);
  EXPECT_EQ(smc.controller, ControllerType::smc);
  EXPECT_EQ(kept, (std::vector<std::string>{"lambda", "f_b"}));
  kept.clear();
  const Scenario pd = with_controller(sc, ControllerType::pd, &kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(pd.controller_params.empty());
}

// ---- through the programs ---------------------------------------------------------------------------------

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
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

/// |p - p_des| of each row of a trajectory.csv.
std::vector<double> path_errors(const Csv& c) {
  std::vector<double> e;
  const std::size_t x = c.col("ee_x"), y = c.col("ee_y"), z = c.col("ee_z");
  const std::size_t xd = c.col("ee_x_des"), yd = c.col("ee_y_des"), zd = c.col("ee_z_des");
  for (const std::vector<double>& r : c.rows)
    e.push_back(std::hypot(r[x] - r[xd], r[y] - r[yd], r[z] - r[zd]));
  return e;
}

/// The tracking criterion recomputed from a trajectory.csv: every command strictly inside eq. (4.1) at the
/// row's joint speed, and the path error within the bound, over the rows from `from` on.
bool tracking_passes(const Csv& c, double bound, std::size_t from) {
  const std::vector<double> e = path_errors(c);
  for (std::size_t k = from; k < c.rows.size(); ++k) {
    if (!(e[k] <= bound)) return false;
    for (int i = 1; i <= 2; ++i) {
      const double qd = c.rows[k][c.col("qd" + std::to_string(i))];
      const double u = c.rows[k][c.col("ucmd" + std::to_string(i))];
      const double hi = kStall - kStall / kNoLoad * qd, lo = -kStall - kStall / kNoLoad * qd;
      if (!(u > lo && u < hi)) return false;
    }
  }
  return true;
}

/// Motor lines of eq. (4.1) per joint: u_s and w_nl, read from the scenario's model.
struct Motors {
  std::vector<double> stall, no_load;
};

Motors motors_of(const Scenario& sc) {
  Motors m;
  for (const auto& l : sc.robot.links) {
    m.stall.push_back(l.stall_torque);
    m.no_load.push_back(l.no_load_speed);
  }
  return m;
}

/// The tracking criterion from a trajectory.csv, written here independently of the library: every command
/// strictly inside u_s - (u_s / w_nl) qd and -u_s - (u_s / w_nl) qd at its row's joint speed for the rows with
/// t <= t1 (from t = 0), and the path error within the bound for the rows with t0 <= t <= t1.
bool tracking_passes_over(const Csv& c, const Motors& m, double bound, double t0, double t1) {
  const std::vector<double> e = path_errors(c);
  const std::size_t tc = c.col("t");
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    const double t = c.rows[k][tc];
    if (t > t1 + 1e-9) break;
    if (t >= t0 - 1e-9 && !(e[k] <= bound)) return false;
    for (std::size_t i = 0; i < m.stall.size(); ++i) {
      const double qd = c.rows[k][c.col("qd" + std::to_string(i + 1))];
      const double u = c.rows[k][c.col("ucmd" + std::to_string(i + 1))];
      const double hi = m.stall[i] - m.stall[i] / m.no_load[i] * qd, lo = -m.stall[i] - m.stall[i] / m.no_load[i] * qd;
      if (!(u > lo && u < hi)) return false;
    }
  }
  return true;
}

class DlccCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_dlcc_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  Outcome ismc(const std::vector<std::string>& args) const {
    return ismc::test::run_program(ISMC_BINARY, args, dir_);
  }

  /// `ismc simulate` of the scenario with the plant carrying mass kg: its summary.json and trajectory.csv.
  std::pair<nlohmann::json, Csv> simulate(const fs::path& scenario, double mass, const std::string& tag) const {
    const fs::path out = dir_ / ("sim_" + tag);
    const Outcome r = ismc({"simulate", scenario.string(), "--out", out.string(), "--set", "plant.payload.mass=" + exact(mass)});
    EXPECT_EQ(r.code, 0) << r.err;
    nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_DOUBLE_EQ(summary["payload"]["plant"].get<double>(), mass);
    return {summary, read_csv(out / "trajectory.csv")};
  }

  fs::path dir_;
};

TEST_F(DlccCli, PtpPayloadsAroundTheCapacityPassAndFailInSimulate) {
  const fs::path sc = write("ptp.yaml", ptp_text());
  const fs::path out = dir_ / "dlcc";
  const Outcome r = ismc({"dlcc", sc.string(), "--step", "0.1", "--tolerance", exact(kTol), "--max", "1", "--out",
                      out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j, nlohmann::json::parse(slurp(out / "dlcc.json")));
  EXPECT_EQ(j["criterion"], "ptp");  // the default for a joint trajectory
  EXPECT_DOUBLE_EQ(j["bound"].get<double>(), 0.02);
  EXPECT_EQ(j["window"], nlohmann::json({0.0, 2.5}));
  for (const char* k : {"dlcc_kg", "binding", "iterations", "tried", "non_monotonic"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["tried"].size(), j["iterations"].get<std::size_t>());
  const Csv tried = read_csv(out / "tried.csv");
  EXPECT_EQ(tried.rows.size(), j["iterations"].get<std::size_t>());
  EXPECT_EQ(j["binding"]["constraint"], "final_error");

  const double below = j["dlcc_kg"].get<double>(), above = j["first_fail_kg"].get<double>();
  ASSERT_GT(below, 0.0);
  EXPECT_LE(above - below, kTol + 1e-12);
  const auto [pass, pass_csv] = simulate(sc, below, "below");
  const auto [fail, fail_csv] = simulate(sc, above, "above");
  EXPECT_LE(pass["final_ee_error"].get<double>(), 0.02);
  EXPECT_GT(fail["final_ee_error"].get<double>(), 0.02);
  EXPECT_LE(path_errors(pass_csv).back(), 0.02);
  EXPECT_GT(path_errors(fail_csv).back(), 0.02);
  EXPECT_DOUBLE_EQ(j["binding"]["value"].get<double>(), fail["final_ee_error"].get<double>());
}

TEST_F(DlccCli, TrackingPayloadsAroundTheCapacityPassAndFailInSimulate) {
  const fs::path sc = write("line.yaml", line_text("[-2.0, 1.0]"));
  const Outcome r = ismc({"dlcc", sc.string(), "--step", "0.1", "--tolerance", exact(kTol), "--max", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["criterion"], "tracking");  // the default for a Cartesian path
  EXPECT_DOUBLE_EQ(j["bound"].get<double>(), 0.010);
  const double below = j["dlcc_kg"].get<double>(), above = j["first_fail_kg"].get<double>();
  ASSERT_GT(below, 0.0);
  const auto [pass, pass_csv] = simulate(sc, below, "below");
  const auto [fail, fail_csv] = simulate(sc, above, "above");
  // summary.json: no sample with a command at a bound, and the path error within the bound.
  for (const auto& f : pass["saturated_fraction"]) EXPECT_EQ(f.get<double>(), 0.0);
  EXPECT_LE(pass["max_ee_error"].get<double>(), 0.010);
  double saturated = 0.0;
  for (const auto& f : fail["saturated_fraction"]) saturated = std::max(saturated, f.get<double>());
  EXPECT_TRUE(saturated > 0.0 || fail["max_ee_error"].get<double>() > 0.010);
  // The same from the CSVs, with eq. (4.1) recomputed from their joint speeds.
  EXPECT_TRUE(tracking_passes(pass_csv, 0.010, 0));
  EXPECT_FALSE(tracking_passes(fail_csv, 0.010, 0));
  // The binding joint and time are those of the first command at a bound in the failing run.
  const int joint = j["binding"]["joint"].get<int>();
  const double t = j["binding"]["time"].get<double>();
  std::size_t first = fail_csv.rows.size();
  int first_joint = 0;
  for (std::size_t k = 0; k < fail_csv.rows.size() && first == fail_csv.rows.size(); ++k)
    for (int i = 1; i <= 2 && first == fail_csv.rows.size(); ++i) {
      const double qd = fail_csv.rows[k][fail_csv.col("qd" + std::to_string(i))];
      const double u = fail_csv.rows[k][fail_csv.col("ucmd" + std::to_string(i))];
      if (u >= kStall - kStall / kNoLoad * qd || u <= -kStall - kStall / kNoLoad * qd) {
        first = k;
        first_joint = i;
      }
    }
  ASSERT_LT(first, fail_csv.rows.size());
  EXPECT_EQ(joint, first_joint);
  EXPECT_NEAR(t, fail_csv.rows[first][0], 1e-9);
}

TEST_F(DlccCli, ShippedOnPathTrackingCapacityPassesBelowAndFailsAbove) {
  // The default tracking DLCC of the 6R case: examples/iust6r_track_on_path.yaml (the printed path, the arm
  // started on it). Re-simulated 3 % below and 3 % above the capacity, the criterion evaluated from
  // trajectory.csv over the reported window passes and fails.
  const fs::path sc = fs::path(ISMC_SOURCE_DIR) / "examples" / "iust6r_track_on_path.yaml";
  const fs::path out = dir_ / "dlcc";
  const Outcome r = ismc({"dlcc", sc.string(), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"dlcc_kg", "criterion", "bound", "window", "binding", "iterations"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["criterion"], "tracking");
  EXPECT_DOUBLE_EQ(j["bound"].get<double>(), 0.010);
  const double dlcc = j["dlcc_kg"].get<double>();
  ASSERT_GT(dlcc, 0.0);
  const double t0 = j["window"][0].get<double>(), t1 = j["window"][1].get<double>();
  EXPECT_LE(t0, j["motion_end"].get<double>());
  // The window's start is fixed before the search: the same for every payload tried.
  for (const nlohmann::json& t : j["tried"]) EXPECT_DOUBLE_EQ(t["window"][0].get<double>(), t0) << t["mass_kg"];
  const Motors m = motors_of(load_scenario(sc.string(), {}));
  ASSERT_EQ(m.stall.size(), 6u);
  const auto [below, below_csv] = simulate(sc, 0.97 * dlcc, "below");
  const auto [above, above_csv] = simulate(sc, 1.03 * dlcc, "above");
  EXPECT_TRUE(tracking_passes_over(below_csv, m, 0.010, t0, t1));
  EXPECT_FALSE(tracking_passes_over(above_csv, m, 0.010, t0, t1));
  std::printf("[ info ] iust6r_track_on_path: tracking DLCC %.4f kg, window [%g, %g] s, binding %s at %.3f s\n", dlcc,
              t0, t1, j["binding"]["constraint"].get<std::string>().c_str(), j["binding"]["time"].get<double>());
}

TEST_F(DlccCli, TwoLinkTrackingCapacityHoldsOverTheReportedWindow) {
  const fs::path sc = write("line.yaml", line_text("[-2.0, 1.0]"));
  const Outcome r = ismc({"dlcc", sc.string(), "--step", "0.1", "--tolerance", "0.001", "--max", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double dlcc = j["dlcc_kg"].get<double>();
  ASSERT_GT(dlcc, 0.0);
  const double t0 = j["window"][0].get<double>(), t1 = j["window"][1].get<double>();
  EXPECT_DOUBLE_EQ(t0, 0.0);  // a start on the path: the path start
  const Motors m{{kStall, kStall}, {kNoLoad, kNoLoad}};
  const auto [below, below_csv] = simulate(sc, 0.97 * dlcc, "below");
  const auto [above, above_csv] = simulate(sc, 1.03 * dlcc, "above");
  EXPECT_TRUE(tracking_passes_over(below_csv, m, 0.010, t0, t1));
  EXPECT_FALSE(tracking_passes_over(above_csv, m, 0.010, t0, t1));
}

TEST_F(DlccCli, StartingOffThePathIsReportedAsItIs) {
  // 0.05 rad off at both joints: the start-up transient drives a motor to its bound at once.
  const fs::path sc = write("off.yaml", line_text("[-2.05, 1.05]"));
  const Outcome r = ismc({"dlcc", sc.string(), "--step", "0.2", "--tolerance", "0.05", "--max", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dlcc_kg"].get<double>(), 0.0);
  EXPECT_TRUE(j["zero_payload_fails"].get<bool>());
  EXPECT_EQ(j["binding"]["constraint"], "torque_bound");
  EXPECT_LT(j["binding"]["time"].get<double>(), 0.01);
  EXPECT_FALSE(j.contains("from_path_start_result"));  // no second reading with a payload-dependent window
  ASSERT_TRUE(j["note"].is_string());
  const auto [zero, zero_csv] = simulate(sc, 0.0, "zero");
  const std::vector<double> e = path_errors(zero_csv);
  EXPECT_NEAR(j["tried"][0]["start_ee_error"].get<double>(), e.front(), 1e-9);
  EXPECT_GT(e.front(), 0.010);

  // --from-path-start: the path window opens at the zero-payload run's first sample within the bound, the same
  // for every payload; the torque bounds still count from t = 0, so the reading stays 0 kg.
  const Outcome p = ismc({"dlcc", sc.string(), "--from-path-start", "--step", "0.2", "--tolerance", "0.05", "--max", "2"});
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(p.out);
  const auto on = std::find_if(e.begin(), e.end(), [](double v) { return v <= 0.010; });
  ASSERT_NE(on, e.end());
  const std::size_t k = static_cast<std::size_t>(on - e.begin());
  ASSERT_GT(k, 0u);
  const double entry = zero_csv.rows[k][0];
  EXPECT_NEAR(jp["window"][0].get<double>(), entry, 1e-9);
  ASSERT_GE(jp["tried"].size(), 2u);
  for (const nlohmann::json& t : jp["tried"]) EXPECT_NEAR(t["window"][0].get<double>(), entry, 1e-9);
  EXPECT_EQ(jp["dlcc_kg"].get<double>(), 0.0);
  const Motors m{{kStall, kStall}, {kNoLoad, kNoLoad}};
  const nlohmann::json& trial = jp["tried"][1];
  const auto [s1, csv1] = simulate(sc, trial["mass_kg"].get<double>(), "trial");
  EXPECT_EQ(trial["pass"].get<bool>(),
            tracking_passes_over(csv1, m, 0.010, entry, jp["window"][1].get<double>()));

  // A window that cannot open before the motion (or the window) ends fails at 0 kg as off_path.
  const Outcome n = ismc({"dlcc", sc.string(), "--from-path-start", "--window", "0,0.005", "--step", "0.2",
                          "--tolerance", "0.05", "--max", "2"});
  ASSERT_EQ(n.code, 0) << n.err;
  const nlohmann::json jn = nlohmann::json::parse(n.out);
  EXPECT_EQ(jn["dlcc_kg"].get<double>(), 0.0);
  EXPECT_EQ(jn["binding"]["constraint"], "off_path");
  EXPECT_TRUE(jn["window"][0].is_null());
}

TEST_F(DlccCli, RefusesATrackingWindowOpeningAfterTheMotionEnds) {
  // The line moves for 1 s of a 1.5 s run: a path window from 1.2 s would judge only the hold.
  const fs::path sc = write("line.yaml", line_text("[-2.0, 1.0]"));
  const Outcome r = ismc({"dlcc", sc.string(), "--window", "1.2,1.5"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("motion"), std::string::npos) << r.err;
  const Outcome ok = ismc({"dlcc", sc.string(), "--window", "1,1.5", "--step", "0.5", "--tolerance", "0.1", "--max", "1"});
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST_F(DlccCli, CompareGivesOneCapacityPerLaw) {
  const fs::path sc = write("ptp.yaml", ptp_text());
  const Outcome r = ismc({"dlcc", sc.string(), "--compare", "ismc,pd", "--step", "0.2", "--tolerance", "0.05", "--max",
                      "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["compare"].size(), 2u);
  EXPECT_EQ(j["compare"][0]["controller"], "ismc");
  EXPECT_EQ(j["compare"][1]["controller"], "pd");
  EXPECT_NE(r.err.find("ismc"), std::string::npos);  // the table
  // The ISMC row is the plain search of the scenario.
  const Outcome one = ismc({"dlcc", sc.string(), "--step", "0.2", "--tolerance", "0.05", "--max", "1"});
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(one.out)["dlcc_kg"].get<double>(), j["compare"][0]["dlcc_kg"].get<double>());
}

TEST_F(DlccCli, RefusesBadArgumentsBeforeRunning) {
  const fs::path sc = write("ptp.yaml", ptp_text());
  const fs::path out = dir_ / "never";
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--criterion", "final"}, {"--bound", "0"}, {"--bound", "-0.02"}, {"--step", "-0.1"},
        {"--step", "0"}, {"--tolerance", "0"}, {"--controller", "lqr"}, {"--compare", "ismc,mpc"},
        {"--window", "1,0.5"}, {"--window", "5,6"}}) {
    std::vector<std::string> args = {"dlcc", sc.string(), "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome r = ismc(args);
    EXPECT_EQ(r.code, 2) << extra[0] << " " << extra[1] << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << extra[0];
    EXPECT_FALSE(fs::exists(out)) << extra[0];
  }
}

}  // namespace
}  // namespace ismc
