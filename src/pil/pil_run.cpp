// Processor-in-the-loop runs (pil/pil.hpp, docs/pil.md): the lockstep loop, the host twin of the firmware's
// sample pipeline, the summary.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "ismc/control/registry.hpp"
#include "ismc/drive/adc.hpp"
#include "ismc/drive/motor_duty.hpp"
#include "ismc/model/iust6r_table.hpp"
#include "ismc/pipeline/sample_pipeline.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/run/run.hpp"
#include "ismc/run/trace.hpp"
#include "ismc/sim/closed_loop.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/pil/pil.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc {

namespace {

constexpr int N = 6;

/// Refuses the scenario at the line of `key` (Scenario::where): "file:line: key: processor-in-the-loop: what".
[[noreturn]] void refuse(const Scenario& sc, const std::string& key, const std::string& what) {
  throw InputError(ErrorKind::bad_file, fmt::format("{}: {}: processor-in-the-loop: {}", sc.where(key), key, what));
}

/// The calibration sent to the target: a converter of sensors.adc_bits over [range_min, range_max] per joint,
/// valid within the joint limits plus the firmware's margin (drive::default_calibration, as the firmware's
/// own default).
drive::AdcCalibration<float, N> calibration(const Scenario& sc, const Model<double, N>& plant) {
  const VecN<float, N> lo = sc.sensors.range_min.head<N>().cast<float>(), hi = sc.sensors.range_max.head<N>().cast<float>();
  return drive::default_calibration<float, N>(plant, lo, hi, sc.sensors.adc_bits);
}

/// The scenario's controller parameters of law P (defaults, then the file's), as run_scenario() resolves them.
template <typename P> P resolved_params(const Scenario& sc) {
  P p;
  for (const ControllerSetting& s : sc.controller_params)
    for (int j = 0; j < N; ++j) (void)set_param(p, s.name, j, s.values[static_cast<std::size_t>(j)]);
  return p;
}

/// Calls f(name, values) for every parameter of the scenario's law, in its table's order, with the values as
/// the firmware stores them (float).
template <typename F> void for_each_param(const Scenario& sc, F&& f) {
  visit_law(sc.controller, [&](auto law) {
    using P = typename decltype(law)::template params<double, N>;
    const P p = resolved_params<P>(sc);
    for (const auto& d : param_table<P>) {
      float v[N];
      for (int i = 0; i < N; ++i) v[i] = static_cast<float>((p.*d.member)(i));
      f(d.name, v);
    }
  });
}

/// The speed estimator the target runs: the scenario's levant or alpha_beta with its resolved parameters
/// (in float, as the link carries them), else the difference (the board has no speed sensor: velocity: true
/// is run as difference, as before the estimators existed).
link::SetSensing sensing_message(const Scenario& sc) {
  const ScenarioSensors& s = sc.sensors;
  link::SetSensing m;
  const bool robust = s.velocity == drive::SpeedMode::levant || s.velocity == drive::SpeedMode::alpha_beta;
  m.mode = static_cast<std::uint8_t>(robust ? s.velocity : drive::SpeedMode::difference);
  m.levant_order = static_cast<std::uint8_t>(s.levant_order);
  m.levant_discretization = static_cast<std::uint8_t>(s.levant_discretization);
  for (int j = 0; j < 3; ++j) m.lambda[j] = static_cast<float>(s.levant_lambda[static_cast<std::size_t>(j)]);
  for (int i = 0; i < N && robust; ++i) {
    m.levant_L[i] = static_cast<float>(s.levant_L(i));
    m.alpha[i] = static_cast<float>(s.alpha(i));
    m.beta[i] = static_cast<float>(s.beta(i));
  }
  return m;
}

/// What the firmware makes of a SetSensing message (Firmware::on_set_sensing): the mode and the parameters.
template <typename S = float> drive::SpeedEstimatorParams<S, N> estimator_params(const link::SetSensing& m) {
  drive::SpeedEstimatorParams<S, N> p;
  p.levant_order = m.levant_order;
  p.levant_discretization = static_cast<drive::LevantDiscretization>(m.levant_discretization);
  for (int j = 0; j < 3; ++j) p.levant_lambda[j] = S(m.lambda[j]);
  if (m.mode != static_cast<std::uint8_t>(drive::SpeedMode::difference))
    for (int i = 0; i < N; ++i) {
      p.levant_L(i) = S(m.levant_L[i]);
      p.alpha(i) = S(m.alpha[i]);
      p.beta(i) = S(m.beta[i]);
    }
  return p;
}

/// What answers a sample: the link to a target, or the twin.
class SampleTarget {
 public:
  virtual ~SampleTarget() = default;
  virtual link::PilDuties step(const link::PilSample& s) = 0;
  /// A soak: the last step's period got zero duty without the law having run (a missed sample, or the
  /// firmware not running), so there is nothing to account or compare.
  virtual bool last_zeroed() const noexcept { return false; }
};

class LinkTarget final : public SampleTarget {
 public:
  /// With faults enabled (a soak), start is what recovers the firmware after its link timeout tripped.
  LinkTarget(PilLink& l, const LinkFaults& faults, const link::Start& start, LinkFaultCounts& counts)
      : link_(l), faults_(faults), start_(start), counts_(counts) {}
  link::PilDuties step(const link::PilSample& s) override {
    if (!faults_.enabled()) return link_.sample(s);
    zeroed_ = true;
    link::PilDuties d;
    if (!link_.sample_with_faults(s, faults_, counts_, d)) {
      // No answer within the miss timeout: this period gets zero duty (the plant's torque is its back-EMF
      // only), and the firmware applied nothing from the lost frame.
      ++counts_.zero_duty_periods;
      return zero_running();
    }
    if (d.state == static_cast<std::uint8_t>(link::SafetyState::running)) {
      zeroed_ = false;
      return d;
    }
    // The firmware stopped. Its link timeout (a silence) is recovered when the link is back: rearm, start;
    // any other fault ends the run as in an ordinary one.
    if (d.fault != static_cast<std::uint8_t>(link::Fault::link_timeout)) return d;
    ++counts_.zero_duty_periods;
    if (link_.command(link::Rearm{}).result == link::Result::ok && link_.command(start_).result == link::Result::ok)
      ++counts_.recoveries;
    return zero_running();
  }
  bool last_zeroed() const noexcept override { return zeroed_; }

