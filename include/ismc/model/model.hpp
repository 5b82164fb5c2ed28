#pragma once
/// @file
/// The robot model: an immutable serial chain of N revolute joints described by Denavit-Hartenberg rows
/// (standard or modified), link inertias, motors, gravity, base and tool transforms and a payload.
///
/// Internally every joint i gets a "joint frame" J_i: origin on joint axis i, z along it, turning with link i.
/// The algorithms (dynamics/, kinematics/) run in those frames, so one code path serves both DH conventions:
///   J_i = J_{i-1} * F_i * Rz(q_i + theta_offset_i),    link frame i = J_i * P_i,
/// with the fixed transforms F_i (parent joint frame to joint i, before the rotation) and P_i (joint frame
/// to link frame) precomputed here. Standard DH: P_i = Tz(d_i) Tx(a_i) Rx(alpha_i), F_i = P_{i-1}.
/// Modified DH: F_i = P_{i-1} Rx(alpha_{i-1}) Tx(a_{i-1}), P_i = Tz(d_i). F_1 includes the base transform.
/// The payload (a point mass at an offset in the last link frame) is merged into the last link's inertia.

#include <array>
#include <cstddef>

#include "ismc/core/types.hpp"
#include "ismc/model/link.hpp"

namespace ismc {

/// Payload: a point mass (kg) at an offset (m) in the last link frame.
template <typename S> struct Payload {
  S mass = S(0);
  Vec3<S> com = Vec3<S>::Zero();
};

/// Everything needed to build a Model; plain data (no heap), used by the firmware as a constexpr table and
/// by the host after reading a file (see io/model_file.hpp).
template <typename S, int N> struct ModelParams {
  DhConvention convention = DhConvention::standard;
  std::array<LinkParams<S>, N> links{};
  Vec3<S> gravity = Vec3<S>(S(0), S(0), S(-9.81));  ///< gravitational acceleration in the world frame
  Pose<S> base{};   ///< pose of the base (frame 0) in the world
  Pose<S> tool{};   ///< pose of the tool in the last link frame
  Payload<S> payload{};
};

/// Inertial parameters of one body expressed in its joint frame.
template <typename S> struct BodyInertia {
  S mass = S(0);
  Vec3<S> com = Vec3<S>::Zero();          ///< centre of mass in the joint frame
  Mat3<S> inertia_com = Mat3<S>::Zero();  ///< about the centre of mass, joint-frame axes
  Mat3<S> inertia_origin = Mat3<S>::Zero();  ///< about the joint-frame origin
  Vec3<S> first_moment = Vec3<S>::Zero();    ///< mass * com
  /// Second moment about the joint-frame origin, J = sum m r r^T = tr(I_o)/2 1 - I_o (the Euler tensor of
  /// the Newton-Euler pass in rnea.hpp: the moment about the origin is h x a_o + vec(Omega J - J Omega^T)).
  Mat3<S> second_moment = Mat3<S>::Zero();
};

template <typename S, int N> class Model {
 public:
  static_assert(N >= 1, "a model has at least one joint");
  using Scalar = S;
  static constexpr int dof = N;

  Model() : Model(ModelParams<S, N>{}) {}
  explicit Model(const ModelParams<S, N>& p) : params_(p) { precompute(); }

  const ModelParams<S, N>& params() const noexcept { return params_; }
  const LinkParams<S>& link(int i) const noexcept { return params_.links[static_cast<std::size_t>(i)]; }
  DhConvention convention() const noexcept { return params_.convention; }
  const Vec3<S>& gravity() const noexcept { return params_.gravity; }
  const Payload<S>& payload() const noexcept { return params_.payload; }

  /// Fixed transform from joint frame i-1 (world for i = 0) to joint frame i before its rotation.
  const Pose<S>& fixed(int i) const noexcept { return fixed_[static_cast<std::size_t>(i)]; }
  /// Transpose of fixed(i).R, kept to save a transpose in the hot loops.
  const Mat3<S>& fixed_rt(int i) const noexcept { return fixed_rt_[static_cast<std::size_t>(i)]; }
  /// For i >= 1, fixed(i).R is the DH twist Rx(alpha) exactly (entries 1 and 0 where Rx has them, both
  /// conventions, see the file comment): its cosine and sine, fixed(i).R(1,1) and fixed(i).R(2,1). Only
  /// joint 0's fixed rotation (which carries the base pose) is a general rotation.
  S twist_cos(int i) const noexcept { return fixed(i).R(1, 1); }
  S twist_sin(int i) const noexcept { return fixed(i).R(2, 1); }
  /// -gravity in joint 0's frame before its rotation, fixed(0).R^T (-g): the base's acceleration that
  /// stands in for gravity in the Newton-Euler pass.
  const Vec3<S>& base_acceleration() const noexcept { return base_acc_; }
  /// Fixed transform from joint frame i to link frame i.
  const Pose<S>& to_link(int i) const noexcept { return to_link_[static_cast<std::size_t>(i)]; }
  /// Tool pose in joint frame N-1.
  const Pose<S>& tool_in_joint() const noexcept { return tool_in_joint_; }
  /// Body i's inertia in joint frame i, payload included for the last body.
  const BodyInertia<S>& body(int i) const noexcept { return bodies_[static_cast<std::size_t>(i)]; }
  const VecN<S, N>& armature() const noexcept { return armature_; }
  const VecN<S, N>& theta_offset() const noexcept { return offset_; }
  /// Total mass of the moving links and the payload.
  S total_mass() const noexcept {
    S m = S(0);
    for (const auto& b : bodies_) m += b.mass;
    return m;
  }

  /// The same robot with another payload (the DLCC search and the controller's nominal model use this).
  Model with_payload(const Payload<S>& pl) const {
    ModelParams<S, N> p = params_;
    p.payload = pl;
    return Model(p);
  }

  template <typename T> Model<T, N> cast() const {
    ModelParams<T, N> p;
    p.convention = params_.convention;
    for (int i = 0; i < N; ++i) p.links[static_cast<std::size_t>(i)] = link(i).template cast<T>();
    p.gravity = params_.gravity.template cast<T>();
    p.base = params_.base.template cast<T>();
    p.tool = params_.tool.template cast<T>();
    p.payload.mass = T(params_.payload.mass);
    p.payload.com = params_.payload.com.template cast<T>();
    return Model<T, N>(p);
  }

 private:
  void precompute() {
    const auto n = static_cast<std::size_t>(N);
    std::array<Pose<S>, N> pre;
    for (std::size_t i = 0; i < n; ++i) {
      const LinkParams<S>& l = params_.links[i];
      if (params_.convention == DhConvention::standard) {
        pre[i] = Pose<S>::identity();
        to_link_[i] = Pose<S>{rot_x<S>(l.alpha), Vec3<S>(l.a, S(0), l.d)};
      } else {
        pre[i] = Pose<S>{rot_x<S>(l.alpha), Vec3<S>(l.a, S(0), S(0))};
        to_link_[i] = Pose<S>{Mat3<S>::Identity(), Vec3<S>(S(0), S(0), l.d)};
      }
      offset_(static_cast<Eigen::Index>(i)) = l.theta_offset;
      armature_(static_cast<Eigen::Index>(i)) = l.armature;
    }
    for (std::size_t i = 0; i < n; ++i) {
      fixed_[i] = (i == 0 ? params_.base : to_link_[i - 1]) * pre[i];
      fixed_rt_[i] = fixed_[i].R.transpose();
    }
    base_acc_ = fixed_rt_[0] * (-params_.gravity);
    tool_in_joint_ = to_link_[n - 1] * params_.tool;
    for (std::size_t i = 0; i < n; ++i) {
      const LinkParams<S>& l = params_.links[i];
      const Pose<S>& P = to_link_[i];
      BodyInertia<S>& b = bodies_[i];
      b.mass = l.mass;
      b.com = P.act(l.com);
      b.inertia_com = P.R * l.inertia * P.R.transpose();
      if (i + 1 == n && params_.payload.mass > S(0)) {
        // Merge the point-mass payload: combined centre of mass and parallel-axis theorem.
        const S mp = params_.payload.mass;
        const Vec3<S> cp = P.act(params_.payload.com);
        const S m = b.mass + mp;
        const Vec3<S> c = (b.mass * b.com + mp * cp) / m;
        const Vec3<S> d1 = b.com - c, d2 = cp - c;
        b.inertia_com = b.inertia_com - b.mass * skew<S>(d1) * skew<S>(d1) - mp * skew<S>(d2) * skew<S>(d2);
        b.mass = m;
        b.com = c;
      }
      b.first_moment = b.mass * b.com;
      b.inertia_origin = b.inertia_com - b.mass * skew<S>(b.com) * skew<S>(b.com);
      b.second_moment = (b.inertia_origin.trace() / S(2)) * Mat3<S>::Identity() - b.inertia_origin;
    }
  }

  ModelParams<S, N> params_;
  std::array<Pose<S>, N> fixed_{};
  std::array<Mat3<S>, N> fixed_rt_{};
  Vec3<S> base_acc_ = Vec3<S>::Zero();
  std::array<Pose<S>, N> to_link_{};
  Pose<S> tool_in_joint_{};
  std::array<BodyInertia<S>, N> bodies_{};
  VecN<S, N> armature_ = VecN<S, N>::Zero();
  VecN<S, N> offset_ = VecN<S, N>::Zero();
};

using Model2d = Model<double, 2>;
using Model6d = Model<double, 6>;
using Model6f = Model<float, 6>;

}  // namespace ismc
