#pragma once
/// @file
/// The Newton-Euler pass of rnea.hpp (tau = M(q) qdd + c(q, qd) + g(q), armature included: eq. (3.1) solved
/// for u, the model-based part of eq. (3.3)) in 32-bit fixed point, for the board's float controllers
/// (control/controller.hpp, model_based_torque): the same recursion and the same operations as rnea.hpp's
/// float form (plane rotations, n_i through the second moment J), each product an exact 64-bit SMULL/SMLAL
/// and each sum of products rounded once (core/fixed_point.hpp). On the soft-float Cortex-M3 a float pass
/// costs about 30,000 instructions; this one a few thousand.
///
/// Formats (Qk: the int32 round(x 2^k)), fixed for every model, and an input envelope:
///   sin, cos (joint angles, DH twists)        Q30      joint speeds qd, angular velocities w       Q24
///   qdd, angular and linear accelerations      Q16      forces f, F and moments n, N, torques tau   Q15
///   model constants (m c, J, p, armature)      Q26      mass m                                      Q24
///   envelope |qd_i| < 8 rad/s, |qdd_i| < 1024 rad/s^2
/// When it is built, RneaFixed computes from the model norm bounds of every intermediate quantity over the
/// envelope (the rotations keep norms; |Omega| <= |wd| + |w|^2; |a_i| <= |a_{i-1}| + |Omega_i| |p_{i+1}|;
/// |f| <= m |a| + |Omega| |h|; |n| <= |h| |a| + 2 |Omega| |J|_F; F and N summed backward) and accepts the model
/// only if each bound times its scale is below 2^30 (half of int32's range) and each constant fits its format;
/// otherwise ok() is false. Per sample, compute() refuses (returns false, nothing written) an input outside
/// the envelope or not finite. Either way the caller runs the float pass instead: nothing can overflow
/// silently.
///
/// Error bound (stated, and asserted against the double pass on the double model by
/// tests/dynamics/rnea_fixed_test.cpp over random states of the envelope for the IUST 6R and the two-link arm):
///   |tau_fixed - tau_double|_i <= 2e-3 N m + 1e-6 |tau_double|_inf
/// The absolute part is the fixed-point rounding (a few dozen roundings of 2^-16 = 1.5e-5 N m per joint and
/// the Q16/Q30 errors of the forward pass times masses and lever arms, about 1e-4 N m), with a margin of ten;
/// the relative part is the float model's rounding of its constants (1e-7 relative) and of sin and cos.
/// 2e-3 N m is 5e-5 of the smallest stall torque of the IUST 6R (40.4 N m, Table 4).
///
/// MCU-safe: header-only, no heap, no exceptions, no I/O.

#include <cmath>
#include <cstddef>

#include "ismc/core/fast_math.hpp"
#include "ismc/core/fixed_point.hpp"
#include "ismc/core/types.hpp"
#include "ismc/model/model.hpp"