 private:
  static link::PilDuties zero_running() {
    link::PilDuties z;
    z.state = static_cast<std::uint8_t>(link::SafetyState::running);
    return z;
  }
  PilLink& link_;
  LinkFaults faults_;
  link::Start start_;
  LinkFaultCounts& counts_;
  bool zeroed_ = false;
};

/// The firmware's per-sample pipeline on the host (pipeline/sample_pipeline.hpp, the code Firmware::step runs),
/// in float, for the scenario's law: counts to angles, speed by difference and low-pass, the law on the
/// firmware's model (the iust6r table in float, no payload, the torque split off as on the target), duty of
/// eq. (4.1), the fault rules and the safety gate, behaving as the firmware in PIL mode (Firmware::pil_sample):
/// from the first fault on it computes nothing and answers zero duty. tests/pil/pil_test.cpp checks it against
/// the firmware in QEMU, sample by sample.
template <JointController C> class TwinTarget final : public SampleTarget {
 public:
  TwinTarget(const typename C::Params& params, const drive::AdcCalibration<float, N>& cal, float period, float cutoff_hz,
             const link::SetSensing& sensing)
      : model_(iust6r::params<float>()), pipe_(model_, params, cal) {
    pipe_.controller().set_torque_split(false);
    if (!pipe_.configure(period, static_cast<pipeline::SpeedMode>(sensing.mode), cutoff_hz, estimator_params(sensing)))
      throw std::logic_error("processor-in-the-loop twin: the sensing configuration was refused");
    safety_.rearm();
    safety_.start(0, 1);  // no link on the host: never polled, so the timeout never runs
  }
  link::PilDuties step(const link::PilSample& m) override {
    link::PilDuties r;
    r.sample_seq = 0;
    if (safety_.outputs_enabled()) {
      pipeline::Reference<float, N> ref;
      for (int i = 0; i < N; ++i) {
        ref.q(i) = m.q_des[i];
        ref.qd(i) = m.qd_des[i];
        ref.qdd(i) = m.qdd_des[i];
      }
      const pipeline::Outcome o = pipe_.step(m.counts, ref, safety_);
      r.status = static_cast<std::uint8_t>(o.status);
      for (int i = 0; i < N; ++i) {
        r.duty[i] = pipe_.duty()(i);
        r.tau[i] = pipe_.output().tau(i);
        r.qd[i] = pipe_.input().qd(i);
        r.s[i] = pipe_.output().s(i);
      }
      ++sample_;
    }
    r.state = static_cast<std::uint8_t>(safety_.state());
    r.fault = static_cast<std::uint8_t>(safety_.fault());
    r.sample = sample_;
    return r;
  }

 private:
  Model<float, N> model_;
  pipeline::SamplePipeline<C> pipe_;
  link::SafetyMonitor safety_;
  std::uint32_t sample_ = 0;
};

/// The twin of the scenario's law.
std::unique_ptr<SampleTarget> make_twin(const Scenario& sc, const drive::AdcCalibration<float, N>& cal) {
  return visit_law(sc.controller, [&](auto law) -> std::unique_ptr<SampleTarget> {
    using C = typename decltype(law)::template controller<float, N>;
    using Pd = typename decltype(law)::template params<double, N>;
    const Pd pd = resolved_params<Pd>(sc);
    typename C::Params pf;
    for (const auto& d : param_table<Pd>)
      for (int i = 0; i < N; ++i)
        (void)set_param(pf, d.name, i, static_cast<double>(static_cast<float>((pd.*d.member)(i))));
    return std::make_unique<TwinTarget<C>>(pf, cal, static_cast<float>(sc.period_s),
                                           static_cast<float>(sc.sensors.lowpass_hz), sensing_message(sc));
  });
}

/// The double-precision host controller on the target's inputs: the same sample pipeline (counts to angles,
/// speed estimate, the scenario's law with its parameters as resolved in double, eq. (4.1) duty, the safety
/// rules) as SamplePipeline<controller<double, 6>>, on the firmware's calibration (its float numbers, exact
/// in double) and the iust6r model in double, fed the counts each sample the target got and the reference in
/// double. Its torque is what the board's float and fixed-point arithmetic is compared with
/// (PilResult::torque_vs_double).
class DoubleReference {
 public:
  virtual ~DoubleReference() = default;
  /// One sample; false once the double pipeline has stopped (a fault) or did not run the law.
  virtual bool step(const std::uint16_t* counts, const JointSample<double, N>& ref, VecN<double, N>& tau) = 0;
};

template <JointController C> class DoubleReferenceOf final : public DoubleReference {
 public:
  DoubleReferenceOf(const typename C::Params& params, const drive::AdcCalibration<double, N>& cal, double period,
                    double cutoff_hz, const link::SetSensing& sensing)
      : model_(iust6r::params<double>()), pipe_(model_, params, cal) {
    pipe_.controller().set_torque_split(false);
    if (!pipe_.configure(period, static_cast<pipeline::SpeedMode>(sensing.mode), cutoff_hz,
                         estimator_params<double>(sensing)))
      throw std::logic_error("processor-in-the-loop double reference: the sensing configuration was refused");
    safety_.rearm();
    safety_.start(0, 1);
  }
  bool step(const std::uint16_t* counts, const JointSample<double, N>& r, VecN<double, N>& tau) override {
    if (!safety_.outputs_enabled()) return false;
    pipeline::Reference<double, N> ref;
    ref.q = r.q;
    ref.qd = r.qd;
    ref.qdd = r.qdd;
    const pipeline::Outcome o = pipe_.step(counts, ref, safety_);
    tau = pipe_.output().tau;
    return o.ran && o.status == Status::ok;
  }

 private:
  Model<double, N> model_;
  pipeline::SamplePipeline<C> pipe_;
  link::SafetyMonitor safety_;
};

/// The firmware's calibration in double (its float numbers, exact in double).
drive::AdcCalibration<double, N> in_double(const drive::AdcCalibration<float, N>& calf) {
  drive::AdcCalibration<double, N> cal;
  for (int i = 0; i < N; ++i) {
    cal.joint[i].offset_rad = calf.joint[i].offset_rad;
    cal.joint[i].gain_rad_per_count = calf.joint[i].gain_rad_per_count;
    cal.joint[i].count_min = calf.joint[i].count_min;
    cal.joint[i].count_max = calf.joint[i].count_max;
  }
  return cal;
}

std::unique_ptr<DoubleReference> make_double_reference(const Scenario& sc, const drive::AdcCalibration<float, N>& calf) {
  const drive::AdcCalibration<double, N> cal = in_double(calf);
  return visit_law(sc.controller, [&](auto law) -> std::unique_ptr<DoubleReference> {
    using C = typename decltype(law)::template controller<double, N>;
    using P = typename decltype(law)::template params<double, N>;
    return std::make_unique<DoubleReferenceOf<C>>(resolved_params<P>(sc), cal, sc.period_s, sc.sensors.lowpass_hz,
                                                  sensing_message(sc));
  });
}

/// The firmware's name of a fault code (link/safety.hpp holds the one list).
const char* fault_name(std::uint8_t f) { return link::to_string(static_cast<link::Fault>(f)); }

/// The start of a PIL run: the scenario's rate, the link timeout, the speed filter.
link::Start start_message(const Scenario& sc, const PilOptions& o) {
  link::Start s;
  s.mode = link::RunMode::pil;
  s.rate_hz = static_cast<std::uint16_t>(std::lround(1.0 / sc.period_s));
  s.link_timeout_ms = o.link_timeout_ms;
  s.velocity_cutoff_hz = static_cast<float>(sc.sensors.lowpass_hz);
  return s;
}

/// Configures a target over the link for the scenario; throws InputError(firmware) on a refusal.
void configure(PilLink& l, const Scenario& sc, const link::HelloReply& h, const drive::AdcCalibration<float, N>& cal,
               const PilOptions& o) {
  const auto refused = [&](const char* what, const link::Ack& a) {
    throw InputError(ErrorKind::firmware,
                     fmt::format("{}: the firmware refused {} (result {}, joint {}, status {})", l.description(), what,
                                 static_cast<int>(a.result), static_cast<int>(a.joint), static_cast<int>(a.status)));
  };
  if (h.protocol_version != link::kProtocolVersion || h.dof != N)
    throw InputError(ErrorKind::firmware, fmt::format("{}: protocol {} with {} joints, expected protocol {} with {}",
                                                      l.description(), h.protocol_version, h.dof, link::kProtocolVersion, N));
  // The images carry every law of the registry; the scenario's is selected (the running law reported by the
  // hello as its registry index keeps its parameters until they are set below).
  if (h.law != static_cast<std::uint8_t>(sc.controller)) {
    link::SelectLaw m;
    m.set_name(to_string(sc.controller));
    const link::Ack a = l.command(m);
    if (a.result == link::Result::unknown_name)
      throw InputError(ErrorKind::bad_file,
                       fmt::format("{}: controller.type: the firmware image does not carry the law '{}' ({}); "
                                   "run it with --twin or with an image built from this source",
                                   sc.where("controller.type"), to_string(sc.controller), law_info(sc.controller).name));
    if (a.result != link::Result::ok) refused("select_law", a);
  }
  if (const link::Ack a = l.command(link::Rearm{}); a.result != link::Result::ok) refused("rearm", a);
  for_each_param(sc, [&](const char* name, const float* v) {
    link::SetParam m;
    m.set_name(name);
    m.joint_mask = (1u << N) - 1u;
    for (int i = 0; i < N; ++i) m.value[i] = v[i];
    if (const link::Ack a = l.command(m); a.result != link::Result::ok) refused(name, a);
  });
  for (int i = 0; i < N; ++i) {
    link::SetCalibration m;
    m.joint = static_cast<std::uint8_t>(i);
    m.offset_rad = cal.joint[i].offset_rad;
    m.gain_rad_per_count = cal.joint[i].gain_rad_per_count;
    m.count_min = cal.joint[i].count_min;
    m.count_max = cal.joint[i].count_max;
    if (const link::Ack a = l.command(m); a.result != link::Result::ok) refused("the calibration", a);
  }
  if (const link::Ack a = l.command(sensing_message(sc)); a.result != link::Result::ok) refused("the speed estimator", a);
  // A refused value trips the firmware: rearm again before the start.
  if (const link::Ack a = l.command(link::Rearm{}); a.result != link::Result::ok) refused("rearm", a);
  if (const link::Ack a = l.command(start_message(sc, o)); a.result != link::Result::ok) refused("start", a);
}

}  // namespace

