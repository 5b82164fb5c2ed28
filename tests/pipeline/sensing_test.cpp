// The sensing layer of the sample pipeline (pipeline/sample_pipeline.hpp, Sensing): the sensor models of
// Section 5.2 against closed forms. ADC rounding moves a reading by at most half a step inside the range
// and saturates outside it; speed by differences (exact on a ramp); the low-pass step response 1 - a^k in
// both speed modes; the one-sample delay; the counts path reports the first bad joint and leaves the
// estimator alone; a reset forgets the previous sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "ismc/pipeline/sample_pipeline.hpp"

namespace ismc::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <int N> drive::AdcCalibration<double, N> converter(double lo, double hi, int bits) {
  drive::AdcCalibration<double, N> c;
  for (int i = 0; i < N; ++i) c.joint[i] = drive::linear_calibration<double>(lo, hi, bits, lo, hi);
  return c;
}

TEST(Sensing, QuantisationIsWithinHalfAStepAndSaturates) {
  Sensing<double, 2> s(converter<2>(-kPi, kPi, 12));
  ASSERT_TRUE(s.configure(1e-3, SpeedMode::measured, 0.0));
  s.set_angle_quantization(12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  const double step = 2 * kPi / 4095;
  VecN<double, 2> qm, qdm;
  for (int k = 0; k < 10000; ++k) {
    const double q = u(rng);
    const double m = s.quantize(0, q);
    EXPECT_LE(std::abs(m - q), 0.5 * step + 1e-15);
    // The reading is a whole number of steps from the bottom of the range.
    const double c = (m + kPi) / step;
    EXPECT_NEAR(c, std::round(c), 1e-9);
    s.from_angles(VecN<double, 2>(q, q), VecN<double, 2>::Zero(), qm, qdm);
    EXPECT_EQ(qm(0), m);
  }
  // Outside the range the converter saturates at its end counts.
  EXPECT_DOUBLE_EQ(s.quantize(1, 10.0), kPi);
  EXPECT_DOUBLE_EQ(s.quantize(1, -10.0), -kPi);
  // Off: the angle passes.
  s.set_angle_quantization(0);
  s.from_angles(VecN<double, 2>(0.123456789, 1.0), VecN<double, 2>::Zero(), qm, qdm);
  EXPECT_EQ(qm(0), 0.123456789);
}

TEST(Sensing, DifferenceIsExactOnARampAndZeroAtTheFirstSample) {
  const double T = 1e-3, w = 0.7;
  Sensing<double, 1> s(converter<1>(-kPi, kPi, 12));
  ASSERT_TRUE(s.configure(T, SpeedMode::difference, 0.0));
  VecN<double, 1> qm, vm;
  for (int k = 0; k < 5; ++k) {
    s.from_angles(VecN<double, 1>::Constant(w * k * T), VecN<double, 1>::Constant(99.0), qm, vm);
    if (k == 0)
      EXPECT_EQ(vm(0), 0.0);
    else
      EXPECT_NEAR(vm(0), w, 1e-9);
  }
}

TEST(Sensing, LowPassStepResponseInBothModes) {
  const double T = 1e-3, fc = 20.0;
  const double a = std::exp(-2 * kPi * fc * T);
  // Measured: a speed step 0 -> 1 after the first sample.
  Sensing<double, 1> m(converter<1>(-kPi, kPi, 12));
  ASSERT_TRUE(m.configure(T, SpeedMode::measured, fc));
  EXPECT_NEAR(m.coefficient(), a, 1e-15);
  VecN<double, 1> qm, vm;
  m.from_angles(VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), qm, vm);
  for (int k = 1; k < 50; ++k) {
    m.from_angles(VecN<double, 1>::Zero(), VecN<double, 1>::Constant(1.0), qm, vm);
    EXPECT_NEAR(vm(0), 1 - std::pow(a, k), 1e-12);
  }
  // Difference: a ramp of slope 1 from sample 1 on (the speed estimate steps from 0 to 1).
  Sensing<double, 1> d(converter<1>(-kPi, kPi, 12));
  ASSERT_TRUE(d.configure(T, SpeedMode::difference, fc));
  d.from_angles(VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), qm, vm);
  for (int k = 1; k < 200; ++k) {
    d.from_angles(VecN<double, 1>::Constant(T * k), VecN<double, 1>::Zero(), qm, vm);
    ASSERT_NEAR(vm(0), 1.0 - std::pow(a, k), 1e-9) << k;
  }
}

TEST(Sensing, OneSampleDelay) {
  Sensing<double, 1> s(converter<1>(-kPi, kPi, 12));
  ASSERT_TRUE(s.configure(1e-3, SpeedMode::measured, 0.0));
  s.set_delay(true);
  VecN<double, 1> qm, vm;
  s.from_angles(VecN<double, 1>::Constant(1.0), VecN<double, 1>::Constant(-1.0), qm, vm);
  EXPECT_EQ(qm(0), 1.0);
  EXPECT_EQ(vm(0), -1.0);
  s.from_angles(VecN<double, 1>::Constant(2.0), VecN<double, 1>::Constant(-2.0), qm, vm);
  EXPECT_EQ(qm(0), 1.0);
  EXPECT_EQ(vm(0), -1.0);
  s.from_angles(VecN<double, 1>::Constant(3.0), VecN<double, 1>::Constant(-3.0), qm, vm);
  EXPECT_EQ(qm(0), 2.0);
  EXPECT_EQ(vm(0), -2.0);
  // After a reset the first sample sees itself again.
  s.reset();
  s.from_angles(VecN<double, 1>::Constant(7.0), VecN<double, 1>::Zero(), qm, vm);
  EXPECT_EQ(qm(0), 7.0);
}

