#pragma once
/// @file
/// A scenario (docs/scenario-format.md): one closed-loop run described as a plant (model, true payload,
/// friction, eq. (4.1) limits), a controller (a law of the registry, control/registry.hpp, its per-joint
/// parameters and its own model of the arm: the plant's model before plant.perturb, with its nominal payload),
/// a reference trajectory (built and checked when the scenario was made),
/// the sensor chain of Section 5.2, the simulation options and the output settings. Plain data: io/scenario.hpp
/// reads one from a file, run/run.hpp runs it.

#include <array>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "ismc/control/registry.hpp"
#include "ismc/model/description.hpp"
#include "ismc/sim/options.hpp"
#include "ismc/trajectory/joint_table.hpp"

namespace ismc {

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
  drive::SpeedMode velocity = drive::SpeedMode::measured;  ///< sensors.velocity
  int levant_order = 1;                                   ///< sensors.levant.order
  /// sensors.levant.discretization (default explicit; implicit is of order 1 only)
  drive::LevantDiscretization levant_discretization = drive::LevantDiscretization::explicit_euler;
  Eigen::VectorXd levant_L;       ///< per joint, rad/s^2 (order 1) or rad/s^3 (order 2): given or the default rule's
  bool levant_L_given = false;    ///< sensors.levant.L was given (else the default rule, docs/scenario-format.md)
  /// lambda_0, lambda_1, lambda_2 (the file lists them from the highest: sensors.levant.lambda)
  std::array<double, 3> levant_lambda = {drive::kLevantLambda[0], drive::kLevantLambda[1], drive::kLevantLambda[2]};
  Eigen::VectorXd accel_max;      ///< per joint (rad/s^2): the acceleration bound of the default rules
  bool accel_max_given = false;   ///< sensors.accel_max was given (else from the reference)
  Eigen::VectorXd alpha, beta;    ///< alpha-beta gains per joint: given or Kalata's from accel_max and the quantum
  bool alpha_beta_given = false;  ///< sensors.alpha_beta.alpha and beta were given
  double lowpass_hz = 0.0;
  int delay_samples = 0;  ///< 0 or 1
};

struct ScenarioDisturbance {
  Eigen::VectorXd constant, amplitude, frequency_hz;  ///< per joint (N m, N m, Hz)
};

/// plant.perturb (docs/scenario-format.md): how the simulated plant differs from the controller's model, link by
/// link. An empty vector leaves that property as the model has it; all empty is no perturbation.
struct PlantPerturbation {
  Eigen::VectorXd mass_scale;      ///< per link, > 0: the mass and the inertia about the centre of mass times this
  Eigen::VectorXd com_scale;       ///< per link, finite: the centre of mass (in link frame i) times this
  /// per joint, s, > 0: the armature becomes tau_m u_s / w_nl (the motor's mechanical time constant times its
  /// eq. (4.1) back-EMF damping, docs/models.md); every joint needs a motor
  Eigen::VectorXd armature_tau_m;

  bool any() const noexcept { return mass_scale.size() != 0 || com_scale.size() != 0 || armature_tau_m.size() != 0; }
};

/// The plant's links: model's with p applied (kinematics, motors, friction and payload as in model). p must fit
/// the model (check_perturbation); throws std::invalid_argument naming the property and the joint otherwise.
RobotDescription perturbed(const RobotDescription& model, const PlantPerturbation& p);

/// What is wrong with p for model ("" if nothing): a length other than the model's joint count, a value out of
/// its range, armature_tau_m on a joint without a motor, or a perturbed link that fails check_link().
std::string check_perturbation(const RobotDescription& model, const PlantPerturbation& p);

struct Scenario {
  std::string source;       ///< the file (or the name given to parse_scenario)
  std::string name;         ///< name, default the file's stem
  std::string description;  ///< free text, may be empty

  // plant
  std::string model;           ///< plant.model as given (built-in name, file, or "<embedded>")
  RobotDescription robot;      ///< the plant's model, carrying the true payload and plant.perturb
  PlantPerturbation perturb;   ///< plant.perturb as given (applied to robot, not to nominal_robot)
  bool friction = true;        ///< viscous and Coulomb friction of the model's joints
  bool actuator_limits = true; ///< clip the command to eq. (4.1)
  PlantEngine engine = PlantEngine::ismc;  ///< plant.engine: who integrates the plant (sim/options.hpp)

  // controller
  ControllerType controller = ControllerType::ismc;
  std::vector<ControllerSetting> controller_params;  ///< only those given; the rest keep their defaults
  /// The controller's model of the arm: the plant's model without plant.perturb, carrying the nominal payload
  /// (controller.nominal_payload). Everything that builds a law's model (run_scenario, the DLCC search, the
  /// processor-in-the-loop twin) builds it from this.
  RobotDescription nominal_robot;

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

  /// Where each dotted key that was read is given ("file:line", "--set key=value"), or for an absent key the
  /// line of the nearest section that is: for refusals after loading (the processor-in-the-loop checks).
  std::map<std::string, std::string> key_where;
  /// key_where of a dotted key, else the file.
  std::string where(const std::string& key) const {
    const auto it = key_where.find(key);
    return it != key_where.end() ? it->second : source;
  }

  int dof() const noexcept { return robot.dof(); }
  /// The payload the controller's model assumes.
  const Payload<double>& nominal_payload() const noexcept { return nominal_robot.payload; }
  /// Sets plant.perturb: robot becomes nominal_robot's links with p applied, keeping the plant's payload.
  /// Throws std::invalid_argument (check_perturbation's text) if p does not fit.
  void set_perturbation(const PlantPerturbation& p);
  /// Number of samples a complete run has: ceil(duration / period) + 1.
  long expected_samples() const noexcept;
};

}  // namespace ismc
