// Every controller instantiated as the firmware will use it, Scalar = float and N = 6 on the 6R arm, against
// the double instantiation fed the same (float-representable) input. The difference comes from float
// arithmetic alone: one Newton-Euler pass, the inertia pass and the law are a few hundred operations on
// numbers of magnitude at most |tau| + |tau_eq| + |tau_corr|; rounding errors of eps_float = 6e-8 each that
// add up like a random walk give about sqrt(300) eps ~ 1e-6 of that scale; 4e-6 is allowed. The laws with
// memory (super-twisting's integral, adaptive SMC's gain) carry their state from sample to sample, each state
// update one more rounding of that size.
// That is the float Newton-Euler pass (set_fixed_point(false)). The board's pass is the fixed-point one of
// dynamics/rnea_fixed.hpp (inside its envelope, which every trial here is), whose rounding is absolute, not
// relative (Q15 moments, Q16 accelerations): a second controller with it on is held to the pass's stated bound,
// 2e-3 N m + 1e-6 |tau|, on top of the float allowance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "control_test_support.hpp"

namespace ismc {
namespace {

template <typename CF> struct FloatPair;
template <template <typename, int> class C> struct FloatPair<C<float, 6>> {
  using F = C<float, 6>;
  using D = C<double, 6>;
};

template <typename CF> class FloatController : public ::testing::Test {};
using FloatControllers = ::testing::Types<PdGravity<float, 6>, ComputedTorque<float, 6>, Smc<float, 6>,
                                          BoundaryLayerSmc<float, 6>, Ismc<float, 6>, SuperTwisting<float, 6>,
                                          AdaptiveSmc<float, 6>>;
TYPED_TEST_SUITE(FloatController, FloatControllers);

/// The same parameters in double (every table value converted exactly from float).
template <typename PF, typename PD> PD to_double(const PF& pf) {
  PD pd;
  for (std::size_t k = 0; k < param_count<PF>(); ++k)
    pd.*(param_table<PD>[k].member) = (pf.*(param_table<PF>[k].member)).template cast<double>();
  return pd;
}

TYPED_TEST(FloatController, MatchesDoubleWithinFloatRounding) {
  using F = TypeParam;
  using D = typename FloatPair<F>::D;
  static_assert(JointController<F>);
  static_assert(std::is_same_v<typename F::Scalar, float> && F::dof == 6);
  const Model<double, 6> md = test::description("iust6r").model<double, 6>();
  const Model<float, 6> mf = md.template cast<float>();
  typename F::Params pf;
  if constexpr (requires { pf.beta; pf.eps; }) {
    // Table 6 of the paper (6R tracking).
    pf.lambda.setConstant(10.0f);
    pf.f_b << 100, 100, 100, 100, 150, 150;
    pf.alpha.setConstant(2.0f);
    pf.beta.setConstant(10.0f);
    pf.gamma.setConstant(0.01f);
  }
  const typename D::Params pd = to_double<typename F::Params, typename D::Params>(pf);
  F cf(mf, pf), cx(mf, pf);
  cf.set_fixed_point(false);
  // The double controller gets a model built from the float numbers, so that only arithmetic differs.
  const Model<double, 6> mfd = mf.template cast<double>();
  D cd(mfd, pd);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  double worst = 0.0, worst_fixed = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const float err = trial < 100 ? 0.02f : 1.0f;
    ControlInput<float, 6> in;
    for (int i = 0; i < 6; ++i) {
      in.q_des(i) = 1.5f * u(rng);
      in.qd_des(i) = u(rng);
      in.qdd_des(i) = 2.0f * u(rng);
      in.q(i) = in.q_des(i) + err * u(rng);
      in.qd(i) = in.qd_des(i) + err * u(rng);
    }
    ControlInput<double, 6> ind;
    ind.q = in.q.cast<double>();
    ind.qd = in.qd.cast<double>();
    ind.q_des = in.q_des.cast<double>();
    ind.qd_des = in.qd_des.cast<double>();
    ind.qdd_des = in.qdd_des.cast<double>();
    ind.dt = static_cast<double>(in.dt);
    ControlOutput<float, 6> of;
    ControlOutput<double, 6> od;
    ControlOutput<float, 6> ox;
    ASSERT_EQ(cf.update(in, of), Status::ok);
    ASSERT_EQ(cx.update(in, ox), Status::ok);
    ASSERT_EQ(cd.update(ind, od), Status::ok);
    // sgn(s) is discontinuous: skip samples where float and double could disagree on the sign of s (for
    // adaptive SMC also on the sign of |s| - eps). A law with memory would carry such a sample's difference
    // on: both restart from their initial state instead.
    if constexpr (std::is_same_v<F, Smc<float, 6>> || std::is_same_v<F, SuperTwisting<float, 6>> ||
                  std::is_same_v<F, AdaptiveSmc<float, 6>>) {
      bool near = (od.s.cwiseAbs().array() < 1e-4).any();
      if constexpr (std::is_same_v<F, AdaptiveSmc<float, 6>>)
        near = near || ((od.s.cwiseAbs() - pd.eps).cwiseAbs().array() < 1e-4).any();
      if (near) {
        cf.reset();
        cx.reset();
        cd.reset();
        continue;
      }
    }
    const double scale = 1.0 + od.tau.cwiseAbs().maxCoeff() + od.tau_corr.cwiseAbs().maxCoeff() +
                         od.tau_eq.cwiseAbs().maxCoeff();
    const double d = std::max({(of.tau.cast<double>() - od.tau).cwiseAbs().maxCoeff(),
                               (of.tau_corr.cast<double>() - od.tau_corr).cwiseAbs().maxCoeff(),
                               (of.tau_eq.cast<double>() - od.tau_eq).cwiseAbs().maxCoeff()}) / scale;
    worst = std::max(worst, d);
    EXPECT_LT(d, 4e-6) << "trial " << trial;
    const double dx = (ox.tau.cast<double>() - od.tau).cwiseAbs().maxCoeff();
    EXPECT_LT(dx, 2e-3 + 1e-6 * od.tau.cwiseAbs().maxCoeff() + 4e-6 * scale) << "trial " << trial << ", fixed point";
    worst_fixed = std::max(worst_fixed, dx);
    EXPECT_LT((of.s.cast<double>() - od.s).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + od.s.cwiseAbs().maxCoeff()));
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  this->RecordProperty("worst_relative_difference", buf);
  std::snprintf(buf, sizeof buf, "%.3g", worst_fixed);
  this->RecordProperty("worst_fixed_point_difference_Nm", buf);
}

TYPED_TEST(FloatController, NonFiniteInputIsRefusedInFloat) {
  const Model<float, 6> mf = test::description("iust6r").model<float, 6>();
  TypeParam c(mf, typename TypeParam::Params{});
  ControlInput<float, 6> in;
  in.qd(3) = std::numeric_limits<float>::infinity();
  ControlOutput<float, 6> out;
  EXPECT_EQ(c.update(in, out), Status::non_finite_input);
  EXPECT_TRUE(out.tau.isZero(0.0f));
  // Huge but finite errors stay finite in float too.
  in.qd.setConstant(1e6f);
  in.q.setConstant(1e6f);
  EXPECT_EQ(c.update(in, out), Status::ok);
  EXPECT_TRUE(out.tau.allFinite());
}

}  // namespace
}  // namespace ismc
