// The closed loop of sim/closed_loop.hpp, compiled once per joint count.
#include "ismc/sim/closed_loop.hpp"

#include <cmath>
#include <optional>

#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/sim/mujoco_plant.hpp"
#include "ismc/sim/plant.hpp"

namespace ismc {

namespace {

/// After a failed or non-finite integration step: the status and the quantity.
template <int N>
void integration_failure(double t, double T, bool step_ok, bool singular, const VecN<double, N>& q,
                         const VecN<double, N>& qd, SimResult<N>& res) noexcept {
  if (!step_ok) {
    // A step fails on a singular M(q) or on a state that stopped being finite inside the period (a stage of the
    // step, or qdd, when q and qd at its start are still finite).
    res.fail_time_s = t;
    if (singular) {
      res.status = SimStatus::singular_mass_matrix;
      detail::set_quantity(res.fail_quantity, "M(q)", -1);
    } else if (q.allFinite() && qd.allFinite()) {
      res.status = SimStatus::non_finite_state;
      detail::set_quantity(res.fail_quantity, "qdd", -1);
    } else {
      res.status = SimStatus::non_finite_state;
      int j = 0;
      while (j + 1 < N && std::isfinite(q(j)) && std::isfinite(qd(j))) ++j;
      detail::set_quantity(res.fail_quantity, std::isfinite(q(j)) ? "qd" : "q", j);
    }
    return;
  }
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(q(i)) || !std::isfinite(qd(i))) {
      res.status = SimStatus::non_finite_state;
      res.fail_time_s = t + T;
      detail::set_quantity(res.fail_quantity, std::isfinite(q(i)) ? "qd" : "q", i);
      return;
    }
  }
}

}  // namespace

template <int N>
SimResult<N> run_closed_loop(const Model<double, N>& plant_model, SampleStage<N>& stage,
                             const JointTable<double, N>& reference, const std::type_identity_t<VecN<double, N>>& q0,
                             const std::type_identity_t<VecN<double, N>>& qd0, const SimOptions<N>& opt,
                             SampleObserver<N>* observer) {
  SimResult<N> res;
  if (check_options(opt)[0] != '\0' || reference.size() == 0 || !q0.allFinite() || !qd0.allFinite()) {
    res.status = SimStatus::invalid_options;
    return res;
  }
  const double T = opt.period_s;
  const long K = static_cast<long>(std::ceil(opt.duration_s / T - 1e-9));
  const int sub = static_cast<int>(std::ceil(T / opt.substep_s - 1e-9));
  const double h_rk = T / sub;
  Plant<N> plant(plant_model, opt);  // also the data of the end-effector's forward kinematics
  std::optional<MujocoPlant> mujoco;  // made once per run: the loop below allocates nothing
  if (opt.engine == PlantEngine::mujoco) {
    mujoco.emplace(mujoco_spec(plant_model, opt));
    if (!mujoco->ok()) {
      res.status = SimStatus::invalid_options;
      detail::set_quantity(res.fail_quantity, "plant.engine", -1);
      return res;
    }
  }
  MetricsAccumulator<double, N> acc(opt.window_start_s, opt.window_end_s);
  stage.reset();
  StageOutput<N> out;
  VecN<double, N> q = q0, qd = qd0;
  double h_dp = opt.substep_s;
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * T;
    const JointSample<double, N> ref = reference.sample(static_cast<std::size_t>(k));
    const StageStatus st = stage.step(k, t, q, qd, ref, out);
    if (!st.ok()) {
      res.status = st.status;
      res.controller_status = st.controller_status;
      res.fail_time_s = t;
      detail::set_quantity(res.fail_quantity, st.quantity, st.joint);
      break;
    }
    const Vec3<double> ee = forward_kinematics(plant_model, plant.data(), q).p;
    const std::size_t kr = static_cast<std::size_t>(k) < reference.size() ? static_cast<std::size_t>(k)
                                                                          : reference.size() - 1;
    const Vec3<double>& ee_des = reference.row(kr).p_desired;
    acc.add(t, out.u_cmd, out.u, out.corr, VecN<double, N>(q - ref.q), qd, (ee - ee_des).norm(), out.lower,
            out.upper, T);
    if (observer != nullptr) observer->on_sample({t, q, qd, ref.q, ref.qd, ref.qdd, &out, ee, ee_des});
    res.samples = k + 1;
    if (k == K) break;
    bool ok = true;
    if (mujoco) {
      // MuJoCo's step is h_rk (mujoco_spec); a failed step leaves a non-finite acceleration or state.
      for (int j = 0; j < sub && ok; ++j) ok = mujoco->rk4(t + j * h_rk, q.data(), qd.data(), out.u.data());
      if (!ok && q.allFinite() && qd.allFinite()) {
        res.status = SimStatus::non_finite_state;
        res.fail_time_s = t;
        detail::set_quantity(res.fail_quantity, "qdd", -1);
        break;
      }
    } else if (opt.integrator == Integrator::rk4) {
      for (int j = 0; j < sub && ok; ++j) ok = plant.rk4(t + j * h_rk, h_rk, q, qd, out.u);
    } else {
      ok = plant.dopri5(t, T, h_dp, q, qd, out.u);
    }
    integration_failure<N>(t, T, ok, !ok && plant.singular(), q, qd, res);
    if (res.status != SimStatus::ok) break;
  }
  res.metrics = acc.result();
  return res;
}

#define ISMC_CLOSED_LOOP_INSTANTIATE(N)                                                                   \
  template SimResult<N> run_closed_loop<N>(const Model<double, N>&, SampleStage<N>&,                      \
                                           const JointTable<double, N>&, const VecN<double, N>&,          \
                                           const VecN<double, N>&, const SimOptions<N>&, SampleObserver<N>*);
ISMC_CLOSED_LOOP_INSTANTIATE(1)
ISMC_CLOSED_LOOP_INSTANTIATE(2)
ISMC_CLOSED_LOOP_INSTANTIATE(3)
ISMC_CLOSED_LOOP_INSTANTIATE(4)
ISMC_CLOSED_LOOP_INSTANTIATE(5)
ISMC_CLOSED_LOOP_INSTANTIATE(6)
ISMC_CLOSED_LOOP_INSTANTIATE(7)

}  // namespace ismc
