// The run layer (run/run.hpp): every law of the registry runs a scenario to its end, and the trace in memory
// agrees with the metrics the closed loop accumulated on its own (same samples, same largest tool error, the
// same largest command) and with the closed form of its time column.
#include "ismc/run/run.hpp"

#include <algorithm>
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

}  // namespace
}  // namespace ismc
