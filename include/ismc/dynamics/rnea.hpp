#pragma once
/// @file
/// Recursive Newton-Euler inverse dynamics (Luh, Walker and Paul 1980) in the joint frames of Model:
///   tau = M(q) qdd + c(q, qd) + g(q) - J(q)^T w_tool
/// which is eq. (3.1) of the paper solved for u, with the armature G^2 Jm qdd of each joint added and an
/// optional wrench w_tool = [force; moment about the tool point] that the environment applies to the tool,
/// in world coordinates. Friction is not included (a plant effect, see sim/). Result in data.tau.

#include <cstddef>
#include <type_traits>

#include "ismc/kinematics/forward_kinematics.hpp"

namespace ismc {

namespace detail {

/// v from joint frame i-1 into joint frame i: R_i^T v = Rz(theta)^T Rx(alpha)^T v (i >= 1), two plane
/// rotations (8 multiplications and 4 additions instead of 9 and 6).
template <typename S> Vec3<S> rotate_in(S c, S s, S ca, S sa, const Vec3<S>& v) noexcept {
  const S y = ca * v.y() + sa * v.z();
  return Vec3<S>(c * v.x() + s * y, c * y - s * v.x(), ca * v.z() - sa * v.y());
}
/// v from joint frame i into joint frame i-1: R_i v = Rx(alpha) Rz(theta) v (i >= 1).
template <typename S> Vec3<S> rotate_out(S c, S s, S ca, S sa, const Vec3<S>& v) noexcept {
  const S y = s * v.x() + c * v.y();
  return Vec3<S>(c * v.x() - s * v.y(), ca * y - sa * v.z(), sa * y + ca * v.z());
}

/// Which form of the Newton-Euler pass a scalar type gets (see rnea_impl): true for float.
template <typename S> inline constexpr bool kFewestOps = sizeof(S) <= 4;

/// The two passes; gravity_scale 1 includes g(q), 0 leaves it out. wrench may be null.
///
/// Forward, in joint frame i (every joint axis is z in its own frame):
///   w_i = R_i^T w_{i-1} + z qd_i,   wd_i = R_i^T wd_{i-1} + (R_i^T w_{i-1}) x z qd_i + z qdd_i,
///   vd_i = R_i^T a_{i-1},   Omega_i = [wd_i]x + [w_i]x^2,   a_i = vd_i + Omega_i p_{i+1}
/// (a_i: acceleration of joint i+1's origin, in frame i; a uniform gravity field is the base accelerating
/// upwards, a_{-1} = -g), and body i's force and moment about its joint origin (first moment h = m c,
/// second moment J, Model::body()):
///   f_i = m vd_i + Omega_i h,   n_i = h x vd_i + vec(Omega_i J - J Omega_i^T),
/// where vec() of the skew matrix Omega J - (Omega J)^T takes six entries of Omega J: this is
/// I_o wd + w x (I_o w) + h x vd with Omega shared by f, n and a.
/// Backward, about each joint origin: F_i = f_i + R_{i+1} F_{i+1},
///   N_i = n_i + R_{i+1} N_{i+1} + p_{i+1} x (R_{i+1} F_{i+1}),   tau_i = N_i . z + armature_i qdd_i.
/// Joint 0 starts from rest (w_{-1} = wd_{-1} = 0): w_0 and wd_0 lie along z and only N_0 . z is needed,
/// so its terms are written out.
///
/// Two equivalent forms of the rotations and of n_i, chosen by the scalar type (kFewestOps):
/// - float, for the soft-float Cortex-M3, where each operation is a library call of 30-150 instructions:
///   the fewest operations. R_i^T and R_i as two plane rotations (rotate_in, rotate_out: 12 operations
///   instead of 15) and n_i through the second moment J (45 instead of 54): about 150 operations per joint
///   instead of the 220 of the textbook form.
/// - double, for a pipelined FPU that vectorises: the 3x3 matrices of data.R_rel and
///   n_i = I_o wd_i + w_i x (I_o w_i) + h x vd_i, whose products start as soon as w_i and wd_i are known
///   instead of waiting for Omega_i (measured on the host: 172 ns per 6-joint pass against 223 ns with the
///   float form and 191 ns before; docs/PERFORMANCE.md).
/// Both are checked: double against KDL (tests/dynamics/kdl_reference_test.cpp), float against double
/// (tests/dynamics/float_rnea_test.cpp, tests/control/float_test.cpp and the QEMU self-test).
template <typename S, int N>
const VecN<S, N>& rnea_impl(const Model<S, N>& model, Data<S, N>& data, const std::type_identity_t<VecN<S, N>>& q,
                            const std::type_identity_t<VecN<S, N>>& qd,
                            const std::type_identity_t<VecN<S, N>>& qdd, std::type_identity_t<S> gravity_scale,
                            std::type_identity_t<const Vec6<S>*> wrench) noexcept {
  update_joint_rotations(model, data, q);
  // Joint 0: w = z qd_0, wd = z qdd_0, vd_0 = Rz^T (F_0^T (-g)).
  const Vec3<S> g0 = gravity_scale == S(1) ? model.base_acceleration() : Vec3<S>(gravity_scale * model.base_acceleration());
  const S c0 = data.cos_q[0], s0 = data.sin_q[0];
  Vec3<S> vd(c0 * g0.x() + s0 * g0.y(), c0 * g0.y() - s0 * g0.x(), g0.z());
  const BodyInertia<S>& b0 = model.body(0);
  // n_0 . z: (I_o wd_0).z + (w_0 x I_o w_0).z (= 0) + (h x vd_0).z.
  S n0z = b0.inertia_origin(2, 2) * qdd(0) + (b0.first_moment.x() * vd.y() - b0.first_moment.y() * vd.x());
  Vec3<S> w(S(0), S(0), qd(0)), wd(S(0), S(0), qdd(0));
  Vec3<S> a = vd;
  if constexpr (N > 1) {
    // Omega_0 p_1 = (-qd^2 p.x - qdd p.y, qdd p.x - qd^2 p.y, 0).
    const Vec3<S>& p = model.fixed(1).p;
    const S ww = qd(0) * qd(0);
    a.x() -= ww * p.x() + qdd(0) * p.y();
    a.y() += qdd(0) * p.x() - ww * p.y();
  }
  for (int i = 1; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Vec3<S> wp;
    if constexpr (kFewestOps<S>) {
      const S c = data.cos_q[k], s = data.sin_q[k], ca = model.twist_cos(i), sa = model.twist_sin(i);
      wp = rotate_in(c, s, ca, sa, w);
      wd = rotate_in(c, s, ca, sa, wd);
      vd = rotate_in(c, s, ca, sa, a);
    } else {
      const Mat3<S>& R = data.R_rel[k];
      wp = R.transpose() * w;
      wd = R.transpose() * wd;
      vd = R.transpose() * a;
    }
    wd.x() += wp.y() * qd(i);  // wp x (z qd)
    wd.y() -= wp.x() * qd(i);
    wd.z() += qdd(i);
    w = wp;
    w.z() += qd(i);
    // Omega = [wd]x + [w]x^2 = [wd]x + w w^T - |w|^2 1.
    const S xx = w.x() * w.x(), yy = w.y() * w.y(), zz = w.z() * w.z();
    const S xy = w.x() * w.y(), xz = w.x() * w.z(), yz = w.y() * w.z();
    Mat3<S> Om;
    Om << -(yy + zz), xy - wd.z(), xz + wd.y(),  //
        xy + wd.z(), -(xx + zz), yz - wd.x(),    //
        xz - wd.y(), yz + wd.x(), -(xx + yy);
    const BodyInertia<S>& b = model.body(i);
    const Vec3<S>& h = b.first_moment;
    data.f[k] = b.mass * vd + Om * h;
    if constexpr (kFewestOps<S>) {
      // vec(Omega J - (Omega J)^T) from six entries of Omega J.
      const Mat3<S>& J = b.second_moment;
      const S a01 = Om.row(0).dot(J.col(1)), a02 = Om.row(0).dot(J.col(2)), a10 = Om.row(1).dot(J.col(0));
      const S a12 = Om.row(1).dot(J.col(2)), a20 = Om.row(2).dot(J.col(0)), a21 = Om.row(2).dot(J.col(1));
      data.n[k] = h.cross(vd) + Vec3<S>(a21 - a12, a02 - a20, a10 - a01);
    } else {
      const Mat3<S>& I = b.inertia_origin;
      data.n[k] = I * wd + w.cross(I * w) + h.cross(vd);
    }
    if (i + 1 < N) a = vd + Om * model.fixed(i + 1).p;
  }
  if (wrench != nullptr) {
    // Move the wrench into the last joint frame; about the joint origin its moment picks up r x F.
    const Pose<S> T = [&] {
      Pose<S> X = Pose<S>::identity();
      for (int i = 0; i < N; ++i) X = Pose<S>{X.R * data.R_rel[static_cast<std::size_t>(i)], X.R * model.fixed(i).p + X.p};
      return X;
    }();
    const Vec3<S> F = T.R.transpose() * wrench->template head<3>();
    const Vec3<S> Mt = T.R.transpose() * wrench->template tail<3>() + model.tool_in_joint().p.cross(F);
    if constexpr (N > 1) {
      data.f[N - 1] -= F;
      data.n[N - 1] -= Mt;
    } else {
      n0z -= Mt.z();
    }
  }
  // Backward pass: forces and moments transmitted by each joint, about the joint-frame origin.
  Vec3<S> f = Vec3<S>::Zero(), nn = Vec3<S>::Zero();
  for (int i = N - 1; i >= 1; --i) {
    const auto k = static_cast<std::size_t>(i);
    if (i + 1 < N) {
      const auto kc = k + 1;
      Vec3<S> fc, nc;
      if constexpr (kFewestOps<S>) {
        const S c = data.cos_q[kc], s = data.sin_q[kc], ca = model.twist_cos(i + 1), sa = model.twist_sin(i + 1);
        fc = rotate_out(c, s, ca, sa, f);
        nc = rotate_out(c, s, ca, sa, nn);
      } else {
        const Mat3<S>& R = data.R_rel[kc];
        fc = R * f;
        nc = R * nn;
      }
      nn = data.n[k] + nc + model.fixed(i + 1).p.cross(fc);
      f = data.f[k] + fc;
    } else {
      f = data.f[k];
      nn = data.n[k];
    }
    data.tau(i) = nn.z() + model.armature()(i) * qdd(i);
  }
  if constexpr (N > 1) {
    // N_0 . z = n_0 . z + (R_1 N_1) . z + (p_1 x R_1 F_1) . z.
    const S c = data.cos_q[1], s = data.sin_q[1], ca = model.twist_cos(1), sa = model.twist_sin(1);
    const Vec3<S>& p = model.fixed(1).p;
    const S fx = c * f.x() - s * f.y(), fy = ca * (s * f.x() + c * f.y()) - sa * f.z();
    n0z += sa * (s * nn.x() + c * nn.y()) + ca * nn.z() + (p.x() * fy - p.y() * fx);
  }
  data.tau(0) = n0z + model.armature()(0) * qdd(0);
  return data.tau;
}

}  // namespace detail

/// tau = M qdd + c + g (armature included); returns data.tau.
template <typename S, int N>
const VecN<S, N>& rnea(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q, const VecN<S, N>& qd,
                       const VecN<S, N>& qdd) noexcept {
  return detail::rnea_impl(model, data, q, qd, qdd, S(1), nullptr);
}

/// tau = M qdd + c + g - J^T w_tool, with w_tool = [force; moment about the tool point] applied to the tool
/// by the environment, in world coordinates.
template <typename S, int N>
const VecN<S, N>& rnea(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q, const VecN<S, N>& qd,
                       const VecN<S, N>& qdd, const Vec6<S>& tool_wrench) noexcept {
  return detail::rnea_impl(model, data, q, qd, qdd, S(1), &tool_wrench);
}

}  // namespace ismc

// On the host, the double kernels of 1 to 7 joints are compiled once, in the library
// (src/dynamics/kernels_<N>.cpp), not in every file that calls them (build time, docs/PERFORMANCE.md).
#if defined(ISMC_EXTERN_TEMPLATES)
namespace ismc {
#define ISMC_EXTERN_RNEA(N) \
  extern template const VecN<double, N>& detail::rnea_impl<double, N>(                                       \
      const Model<double, N>&, Data<double, N>&, const VecN<double, N>&, const VecN<double, N>&,                \
      const VecN<double, N>&, double, const Vec6<double>*) noexcept;
ISMC_EXTERN_RNEA(1)
ISMC_EXTERN_RNEA(2)
ISMC_EXTERN_RNEA(3)
ISMC_EXTERN_RNEA(4)
ISMC_EXTERN_RNEA(5)
ISMC_EXTERN_RNEA(6)
ISMC_EXTERN_RNEA(7)
#undef ISMC_EXTERN_RNEA
}  // namespace ismc
#endif
