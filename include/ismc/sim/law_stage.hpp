#pragma once
/// @file
/// The host's sample stage of the closed loop (sim/closed_loop.hpp): the sensor chain of Section 5.2 reads the
/// plant, a controller (any JointController, float or double) computes its command, and the drive clips it
/// to the eq. (4.1) bounds at the plant's actual joint speed (when SimOptions::actuator_limits is set).

#include <algorithm>
#include <cmath>

#include "ismc/control/controller.hpp"
#include "ismc/sim/actuator.hpp"
#include "ismc/sim/closed_loop.hpp"
#include "ismc/sim/sensors.hpp"

namespace ismc {

template <JointController C, int N = C::dof>
  requires(C::dof == N)
class LawStage final : public SampleStage<N> {
 public:
  using CS = typename C::Scalar;

  /// The stage keeps references to all three: they must outlive it.
  LawStage(const Model<double, N>& plant_model, C& controller, const SimOptions<N>& opt)
      : plant_(plant_model), ctrl_(controller), opt_(opt), sensors_(opt.sensors) {}

  void reset() noexcept override {
    ctrl_.reset();
    sensors_.reset();
    in_.dt = CS(opt_.period_s);
  }

  StageStatus step(long, double, const VecN<double, N>& q, const VecN<double, N>& qd, const JointSample<double, N>& ref,
                   StageOutput<N>& out) noexcept override {
    sensors_.measure(q, qd, opt_.period_s, q_m_, qd_m_);
    in_.q = q_m_.template cast<CS>();
    in_.qd = qd_m_.template cast<CS>();
    in_.q_des = ref.q.template cast<CS>();
    in_.qd_des = ref.qd.template cast<CS>();
    in_.qdd_des = ref.qdd.template cast<CS>();
    StageStatus st;
    const Status cs = ctrl_.update(in_, cout_);
    if (cs != Status::ok) {
      st.status = SimStatus::controller_error;
      st.controller_status = cs;
      st.quantity = "controller";
      return st;
    }
    out.u_cmd = cout_.tau.template cast<double>();
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(out.u_cmd(i))) {
        st.status = SimStatus::non_finite_torque;
        st.quantity = "u";
        st.joint = i;
        return st;
      }
      const TorqueBounds<double> b = motor_bounds(plant_.link(i), qd(i));
      out.lower(i) = b.lower;
      out.upper(i) = b.upper;
      out.u(i) = opt_.actuator_limits ? std::min(std::max(out.u_cmd(i), b.lower), b.upper) : out.u_cmd(i);
    }
    out.corr = cout_.tau_corr.template cast<double>();
    out.s = cout_.s.template cast<double>();
    return st;
  }

  const C& controller() const noexcept { return ctrl_; }

 private:
  const Model<double, N>& plant_;
  C& ctrl_;
  const SimOptions<N>& opt_;
  Sensors<double, N> sensors_;
  ControlInput<CS, N> in_;
  ControlOutput<CS, N> cout_;
  VecN<double, N> q_m_, qd_m_;
};

}  // namespace ismc
