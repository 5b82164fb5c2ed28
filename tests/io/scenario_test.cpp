// Scenario files (docs/scenario-format.md): each validation rule refuses before anything runs, naming the
// file, line and field (or the --set option); overrides replace values; the shipped examples hold the
// paper's numbers and their references start where the paper says.
#include "ismc/io/scenario.hpp"
#include "ismc/io/urdf_model.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "ismc/core/errors.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/model/data.hpp"
#include "ismc/trajectory/paper_6r.hpp"

namespace ismc {
namespace {

// A valid two-link scenario; the line numbers in the tests below refer to this layout.
const std::string kValid =
    "name: t\n"                       // 1
    "plant:\n"                        // 2
    "  model: two_link\n"             // 3
    "  payload: {mass: 0.6}\n"        // 4
    "controller:\n"                   // 5
    "  type: smc\n"                   // 6
    "  k: 10\n"                       // 7
    "  lambda: [2, 2]\n"              // 8
    "  nominal_payload: {mass: 0.5}\n"  // 9
    "trajectory:\n"                   // 10
    "  type: line\n"                  // 11
    "  from: [1.5, 0, 0]\n"           // 12
    "  to: [1.0, 0.5, 0]\n"           // 13
    "  duration: 1\n"                 // 14
    "sim:\n"                          // 15
    "  period: 0.001\n"               // 16
    "  substep: 0.0005\n"             // 17
    "  duration: 1.2\n";              // 18

/// kValid with `from` (which must occur exactly once) replaced by `to`.
std::string with(const std::string& from, const std::string& to, const std::string& text = kValid) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

Scenario parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  return parse_scenario(text, "s.yaml", ".", sets);
}

/// The message of the InputError that parsing raises (empty, and a test failure, if none).
std::string refusal(const std::string& text, const std::vector<std::string>& sets = {},
                    ErrorKind kind = ErrorKind::bad_file) {
  try {
    parse(text, sets);
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "not refused";
  return {};
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

TEST(Scenario, ValidFileReadsEveryValue) {
  const Scenario s = parse(kValid);
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.dof(), 2);
  EXPECT_DOUBLE_EQ(s.robot.payload.mass, 0.6);
  EXPECT_DOUBLE_EQ(s.nominal_payload().mass, 0.5);
  EXPECT_EQ(s.controller, ControllerType::smc);
  ASSERT_EQ(s.controller_params.size(), 2u);
  EXPECT_EQ(s.controller_params[0].name, "lambda");  // descriptor-table order
  EXPECT_EQ(s.controller_params[0].values, (std::vector<double>{2, 2}));
  EXPECT_EQ(s.controller_params[1].name, "k");
  EXPECT_EQ(s.controller_params[1].values, (std::vector<double>{10, 10}));  // a scalar is every joint's
  EXPECT_DOUBLE_EQ(s.period_s, 0.001);
  EXPECT_DOUBLE_EQ(s.substep_s, 0.0005);
  EXPECT_DOUBLE_EQ(s.duration_s, 1.2);
  EXPECT_EQ(s.expected_samples(), 1201);
  // The reference covers the run and starts on the line's first point; the plant starts on the reference.
  const auto& table = std::get<JointTable<double, 2>>(s.reference.table);
  EXPECT_EQ(table.size(), 1201u);
  EXPECT_NEAR((table.row(0).p_reference - Vec3<double>(1.5, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((table.row(1200).p_reference - Vec3<double>(1.0, 0.5, 0)).norm(), 0.0, 1e-6);
  EXPECT_TRUE(s.initial_q.isApprox(s.reference.q_start));
  EXPECT_TRUE(s.initial_qd.isZero());  // the line starts at rest
}

TEST(Scenario, AUrdfPlantModelReadsTheChainAndMotorsPlantUrdfNames) {
  // The shipped two-link scenario's reference, on a URDF written for the built-in two-link arm.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "scenario_urdf";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "arm.urdf") << model_to_urdf(*builtin_model("two_link"));
  const Scenario sc = parse_scenario(with("  model: two_link\n", "  model: arm.urdf\n  urdf: {tip: tool}\n"), "s.yaml",
                                     dir.string());
  EXPECT_EQ(sc.robot.dof(), 2);
  EXPECT_EQ(sc.model, "arm.urdf");
  EXPECT_NEAR(sc.robot.links[1].mass, 2.5, 1e-15);
  // plant.urdf belongs to a URDF model only.
  EXPECT_HAS(refusal(with("  model: two_link\n", "  model: two_link\n  urdf: {tip: link2}\n")),
             "s.yaml:4: plant.urdf: expected no plant.urdf: it applies to a URDF model (a .urdf file)");
  // A chain the file does not have is refused with the file's name.
  try {
    parse_scenario(with("  model: two_link\n", "  model: arm.urdf\n  urdf: {tip: hand}\n"), "s.yaml", dir.string());
    ADD_FAILURE() << "a missing tip accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "arm.urdf:3: the chain's tip: no link named 'hand'");
  }
}

// The rows of docs/reliability.md the scenario reader answers: an override whose value is empty is a usage
// error, one that yaml-cpp 0.7 would loop on is refused as its text, and bytes that are not UTF-8 are refused
// at their line before anything runs.
TEST(Scenario, RefusesAnEmptyOverrideAndACommaAndBytesThatAreNotUtf8) {
  EXPECT_HAS(refusal(kValid, {"sim.period="}, ErrorKind::usage),
             "--set sim.period=: expected a value after '=' (null or ~ for an empty one), found none");
  EXPECT_HAS(refusal(kValid, {"sim.period=  "}, ErrorKind::usage), "expected a value after '='");
  EXPECT_HAS(refusal(kValid, {"sim.period=,"}),
             "--set sim.period=,:1: document: expected valid YAML or JSON, found ',' where a document or a value was "
             "expected at column 1");
  EXPECT_HAS(refusal(kValid, {"sim.period=[1] ,"}), "found ','");
  EXPECT_HAS(refusal(kValid, {"sim.period=\xff"}), "--set sim.period=\xff:1: document: expected UTF-8 text");
  EXPECT_HAS(refusal(with("sim:\n", "description: caf\xe9\nsim:\n")),
             "s.yaml:15: document: expected UTF-8 text, found the byte 0xe9 at column 17");
}

TEST(Scenario, RefusesAnUnknownKey) {
  const std::string m = refusal(with("  payload: {mass: 0.6}\n", "  payload: {mass: 0.6}\n  mass: 3\n"));
  EXPECT_HAS(m, "s.yaml:5: plant.mass: expected one of the keys model, urdf, engine, payload, friction, actuator_limits, "
                "perturb, found the unknown key 'mass'");
  const std::string top = refusal(kValid + "extra: 1\n");
  EXPECT_HAS(top, "s.yaml:19: extra: expected one of the keys name, description, plant, controller");
  // A key of another controller's table is unknown to this one.
  EXPECT_HAS(refusal(with("  k: 10\n", "  eps: 0.5\n")), "s.yaml:7: controller.eps: expected one of the keys type, "
                                                           "nominal_payload, lambda, k, f_b, eta, beta, discretization, found the "
                                                           "unknown key 'eps'");
}

TEST(Scenario, RefusesParametersThatViolateAConditionBetweenThem) {
  // Super-twisting with delta given: k2 must exceed Moreno and Osorio's 3 delta + 2 delta^2 / k1^2 (= 3.5 for
  // k1 = 2, delta = 1), on the joint where it fails, at k2's line.
  const std::string sta =
      with("  type: smc\n  k: 10\n", "  type: super_twisting\n  k1: 2\n  k2: [5, 3.4]\n  delta: 1\n");
  EXPECT_HAS(refusal(sta), "s.yaml:8: controller.k2: expected k2 of joint 2: a number in (3.5, 1000000] rad/s^3, "
                           "found 3.4");
  (void)parse(with("3.4]", "3.6]", sta));
  // Adaptive SMC: k0 in [mu, k_max]; k_max taken from the defaults, refused at k0's line.
  EXPECT_HAS(refusal(with("  type: smc\n  k: 10\n", "  type: adaptive_smc\n  k0: 20\n")),
             "s.yaml:7: controller.k0: expected k0 of joint 1: a number in [0.5, 10] rad/s^2, found 20");
}

TEST(Scenario, RefusesAPerJointVectorOfTheWrongLength) {
  EXPECT_HAS(refusal(with("lambda: [2, 2]", "lambda: [2, 2, 2]")),
             "s.yaml:8: controller.lambda: expected a list of 2 numbers, found a list of 3 elements");
  EXPECT_HAS(refusal(with("  duration: 1.2\n", "  duration: 1.2\n  disturbance: {constant: [1]}\n")),
             "s.yaml:19: sim.disturbance.constant: expected a list of 2 numbers, found a list of 1 element");
}

TEST(Scenario, RefusesAParameterOutsideItsRange) {
  EXPECT_HAS(refusal(with("lambda: [2, 2]", "lambda: [2, 0]")),
             "s.yaml:8: controller.lambda[1]: expected a number in (0, 10000] 1/s, found 0");
  EXPECT_HAS(refusal(with("  k: 10\n", "  k: -1\n")), "s.yaml:7: controller.k: expected a number in [0, 1000000] "
                                                      "rad/s^2, found -1");
}

TEST(Scenario, RefusesANegativePeriod) {
  EXPECT_HAS(refusal(with("period: 0.001", "period: -0.001")), "s.yaml:16: sim.period: expected a number > 0 s, "
                                                                "found -0.001");
}

TEST(Scenario, RefusesASubstepLongerThanThePeriod) {
  EXPECT_HAS(refusal(with("substep: 0.0005", "substep: 0.002")),
             "s.yaml:17: sim.substep: expected a step no longer than sim.period = 0.001 s, found 0.002");
}

TEST(Scenario, RefusesAnUnreachablePath) {
  // The two-link arm reaches 2 m: a line out to 2.5 m leaves the workspace on the way.
  const std::string out = refusal(with("to: [1.0, 0.5, 0]", "to: [2.5, 0, 0]"));
  EXPECT_HAS(out, "s.yaml:10: trajectory: expected a path the arm can follow inside its workspace, found the "
                  "differential-IK reference");
  // A first point out of reach.
  EXPECT_HAS(refusal(with("from: [1.5, 0, 0]", "from: [2.5, 0, 0]")), "s.yaml:10: trajectory: expected a path the "
                                                                      "arm can follow inside its workspace, found its "
                                                                      "first point (2.5, 0, 0) m out of reach");
  // A point-to-point target out of reach of the 6R arm, and a joint target beyond a joint limit (q2 <= 45 deg).
  const std::string six = "plant: {model: iust6r}\ncontroller: {type: ismc}\ntrajectory:\n";
  EXPECT_HAS(refusal(six + "  type: ptp\n  to: [2, 0, 0.5]\n"),
             "s.yaml:5: trajectory.to: expected a point the arm can reach (the end of the motion), found (2, 0, 0.5) "
             "m out of reach");
  EXPECT_HAS(refusal(six + "  type: joint_quintic\n  q_start: 0\n  q_end: [0, 1.0, 0, 0, 0, 0]\n  duration: 1\n"),
             "s.yaml:6: trajectory.q_end[1]: expected an angle inside joint 2's limits [-2.61799, 0.785398] rad, found 1");
  // A plant start outside the joint limits.
  EXPECT_HAS(refusal(six + "  type: ptp\n  initial_q: [0, 0, 3, 0, 0, 0]\n"),
             "s.yaml:5: trajectory.initial_q[2]: expected an angle inside joint 3's limits");
}

TEST(Scenario, RefusesABadControllerType) {
  EXPECT_HAS(refusal(with("type: smc", "type: lqr")),
             "s.yaml:6: controller.type: expected one of smc, bl_smc, ismc, ctc, pd, super_twisting, adaptive_smc, "
             "found 'lqr'");
  EXPECT_HAS(refusal(with("type: line", "type: spline")), "s.yaml:11: trajectory.type: expected one of joint_quintic, "
                                                          "ptp, cartesian_polynomial, line, circle, found 'spline'");
}

TEST(Scenario, RefusesAnUnknownSetKey) {
  EXPECT_HAS(refusal(kValid, {"plant.mas=1"}), "--set plant.mas=1: plant.mas: expected one of the keys model, urdf, engine, "
                                               "payload, friction, actuator_limits, perturb (of plant), found the unknown "
                                               "key 'mas'");
  EXPECT_HAS(refusal(kValid, {"simm.period=1"}), "--set simm.period=1: simm.period: expected one of the keys name, "
                                                 "description, plant, controller, trajectory, sensors, sim, output (of "
                                                 "the top level), found the unknown key 'simm'");
  // A key below a value that takes none.
  EXPECT_HAS(refusal(kValid, {"controller.k.x=1"}), "--set controller.k.x=1: controller.k.x: expected a key of the "
                                                    "scenario, but controller.k takes no keys below it");
  // A bad value names the option instead of the file.
  EXPECT_HAS(refusal(kValid, {"sim.period=-1"}), "--set sim.period=-1: sim.period: expected a number > 0 s, found -1");
  EXPECT_HAS(refusal(kValid, {"controller.lambda=[2,2,2]"}),
             "--set controller.lambda=[2,2,2]: controller.lambda: expected a list of 2 numbers, found a list of 3");
  // No '=' at all is a usage error.
  EXPECT_HAS(refusal(kValid, {"plant.payload.mass"}, ErrorKind::usage), "--set plant.payload.mass: expected key=value");
}

TEST(Scenario, TheDiscretizationIsNamedPerLawOrPerJoint) {
  const Scenario s = parse(kValid, {"controller.discretization=implicit"});
  ASSERT_EQ(s.controller_params.back().name, "discretization");
  EXPECT_EQ(s.controller_params.back().values, (std::vector<double>{1, 1}));
  const Scenario t = parse(kValid, {"controller.discretization=[explicit, implicit]"});
  EXPECT_EQ(t.controller_params.back().values, (std::vector<double>{0, 1}));
  EXPECT_HAS(refusal(kValid, {"controller.discretization=trapezoidal"}),
             "controller.discretization: expected explicit or implicit, found 'trapezoidal'");
  EXPECT_HAS(refusal(kValid, {"controller.discretization=1"}), "controller.discretization: expected explicit or implicit");
}

TEST(Scenario, SetOverridesReplaceValuesBeforeValidation) {
  const Scenario s = parse(kValid, {"plant.payload.mass=0.5", "controller.lambda=[3,4]", "sensors.quantize=true",
                                    "sim.integrator=dopri5", "output.dir=/tmp/x"});
  EXPECT_DOUBLE_EQ(s.robot.payload.mass, 0.5);
  EXPECT_EQ(s.controller_params[0].values, (std::vector<double>{3, 4}));
  EXPECT_TRUE(s.sensors.quantize);  // a section absent from the file
  EXPECT_EQ(s.integrator, Integrator::dopri5);
  EXPECT_EQ(s.output_dir, "/tmp/x");
  // The last of two overrides of one key wins; a mapping replaces the whole mapping.
  EXPECT_DOUBLE_EQ(parse(kValid, {"sim.period=0.002", "sim.period=0.0005"}).period_s, 0.0005);
  const Scenario t = parse(kValid, {"sim={period: 0.002, duration: 0.5}"});
  EXPECT_DOUBLE_EQ(t.period_s, 0.002);
  EXPECT_DOUBLE_EQ(t.substep_s, 0.002);  // the file's substep went with the file's sim mapping
  EXPECT_EQ(t.expected_samples(), 251);
}

TEST(Scenario, SpeedEstimatorsAreReadWithTheirParameters) {
  const Scenario s = parse(kValid + "sensors:\n  quantize: true\n  velocity: levant\n"
                                    "  levant: {order: 2, L: [300, 400], lambda: [3, 2, 1.2]}\n");
  EXPECT_EQ(s.sensors.velocity, drive::SpeedMode::levant);
  EXPECT_EQ(s.sensors.levant_order, 2);
  EXPECT_TRUE(s.sensors.levant_L_given);
  EXPECT_EQ(s.sensors.levant_L(0), 300.0);
  EXPECT_EQ(s.sensors.levant_L(1), 400.0);
  // Listed from the highest as Levant writes them, stored as lambda_0, lambda_1, lambda_2.
  EXPECT_EQ(s.sensors.levant_lambda, (std::array<double, 3>{1.2, 2, 3}));
  const Scenario ab = parse(kValid, {"sensors={velocity: alpha_beta, alpha_beta: {alpha: [0.5, 0.6], beta: 0.1}}"});
  EXPECT_EQ(ab.sensors.velocity, drive::SpeedMode::alpha_beta);
  EXPECT_EQ(ab.sensors.alpha(1), 0.6);
  EXPECT_EQ(ab.sensors.beta(0), 0.1);
  // The form of the command line: a whole sensors mapping.
  const Scenario cl = parse(kValid, {"sensors={quantize: true, velocity: levant}"});
  EXPECT_TRUE(cl.sensors.quantize);
  EXPECT_EQ(cl.sensors.velocity, drive::SpeedMode::levant);
  // true and difference are as before.
  EXPECT_EQ(parse(kValid, {"sensors.velocity=difference"}).sensors.velocity, drive::SpeedMode::difference);
  EXPECT_EQ(parse(kValid, {"sensors.velocity=true"}).sensors.velocity, drive::SpeedMode::measured);
  // Levant's discretisation: explicit by default; implicit on request (order 1).
  EXPECT_EQ(cl.sensors.levant_discretization, drive::LevantDiscretization::explicit_euler);
  EXPECT_EQ(parse(kValid, {"sensors={velocity: levant, levant: {discretization: implicit}}"}).sensors.levant_discretization,
            drive::LevantDiscretization::implicit_euler);
  EXPECT_EQ(parse(kValid, {"sensors={velocity: levant, levant: {discretization: explicit}}"}).sensors.levant_discretization,
            drive::LevantDiscretization::explicit_euler);
}

TEST(Scenario, SpeedEstimatorDefaultsFollowTheirRules) {
  // a_max = max(2 max_k |qdd_d|, 1 rad/s^2) per joint; Levant's L = max(a_max, the drive's bound) (order 1),
  // the two-link model has no motor data, so the drive's bound is the converter's eps / T^2 (eps the half
  // quantum); Kalata's gains for Lambda = a_max T^2 / (quantum / sqrt(12)).
  const Scenario s = parse(kValid, {"sensors={velocity: levant}"});
  const auto& table = std::get<JointTable<double, 2>>(s.reference.table);
  for (int i = 0; i < 2; ++i) {
    double a = 0;
    for (std::size_t k = 0; k < table.size(); ++k) a = std::max(a, std::abs(table.sample(k).qdd(i)));
    const double quantum = 2 * 3.14159265358979323846 / 4095;
    const double a_max = std::max(2.0 * a, 1.0);
    EXPECT_DOUBLE_EQ(s.sensors.accel_max(i), a_max) << i;
    EXPECT_DOUBLE_EQ(s.sensors.levant_L(i), std::max(a_max, 0.5 * quantum / 1e-6)) << i;
    const double lam = a_max * 1e-6 / (quantum / std::sqrt(12.0));
    const double r = (4 + lam - std::sqrt(8 * lam + lam * lam)) / 4;
    EXPECT_NEAR(s.sensors.alpha(i), 1 - r * r, 1e-12) << i;
    EXPECT_NEAR(s.sensors.beta(i), 2 * (1 - r) * (1 - r), 1e-12) << i;
  }
  // A given acceleration bound replaces the reference's and the drive's.
  EXPECT_EQ(parse(kValid, {"sensors={velocity: levant, accel_max: [5, 7]}"}).sensors.levant_L(1), 7.0);
  const Scenario g = parse(kValid, {"sensors={velocity: alpha_beta, accel_max: [5, 7]}"});
  EXPECT_EQ(g.sensors.accel_max(1), 7.0);
  const double lam = 7.0 * 1e-6 / ((2 * 3.14159265358979323846 / 4095) / std::sqrt(12.0));
  EXPECT_NEAR(g.sensors.beta(1) * g.sensors.beta(1) / (1 - g.sensors.alpha(1)), lam * lam, 1e-9 * lam * lam);
}

TEST(Scenario, RefusesBadSpeedEstimatorSettings) {
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: kalman}"}),
             "sensors.velocity: expected true (the true joint speed), difference (angle difference over the period), "
             "levant (Levant's robust exact differentiator of the angles) or alpha_beta");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, levant: {order: 2, discretization: implicit}}"}),
             "sensors.levant.discretization: expected explicit (the implicit discretisation is of order 1 only), "
             "found implicit with order 2");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, levant: {discretization: euler}}"}),
             "sensors.levant.discretization: expected explicit (Livne and Levant's) or implicit");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, levant: {order: 3}}"}),
             "sensors.levant.order: expected 1 (speed) or 2 (speed and acceleration), found 3");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, levant: {L: [1, 0]}}"}),
             "sensors.levant.L[1]: expected a Lipschitz constant > 0 rad/s^2 (a bound on |q''|), found 0");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, levant: {order: 2, lambda: [2, 1.5]}}"}),
             "sensors.levant.lambda: expected a list of 3 numbers [lambda_2, lambda_1, lambda_0] (Levant's: [2, 1.5, "
             "1.1]), found a list of 2 elements");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: difference, levant: {order: 2}}"}),
             "sensors.levant: expected sensors.levant settings only with velocity: levant, found velocity: difference");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: alpha_beta, alpha_beta: {alpha: 0.5}}"}),
             "sensors.alpha_beta.beta: expected alpha and beta together");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: alpha_beta, alpha_beta: {alpha: 0.5, beta: [0.1, 3]}}"}),
             "sensors.alpha_beta.beta: expected a beta below 4 - 2 alpha = 3 for joint 2 (the filter's stability "
             "triangle), found 3");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: alpha_beta, alpha_beta: {alpha: 2, beta: 0.1}}"}),
             "sensors.alpha_beta.alpha: expected a number in (0, 2), found 2");
  EXPECT_HAS(refusal(kValid, {"sensors={velocity: levant, accel_max: -1}"}),
             "sensors.accel_max: expected an acceleration bound > 0 rad/s^2, found -1");
}

