// The sampled-data loop: the zero-order hold against the closed form of piecewise-constant acceleration,
// the eq. (4.1) clip at the actual joint speed, failure reporting, RK4 against Dormand-Prince, and a
// controller in float against the same controller in double.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "ismc/control/computed_torque.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/sim/simulator.hpp"
#include "ismc/trajectory/joint_quintic.hpp"

namespace ismc {
namespace {

// A controller whose command is a fixed function of the sample count: torque(k) = a * (-1)^k + b * k.
template <typename S, int N> struct ScriptParams {
  using Scalar = S;
  static constexpr int dof = N;
  VecN<S, N> a, b;
  ScriptParams() noexcept { set_defaults(*this); }
  static constexpr auto table() noexcept {
    using I = ParamInfo<ScriptParams>;
    return std::array<I, 2>{{{"a", "N m", -1e9, 1e9, false, 1.0, "alternating part", &ScriptParams::a},
                             {"b", "N m", -1e9, 1e9, false, 0.0, "ramp per sample", &ScriptParams::b}}};
  }
  Status validate() const noexcept { return check_params(*this).status; }
};

template <typename S, int N> class Script : public detail::ControllerBase<S, N, ScriptParams<S, N>> {
  using Base = detail::ControllerBase<S, N, ScriptParams<S, N>>;

 public:
  static constexpr const char* kName = "script";
  using Params = ScriptParams<S, N>;
  Script(const Model<S, N>& m, const Params& p) : Base(m, p) {}
  Status update(const ControlInput<S, N>& in, ControlOutput<S, N>& out) noexcept {
    if (const Status st = this->accept(in, out); st != Status::ok) return st;
    const S k = S(this->samples_);
    out.tau = this->params_.a * (this->samples_ % 2 == 0 ? S(1) : S(-1)) + this->params_.b * k;
    out.tau_corr = out.tau;
    if (nan_at_ >= 0 && static_cast<int>(this->samples_) == nan_at_) out.tau(0) = std::nan("");
    if (!out.tau.allFinite()) return Status::ok;  // let the simulator see the bad torque
    return this->finish(out);
  }
  int nan_at_ = -1;
};

static_assert(JointController<Script<double, 1>>);

// One joint turning about a vertical axis: I qdd = u, no gravity torque, no friction.
Model<double, 1> one_joint(double izz, double us = INFINITY, double wnl = INFINITY) {
  ModelParams<double, 1> p;
  p.links[0].mass = 1.0;
  p.links[0].inertia = Vec3<double>(izz / 2, izz / 2, izz).asDiagonal();
  p.links[0].stall_torque = us;
  p.links[0].no_load_speed = wnl;
  return Model<double, 1>(p);
}

JointTable<double, 1> rest_table(const Model<double, 1>& m, double T, double dur) {
  const VecN<double, 1> z = VecN<double, 1>::Zero();
  return tabulate(m, JointQuintic<double, 1>(z, z, 1.0), T, dur);
}

TEST(Simulator, ZeroOrderHoldMatchesPiecewiseConstantAcceleration) {
  const double I = 0.5, T = 1e-3;
  const Model<double, 1> m = one_joint(I);
  ScriptParams<double, 1> p;
  p.a(0) = 2.0;
  p.b(0) = 0.01;
  Script<double, 1> c(m, p);
  SimOptions<1> o;
  o.period_s = T;
  o.substep_s = T / 4;
  o.duration_s = 0.2;
  std::vector<SimTraceRow<1>> tr;
  const SimResult<1> r = simulate(m, c, rest_table(m, T, 0.2), VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), o, &tr);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(tr.size(), 201u);
  // Closed form: over period k the acceleration is u_k / I.
  double q = 0, v = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    EXPECT_NEAR(tr[k].q(0), q, 1e-12) << k;
    EXPECT_NEAR(tr[k].qd(0), v, 1e-12) << k;
    const double u = p.a(0) * (k % 2 == 0 ? 1 : -1) + p.b(0) * static_cast<double>(k);
    EXPECT_DOUBLE_EQ(tr[k].u(0), u);
    q += v * T + 0.5 * u / I * T * T;
    v += u / I * T;
  }
}

TEST(Simulator, CommandIsClippedToTheMotorLineAtTheActualSpeed) {
  const double us = 3.0, wnl = 2.0, T = 1e-3;
  const Model<double, 1> m = one_joint(0.05, us, wnl);
  ScriptParams<double, 1> p;
  p.a(0) = 0.0;
  p.b(0) = 1.0;  // a ramp that soon exceeds the stall torque
  Script<double, 1> c(m, p);
  SimOptions<1> o;
  o.period_s = T;
  o.duration_s = 2.0;
  std::vector<SimTraceRow<1>> tr;
  const SimResult<1> r = simulate(m, c, rest_table(m, T, 2.0), VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), o, &tr);
  ASSERT_TRUE(r.ok());
  int clipped = 0;
  for (const auto& row : tr) {
    const double upper = us - us / wnl * row.qd(0), lower = -us - us / wnl * row.qd(0);
    EXPECT_LE(row.u(0), upper + 1e-12);
    EXPECT_GE(row.u(0), lower - 1e-12);
    if (row.u_cmd(0) > upper) {
      ++clipped;
      EXPECT_DOUBLE_EQ(row.u(0), upper);
    }
  }
  EXPECT_GT(clipped, 1000);
  // Driven at the bound the joint approaches the no-load speed and never passes it.
  EXPECT_LT(tr.back().qd(0), wnl);
  EXPECT_GT(tr.back().qd(0), 0.9 * wnl);
  EXPECT_GT(r.metrics.saturated_fraction(0), 0.5);
}

