// The sample pipeline (pipeline/sample_pipeline.hpp): counts -> angles -> speed -> law -> duty of eq. (4.1)
// -> fault rules -> safety gate. Checked against an independent evaluation of the same chain (the
// calibration, the controller and torque_to_duty called one by one), and for the rules the firmware's
// protocol promises (docs/firmware-protocol.md, "Safety"): no output unless running, a bad count or a
// non-finite value trips the monitor once with the documented fault and zeroes the duties, the timing hook
// sees the three phases in order, and the PIL twin's recipe of the header behaves as the firmware in PIL
// mode (stops computing, zero duty, the fault latched).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "ismc/control/ismc.hpp"
#include "ismc/control/paper_gains.hpp"
#include "ismc/model/iust6r_table.hpp"
#include "ismc/pipeline/sample_pipeline.hpp"

namespace ismc::pipeline {
namespace {

using Law = Ismc<float, 6>;
using Pipe = SamplePipeline<Law>;

static_assert(!std::is_constructible_v<Pipe, Model<float, 6>&&, const Law::Params&, const drive::AdcCalibration<float, 6>&>,
              "a pipeline cannot be built on a temporary model");

drive::AdcCalibration<float, 6> calibration(const Model<float, 6>& m) {
  constexpr float pi = 3.14159265358979323846f;
  return drive::default_calibration<float, 6>(m, VecN<float, 6>::Constant(-pi), VecN<float, 6>::Constant(pi), 12);
}

struct Fixture {
  Model<float, 6> model{iust6r::params<float>()};
  drive::AdcCalibration<float, 6> cal = calibration(model);
  Pipe pipe{model, paper::ismc_params<float>(paper::kTable6), cal};
  link::SafetyMonitor safety;
  Fixture() {
    pipe.controller().set_torque_split(false);
    EXPECT_TRUE(pipe.configure(1e-3f, SpeedMode::difference, 0.0f));
  }
  void run() {
    safety.rearm();
    ASSERT_TRUE(safety.start(0, 1));
  }
  void counts_at(const float (&q)[6], std::uint16_t (&c)[6]) const {
    for (int i = 0; i < 6; ++i) c[i] = drive::angle_to_count(cal.joint[i], q[i], 4095);
  }
};

constexpr float kPose[6] = {0.3f, -0.5f, 0.8f, 0.2f, -0.4f, 0.6f};

Pipe::Reference reference_near_pose() {
  Pipe::Reference r;
  for (int i = 0; i < 6; ++i) r.q(i) = kPose[i] + 0.01f;
  r.qd.setConstant(0.1f);
  r.qdd.setConstant(-0.2f);
  return r;
}

TEST(SamplePipeline, SharesTheCallersModel) {
  Fixture f;
  EXPECT_EQ(&f.pipe.model(), &f.model);
  EXPECT_EQ(&f.pipe.controller().nominal(), &f.model);
}

TEST(SamplePipeline, RunningStepIsTheChainEvaluatedPieceByPiece) {
  Fixture f;
  f.run();
  const Pipe::Reference ref = reference_near_pose();
  std::uint16_t c0[6], c1[6];
  f.counts_at(kPose, c0);
  float q1[6];
  for (int i = 0; i < 6; ++i) q1[i] = kPose[i] + 0.002f * static_cast<float>(i + 1);
  f.counts_at(q1, c1);
  ASSERT_FALSE(f.pipe.step(c0, ref, f.safety).tripped());
  const Outcome o = f.pipe.step(c1, ref, f.safety);
  EXPECT_TRUE(o.ran);
  EXPECT_EQ(o.status, Status::ok);
  EXPECT_EQ(o.bad_joint, -1);
  EXPECT_EQ(o.fault, link::Fault::none);
  // Independent: angles, the difference over the period, a fresh controller, eq. (4.1).
  Law c(f.model, paper::ismc_params<float>(paper::kTable6));
  c.set_torque_split(false);
  ControlInput<float, 6> in;
  for (int i = 0; i < 6; ++i) {
    in.q(i) = f.cal.joint[i].angle(c1[i]);
    // The board's difference: of the counts, times gain / T (pipeline::Sensing::from_counts in float).
    in.qd(i) = static_cast<float>(static_cast<int>(c1[i]) - static_cast<int>(c0[i])) * (f.cal.joint[i].gain_rad_per_count / 1e-3f);
  }
  in.q_des = ref.q;
  in.qd_des = ref.qd;
  in.qdd_des = ref.qdd;
  in.dt = 1e-3f;
  ControlOutput<float, 6> out;
  ASSERT_EQ(c.update(in, out), Status::ok);
  VecN<float, 6> duty;
  const drive::DutyResult dr = drive::torque_to_duty(drive::MotorLine<float, 6>::from_model(f.model), out.tau, in.qd, duty);
  EXPECT_EQ(o.duty.saturated, dr.saturated);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f.pipe.input().q(i), in.q(i)) << i;
    EXPECT_EQ(f.pipe.input().qd(i), in.qd(i)) << i;
    EXPECT_EQ(f.pipe.output().tau(i), out.tau(i)) << i;
    EXPECT_EQ(f.pipe.duty()(i), duty(i)) << i;
  }
  EXPECT_EQ(f.pipe.input().dt, 1e-3f);
}

