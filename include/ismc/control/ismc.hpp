#pragma once
/// @file
/// The paper's improved sliding mode control (ISMC), eq. (3.3)-(3.4) (the robot form of eq. (2.23)-(2.24)):
///   s = e_dot + Lambda e,
///   u = c^(q, qd) + g^(q) + M^(q) (qdd_des - Lambda e_dot - w(s)),
///   w_i(s_i) = [f_b,i + alpha_i exp(-beta_i / |s_i|)] tanh(s_i / eps_i) + gamma_i s_i,
/// evaluated as one Newton-Euler pass rnea(q, qd, a) with a = qdd_des - Lambda e_dot - w(s).
/// The parameters are per joint (Tables 5 and 6); the paper's two-link example (Section 6.1) uses
/// f_b = 250, alpha = 50, beta = 500, gamma = 10, eps = 0.5, lambda = 2 (the defaults here).
/// On the exact model the sliding dynamics are s_dot = -w(s): w is odd and increasing, so s -> 0 and then
/// e -> 0 as exp(-lambda t).
/// Implicit discretisation (discretization = implicit, controller.hpp): -w(s_k) becomes -w(sigma), sigma the
/// root of sigma + T w(sigma) = s_k (ismc_implicit_correction below).
/// Diagnostics: s; tau_corr = M^ (-w(s)) (the correction of Figs. 10 and 13), tau_eq = tau - tau_corr
/// = c^ + g^ + M^ (qdd_des - Lambda e_dot); flags.outside_layer bit i when |s_i| >= eps_i.

#include <array>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include "ismc/control/controller.hpp"
#include "ismc/control/params.hpp"
#include "ismc/core/fast_math.hpp"