void check_pil_scenario(const Scenario& sc) {
  if (sc.dof() != N)
    refuse(sc, "plant.model", fmt::format("the firmware drives {} joints, the plant '{}' has {}", N, sc.model, sc.dof()));
  if (sc.model != "iust6r")
    refuse(sc, "plant.model",
           fmt::format("the firmware carries the built-in iust6r model as its nominal model, found '{}'", sc.model));
  if (sc.nominal_payload().mass != 0.0)
    refuse(sc, "controller.nominal_payload", "the firmware's model has no payload; use 0 (the plant may carry one)");
  const double rate = 1.0 / sc.period_s;
  if (std::abs(rate - std::round(rate)) > 1e-6 * rate || rate < 1.0 || rate > 5000.0)
    refuse(sc, "sim.period", fmt::format("the firmware runs at a whole rate of 1 to 5000 Hz, found {} s", sc.period_s));
  if (sc.sensors.delay_samples != 0) refuse(sc, "sensors.delay_samples", "the firmware has no one-sample delay");
  if (sc.sensors.adc_bits < 1 || sc.sensors.adc_bits > 16)
    refuse(sc, "sensors.adc_bits", "1 to 16 for the link's u16 counts");
}

namespace {

/// The target as the closed loop's sample stage (sim/closed_loop.hpp): the plant's angles become ADC counts of
/// the firmware's calibration, the target answers with duties, and the plant receives the motors' torque
/// u = u_s (d - qd / w_nl) at its actual speed (eq. (4.1)); the target's cost per step is accumulated.
class PilStage final : public SampleStage<N> {
 public:
  PilStage(const Model<double, N>& plant, SampleTarget& target, const drive::AdcCalibration<float, N>& cal, int adc_bits,
           PilResult& res, DoubleReference* reference = nullptr)
      : plant_(plant), target_(target), reference_(reference), motor_(drive::MotorLine<double, N>::from_model(plant)),
        cal_(in_double(cal)), full_scale_(static_cast<std::uint16_t>((1u << adc_bits) - 1u)), res_(res) {}