TEST(Sensing, CountsPathReportsTheFirstBadJointAndKeepsTheEstimator) {
  drive::AdcCalibration<float, 3> cal;
  for (auto& j : cal.joint) j = drive::linear_calibration<float>(-3.14159265f, 3.14159265f, 12, -2.0f, 2.0f);
  Sensing<float, 3> s(cal);
  ASSERT_TRUE(s.configure(1e-3f, SpeedMode::difference, 0.0f));
  VecN<float, 3> q, qd = VecN<float, 3>::Constant(5.0f);
  const std::uint16_t a[3] = {2048, 2048, 2048}, b[3] = {2050, 2047, 2048}, bad[3] = {2049, 0, 2048};
  EXPECT_EQ(s.from_counts(a, q, qd), -1);
  EXPECT_TRUE(qd.isZero(0.0f));  // no predecessor
  EXPECT_EQ(q(0), cal.joint[0].angle(2048));
  // A bad count: its joint reported, the speed not written, the estimator's previous sample kept.
  qd.setConstant(5.0f);
  EXPECT_EQ(s.from_counts(bad, q, qd), 1);
  EXPECT_TRUE((qd.array() == 5.0f).all());
  EXPECT_EQ(q(0), cal.joint[0].angle(2049));
  EXPECT_EQ(s.from_counts(b, q, qd), -1);
  for (int i = 0; i < 3; ++i)
    // float: the difference of the counts times gain / T (from_counts).
    EXPECT_EQ(qd(i), static_cast<float>(static_cast<int>(b[i]) - static_cast<int>(a[i])) * (cal.joint[i].gain_rad_per_count / 1e-3f)) << i;
  // Reset: the next sample has no predecessor again.
  s.reset();
  EXPECT_EQ(s.from_counts(a, q, qd), -1);
  EXPECT_TRUE(qd.isZero(0.0f));
}

TEST(Sensing, CountsPathInMeasuredModeFiltersTheGivenSpeed) {
  drive::AdcCalibration<double, 1> cal = converter<1>(-kPi, kPi, 12);
  Sensing<double, 1> s(cal);
  ASSERT_TRUE(s.configure(1e-3, SpeedMode::measured, 0.0));
  VecN<double, 1> q, qd = VecN<double, 1>::Constant(0.42);
  const std::uint16_t c[1] = {100};
  EXPECT_EQ(s.from_counts(c, q, qd), -1);
  EXPECT_EQ(qd(0), 0.42);
}

TEST(Sensing, RefusesBadConfiguration) {
  Sensing<float, 2> s;
  EXPECT_FALSE(s.configure(0.0f, SpeedMode::difference, 0.0f));
  EXPECT_FALSE(s.configure(-1e-3f, SpeedMode::difference, 0.0f));
  EXPECT_FALSE(s.configure(1e-3f, SpeedMode::measured, -1.0f));
  EXPECT_FALSE(s.configure(1e-3f, SpeedMode::difference, std::nanf("")));
  EXPECT_TRUE(s.configure(2e-3f, SpeedMode::measured, 0.0f));
  EXPECT_EQ(s.period(), 2e-3f);
  EXPECT_EQ(s.mode(), SpeedMode::measured);
}

TEST(Sensing, EveryAngleModeGivesTheSameSpeedFromCountsAndFromAnglesAndFindsARampsSlope) {
  // The board's path (counts through the calibration) and the simulator's (angles rounded to the same
  // grid) run the same estimator on the same angles; on a ramp of whole counts every mode converges to
  // the slope (difference at once, Levant within two steps lambda_0 L T, alpha-beta exactly in the limit).
  const double T = 1e-3, step = 2 * kPi / 4095;
  const double slope = step / T;  // one count per sample
  for (SpeedMode m : {SpeedMode::difference, SpeedMode::levant, SpeedMode::alpha_beta}) {
    for (int order : {1, 2}) {
      if (order == 2 && m != SpeedMode::levant) continue;
      Sensing<double, 1>::EstimatorParams p;
      p.levant_order = order;
      p.levant_L(0) = 20.0;
      p.alpha(0) = 0.5;
      p.beta(0) = 0.2;
      Sensing<double, 1> board(converter<1>(-kPi, kPi, 12)), sim(converter<1>(-kPi, kPi, 12));
      ASSERT_TRUE(board.configure(T, m, 0.0, p));
      ASSERT_TRUE(sim.configure(T, m, 0.0, p));
      sim.set_angle_quantization(12);
      VecN<double, 1> qb, vb, qm, vm;
      for (int k = 0; k < 3000; ++k) {
        const std::uint16_t c = static_cast<std::uint16_t>(100 + k);
        ASSERT_EQ(board.from_counts(&c, qb, vb), -1);
        sim.from_angles(qb, VecN<double, 1>::Zero(), qm, vm);
        ASSERT_EQ(qm(0), qb(0));
        ASSERT_EQ(vm(0), vb(0)) << to_string(m) << " order " << order << " k " << k;
      }
      const double tol = m == SpeedMode::levant ? 2.0 * drive::kLevantLambda[0] * 20.0 * T : 1e-9 * slope;
      EXPECT_NEAR(vb(0), slope, tol) << to_string(m) << " order " << order;
    }
  }
}

}  // namespace
}  // namespace ismc::pipeline