TEST(Scenario, ModelFilesAreFoundBesideTheScenario) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ismc_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "models");
  {
    std::ofstream m(dir / "models" / "arm.yaml");
    m << "links:\n"
         "  - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0], inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]],\n"
         "     motor: {stall_torque: 20, no_load_speed: 2}}\n"
         "  - {a: 1, d: 0, alpha: 0, mass: 2, com: [-0.5, 0, 0], inertia: [[0, 0, 0], [0, 0.166, 0], [0, 0, 0.166]]}\n";
    std::ofstream s(dir / "s.yaml");
    s << with("model: two_link", "model: models/arm.yaml");
  }
  const Scenario s = load_scenario((dir / "s.yaml").string());
  EXPECT_DOUBLE_EQ(s.robot.links[0].stall_torque, 20.0);
  EXPECT_EQ(s.model, "models/arm.yaml");
  try {
    load_scenario((dir / "s.yaml").string(), {"plant.model=nothing.yaml"});
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "plant.model: expected a built-in model (two_link, iust6r, puma560) or a model file");
  }
  std::filesystem::remove_all(dir);
}

std::string example(const char* name);

// ---- plant.perturb ----------------------------------------------------------------------------------------

/// The planar two-link arm's mass matrix in closed form (horizontal plane, Table 2's layout): links of length
/// l = 1 m, centres lc_i from joint i, moments I_i about the centre, a point payload mp at the tip.
Eigen::Matrix2d two_link_mass_matrix(const std::array<double, 2>& m, const std::array<double, 2>& lc,
                                     const std::array<double, 2>& I, double mp, double q2) {
  const double l1 = 1.0, l2 = 1.0, c = std::cos(q2);
  Eigen::Matrix2d M;
  M(1, 1) = m[1] * lc[1] * lc[1] + I[1] + mp * l2 * l2;
  M(0, 1) = m[1] * (lc[1] * lc[1] + l1 * lc[1] * c) + I[1] + mp * (l2 * l2 + l1 * l2 * c);
  M(0, 0) = m[0] * lc[0] * lc[0] + I[0] + m[1] * (l1 * l1 + lc[1] * lc[1] + 2 * l1 * lc[1] * c) + I[1] +
            mp * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c);
  M(1, 0) = M(0, 1);
  return M;
}

