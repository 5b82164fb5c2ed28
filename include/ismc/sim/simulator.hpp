#pragma once
/// @file
/// One closed-loop run of a controller on the simulated plant (the host's stage, sim/law_stage.hpp, in the
/// loop of sim/closed_loop.hpp): every sample period the sensors read the plant, the controller computes a
/// torque, the drive clips it to the eq. (4.1) bounds at the plant's actual joint speed and holds it
/// (zero-order hold) while the plant, M qdd + c + g = u - friction + disturbance (eq. (3.1) with the drive
/// effects), is integrated over the period by fixed-step RK4 (substep) or adaptive Dormand-Prince 5(4). The
/// plant holds the true model (true payload), the controller its nominal one: their difference is the
/// uncertainty the paper studies. Scenario runs with a trace in memory are the run layer's (run/run.hpp).

#include <vector>

#include "ismc/sim/closed_loop.hpp"
#include "ismc/sim/law_stage.hpp"

namespace ismc {

/// One logged sample, fixed-size (the columns of trajectory.csv and the reference acceleration).
template <int N> struct SimTraceRow {
  double t = 0;
  VecN<double, N> q, qd, q_des, qd_des, qdd_des, u_cmd, u, corr, s;
  Vec3<double> ee, ee_des;
};

namespace detail {
template <int N> class TraceRows final : public SampleObserver<N> {
 public:
  explicit TraceRows(std::vector<SimTraceRow<N>>& rows) : rows_(rows) {}
  void on_sample(const SampleRecord<N>& r) noexcept override {
    const StageOutput<N>& o = *r.stage;
    rows_.push_back({r.t, r.q, r.qd, r.q_des, r.qd_des, r.qdd_des, o.u_cmd, o.u, o.corr, o.s, r.ee, r.ee_des});
  }

 private:
  std::vector<SimTraceRow<N>>& rows_;
};
}  // namespace detail

/// Runs the closed loop of controller from (q0, qd0) for opt.duration_s (sim/closed_loop.hpp). The controller
/// may use float or double (the firmware's float controller is checked against the host this way). If trace
/// is given, it receives one row per sample (reserved before the loop starts).
template <int N, JointController C>
  requires(C::dof == N)
SimResult<N> simulate(const Model<double, N>& plant_model, C& controller, const JointTable<double, N>& reference,
                      const std::type_identity_t<VecN<double, N>>& q0,
                      const std::type_identity_t<VecN<double, N>>& qd0, const SimOptions<N>& opt,
                      std::vector<SimTraceRow<N>>* trace = nullptr) {
  LawStage<C> stage(plant_model, controller, opt);
  if (trace == nullptr) return run_closed_loop<N>(plant_model, stage, reference, q0, qd0, opt);
  trace->clear();
  if (check_options(opt)[0] == '\0')
    trace->reserve(static_cast<std::size_t>(std::ceil(opt.duration_s / opt.period_s - 1e-9)) + 1);
  detail::TraceRows<N> rows(*trace);
  return run_closed_loop<N>(plant_model, stage, reference, q0, qd0, opt, &rows);
}

}  // namespace ismc