  void reset() noexcept override {}

  StageStatus step(long, double, const VecN<double, N>& q, const VecN<double, N>& qd, const JointSample<double, N>& ref,
                   StageOutput<N>& out) noexcept override {
    link::PilSample m;
    for (int i = 0; i < N; ++i) {
      m.counts[i] = drive::angle_to_count(cal_.joint[i], q(i), full_scale_);
      m.q_des[i] = static_cast<float>(ref.q(i));
      m.qd_des[i] = static_cast<float>(ref.qd(i));
      m.qdd_des[i] = static_cast<float>(ref.qdd(i));
    }
    link::PilDuties d;
    try {
      check_interrupted();  // SIGINT, SIGTERM, SIGHUP: Interrupted, rethrown after the loop
      d = target_.step(m);
    } catch (...) {
      // A lost link or an interrupt ends the run here and is rethrown by run_pil() after the loop.
      error_ = std::current_exception();
      StageStatus st;
      st.status = SimStatus::firmware_fault;
      st.quantity = "link";
      return st;
    }
    if (d.state != static_cast<std::uint8_t>(link::SafetyState::running)) {
      res_.fault = fault_name(d.fault);
      StageStatus st;
      st.status = SimStatus::firmware_fault;
      st.quantity = fault_name(d.fault);
      return st;
    }
    if (target_.last_zeroed()) {
      // A soak's missed sample or stopped firmware: zero duty for this period.
      out.u_cmd.setZero();
      out.s.setZero();
      out.corr.setZero();
      out.u = drive::duty_to_torque(motor_, VecN<double, N>(VecN<double, N>::Zero()), qd);
      for (int i = 0; i < N; ++i) {
        const TorqueBounds<double> b = motor_bounds(plant_.link(i), qd(i));
        out.lower(i) = b.lower;
        out.upper(i) = b.upper;
        if (plant_.link(i).has_motor()) out.u(i) = std::min(std::max(out.u(i), b.lower), b.upper);
      }
      return {};
    }
    compare_with_double(m, ref, d);
    VecN<double, N> duty;
    for (int i = 0; i < N; ++i) {
      out.u_cmd(i) = d.tau[i];
      duty(i) = d.duty[i];
      out.s(i) = d.s[i];
    }
    out.corr.setZero();  // the target does not compute the split
    out.u = drive::duty_to_torque(motor_, duty, qd);
    for (int i = 0; i < N; ++i) {
      const TorqueBounds<double> b = motor_bounds(plant_.link(i), qd(i));
      out.lower(i) = b.lower;
      out.upper(i) = b.upper;
      // |d| <= 1 puts u inside the bounds up to one rounding; the clip makes it exact.
      if (plant_.link(i).has_motor()) out.u(i) = std::min(std::max(out.u(i), b.lower), b.upper);
    }
    account(d);
    return {};
  }