Eigen::Matrix2d mass_matrix_of(const RobotDescription& robot, const VecN<double, 2>& q) {
  const Model<double, 2> model(robot.params<2>());
  Data<double, 2> data(model);
  return mass_matrix(model, data, q);
}

TEST(ScenarioPerturbation, ThePlantsMassMatrixChangesAsTheClosedFormSaysAndTheControllersDoesNot) {
  // Table 2: m = 2 kg, I = 0.166 kg m^2, lc = 0.5 m, i.e. the centre 0.5 m before the far end of each link (its
  // offset in link frame i, which com_scale scales: lc = l - 0.5 com_scale).
  const Scenario s = parse(with("  payload: {mass: 0.6}\n",
                                "  payload: {mass: 0.6}\n  perturb: {mass_scale: [1.1, 0.8], com_scale: [1.2, 0.6]}\n"));
  const VecN<double, 2> q(0.3, 0.7);
  const Eigen::Matrix2d plant = two_link_mass_matrix({2.2, 1.6}, {1.0 - 0.6, 1.0 - 0.3}, {0.166 * 1.1, 0.166 * 0.8},
                                                     0.6, q(1));
  const Eigen::Matrix2d nominal = two_link_mass_matrix({2.0, 2.0}, {0.5, 0.5}, {0.166, 0.166}, 0.5, q(1));
  EXPECT_LT((mass_matrix_of(s.robot, q) - plant).cwiseAbs().maxCoeff(), 1e-12) << mass_matrix_of(s.robot, q);
  EXPECT_LT((mass_matrix_of(s.nominal_robot, q) - nominal).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(s.robot.payload.mass, 0.6);
  EXPECT_DOUBLE_EQ(s.nominal_payload().mass, 0.5);
  EXPECT_EQ(s.perturb.mass_scale, Eigen::Vector2d(1.1, 0.8));
  EXPECT_EQ(s.perturb.com_scale, Eigen::Vector2d(1.2, 0.6));
  EXPECT_EQ(s.perturb.armature_tau_m.size(), 0);
}

TEST(ScenarioPerturbation, WithoutItThePlantIsTheControllersModel) {
  for (const Scenario& s : {parse(kValid), parse(kValid, {"plant.perturb={mass_scale: 1, com_scale: [1, 1]}"})}) {
    ASSERT_EQ(s.robot.links.size(), s.nominal_robot.links.size());
    for (std::size_t i = 0; i < s.robot.links.size(); ++i) {
      EXPECT_EQ(s.robot.links[i].mass, s.nominal_robot.links[i].mass);
      EXPECT_EQ(s.robot.links[i].com, s.nominal_robot.links[i].com);
      EXPECT_EQ(s.robot.links[i].inertia, s.nominal_robot.links[i].inertia);
      EXPECT_EQ(s.robot.links[i].armature, s.nominal_robot.links[i].armature);
    }
  }
  EXPECT_FALSE(parse(kValid).perturb.any());
}

TEST(ScenarioPerturbation, SetGivesAListOrOneValueForEveryLink) {
  const Scenario one = parse(kValid, {"plant.perturb.mass_scale=1.2"});
  const Scenario list = parse(kValid, {"plant.perturb.mass_scale=[1.1, 0.9]", "plant.perturb.com_scale=1.3"});
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_DOUBLE_EQ(one.robot.links[k].mass, 2.0 * 1.2);
    EXPECT_DOUBLE_EQ(one.robot.links[k].inertia(2, 2), 0.166 * 1.2);
    EXPECT_DOUBLE_EQ(list.robot.links[k].mass, 2.0 * (i == 0 ? 1.1 : 0.9));
    EXPECT_DOUBLE_EQ(list.robot.links[k].com.x(), -0.5 * 1.3);
    EXPECT_DOUBLE_EQ(list.nominal_robot.links[k].mass, 2.0);
    EXPECT_DOUBLE_EQ(list.nominal_robot.links[k].com.x(), -0.5);
  }
  // Scenario::set_perturbation does what the file does.
  Scenario by_code = parse(kValid);
  PlantPerturbation p;
  p.mass_scale = Eigen::Vector2d(1.1, 0.9);
  p.com_scale = Eigen::Vector2d::Constant(1.3);
  by_code.set_perturbation(p);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(by_code.robot.links[k].mass, list.robot.links[k].mass);
    EXPECT_EQ(by_code.robot.links[k].com, list.robot.links[k].com);
  }
  EXPECT_EQ(by_code.robot.payload.mass, 0.6);
  p.mass_scale(1) = -1.0;
  EXPECT_THROW(by_code.set_perturbation(p), std::invalid_argument);
}

