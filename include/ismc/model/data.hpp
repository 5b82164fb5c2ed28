#pragma once
/// @file
/// Preallocated workspace and results of the algorithms for one Model (Pinocchio's model/data split).
/// Build it once; no algorithm allocates afterwards. Not shared between threads.

#include <array>

#include <Eigen/Cholesky>

#include "ismc/core/types.hpp"
#include "ismc/model/model.hpp"

namespace ismc {

template <typename S, int N> struct Data {
  explicit Data(const Model<S, N>& /*model*/) {}
  Data() = default;

  // Kinematics.
  std::array<Mat3<S>, N> R_rel{};       ///< rotation joint frame i-1 -> i at the current q
  std::array<S, N> cos_q{}, sin_q{};    ///< cos and sin of q_i + theta_offset_i (with R_rel)
  std::array<Pose<S>, N> joint_pose{};  ///< world pose of joint frame J_i (origin on axis i, z along it)
  std::array<Pose<S>, N> link_pose{};   ///< world pose of link frame i (DH frame i)
  Pose<S> tool_pose{};                  ///< world pose of the tool
  Mat6N<S, N> J = Mat6N<S, N>::Zero();  ///< geometric Jacobian in the world frame, linear rows over angular
  Vec6<S> jdot_qd = Vec6<S>::Zero();    ///< bias term Jdot(q, qd) qd, linear over angular

  // Recursive Newton-Euler workspace, in joint frames. rnea() leaves in f[i], n[i] (i >= 1) the force and
  // the moment about the joint-frame origin that body i needs (body 0's are not formed); mass_times
  // leaves its own.
  std::array<Vec3<S>, N> w{}, wd{}, vd{}, f{}, n{};

  // Dynamics results.
  VecN<S, N> tau = VecN<S, N>::Zero();  ///< rnea(): M qdd + c + g (+ armature qdd), minus the tool wrench
  MatN<S, N> M = MatN<S, N>::Zero();    ///< mass_matrix(): joint-space inertia, armature on the diagonal
  VecN<S, N> c = VecN<S, N>::Zero();    ///< coriolis(): c(q, qd) = C(q, qd) qd
  VecN<S, N> g = VecN<S, N>::Zero();    ///< gravity(): g(q)
  VecN<S, N> nle = VecN<S, N>::Zero();  ///< bias(): c + g
  VecN<S, N> qdd = VecN<S, N>::Zero();  ///< forward_dynamics()
  Eigen::LLT<MatN<S, N>> llt{};         ///< factor of M from forward_dynamics()

  // Composite-rigid-body workspace (about each joint-frame origin).
  std::array<S, N> crb_mass{};
  std::array<Vec3<S>, N> crb_h{};
  std::array<Mat3<S>, N> crb_I{};
};

using Data2d = Data<double, 2>;
using Data6d = Data<double, 6>;
using Data6f = Data<float, 6>;

}  // namespace ismc