namespace ismc {

/// Fixed-point constants of a Model<float, N> and the fixed-point Newton-Euler pass over them.
template <int N> class RneaFixed {
 public:
  using i32 = fixed::i32;
  static constexpr int kTrig = 30, kSpeed = 24, kAcc = 16, kForce = 15, kConst = 26, kMass = 24;
  static constexpr float kSpeedEnvelope = 8.0f;       ///< |qd_i| below this (rad/s)
  static constexpr float kAccEnvelope = 1024.0f;      ///< |qdd_i| below this (rad/s^2)

  /// The norm bounds of the model over the envelope (scaled by their formats' 2^k they must stay below 2^30).
  struct Bounds {
    float speed = 0, acc = 0, force = 0, moment = 0;
  };

  RneaFixed() noexcept = default;
  explicit RneaFixed(const Model<float, N>& model) noexcept { ok_ = build(model); }

  /// The model fits the formats over the envelope (else compute() always refuses).
  bool ok() const noexcept { return ok_; }
  const Bounds& bounds() const noexcept { return bounds_; }

  /// tau = rnea(model, q, qd, qdd) with gravity. Returns false and leaves tau alone when the model did not fit
  /// or an input is not finite or outside the envelope.
  /// With qdd_add, the acceleration is qdd + *qdd_add, summed in fixed point (the controllers' a_eq + a_corr
  /// of eq. (3.3): one soft-float addition per joint saved), each term and the sum inside the envelope.
  bool compute(const VecN<float, N>& q, const VecN<float, N>& qd, const VecN<float, N>& qdd, VecN<float, N>& tau,
               const VecN<float, N>* qdd_add = nullptr) const noexcept {
    using fixed::mul;
    using fixed::narrow;
    if (!ok_) return false;
    i32 wq[N], aq[N], c[N], s[N];
    constexpr fixed::u32 kSpeedLimit = static_cast<fixed::u32>(kSpeedEnvelope * float(1 << kSpeed));
    constexpr fixed::u32 kAccLimit = static_cast<fixed::u32>(kAccEnvelope * float(1 << kAcc));
    constexpr fixed::u32 kTrigLimit = (fixed::u32{1} << kTrig) + 1u;
    for (int i = 0; i < N; ++i) {
      if (!fixed::from_float(qd(i), kSpeed, kSpeedLimit, wq[i]) || !fixed::from_float(qdd(i), kAcc, kAccLimit, aq[i]))
        return false;
      if (qdd_add != nullptr) {
        i32 extra;
        if (!fixed::from_float((*qdd_add)(i), kAcc, kAccLimit, extra)) return false;
        aq[i] += extra;  // both below 2^26: no overflow
        if (aq[i] >= static_cast<i32>(kAccLimit) || aq[i] <= -static_cast<i32>(kAccLimit)) return false;
      }
      const float qi = offset_zero_ ? q(i) : q(i) + offset_[i];
      const math::SinCos<float> t = math::sincos(qi);
      if (!fixed::from_float(t.cos, kTrig, kTrigLimit, c[i]) || !fixed::from_float(t.sin, kTrig, kTrigLimit, s[i]))
        return false;
    }
    i32 fx[N], fy[N], fz[N], nx[N], ny[N], nz[N];
    // Joint 0: w = z qd_0, wd = z qdd_0, vd_0 = Rz^T (base acceleration); n_0 . z only.
    i32 vx = narrow<kTrig>(mul(c[0], gx_) + mul(s[0], gy_));
    i32 vy = narrow<kTrig>(mul(c[0], gy_) - mul(s[0], gx_));
    i32 vz = gz_;
    const Joint& b0 = joint_[0];
    i32 n0z = narrow<kConst + kAcc - kForce>(mul(izz0_, aq[0]) + mul(b0.hx, vy) - mul(b0.hy, vx));
    i32 wx = 0, wy = 0, wz = wq[0], dx = 0, dy = 0, dz = aq[0];
    i32 ax = vx, ay = vy, az = vz;
    if constexpr (N > 1) {
      const Joint& j1 = joint_[1];
      const i32 ww = narrow<2 * kSpeed - kAcc>(mul(wq[0], wq[0]));
      ax = narrow<kConst>((static_cast<fixed::i64>(ax) << kConst) - mul(ww, j1.px) - mul(aq[0], j1.py));
      ay = narrow<kConst>((static_cast<fixed::i64>(ay) << kConst) + mul(aq[0], j1.px) - mul(ww, j1.py));
    }
    for (int i = 1; i < N; ++i) {
      const Joint& j = joint_[i];
      const i32 ci = c[i], si = s[i];
      // R_i^T v = Rz^T Rx^T v (rnea.hpp, rotate_in).
      const auto rot_in = [&](i32& x, i32& y, i32& z) noexcept {
        const i32 t = narrow<kTrig>(mul(j.ca, y) + mul(j.sa, z));
        const i32 nx_ = narrow<kTrig>(mul(ci, x) + mul(si, t));
        const i32 ny_ = narrow<kTrig>(mul(ci, t) - mul(si, x));
        z = narrow<kTrig>(mul(j.ca, z) - mul(j.sa, y));
        x = nx_;
        y = ny_;
      };
      rot_in(wx, wy, wz);
      rot_in(dx, dy, dz);
      vx = ax;
      vy = ay;
      vz = az;
      rot_in(vx, vy, vz);
      // wd += (R^T w) x z qd_i + z qdd_i, w += z qd_i.
      dx += narrow<2 * kSpeed - kAcc>(mul(wy, wq[i]));
      dy -= narrow<2 * kSpeed - kAcc>(mul(wx, wq[i]));
      dz += aq[i];
      wz += wq[i];
      // Omega = [wd]x + w w^T - |w|^2 1.
      constexpr int kW2 = 2 * kSpeed - kAcc;
      const i32 xx = narrow<kW2>(mul(wx, wx)), yy = narrow<kW2>(mul(wy, wy)), zz = narrow<kW2>(mul(wz, wz));
      const i32 xy = narrow<kW2>(mul(wx, wy)), xz = narrow<kW2>(mul(wx, wz)), yz = narrow<kW2>(mul(wy, wz));
      const i32 o00 = -(yy + zz), o01 = xy - dz, o02 = xz + dy;
      const i32 o10 = xy + dz, o11 = -(xx + zz), o12 = yz - dx;
      const i32 o20 = xz - dy, o21 = yz + dx, o22 = -(xx + yy);
      constexpr int kF = kConst + kAcc - kForce;
      const auto k = static_cast<std::size_t>(i);
      // f = m vd + Omega h.
      fx[k] = narrow<kF>((mul(j.m, vx) << (kConst - kMass)) + mul(o00, j.hx) + mul(o01, j.hy) + mul(o02, j.hz));
      fy[k] = narrow<kF>((mul(j.m, vy) << (kConst - kMass)) + mul(o10, j.hx) + mul(o11, j.hy) + mul(o12, j.hz));
      fz[k] = narrow<kF>((mul(j.m, vz) << (kConst - kMass)) + mul(o20, j.hx) + mul(o21, j.hy) + mul(o22, j.hz));
      // n = h x vd + vec(Omega J - (Omega J)^T), six entries a_rc = Omega.row(r) . J.col(c).
      const fixed::i64 a01 = mul(o00, j.J[1]) + mul(o01, j.J[4]) + mul(o02, j.J[7]);
      const fixed::i64 a02 = mul(o00, j.J[2]) + mul(o01, j.J[5]) + mul(o02, j.J[8]);
      const fixed::i64 a10 = mul(o10, j.J[0]) + mul(o11, j.J[3]) + mul(o12, j.J[6]);
      const fixed::i64 a12 = mul(o10, j.J[2]) + mul(o11, j.J[5]) + mul(o12, j.J[8]);
      const fixed::i64 a20 = mul(o20, j.J[0]) + mul(o21, j.J[3]) + mul(o22, j.J[6]);
      const fixed::i64 a21 = mul(o20, j.J[1]) + mul(o21, j.J[4]) + mul(o22, j.J[7]);
      nx[k] = narrow<kF>(mul(j.hy, vz) - mul(j.hz, vy) + a21 - a12);
      ny[k] = narrow<kF>(mul(j.hz, vx) - mul(j.hx, vz) + a02 - a20);
      nz[k] = narrow<kF>(mul(j.hx, vy) - mul(j.hy, vx) + a10 - a01);
      if (i + 1 < N) {
        // a = vd + Omega p_{i+1}.
        const Joint& jn = joint_[i + 1];
        ax = narrow<kConst>((static_cast<fixed::i64>(vx) << kConst) + mul(o00, jn.px) + mul(o01, jn.py) + mul(o02, jn.pz));
        ay = narrow<kConst>((static_cast<fixed::i64>(vy) << kConst) + mul(o10, jn.px) + mul(o11, jn.py) + mul(o12, jn.pz));
        az = narrow<kConst>((static_cast<fixed::i64>(vz) << kConst) + mul(o20, jn.px) + mul(o21, jn.py) + mul(o22, jn.pz));
      }
    }
    // Backward: F_i = f_i + R_{i+1} F_{i+1}, N_i = n_i + R_{i+1} N_{i+1} + p_{i+1} x (R_{i+1} F_{i+1}).
    constexpr int kArm = kConst + kAcc - kForce;
    constexpr int kLever = kConst;  // Q26 x Q15 -> Q15
    i32 Fx = 0, Fy = 0, Fz = 0, Nx = 0, Ny = 0, Nz = 0;
    for (int i = N - 1; i >= 1; --i) {
      const auto k = static_cast<std::size_t>(i);
      if (i + 1 < N) {
        const Joint& jc = joint_[i + 1];
        const i32 cc = c[i + 1], sc = s[i + 1];
        // R v = Rx Rz v (rnea.hpp, rotate_out).
        const auto rot_out = [&](i32& x, i32& y, i32& z) noexcept {
          const i32 t = narrow<kTrig>(mul(sc, x) + mul(cc, y));
          const i32 nx_ = narrow<kTrig>(mul(cc, x) - mul(sc, y));
          const i32 ny_ = narrow<kTrig>(mul(jc.ca, t) - mul(jc.sa, z));
          z = narrow<kTrig>(mul(jc.sa, t) + mul(jc.ca, z));
          x = nx_;
          y = ny_;
        };
        rot_out(Fx, Fy, Fz);
        rot_out(Nx, Ny, Nz);
        Nx += nx[k] + narrow<kLever>(mul(jc.py, Fz) - mul(jc.pz, Fy));
        Ny += ny[k] + narrow<kLever>(mul(jc.pz, Fx) - mul(jc.px, Fz));
        Nz += nz[k] + narrow<kLever>(mul(jc.px, Fy) - mul(jc.py, Fx));
        Fx += fx[k];
        Fy += fy[k];
        Fz += fz[k];
      } else {
        Fx = fx[k];
        Fy = fy[k];
        Fz = fz[k];
        Nx = nx[k];
        Ny = ny[k];
        Nz = nz[k];
      }
      tau(i) = fixed::to_float(Nz + narrow<kArm>(mul(joint_[k].arm, aq[k])), kForce);
    }
    if constexpr (N > 1) {
      // N_0 . z = n_0 . z + (R_1 N_1) . z + (p_1 x R_1 F_1) . z.
      const Joint& j1 = joint_[1];
      const i32 fxr = narrow<kTrig>(mul(c[1], Fx) - mul(s[1], Fy));
      const i32 t = narrow<kTrig>(mul(s[1], Fx) + mul(c[1], Fy));
      const i32 fyr = narrow<kTrig>(mul(j1.ca, t) - mul(j1.sa, Fz));
      const i32 u = narrow<kTrig>(mul(s[1], Nx) + mul(c[1], Ny));
      n0z += narrow<kTrig>(mul(j1.sa, u) + mul(j1.ca, Nz)) + narrow<kLever>(mul(j1.px, fyr) - mul(j1.py, fxr));
    }
    tau(0) = fixed::to_float(n0z + narrow<kArm>(mul(joint_[0].arm, aq[0])), kForce);
    return true;
  }

 private:
  struct Joint {
    i32 ca = 0, sa = 0;          ///< DH twist of fixed(i).R (Q30; joint 0 unused)
    i32 px = 0, py = 0, pz = 0;  ///< fixed(i).p (Q26)
    i32 m = 0;                   ///< mass (Q24)
    i32 hx = 0, hy = 0, hz = 0;  ///< first moment m c (Q26)
    i32 J[9] = {};               ///< second moment, row-major (Q26)
    i32 arm = 0;                 ///< armature (Q26)
  };

  /// A constant in its format, below 2^29 in magnitude: every 64-bit sum of the pass then holds at most ten
  /// products of factors below 2^30 and 2^29 (or two of factors below 2^30), so it cannot overflow.
  static bool put(float x, int q, i32& out) noexcept { return fixed::from_float(x, q, fixed::u32{1} << 29, out); }

  bool build(const Model<float, N>& model) noexcept {
    bool fits = true;
    offset_zero_ = true;
    for (int i = 0; i < N; ++i) {
      offset_[i] = model.theta_offset()(i);
      if (offset_[i] != 0.0f) offset_zero_ = false;
      Joint& j = joint_[i];
      const BodyInertia<float>& b = model.body(i);
      const Vec3<float>& p = model.fixed(i).p;
      constexpr fixed::u32 kUnit = (fixed::u32{1} << kTrig) + 1u;
      if (i > 0)
        fits = fixed::from_float(model.twist_cos(i), kTrig, kUnit, j.ca) &&
               fixed::from_float(model.twist_sin(i), kTrig, kUnit, j.sa) && fits;
      fits = put(p.x(), kConst, j.px) && put(p.y(), kConst, j.py) && put(p.z(), kConst, j.pz) && fits;
      fits = put(b.mass, kMass, j.m) && put(b.first_moment.x(), kConst, j.hx) && put(b.first_moment.y(), kConst, j.hy) &&
             put(b.first_moment.z(), kConst, j.hz) && put(model.armature()(i), kConst, j.arm) && fits;
      for (int r = 0; r < 3; ++r)
        for (int cidx = 0; cidx < 3; ++cidx) fits = put(b.second_moment(r, cidx), kConst, j.J[3 * r + cidx]) && fits;
    }
    fits = put(model.body(0).inertia_origin(2, 2), kConst, izz0_) && fits;
    const Vec3<float>& g = model.base_acceleration();
    fits = put(g.x(), kAcc, gx_) && put(g.y(), kAcc, gy_) && put(g.z(), kAcc, gz_) && fits;
    // Norm bounds over the envelope (file comment), in float with a factor 2 of margin in the test below.
    const float qd = kSpeedEnvelope, qdd = kAccEnvelope;
    float w = 0, wd = 0, a = g.norm();
    float om[N] = {}, vdn[N] = {}, f[N] = {}, n[N] = {};
    Bounds bd;
    for (int i = 0; i < N; ++i) {
      wd = wd + w * qd + qdd;
      w = w + qd;
      om[i] = wd + w * w;
      vdn[i] = a;
      const BodyInertia<float>& b = model.body(i);
      f[i] = b.mass * vdn[i] + om[i] * b.first_moment.norm();
      n[i] = b.first_moment.norm() * vdn[i] + 2.0f * om[i] * b.second_moment.norm() + b.inertia_origin.norm() * qdd;
      if (i + 1 < N) a = vdn[i] + om[i] * model.fixed(i + 1).p.norm();
      bd.speed = std::fmax(bd.speed, w);
      bd.acc = std::fmax(bd.acc, std::fmax(om[i], std::fmax(a, vdn[i])));
    }
    float F = 0, M = 0;
    for (int i = N - 1; i >= 0; --i) {
      const float lever = i + 1 < N ? model.fixed(i + 1).p.norm() : 0.0f;
      M = n[i] + M + lever * F;
      F = f[i] + F;
      bd.force = std::fmax(bd.force, F);
      bd.moment = std::fmax(bd.moment, M + std::fabs(model.armature()(i)) * qdd);
    }
    bounds_ = bd;
    constexpr float kLimit = 1073741824.0f;  // 2^30
    fits = fits && bd.speed * float(1 << kSpeed) < kLimit && bd.acc * float(1 << kAcc) < kLimit &&
           bd.force * float(1 << kForce) < kLimit && bd.moment * float(1 << kForce) < kLimit;
    return fits;
  }

  Joint joint_[N] = {};
  i32 izz0_ = 0, gx_ = 0, gy_ = 0, gz_ = 0;
  float offset_[N] = {};
  bool offset_zero_ = true;
  bool ok_ = false;
  Bounds bounds_{};
};

}  // namespace ismc