TEST(ScenarioPerturbation, TheArmatureComesFromTheMotorsTimeConstant) {
  // Table 4's stall torques and no-load speeds: armature_i = tau_m u_s,i / w_nl,i, in the plant only.
  const double us[] = {114, 98, 382.2, 40.4, 40.4, 40.4}, wnl[] = {1.3, 1.04, 0.73, 0.9, 0.9, 0.9};
  const Scenario s = load_scenario(example("iust6r_ptp"), {"plant.perturb.armature_tau_m=0.012"});
  const Scenario per_joint =
      load_scenario(example("iust6r_ptp"), {"plant.perturb.armature_tau_m=[0.005, 0.02, 0.01, 0.01, 0.01, 0.01]"});
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(s.robot.links[i].armature, 0.012 * us[i] / wnl[i], 1e-12) << i;
    EXPECT_NEAR(s.nominal_robot.links[i].armature, 0.010 * us[i] / wnl[i], 1e-12) << i;  // docs/models.md's 10 ms
  }
  EXPECT_NEAR(per_joint.robot.links[0].armature, 0.005 * us[0] / wnl[0], 1e-12);
  EXPECT_NEAR(per_joint.robot.links[1].armature, 0.02 * us[1] / wnl[1], 1e-12);
  EXPECT_HAS(refusal(std::string("plant: {model: iust6r}\ncontroller: {type: ismc}\ntrajectory: {type: ptp}\n"),
                     {"plant.perturb.armature_tau_m=0"}),
             "plant.perturb.armature_tau_m: expected a motor time constant > 0 s, found 0");
}