namespace ismc {

namespace detail {
/// exp(-x) is below the smallest normal number of S beyond this x; it is taken as 0 there (error below
/// alpha * 1e-38 in float), which also skips the exponential while |s| << beta.
template <typename S> constexpr S ismc_exp_cut() noexcept { return sizeof(S) <= 4 ? S(87) : S(708); }
/// tanh(x) rounds to exactly 1 in S beyond this x (1 - tanh x ~ 2 exp(-2x) < half an ulp below 1).
template <typename S> constexpr S ismc_tanh_cut() noexcept { return sizeof(S) <= 4 ? S(9.1) : S(19.1); }

/// a > b for a, b >= +0 (or a NaN a): in float an integer comparison of the bits (the IEEE order for
/// non-negative numbers; a NaN compares above every number), no soft-float call; in double the comparison.
inline bool gt_nonneg(float a, float b) noexcept { return std::bit_cast<std::uint32_t>(a) > std::bit_cast<std::uint32_t>(b); }
inline bool gt_nonneg(double a, double b) noexcept { return a > b; }
/// The sign bit of x (true for -0 and negative numbers).
inline bool sign_bit(float x) noexcept { return (std::bit_cast<std::uint32_t>(x) >> 31) != 0; }
inline bool sign_bit(double x) noexcept { return std::signbit(x); }

/// tanh(y) for y >= 0: math::tanh (std::tanh in double; in float the integer implementation of
/// core/fast_math.hpp, within 1 ulp, about a hundred instructions on the Cortex-M3 instead of ~2000 for
/// a soft-float tanhf).
template <typename S> S tanh_nonneg(S y) noexcept {
  if (y > ismc_tanh_cut<S>()) return S(1);
  return math::tanh(y);
}
}  // namespace detail

/// The ISMC correction w(s) of eq. (3.4) for one joint (Figs. 1-3 plot it):
///   w(s) = [f_b + alpha exp(-beta / |s|)] tanh(s / eps) + gamma s.
/// Exact at s = 0 (returns s itself, i.e. +-0), no division by zero, odd by construction (evaluated on |s|
/// and signed afterwards), finite for every finite s whenever (f_b + alpha) + gamma |s| is finite in S.
/// Cost in soft float: two divisions, plus math::exp only while |s| > beta / 87, plus math::tanh only
/// while |s| / eps <= 9.1 (the constant 1 above); both in integer arithmetic for float (fast_math.hpp).
/// Preconditions (as validated by IsmcParams): f_b, alpha, beta, gamma >= 0 and eps > 0. A NaN s gives NaN.
/// Bounds (eq. (3.4)): f_b tanh(|s|/eps) + gamma |s| <= |w| <= f_b tanh(|s|/eps) + gamma |s| + alpha exp(-beta/|s|)
/// <= f_b + alpha + gamma |s|.
template <typename S> S ismc_w(S s, S f_b, S alpha, S beta, S gamma, S eps) noexcept {
  using std::abs;
  const S a = abs(s);
  if (a == S(0)) return s;
  // exp(-beta/a) only where it is not below the cut: a * cut > beta (no division otherwise; a * cut may
  // overflow to inf or underflow to 0, both compare correctly).
  const S ex = a * detail::ismc_exp_cut<S>() > beta ? math::exp(S(-(beta / a))) : S(0);
  const S th = detail::tanh_nonneg<S>(a / eps);  // a / eps in (0, inf]
  const S mag = (f_b + alpha * ex) * th + gamma * a;
  return s > S(0) ? mag : -mag;
}

/// w(s) of eq. (3.4) as ismc_w, with two constants of the joint kept by the caller: inv_eps = 1 / eps and
/// x_exp = beta / ismc_exp_cut (exp(-beta/|s|) is taken as 0 for |s| <= x_exp). One division (beta / |s|, only
/// while the exponential is on) instead of two, and no product where a factor is exactly 0 or 1. The board's
/// form (Ismc<float>); the double controller keeps ismc_w.
/// In float the comparisons of non-negative numbers are integer comparisons of their bits (the same order for
/// IEEE numbers >= +0; a NaN compares above every number and stays NaN through the formula), and the sign of s
/// its sign bit: each saves a soft-float comparison of 20-30 instructions.
template <typename S> S ismc_w_kept(S s, S f_b, S alpha, S beta, S gamma, S inv_eps, S x_exp) noexcept {
  using std::abs;
  const S a = abs(s);
  if (!detail::gt_nonneg(a, S(0))) return s;  // +-0
  S level = f_b;
  if (detail::gt_nonneg(a, x_exp)) level += alpha * math::exp(S(-(beta / a)));
  const S y = a * inv_eps;
  S mag = detail::gt_nonneg(y, detail::ismc_tanh_cut<S>()) ? level : level * math::tanh(y);
  if (detail::gt_nonneg(gamma, S(0))) mag += gamma * a;
  return detail::sign_bit(s) ? -mag : mag;
}

/// The implicit ISMC correction of one joint (controller.hpp, kDiscretizations): the root sigma of
///   sigma + T w(sigma) = s_k
/// (w of eq. (3.4) is odd and nondecreasing, so g(sigma) = sigma + T w(sigma) - s_k, whose slope is at least 1,
/// has exactly one root, of the sign of s_k and at most |s_k| in size), and the correction a_corr = -w(sigma).
/// On the nominal model the next sample's s is then sigma: no overshoot of the surface, whatever T.
///
/// The root, on m = |sigma| with a = |s_k| (m(x) = [f_b + alpha exp(-beta/x)] tanh(x/eps) + gamma x, the magnitude
/// of w): g(x) = x + T m(x) - a on the bracket [0, a] (g(0) = -a < 0 <= g(a) = T m(a)). The first guess is the
/// caller's (the controller predicts it from the previous sample's root, see Ismc) or, without one, the larger
/// of the roots of the two upper bounds of m that tanh(y) <= min(y, 1) gives, a / (1 + T (f_b/eps + gamma)) and
/// (a - T f_b) / (1 + T gamma) (lower bounds of the root while the exponential is off; each exact in its
/// limit). Then safeguarded Newton steps x <- x - g/(1 + T m'), a bisection of the bracket whenever a step would
/// leave it, at most ismc_implicit_iterations<S>() evaluations. Iterations stop when the Newton step is below
/// sqrt(ulp) of x (1.5e-8 relative in double, 3.5e-4 in float): Newton's error is then of the order of the
/// step squared, and the correction m(x) + m'(x) step, the tangent's value at the Newton point, is w at the
/// root to about an ulp (an extra w evaluation saved on the board).
template <typename S> constexpr int ismc_implicit_iterations() noexcept { return sizeof(S) <= 4 ? 8 : 40; }

/// The constants of one joint's implicit equation for one period T (three divisions; the controller keeps them
/// until the parameters or the period change).
template <typename S> struct IsmcImplicitJoint {
  S T, f_b, alpha, beta, gamma, inv_eps;
  S c_lin;  ///< 1 / (1 + T (f_b/eps + gamma))
  S c_sat;  ///< 1 / (1 + T gamma)
  S t_fb;   ///< T f_b
  S x_exp;  ///< beta / ismc_exp_cut: below it exp(-beta/x) is taken as 0 (as in ismc_w)
};
template <typename S>
IsmcImplicitJoint<S> ismc_implicit_joint(S T, S f_b, S alpha, S beta, S gamma, S eps) noexcept {
  const S inv_eps = S(1) / eps;
  return {T,     f_b,     alpha, beta, gamma, inv_eps, S(S(1) / (S(1) + T * (f_b * inv_eps + gamma))),
          S(S(1) / (S(1) + T * gamma)), S(T * f_b), S(beta / detail::ismc_exp_cut<S>())};
}

/// The root of one joint's implicit equation for a = |s_k| > 0: the correction's magnitude m(x*) (corr), the root
/// x* and d x*/d a = 1 / (1 + T m'(x*)) (slope, for the next sample's guess).
template <typename S> struct IsmcRoot {
  S corr, x, slope;
};

namespace detail {
/// m(x) and m'(x) of the implicit ISMC equation for x > 0.
template <typename S> struct IsmcSlope {
  S m, dm;
};
template <typename S> IsmcSlope<S> ismc_w_and_slope(S x, const IsmcImplicitJoint<S>& j) noexcept {
  S level = j.f_b, dlevel = S(0);
  if (x > j.x_exp) {
    const S r = S(1) / x;
    const S q = j.beta * r;
    const S aex = j.alpha * math::exp(S(-q));
    level += aex;
    dlevel = aex * q * r;  // d/dx [alpha exp(-beta/x)] = alpha exp(-beta/x) beta / x^2
  }
  const S th = tanh_nonneg<S>(x * j.inv_eps);
  // d/dx tanh(x/eps) = (1 - tanh^2) / eps.
  return {level * th + j.gamma * x, dlevel * th + level * (S(1) - th * th) * j.inv_eps + j.gamma};
}
}  // namespace detail

/// guess: a first guess of the root in (0, a], or anything else for none (then the bound-based guess).
template <typename S> IsmcRoot<S> ismc_implicit_root(const IsmcImplicitJoint<S>& j, S a, S guess) noexcept {
  using std::abs;
  S lo = S(0), hi = a;
  S x = guess;
  if (!(x > S(0) && x <= a)) {
    const S x_lin = a * j.c_lin, x_sat = (a - j.t_fb) * j.c_sat;
    x = x_sat > x_lin ? x_sat : x_lin;
  }
  const S tol = std::sqrt(std::numeric_limits<S>::epsilon());
  IsmcRoot<S> r{S(0), x, S(0)};
  for (int k = 0; k < ismc_implicit_iterations<S>(); ++k) {
    const detail::IsmcSlope<S> w = detail::ismc_w_and_slope<S>(x, j);
    const S g = x + j.T * w.m - a;
    r.slope = S(1) / (S(1) + j.T * w.dm);
    const S step = -g * r.slope;
    r.corr = w.m + w.dm * step;  // the tangent's value at the Newton point
    r.x = x + step;
    if (abs(step) <= tol * x) break;
    if (g > S(0))
      hi = x;
    else
      lo = x;
    x = r.x > lo && r.x < hi ? r.x : S(0.5) * (lo + hi);  // bisect when the step leaves the bracket (or is NaN)
  }
  return r;
}

/// The implicit correction a_corr = -w(sigma) of one joint for sample value s (no guess). Returns -s_k (-0 for
/// +0, as the explicit -w(0)) for s_k = 0 and NaN for a NaN s_k.
template <typename S> S ismc_implicit_correction(S s, S T, S f_b, S alpha, S beta, S gamma, S eps) noexcept {
  using std::abs;
  const S a = abs(s);
  if (!(a > S(0))) return a == S(0) ? S(-s) : s;  // NaN stays NaN
  const S corr = ismc_implicit_root<S>(ismc_implicit_joint<S>(T, f_b, alpha, beta, gamma, eps), a, S(0)).corr;
  return s > S(0) ? S(-corr) : corr;
}

template <typename S, int N> struct IsmcParams {
  using Scalar = S;
  static constexpr int dof = N;
  VecN<S, N> lambda;  ///< slope of the sliding surface (1/s)
  VecN<S, N> f_b;     ///< level of the tanh term (rad/s^2)
  VecN<S, N> alpha;   ///< extra level reached far from the surface (rad/s^2)
  VecN<S, N> beta;    ///< scale of the exponential exp(-beta/|s|) (rad/s)
  VecN<S, N> gamma;   ///< linear term (1/s)
  VecN<S, N> eps;     ///< boundary-layer width of tanh(s/eps) (rad/s)
  VecN<S, N> discretization;  ///< 0 explicit, 1 implicit (controller.hpp, kDiscretizations)

  IsmcParams() noexcept { set_defaults(*this); }
  static constexpr auto table() noexcept {
    using I = ParamInfo<IsmcParams>;
    return std::array<I, 7>{{
        {"lambda", "1/s", 0.0, 1e4, true, 2.0, "slope of the sliding surface s = e_dot + lambda e, eq. (2.4)",
         &IsmcParams::lambda},
        {"f_b", "rad/s^2", 0.0, 1e6, false, 250.0, "f_b of eq. (3.4): level of the tanh(s/eps) term",
         &IsmcParams::f_b},
        {"alpha", "rad/s^2", 0.0, 1e6, false, 50.0, "alpha of eq. (3.4): level added far from the surface",
         &IsmcParams::alpha},
        {"beta", "rad/s", 0.0, 1e6, false, 500.0, "beta of eq. (3.4): scale of exp(-beta/abs(s))",
         &IsmcParams::beta},
        {"gamma", "1/s", 0.0, 1e6, false, 10.0, "gamma of eq. (3.4): slope of the linear term gamma s",
         &IsmcParams::gamma},
        {"eps", "rad/s", 0.0, 1e6, true, 0.5, "epsilon of eq. (3.4): boundary-layer width of tanh(s/eps)",
         &IsmcParams::eps},
        discretization_row<IsmcParams>(),
    }};
  }
  ParamCheck check() const noexcept { return check_params(*this); }
  Status validate() const noexcept { return check().status; }
};

/// w(s) of eq. (3.4) for every joint.
template <typename S, int N> VecN<S, N> ismc_w(const VecN<S, N>& s, const IsmcParams<S, N>& p) noexcept {
  VecN<S, N> w;
  for (int i = 0; i < N; ++i) w(i) = ismc_w<S>(s(i), p.f_b(i), p.alpha(i), p.beta(i), p.gamma(i), p.eps(i));
  return w;
}

template <typename S, int N> class Ismc : public detail::ControllerBase<S, N, IsmcParams<S, N>> {
  using Base = detail::ControllerBase<S, N, IsmcParams<S, N>>;

 public:
  static constexpr const char* kName = "ismc";
  using Params = IsmcParams<S, N>;

  Ismc(const Model<S, N>& nominal, const Params& params) : Base(nominal, params) {
    implicit_mask_ = mask_of(params);
    keep_constants(params);
  }
  Ismc(Model<S, N>&&, const Params&) = delete;  ///< the model must outlive the controller

  Status update(const ControlInput<S, N>& in, ControlOutput<S, N>& out) noexcept {
    using std::abs;
    if (const Status st = this->accept(in, out); st != Status::ok) return st;
    const Params& p = this->params_;
    VecN<S, N> a_r;
    detail::sliding_surface<S, N>(p.lambda, in, out.s, a_r);
    VecN<S, N> a_corr;
    for (int i = 0; i < N; ++i) {
      if ((implicit_mask_ & (std::uint32_t{1} << i)) != 0)
        a_corr(i) = implicit_correction(i, out.s(i), in.dt);
      else if constexpr (kKept)
        a_corr(i) = -ismc_w_kept<S>(out.s(i), p.f_b(i), p.alpha(i), p.beta(i), p.gamma(i), inv_eps_(i), x_exp_(i));
      else
        a_corr(i) = -ismc_w<S>(out.s(i), p.f_b(i), p.alpha(i), p.beta(i), p.gamma(i), p.eps(i));
      if (!detail::gt_nonneg(p.eps(i), S(abs(out.s(i))))) out.flags.outside_layer |= (std::uint32_t{1} << i);
    }
    this->model_based_torque(in, a_r, a_corr, out);
    return this->finish(out);
  }

  /// Also forgets the implicit solver's guesses.
  void reset() noexcept {
    Base::reset();
    guess_valid_ = 0;
  }
  /// As the base; the implicit equation's constants are recomputed for the new parameters.
  Status set_params(const Params& p) noexcept {
    const Status st = Base::set_params(p);
    if (st == Status::ok) {
      cached_dt_ = S(0);
      implicit_mask_ = mask_of(p);
      keep_constants(p);
    }
    return st;
  }

 private:
  /// The board (float) evaluates the explicit w(s) by ismc_w_kept with 1/eps and beta/cut kept here.
  static constexpr bool kKept = sizeof(S) <= 4;
  void keep_constants(const Params& p) noexcept {
    for (int i = 0; i < N; ++i) {
      inv_eps_(i) = S(1) / p.eps(i);
      x_exp_(i) = p.beta(i) / detail::ismc_exp_cut<S>();
    }
  }

  /// Bit i set: joint i runs the implicit discretisation (an integer test per joint and sample, not a float one).
  static std::uint32_t mask_of(const Params& p) noexcept {
    std::uint32_t m = 0;
    for (int i = 0; i < N; ++i)
      if (detail::is_implicit(p, i)) m |= std::uint32_t{1} << i;
    return m;
  }

  /// The implicit correction of joint i (ismc_implicit_root), with the constants of the period kept from sample
  /// to sample and the first guess predicted from the previous sample's root on the same side of the surface,
  /// x_prev + (a - a_prev) dx/da. The guess changes only where Newton stops (within its tolerance, see
  /// ismc_implicit_root); it saves the board most of the evaluations, one per joint where s moves smoothly.
  S implicit_correction(int i, S s, S T) noexcept {
    using std::abs;
    if (T != cached_dt_) {
      const Params& p = this->params_;
      for (int j = 0; j < N; ++j)
        joint_[j] = ismc_implicit_joint<S>(T, p.f_b(j), p.alpha(j), p.beta(j), p.gamma(j), p.eps(j));
      cached_dt_ = T;
      guess_valid_ = 0;
    }
    const S a = abs(s);
    if (!(a > S(0))) return a == S(0) ? S(-s) : s;
    const std::uint32_t bit = std::uint32_t{1} << i;
    const bool positive = s > S(0);
    S guess = S(0);
    if ((guess_valid_ & bit) != 0 && ((positive_ & bit) != 0) == positive)
      guess = prev_x_(i) + (a - prev_a_(i)) * prev_slope_(i);
    const IsmcRoot<S> r = ismc_implicit_root<S>(joint_[i], a, guess);
    prev_a_(i) = a;
    prev_x_(i) = r.x;
    prev_slope_(i) = r.slope;
    guess_valid_ |= bit;
    positive_ = positive ? (positive_ | bit) : (positive_ & ~bit);
    return positive ? S(-r.corr) : r.corr;
  }

  IsmcImplicitJoint<S> joint_[N] = {};
  S cached_dt_ = S(0);
  VecN<S, N> prev_a_ = VecN<S, N>::Zero(), prev_x_ = VecN<S, N>::Zero(), prev_slope_ = VecN<S, N>::Zero();
  std::uint32_t guess_valid_ = 0, positive_ = 0;
  std::uint32_t implicit_mask_ = 0;
  VecN<S, N> inv_eps_ = VecN<S, N>::Ones(), x_exp_ = VecN<S, N>::Zero();
};

}  // namespace ismc
