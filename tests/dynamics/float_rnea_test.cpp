// The float form of the Newton-Euler pass (plane rotations, the moment through the second moment J; see
// dynamics/rnea.hpp) against the double form, which kdl_reference_test.cpp checks against KDL: random
// robots of both DH conventions with 1, 2, 6 and 7 joints, base pose, tool and payload, at random states,
// with and without gravity and with a tool wrench. The double model is built from the float model's numbers
// so that only the arithmetic differs.
//
// Tolerance, relative to 1 + the largest |tau|: each joint angle q + theta_offset is rounded to float
// (|theta| < 2 pi + pi, so by up to 4.8e-7 rad), which moves the torques by about that fraction of their
// size per joint, up to 7 x 4.8e-7 = 3.4e-6 over a 7-joint chain; the arithmetic itself (eps_f = 6e-8 in
// about 150 operations per joint, adding up like a random walk) adds ~2e-6. 1e-5 is allowed; the worst
// case found (printed) is 4.4e-6; a sign or index error in either form is of order 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "random_robot.hpp"

namespace ismc {
namespace {

template <int N> double worst_difference(const RobotDescription& desc, std::uint32_t seed) {
  const Model<float, N> mf = desc.model<float, N>();
  const Model<double, N> md = mf.template cast<double>();
  Data<float, N> df(mf);
  Data<double, N> dd(md);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uq(-3.2f, 3.2f), uqd(-3.0f, 3.0f), uqdd(-10.0f, 10.0f), uw(-20.0f, 20.0f);
  double worst = 0.0;
  for (int s = 0; s < 100; ++s) {
    VecN<float, N> q, qd, qdd;
    for (int i = 0; i < N; ++i) {
      q(i) = uq(rng);
      qd(i) = uqd(rng);
      qdd(i) = uqdd(rng);
    }
    Vec6<float> w;
    for (int i = 0; i < 6; ++i) w(i) = uw(rng);
    const auto check = [&](const VecN<float, N>& tf, const VecN<double, N>& td, const char* what) {
      const double d = (tf.template cast<double>() - td).cwiseAbs().maxCoeff() / (1.0 + td.cwiseAbs().maxCoeff());
      EXPECT_LT(d, 1e-5) << what << " state " << s;
      worst = std::max(worst, d);
    };
    const VecN<double, N> qD = q.template cast<double>(), qdD = qd.template cast<double>(),
                          qddD = qdd.template cast<double>();
    check(rnea(mf, df, q, qd, qdd), rnea(md, dd, qD, qdD, qddD), "rnea");
    check(coriolis(mf, df, q, qd), coriolis(md, dd, qD, qdD), "c (no gravity)");
    check(gravity(mf, df, q), gravity(md, dd, qD), "g");
    check(rnea(mf, df, q, qd, qdd, w), rnea(md, dd, qD, qdD, qddD, Vec6<double>(w.cast<double>())), "rnea + wrench");
  }
  return worst;
}

TEST(FloatRnea, MatchesTheDoubleFormWithinFloatRounding) {
  std::mt19937 rng(31);
  double worst = 0.0;
  std::uint32_t seed = 500;
  for (DhConvention conv : {DhConvention::standard, DhConvention::modified})
    for (int r = 0; r < 4; ++r) {
      worst = std::max(worst, worst_difference<1>(test_support::random_robot(rng, 1, conv), seed++));
      worst = std::max(worst, worst_difference<2>(test_support::random_robot(rng, 2, conv), seed++));
      worst = std::max(worst, worst_difference<6>(test_support::random_robot(rng, 6, conv), seed++));
      worst = std::max(worst, worst_difference<7>(test_support::random_robot(rng, 7, conv), seed++));
    }
  std::printf("worst |tau_float - tau_double| / (1 + max |tau|): %.3g\n", worst);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  RecordProperty("worst_relative_difference", buf);
}

}  // namespace
}  // namespace ismc