TEST(ScenarioPerturbation, BadValuesAreRefusedNamingTheKey) {
  const auto perturb = [](const std::string& p) {
    return with("  payload: {mass: 0.6}\n", "  payload: {mass: 0.6}\n  perturb: " + p + "\n");
  };
  EXPECT_HAS(refusal(perturb("{mass_scale: 0}")), "s.yaml:5: plant.perturb.mass_scale: expected a mass factor > 0, found 0");
  EXPECT_HAS(refusal(perturb("{mass_scale: [1, -0.5]}")),
             "s.yaml:5: plant.perturb.mass_scale[1]: expected a mass factor > 0, found -0.5");
  EXPECT_HAS(refusal(perturb("{mass_scale: [1, 1, 1]}")),
             "s.yaml:5: plant.perturb.mass_scale: expected a list of 2 numbers, found a list of 3 elements");
  EXPECT_HAS(refusal(perturb("{com_scale: .inf}")),
             "s.yaml:5: plant.perturb.com_scale: expected a finite number, found .inf");
  EXPECT_HAS(refusal(perturb("{mass: 2}")),
             "s.yaml:5: plant.perturb.mass: expected one of the keys mass_scale, com_scale, armature_tau_m, found the "
             "unknown key 'mass'");
  // The two-link arm of Table 2 has no motors, so no armature from a time constant.
  EXPECT_HAS(refusal(perturb("{armature_tau_m: 0.01}")),
             "s.yaml:5: plant.perturb.armature_tau_m: expected a model whose every joint has a motor (u_s and w_nl of "
             "eq. (4.1)) to take its armature from, found joint 1 without a motor");
  EXPECT_HAS(refusal(kValid, {"plant.perturb.mass_scale=[1, nothing]"}),
             "--set plant.perturb.mass_scale=[1, nothing]");
  EXPECT_HAS(refusal(kValid, {"plant.perturb.masses=1"}),
             "plant.perturb.masses: expected one of the keys mass_scale, com_scale, armature_tau_m (of plant.perturb), "
             "found the unknown key 'masses'");
}

