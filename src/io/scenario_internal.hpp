#pragma once
// Internal to the scenario reader and runner (src/io/scenario*.cpp); not installed, not part of the API.
// The work is spread over several translation units so that no single one instantiates every joint count
// for every controller (compile time and memory).
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "ismc/io/scenario.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/trajectory/circle_path.hpp"
#include "ismc/trajectory/differential_ik.hpp"
#include "ismc/trajectory/polynomial_path.hpp"

namespace ismc::scenario_detail {

using yaml::Field;

enum class TrajKind { joint_quintic, ptp, polynomial, line, circle };

struct TrajSpec {
  explicit TrajSpec(Field where) : section(std::move(where)) {}
  TrajKind kind = TrajKind::joint_quintic;
  std::string type;
  Field section;  // where whole-path problems are reported
  double duration = -1.0;  // the motion's own duration (s), -1 if unbounded
  // joint_quintic
  Eigen::VectorXd q_start, q_end;
  // ptp, line
  Vec3<double> from = Vec3<double>::Zero(), to = Vec3<double>::Zero();
  std::optional<Field> from_field, to_field;
  bool ptp_line = false;
  // polynomial
  PolynomialPath<double>::Coefficients coefficients{};
  bool paper_tracking = false;
  // circle
  CircleParams<double> circle{};
  // Cartesian start
  std::optional<Eigen::VectorXd> start_q;
  std::optional<Field> start_q_field;
  Eigen::VectorXd ik_seed;
  bool seed_given = false;
  bool seed_azimuth = false;
  DiffIkOptions<double> dik{};
  std::optional<Field> dik_field;
};

/// Builds the joint reference of t for the arm at the given sample period and duration into out; refuses
/// (InputError(bad_file) at the trajectory's fields) a target out of reach or a path that leaves the workspace.
/// initial_q is the plant's start if the file gives one (the default IK seed).
void build_reference(const TrajSpec& t, const RobotDescription& robot, const std::optional<Eigen::VectorXd>& initial_q,
                     double period, double duration, ScenarioReference& out);

// ---- running ----------------------------------------------------------------------------------------------

template <int N> VecN<double, N> fixed(const Eigen::VectorXd& v) {
  VecN<double, N> out;
  for (int i = 0; i < N; ++i) out(i) = v(i);
  return out;
}

template <int N> SimOptions<N> sim_options(const Scenario& sc) {
  SimOptions<N> o;
  o.period_s = sc.period_s;
  o.substep_s = sc.substep_s;
  o.duration_s = sc.duration_s;
  o.integrator = sc.integrator;
  o.dopri_rtol = sc.rtol;
  o.dopri_atol = sc.atol;
  o.actuator_limits = sc.actuator_limits;
  o.friction = sc.friction;
  o.stiction_speed = sc.stiction_speed;
  o.disturbance.constant = fixed<N>(sc.disturbance.constant);
  o.disturbance.amplitude = fixed<N>(sc.disturbance.amplitude);
  o.disturbance.frequency_hz = fixed<N>(sc.disturbance.frequency_hz);
  SensorOptions<double, N>& s = o.sensors;
  s.quantize = sc.sensors.quantize;
  s.adc_bits = sc.sensors.adc_bits;
  s.range_min = fixed<N>(sc.sensors.range_min);
  s.range_max = fixed<N>(sc.sensors.range_max);
  s.velocity_from_difference = sc.sensors.velocity_from_difference;
  s.lowpass_cutoff_hz = sc.sensors.lowpass_hz;
  s.delay_one_sample = sc.sensors.delay_samples == 1;
  return o;
}

/// The metrics of a run into the run-time sized result (also used by the PIL loop, pil/pil.hpp).
template <int N> void copy_metrics(const Metrics<double, N>& m, ScenarioResult& out) {
  out.max_abs_torque = m.max_abs_torque;
  out.max_abs_applied = m.max_abs_applied;
  out.max_abs_correction = m.max_abs_correction;
  out.chattering_index = m.chattering_index;
  out.max_joint_error = m.max_joint_error;
  out.rms_joint_error = m.rms_joint_error;
  out.saturated_fraction = m.saturated_fraction;
  out.max_ee_error = m.max_ee_error;
  out.rms_ee_error = m.rms_ee_error;
  out.final_ee_error = m.final_ee_error;
  out.energy_abs_power = m.energy_abs_power;
  out.energy_torque_sq = m.energy_torque_sq;
  out.duration_s = m.duration;
}

/// One run of controller C on N joints (the body of every run_<type>()).
template <int N, typename C> ScenarioResult run_with(const Scenario& sc, const std::string& csv_path) {
  const auto* reference = std::get_if<JointTable<double, N>>(&sc.reference.table);
  if (reference == nullptr) throw std::logic_error("run_scenario: the scenario has no reference of its joint count");
  const Model<double, N> plant(sc.robot.params<N>());
  const Model<double, N> nominal = plant.with_payload(sc.nominal_payload);
  typename C::Params params;
  for (const ControllerSetting& s : sc.controller_params) {
    for (int j = 0; j < N; ++j) {
      const ParamCheck c = set_param(params, s.name, j, s.values[static_cast<std::size_t>(j)]);
      if (!c.ok()) throw std::logic_error(fmt::format("run_scenario: parameter {} of joint {} refused", s.name, j + 1));
    }
  }
  C controller(nominal, params);
  const SimOptions<N> opt = sim_options<N>(sc);
  const char* bad = check_options(opt);
  if (bad[0] != '\0') throw std::logic_error(fmt::format("run_scenario: {}", bad));

  std::vector<SimTraceRow<N>> trace;
  const bool keep = !csv_path.empty() || sc.record_criteria;
  const auto start = std::chrono::steady_clock::now();
  const SimResult<N> r = simulate(plant, controller, *reference, fixed<N>(sc.initial_q), fixed<N>(sc.initial_qd), opt,
                                  keep ? &trace : nullptr);
  const auto stop = std::chrono::steady_clock::now();
  if (!csv_path.empty()) write_trajectory_csv<N>(csv_path, trace);

  ScenarioResult out;
  if (sc.record_criteria) {
    out.ee_error_trace.reserve(trace.size());
    out.bound_trace.reserve(trace.size() * static_cast<std::size_t>(N));
    for (const SimTraceRow<N>& row : trace) {
      out.ee_error_trace.push_back((row.ee - row.ee_des).norm());
      for (int i = 0; i < N; ++i) {
        const TorqueBounds<double> b = motor_bounds(plant.link(i), row.qd(i));
        const signed char side = row.u_cmd(i) >= b.upper ? 1 : (row.u_cmd(i) <= b.lower ? -1 : 0);
        out.bound_trace.push_back(side);
      }
    }
  }
  out.ok = r.ok();
  out.status = to_string(r.status);
  if (r.status == SimStatus::controller_error) out.controller_status = to_string(r.controller_status);
  out.fail_time_s = r.fail_time_s;
  out.fail_quantity = r.fail_quantity;
  out.samples = r.samples;
  out.wall_time_s = std::chrono::duration<double>(stop - start).count();
  copy_metrics(r.metrics, out);
  return out;
}

/// The runs of each controller type (one translation unit each, every joint count).
ScenarioResult run_pd(const Scenario& sc, const std::string& csv_path);
ScenarioResult run_ctc(const Scenario& sc, const std::string& csv_path);
ScenarioResult run_smc(const Scenario& sc, const std::string& csv_path);
ScenarioResult run_bl_smc(const Scenario& sc, const std::string& csv_path);
ScenarioResult run_ismc(const Scenario& sc, const std::string& csv_path);

}  // namespace ismc::scenario_detail
