#pragma once
/// @file
/// What every joint controller of ismc shares: the input and output of one control sample, the C++20
/// concept JointController that the simulator, the DLCC search and the firmware task accept, and the
/// non-virtual base that refers to the nominal model and holds its own workspace and the validated parameters.
///
/// Model and Data (CONVENTIONS.md; Pinocchio shares its Model the same way): a controller keeps a const
/// reference to the nominal model it was built from, never a copy, so that the firmware and its controller
/// hold one Model in RAM. The model must outlive the controller; a constructor from a temporary Model is
/// deleted in every law, so `Ismc<double, 6> c(plant.with_payload(p), params)` does not compile (name the
/// model first). Each controller has its own Data workspace: two controllers may share one Model, not a Data.
///
/// Sign conventions (all controllers): tracking error e = q - q_des, e_dot = qd - qd_des (the paper's
/// x~ = x - x_d, eq. (2.3)); sliding variable s = e_dot + Lambda e (eq. (2.4)); the command tau is the joint
/// torque (N m) that the drive should apply, in the same sense as q (eq. (3.1): M qdd + c + g = u).

#include <cmath>
#include <concepts>
#include <cstdint>
#include <type_traits>

#include "ismc/control/mass_times.hpp"
#include "ismc/control/params.hpp"
#include "ismc/core/fast_math.hpp"
#include "ismc/core/status.hpp"
#include "ismc/core/types.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "ismc/dynamics/rnea_fixed.hpp"
#include "ismc/model/data.hpp"
#include "ismc/model/model.hpp"

