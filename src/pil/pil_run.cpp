// Processor-in-the-loop runs (pil/pil.hpp, docs/pil.md): the lockstep loop, the host twin of the firmware's
// sample pipeline, the summary.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "../io/scenario_internal.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/drive/adc.hpp"
#include "ismc/drive/motor_duty.hpp"
#include "ismc/drive/velocity.hpp"
#include "ismc/io/errors.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/pil/pil.hpp"

namespace ismc {

namespace {

constexpr int N = 6;
using Controller = Ismc<float, N>;  // the law the firmware images run (firmware/app/config.hpp)
/// Margin beyond each joint limit inside which a reading is still an angle (as firmware/app/config.hpp).
constexpr double kAdcMarginRad = 0.0872664626;

[[noreturn]] void refuse(const Scenario& sc, const std::string& what) {
  throw InputError(ErrorKind::bad_file, fmt::format("{}: processor-in-the-loop: {}", sc.source, what));
}

/// The calibration sent to the target: a converter of sensors.adc_bits over [range_min, range_max] per joint,
/// valid within the joint limits plus the margin (the firmware's own default has the same form).
drive::AdcCalibration<float, N> calibration(const Scenario& sc, const Model<double, N>& plant) {
  drive::AdcCalibration<float, N> c;
  for (int i = 0; i < N; ++i) {
    const LinkParams<double>& l = plant.link(i);
    c.joint[i] = drive::linear_calibration<float>(
        static_cast<float>(sc.sensors.range_min(i)), static_cast<float>(sc.sensors.range_max(i)), sc.sensors.adc_bits,
        static_cast<float>(l.q_min - kAdcMarginRad), static_cast<float>(l.q_max + kAdcMarginRad));
  }
  return c;
}

/// The controller parameters resolved as run_scenario() resolves them (defaults, then the file's).
IsmcParams<double, N> resolved_params(const Scenario& sc) {
  IsmcParams<double, N> p;
  for (const ControllerSetting& s : sc.controller_params)
    for (int j = 0; j < N; ++j) (void)set_param(p, s.name, j, s.values[static_cast<std::size_t>(j)]);
  return p;
}

/// What answers a sample: the link to a target, or the twin.
class SampleTarget {
 public:
  virtual ~SampleTarget() = default;
  virtual link::PilDuties step(const link::PilSample& s) = 0;
};

class LinkTarget final : public SampleTarget {
 public:
  explicit LinkTarget(PilLink& l) : link_(l) {}
  link::PilDuties step(const link::PilSample& s) override { return link_.sample(s); }

 private:
  PilLink& link_;
};

/// The firmware's per-sample pipeline (firmware/app/firmware.hpp, Firmware::step and pil_sample) on the host,
/// in float, from the same headers: counts to angles (drive/adc.hpp), speed by difference and low-pass
/// (drive/velocity.hpp), the controller on the firmware's model (built-in iust6r in float, no payload, the
/// torque split off as on the target), duty of eq. (4.1) (drive/motor_duty.hpp), and the fault rules of
/// link/safety.hpp. tests/pil/pil_test.cpp checks it against the firmware in QEMU, sample by sample.
class TwinTarget final : public SampleTarget {
 public:
  TwinTarget(const Model<float, N>& model, const IsmcParams<float, N>& params, const drive::AdcCalibration<float, N>& cal,
             float period, float cutoff_hz)
      : model_(model), ctrl_(model_, params), motor_(drive::MotorLine<float, N>::from_model(model_)), cal_(cal),
        period_(period) {
    ctrl_.set_torque_split(false);
    vel_.configure(period, cutoff_hz);
    ctrl_.reset();
  }
  link::PilDuties step(const link::PilSample& m) override {
    link::PilDuties r;
    r.sample_seq = 0;
    if (running_) {
      const int bad = cal_.to_angles(m.counts, in_.q);
      if (bad < 0) in_.qd = vel_.update(in_.q);
      Status st = Status::ok;
      if (bad < 0) {
        for (int i = 0; i < N; ++i) {
          in_.q_des(i) = m.q_des[i];
          in_.qd_des(i) = m.qd_des[i];
          in_.qdd_des(i) = m.qdd_des[i];
        }
        in_.dt = period_;
        st = ctrl_.update(in_, out_);
      } else {
        out_.set_zero();
      }
      VecN<float, N> duty;
      const drive::DutyResult dr = drive::torque_to_duty(motor_, out_.tau, in_.qd, duty);
      fault_ = link::sample_fault(bad < 0, st, dr.ok());
      if (fault_ != link::Fault::none) {
        running_ = false;
        duty.setZero();
      }
      r.status = static_cast<std::uint8_t>(st);
      for (int i = 0; i < N; ++i) {
        r.duty[i] = duty(i);
        r.tau[i] = out_.tau(i);
        r.qd[i] = in_.qd(i);
        r.s[i] = out_.s(i);
      }
      ++sample_;
    }
    r.state = static_cast<std::uint8_t>(running_ ? link::SafetyState::running : link::SafetyState::disarmed);
    r.fault = static_cast<std::uint8_t>(fault_);
    r.sample = sample_;
    return r;
  }

