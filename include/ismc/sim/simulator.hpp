#pragma once
/// @file
/// Sampled-data closed loop, as on the real board: every sample period the sensors read the plant, the
/// controller computes a torque, the drive clips it to the eq. (4.1) bounds at the plant's actual joint speed
/// and holds it (zero-order hold) while the plant, M qdd + c + g = u - friction + disturbance (eq. (3.1) with
/// the drive effects), is integrated over the period by fixed-step RK4 (substep) or adaptive Dormand-Prince
/// 5(4). The plant holds the true model (true payload), the controller its nominal one: their difference is
/// the uncertainty the paper studies. A non-finite state or torque, a controller error or a singular M stops
/// the run with a status naming the time and the quantity. The loop allocates nothing (a trace, if asked for,
/// is reserved before it starts).

#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <vector>

#include "ismc/analysis/metrics.hpp"
#include "ismc/control/controller.hpp"
#include "ismc/dynamics/forward_dynamics.hpp"
#include "ismc/sim/actuator.hpp"
#include "ismc/sim/sensors.hpp"
#include "ismc/trajectory/joint_table.hpp"

namespace ismc {

enum class Integrator { rk4, dopri5 };

constexpr const char* to_string(Integrator i) noexcept { return i == Integrator::rk4 ? "rk4" : "dopri5"; }

template <int N> struct SimOptions {
  double period_s = 1e-3;     ///< control sample period T (s)
  double substep_s = 1e-3;    ///< RK4 step (s), <= period; the period is split into ceil(T / substep) equal steps
  double duration_s = 1.0;    ///< simulated time (s)
  Integrator integrator = Integrator::rk4;
  double dopri_rtol = 1e-9;   ///< Dormand-Prince relative tolerance
  double dopri_atol = 1e-10;  ///< Dormand-Prince absolute tolerance (rad, rad/s)
  bool actuator_limits = true;   ///< clip the command to eq. (4.1)
  bool friction = true;          ///< viscous and Coulomb friction of the model's joints
  double stiction_speed = 1e-2;  ///< Coulomb regularisation speed (rad/s)
  Disturbance<double, N> disturbance{};
  SensorOptions<double, N> sensors{};
  double window_start_s = 0.0;  ///< window of the DLCC criteria (metrics.hpp)
  double window_end_s = std::numeric_limits<double>::infinity();
};

enum class SimStatus { ok, invalid_options, non_finite_state, non_finite_torque, controller_error, singular_mass_matrix };

constexpr const char* to_string(SimStatus s) noexcept {
  switch (s) {
    case SimStatus::ok: return "ok";
    case SimStatus::invalid_options: return "invalid_options";
    case SimStatus::non_finite_state: return "non_finite_state";
    case SimStatus::non_finite_torque: return "non_finite_torque";
    case SimStatus::controller_error: return "controller_error";
    case SimStatus::singular_mass_matrix: return "singular_mass_matrix";
  }
  return "unknown";
}

/// One logged sample (the columns of trajectory.csv).
template <int N> struct SimTraceRow {
  double t = 0;
  VecN<double, N> q, qd, q_des, qd_des, qdd_des, u_cmd, u, corr, s;
  Vec3<double> ee, ee_des;
};

template <int N> struct SimResult {
  SimStatus status = SimStatus::ok;
  Status controller_status = Status::ok;  ///< the controller's status when status == controller_error
  double fail_time_s = 0.0;               ///< time of the failure (s)
  char fail_quantity[24] = {0};           ///< e.g. "q3", "qd2", "u1", "M(q)" (joints counted from 1)
  Metrics<double, N> metrics{};
  long samples = 0;
  bool ok() const noexcept { return status == SimStatus::ok; }
};

/// Checks the options; returns an empty string or what is wrong.
template <int N> const char* check_options(const SimOptions<N>& o) noexcept {
  if (!(o.period_s > 0) || !std::isfinite(o.period_s)) return "sim.period must be a finite number > 0 s";
  if (!(o.substep_s > 0) || !std::isfinite(o.substep_s)) return "sim.substep must be a finite number > 0 s";
  if (o.substep_s > o.period_s * (1 + 1e-12)) return "sim.substep must not be longer than sim.period";
  if (!(o.duration_s >= 0) || !std::isfinite(o.duration_s)) return "sim.duration must be a finite number >= 0 s";
  if (!(o.dopri_rtol > 0) || !(o.dopri_atol > 0)) return "dopri tolerances must be > 0";
  if (!(o.stiction_speed > 0)) return "stiction speed must be > 0";
  return "";
}

namespace detail {

template <int N> class Plant {
 public:
  Plant(const Model<double, N>& m, const SimOptions<N>& o) : model_(m), data_(model_), opt_(o) {}

  /// qdd for state (q, qd) at time t under held torque u; false if M is singular.
  bool accel(double t, const VecN<double, N>& q, const VecN<double, N>& qd, const VecN<double, N>& u,
             VecN<double, N>& qdd) noexcept {
    VecN<double, N> tau = u;
    if (opt_.friction)
      for (int i = 0; i < N; ++i) tau(i) -= friction_torque(model_.link(i), qd(i), opt_.stiction_speed);
    if (opt_.disturbance.active()) tau += opt_.disturbance.at(t);
    if (forward_dynamics(model_, data_, q, qd, tau) != Status::ok) return false;
    qdd = data_.qdd;
    return true;
  }

  /// Classical RK4 over [t, t + h].
  bool rk4(double t, double h, VecN<double, N>& q, VecN<double, N>& qd, const VecN<double, N>& u) noexcept {
    VecN<double, N> a1, a2, a3, a4;
    if (!accel(t, q, qd, u, a1)) return false;
    const VecN<double, N> v2 = qd + 0.5 * h * a1;
    if (!accel(t + 0.5 * h, q + 0.5 * h * qd, v2, u, a2)) return false;
    const VecN<double, N> v3 = qd + 0.5 * h * a2;
    if (!accel(t + 0.5 * h, q + 0.5 * h * v2, v3, u, a3)) return false;
    const VecN<double, N> v4 = qd + h * a3;
    if (!accel(t + h, q + h * v3, v4, u, a4)) return false;
    q += h / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4);
    qd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    return true;
  }

