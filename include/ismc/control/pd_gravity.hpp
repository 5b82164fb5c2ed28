#pragma once
/// @file
/// PD control with gravity compensation, the first baseline:
///   u = g^(q) - Kp e - Kd e_dot,   e = q - q_des, e_dot = qd - qd_des,
/// with g^ the gravity torque of the nominal model (eq. (3.1)). On a constant reference and an exact g^,
/// V = 1/2 e_dot^T M e_dot + 1/2 e^T Kp e is a Lyapunov function (V_dot = -e_dot^T Kd e_dot).
/// Cost per update: one Newton-Euler pass with qd = qdd = 0 (N sines and cosines).
/// Diagnostics: tau_eq = g^(q), tau_corr = -Kp e - Kd e_dot, s = 0.

#include <array>

#include "ismc/control/controller.hpp"
#include "ismc/control/params.hpp"
#include "ismc/dynamics/bias.hpp"

namespace ismc {

template <typename S, int N> struct PdGravityParams {
  using Scalar = S;
  static constexpr int dof = N;
  VecN<S, N> kp;  ///< position gain (N m/rad)
  VecN<S, N> kd;  ///< velocity gain (N m s/rad)

  PdGravityParams() noexcept { set_defaults(*this); }
  static constexpr auto table() noexcept {
    using I = ParamInfo<PdGravityParams>;
    return std::array<I, 2>{{
        {"kp", "N m/rad", 0.0, 1e6, false, 100.0, "position gain Kp: torque per radian of error", &PdGravityParams::kp},
        {"kd", "N m s/rad", 0.0, 1e6, false, 20.0, "velocity gain Kd: torque per rad/s of speed error",
         &PdGravityParams::kd},
    }};
  }
  ParamCheck check() const noexcept { return check_params(*this); }
  Status validate() const noexcept { return check().status; }
};

template <typename S, int N> class PdGravity : public detail::ControllerBase<S, N, PdGravityParams<S, N>> {
  using Base = detail::ControllerBase<S, N, PdGravityParams<S, N>>;

 public:
  static constexpr const char* kName = "pd_gravity";
  using Params = PdGravityParams<S, N>;

  PdGravity(const Model<S, N>& nominal, const Params& params) : Base(nominal, params) {}
  PdGravity(Model<S, N>&&, const Params&) = delete;  ///< the model must outlive the controller

  /// Writes tau, tau_eq = g^(q), tau_corr = -Kp e - Kd e_dot into out; s = 0.
  Status update(const ControlInput<S, N>& in, ControlOutput<S, N>& out) noexcept {
    if (const Status st = this->accept(in, out); st != Status::ok) return st;
    const Params& p = this->params_;
    // g^(q) = rnea(q, 0, 0): in float (the board) the fixed-point pass where it applies.
    this->inverse_dynamics(in.q, VecN<S, N>::Zero(), VecN<S, N>::Zero(), out.tau_eq);
    out.tau_corr = -(p.kp.cwiseProduct(in.q - in.q_des) + p.kd.cwiseProduct(in.qd - in.qd_des));
    out.tau = out.tau_eq + out.tau_corr;  // s stays zero: no sliding surface in this law
    out.flags.split_valid = true;
    return this->finish(out);
  }
};

}  // namespace ismc