TEST(SamplePipeline, NotRunningMeansNoLawAndZeroDutyButTheSpeedIsTracked) {
  Fixture f;  // disarmed
  std::uint16_t c0[6], c1[6];
  f.counts_at(kPose, c0);
  float q1[6];
  for (int i = 0; i < 6; ++i) q1[i] = kPose[i] + 0.01f;
  f.counts_at(q1, c1);
  f.pipe.step(c0, reference_near_pose(), f.safety);
  const Outcome o = f.pipe.step(c1, reference_near_pose(), f.safety);
  EXPECT_FALSE(o.ran);
  EXPECT_FALSE(o.tripped());
  EXPECT_EQ(f.pipe.controller().samples(), 0u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f.pipe.output().tau(i), 0.0f);
    EXPECT_EQ(f.pipe.duty()(i), 0.0f);
    EXPECT_NE(f.pipe.input().qd(i), 0.0f) << i;  // the estimate follows the readings
  }
}

TEST(SamplePipeline, BadCountTripsOnceWithItsJoint) {
  Fixture f;
  f.run();
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  ASSERT_FALSE(f.pipe.step(c, reference_near_pose(), f.safety).tripped());
  c[4] = 0;  // a broken potentiometer wire reads 0
  const Outcome o = f.pipe.step(c, reference_near_pose(), f.safety);
  EXPECT_FALSE(o.ran);
  EXPECT_EQ(o.bad_joint, 4);
  EXPECT_EQ(o.fault, link::Fault::adc_range);
  EXPECT_EQ(f.safety.state(), link::SafetyState::disarmed);
  EXPECT_EQ(f.safety.fault(), link::Fault::adc_range);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.pipe.duty()(i), 0.0f);
  // Already disarmed: the same reading does not trip again.
  const Outcome again = f.pipe.step(c, reference_near_pose(), f.safety);
  EXPECT_EQ(again.fault, link::Fault::none);
  EXPECT_EQ(again.bad_joint, 4);
  EXPECT_EQ(f.safety.trips(link::Fault::adc_range), 1u);
}

TEST(SamplePipeline, BadCountWhileArmedTripsToo) {
  Fixture f;
  f.safety.rearm();
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  c[0] = 4095;
  EXPECT_EQ(f.pipe.step(c, reference_near_pose(), f.safety).fault, link::Fault::adc_range);
  EXPECT_EQ(f.safety.state(), link::SafetyState::disarmed);
}

TEST(SamplePipeline, NonFiniteReferenceTripsWithTheControllersStatus) {
  Fixture f;
  f.run();
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  Pipe::Reference ref = reference_near_pose();
  ref.qdd(1) = std::numeric_limits<float>::infinity();
  const Outcome o = f.pipe.step(c, ref, f.safety);
  EXPECT_TRUE(o.ran);
  EXPECT_EQ(o.status, Status::non_finite_input);
  EXPECT_EQ(o.fault, link::Fault::non_finite);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.pipe.duty()(i), 0.0f);
}

TEST(SamplePipeline, TimingHookSeesThePhasesInOrder) {
  Fixture f;
  f.run();
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  std::vector<Phase> seen;
  f.pipe.step(c, reference_near_pose(), f.safety, [&](Phase p) noexcept { seen.push_back(p); });
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], Phase::sensed);
  EXPECT_EQ(seen[1], Phase::controlled);
  EXPECT_EQ(seen[2], Phase::gated);
}

TEST(SamplePipeline, PilTwinRecipeStopsAtTheFirstFault) {
  // The recipe of the header's comment: armed, started, never polled.
  Fixture f;
  f.safety.rearm();
  ASSERT_TRUE(f.safety.start(0, 1));
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  std::uint32_t sample = 0;
  for (int k = 0; k < 10; ++k) {
    if (k == 6) c[2] = 0;
    if (f.safety.outputs_enabled()) {
      f.pipe.step(c, reference_near_pose(), f.safety);
      ++sample;
    }
  }
  EXPECT_EQ(sample, 7u);  // samples 0-6; the seventh tripped, the rest were not computed
  EXPECT_EQ(f.safety.state(), link::SafetyState::disarmed);
  EXPECT_STREQ(link::to_string(f.safety.fault()), "adc_range");
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.pipe.duty()(i), 0.0f);
}

TEST(SamplePipeline, MeasuredSpeedModeUsesTheGivenSpeed) {
  Fixture f;
  ASSERT_TRUE(f.pipe.configure(1e-3f, SpeedMode::measured, 0.0f));
  f.run();
  std::uint16_t c[6];
  f.counts_at(kPose, c);
  const VecN<float, 6> qd = VecN<float, 6>::Constant(0.25f);
  f.pipe.set_measured_speed(qd);
  EXPECT_TRUE(f.pipe.step(c, reference_near_pose(), f.safety).ran);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.pipe.input().qd(i), 0.25f) << i;
}

TEST(SamplePipeline, RunsInDoubleToo) {
  const Model<double, 6> m(iust6r::params<double>());
  drive::AdcCalibration<double, 6> cal;
  for (int i = 0; i < 6; ++i) cal.joint[i] = drive::linear_calibration<double>(-M_PI, M_PI, 12, -3.0, 3.0);
  SamplePipeline<Ismc<double, 6>> p(m, paper::ismc_params<double>(paper::kTable6), cal);
  ASSERT_TRUE(p.configure(1e-3, SpeedMode::difference, 0.0));
  link::SafetyMonitor s;
  std::uint16_t c[6] = {2048, 2000, 2100, 2048, 1990, 2050};
  EXPECT_FALSE(p.step(c, {}, s).ran);  // disarmed: gated to zero in double as well
  s.rearm();
  s.start(0, 1);
  const Outcome o = p.step(c, {}, s);
  EXPECT_TRUE(o.ran);
  EXPECT_EQ(o.status, Status::ok);
  EXPECT_TRUE(p.duty().allFinite());
}

}  // namespace
}  // namespace ismc::pipeline