  /// Dormand-Prince 5(4) with step-size control over [t0, t0 + T]; h is the step to try first (updated).
  bool dopri5(double t0, double T, double& h, VecN<double, N>& q, VecN<double, N>& qd,
              const VecN<double, N>& u) noexcept {
    // Butcher tableau of Dormand and Prince (1980).
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15,
                            a43 = 32.0 / 9, a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                            a54 = -212.0 / 729, a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                            a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384, b3 = 500.0 / 1113,
                            b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84, e1 = 71.0 / 57600,
                            e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                            e7 = -1.0 / 40;
    using V = VecN<double, N>;
    double t = t0;
    const double tend = t0 + T;
    int guard = 0;
    while (t < tend - 1e-15 * T) {
      if (++guard > 100000) return false;
      if (t + h > tend) h = tend - t;
      V kq[7], kv[7];
      const auto f = [&](int i, double ti, const V& qi, const V& vi) {
        kq[i] = vi;
        return accel(ti, qi, vi, u, kv[i]);
      };
      if (!f(0, t, q, qd)) return false;
      if (!f(1, t + c2 * h, q + h * a21 * kq[0], qd + h * a21 * kv[0])) return false;
      if (!f(2, t + c3 * h, q + h * (a31 * kq[0] + a32 * kq[1]), qd + h * (a31 * kv[0] + a32 * kv[1]))) return false;
      if (!f(3, t + c4 * h, q + h * (a41 * kq[0] + a42 * kq[1] + a43 * kq[2]),
             qd + h * (a41 * kv[0] + a42 * kv[1] + a43 * kv[2])))
        return false;
      if (!f(4, t + c5 * h, q + h * (a51 * kq[0] + a52 * kq[1] + a53 * kq[2] + a54 * kq[3]),
             qd + h * (a51 * kv[0] + a52 * kv[1] + a53 * kv[2] + a54 * kv[3])))
        return false;
      if (!f(5, t + h, q + h * (a61 * kq[0] + a62 * kq[1] + a63 * kq[2] + a64 * kq[3] + a65 * kq[4]),
             qd + h * (a61 * kv[0] + a62 * kv[1] + a63 * kv[2] + a64 * kv[3] + a65 * kv[4])))
        return false;
      const V qn = q + h * (b1 * kq[0] + b3 * kq[2] + b4 * kq[3] + b5 * kq[4] + b6 * kq[5]);
      const V vn = qd + h * (b1 * kv[0] + b3 * kv[2] + b4 * kv[3] + b5 * kv[4] + b6 * kv[5]);
      if (!f(6, t + h, qn, vn)) return false;
      const V eq = h * (e1 * kq[0] + e3 * kq[2] + e4 * kq[3] + e5 * kq[4] + e6 * kq[5] + e7 * kq[6]);
      const V ev = h * (e1 * kv[0] + e3 * kv[2] + e4 * kv[3] + e5 * kv[4] + e6 * kv[5] + e7 * kv[6]);
      double err = 0;
      for (int i = 0; i < N; ++i) {
        const double sq = opt_.dopri_atol + opt_.dopri_rtol * std::max(std::abs(q(i)), std::abs(qn(i)));
        const double sv = opt_.dopri_atol + opt_.dopri_rtol * std::max(std::abs(qd(i)), std::abs(vn(i)));
        err = std::max(err, std::max(std::abs(eq(i)) / sq, std::abs(ev(i)) / sv));
      }
      if (!std::isfinite(err)) return false;
      const double fac = err > 0 ? std::min(5.0, std::max(0.2, 0.9 * std::pow(err, -0.2))) : 5.0;
      if (err <= 1.0) {
        t += h;
        q = qn;
        qd = vn;
      }
      h = std::max(h * fac, 1e-12);
    }
    return true;
  }