TEST(Simulator, NonFiniteTorqueStopsTheRunNamingTimeAndQuantity) {
  const Model<double, 1> m = one_joint(0.5);
  Script<double, 1> c(m, ScriptParams<double, 1>{});
  c.nan_at_ = 37;
  SimOptions<1> o;
  o.duration_s = 0.1;
  const SimResult<1> r = simulate(m, c, rest_table(m, 1e-3, 0.1), VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), o);
  EXPECT_EQ(r.status, SimStatus::non_finite_torque);
  EXPECT_NEAR(r.fail_time_s, 0.037, 1e-12);
  EXPECT_STREQ(r.fail_quantity, "u1");
}

TEST(Simulator, InvalidOptionsAreRefused) {
  const Model<double, 1> m = one_joint(0.5);
  Script<double, 1> c(m, ScriptParams<double, 1>{});
  SimOptions<1> o;
  o.substep_s = 2 * o.period_s;
  EXPECT_STRNE(check_options(o), "");
  EXPECT_EQ(simulate(m, c, rest_table(m, 1e-3, 0.1), VecN<double, 1>::Zero(), VecN<double, 1>::Zero(), o).status,
            SimStatus::invalid_options);
  o = SimOptions<1>{};
  o.period_s = -1e-3;
  EXPECT_STRNE(check_options(o), "");
}

// The 6R arm under ISMC: RK4 at the default substep agrees with adaptive Dormand-Prince at tight tolerance,
// and the float controller stays close to the double one.
class SixR : public ::testing::Test {
 protected:
  Model6d plant = [] {
    RobotDescription d = *builtin_model("iust6r");
    d.payload.mass = 0.5;
    return d.model<double, 6>();
  }();
  Model6d nominal = builtin_model("iust6r")->model<double, 6>();
  VecN<double, 6> q0 = (VecN<double, 6>() << 0.0, -0.4, 0.3, 0.2, -0.5, 0.0).finished();
  VecN<double, 6> q1 = (VecN<double, 6>() << 0.5, -0.1, 0.6, -0.2, -0.2, 0.3).finished();
  JointTable<double, 6> table = tabulate(nominal, JointQuintic<double, 6>(q0, q1, 2.0), 1e-3, 2.5);
  IsmcParams<double, 6> params = [] {
    IsmcParams<double, 6> p;
    p.lambda.setConstant(10);
    p.f_b.setConstant(10);
    p.alpha.setConstant(2);
    p.beta.setConstant(10);
    p.gamma.setConstant(0.01);
    p.eps.setConstant(0.5);
    return p;
  }();
};

TEST_F(SixR, Rk4AgreesWithDormandPrince) {
  SimOptions<6> o;
  o.duration_s = 2.5;
  std::vector<SimTraceRow<6>> a, b;
  Ismc<double, 6> c1(nominal, params), c2(nominal, params);
  ASSERT_TRUE(simulate(plant, c1, table, q0, VecN<double, 6>::Zero(), o, &a).ok());
  o.integrator = Integrator::dopri5;
  ASSERT_TRUE(simulate(plant, c2, table, q0, VecN<double, 6>::Zero(), o, &b).ok());
  ASSERT_EQ(a.size(), b.size());
  double dq = 0;
  for (std::size_t k = 0; k < a.size(); ++k) dq = std::max(dq, (a[k].q - b[k].q).cwiseAbs().maxCoeff());
  EXPECT_LT(dq, 1e-6);
}

TEST_F(SixR, FloatControllerFollowsTheDoubleOne) {
  SimOptions<6> o;
  o.duration_s = 2.5;
  std::vector<SimTraceRow<6>> a, b;
  Ismc<double, 6> cd(nominal, params);
  IsmcParams<float, 6> pf;
  for (const auto& info : param_table<IsmcParams<float, 6>>) {
    const auto* di = find_param<IsmcParams<double, 6>>(info.name);
    ASSERT_NE(di, nullptr);
    pf.*(info.member) = (params.*(di->member)).template cast<float>();
  }
  const Model<float, 6> nominal_f = nominal.cast<float>();  // the controller refers to its model
  Ismc<float, 6> cf(nominal_f, pf);
  ASSERT_TRUE(simulate(plant, cd, table, q0, VecN<double, 6>::Zero(), o, &a).ok());
  ASSERT_TRUE(simulate(plant, cf, table, q0, VecN<double, 6>::Zero(), o, &b).ok());
  double dq = 0, du = 0, umax = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    dq = std::max(dq, (a[k].q - b[k].q).cwiseAbs().maxCoeff());
    du = std::max(du, (a[k].u - b[k].u).cwiseAbs().maxCoeff());
    umax = std::max(umax, a[k].u.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(dq, 1e-3);
  EXPECT_LT(du, 0.01 * umax);
}

}  // namespace
}  // namespace ismc