// ---- the shipped examples -----------------------------------------------------------------------------------

std::string example(const char* name) { return std::string(ISMC_SOURCE_DIR) + "/examples/" + name + ".yaml"; }


double param(const Scenario& s, const char* name, int joint) {
  for (const ControllerSetting& c : s.controller_params)
    if (c.name == name) return c.values[static_cast<std::size_t>(joint)];
  ADD_FAILURE() << name;
  return 0.0;
}

TEST(ScenarioExamples, TwoLinkExamplesHoldTheGainsOfSection61) {
  const Scenario smc = load_scenario(example("two_link_table3_smc"));
  const Scenario ismc = load_scenario(example("two_link_table3_ismc"));
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(param(smc, "k", j), 10.0);
    EXPECT_EQ(param(smc, "lambda", j), 2.0);
    EXPECT_EQ(param(ismc, "f_b", j), 250.0);
    EXPECT_EQ(param(ismc, "alpha", j), 50.0);
    EXPECT_EQ(param(ismc, "beta", j), 500.0);
    EXPECT_EQ(param(ismc, "gamma", j), 10.0);
    EXPECT_EQ(param(ismc, "eps", j), 0.5);
    EXPECT_EQ(param(ismc, "lambda", j), 2.0);
  }
  // Table 2's m_p = 0.5 kg known to the controller, 0.1 kg more in the plant (Section 6.1's disturbance).
  for (const Scenario* s : {&smc, &ismc}) {
    EXPECT_DOUBLE_EQ(s->nominal_payload().mass, 0.5);
    EXPECT_DOUBLE_EQ(s->robot.payload.mass, 0.6);
  }
  // Same plant, path and run for both: only the controller differs.
  const auto& a = std::get<JointTable<double, 2>>(smc.reference.table);
  const auto& b = std::get<JointTable<double, 2>>(ismc.reference.table);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.row(a.size() / 2).ref.q, b.row(b.size() / 2).ref.q);
  EXPECT_EQ(smc.duration_s, ismc.duration_s);
}

