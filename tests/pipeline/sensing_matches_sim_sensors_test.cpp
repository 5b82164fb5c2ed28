// Sensing<double, N>::from_angles replaces the simulator's own sensor chain (sim/sensors.hpp, Sensors):
// every combination of its options (quantisation, measured or difference speed, low-pass, delay) gives the
// same numbers bit for bit on a random trajectory, so the simulator's results do not change when it
// switches. This file goes when sim/sensors.hpp does; sensing_test.cpp keeps the closed-form checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ismc/pipeline/sample_pipeline.hpp"
#include "ismc/sim/sensors.hpp"

namespace ismc::pipeline {
namespace {

template <int N> Sensing<double, N> sensing_for(const SensorOptions<double, N>& o, double T) {
  drive::AdcCalibration<double, N> cal;
  for (int i = 0; i < N; ++i)
    cal.joint[i] = drive::linear_calibration<double>(o.range_min(i), o.range_max(i), o.adc_bits, o.range_min(i),
                                                     o.range_max(i));
  Sensing<double, N> s(cal);
  EXPECT_TRUE(s.configure(T, o.velocity_from_difference ? SpeedMode::difference : SpeedMode::measured,
                          o.lowpass_cutoff_hz));
  s.set_angle_quantization(o.quantize ? o.adc_bits : 0);
  s.set_delay(o.delay_one_sample);
  return s;
}

TEST(SensingMatchesSimSensors, EveryOptionBitForBit) {
  const double T = 1e-3;
  int combinations = 0;
  for (bool quantize : {false, true})
    for (int bits : {12, 20})
      for (bool diff : {false, true})
        for (double fc : {0.0, 25.0, 200.0})
          for (bool delay : {false, true}) {
            if (!quantize && bits != 12) continue;
            SensorOptions<double, 3> o;
            o.quantize = quantize;
            o.adc_bits = bits;
            o.range_min << -3.14159265358979, -2.0, -1.5;
            o.range_max << 3.14159265358979, 2.5, 1.5;
            o.velocity_from_difference = diff;
            o.lowpass_cutoff_hz = fc;
            o.delay_one_sample = delay;
            Sensors<double, 3> sim(o);
            Sensing<double, 3> s = sensing_for<3>(o, T);
            std::mt19937 rng(11);
            std::normal_distribution<double> n(0.0, 0.01);
            VecN<double, 3> q = VecN<double, 3>::Zero(), qd = VecN<double, 3>::Zero();
            VecN<double, 3> qa, va, qb, vb;
            for (int k = 0; k < 400; ++k) {
              for (int i = 0; i < 3; ++i) {
                qd(i) = 3.0 * n(rng);
                q(i) += qd(i) * T;
              }
              if (k == 200) q(1) = 9.0;  // beyond the range: the converter saturates
              if (k == 250) {            // a restart
                sim.reset();
                s.reset();
              }
              sim.measure(q, qd, T, qa, va);
              s.from_angles(q, qd, qb, vb);
              for (int i = 0; i < 3; ++i) {
                ASSERT_EQ(qb(i), qa(i)) << "k " << k << " joint " << i;
                ASSERT_EQ(vb(i), va(i)) << "k " << k << " joint " << i;
              }
            }
            ++combinations;
          }
  EXPECT_EQ(combinations, 36);
}

}  // namespace
}  // namespace ismc::pipeline
