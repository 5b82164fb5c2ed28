// ADC count to angle: a linear calibration reproduces the converter model written out here (angle =
// range_min + round((q - range_min) / step) * step, clamped to the converter's counts; the simulator's ADC
// model), the valid window is exactly the counts whose angle is inside the requested range, an out-of-window
// count is reported with its joint, and default_calibration() is the linear converter with the joint limits
// widened by kAdcMarginRad, widened in the model's own scalar.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "ismc/drive/adc.hpp"
#include "ismc/model/builtin.hpp"

namespace ismc::drive {
namespace {

/// The converter model: nearest count of a 12-bit grid over [lo, hi], saturating at the ends, back to radians.
double converter_model(double lo, double hi, double q) {
  const double step = (hi - lo) / 4095.0;
  double count = std::round((q - lo) / step);
  count = count < 0.0 ? 0.0 : (count > 4095.0 ? 4095.0 : count);
  return lo + count * step;
}

TEST(Adc, MatchesTheSimulatorsConverter) {
  const JointCalibration<double> c = linear_calibration<double>(-2.6, 2.6, 12, -10.0, 10.0);
  EXPECT_EQ(c.count_min, 0);
  EXPECT_EQ(c.count_max, 4095);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-3.0, 3.0);  // also beyond the ends: both saturate
  for (int k = 0; k < 20000; ++k) {
    const double q = u(rng);
    const std::uint16_t n = angle_to_count(c, q, 4095);
    ASSERT_NEAR(c.angle(n), converter_model(-2.6, 2.6, q), 1e-12) << "q = " << q;
  }
}

TEST(Adc, ValidWindowIsTheCountsInsideTheRange) {
  for (double gain_sign : {1.0, -1.0}) {
    const double lo = -1.2, hi = 0.7;
    const JointCalibration<double> c =
        gain_sign > 0 ? linear_calibration<double>(-M_PI, M_PI, 12, lo, hi) : linear_calibration<double>(M_PI, -M_PI, 12, lo, hi);
    ASSERT_EQ(c.check(), Status::ok);
    for (int n = 0; n <= 4095; ++n) {
      const double a = c.angle(static_cast<std::uint16_t>(n));
      const bool inside = a >= lo - 1e-12 && a <= hi + 1e-12;
      ASSERT_EQ(c.valid(static_cast<std::uint16_t>(n)), inside) << "count " << n << " angle " << a;
    }
  }
}

TEST(Adc, OutOfWindowCountNamesItsJoint) {
  AdcCalibration<float, 3> cal;
  for (auto& j : cal.joint) j = linear_calibration<float>(-3.14159265f, 3.14159265f, 12, -2.0f, 2.0f);
  const std::uint16_t mid = 2048, bad_low = 0, bad_high = 4095;
  VecN<float, 3> q;
  const std::uint16_t ok[3] = {mid, mid, mid};
  EXPECT_EQ(cal.to_angles(ok, q), -1);
  EXPECT_NEAR(q(1), -3.14159265f + 2048 * (6.2831853f / 4095), 1e-6f);
  const std::uint16_t b1[3] = {mid, bad_low, mid};
  EXPECT_EQ(cal.to_angles(b1, q), 1);
  const std::uint16_t b2[3] = {mid, mid, bad_high};
  EXPECT_EQ(cal.to_angles(b2, q), 2);
}

TEST(Adc, CheckRefusesUnusableCalibrations) {
  JointCalibration<float> c = linear_calibration<float>(-1.0f, 1.0f, 12, -1.0f, 1.0f);
  EXPECT_EQ(c.check(), Status::ok);
  c.gain_rad_per_count = 0.0f;
  EXPECT_EQ(c.check(), Status::invalid_parameter);
  c.gain_rad_per_count = std::nanf("");
  EXPECT_EQ(c.check(), Status::non_finite_input);
  c = linear_calibration<float>(-1.0f, 1.0f, 12, -1.0f, 1.0f);
  c.count_min = 10;
  c.count_max = 9;
  EXPECT_EQ(c.check(), Status::invalid_parameter);
  AdcCalibration<float, 2> cal;
  cal.joint[0] = linear_calibration<float>(-1.0f, 1.0f, 12, -1.0f, 1.0f);
  cal.joint[1] = c;
  Status why = Status::ok;
  EXPECT_EQ(cal.check(&why), 1);
  EXPECT_EQ(why, Status::invalid_parameter);
}

TEST(Adc, DefaultCalibrationIsTheLinearConverterWithTheMargin) {
  EXPECT_NEAR(kAdcMarginRad, 5.0 * 3.14159265358979323846 / 180.0, 1e-12);  // 5 degrees, 10 digits
  const Model<double, 6> md = builtin_model("iust6r")->model<double, 6>();
  const Model<float, 6> mf = md.cast<float>();
  constexpr float pi = 3.14159265358979323846f;
  const VecN<float, 6> lo = VecN<float, 6>::Constant(-pi), hi = VecN<float, 6>::Constant(pi);
  // The firmware's form (a float model: the limits widened in float) and a PIL host's (a double model:
  // widened in double, then rounded), each against the calibration written out with the margin.
  const AdcCalibration<float, 6> f = default_calibration<float, 6>(mf, lo, hi, 12);
  const AdcCalibration<float, 6> h = default_calibration<float, 6>(md, lo, hi, 12);
  for (int i = 0; i < 6; ++i) {
    const JointCalibration<float> ef = linear_calibration<float>(-pi, pi, 12, mf.link(i).q_min - 0.0872664626f,
                                                                 mf.link(i).q_max + 0.0872664626f);
    const JointCalibration<float> eh = linear_calibration<float>(
        -pi, pi, 12, static_cast<float>(md.link(i).q_min - 0.0872664626), static_cast<float>(md.link(i).q_max + 0.0872664626));
    for (const auto& [got, want] : {std::pair{f.joint[i], ef}, std::pair{h.joint[i], eh}}) {
      EXPECT_EQ(got.offset_rad, want.offset_rad) << i;
      EXPECT_EQ(got.gain_rad_per_count, want.gain_rad_per_count) << i;
      EXPECT_EQ(got.count_min, want.count_min) << i;
      EXPECT_EQ(got.count_max, want.count_max) << i;
    }
    // Both limits read as valid angles; the converter's ends (a broken wire, a short) do not.
    EXPECT_TRUE(f.joint[i].valid(angle_to_count(f.joint[i], mf.link(i).q_min, 4095))) << i;
    EXPECT_TRUE(f.joint[i].valid(angle_to_count(f.joint[i], mf.link(i).q_max, 4095))) << i;
    EXPECT_FALSE(f.joint[i].valid(0)) << i;
    EXPECT_FALSE(f.joint[i].valid(4095)) << i;
  }
  EXPECT_EQ(f.check(), -1);
}

TEST(Adc, WideConvertersKeepTheirStepAndClampTheWindow) {
  // 20 bits: the step is that of 2^20 - 1 counts; the 16-bit window saturates at 65535.
  const JointCalibration<double> c = linear_calibration<double>(-1.0, 1.0, 20, -1.0, 1.0);
  EXPECT_EQ(c.gain_rad_per_count, 2.0 / 1048575.0);
  EXPECT_EQ(c.count_min, 0);
  EXPECT_EQ(c.count_max, 65535);
  // 12 bits unchanged: the step of 4095 counts.
  EXPECT_EQ(linear_calibration<double>(-1.0, 1.0, 12, -1.0, 1.0).gain_rad_per_count, 2.0 / 4095.0);
}

}  // namespace
}  // namespace ismc::drive