  /// The exception of a failed exchange, if one ended the run.
  std::exception_ptr error() const noexcept { return error_; }

  /// Means of the cost per step.
  void finish() noexcept {
    PilFirmwareReport& f = res_.firmware;
    if (f.steps == 0) return;
    const double n = static_cast<double>(f.steps);
    f.cost_mean = sum_cost_ / n;
    f.sensor_mean = sum_sensor_ / n;
    f.control_mean = sum_control_ / n;
    f.output_mean = sum_output_ / n;
  }

 private:
  /// The target's torque against the double-precision pipeline's on the same counts (both ran the law).
  void compare_with_double(const link::PilSample& m, const JointSample<double, N>& ref, const link::PilDuties& d) {
    if (reference_ == nullptr) return;
    VecN<double, N> tau;
    const bool ran = reference_->step(m.counts, ref, tau);
    if (!ran || d.status != static_cast<std::uint8_t>(Status::ok)) return;
    PilTorqueVsDouble& t = res_.torque_vs_double;
    t.present = true;
    ++t.samples;
    for (int i = 0; i < N; ++i) {
      const double e = std::abs(static_cast<double>(d.tau[i]) - tau(i));
      const double us = plant_.link(i).stall_torque;
      const auto k = static_cast<std::size_t>(i);
      t.max_abs_nm[k] = std::max(t.max_abs_nm[k], e);
      if (us > 0.0) t.max_fraction_of_stall[k] = std::max(t.max_fraction_of_stall[k], e / us);
    }
  }

