#pragma once
/// @file
/// The simulated plant between two control samples: M qdd + c + g = u - friction + disturbance (eq. (3.1)
/// with the drive effects of sim/actuator.hpp), integrated with the torque u held (zero-order hold) by
/// classical RK4 over a fixed substep or by adaptive Dormand-Prince 5(4). Holds the true model (the true
/// payload). Allocation-free; a step reports false on a singular M(q) or a state that stopped being finite.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ismc/dynamics/forward_dynamics.hpp"
#include "ismc/sim/actuator.hpp"
#include "ismc/sim/options.hpp"

namespace ismc {

template <int N> class Plant {
  static_assert(N >= 1);
 public:
  Plant(const Model<double, N>& m, const SimOptions<N>& o) : model_(m), data_(model_), opt_(o) {}

  /// qdd for state (q, qd) at time t under held torque u; false if M is singular or the state, the torque or
  /// qdd is not finite (singular() tells which).
  bool accel(double t, const VecN<double, N>& q, const VecN<double, N>& qd, const VecN<double, N>& u,
             VecN<double, N>& qdd) noexcept {
    VecN<double, N> tau = u;
    if (opt_.friction)
      for (int i = 0; i < N; ++i) tau(i) -= friction_torque(model_.link(i), qd(i), opt_.stiction_speed);
    if (opt_.disturbance.active()) tau += opt_.disturbance.at(t);
    if (const Status st = forward_dynamics(model_, data_, q, qd, tau); st != Status::ok) {
      singular_ = st == Status::singular_matrix && q.allFinite() && qd.allFinite() && tau.allFinite();
      return false;
    }
    qdd = data_.qdd;
    return true;
  }

  /// After a failed accel(), rk4() or dopri5(): true if it failed on a singular M(q) at a finite state, false if
  /// the state (or the torque, or qdd) had stopped being finite, or the step size collapsed.
  bool singular() const noexcept { return singular_; }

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
      if (++guard > 100000) {
        singular_ = false;
        return false;
      }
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
      if (!std::isfinite(err)) {
        singular_ = false;
        return false;
      }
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
  bool singular_ = false;
};

}  // namespace ismc
