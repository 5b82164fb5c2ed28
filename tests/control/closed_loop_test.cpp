// Closed-loop convergence of every controller on the exact model (nominal = plant) of the two-link arm
// (Table 2) and of the 6R arm, sampled at T = 1 ms with the torque held in between and the plant integrated
// by RK4. Each bound is derived in the comment above its test from the law's error dynamics; where a
// margin is added it is for the intra-sample variation of M(q) and c(q, qd) that the derivation neglects.
// Also: the reaching condition s s_dot < 0 of eq. (2.8) for SMC and boundary-layer SMC with a payload
// the controller does not know.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "control_test_support.hpp"
#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"

namespace ismc {
namespace {

using test::Plant;
using test::Sample;

constexpr double kT = 1e-3;     // control period (s)
constexpr int kSubsteps = 4;    // RK4 steps per period

struct Arm2 {
  static constexpr int N = 2;
  /// One model for the run (controllers refer to their nominal model, which must outlive them).
  static const Model<double, 2>& model() {
    static const Model<double, 2> m = test::description("two_link").model<double, 2>();
    return m;
  }
  static VecN<double, 2> target() { return {0.4, 1.0}; }
  static VecN<double, 2> initial_error() { return {0.3, -0.25}; }
};
struct Arm6 {
  static constexpr int N = 6;
  static const Model<double, 6>& model() {
    static const Model<double, 6> m = test::description("iust6r").model<double, 6>();
    return m;
  }
  // The paper's initial state of Section 6.2.2 as the target.
  static VecN<double, 6> target() { return (VecN<double, 6>() << -0.1, -0.44, 0.2, 0.65, -1.1, 0.0).finished(); }
  static VecN<double, 6> initial_error() { return (VecN<double, 6>() << 0.3, -0.2, 0.25, -0.3, 0.2, -0.25).finished(); }
};

/// Regulation run from q(0) = target + initial_error, qd(0) = 0, constant reference; returns the samples.
template <typename Arm, typename C>
std::vector<Sample<Arm::N>> regulate(C& ctrl, double duration, double T = kT, double error_scale = 1.0) {
  Plant<Arm::N> plant(Arm::model());
  plant.q = Arm::target() + error_scale * Arm::initial_error();
  std::vector<Sample<Arm::N>> out;
  out.reserve(static_cast<std::size_t>(duration / T) + 2);
  test::run_closed_loop<Arm::N>(ctrl, plant, test::constant_reference<Arm::N>(Arm::target()), T, kSubsteps,
                                duration,
                                [&](const Sample<Arm::N>& s) { out.push_back(s); });
  return out;
}

template <int N> VecN<double, N> err(const Sample<N>& s) { return s.in.q - s.in.q_des; }
template <int N> VecN<double, N> derr(const Sample<N>& s) { return s.in.qd - s.in.qd_des; }

/// H = M^-1 dg/dq (the gravity stiffness seen through the inertia) at q, by central differences of g.
template <int N> MatN<double, N> gravity_stiffness(const Model<double, N>& model, Data<double, N>& data,
                                                   const VecN<double, N>& q) {
  MatN<double, N> G;
  const double h = 1e-6;
  for (int j = 0; j < N; ++j) {
    VecN<double, N> qp = q, qm = q;
    qp(j) += h;
    qm(j) -= h;
    const VecN<double, N> gp = gravity(model, data, qp);
    G.col(j) = (gp - gravity(model, data, qm)) / (2 * h);
  }
  return mass_matrix(model, data, q).inverse() * G;
}

// ---------------------------------------------------------------------------------------------------------
// Computed torque. On the exact model and between samples q_dd = a_k up to the change of M(q), c(q, qd)
// and g(q) within the hold, so each joint's error is the double integrator e_dd = -Kp e_k - Kd e_dot_k
// under zero-order hold. Its exact discrete solution x_{k+1} = Phi x_k + Gamma u_k (Phi = [1 T; 0 1],
// Gamma = [T^2/2; T]) differs from the closed form of e_dd + Kd e_dot + Kp e = 0 (critically damped,
// omega = sqrt(Kp)):   e(t) = (e0 + (e_dot0 + omega e0) t) exp(-omega t)
// by a discretisation error D computed exactly here.
// - Two-link (horizontal, g = 0): the neglected terms are second order in the error (M and c change with
//   q and qd, c is quadratic in qd), so from e0 = 0.1 rad the run must follow the closed form within
//   D + 10 % and the discrete solution within 10 % of D.
// - 6R: the hold of the gravity torque adds q_dd - a_k = -H (q(t) - q_k), H = M^-1 dg/dq, a forcing of at most
//   T sum_j |H_ij| |e_dot_j| on joint i, first order like D and not in the double-integrator model. Through
//   the critically damped error filter (its impulse response t exp(-omega t) has L1 norm 1 / omega^2) it
//   moves e_i by at most T max_t (sum_j |H_ij| |e_dot_j|) / omega^2. The deviation from the closed form must
//   stay within D plus that (10 % margin), and be first order in T: halving T halves it (ratio 2 within 10 %).
template <int N>
double zoh_discretisation_error(const std::vector<Sample<N>>& run, int i, double e0, double omega, double T,
                                double* max_dev_cf, double* max_dev_zoh) {
  double e = e0, ed = 0.0, disc = 0.0;
  *max_dev_cf = *max_dev_zoh = 0.0;
  for (const auto& s : run) {
    const double cf = (e0 + omega * e0 * s.t) * std::exp(-omega * s.t);
    *max_dev_cf = std::max(*max_dev_cf, std::abs(err(s)(i) - cf));
    *max_dev_zoh = std::max(*max_dev_zoh, std::abs(err(s)(i) - e));
    disc = std::max(disc, std::abs(e - cf));
    const double u = -omega * omega * e - 2.0 * omega * ed;
    e += T * ed + 0.5 * T * T * u;
    ed += T * u;
  }
  return disc;
}

template <typename Arm> ComputedTorque<double, Arm::N> critically_damped_ctc(double omega) {
  ComputedTorqueParams<double, Arm::N> p;
  p.kp.setConstant(omega * omega);
  p.kd.setConstant(2.0 * omega);
  return ComputedTorque<double, Arm::N>(Arm::model(), p);
}

TEST(ClosedLoop, ComputedTorqueFollowsTheClosedFormTwoLink) {
  const double omega = 10.0, scale = 1.0 / 3.0;
  auto ctrl = critically_damped_ctc<Arm2>(omega);
  const auto run = regulate<Arm2>(ctrl, 1.5, kT, scale);
  for (int i = 0; i < 2; ++i) {
    double dev_cf, dev_zoh;
    const double disc = zoh_discretisation_error<2>(run, i, scale * Arm2::initial_error()(i), omega, kT, &dev_cf, &dev_zoh);
    EXPECT_GT(disc, 1e-5) << "the discretisation error is not negligible at 1 ms";
    EXPECT_LE(dev_cf, 1.1 * disc) << "joint " << i;
    EXPECT_LE(dev_zoh, 0.1 * disc) << "joint " << i;
  }
}

TEST(ClosedLoop, ComputedTorqueConvergesToTheClosedFormAtFirstOrder6R) {
  const double omega = 10.0;
  auto c1 = critically_damped_ctc<Arm6>(omega), c2 = critically_damped_ctc<Arm6>(omega);
  const auto r1 = regulate<Arm6>(c1, 1.5, kT), r2 = regulate<Arm6>(c2, 1.5, kT / 2);
  const Model<double, 6> model = Arm6::model();
  Data<double, 6> data(model);
  std::vector<MatN<double, 6>> H;
  for (const auto& s : r1) H.push_back(gravity_stiffness<6>(model, data, s.in.q).cwiseAbs());
  for (int i = 0; i < 6; ++i) {
    const double e0 = Arm6::initial_error()(i);
    double d1, d2, z;
    zoh_discretisation_error<6>(r1, i, e0, omega, kT, &d1, &z);
    zoh_discretisation_error<6>(r2, i, e0, omega, kT / 2, &d2, &z);
    EXPECT_NEAR(d1 / d2, 2.0, 0.2) << "joint " << i;
    const double disc = zoh_discretisation_error<6>(r1, i, e0, omega, kT, &d1, &z);
    double forcing = 0.0;
    for (std::size_t k = 0; k < r1.size(); ++k)
      forcing = std::max(forcing, H[k].row(i).dot(derr(r1[k]).cwiseAbs()));
    EXPECT_LE(d1, 1.1 * (disc + kT * forcing / (omega * omega))) << "joint " << i;
  }
}

// ---------------------------------------------------------------------------------------------------------
// SMC on the exact model, regulation. Over one hold q_dd = a_k = -lambda e_dot_k - K sgn(s_k), hence
//   s_{k+1} = s_k - T K sgn(s_k) + (lambda T^2 / 2) a_k.
// Reaching: |s| falls by at least T K (1 - lambda T/2) - lambda^2 T^2 |e_dot|/2 per sample until
// |s| <= T K; reached by t_r <= |s0| / (K (1 - lambda T)) + T. Afterwards |s| stays in the band
//   B = T K (1 + lambda T / 2) + lambda^2 T^2 max|e_dot| / 2
// and, from e_dot + lambda e = s, |e(t)| <= |e(t_r)| exp(-lambda (t - t_r)) + B / lambda.
template <typename Arm> void smc_reaches_and_stays_in_the_band(double lambda, double K) {
  constexpr int N = Arm::N;
  SmcParams<double, N> p;
  p.lambda.setConstant(lambda);
  p.k.setConstant(K);
  Smc<double, N> ctrl(Arm::model(), p);
  const auto run = regulate<Arm>(ctrl, 3.0);
  for (int i = 0; i < N; ++i) {
    const double s0 = std::abs(run.front().out.s(i));
    double max_ed = 0.0;
    for (const auto& s : run) max_ed = std::max(max_ed, std::abs(derr(s)(i)));
    const double band = 1.1 * (kT * K * (1 + lambda * kT / 2) + lambda * lambda * kT * kT * max_ed / 2);
    const double t_r = s0 / (K * (1 - lambda * kT)) + kT;
    double e_r = -1.0;
    bool reached = false;
    for (const auto& s : run) {
      const double si = std::abs(s.out.s(i));
      if (!reached && si <= band) {
        reached = true;
        e_r = std::abs(err(s)(i));
        EXPECT_LE(s.t, t_r) << "joint " << i;
        continue;
      }
      if (!reached) {
        // Reaching at no less than the rate K (1 - lambda T): |s(t)| <= |s0| - K (1 - lambda T) t + 2 K T.
        ASSERT_LE(si, s0 - K * (1 - lambda * kT) * s.t + 2 * K * kT) << "joint " << i << " t " << s.t;
        continue;
      }
      ASSERT_LE(si, band) << "joint " << i << " t " << s.t;
      ASSERT_LE(std::abs(err(s)(i)), e_r * std::exp(-lambda * (s.t - t_r)) + band / lambda)
          << "joint " << i << " t " << s.t;
    }
    EXPECT_TRUE(reached) << "joint " << i;
  }
}

TEST(ClosedLoop, SmcReachesTheSurfaceAndStaysInTheBandTwoLink) {
  smc_reaches_and_stays_in_the_band<Arm2>(2.0, 10.0);  // Section 6.1
}
TEST(ClosedLoop, SmcReachesTheSurfaceAndStaysInTheBand6R) { smc_reaches_and_stays_in_the_band<Arm6>(10.0, 10.0); }

// ---------------------------------------------------------------------------------------------------------
// Continuous laws (boundary-layer SMC, ISMC) on the exact model, regulation. Over one hold
// q_dd(t_k + tau) = a_k - H (q(t_k + tau) - q_k) + (second order), with H = M^-1 dg/dq (the hold of the gravity
// torque; 0 for the horizontal two-link arm), which gives
//   s_{k+1} = (1 - T g_k) s_k + (T^2 / 2) (lambda a_k - H e_dot_k),   g_k = w(s_k) / s_k in [c, g_max],
// with a_k = -lambda e_dot_k - w(s_k). For ISMC on |s| <= |s0|, g >= c = gamma + f_b tanh(|s0|/eps) / |s0|
// (tanh(x)/x decreases) and g <= g_max = (f_b + alpha) / eps + gamma; for boundary-layer SMC c = K / max(|s0|, Phi),
// g_max = K / Phi. With T g_max < 1, |1 - T g| <= 1 - T c, so |s_k| <= b_k, the majorant
//   b_{k+1} = (1 - T c + lambda T^2 g_max / 2) b_k + (T^2 / 2) (lambda^2 |e_dot_k| + sum_j |H_ij| |e_dot_j,k|),
// b_0 = |s0| (checked with 10 % for the second-order terms). With c > lambda, e_dot + lambda e = s gives
//   |e(t)| <= (|e0| + |s0| / (c - lambda)) exp(-lambda t)   (5 % margin: the b_k forcing slows the rate by
//   O(T), i.e. less than 1e-3 relative here).
// Once s has decayed (at c >> lambda) the error decays at lambda: the discrete slow mode is exp(-lambda T) up to
// O((lambda^2 + |H|) T / g), so the measured rate matches lambda to 1 %.
template <typename Arm, typename C>
void continuous_law_converges(C& ctrl, const VecN<double, Arm::N>& lambda, const VecN<double, Arm::N>& c_of_s0,
                              const VecN<double, Arm::N>& g_max, double duration, double rate_from, double rate_to) {
  constexpr int N = Arm::N;
  const auto run = regulate<Arm>(ctrl, duration);
  const Model<double, N> model = Arm::model();
  Data<double, N> data(model);
  std::vector<MatN<double, N>> H;
  for (const auto& s : run) H.push_back(gravity_stiffness<N>(model, data, s.in.q).cwiseAbs());
  for (int i = 0; i < N; ++i) {
    const double s0 = std::abs(run.front().out.s(i)), e0 = std::abs(err(run.front())(i));
    const double c = c_of_s0(i), l = lambda(i);
    ASSERT_GT(c, l) << "the derivation needs c > lambda";
    ASSERT_LT(kT * g_max(i), 1.0) << "the derivation needs T g_max < 1";
    double b = s0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const auto& s = run[k];
      ASSERT_LE(std::abs(s.out.s(i)), b + 1e-13) << "joint " << i << " t " << s.t;
      ASSERT_LE(std::abs(err(s)(i)), 1.05 * (e0 + s0 / (c - l)) * std::exp(-l * s.t) + 1e-13)
          << "joint " << i << " t " << s.t;
      const double forcing = l * l * std::abs(derr(s)(i)) + H[k].row(i).dot(derr(s).cwiseAbs());
      b = (1 - kT * c + l * kT * kT * g_max(i) / 2) * b + 1.1 * kT * kT / 2 * forcing;
    }
    const auto at = [&](double t) { return std::abs(err(run[static_cast<std::size_t>(std::lround(t / kT))])(i)); };
    const double rate = std::log(at(rate_from) / at(rate_to)) / (rate_to - rate_from);
    EXPECT_NEAR(rate, l, 1e-2 * l) << "joint " << i;
    EXPECT_LT(at(duration), 1e-6 * e0) << "joint " << i;
  }
}

TEST(ClosedLoop, BoundaryLayerSmcConvergesAtLambdaTwoLink) {
  BoundaryLayerSmcParams<double, 2> p;  // K = 10, lambda = 2, Phi = 0.1
  BoundaryLayerSmc<double, 2> ctrl(Arm2::model(), p);
  const VecN<double, 2> s0 = (p.lambda.cwiseProduct(Arm2::initial_error())).cwiseAbs();
  const VecN<double, 2> c = p.k.cwiseQuotient(s0.cwiseMax(p.phi));
  continuous_law_converges<Arm2>(ctrl, p.lambda, c, p.k.cwiseQuotient(p.phi), 8.0, 2.0, 6.0);
}

TEST(ClosedLoop, BoundaryLayerSmcConvergesAtLambda6R) {
  BoundaryLayerSmcParams<double, 6> p;
  p.lambda.setConstant(10.0);
  p.k.setConstant(50.0);
  p.phi.setConstant(0.5);
  BoundaryLayerSmc<double, 6> ctrl(Arm6::model(), p);
  const VecN<double, 6> s0 = (p.lambda.cwiseProduct(Arm6::initial_error())).cwiseAbs();
  const VecN<double, 6> c = p.k.cwiseQuotient(s0.cwiseMax(p.phi));
  continuous_law_converges<Arm6>(ctrl, p.lambda, c, p.k.cwiseQuotient(p.phi), 2.0, 0.5, 1.5);
}

template <int N> VecN<double, N> ismc_g_max(const IsmcParams<double, N>& p) {
  return (p.f_b + p.alpha).cwiseQuotient(p.eps) + p.gamma;
}

template <int N> VecN<double, N> ismc_c(const IsmcParams<double, N>& p, const VecN<double, N>& e0) {
  VecN<double, N> c;
  for (int i = 0; i < N; ++i) {
    const double s0 = std::abs(p.lambda(i) * e0(i));
    c(i) = p.gamma(i) + p.f_b(i) * std::tanh(s0 / p.eps(i)) / s0;
  }
  return c;
}

TEST(ClosedLoop, IsmcConvergesAtLambdaTwoLink) {
  const IsmcParams<double, 2> p;  // Section 6.1
  Ismc<double, 2> ctrl(Arm2::model(), p);
  continuous_law_converges<Arm2>(ctrl, p.lambda, ismc_c<2>(p, Arm2::initial_error()), ismc_g_max<2>(p), 8.0, 2.0,
                                 6.0);
}

TEST(ClosedLoop, IsmcConvergesAtLambda6R) {
  IsmcParams<double, 6> p;  // Table 6
  p.lambda.setConstant(10.0);
  p.f_b << 100, 100, 100, 100, 150, 150;
  p.alpha.setConstant(2.0);
  p.beta.setConstant(10.0);
  p.gamma.setConstant(0.01);
  p.eps.setConstant(0.5);
  Ismc<double, 6> ctrl(Arm6::model(), p);
  continuous_law_converges<Arm6>(ctrl, p.lambda, ismc_c<6>(p, Arm6::initial_error()), ismc_g_max<6>(p), 2.0, 0.5,
                                 1.5);
}

// ---------------------------------------------------------------------------------------------------------
// PD with exact gravity compensation, regulation: V = 1/2 e_dot^T M(q) e_dot + 1/2 e^T Kp e has
// V_dot = -e_dot^T Kd e_dot <= 0 in continuous time, so V never grows (the hold adds a relative
// O(T Kp / Kd) per sample, allowed as 1e-3) and |e_i| <= sqrt(2 V(0) / Kp_i) throughout. Near the target the
// loop is the linear M(q_d) e_dd + Kd e_dot + Kp e = 0, whose slowest decay rate sigma (eigenvalues of
// [0 I; -M^-1 Kp -M^-1 Kd]) is computed here; V, quadratic in the state, decays locally at 2 sigma, and must
// have fallen by at least exp(-1.5 sigma t) by the end of the run (the remaining factor exp(-0.5 sigma t)
// covers the transient before the local rate sets in).
template <typename Arm> void pd_gravity_decreases_the_energy(const VecN<double, Arm::N>& kp, const VecN<double, Arm::N>& kd,
                                                            double duration) {
  constexpr int N = Arm::N;
  PdGravityParams<double, N> p;
  p.kp = kp;
  p.kd = kd;
  PdGravity<double, N> ctrl(Arm::model(), p);
  const Model<double, N> model = Arm::model();
  Data<double, N> data(model);
  const auto run = regulate<Arm>(ctrl, duration);
  const auto V = [&](const Sample<N>& s) {
    const VecN<double, N> e = err(s), ed = derr(s);
    return 0.5 * ed.dot(mass_matrix(model, data, s.in.q) * ed) + 0.5 * e.dot(kp.cwiseProduct(e));
  };
  const double V0 = V(run.front());
  double prev = V0;
  for (const auto& s : run) {
    const double v = V(s);
    ASSERT_LE(v, prev * (1 + 1e-3) + 1e-15) << "t " << s.t;
    prev = std::min(prev, v);
    for (int i = 0; i < N; ++i) ASSERT_LE(std::abs(err(s)(i)), std::sqrt(2 * V0 / kp(i)) * (1 + 1e-3));
  }
  Eigen::Matrix<double, 2 * N, 2 * N> A = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  const MatN<double, N> Minv = mass_matrix(model, data, Arm::target()).inverse();
  A.template topRightCorner<N, N>().setIdentity();
  A.template bottomLeftCorner<N, N>() = -Minv * kp.asDiagonal();
  A.template bottomRightCorner<N, N>() = -Minv * kd.asDiagonal();
  const double sigma = -A.eigenvalues().real().maxCoeff();
  ASSERT_GT(sigma, 0.0);
  ASSERT_GT(sigma * duration, 5.0) << "run too short to show the decay";
  EXPECT_LT(V(run.back()), V0 * std::exp(-1.5 * sigma * duration));
}

TEST(ClosedLoop, PdGravityDecreasesTheEnergyTwoLink) {
  pd_gravity_decreases_the_energy<Arm2>(VecN<double, 2>(100, 100), VecN<double, 2>(20, 20), 10.0);
}

TEST(ClosedLoop, PdGravityDecreasesTheEnergy6R) {
  // Gains scaled to each joint's own inertia M_ii(q_d) (the wrist's is orders of magnitude below the base's),
  // which keeps T |eig(M^-1 Kd)| well inside the sampled-data limit.
  const Model<double, 6> model = Arm6::model();
  Data<double, 6> data(model);
  const VecN<double, 6> m = mass_matrix(model, data, Arm6::target()).diagonal();
  // 4 s: long enough for sigma t > 5, short enough that V stays far above its rounding floor (about 1e-25).
  pd_gravity_decreases_the_energy<Arm6>(100.0 * m, 10.0 * m, 4.0);
}

// ---------------------------------------------------------------------------------------------------------
// Reaching condition (2.8) with a model error: the plant carries the paper's 0.1 kg disturbance payload
// (Section 6.1) at the tip that the nominal model does not know. With B = M^-1 M^ the sliding dynamics are
// s_dot = (B - I) a_r - B K sgn(s) + M^-1 (c^ - c); on this arm B stays diagonally dominant (B_22 - |B_21| >= 0.3
// for q2 in [0.9, 1.5]) so K = 10 exceeds the uncertainty and s_i s_dot_i < 0 must hold at every sample where
// s_i is outside the layer (s_i != 0 for SMC, |s_i| > Phi for the boundary-layer law). s_dot is taken from
// the plant's acceleration right after the new command: s_dot = q_dd - qdd_des + lambda e_dot.
template <typename C> void reaching_condition_holds_outside_the_layer(C& ctrl, double layer) {
  Plant<2> plant(Arm2::model().with_payload(Payload<double>{0.1, Vec3<double>::Zero()}));
  const VecN<double, 2> q0(0.4, 1.0), A(0.5, 0.25);
  // Start off the surface (s0 = (1.0, -0.8) rad/s) so that both joints have a reaching phase of ~0.1 s.
  plant.q = q0 + VecN<double, 2>(0.3, -0.25);
  plant.qd = VecN<double, 2>(0.4, -0.3);
  const auto& p = ctrl.params();
  int outside = 0;
  test::run_closed_loop<2>(ctrl, plant, test::cosine_reference<2>(q0, A, 1.0), kT, kSubsteps, 6.0,
                           [&](const Sample<2>& s) {
                             for (int i = 0; i < 2; ++i) {
                               const double si = s.out.s(i);
                               if (!(std::abs(si) > layer)) continue;
                               ++outside;
                               const double sdot = s.qdd_plant(i) - s.in.qdd_des(i) + p.lambda(i) * derr(s)(i);
                               ASSERT_LT(si * sdot, 0.0) << "joint " << i << " t " << s.t << " s " << si;
                             }
                           });
  EXPECT_GT(outside, 150);
}

const Model<double, 2>& nominal_without_payload() {
  static const Model<double, 2> m = Arm2::model().with_payload(Payload<double>{});
  return m;
}

TEST(ClosedLoop, SmcReachingConditionWithPayloadMismatch) {
  Smc<double, 2> ctrl(nominal_without_payload(), SmcParams<double, 2>{});  // K = 10, lambda = 2
  reaching_condition_holds_outside_the_layer(ctrl, 0.0);
}

TEST(ClosedLoop, BoundaryLayerSmcReachingConditionWithPayloadMismatch) {
  BoundaryLayerSmcParams<double, 2> p;
  p.phi.setConstant(0.02);
  BoundaryLayerSmc<double, 2> ctrl(nominal_without_payload(), p);
  reaching_condition_holds_outside_the_layer(ctrl, 0.02);
}

}  // namespace
}  // namespace ismc