  void account(const link::PilDuties& d) noexcept {
    PilFirmwareReport& f = res_.firmware;
    const std::uint32_t c = d.cost();
    ++f.steps;
    sum_cost_ += c;
    sum_sensor_ += d.cost_sensor;
    sum_control_ += d.cost_control;
    sum_output_ += d.cost_output;
    f.cost_max = std::max(f.cost_max, c);
    f.sensor_max = std::max(f.sensor_max, d.cost_sensor);
    f.control_max = std::max(f.control_max, d.cost_control);
    f.output_max = std::max(f.output_max, d.cost_output);
  }

  const Model<double, N>& plant_;
  SampleTarget& target_;
  DoubleReference* reference_;
  drive::MotorLine<double, N> motor_;
  drive::AdcCalibration<double, N> cal_;
  std::uint16_t full_scale_;
  PilResult& res_;
  std::exception_ptr error_;
  double sum_cost_ = 0, sum_sensor_ = 0, sum_control_ = 0, sum_output_ = 0;
};

}  // namespace

PilResult run_pil(const Scenario& sc, const PilOptions& o, Trace* trace) {
  check_pil_scenario(sc);
  const auto* reference = std::get_if<JointTable<double, N>>(&sc.reference.table);
  if (reference == nullptr) throw std::logic_error("run_pil: the scenario has no 6-joint reference");
  const Model<double, N> plant_model(sc.robot.params<N>());
  SimOptions<N> opt = sim_options<N>(sc);
  opt.sensors = SensorOptions<double, N>{};  // the target measures: counts go to it, angles come from the plant
  // The board's calibration and model are the nominal arm's; the plant may carry plant.perturb.
  const drive::AdcCalibration<float, N> cal = calibration(sc, Model<double, N>(sc.nominal_robot.params<N>()));

  PilResult res;
  res.velocity_cutoff_hz = sc.sensors.lowpass_hz;
  res.adc_bits = sc.sensors.adc_bits;
  std::unique_ptr<PilLink> lnk;
  std::unique_ptr<SampleTarget> target;
  if (o.target == PilTarget::twin) {
    if (o.faults.enabled())
      throw InputError(ErrorKind::usage, "--link-faults: the twin has no link to inject faults into; use --qemu");
    res.target = "twin";
    target = make_twin(sc, cal);
  } else {
    res.target = o.target == PilTarget::qemu ? "qemu" : o.target == PilTarget::serial ? "serial" : "stream";
    lnk = PilLink::open(o);
    const link::HelloReply h = lnk->hello();
    res.firmware.present = true;
    res.firmware.board = h.board == 0 ? "lpc1768" : h.board == 1 ? "mps2-an385" : fmt::format("board {}", h.board);
    res.firmware.controller = std::string(h.controller, strnlen(h.controller, sizeof h.controller));
    res.firmware.cost_unit = h.cost_unit == link::CostUnit::instructions ? "instructions" : "cycles";
    configure(*lnk, sc, h, cal, o);
    target = std::make_unique<LinkTarget>(*lnk, o.faults, start_message(sc, o), res.link_faults);
  }

  const std::unique_ptr<DoubleReference> double_reference = make_double_reference(sc, cal);
  // A soak's recoveries restart the firmware's pipeline: no sample-by-sample comparison with the double one.
  PilStage stage(plant_model, *target, cal, sc.sensors.adc_bits, res,
                 o.faults.enabled() ? nullptr : double_reference.get());
  std::optional<TraceRecorder<N>> recorder;
  if (trace != nullptr) {
    trace->reset(N, static_cast<std::size_t>(sc.expected_samples()));
    recorder.emplace(*trace);
  }
  const auto start = std::chrono::steady_clock::now();
  const SimResult<N> r = run_closed_loop<N>(plant_model, stage, *reference, VecN<double, N>(sc.initial_q.head<N>()),
                                            VecN<double, N>(sc.initial_qd.head<N>()), opt, recorder ? &*recorder : nullptr);
  const auto stop = std::chrono::steady_clock::now();
  if (stage.error()) std::rethrow_exception(stage.error());
  stage.finish();
  if (lnk) {
    if (o.faults.enabled()) lnk->drain(2 * o.faults.miss_timeout_s);  // a soak: answers still on their way
    res.firmware.counters = lnk->counters();
    if (o.faults.enabled()) lnk->tally_answers(res.link_faults);
    (void)lnk->command(link::Stop{});
  }
  copy_result(r, res.result);
  res.result.wall_time_s = std::chrono::duration<double>(stop - start).count();
  return res;
}

