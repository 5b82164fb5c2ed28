// The speed estimate (drive/velocity.hpp) against the simulator's sensor chain written out here (difference
// over the period, first-order low-pass with a = exp(-2 pi f T), the first sample seeding the filter), and
// against closed forms: a ramp's slope after one sample, the filter's step response 1 - a^k; measured mode
// passes its speed and filters it the same way.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ismc/drive/velocity.hpp"

namespace ismc::drive {
namespace {

/// The simulator's chain, one sample: difference over T (0 at the first sample), then the low-pass (the
/// first sample passes and seeds it).
template <int N> struct ChainModel {
  bool primed = false;
  VecN<double, N> prev = VecN<double, N>::Zero(), filt = VecN<double, N>::Zero();
  VecN<double, N> measure(const VecN<double, N>& q, double T, double fc) {
    VecN<double, N> v = primed ? VecN<double, N>((q - prev) / T) : VecN<double, N>::Zero();
    if (fc > 0) {
      const double a = std::exp(-2.0 * 3.14159265358979323846 * fc * T);
      v = primed ? VecN<double, N>(a * filt + (1.0 - a) * v) : v;
      filt = v;
    }
    prev = q;
    primed = true;
    return v;
  }
};

TEST(Velocity, MatchesTheSimulatorsSensorChain) {
  for (double fc : {0.0, 25.0, 200.0}) {
    const double T = 1e-3;
    ChainModel<3> sim;
    VelocityEstimator<double, 3> est;
    ASSERT_TRUE(est.configure(T, fc));
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 0.01);
    VecN<double, 3> q = VecN<double, 3>::Zero();
    for (int k = 0; k < 500; ++k) {
      for (int i = 0; i < 3; ++i) q(i) += n(rng);
      const VecN<double, 3> vm = sim.measure(q, T, fc);
      const VecN<double, 3>& v = est.update(q);
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(v(i), vm(i), 1e-9 * (1.0 + std::abs(vm(i)))) << "fc " << fc << " k " << k;
      // In double the estimator divides by T as the simulator does: the same bits.
      for (int i = 0; i < 3; ++i) ASSERT_EQ(v(i), vm(i)) << "fc " << fc << " k " << k;
    }
  }
}

TEST(Velocity, FloatMultipliesByTheReciprocalPeriod) {
  VelocityEstimator<float, 1> est;
  ASSERT_TRUE(est.configure(1e-3f, 0.0f));
  est.update(VecN<float, 1>(0.25f));
  const float v = est.update(VecN<float, 1>(0.2503f))(0);
  EXPECT_EQ(v, (0.2503f - 0.25f) * (1.0f / 1e-3f));
}

TEST(Velocity, MeasuredModePassesTheSpeedAndFiltersIt) {
  const double T = 1e-3, fc = 10.0;
  VelocityEstimator<double, 1> raw, filt;
  ASSERT_TRUE(raw.configure(T, 0.0, SpeedMode::measured));
  ASSERT_TRUE(filt.configure(T, fc, SpeedMode::measured));
  EXPECT_EQ(filt.mode(), SpeedMode::measured);
  const double a = std::exp(-2.0 * M_PI * fc * T);
  // The first sample passes unfiltered and seeds the filter; then a speed step 0 -> 1 gives 1 - a^k.
  EXPECT_EQ(raw.update(VecN<double, 1>(3.0), VecN<double, 1>(0.7))(0), 0.7);
  EXPECT_EQ(filt.update(VecN<double, 1>(3.0), VecN<double, 1>(0.0))(0), 0.0);
  for (int k = 1; k < 100; ++k) {
    ASSERT_EQ(raw.update(VecN<double, 1>(3.0), VecN<double, 1>(1.0 * k))(0), 1.0 * k);
    ASSERT_NEAR(filt.update(VecN<double, 1>(3.0), VecN<double, 1>(1.0))(0), 1.0 - std::pow(a, k), 1e-12) << k;
  }
}

TEST(Velocity, RampGivesItsSlopeAfterOneSample) {
  VelocityEstimator<double, 1> est;
  ASSERT_TRUE(est.configure(2e-3, 0.0));
  for (int k = 0; k < 10; ++k) {
    const double v = est.update(VecN<double, 1>(0.3 + 1.5 * 2e-3 * k))(0);
    if (k == 0)
      EXPECT_EQ(v, 0.0);
    else
      EXPECT_NEAR(v, 1.5, 1e-9);
  }
}

TEST(Velocity, FilterStepResponseIsOneMinusAToTheK) {
  // A speed step from 0 to 1 rad/s at sample 1 (ramp afterwards): the filtered estimate is 1 - a^k.
  const double T = 1e-3, fc = 10.0;
  VelocityEstimator<double, 1> est;
  ASSERT_TRUE(est.configure(T, fc));
  const double a = std::exp(-2.0 * M_PI * fc * T);
  EXPECT_NEAR(est.coefficient(), a, 1e-15);
  est.update(VecN<double, 1>(0.0));
  for (int k = 1; k < 200; ++k) {
    const double v = est.update(VecN<double, 1>(T * k))(0);
    ASSERT_NEAR(v, 1.0 - std::pow(a, k), 1e-9) << k;
  }
}

TEST(Velocity, RefusesBadConfiguration) {
  VelocityEstimator<float, 2> est;
  EXPECT_FALSE(est.configure(0.0f, 0.0f));
  EXPECT_FALSE(est.configure(-1e-3f, 0.0f));
  EXPECT_FALSE(est.configure(1e-3f, -1.0f));
  EXPECT_FALSE(est.configure(1e-3f, std::nanf("")));
  EXPECT_TRUE(est.configure(1e-3f, 0.0f));
}

TEST(Velocity, ResetForgetsThePreviousSample) {
  VelocityEstimator<double, 1> est;
  est.configure(1e-3, 0.0);
  est.update(VecN<double, 1>(0.0));
  est.update(VecN<double, 1>(1.0));
  est.reset();
  EXPECT_EQ(est.update(VecN<double, 1>(5.0))(0), 0.0);
}

}  // namespace
}  // namespace ismc::drive
