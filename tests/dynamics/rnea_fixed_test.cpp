// The fixed-point Newton-Euler pass of the board (dynamics/rnea_fixed.hpp) against the double pass on the double
// model: the stated bound |tau_fixed - tau_double|_i <= 2e-3 N m + 1e-6 |tau_double|_inf over random states of
// the whole envelope (|qd_i| < 8 rad/s, |qdd_i| < 1024 rad/s^2, any angle) and of the controllers' usual range,
// for the IUST 6R and the two-link arm of Table 2 (and random 6-joint robots, which are refused when they do not fit); the envelope and
// the model check refuse (nothing written, the caller runs the float pass) what the formats were not proven for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "ismc/dynamics/rnea.hpp"
#include "ismc/dynamics/rnea_fixed.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/model/iust6r_table.hpp"
#include "random_robot.hpp"

namespace ismc {
namespace {

constexpr double kAbsBound = 2e-3, kRelBound = 1e-6;

/// The worst |tau_fixed - tau_double| / (2e-3 + 1e-6 |tau|_inf) over `states` random states, with speeds and
/// accelerations up to `scale` of the envelope; 1 is the bound.
template <int N> double worst_ratio(const Model<float, N>& mf, const Model<double, N>& md, double scale, int states,
                                    std::uint32_t seed) {
  const RneaFixed<N> fx(mf);
  EXPECT_TRUE(fx.ok());
  Data<double, N> dd(md);
  std::mt19937 rng(seed);
  const float qd_max = static_cast<float>(scale) * RneaFixed<N>::kSpeedEnvelope * 0.9999f;
  const float qdd_max = static_cast<float>(scale) * RneaFixed<N>::kAccEnvelope * 0.9999f;
  std::uniform_real_distribution<float> uq(-3.2f, 3.2f), uqd(-qd_max, qd_max), uqdd(-qdd_max, qdd_max);
  double worst = 0.0;
  for (int k = 0; k < states; ++k) {
    VecN<float, N> q, qd, qdd, tau;
    for (int i = 0; i < N; ++i) {
      q(i) = uq(rng);
      qd(i) = uqd(rng);
      qdd(i) = uqdd(rng);
    }
    EXPECT_TRUE(fx.compute(q, qd, qdd, tau)) << "state " << k;
    const VecN<double, N> td = rnea(md, dd, VecN<double, N>(q.template cast<double>()),
                                    VecN<double, N>(qd.template cast<double>()), VecN<double, N>(qdd.template cast<double>()));
    const double tol = kAbsBound + kRelBound * td.cwiseAbs().maxCoeff();
    const double r = (tau.template cast<double>() - td).cwiseAbs().maxCoeff() / tol;
    EXPECT_LE(r, 1.0) << "state " << k << " |tau| " << td.cwiseAbs().maxCoeff();
    worst = std::max(worst, r);
  }
  return worst;
}

TEST(RneaFixed, Iust6rWithinTheStatedBoundOverTheEnvelope) {
  const Model<float, 6> mf(iust6r::params<float>());
  const Model<double, 6> md(iust6r::params<double>());
  const RneaFixed<6> fx(mf);
  ASSERT_TRUE(fx.ok());
  std::printf("IUST 6R bounds over the envelope: |w| %.3g rad/s, accelerations %.3g, |F| %.3g N, |N| %.3g N m\n",
              double(fx.bounds().speed), double(fx.bounds().acc), double(fx.bounds().force), double(fx.bounds().moment));
  const double whole = worst_ratio<6>(mf, md, 1.0, 3000, 7);
  const double usual = worst_ratio<6>(mf, md, 0.05, 3000, 8);  // |qd| < 0.4 rad/s, |qdd| < 51 rad/s^2
  std::printf("worst error / stated bound: %.3g (whole envelope), %.3g (usual range)\n", whole, usual);
}

TEST(RneaFixed, TwoLinkAndRandomRobotsWithinTheStatedBound) {
  const RobotDescription two = *builtin_model("two_link");
  const Model<float, 2> mf2 = two.model<float, 2>();
  EXPECT_LE(worst_ratio<2>(mf2, mf2.cast<double>(), 1.0, 2000, 3), 1.0);
  std::mt19937 rng(11);
  int fitted = 0;
  for (int r = 0; r < 40; ++r) {
    const RobotDescription desc = test_support::random_robot(rng, 6, r % 2 == 0 ? DhConvention::standard : DhConvention::modified);
    const Model<float, 6> mf = desc.model<float, 6>();
    if (!RneaFixed<6>(mf).ok()) {  // refused (their forces over the envelope exceed Q15): the float pass runs
      VecN<float, 6> tau = VecN<float, 6>::Constant(7.0f);
      EXPECT_FALSE(RneaFixed<6>(mf).compute(VecN<float, 6>::Zero(), VecN<float, 6>::Zero(), VecN<float, 6>::Zero(), tau));
      EXPECT_TRUE((tau == VecN<float, 6>::Constant(7.0f)));
      continue;
    }
    ++fitted;
    EXPECT_LE(worst_ratio<6>(mf, mf.cast<double>(), 1.0, 200, 100 + static_cast<std::uint32_t>(r)), 1.0) << "robot " << r;
  }
  std::printf("%d of 40 random robots fit the formats\n", fitted);
}

TEST(RneaFixed, RefusesWhatItWasNotProvenFor) {
  const Model<float, 6> mf(iust6r::params<float>());
  const RneaFixed<6> fx(mf);
  ASSERT_TRUE(fx.ok());
  const VecN<float, 6> zero = VecN<float, 6>::Zero();
  const VecN<float, 6> sentinel = VecN<float, 6>::Constant(123.0f);
  const auto refused = [&](VecN<float, 6> q, VecN<float, 6> qd, VecN<float, 6> qdd) {
    VecN<float, 6> tau = sentinel;
    const bool ran = fx.compute(q, qd, qdd, tau);
    return !ran && tau == sentinel;
  };
  VecN<float, 6> v = zero;
  v(3) = 8.0f;  // at the speed envelope
  EXPECT_TRUE(refused(zero, v, zero));
  v(3) = -1024.0f;  // at the acceleration envelope
  EXPECT_TRUE(refused(zero, zero, v));
  v(3) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(refused(zero, v, zero));
  EXPECT_TRUE(refused(v, zero, zero));
  v(3) = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(refused(v, zero, zero));
  // Inside: it runs, and gives the gravity torque.
  VecN<float, 6> tau = sentinel;
  EXPECT_TRUE(fx.compute(zero, zero, zero, tau));
  // A model beyond the formats: a 40 kg link (masses in Q24 stop at 32 kg).
  ModelParams<float, 6> heavy = iust6r::params<float>();
  heavy.links[1].mass = 40.0f;
  EXPECT_FALSE(RneaFixed<6>(Model<float, 6>(heavy)).ok());
  tau = sentinel;
  EXPECT_FALSE(RneaFixed<6>(Model<float, 6>(heavy)).compute(zero, zero, zero, tau));
  EXPECT_EQ(tau, sentinel);
}

}  // namespace
}  // namespace ismc