  const Model<double, N>& model() const noexcept { return model_; }
  Data<double, N>& data() noexcept { return data_; }

 private:
  const Model<double, N>& model_;
  Data<double, N> data_;
  const SimOptions<N>& opt_;
};

inline void set_quantity(char (&dst)[24], const char* name, int joint) noexcept {
  if (joint >= 0)
    std::snprintf(dst, sizeof dst, "%s%d", name, joint + 1);
  else
    std::snprintf(dst, sizeof dst, "%s", name);
}

}  // namespace detail

/// Runs the closed loop from (q0, qd0) for opt.duration_s: samples k = 0 .. K with K = ceil(duration / T),
/// the plant integrated between consecutive samples. The controller may use float or double (the firmware's
/// float controller is checked against the host this way). If trace is given, it receives one row per sample.
template <int N, JointController C>
  requires(C::dof == N)
SimResult<N> simulate(const Model<double, N>& plant_model, C& controller, const JointTable<double, N>& reference,
                      const std::type_identity_t<VecN<double, N>>& q0,
                      const std::type_identity_t<VecN<double, N>>& qd0, const SimOptions<N>& opt,
                      std::vector<SimTraceRow<N>>* trace = nullptr) {
  using CS = typename C::Scalar;
  SimResult<N> res;
  if (check_options(opt)[0] != '\0' || reference.size() == 0 || !q0.allFinite() || !qd0.allFinite()) {
    res.status = SimStatus::invalid_options;
    return res;
  }
  const double T = opt.period_s;
  const long K = static_cast<long>(std::ceil(opt.duration_s / T - 1e-9));
  const int sub = static_cast<int>(std::ceil(T / opt.substep_s - 1e-9));
  const double h_rk = T / sub;
  if (trace != nullptr) {
    trace->clear();
    trace->reserve(static_cast<std::size_t>(K + 1));
  }
  detail::Plant<N> plant(plant_model, opt);
  Sensors<double, N> sensors(opt.sensors);
  MetricsAccumulator<double, N> acc(opt.window_start_s, opt.window_end_s);
  controller.reset();
  ControlInput<CS, N> in;
  ControlOutput<CS, N> out;
  in.dt = CS(T);
  VecN<double, N> q = q0, qd = qd0, q_m, qd_m;
  VecN<double, N> u_cmd = VecN<double, N>::Zero(), u = u_cmd, lower = u_cmd, upper = u_cmd;
  double h_dp = opt.substep_s;
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * T;
    sensors.measure(q, qd, T, q_m, qd_m);
    const JointSample<double, N> ref = reference.sample(static_cast<std::size_t>(k));
    in.q = q_m.template cast<CS>();
    in.qd = qd_m.template cast<CS>();
    in.q_des = ref.q.template cast<CS>();
    in.qd_des = ref.qd.template cast<CS>();
    in.qdd_des = ref.qdd.template cast<CS>();
    const Status cs = controller.update(in, out);
    if (cs != Status::ok) {
      res.status = SimStatus::controller_error;
      res.controller_status = cs;
      res.fail_time_s = t;
      detail::set_quantity(res.fail_quantity, "controller", -1);
      break;
    }
    u_cmd = out.tau.template cast<double>();
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(u_cmd(i))) {
        res.status = SimStatus::non_finite_torque;
        res.fail_time_s = t;
        detail::set_quantity(res.fail_quantity, "u", i);
        break;
      }
      const TorqueBounds<double> b = motor_bounds(plant_model.link(i), qd(i));
      lower(i) = b.lower;
      upper(i) = b.upper;
      u(i) = opt.actuator_limits ? std::min(std::max(u_cmd(i), b.lower), b.upper) : u_cmd(i);
    }
    if (res.status != SimStatus::ok) break;
    const Vec3<double> ee = forward_kinematics(plant_model, plant.data(), q).p;
    const std::size_t kr = static_cast<std::size_t>(k) < reference.size() ? static_cast<std::size_t>(k)
                                                                          : reference.size() - 1;
    const Vec3<double>& ee_des = reference.row(kr).p_desired;
    acc.add(t, u_cmd, u, out.tau_corr.template cast<double>(), VecN<double, N>(q - ref.q), qd, (ee - ee_des).norm(),
            lower, upper, T);
    if (trace != nullptr)
      trace->push_back({t, q, qd, ref.q, ref.qd, ref.qdd, u_cmd, u, out.tau_corr.template cast<double>(),
                        out.s.template cast<double>(), ee, ee_des});
    res.samples = k + 1;
    if (k == K) break;
    bool ok = true;
    if (opt.integrator == Integrator::rk4) {
      for (int j = 0; j < sub && ok; ++j) ok = plant.rk4(t + j * h_rk, h_rk, q, qd, u);
    } else {
      ok = plant.dopri5(t, T, h_dp, q, qd, u);
    }
    if (!ok) {
      // A step fails on a singular M(q) or on a state that stopped being finite inside the period.
      res.fail_time_s = t;
      if (q.allFinite() && qd.allFinite()) {
        res.status = SimStatus::singular_mass_matrix;
        detail::set_quantity(res.fail_quantity, "M(q)", -1);
      } else {
        res.status = SimStatus::non_finite_state;
        int j = 0;
        while (j + 1 < N && std::isfinite(q(j)) && std::isfinite(qd(j))) ++j;
        detail::set_quantity(res.fail_quantity, std::isfinite(q(j)) ? "qd" : "q", j);
      }
      break;
    }
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(q(i)) || !std::isfinite(qd(i))) {
        res.status = SimStatus::non_finite_state;
        res.fail_time_s = t + T;
        detail::set_quantity(res.fail_quantity, std::isfinite(q(i)) ? "qd" : "q", i);
        break;
      }
    }
    if (res.status != SimStatus::ok) break;
  }
  res.metrics = acc.result();
  return res;
}

}  // namespace ismc
