#pragma once
/// @file
/// Geometric Jacobian of the tool in the world frame (rows: linear velocity of the tool point over angular
/// velocity) and the bias term Jdot(q, qd) qd. Results in data.J and data.jdot_qd.

#include "ismc/kinematics/forward_kinematics.hpp"

namespace ismc {

/// Fills data.J for the current q (runs forward kinematics first); returns data.J.
template <typename S, int N>
const Mat6N<S, N>& jacobian(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q) noexcept {
  forward_kinematics(model, data, q);
  const Vec3<S>& pt = data.tool_pose.p;
  for (int i = 0; i < N; ++i) {
    const Pose<S>& Ji = data.joint_pose[static_cast<std::size_t>(i)];
    const Vec3<S> z = Ji.R.col(2);
    data.J.template block<3, 1>(0, i) = z.cross(pt - Ji.p);
    data.J.template block<3, 1>(3, i) = z;
  }
  return data.J;
}

/// Jdot(q, qd) qd: the tool's classical linear acceleration and angular acceleration at qdd = 0, in the
/// world frame. Runs forward kinematics (data.joint_pose) and a velocity recursion.
template <typename S, int N>
const Vec6<S>& jacobian_dot_times_qdot(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q,
                                       const VecN<S, N>& qd) noexcept {
  forward_kinematics(model, data, q);
  const Vec3<S> z(S(0), S(0), S(1));
  Vec3<S> w = Vec3<S>::Zero(), wd = Vec3<S>::Zero(), vd = Vec3<S>::Zero();
  for (int i = 0; i < N; ++i) {
    const Mat3<S>& R = data.R_rel[static_cast<std::size_t>(i)];
    const Vec3<S>& p = model.fixed(i).p;
    const Vec3<S> wp = R.transpose() * w;
    vd = R.transpose() * (wd.cross(p) + w.cross(w.cross(p)) + vd);
    wd = R.transpose() * wd + wp.cross(z * qd(i));
    w = wp + z * qd(i);
  }
  const Vec3<S>& r = model.tool_in_joint().p;
  const Vec3<S> a_tool = vd + wd.cross(r) + w.cross(w.cross(r));
  const Mat3<S>& Rw = data.joint_pose[static_cast<std::size_t>(N - 1)].R;
  data.jdot_qd.template head<3>() = Rw * a_tool;
  data.jdot_qd.template tail<3>() = Rw * wd;
  return data.jdot_qd;
}

}  // namespace ismc

// On the host, the double kernels of 1 to 7 joints are compiled once, in the library
// (src/dynamics/kernels_<N>.cpp), not in every file that calls them (build time, docs/PERFORMANCE.md).
#if defined(ISMC_EXTERN_TEMPLATES)
namespace ismc {
#define ISMC_EXTERN_JACOBIAN(N) \
  extern template const Mat6N<double, N>& jacobian<double, N>(const Model<double, N>&, Data<double, N>&,      \
                                                              const VecN<double, N>&) noexcept;
ISMC_EXTERN_JACOBIAN(1)
ISMC_EXTERN_JACOBIAN(2)
ISMC_EXTERN_JACOBIAN(3)
ISMC_EXTERN_JACOBIAN(4)
ISMC_EXTERN_JACOBIAN(5)
ISMC_EXTERN_JACOBIAN(6)
ISMC_EXTERN_JACOBIAN(7)
#undef ISMC_EXTERN_JACOBIAN
}  // namespace ismc
#endif
