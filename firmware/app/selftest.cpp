#include "app/selftest.hpp"

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "app/app.hpp"
#include "app/text.hpp"
#include "board/common/runtime.hpp"
#include "hal/hal.hpp"
#include "ismc/core/fast_math.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "ismc/dynamics/rnea_fixed.hpp"

namespace ismc::firmware {

#if ISMC_HAS_SELFTEST

namespace {

constexpr int kSteps = 20;

void line(Text& t) noexcept {
  t.str("\n");
  hal::debug_write(t.c_str());
  t.clear();
}

template <typename V> void put_vec(Text& t, const char* name, const V& v) noexcept {
  t.str(name);
  for (int i = 0; i < v.size(); ++i) t.str(" ").f(v(i));
}

struct Stat {
  std::uint32_t max = 0;
  std::uint64_t sum = 0;
  void add(std::uint32_t v) noexcept {
    if (v > max) max = v;
    sum += v;
  }
  std::uint32_t mean(int n) const noexcept { return static_cast<std::uint32_t>((sum + n / 2) / static_cast<unsigned>(n)); }
};

// Workspace for the breakdown's separate dynamics pass (not part of the application's RAM on the LPC1768).
Data<float, 6> g_data;

// The ISMC-specific parts of the breakdown (templates, so that the other controllers' builds discard them):
// a = qdd_des - Lambda e_dot - w(s) and w(s) itself; the other controllers: qdd_des and no w.
template <typename P> constexpr bool kIsIsmc = std::is_same_v<P, IsmcParams<float, 6>>;
template <typename P> VecN<float, 6> law_acc(const P& p, const ControlInput<float, 6>& in, const VecN<float, 6>& s) noexcept {
  if constexpr (kIsIsmc<P>)
    return in.qdd_des - p.lambda.cwiseProduct(in.qd - in.qd_des) - ismc_w<float, 6>(s, p);
  else
    return in.qdd_des;
}
template <typename P> VecN<float, 6> law_w(const P& p, const VecN<float, 6>& s) noexcept {
  if constexpr (kIsIsmc<P>)
    return ismc_w<float, 6>(s, p);
  else
    return VecN<float, 6>::Zero();
}
// The arguments of exp(-beta/|s|) and tanh(|s|/eps) of joint 1 (ISMC), else fixed ones.
template <typename P> void law_exp_tanh_args(const P& p, float s0, float& xe, float& xt) noexcept {
  if constexpr (kIsIsmc<P>) {
    xe = -(p.beta(0) / std::fabs(s0));
    xt = std::fabs(s0) / p.eps(0);
  } else {
    xe = -7.7f;
    xt = 2.6f;
  }
}

// The self-test's pose: fixed, inside every joint's range, moving by a few ADC counts per sample, and a
// reference near it.
constexpr float kQ0[6] = {0.30f, -0.50f, 0.80f, 0.20f, -0.40f, 0.60f};
constexpr int kDcount[6] = {1, -1, 2, 0, 1, -1};

App::Reference selftest_reference() noexcept {
  App::Reference ref;
  ref.q << 0.32f, -0.51f, 0.815f, 0.18f, -0.39f, 0.605f;
  ref.qd << 0.2f, -0.1f, 0.15f, 0.0f, 0.1f, -0.2f;
  ref.qdd << 1.0f, -0.5f, 0.3f, 0.0f, 0.2f, -0.1f;
  return ref;
}

/// Rearm and start a PIL-mode run at 1 kHz (no link: the timeout is long).
bool start_run(App& a) noexcept {
  a.safety().rearm();
  link::Start s;
  s.mode = link::RunMode::pil;
  s.rate_hz = 1000;
  s.link_timeout_ms = 60000;
  return a.start(s) == link::Result::ok;
}

/// What the kSteps samples measured; counts and prev are the last sample's counts and the one before.
struct StepRun {
  Stat sensor, control, output, total;
  bool ok = true;
  std::uint16_t counts[6] = {}, prev[6] = {};
  std::size_t stack_used = 0;
};

/// kSteps samples of the real sample path, each reported on a "step" line; checks the duties the simulated
/// PWM holds (finite, inside [-1, 1], those of the application) and the status.
StepRun run_steps(App& a, Text& t, const App::Reference& ref, const std::uint16_t (&base)[6], bool print = true) noexcept {
  StepRun r;
  board::stack_repaint();
  for (int k = 0; k < kSteps; ++k) {
    for (int i = 0; i < 6; ++i) {
      r.prev[i] = r.counts[i];
      r.counts[i] = static_cast<std::uint16_t>(base[i] + k * kDcount[i]);
    }
    const Status st = a.step(r.counts, ref);
    const App::StepCost& c = a.cost();
    r.sensor.add(c.sensor);
    r.control.add(c.control);
    r.output.add(c.output);
    r.total.add(c.total());
    float duty[6];
    hal::pwm_read(duty);
    for (int i = 0; i < 6; ++i)
      r.ok = r.ok && std::isfinite(duty[i]) && std::fabs(duty[i]) <= 1.0f && duty[i] == a.duty()(i);
    r.ok = r.ok && st == Status::ok && a.safety().outputs_enabled();
    if (!print) continue;
    t.str("step ").u(static_cast<std::uint32_t>(k)).str(" sensor ").u(c.sensor).str(" control ").u(c.control)
        .str(" output ").u(c.output).str(" total ").u(c.total()).str(" status ").u(static_cast<std::uint32_t>(st));
    line(t);
  }
  r.stack_used = board::stack_high_water();
  return r;
}

/// Breakdown of the control phase at the last sample's state: the joint rotations, a whole Newton-Euler
/// pass, the correction w(s) of ISMC, measured one at a time on the same numbers. For the other controllers
/// (a build-time choice, config.hpp) the pass is the one their law runs (g(q) for PD + g, rnea at the
/// reference acceleration for the others) and there is no w(s). Returns false if the separate ISMC pass
/// disagrees with the sample's torque.
bool report_breakdown(const App& a, Text& t, const StepRun& r) noexcept {
  constexpr bool kIsmc = kIsIsmc<Controller::Params>;
  const ControlInput<float, 6>& in = a.input();
  const ControlOutput<float, 6>& out = a.output();
  const Model<float, 6>& model = a.model();
  const Controller::Params& p = a.controller_if<Controller>()->params();
  // The pass the controllers run on the board: the fixed-point one (dynamics/rnea_fixed.hpp), which falls
  // back to the float pass outside its envelope; g_data.tau gets its torque. PD + g runs it at qd = qdd = 0.
  const RneaFixed<6> fixed_pass(model);
  constexpr bool kGravityOnly = kControllerType == ControllerType::pd;
  const VecN<float, 6> zero = VecN<float, 6>::Zero();
  std::uint32_t t0 = hal::cost_now();
  detail::update_joint_rotations(model, g_data, in.q);
  std::uint32_t t1 = hal::cost_now();
  const VecN<float, 6> acc = kGravityOnly ? zero : law_acc(p, in, out.s);
  const VecN<float, 6>& qd = kGravityOnly ? zero : in.qd;
  std::uint32_t t2 = hal::cost_now();
  if (!fixed_pass.compute(in.q, qd, acc, g_data.tau)) rnea(model, g_data, in.q, qd, acc);
  std::uint32_t t3 = hal::cost_now();
  const VecN<float, 6> w = law_w(p, out.s);
  std::uint32_t t4 = hal::cost_now();
  const std::uint32_t rot = App::scale(t1 - t0), dyn = App::scale(t3 - t2), law_w = kIsmc ? App::scale(t4 - t3) : 0u;
  const std::uint32_t ctl = r.control.max;
  const std::uint32_t rest = ctl > dyn + law_w ? ctl - dyn - law_w : 0;
  bool ok = true;
  if (kIsmc) {
    const float tau_check = (g_data.tau - out.tau).cwiseAbs().maxCoeff();
    ok = tau_check <= 1e-3f * (1.0f + out.tau.cwiseAbs().maxCoeff()) && math::all_finite(w);
  }
  t.str("summary steps ").u(kSteps).str(" total_max ").u(r.total.max).str(" total_mean ").u(r.total.mean(kSteps))
      .str(" sensor_max ").u(r.sensor.max).str(" control_max ").u(r.control.max).str(" output_max ").u(r.output.max);
  line(t);
  t.str("breakdown sensor ").u(r.sensor.max).str(" dynamics ").u(dyn).str(" rotations ").u(rot).str(" law_w ").u(law_w)
      .str(" law_rest ").u(rest).str(" output ").u(r.output.max);
  line(t);
  return ok;
}

/// The float elementary functions (core/fast_math.hpp) on the chip: the cost of one call at the arguments of
/// the last sample (joint 1's angle; for ISMC exp(-beta/|s|) and tanh(|s|/eps) of joint 1, otherwise -7.7
/// and 2.6; minus the cost of an empty measurement), and the result bits at a few arguments, which the host
/// test compares bit for bit with the host's own evaluation.
void report_elementary(const App& a, Text& t) noexcept {
  const ControlInput<float, 6>& in = a.input();
  float xe = 0.0f, xt = 0.0f;
  law_exp_tanh_args(a.controller_if<Controller>()->params(), a.output().s(0), xe, xt);
  volatile float vq = in.q(0), ve = xe, vt = xt;
  float sink = 0.0f;
  const std::uint32_t e0 = hal::cost_now(), e1 = hal::cost_now();
  const math::SinCos<float> sc = math::sincos(vq);
  const std::uint32_t c1 = hal::cost_now();
  sink += math::exp(ve);
  const std::uint32_t c2 = hal::cost_now();
  sink += math::tanh(vt);
  const std::uint32_t c3 = hal::cost_now();
  const std::uint32_t empty = e1 - e0;
  t.str("elementary sincos ").u(App::scale(c1 - e1 - empty)).str(" exp ").u(App::scale(c2 - c1 - empty))
      .str(" tanh ").u(App::scale(c3 - c2 - empty)).str(" sink ").f(sink + sc.sin + sc.cos);
  line(t);
  const float xs[] = {in.q(0), in.q(1), in.q(2), in.q(3), in.q(4), in.q(5), -7.7f, 2.6f, 0.1f, 1234.5f, -40.0f};
  std::uint32_t k = 0;
  for (float x : xs) {
    const math::SinCos<float> r = math::sincos(x);
    t.str("fastmath").u(k++).str(" ").f(x).str(" ").f(r.sin).str(" ").f(r.cos).str(" ").f(math::exp(x))
        .str(" ").f(math::tanh(x));
    line(t);
  }
}

/// The implicit ISMC correction of one joint on the chip (ismc.hpp, ismc_implicit_correction), against the explicit
/// w(s) of the same joint, at a few |s| spread over the regimes (inside the tanh layer, at its knee, saturated, the
/// exponential on and off), with Table 6's gains of joint 1 at 1 ms:
///   implicit s <s> w <cost> root <cost>
void report_implicit(Text& t) noexcept {
  const IsmcParams<float, 6> p = paper::ismc_params<float>(paper::kTable6);
  for (float sv : {0.01f, 0.1f, 0.3f, 0.6f, 1.5f, 5.0f}) {
    volatile float vs = sv;
    const std::uint32_t e0 = hal::cost_now(), e1 = hal::cost_now();
    volatile float w = ismc_w<float>(vs, p.f_b(0), p.alpha(0), p.beta(0), p.gamma(0), p.eps(0));
    const std::uint32_t c1 = hal::cost_now();
    volatile float r = ismc_implicit_correction<float>(vs, 1e-3f, p.f_b(0), p.alpha(0), p.beta(0), p.gamma(0), p.eps(0));
    const std::uint32_t c2 = hal::cost_now();
    const IsmcImplicitJoint<float> j = ismc_implicit_joint<float>(1e-3f, p.f_b(0), p.alpha(0), p.beta(0), p.gamma(0), p.eps(0));
    const float x = ismc_implicit_root<float>(j, sv, 0.0f).x;
    volatile float vx = x;
    const std::uint32_t c3 = hal::cost_now();
    volatile float r2 = ismc_implicit_root<float>(j, vs, vx).corr;
    const std::uint32_t c4 = hal::cost_now();
    const std::uint32_t empty = e1 - e0;
    (void)w;
    (void)r;
    (void)r2;
    t.str("implicit s ").f(sv).str(" w ").u(App::scale(c1 - e1 - empty)).str(" root ").u(App::scale(c2 - c1 - empty))
        .str(" warm ").u(App::scale(c4 - c3 - empty));
    line(t);
  }
}

/// The last sample, exactly: counts (and the previous sample's), measured state, reference, period, torque,
/// duty.
void report_last_sample(const App& a, Text& t, const StepRun& r) noexcept {
  const ControlInput<float, 6>& in = a.input();
  t.str("in counts");
  for (std::uint16_t c : r.counts) t.str(" ").u(c);
  line(t);
  t.str("in counts_prev");
  for (std::uint16_t c : r.prev) t.str(" ").u(c);
  line(t);
  put_vec(t, "in q", in.q);
  line(t);
  put_vec(t, "in qd", in.qd);
  line(t);
  put_vec(t, "in q_des", in.q_des);
  line(t);
  put_vec(t, "in qd_des", in.qd_des);
  line(t);
  put_vec(t, "in qdd_des", in.qdd_des);
  line(t);
  t.str("in dt ").f(in.dt);
  line(t);
  put_vec(t, "out tau", a.output().tau);
  line(t);
  put_vec(t, "out duty", a.duty());
  line(t);
}

/// Every law of the image, each discretisation it has, with each speed estimator: selected as the link's
/// select_law and set_sensing do, with the default gains of config.hpp (ISMC: Table 6), kSteps samples of the
/// same run, one line each:
///   law <keyword> <explicit|implicit> sensing <estimator> total_max <n> total_mean <n> sensor_max <n> ok <0|1>
/// The speed estimators the self-test runs every law with: difference (the paper's board), Levant first order
/// (explicit and implicit) and second order, alpha-beta (drive/speed_estimators.hpp; fixed parameters: the cost does not depend on them).
struct Sensing {
  const char* name;
  pipeline::SpeedMode mode;
  int order;
  bool implicit;  ///< Levant's implicit discretisation (order 1)
};
constexpr Sensing kSensings[] = {{"difference", pipeline::SpeedMode::difference, 1, false},
                                 {"levant1", pipeline::SpeedMode::levant, 1, false},
                                 {"levant1_implicit", pipeline::SpeedMode::levant, 1, true},
                                 {"levant2", pipeline::SpeedMode::levant, 2, false},
                                 {"alpha_beta", pipeline::SpeedMode::alpha_beta, 1, false}};

bool report_laws(App& a, Text& t, const App::Reference& ref, const std::uint16_t (&base)[6]) noexcept {
  bool all_ok = true;
  static drive::SpeedEstimatorParams<float, 6> est;  // static: no large local on the stack
  for (const Sensing& sensing : kSensings) {
  est = drive::SpeedEstimatorParams<float, 6>{};
  est.levant_order = sensing.order;
  est.levant_discretization =
      sensing.implicit ? drive::LevantDiscretization::implicit_euler : drive::LevantDiscretization::explicit_euler;
  est.levant_L.setConstant(sensing.order == 1 ? 100.0f : 1000.0f);
  all_ok = a.set_sensing(sensing.mode, est) == link::Result::ok && all_ok;
  for_each_law([&](auto entry) {
    using L = typename decltype(entry)::template controller<float, 6>;
    using P = typename L::Params;
    const bool has_implicit = find_param<P>("discretization") != nullptr;
    for (int d = 0; d < (has_implicit ? 2 : 1); ++d) {
      a.safety().stop();  // running -> disarmed: a law is selected only while not running
      bool ok = a.select_law(decltype(entry)::type) == link::Result::ok;
      a.with_pipeline([&](auto& pipe) {
        if constexpr (std::is_same_v<typename std::decay_t<decltype(pipe)>::Controller, L>) {
          P p = default_params_of<P>();
          if (has_implicit) ok = ok && set_param(p, "discretization", -1, static_cast<double>(d)).ok();
          ok = ok && pipe.controller().set_params(p) == Status::ok;
        } else {
          ok = false;
        }
      });
      ok = ok && start_run(a);
      const StepRun r = run_steps(a, t, ref, base, false);
      ok = ok && r.ok;
      all_ok = all_ok && ok;
      t.str("law ").str(law_info(decltype(entry)::type).keyword).str(d == 0 ? " explicit" : " implicit")
          .str(" sensing ").str(sensing.name).str(" total_max ").u(r.total.max).str(" total_mean ")
          .u(r.total.mean(kSteps)).str(" sensor_max ").u(r.sensor.max).str(" ok ").u(ok ? 1u : 0u);
      line(t);
    }
  });
  }
  all_ok = a.set_sensing(pipeline::SpeedMode::difference, est) == link::Result::ok && all_ok;
  return all_ok;
}

}  // namespace

int run_selftest() noexcept {
  App& a = app();
  Text t;
  const hal::BoardInfo& b = hal::info();
  t.str("selftest board ").str(b.name).str(" controller ").str(Controller::kName).str(" unit ")
      .str(b.cost_is_instructions ? "instructions" : "cycles");
  line(t);
  const App::Reference ref = selftest_reference();
  std::uint16_t base[6];
  for (int i = 0; i < 6; ++i) base[i] = drive::angle_to_count(a.calibration().joint[i], kQ0[i], b.adc_full_scale);
  if (!start_run(a)) {
    t.str("FAIL start refused");
    line(t);
    return board::kExitCheckFailed;
  }
  const StepRun r = run_steps(a, t, ref, base);
  bool ok = r.ok;
  ok = report_breakdown(a, t, r) && ok;
  report_elementary(a, t);
  report_implicit(t);
  t.str("stack used ").u(static_cast<std::uint32_t>(r.stack_used)).str(" of ").u(static_cast<std::uint32_t>(board::stack_size()));
  line(t);
  report_last_sample(a, t, r);
  ok = report_laws(a, t, ref, base) && ok;
  t.str(ok ? "PASS" : "FAIL");
  line(t);
  return ok ? board::kExitOk : board::kExitCheckFailed;
}

#else

int run_selftest() noexcept { return board::kExitCheckFailed; }

#endif

}  // namespace ismc::firmware