TEST(ScenarioExamples, PtpExampleRunsFromAToBWithTheGainsOfTable5) {
  const Scenario s = load_scenario(example("iust6r_ptp"));
  const double fb[6] = {10, 10, 10, 10, 50, 50};
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(param(s, "lambda", j), 10.0);
    EXPECT_EQ(param(s, "f_b", j), fb[j]);
    EXPECT_EQ(param(s, "alpha", j), 2.0);
    EXPECT_EQ(param(s, "beta", j), 10.0);
    EXPECT_EQ(param(s, "gamma", j), 0.01);
    EXPECT_EQ(param(s, "eps", j), 0.5);
  }
  // The tool goes from A to B of Section 6.2.1 (published points) in 6 s.
  const auto& table = std::get<JointTable<double, 6>>(s.reference.table);
  const Vec3<double> A(0.0533, 0.4585, 0.4033), B(0.5264, 0.07115, 0.5885);
  EXPECT_LT((table.row(0).p_reference - A).norm(), 1e-9);
  EXPECT_LT((table.sample_at(6.0).q - table.row(table.size() - 1).ref.q).norm(), 1e-12);  // at rest after 6 s
  const Model6d model(builtin_model("iust6r")->params<6>());
  Data<double, 6> data(model);
  EXPECT_LT((forward_kinematics(model, data, table.sample_at(6.0).q).p - B).norm(), 1e-9);
  // The same IK solutions as the paper helper's elbow-up plan.
  const paper::PtpPlan<double> plan = paper::ptp_joint_plan(model);
  ASSERT_EQ(plan.status, Status::ok);
  EXPECT_LT((table.row(0).ref.q - plan.ik_a.q).norm(), 1e-9);
  EXPECT_LT((table.sample_at(6.0).q - plan.ik_b.q).norm(), 1e-9);
}

