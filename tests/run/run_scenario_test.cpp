// The run layer (run/run.hpp): every law of the registry runs a scenario to its end, and the trace in memory
// agrees with the metrics the closed loop accumulated on its own (same samples, same largest tool error, the
// same largest command) and with the closed form of its time column.
#include "ismc/run/run.hpp"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ismc/control/registry.hpp"
#include "ismc/io/scenario.hpp"

namespace ismc {
namespace {

const std::string kTwoLink =
    "plant:\n"
    "  model: two_link\n"
    "  payload: {mass: 0.6}\n"
    "controller:\n"
    "  type: smc\n"
    "  nominal_payload: {mass: 0.5}\n"
    "trajectory:\n"
    "  type: line\n"
    "  from: [1.5, 0, 0]\n"
    "  to: [1.0, 0.5, 0]\n"
    "  duration: 1\n"
    "sim:\n"
    "  period: 0.001\n"
    "  duration: 0.2\n";

Scenario two_link(const std::vector<std::string>& sets = {}) { return parse_scenario(kTwoLink, "s.yaml", ".", sets); }

TEST(RunScenario, EveryLawOfTheRegistryRunsToTheEnd) {
  // A short run of each law on the same scenario: complete (every sample) and finite.
  for (const LawInfo& law : kLaws) {
    const Scenario s = two_link({std::string("controller.type=") + law.keyword});
    ASSERT_EQ(s.controller, law.type) << law.keyword;
    const ScenarioResult r = run_scenario(s);
    EXPECT_TRUE(r.ok) << law.keyword << ": " << r.status;
    EXPECT_EQ(r.samples, s.expected_samples()) << law.keyword;
    EXPECT_TRUE(std::isfinite(r.max_ee_error)) << law.keyword;
  }
}

TEST(RunScenario, TheTraceHoldsEverySampleAndAgreesWithTheMetrics) {
  const Scenario s = two_link({"controller.type=ismc"});
  Trace trace;
  const ScenarioResult r = run_scenario(s, &trace);
  ASSERT_TRUE(r.ok) << r.status;
  ASSERT_EQ(trace.dof(), 2);
  ASSERT_EQ(static_cast<long>(trace.rows()), r.samples);
  ASSERT_EQ(trace.columns(), Trace::column_names(2).size());
  const std::span<const double> t = trace.column("t");
  for (std::size_t k = 0; k < trace.rows(); ++k) ASSERT_EQ(t[k], static_cast<double>(k) * s.period_s) << k;
  double max_ee = 0.0;
  for (std::size_t k = 0; k < trace.rows(); ++k) {
    const double dx = trace.column("ee_x")[k] - trace.column("ee_x_des")[k];
    const double dy = trace.column("ee_y")[k] - trace.column("ee_y_des")[k];
    const double dz = trace.column("ee_z")[k] - trace.column("ee_z_des")[k];
    max_ee = std::max(max_ee, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  EXPECT_NEAR(max_ee, r.max_ee_error, 1e-15 + 1e-12 * r.max_ee_error);
  for (int j = 1; j <= 2; ++j) {
    double peak = 0.0;
    for (double u : trace.column("ucmd" + std::to_string(j))) peak = std::max(peak, std::abs(u));
    EXPECT_EQ(peak, r.max_abs_torque(j - 1)) << "joint " << j;
  }
  // The same run without a trace gives the same metrics: recording changes nothing.
  const ScenarioResult bare = run_scenario(s);
  EXPECT_EQ(bare.max_ee_error, r.max_ee_error);
  EXPECT_EQ(bare.chattering_index, r.chattering_index);
}

TEST(RunScenario, ATraceIsReusedFromRunToRun) {
  Trace trace;
  (void)run_scenario(two_link({"sim.duration=0.3"}), &trace);
  EXPECT_EQ(trace.rows(), 301u);
  (void)run_scenario(two_link({"sim.duration=0.1"}), &trace);
  EXPECT_EQ(trace.rows(), 101u);
  EXPECT_EQ(trace.column("t").back(), 100 * 0.001);
}

/// The planar two-link arm's mass matrix in closed form (Table 2's layout, horizontal plane): links of 1 m,
/// masses m_i with centres lc_i from joint i and moments I_i about them, a point payload mp at the tip.
Eigen::Matrix2d two_link_mass_matrix(const std::array<double, 2>& m, const std::array<double, 2>& lc,
                                     const std::array<double, 2>& I, double mp, double q2) {
  const double c = std::cos(q2);
  Eigen::Matrix2d M;
  M(1, 1) = m[1] * lc[1] * lc[1] + I[1] + mp;
  M(0, 1) = m[1] * (lc[1] * lc[1] + lc[1] * c) + I[1] + mp * (1 + c);
  M(0, 0) = m[0] * lc[0] * lc[0] + I[0] + m[1] * (1 + lc[1] * lc[1] + 2 * lc[1] * c) + I[1] + mp * (2 + 2 * c);
  M(1, 0) = M(0, 1);
  return M;
}

TEST(RunScenario, ThePerturbedPlantMovesAndTheControllerKeepsItsModel) {
  // From rest off the path, the first command depends on the controller's model and the measured state only,
  // so it is the same with and without plant.perturb; over the first sample the plant starts from rest
  // (c(q, 0) = 0, g = 0 in the horizontal plane, no friction), so q(T) - q(0) = T^2 / 2 M(q)^-1 u to first
  // order in T, with the plant's M: Table 2's, or the perturbed one of the closed form.
  const std::vector<std::string> start = {"controller.type=ctc", "trajectory.initial_q=[0.2, 1.0]"};
  std::vector<std::string> perturbed = start;
  perturbed.push_back("plant.perturb={mass_scale: [1.3, 0.7], com_scale: [0.8, 1.25]}");
  Trace a, b;
  const ScenarioResult ra = run_scenario(two_link(start), &a);
  const ScenarioResult rb = run_scenario(two_link(perturbed), &b);
  ASSERT_TRUE(ra.ok && rb.ok);
  const double T = 0.001;
  const Eigen::Matrix2d Ma = two_link_mass_matrix({2, 2}, {0.5, 0.5}, {0.166, 0.166}, 0.6, 1.0);
  const Eigen::Matrix2d Mb =
      two_link_mass_matrix({2.6, 1.4}, {1 - 0.4, 1 - 0.625}, {0.166 * 1.3, 0.166 * 0.7}, 0.6, 1.0);
  for (const auto& [trace, M] : {std::pair<const Trace&, Eigen::Matrix2d>{a, Ma}, {b, Mb}}) {
    const Eigen::Vector2d u(trace.column("u1")[0], trace.column("u2")[0]);
    const Eigen::Vector2d dq(trace.column("q1")[1] - trace.column("q1")[0], trace.column("q2")[1] - trace.column("q2")[0]);
    const Eigen::Vector2d expected = 0.5 * T * T * M.inverse() * u;
    EXPECT_LT((dq - expected).norm(), 1e-3 * expected.norm()) << dq.transpose() << " vs " << expected.transpose();
  }
  EXPECT_EQ(a.column("ucmd1")[0], b.column("ucmd1")[0]);
  EXPECT_EQ(a.column("ucmd2")[0], b.column("ucmd2")[0]);
  EXPECT_NE(a.column("q1")[1], b.column("q1")[1]);
  EXPECT_NE(ra.rms_ee_error, rb.rms_ee_error);  // (the largest is the start's offset in both)
  // The identity perturbation changes nothing, to the last bit.
  std::vector<std::string> identity = start;
  identity.push_back("plant.perturb={mass_scale: 1, com_scale: 1}");
  const ScenarioResult ri = run_scenario(two_link(identity));
  EXPECT_EQ(ri.max_ee_error, ra.max_ee_error);
  EXPECT_EQ(ri.max_abs_torque, ra.max_abs_torque);
  EXPECT_EQ(ri.chattering_index, ra.chattering_index);
}

}  // namespace
}  // namespace ismc
