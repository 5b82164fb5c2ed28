// The structure of Model that the Newton-Euler pass (dynamics/rnea.hpp) and the joint rotations
// (kinematics/forward_kinematics.hpp) rely on, on random robots of both DH conventions with a base pose:
// - for i >= 1 the fixed rotation F_i.R is the DH twist Rx(alpha) with exact 1 and 0 entries, and
//   twist_cos / twist_sin are its cosine and sine;
// - base_acceleration() is F_0.R^T (-g);
// - the second moment J about each joint origin is tr(I_o)/2 1 - I_o = sum m r r^T: symmetric, positive
//   semi-definite, and I_o = tr(J) 1 - J;
// - the structured joint rotations equal F_i.R Rz(q_i + offset_i), and cos_q, sin_q are kept beside them,
//   in double and in float.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "ismc/kinematics/forward_kinematics.hpp"
#include "random_robot.hpp"

namespace ismc {
namespace {

template <typename S> void check_structure(const Model<S, 6>& m, double tol) {
  for (int i = 1; i < 6; ++i) {
    const Mat3<S>& F = m.fixed(i).R;
    EXPECT_EQ(F(0, 0), S(1)) << i;
    EXPECT_EQ(F(0, 1), S(0)) << i;
    EXPECT_EQ(F(0, 2), S(0)) << i;
    EXPECT_EQ(F(1, 0), S(0)) << i;
    EXPECT_EQ(F(2, 0), S(0)) << i;
    EXPECT_EQ(F(1, 2), -m.twist_sin(i)) << i;
    EXPECT_EQ(F(2, 2), m.twist_cos(i)) << i;
    EXPECT_EQ(m.twist_cos(i), F(1, 1));
    EXPECT_EQ(m.twist_sin(i), F(2, 1));
  }
  EXPECT_LT((m.base_acceleration() - m.fixed(0).R.transpose() * (-m.gravity())).cwiseAbs().maxCoeff(), tol);
  for (int i = 0; i < 6; ++i) {
    const BodyInertia<S>& b = m.body(i);
    const Mat3<S>& J = b.second_moment;
    EXPECT_LT((J - J.transpose()).cwiseAbs().maxCoeff(), tol) << i;
    EXPECT_LT((J.trace() * Mat3<S>::Identity() - J - b.inertia_origin).cwiseAbs().maxCoeff(),
              tol * (1 + b.inertia_origin.norm()))
        << i;
    const Eigen::SelfAdjointEigenSolver<Mat3<S>> es(J);
    EXPECT_GE(es.eigenvalues().minCoeff(), -tol * (1 + J.norm())) << i;
  }
}

TEST(ModelStructure, TwistsBaseAccelerationAndSecondMoments) {
  std::mt19937 rng(21);
  for (int r = 0; r < 20; ++r) {
    const DhConvention conv = r % 2 == 0 ? DhConvention::standard : DhConvention::modified;
    const RobotDescription d = test_support::random_robot(rng, 6, conv);
    check_structure(d.model<double, 6>(), 1e-12);
    check_structure(d.model<float, 6>(), 1e-5);
  }
}

template <typename S> void check_rotations(const Model<S, 6>& m, std::mt19937& rng, double tol) {
  Data<S, 6> data(m);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int trial = 0; trial < 20; ++trial) {
    VecN<S, 6> q;
    for (int i = 0; i < 6; ++i) q(i) = static_cast<S>(u(rng));
    detail::update_joint_rotations(m, data, q);
    for (int i = 0; i < 6; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double th = static_cast<double>(q(i)) + static_cast<double>(m.theta_offset()(i));
      EXPECT_NEAR(data.cos_q[k], std::cos(th), tol) << i;
      EXPECT_NEAR(data.sin_q[k], std::sin(th), tol) << i;
      const Mat3<S> ref = m.fixed(i).R * rot_z<S>(static_cast<S>(th));
      EXPECT_LT((data.R_rel[k] - ref).cwiseAbs().maxCoeff(), tol) << i;
    }
  }
}

TEST(ModelStructure, StructuredJointRotationsEqualTheGeneralProduct) {
  std::mt19937 rng(22);
  for (int r = 0; r < 10; ++r) {
    const DhConvention conv = r % 2 == 0 ? DhConvention::standard : DhConvention::modified;
    const RobotDescription d = test_support::random_robot(rng, 6, conv);
    check_rotations(d.model<double, 6>(), rng, 1e-14);
    check_rotations(d.model<float, 6>(), rng, 1e-6);
  }
}

}  // namespace
}  // namespace ismc