namespace ismc {

/// One control sample's input: the measured state and the reference at the sample instant.
template <typename S, int N> struct ControlInput {
  VecN<S, N> q = VecN<S, N>::Zero();        ///< measured joint angles (rad)
  VecN<S, N> qd = VecN<S, N>::Zero();       ///< measured joint speeds (rad/s)
  VecN<S, N> q_des = VecN<S, N>::Zero();    ///< desired joint angles (rad)
  VecN<S, N> qd_des = VecN<S, N>::Zero();   ///< desired joint speeds (rad/s)
  VecN<S, N> qdd_des = VecN<S, N>::Zero();  ///< desired joint accelerations (rad/s^2)
  S dt = S(1e-3);                           ///< sample period (s), finite and > 0
};

/// Per-sample flags of a ControlOutput.
struct ControlFlags {
  /// Bit i set: joint i's correction is in its saturated region this sample: s_i != 0 for SMC (sgn at its
  /// full gain), |s_i| >= Phi_i for boundary-layer SMC, |s_i| >= eps_i for ISMC (tanh beyond 0.76), s_i != 0
  /// for super-twisting (the sgn of its integral), as SMC or boundary-layer SMC for adaptive SMC (phi = 0 or
  /// not). Always 0 for PD and computed torque.
  std::uint32_t outside_layer = 0;
  /// The update refused its input or parameters (status != ok); every vector of the output is zero.
  bool rejected = false;
  /// tau_eq and tau_corr hold the torque decomposition (false when it was switched off with
  /// set_torque_split(false); then both are zero).
  bool split_valid = false;
};

/// One control sample's output.
///   tau = tau_eq + tau_corr (up to rounding when split_valid).
template <typename S, int N> struct ControlOutput {
  VecN<S, N> tau = VecN<S, N>::Zero();       ///< torque command (N m)
  VecN<S, N> s = VecN<S, N>::Zero();         ///< sliding variable e_dot + Lambda e (rad/s); zero for PD and CTC
  VecN<S, N> tau_eq = VecN<S, N>::Zero();    ///< equivalent (model-based) part (N m), eq. (2.5)-(2.6)
  VecN<S, N> tau_corr = VecN<S, N>::Zero();  ///< correction/switching part (N m): the part that chatters
  ControlFlags flags{};

  void set_zero() noexcept {
    tau.setZero();
    s.setZero();
    tau_eq.setZero();
    tau_corr.setZero();
    flags = ControlFlags{};
  }
};

/// The shape every controller has (CONVENTIONS.md, "One controller shape"): built from the nominal model
/// (a Model carrying the payload estimate, which the controller refers to and which must outlive it) and
/// validated parameters; reset() and update() are noexcept
/// and allocate nothing; update returns a Status and, unless it is ok, a zero torque.
template <typename C>
concept JointController =
    requires {
      typename C::Scalar;
      typename C::Params;
      { C::dof } -> std::convertible_to<int>;
      { C::kName } -> std::convertible_to<const char*>;
    } && ControllerParams<typename C::Params> &&
    std::constructible_from<C, const Model<typename C::Scalar, C::dof>&, const typename C::Params&> &&
    requires(C& c, const C& cc, const ControlInput<typename C::Scalar, C::dof>& in,
             ControlOutput<typename C::Scalar, C::dof>& out, const typename C::Params& p) {
      { c.reset() } noexcept;
      { c.update(in, out) } noexcept -> std::same_as<Status>;
      { c.set_params(p) } noexcept -> std::same_as<Status>;
      { cc.params() } noexcept -> std::same_as<const typename C::Params&>;
      { cc.nominal() } noexcept -> std::same_as<const Model<typename C::Scalar, C::dof>&>;
    };

/// How a sliding law is sampled: the parameter `discretization` of SMC, boundary-layer SMC and ISMC
/// (controller.discretization in a scenario: explicit | implicit), per joint.
/// - explicit (0, the default): the continuous law evaluated at the sample and held, as the paper's board runs
///   eq. (2.22) and (3.3)-(3.4).
/// - implicit (1): backward Euler (Acary & Brogliato, Systems & Control Letters 59, 2010; Brogliato & Polyakov,
///   IJRNC 31(9), 2021). On the nominal model the sampled sliding dynamics are s_next = s_k + T a_corr; the
///   implicit method takes the correction at the end of the sample, a_corr = -phi(s_next), and solves for it:
///   SMC      a_corr = -K Sgn(s_next)      ->  a_corr = -K sat(s_k / (K T))          (a projection)
///   BL-SMC   a_corr = -K sat(s_next/Phi)  ->  a_corr = -K sat(s_k / (Phi + K T))
///   ISMC     a_corr = -w(s_next)          ->  s_next + T w(s_next) = s_k, one root (w odd and increasing),
///                                             safeguarded Newton steps (ismc.hpp, ismc_implicit_root)
///   The correction then never overshoots the surface within a sample, so the explicit law's period-2
///   chattering (T times the slope of the correction above 2) cannot arise, whatever T.
inline constexpr const char* kDiscretizations[] = {"explicit", "implicit", nullptr};

/// The descriptor row of `discretization` for a sliding law's Params P (member P::discretization).
template <typename P> constexpr ParamInfo<P> discretization_row() noexcept {
  return ParamInfo<P>{"discretization", "1", 0.0, 1.0, false, 0.0,
                      "explicit (0): the law evaluated at the sample; implicit (1): backward Euler (Acary-Brogliato)",
                      &P::discretization, kDiscretizations};
}

namespace detail {

/// Whether joint i of p runs the implicit discretisation.
template <typename P> constexpr bool is_implicit(const P& p, int i) noexcept {
  return p.discretization(i) != typename P::Scalar(0);
}

/// The sliding variable s = e_dot + Lambda e (eq. (2.4)) and the equivalent acceleration
/// a_r = qdd_des - Lambda e_dot (from s_dot = 0, eq. (2.6)) of one sample: the start of every sliding law.
template <typename S, int N>
void sliding_surface(const VecN<S, N>& lambda, const ControlInput<S, N>& in, VecN<S, N>& s, VecN<S, N>& a_r) noexcept {
  const VecN<S, N> e = in.q - in.q_des;
  const VecN<S, N> ed = in.qd - in.qd_des;
  s = ed + lambda.cwiseProduct(e);
  a_r = in.qdd_des - lambda.cwiseProduct(ed);
}

/// sgn with sgn(0) = 0 (the paper's sgn in eq. (2.7) and (2.22)).
template <typename S> constexpr S sgn(S x) noexcept { return x > S(0) ? S(1) : (x < S(0) ? S(-1) : S(0)); }

/// non_finite_input if any number of the input is NaN or infinite, invalid_parameter if dt <= 0.
/// (math::all_finite: an exponent test on the bits, not Eigen's allFinite, which computes x - x.)
template <typename S, int N> Status check_input(const ControlInput<S, N>& in) noexcept {
  if (!math::all_finite(in.q) || !math::all_finite(in.qd) || !math::all_finite(in.q_des) ||
      !math::all_finite(in.qd_des) || !math::all_finite(in.qdd_des) || !math::is_finite(in.dt))
    return Status::non_finite_input;
  if (!(in.dt > S(0))) return Status::invalid_parameter;
  return Status::ok;
}

/// State and plumbing shared by the controllers (non-virtual; each controller derives from it and
/// supplies update()). Refers to the nominal model (a const reference: the caller keeps the Model alive for
/// the controller's lifetime), holds its own Data workspace and the parameters.
template <typename S, int N, typename P> class ControllerBase {
 public:
  using Scalar = S;
  using Params = P;
  static constexpr int dof = N;
  static_assert(N >= 1 && N <= 32, "joint masks are 32 bits wide");

  /// Parameters that fail validate() are kept, and every update() then refuses with their status (so a
  /// NaN gain from a link or a file ends in a zero torque, never in a NaN one).
  ControllerBase(const Model<S, N>& nominal, const P& params)
      : model_(nominal), data_(model_), fixed_(model_), params_(params), params_status_(params.validate()) {}
  /// A temporary model would dangle: the controller keeps a reference.
  ControllerBase(Model<S, N>&&, const P&) = delete;

  const Model<S, N>& nominal() const noexcept { return model_; }
  /// In float: whether the Newton-Euler pass may be the fixed-point one (dynamics/rnea_fixed.hpp; on by
  /// default, as on the board). Off, every sample runs the float pass (tests compare the two arithmetics).
  void set_fixed_point(bool on) noexcept { fixed_on_ = on; }
  const P& params() const noexcept { return params_; }
  /// Status of the parameters in use (ok unless the constructor got invalid ones).
  Status params_status() const noexcept { return params_status_; }

  /// Replaces the parameters if they pass validate(); otherwise keeps the old ones and returns why.
  /// Between samples only (not thread-safe with update()).
  Status set_params(const P& p) noexcept {
    const Status st = p.validate();
    if (st != Status::ok) return st;
    params_ = p;
    params_status_ = Status::ok;
    return Status::ok;
  }

  /// Whether update() fills tau_eq and tau_corr. Model-based laws need one extra inertia pass (about 0.6 of
  /// an RNEA without trigonometry, see mass_times.hpp) for it; the firmware may switch it off.
  void set_torque_split(bool on) noexcept { torque_split_ = on; }
  bool torque_split() const noexcept { return torque_split_; }

  /// Resets the controller state: the sample counter and the last status. Parameters, the nominal model
  /// and the torque-split option are configuration, not state, and are kept. A law with memory between
  /// samples (super-twisting's integral, adaptive SMC's gain) clears it in its own reset(), so that after
  /// reset() the next update gives exactly what a freshly built controller would.
  void reset() noexcept {
    samples_ = 0;
    last_status_ = Status::ok;
  }

  /// Updates that returned Status::ok since construction or reset().
  std::uint32_t samples() const noexcept { return samples_; }
  /// Status of the last update() (ok before the first).
  Status last_status() const noexcept { return last_status_; }

 protected:
  /// Common entry checks; on failure zeroes the output and records the status.
  Status accept(const ControlInput<S, N>& in, ControlOutput<S, N>& out) noexcept {
    Status st = params_status_;
    if (st == Status::ok) st = check_input(in);
    if (st != Status::ok) return reject(out, st);
    // The caller may reuse one output object: nothing of the previous sample may survive. Every law writes
    // tau; the model-based helper writes or zeroes the split; the sliding laws overwrite s.
    out.s.setZero();
    out.flags = ControlFlags{};
    return Status::ok;
  }
  /// Common exit: a non-finite torque is refused (zero output, non_finite_output).
  Status finish(ControlOutput<S, N>& out) noexcept {
    if (!math::all_finite(out.tau) || !math::all_finite(out.s) || !math::all_finite(out.tau_eq) ||
        !math::all_finite(out.tau_corr))
      return reject(out, Status::non_finite_output);
    ++samples_;
    last_status_ = Status::ok;
    return Status::ok;
  }
  /// The model-based laws' torque: tau = c^ + g^ + M^ (a_eq + a_corr) as one Newton-Euler pass
  /// rnea(q, qd, a_eq + a_corr); with the split on, tau_corr = M^ a_corr by mass_times_cached (reusing the
  /// pass's joint rotations) and tau_eq = tau - tau_corr, so tau = tau_eq + tau_corr up to one rounding.
  /// In float (the board, and its host twin) the pass is the fixed-point one of dynamics/rnea_fixed.hpp
  /// whenever the model fits its formats and the sample lies in its envelope, else the float pass.
  void model_based_torque(const ControlInput<S, N>& in, const VecN<S, N>& a_eq, const VecN<S, N>& a_corr,
                          ControlOutput<S, N>& out) noexcept {
    bool done = false;
    if constexpr (kFixedPass)
      if (fixed_on_) done = fixed_.compute(in.q, in.qd, a_eq, out.tau, &a_corr);
    if (!done) out.tau = rnea(model_, data_, in.q, in.qd, VecN<S, N>(a_eq + a_corr));
    if (torque_split_) {
      if constexpr (kFixedPass) detail::update_joint_rotations(model_, data_, in.q);  // the fixed pass leaves data_ alone
      out.tau_corr = mass_times_cached(model_, data_, a_corr);
      out.tau_eq = out.tau - out.tau_corr;
      out.flags.split_valid = true;
    } else {
      out.tau_corr.setZero();
      out.tau_eq.setZero();
    }
  }
  /// tau = rnea(q, qd, qdd) of the nominal model: the fixed-point pass in float where it applies (above).
  void inverse_dynamics(const VecN<S, N>& q, const VecN<S, N>& qd, const VecN<S, N>& qdd, VecN<S, N>& tau) noexcept {
    if constexpr (kFixedPass)
      if (fixed_on_ && fixed_.compute(q, qd, qdd, tau)) return;
    tau = rnea(model_, data_, q, qd, qdd);
  }
  Status reject(ControlOutput<S, N>& out, Status st) noexcept {
    out.set_zero();
    out.flags.rejected = true;
    last_status_ = st;
    return st;
  }

  /// The fixed-point pass is the board's (float) arithmetic; double keeps the float-free kernels of rnea.hpp.
  static constexpr bool kFixedPass = std::is_same_v<S, float>;
  struct NoFixedPass {
    explicit NoFixedPass(const Model<S, N>&) noexcept {}
  };

  const Model<S, N>& model_;  ///< the nominal model (not owned)
  Data<S, N> data_;
  /// The nominal model's fixed-point constants (float only; built once, from model_).
  [[no_unique_address]] std::conditional_t<kFixedPass, RneaFixed<N>, NoFixedPass> fixed_;
  P params_;
  Status params_status_ = Status::ok;
  bool torque_split_ = true;
  bool fixed_on_ = true;
  std::uint32_t samples_ = 0;
  Status last_status_ = Status::ok;
};

}  // namespace detail
}  // namespace ismc
