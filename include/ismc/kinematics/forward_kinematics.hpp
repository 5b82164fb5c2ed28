#pragma once
/// @file
/// Forward kinematics of the serial chain: world poses of every joint frame, every DH link frame and the
/// tool. Results in data.joint_pose, data.link_pose, data.tool_pose.

#include "ismc/core/fast_math.hpp"
#include "ismc/model/data.hpp"
#include "ismc/model/model.hpp"

namespace ismc {

namespace detail {
/// R_i = F_i.R * Rz(q_i + offset_i) for every joint: the only q-dependent part of the chain; also keeps
/// cos and sin of each angle (data.cos_q, data.sin_q; math::sincos, i.e. std:: in double). For i >= 1
/// F_i.R = Rx(alpha) (Model::twist_cos/twist_sin), so R_i = [c -s 0; ca s  ca c  -sa; sa s  sa c  ca]:
/// four products instead of the twelve of the general form that joint 0 (base pose) needs.
template <typename S, int N>
void update_joint_rotations(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q) noexcept {
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const math::SinCos<S> t = math::sincos(S(q(i) + model.theta_offset()(i)));
    const S c = t.cos, s = t.sin;
    data.cos_q[k] = c;
    data.sin_q[k] = s;
    Mat3<S>& R = data.R_rel[k];
    if (i == 0) {
      const Mat3<S>& F = model.fixed(i).R;
      R.col(0) = c * F.col(0) + s * F.col(1);
      R.col(1) = c * F.col(1) - s * F.col(0);
      R.col(2) = F.col(2);
    } else {
      const S ca = model.twist_cos(i), sa = model.twist_sin(i);
      R << c, -s, S(0), ca * s, ca * c, -sa, sa * s, sa * c, ca;
    }
  }
}
}  // namespace detail

/// Forward kinematics; returns the tool pose (a reference into data).
template <typename S, int N>
const Pose<S>& forward_kinematics(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q) noexcept {
  detail::update_joint_rotations(model, data, q);
  Pose<S> T = Pose<S>::identity();
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    T = Pose<S>{T.R * data.R_rel[k], T.R * model.fixed(i).p + T.p};
    data.joint_pose[k] = T;
    data.link_pose[k] = T * model.to_link(i);
  }
  data.tool_pose = data.joint_pose[static_cast<std::size_t>(N - 1)] * model.tool_in_joint();
  return data.tool_pose;
}

}  // namespace ismc

// On the host, the double kernels of 1 to 7 joints are compiled once, in the library
// (src/dynamics/kernels_<N>.cpp), not in every file that calls them (build time, docs/PERFORMANCE.md).
#if defined(ISMC_EXTERN_TEMPLATES)
namespace ismc {
#define ISMC_EXTERN_FORWARD_KINEMATICS(N) \
  extern template void detail::update_joint_rotations<double, N>(const Model<double, N>&, Data<double, N>&,  \
                                                                 const VecN<double, N>&) noexcept;         \
  extern template const Pose<double>& forward_kinematics<double, N>(const Model<double, N>&, Data<double, N>&, \
                                                                    const VecN<double, N>&) noexcept;
ISMC_EXTERN_FORWARD_KINEMATICS(1)
ISMC_EXTERN_FORWARD_KINEMATICS(2)
ISMC_EXTERN_FORWARD_KINEMATICS(3)
ISMC_EXTERN_FORWARD_KINEMATICS(4)
ISMC_EXTERN_FORWARD_KINEMATICS(5)
ISMC_EXTERN_FORWARD_KINEMATICS(6)
ISMC_EXTERN_FORWARD_KINEMATICS(7)
#undef ISMC_EXTERN_FORWARD_KINEMATICS
}  // namespace ismc
#endif