TEST(ScenarioExamples, TrackExampleStartsAtThePrintedInitialState) {
  const Scenario s = load_scenario(example("iust6r_track"));
  const double fb[6] = {100, 100, 100, 100, 150, 150};
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(param(s, "lambda", j), 10.0);
    EXPECT_EQ(param(s, "f_b", j), fb[j]);
  }
  Eigen::VectorXd x0(6);
  x0 << -0.1, -0.44, 0.2, 0.65, -1.1, 0;  // x(0) of Section 6.2.2
  EXPECT_EQ(s.initial_q, x0);
  EXPECT_TRUE(s.initial_qd.isZero());
  // The reference starts on the printed path's first point, x_e(0) = (0.5, 0.1, 0.6) m, and follows it.
  const auto& table = std::get<JointTable<double, 6>>(s.reference.table);
  EXPECT_LT((table.row(0).p_reference - Vec3<double>(0.5, 0.1, 0.6)).norm(), 1e-9);
  EXPECT_LT((table.sample_at(3.0).q - table.row(3000).ref.q).norm(), 1e-12);
  EXPECT_LT(s.reference.max_position_error, 1e-3);
  const double t = 1.5;  // x_e, y_e, z_e of Section 6.2.2 at t = 1.5 s
  const Vec3<double> p(7.0 / 9315 * std::pow(t, 5) - 1.0 / 1242 * std::pow(t, 4) - 5.0 / 621 * std::pow(t, 3) + 0.5,
                       -14.0 / 9315 * std::pow(t, 5) + 1.0 / 621 * std::pow(t, 4) + 10.0 / 621 * std::pow(t, 3) + 0.1,
                       -7.0 / 9315 * std::pow(t, 5) + 1.0 / 1242 * std::pow(t, 4) + 5.0 / 621 * std::pow(t, 3) + 0.6);
  EXPECT_LT((table.row(1500).p_desired - p).norm(), 1e-12);
  EXPECT_LT((table.row(1500).p_reference - p).norm(), 1e-4);
}

}  // namespace
}  // namespace ismc
