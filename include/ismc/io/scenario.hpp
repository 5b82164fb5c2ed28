#pragma once
/// @file
/// Scenario files (YAML; format in docs/scenario-format.md): one closed-loop run of the sampled-data
/// simulator (sim/simulator.hpp) described as a plant (model, true payload, friction, eq. (4.1) limits), a
/// controller (one of the five laws of control/, its per-joint parameters and its nominal payload), a
/// reference trajectory, the sensor chain of Section 5.2, the simulation options and the output.
///
/// Loading validates everything before anything runs, including the reference trajectory itself: the joint
/// reference table is built while the file is read, so a path that is unreachable or leaves the workspace
/// (joint limits, differential-IK tracking bound) is refused like a wrong number, with
///     FILE:LINE: FIELD: expected WHAT, found WHAT-CAME
/// as InputError(ErrorKind::bad_file). Overrides "key=value" (the --set option of `ismc simulate`) replace a
/// value of the file before validation; an error in one names the option instead of the file.

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "ismc/model/description.hpp"
#include "ismc/sim/simulator.hpp"
#include "ismc/trajectory/joint_table.hpp"

namespace ismc {

/// The controller laws a scenario can name (controller.type).
enum class ControllerType {
  pd,      ///< PD with gravity compensation (control/pd_gravity.hpp)
  ctc,     ///< computed torque (control/computed_torque.hpp)
  smc,     ///< conventional SMC, eq. (2.22) in robot form (control/smc.hpp)
  bl_smc,  ///< boundary-layer SMC (control/boundary_layer_smc.hpp)
  ismc,    ///< the paper's ISMC, eq. (3.3)-(3.4) (control/ismc.hpp)
};

/// The scenario keyword ("pd", "ctc", "smc", "bl_smc", "ismc").
const char* to_string(ControllerType t) noexcept;

/// The joint reference of any supported joint count (1 to kMaxDof), built when the scenario is loaded.
using AnyJointTable = std::variant<std::monostate, JointTable<double, 1>, JointTable<double, 2>, JointTable<double, 3>,
                                   JointTable<double, 4>, JointTable<double, 5>, JointTable<double, 6>,
                                   JointTable<double, 7>>;

/// One controller parameter as given in the file: per-joint values (a scalar in the file is repeated).
struct ControllerSetting {
  std::string name;            ///< key of the controller's descriptor table (control/params.hpp)
  std::vector<double> values;  ///< one per joint, inside the descriptor's range
};

/// The reference trajectory, sampled at sim.period over [0, sim.duration].
struct ScenarioReference {
  std::string type;        ///< trajectory.type
  std::string method;      ///< how the joint reference was made, in words (for the summary)
  AnyJointTable table;     ///< JointTable<double, dof>
  Eigen::VectorXd q_start;             ///< q_d(0) (rad)
  double max_position_error = 0.0;     ///< max_k |p_d - FK(q_d)| (m), 0 for joint trajectories
  double min_singular_value = 0.0;     ///< min_k sigma_min(J_p) (m), Cartesian paths only (else 0)
  double start_ik_residual = 0.0;      ///< m, when the start came from inverse kinematics
};

struct ScenarioSensors {
  bool quantize = false;
  int adc_bits = 12;
  Eigen::VectorXd range_min, range_max;  ///< ADC range per joint (rad)
  bool velocity_from_difference = false;
  double lowpass_hz = 0.0;
  int delay_samples = 0;  ///< 0 or 1
};

struct ScenarioDisturbance {
  Eigen::VectorXd constant, amplitude, frequency_hz;  ///< per joint (N m, N m, Hz)
};

struct Scenario {
  std::string source;       ///< the file (or the name given to parse_scenario)
  std::string name;         ///< name, default the file's stem
  std::string description;  ///< free text, may be empty

  // plant
  std::string model;           ///< plant.model as given (built-in name, file, or "<embedded>")
  RobotDescription robot;      ///< the plant's model, carrying the true payload
  bool friction = true;        ///< viscous and Coulomb friction of the model's joints
  bool actuator_limits = true; ///< clip the command to eq. (4.1)

  // controller
  ControllerType controller = ControllerType::ismc;
  std::vector<ControllerSetting> controller_params;  ///< only those given; the rest keep their defaults
  Payload<double> nominal_payload{};                 ///< the payload the controller's model assumes

  // trajectory and initial state
  ScenarioReference reference;
  Eigen::VectorXd initial_q, initial_qd;  ///< the plant's state at t = 0 (rad, rad/s)

  ScenarioSensors sensors;

  // sim
  double period_s = 1e-3;
  double substep_s = 1e-3;
  double duration_s = 0.0;
  Integrator integrator = Integrator::rk4;
  double rtol = 1e-9, atol = 1e-10;
  double stiction_speed = 1e-2;
  ScenarioDisturbance disturbance;

  // output
  std::string output_dir;     ///< output.dir, empty if not given
  bool trajectory_csv = true; ///< output.trajectory_csv

  /// Not a file setting: when true, run_scenario() also records ScenarioResult::ee_error_trace and
  /// bound_trace (the per-sample criteria of the DLCC search, analysis/dlcc.hpp).
  bool record_criteria = false;

  int dof() const noexcept { return robot.dof(); }
  /// Number of samples a complete run has: ceil(duration / period) + 1.
  long expected_samples() const noexcept;
};

/// Reads, validates and prepares a scenario file. overrides are "key=value" texts (dotted key, YAML value).
/// Throws InputError(bad_file) on the first problem; InputError(usage) for an override without '='.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from text; source names it in messages, base_dir is where relative model files are looked for.
Scenario parse_scenario(const std::string& text, const std::string& source, const std::string& base_dir,
                        const std::vector<std::string>& overrides = {});

/// What a run gave, with run-time sized vectors (per joint, SI units); metrics as in analysis/metrics.hpp.
struct ScenarioResult {
  bool ok = false;
  std::string status;         ///< SimStatus as text ("ok", "non_finite_state", ...)
  std::string controller_status;  ///< the controller's Status when status == "controller_error"
  double fail_time_s = 0.0;
  std::string fail_quantity;  ///< e.g. "q3", "u1", "M(q)"
  long samples = 0;
  double wall_time_s = 0.0;   ///< simulation only (not the reference, not the file)
  Eigen::VectorXd max_abs_torque, max_abs_applied, max_abs_correction, chattering_index, max_joint_error,
      rms_joint_error, saturated_fraction;
  double max_ee_error = 0.0, rms_ee_error = 0.0, final_ee_error = 0.0;
  double energy_abs_power = 0.0, energy_torque_sq = 0.0;
  double duration_s = 0.0;  ///< time of the last sample (s)

  // Filled only when Scenario::record_criteria is set (one entry per sample k reached, t = k period):
  std::vector<double> ee_error_trace;     ///< |p(q) - p_des| (m)
  /// Row-major [sample][joint]: +1 if the command was at or above the eq. (4.1) upper bound at the plant's
  /// speed, -1 at or below the lower one, 0 inside (the test of Metrics::saturated_fraction).
  std::vector<signed char> bound_trace;
};

/// Runs the closed loop. With a non-empty csv_path the trace is written there (io/trajectory_csv.hpp:
/// through a temporary file and a rename; InputError(output) if that fails).
ScenarioResult run_scenario(const Scenario& scenario, const std::string& csv_path = {});

}  // namespace ismc