 private:
  Model<float, N> model_;
  Controller ctrl_;
  drive::MotorLine<float, N> motor_;
  drive::AdcCalibration<float, N> cal_;
  drive::VelocityEstimator<float, N> vel_;
  ControlInput<float, N> in_;
  ControlOutput<float, N> out_;
  float period_;
  bool running_ = true;
  link::Fault fault_ = link::Fault::none;
  std::uint32_t sample_ = 0;
};

const char* fault_name(std::uint8_t f) {
  switch (static_cast<link::Fault>(f)) {
    case link::Fault::none: return "none";
    case link::Fault::stop_command: return "stop_command";
    case link::Fault::link_timeout: return "link_timeout";
    case link::Fault::adc_range: return "adc_range";
    case link::Fault::non_finite: return "non_finite";
    case link::Fault::controller_status: return "controller_status";
    case link::Fault::parameter_refused: return "parameter_refused";
    case link::Fault::deadline_miss: return "deadline_miss";
    case link::Fault::watchdog_reset: return "watchdog_reset";
  }
  return "unknown";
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
  const std::string ctrl(h.controller, strnlen(h.controller, sizeof h.controller));
  if (ctrl != to_string(sc.controller))
    throw InputError(ErrorKind::bad_file, fmt::format("{}: the firmware runs controller '{}', the scenario asks for '{}'",
                                                      sc.source, ctrl, to_string(sc.controller)));
  if (const link::Ack a = l.command(link::Rearm{}); a.result != link::Result::ok) refused("rearm", a);
  const IsmcParams<double, N> p = resolved_params(sc);
  for (const auto& d : param_table<IsmcParams<double, N>>) {
    link::SetParam m;
    m.set_name(d.name);
    m.joint_mask = (1u << N) - 1u;
    for (int i = 0; i < N; ++i) m.value[i] = static_cast<float>((p.*d.member)(i));
    if (const link::Ack a = l.command(m); a.result != link::Result::ok) refused(d.name, a);
  }
  for (int i = 0; i < N; ++i) {
    link::SetCalibration m;
    m.joint = static_cast<std::uint8_t>(i);
    m.offset_rad = cal.joint[i].offset_rad;
    m.gain_rad_per_count = cal.joint[i].gain_rad_per_count;
    m.count_min = cal.joint[i].count_min;
    m.count_max = cal.joint[i].count_max;
    if (const link::Ack a = l.command(m); a.result != link::Result::ok) refused("the calibration", a);
  }
  // A refused value trips the firmware: rearm again before the start.
  if (const link::Ack a = l.command(link::Rearm{}); a.result != link::Result::ok) refused("rearm", a);
  link::Start s;
  s.mode = link::RunMode::pil;
  s.rate_hz = static_cast<std::uint16_t>(std::lround(1.0 / sc.period_s));
  s.link_timeout_ms = o.link_timeout_ms;
  s.velocity_cutoff_hz = static_cast<float>(sc.sensors.lowpass_hz);
  if (const link::Ack a = l.command(s); a.result != link::Result::ok) refused("start", a);
}

}  // namespace

void check_pil_scenario(const Scenario& sc) {
  if (sc.dof() != N) refuse(sc, fmt::format("the firmware drives {} joints, the plant has {}", N, sc.dof()));
  if (sc.model != "iust6r")
    refuse(sc, fmt::format("plant.model: the firmware carries the built-in iust6r model as its nominal model, found '{}'",
                           sc.model));
  if (sc.controller != ControllerType::ismc)
    refuse(sc, fmt::format("controller.type: the firmware images run ismc, found {}", to_string(sc.controller)));
  if (sc.nominal_payload.mass != 0.0)
    refuse(sc, "controller.nominal_payload: the firmware's model has no payload; use 0 (the plant may carry one)");
  const double rate = 1.0 / sc.period_s;
  if (std::abs(rate - std::round(rate)) > 1e-6 * rate || rate < 1.0 || rate > 5000.0)
    refuse(sc, fmt::format("sim.period: the firmware runs at a whole rate of 1 to 5000 Hz, found {} s", sc.period_s));
  if (sc.sensors.delay_samples != 0) refuse(sc, "sensors.delay: the firmware has no one-sample delay");
  if (sc.sensors.adc_bits < 1 || sc.sensors.adc_bits > 16) refuse(sc, "sensors.adc_bits: 1 to 16 for the link's u16 counts");
}

PilResult run_pil(const Scenario& sc, const PilOptions& o, const std::string& csv_path) {
  check_pil_scenario(sc);
  const auto* reference = std::get_if<JointTable<double, N>>(&sc.reference.table);
  if (reference == nullptr) throw std::logic_error("run_pil: the scenario has no 6-joint reference");
  const Model<double, N> plant_model(sc.robot.params<N>());
  SimOptions<N> opt = scenario_detail::sim_options<N>(sc);
  opt.sensors = SensorOptions<double, N>{};  // the target measures: counts go to it, angles come from the plant
  detail::Plant<N> plant(plant_model, opt);
  const drive::MotorLine<double, N> motor = drive::MotorLine<double, N>::from_model(plant_model);
  const drive::AdcCalibration<float, N> cal = calibration(sc, plant_model);
  drive::AdcCalibration<double, N> cal_d;
  for (int i = 0; i < N; ++i) {
    cal_d.joint[i].offset_rad = cal.joint[i].offset_rad;
    cal_d.joint[i].gain_rad_per_count = cal.joint[i].gain_rad_per_count;
  }
  const auto full_scale = static_cast<std::uint16_t>((1u << sc.sensors.adc_bits) - 1u);

  PilResult res;
  res.velocity_cutoff_hz = sc.sensors.lowpass_hz;
  res.adc_bits = sc.sensors.adc_bits;
  std::unique_ptr<PilLink> lnk;
  std::unique_ptr<SampleTarget> target;
  if (o.target == PilTarget::twin) {
    res.target = "twin";
    const IsmcParams<double, N> pd = resolved_params(sc);
    IsmcParams<float, N> pf;
    for (const auto& d : param_table<IsmcParams<double, N>>)
      for (int i = 0; i < N; ++i) (void)set_param(pf, d.name, i, static_cast<double>(static_cast<float>((pd.*d.member)(i))));
    const Model<float, N> fw_model = builtin_model("iust6r")->model<float, N>();
    target = std::make_unique<TwinTarget>(fw_model, pf, cal, static_cast<float>(sc.period_s),
                                          static_cast<float>(sc.sensors.lowpass_hz));
  } else {
    res.target = o.target == PilTarget::qemu ? "qemu" : "serial";
    lnk = PilLink::open(o);
    const link::HelloReply h = lnk->hello();
    res.firmware.present = true;
    res.firmware.board = h.board == 0 ? "lpc1768" : h.board == 1 ? "mps2-an385" : fmt::format("board {}", h.board);
    res.firmware.controller = std::string(h.controller, strnlen(h.controller, sizeof h.controller));
    res.firmware.cost_unit = h.cost_unit == link::CostUnit::instructions ? "instructions" : "cycles";
    configure(*lnk, sc, h, cal, o);
    target = std::make_unique<LinkTarget>(*lnk);
  }

  const double T = sc.period_s;
  const long K = static_cast<long>(std::ceil(sc.duration_s / T - 1e-9));
  const int sub = static_cast<int>(std::ceil(T / sc.substep_s - 1e-9));
  const double h_rk = T / sub;
  double h_dp = sc.substep_s;
  std::vector<SimTraceRow<N>> trace;
  if (!csv_path.empty()) trace.reserve(static_cast<std::size_t>(K + 1));
  MetricsAccumulator<double, N> acc(opt.window_start_s, opt.window_end_s);
  Data<double, N> data(plant_model);
  VecN<double, N> q = scenario_detail::fixed<N>(sc.initial_q), qd = scenario_detail::fixed<N>(sc.initial_qd);
  std::string status = "ok";
  long samples = 0;
  double sum_cost = 0, sum_sensor = 0, sum_control = 0, sum_output = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * T;
    const JointSample<double, N> ref = reference->sample(static_cast<std::size_t>(k));
    link::PilSample m;
    for (int i = 0; i < N; ++i) {
      m.counts[i] = drive::angle_to_count(cal_d.joint[i], q(i), full_scale);
      m.q_des[i] = static_cast<float>(ref.q(i));
      m.qd_des[i] = static_cast<float>(ref.qd(i));
      m.qdd_des[i] = static_cast<float>(ref.qdd(i));
    }
    const link::PilDuties d = target->step(m);
    if (d.state != static_cast<std::uint8_t>(link::SafetyState::running)) {
      status = "firmware_fault";
      res.fault = fault_name(d.fault);
      res.result.fail_time_s = t;
      res.result.fail_quantity = res.fault;
      break;
    }
    VecN<double, N> u_cmd, duty, u, lower, upper, s;
    for (int i = 0; i < N; ++i) {
      u_cmd(i) = d.tau[i];
      duty(i) = d.duty[i];
      s(i) = d.s[i];
    }
    u = drive::duty_to_torque(motor, duty, qd);
    for (int i = 0; i < N; ++i) {
      const TorqueBounds<double> b = motor_bounds(plant_model.link(i), qd(i));
      lower(i) = b.lower;
      upper(i) = b.upper;
      // |d| <= 1 puts u inside the bounds up to one rounding; the clip makes it exact.
      if (plant_model.link(i).has_motor()) u(i) = std::min(std::max(u(i), b.lower), b.upper);
    }
    const Vec3<double> ee = forward_kinematics(plant_model, data, q).p;
    const std::size_t kr = std::min(static_cast<std::size_t>(k), reference->size() - 1);
    const Vec3<double>& ee_des = reference->row(kr).p_desired;
    const VecN<double, N> corr = VecN<double, N>::Zero();  // the target does not compute the split
    acc.add(t, u_cmd, u, corr, VecN<double, N>(q - ref.q), qd, (ee - ee_des).norm(), lower, upper, T);
    if (!csv_path.empty()) trace.push_back({t, q, qd, ref.q, ref.qd, ref.qdd, u_cmd, u, corr, s, ee, ee_des});
    samples = k + 1;
    const std::uint32_t c = d.cost();
    ++res.firmware.steps;
    sum_cost += c;
    sum_sensor += d.cost_sensor;
    sum_control += d.cost_control;
    sum_output += d.cost_output;
    res.firmware.cost_max = std::max(res.firmware.cost_max, c);
    res.firmware.sensor_max = std::max(res.firmware.sensor_max, d.cost_sensor);
    res.firmware.control_max = std::max(res.firmware.control_max, d.cost_control);
    res.firmware.output_max = std::max(res.firmware.output_max, d.cost_output);
    if (k == K) break;
    bool ok = true;
    if (sc.integrator == Integrator::rk4) {
      for (int j = 0; j < sub && ok; ++j) ok = plant.rk4(t + j * h_rk, h_rk, q, qd, u);
    } else {
      ok = plant.dopri5(t, T, h_dp, q, qd, u);
    }
    if (!ok || !q.allFinite() || !qd.allFinite()) {
      status = q.allFinite() && qd.allFinite() ? "singular_mass_matrix" : "non_finite_state";
      res.result.fail_time_s = t + T;
      res.result.fail_quantity = q.allFinite() && qd.allFinite() ? "M(q)" : "q";
      break;
    }
  }
  const auto stop = std::chrono::steady_clock::now();
  if (res.firmware.steps > 0) {
    const double n = static_cast<double>(res.firmware.steps);
    res.firmware.cost_mean = sum_cost / n;
    res.firmware.sensor_mean = sum_sensor / n;
    res.firmware.control_mean = sum_control / n;
    res.firmware.output_mean = sum_output / n;
  }
  if (lnk) {
    res.firmware.counters = lnk->counters();
    (void)lnk->command(link::Stop{});
  }
  if (!csv_path.empty()) write_trajectory_csv<N>(csv_path, trace);

  ScenarioResult& out = res.result;
  out.ok = status == "ok";
  out.status = status;
  out.samples = samples;
  out.wall_time_s = std::chrono::duration<double>(stop - start).count();
  scenario_detail::copy_metrics<N>(acc.result(), out);
  return res;
}

nlohmann::json pil_summary_json(const Scenario& sc, const PilResult& r) {
  nlohmann::json j = summary_json(sc, r.result);
  j["target"] = r.target;
  if (!r.fault.empty()) j["fault"] = r.fault;
  j["sensors"] = {{"adc_bits", r.adc_bits},
                  {"velocity", "difference of consecutive samples over the period"},
                  {"velocity_cutoff_hz", r.velocity_cutoff_hz},
                  {"measured_by", r.target == "twin" ? "the host twin of the firmware" : "the firmware"}};
  j["max_abs_correction_note"] = "not computed by the firmware (its torque split is off): 0";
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
  j["firmware"] = fw;
  return j;
}

}  // namespace ismc