nlohmann::json pil_summary_json(const Scenario& sc, const PilResult& r) {
  nlohmann::json j = summary_json(sc, r.result);
  j["target"] = r.target;
  if (!r.fault.empty()) j["fault"] = r.fault;
  j["sensors"] = {{"adc_bits", r.adc_bits},
                  {"velocity", sc.sensors.velocity == drive::SpeedMode::levant
                                   ? fmt::format("Levant's differentiator of order {}", sc.sensors.levant_order)
                               : sc.sensors.velocity == drive::SpeedMode::alpha_beta
                                   ? std::string("alpha-beta filter")
                                   : std::string("difference of consecutive samples over the period")},
                  {"velocity_cutoff_hz", r.velocity_cutoff_hz},
                  {"measured_by", r.target == "twin" ? "the host twin of the firmware" : "the firmware"}};
  j["max_abs_correction_note"] = "not computed by the firmware (its torque split is off): 0";
  const PilTorqueVsDouble& tv = r.torque_vs_double;
  nlohmann::json tvd = nullptr;
  if (tv.present) {
    double abs_max = 0.0, frac_max = 0.0;
    for (int i = 0; i < N; ++i) {
      abs_max = std::max(abs_max, tv.max_abs_nm[static_cast<std::size_t>(i)]);
      frac_max = std::max(frac_max, tv.max_fraction_of_stall[static_cast<std::size_t>(i)]);
    }
    tvd = {{"max_abs_nm", abs_max},
           {"max_abs_nm_per_joint", tv.max_abs_nm},
           {"max_fraction_of_stall", frac_max},
           {"max_fraction_of_stall_per_joint", tv.max_fraction_of_stall},
           {"samples", tv.samples},
           {"note", "the target's torque against the same law and sensing pipeline in double on the same counts; "
                    "fraction of each motor's stall torque u_s (Table 4)"}};
  }
  j["torque_vs_double"] = tvd;
  if (!r.firmware.present) {
    j["firmware"] = nullptr;
    return j;
  }
  const PilFirmwareReport& f = r.firmware;
  const link::Counters& c = f.counters;
  nlohmann::json fw;
  fw["board"] = f.board;
  fw["controller"] = f.controller;
  fw["cost_unit"] = f.cost_unit;
  fw["frames_received"] = c.frames_ok;
  fw["frames_dropped"] = c.crc_errors + c.length_errors + c.oversize + c.seq_dropped;
  fw["dropped"] = {{"crc_errors", c.crc_errors},
                   {"length_errors", c.length_errors},
                   {"oversize", c.oversize},
                   {"out_of_sequence", c.seq_dropped},
                   {"sequence_numbers_lost", c.seq_lost}};
  fw["malformed"] = c.malformed;
  fw["refused"] = c.refused;
  fw["rx_overflow"] = c.rx_overflow;
  fw["tx_overflow"] = c.tx_overflow;
  nlohmann::json faults = nlohmann::json::object();
  std::uint32_t total = 0;
  for (int i = 1; i < link::kFaultCount; ++i) {
    faults[fault_name(static_cast<std::uint8_t>(i))] = c.trips[i];
    total += c.trips[i];
  }
  fw["faults"] = faults;
  fw["fault_count"] = total;
  fw["samples"] = c.samples;
  const std::string key = f.cost_unit == "instructions" ? "instructions_per_step" : "cycles_per_step";
  fw[key] = {{"mean", f.cost_mean}, {"max", f.cost_max}, {"steps", f.steps}};
  fw["breakdown"] = {{"sensor", {{"mean", f.sensor_mean}, {"max", f.sensor_max}}},
                     {"control", {{"mean", f.control_mean}, {"max", f.control_max}}},
                     {"output", {{"mean", f.output_mean}, {"max", f.output_max}}}};
  fw["torque_vs_double"] = tvd;
  j["firmware"] = fw;
  if (r.link_faults.samples > 0) {
    const LinkFaultCounts& k = r.link_faults;
    const std::uint32_t frame_errors = c.crc_errors + c.length_errors + c.oversize;
    j["link_faults"] = {
        {"samples", k.samples},
        {"frames_sent", k.frames_sent},
        {"injected", {{"corrupt", k.corrupt}, {"drop", k.drop}, {"duplicate", k.duplicate}, {"reorder", k.reorder},
                      {"delay", k.delay}, {"silences", k.silences}}},
        {"caught_by_firmware", {{"frame_errors", frame_errors}, {"out_of_sequence", c.seq_dropped},
                                {"sequence_numbers_lost", c.seq_lost}, {"link_timeouts", c.trips[2]}}},
        {"caught_by_host", {{"missed", k.missed}, {"zero_duty_periods", k.zero_duty_periods},
                            {"recoveries", k.recoveries}}},
        {"answered", k.answered},
        {"answers_to_bad_frames", k.answers_to_bad_frames},
        {"extra_answers", k.extra_answers},
        {"late_answers", k.late_answers},
        {"watchdog_resets", c.trips[8]}};
  }
  return j;
}

}  // namespace ismc
