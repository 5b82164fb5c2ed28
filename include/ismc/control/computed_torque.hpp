#pragma once
/// @file
/// Computed torque control (inverse dynamics with PD feedback), the second baseline:
///   u = c^(q, qd) + g^(q) + M^(q) (qdd_des - Kd e_dot - Kp e),   e = q - q_des,
/// evaluated as one Newton-Euler pass rnea(q, qd, a) with a = qdd_des - Kd e_dot - Kp e (eq. (3.1) solved
/// for u). On the exact model the error obeys e_dd + Kd e_dot + Kp e = 0 per joint (Kd^2 = 4 Kp: critically
/// damped at omega = sqrt(Kp)).
/// Diagnostics: tau_corr = M^ (-Kd e_dot - Kp e) (the feedback torque), tau_eq = tau - tau_corr
/// = c^ + g^ + M^ qdd_des, s = 0.

#include <array>

#include "ismc/control/controller.hpp"
#include "ismc/control/params.hpp"

namespace ismc {

template <typename S, int N> struct ComputedTorqueParams {
  using Scalar = S;
  static constexpr int dof = N;
  VecN<S, N> kp;  ///< stiffness of the error dynamics (1/s^2)
  VecN<S, N> kd;  ///< damping of the error dynamics (1/s)

  ComputedTorqueParams() noexcept { set_defaults(*this); }
  static constexpr auto table() noexcept {
    using I = ParamInfo<ComputedTorqueParams>;
    return std::array<I, 2>{{
        {"kp", "1/s^2", 0.0, 1e6, false, 100.0, "Kp of e_dd + Kd e_dot + Kp e = 0 (omega^2)",
         &ComputedTorqueParams::kp},
        {"kd", "1/s", 0.0, 1e4, false, 20.0, "Kd of e_dd + Kd e_dot + Kp e = 0 (2 zeta omega)",
         &ComputedTorqueParams::kd},
    }};
  }
  ParamCheck check() const noexcept { return check_params(*this); }
  Status validate() const noexcept { return check().status; }
};

template <typename S, int N>
class ComputedTorque : public detail::ControllerBase<S, N, ComputedTorqueParams<S, N>> {
  using Base = detail::ControllerBase<S, N, ComputedTorqueParams<S, N>>;

 public:
  static constexpr const char* kName = "computed_torque";
  using Params = ComputedTorqueParams<S, N>;

  ComputedTorque(const Model<S, N>& nominal, const Params& params) : Base(nominal, params) {}
  ComputedTorque(Model<S, N>&&, const Params&) = delete;  ///< the model must outlive the controller

  Status update(const ControlInput<S, N>& in, ControlOutput<S, N>& out) noexcept {
    if (const Status st = this->accept(in, out); st != Status::ok) return st;
    const Params& p = this->params_;
    const VecN<S, N> a_fb = -(p.kp.cwiseProduct(in.q - in.q_des) + p.kd.cwiseProduct(in.qd - in.qd_des));
    this->model_based_torque(in, in.qdd_des, a_fb, out);  // s stays zero: no sliding surface in this law
    return this->finish(out);
  }
};

}  // namespace ismc
