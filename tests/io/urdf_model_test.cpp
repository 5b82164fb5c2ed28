// URDF models (io/urdf_model.hpp): the built-ins written as URDF and read back give the built-ins' M, c, g, tool
// pose and Jacobian; URDF trees with rotated axes, fixed joints and lumped links agree with KDL built from the
// same numbers by KDL's own composition; the shipped URDF arms agree with MuJoCo reading the same files; bad
// files are refused with file:line and exit code 3.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/io/urdf_model.hpp"
#include "ismc/kinematics/jacobian.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/model/dispatch.hpp"
#include "kdl_chain.hpp"
#include "kdl_urdf.hpp"
#include "program.hpp"

namespace ismc {
namespace {

using namespace kdl_urdf;
using test::Outcome;
using test::run_program;
using test::slurp;

using V3 = Vec3<double>;
using M3 = Mat3<double>;

using kdl::pose_matrix;
using kdl::scaled_error;

TEST(UrdfModel, EveryBuiltinWrittenAsUrdfReadsBackToTheSameDynamicsAndKinematics) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const std::string& name : builtin_model_names()) {
    const RobotDescription b = *builtin_model(name);
    const UrdfModel back = parse_urdf(model_to_urdf(b), name + ".urdf");
    RobotDescription r = back.robot;
    r.gravity = b.gravity;  // not part of URDF (docs/urdf.md)
    ASSERT_EQ(r.dof(), b.dof()) << name;
    with_dof(b.dof(), [&](auto dof) {
      constexpr int N = decltype(dof)::value;
      const Model<double, N> mb(b.params<N>()), mr(r.params<N>());
      Data<double, N> db(mb), dr(mr);
      for (int s = 0; s < 20; ++s) {
        VecN<double, N> q, qd;
        for (int i = 0; i < N; ++i) q(i) = u(rng), qd(i) = u(rng);
        EXPECT_LE(scaled_error(mass_matrix(mr, dr, q), mass_matrix(mb, db, q)), 1e-12) << name;
        EXPECT_LE(scaled_error(coriolis(mr, dr, q, qd), coriolis(mb, db, q, qd)), 1e-12) << name;
        EXPECT_LE(scaled_error(gravity(mr, dr, q), gravity(mb, db, q)), 1e-12) << name;
        EXPECT_LE(scaled_error(jacobian(mr, dr, q), jacobian(mb, db, q)), 1e-12) << name;
        EXPECT_LE(scaled_error(pose_matrix(dr.tool_pose), pose_matrix(db.tool_pose)), 1e-12) << name;
      }
    });
  }
}

// ---- general placements against KDL --------------------------------------------------------------------------

TEST(UrdfModel, RotatedAxesFixedJointsAndLumpedLinksAgreeWithKdl) {
  const auto body = [](const std::string& n, double m, V3 c, V3 rpy, double a, double b, double cc, double d, double e,
                       double f) {
    TLink l;
    l.name = n, l.m = m, l.c = c, l.rpy = rpy;
    const double I[6] = {a, b, cc, d, e, f};
    std::copy(I, I + 6, l.I);
    return l;
  };
  const std::vector<TLink> links = {
      body("base", 3.0, V3(0, 0, 0.05), V3::Zero(), 0.02, 0.02, 0.03, 0, 0, 0),
      body("l1", 2.0, V3(0.01, 0.02, 0.1), V3(0.1, 0.2, 0.3), 0.03, 0.025, 0.012, 0.001, -0.002, 0.0005),
      body("l2", 1.5, V3(0.2, -0.01, 0.03), V3(-0.4, 0.1, 0.7), 0.01, 0.04, 0.035, 0.002, 0.001, -0.001),
      body("bracket", 0.4, V3(0.02, 0.0, 0.01), V3(0.3, 0, 0), 0.001, 0.0012, 0.0009, 0, 0, 0),
      body("l3", 1.2, V3(0.1, 0.05, -0.02), V3(0, 0.5, 0), 0.008, 0.02, 0.018, -0.001, 0, 0.0008),
      body("l4", 0.8, V3(0, 0.03, 0.06), V3::Zero(), 0.004, 0.005, 0.003, 0, 0.0003, 0),
      body("sensor", 0.2, V3(0.01, 0.01, 0.01), V3::Zero(), 0.0002, 0.0003, 0.00025, 0, 0, 0),
      body("l5", 0.6, V3(0.02, 0, 0.03), V3(0.2, -0.3, 0.1), 0.002, 0.0025, 0.0015, 0, 0, 0.0001),
      body("finger", 0.05, V3(0, 0.02, 0.04), V3::Zero(), 2e-5, 2.2e-5, 1e-5, 0, 0, 0),
      TLink{"flange"},
      TLink{"tcp"},
  };
  std::vector<TJoint> joints;
  const auto joint = [&](std::string n, std::string t, std::string p, std::string c, V3 xyz, V3 rpy, V3 axis) {
    joints.push_back(TJoint{std::move(n), std::move(t), std::move(p), std::move(c), xyz, rpy, axis});
  };
  joint("j1", "revolute", "base", "l1", V3(0.1, -0.05, 0.3), V3(0.2, -0.1, 0.4), V3(0.3, -0.5, 0.81));
  joint("j2", "continuous", "l1", "l2", V3(0.0, 0.12, 0.2), V3(1.5707963267948966, 0, 0), V3(1, 0, 0));
  joint("bracket_mount", "fixed", "l2", "bracket", V3(0.3, 0, 0), V3(0, 0.3, -0.2), V3::UnitZ());
  joint("j3", "revolute", "bracket", "l3", V3(0.05, 0.02, 0), V3(0, 0, 0), V3(1, 0, 0));  // parallel to j2
  joint("j4", "revolute", "l3", "l4", V3(0.25, 0, 0), V3(0.3, 0.2, 0.1), V3(0, -1, 0));
  joint("sensor_mount", "fixed", "l4", "sensor", V3(0, 0.05, 0.02), V3(0.5, 0, 0), V3::UnitZ());
  joint("j5", "revolute", "l4", "l5", V3(0, 0, 0.12), V3(0, 0, 0), V3(0, 0, 1));  // intersects j4's axis
  joint("finger_joint", "prismatic", "l5", "finger", V3(0, 0, 0.05), V3::Zero(), V3(0, 1, 0));
  joint("flange_mount", "fixed", "l5", "flange", V3(0, 0, 0.08), V3(0, 0, 0.7), V3::UnitZ());
  joint("tcp_mount", "fixed", "flange", "tcp", V3(0.01, 0, 0.1), V3(0.1, 0, 0), V3::UnitZ());

  const UrdfModel u = parse_urdf(urdf_text(links, joints), "general.urdf");
  ASSERT_EQ(u.robot.dof(), 5);
  // Default chain: base to tcp (down the unique fixed joints after j5); the sensor, the finger (locked) and the
  // bracket lumped.
  std::string notes;
  for (const std::string& n : u.notes) notes += n + "\n";
  EXPECT_NE(notes.find("link 'sensor' (0.2 kg) lumped into the body of joint 'j4'"), std::string::npos) << notes;
  EXPECT_NE(notes.find("link 'finger' (0.05 kg) lumped into the body of joint 'j5'"), std::string::npos) << notes;
  EXPECT_NE(notes.find("link 'bracket' (0.4 kg) lumped into the body of joint 'j2'"), std::string::npos) << notes;
  EXPECT_NE(notes.find("joint 'finger_joint' (prismatic) is off the chain"), std::string::npos) << notes;

  KDL::Chain chain = kdl_chain_of(links, joints, "base", "tcp");
  ASSERT_EQ(chain.getNrOfJoints(), 5u);
  constexpr int N = 5;
  const Model<double, N> model(u.robot.params<N>());
  Data<double, N> data(model);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q(N), qd(N), out(N);
  KDL::JntSpaceInertiaMatrix M(N);
  KDL::Jacobian J(N);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uq(-3.0, 3.0), uqd(-2.0, 2.0);
  double worst = 0.0;
  for (int s = 0; s < 50; ++s) {
    VecN<double, N> x, xd;
    for (int i = 0; i < N; ++i) q(i) = x(i) = uq(rng), qd(i) = xd(i) = uqd(rng);
    ASSERT_GE(dyn.JntToMass(q, M), 0);
    worst = std::max(worst, scaled_error(mass_matrix(model, data, x), kdl::from_kdl<N>(M)));
    ASSERT_GE(dyn.JntToCoriolis(q, qd, out), 0);
    worst = std::max(worst, scaled_error(coriolis(model, data, x, xd), kdl::from_kdl<N>(out)));
    ASSERT_GE(dyn.JntToGravity(q, out), 0);
    worst = std::max(worst, scaled_error(gravity(model, data, x), kdl::from_kdl<N>(out)));
    KDL::Frame tool;
    ASSERT_GE(fk.JntToCart(q, tool), 0);
    worst = std::max(worst, scaled_error(pose_matrix(forward_kinematics(model, data, x)), pose_matrix(kdl::from_kdl(tool))));
    ASSERT_GE(jac.JntToJac(q, J), 0);
    worst = std::max(worst, scaled_error(jacobian(model, data, x), kdl::from_kdl<N>(J)));
  }
  EXPECT_LE(worst, 1e-10);
}

// ---- the shipped URDF arms against MuJoCo reading the same files -------------------------------------------

/// `ismc dynamics --model file --q .. --qd ..`, every value with 17 significant digits, as JSON.
nlohmann::json cli_dynamics(const std::string& file, const std::vector<double>& q, const std::vector<double>& qd,
                            const std::filesystem::path& dir) {
  std::string qs, qds;
  for (std::size_t i = 0; i < q.size(); ++i) {
    qs += fmt::format("{}{:.17g}", i ? "," : "", q[i]);
    qds += fmt::format("{}{:.17g}", i ? "," : "", qd[i]);
  }
  const Outcome o = run_program(ISMC_BINARY, {"dynamics", "--model", file, "--q", qs, "--qd", qds}, dir);
  EXPECT_EQ(o.code, 0) << o.err;
  return nlohmann::json::parse(o.out);
}

/// `ismc dynamics --model file` against MuJoCo's own URDF import of the file (static bodies kept, so that the
/// tip link is a body): M and c + g over the arm's joints (MuJoCo moves the fingers too; at finger position and
/// speed 0 the arm's rows are those of the locked hand), the tool pose and Jacobian of the tip body.
void expect_cli_matches_mujoco(const std::string& file, const std::string& tip, double tol) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("urdf_mj_" + tip);
  std::filesystem::create_directories(dir);
  std::string text = slurp(file);
  text.insert(text.find('>', text.find("<robot")) + 1,
              "\n<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
  const std::filesystem::path mj_file = dir / "for_mujoco.urdf";
  std::ofstream(mj_file) << text;
  char err[1000] = "";
  mjModel* m = mj_loadXML(mj_file.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  m->opt.gravity[0] = 0, m->opt.gravity[1] = 0, m->opt.gravity[2] = -9.81;
  const RobotDescription r = load_model(file);
  const int n = r.dof();
  std::vector<int> dof_of, qpos_of;  // MuJoCo dof and qpos of ismc joint i: the hinges in order
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_HINGE) dof_of.push_back(m->jnt_dofadr[j]), qpos_of.push_back(m->jnt_qposadr[j]);
  ASSERT_EQ(static_cast<int>(dof_of.size()), n);
  const int tip_body = mj_name2id(m, mjOBJ_BODY, tip.c_str());
  ASSERT_GE(tip_body, 0) << tip;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst_dyn = 0.0, worst_kin = 0.0;
  for (int s = 0; s < 5; ++s) {
    std::vector<double> q(static_cast<std::size_t>(n)), qd(static_cast<std::size_t>(n));
    mj_resetData(m, d);
    for (std::size_t i = 0; i < q.size(); ++i) {
      q[i] = u(rng), qd[i] = u(rng);
      d->qpos[qpos_of[i]] = q[i];
      d->qvel[dof_of[i]] = qd[i];
    }
    mj_forward(m, d);
    std::vector<mjtNum> full(static_cast<std::size_t>(m->nv * m->nv));
    mj_fullM(m, full.data(), d->qM);
    std::vector<mjtNum> jp(static_cast<std::size_t>(3 * m->nv)), jr(static_cast<std::size_t>(3 * m->nv));
    mj_jacBody(m, d, jp.data(), jr.data(), tip_body);
    const nlohmann::json j = cli_dynamics(file, q, qd, dir);
    double scale = 1.0;
    for (int a = 0; a < n; ++a) scale = std::max(scale, std::abs(full[static_cast<std::size_t>(dof_of[a] * m->nv + dof_of[a])]));
    for (int a = 0; a < n; ++a) {
      const int da = dof_of[static_cast<std::size_t>(a)];
      const double bias = j["c"][a].get<double>() + j["g"][a].get<double>();
      worst_dyn = std::max(worst_dyn, std::abs(bias - d->qfrc_bias[da]) / std::max(1.0, std::abs(d->qfrc_bias[da])));
      for (int b = 0; b < n; ++b)
        worst_dyn = std::max(worst_dyn, std::abs(j["M"][a][b].get<double>() - full[static_cast<std::size_t>(da * m->nv + dof_of[static_cast<std::size_t>(b)])]) / scale);
      for (int r3 = 0; r3 < 3; ++r3) {
        worst_kin = std::max(worst_kin, std::abs(j["jacobian"][r3][a].get<double>() - jp[static_cast<std::size_t>(r3 * m->nv + da)]));
        worst_kin = std::max(worst_kin, std::abs(j["jacobian"][r3 + 3][a].get<double>() - jr[static_cast<std::size_t>(r3 * m->nv + da)]));
      }
    }
    for (int r3 = 0; r3 < 3; ++r3) {
      worst_kin = std::max(worst_kin, std::abs(j["fk"][r3][3].get<double>() - d->xpos[3 * tip_body + r3]));
      for (int c3 = 0; c3 < 3; ++c3) worst_kin = std::max(worst_kin, std::abs(j["fk"][r3][c3].get<double>() - d->xmat[9 * tip_body + 3 * r3 + c3]));
    }
  }
  const double worst = std::max(worst_dyn, worst_kin);
  EXPECT_LE(worst, tol) << file << " (M and c + g relative to the largest, tool pose and Jacobian in m and rad: "
                         << worst_dyn << ", " << worst_kin << ")";
  std::printf("%s: largest scaled difference %.3g\n", file.c_str(), worst);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// MuJoCo keeps a body's inertia as principal moments and a frame found by its own iterative eigensolver: for the
// Panda's full tensors (Gaz et al.) that reconstructs link 1's tensor to 4.6e-7 kg m^2 (measured), and M to about
// 2e-8 of its largest entry. The UR5's tensors are diagonal and agree to rounding. KDL (below) is the 1e-8
// reference for both.
TEST(UrdfModel, ShippedUr5AgreesWithMuJoCoReadingTheSameFile) {
  expect_cli_matches_mujoco(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/ur5.urdf", "ee_link", 1e-12);
}

TEST(UrdfModel, ShippedPandaWithHandAgreesWithMuJoCoReadingTheSameFile) {
  expect_cli_matches_mujoco(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/panda_hand.urdf", "panda_hand_tcp", 1e-7);
}

/// `ismc dynamics --model file` against KDL built from the file's numbers (kdl_chain_of: KDL's own frames and
/// inertia algebra for the fixed, locked and lumped links).
void expect_cli_matches_kdl(const std::string& file, const std::string& tip) {
  std::vector<TLink> links;
  std::vector<TJoint> joints;
  std::string root;
  read_tree(file, links, joints, root);
  KDL::Chain chain = kdl_chain_of(links, joints, root, tip);
  const unsigned n = chain.getNrOfJoints();
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q(n), qd(n), c(n), g(n);
  KDL::JntSpaceInertiaMatrix M(n);
  KDL::Jacobian J(n);
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("urdf_kdl_" + tip);
  std::filesystem::create_directories(dir);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst = 0.0;
  for (int s = 0; s < 5; ++s) {
    for (unsigned i = 0; i < n; ++i) q(i) = u(rng), qd(i) = u(rng);
    const nlohmann::json j = cli_dynamics(file, std::vector<double>(q.data.data(), q.data.data() + n),
                                          std::vector<double>(qd.data.data(), qd.data.data() + n), dir);
    ASSERT_GE(dyn.JntToMass(q, M), 0);
    ASSERT_GE(dyn.JntToCoriolis(q, qd, c), 0);
    ASSERT_GE(dyn.JntToGravity(q, g), 0);
    KDL::Frame tool;
    ASSERT_GE(fk.JntToCart(q, tool), 0);
    ASSERT_GE(jac.JntToJac(q, J), 0);
    double scale = 1.0;
    for (unsigned a = 0; a < n; ++a) scale = std::max(scale, M(a, a));
    for (unsigned a = 0; a < n; ++a) {
      worst = std::max(worst, std::abs(j["c"][a].get<double>() - c(a)) / std::max(1.0, std::abs(c(a))));
      worst = std::max(worst, std::abs(j["g"][a].get<double>() - g(a)) / std::max(1.0, std::abs(g(a))));
      for (unsigned b = 0; b < n; ++b) worst = std::max(worst, std::abs(j["M"][a][b].get<double>() - M(a, b)) / scale);
      for (unsigned r = 0; r < 6; ++r) worst = std::max(worst, std::abs(j["jacobian"][r][a].get<double>() - J(r, a)));
    }
    for (unsigned r = 0; r < 3; ++r) {
      worst = std::max(worst, std::abs(j["fk"][r][3].get<double>() - tool.p(r)));
      for (unsigned cc = 0; cc < 3; ++cc) worst = std::max(worst, std::abs(j["fk"][r][cc].get<double>() - tool.M(r, cc)));
    }
  }
  EXPECT_LE(worst, 1e-8) << file;
  std::printf("%s: largest scaled difference %.3g\n", file.c_str(), worst);
}

TEST(UrdfModel, ShippedUr5AgreesWithKdlBuiltFromTheSameFile) {
  expect_cli_matches_kdl(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/ur5.urdf", "ee_link");
}

// Found by the urdf fuzz target (tests/fuzz/regressions/urdf/nearly-parallel-axes.urdf: the shipped UR5 with
// its joint origins mutated, leaving axes that are parallel but for the rounding of rpy 1.570796325): the common
// normal between nearly parallel axes came out up to 4e-8 off normal to its axis, so the tool rotation was not
// orthonormal within the model format's 1e-9 and the written model was refused. The DH frames are made exactly
// orthonormal; the model reads back to the same text. (Against KDL built from the same file this chain agrees
// to 7.2e-7 only, where the shipped files agree to 5e-15: docs/reliability.md, "Findings and fixes".)
TEST(UrdfModel, NearlyParallelAxesGiveAModelThatReadsBack) {
  const std::string file = std::string(ISMC_SOURCE_DIR) + "/tests/fuzz/regressions/urdf/nearly-parallel-axes.urdf";
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const UrdfModel m = parse_urdf(text, file);
  const std::string yaml = model_to_yaml(m.robot);
  EXPECT_EQ(model_to_yaml(parse_model(yaml, "written.yaml")), yaml);
  // The mutation also closed the robot after joint 4 (a stray </robot>): the chain ends at wrist_1_link.
  EXPECT_EQ(m.robot.dof(), 4);
}

TEST(UrdfModel, ShippedPandaWithHandAgreesWithKdlBuiltFromTheSameFile) {
  expect_cli_matches_kdl(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/panda_hand.urdf", "panda_hand_tcp");
}

// ---- refusals --------------------------------------------------------------------------------------------------

struct Bad {
  const char* what;
  std::string text;
  int line;
  const char* says;
};

std::string arm(const std::string& extra_links, const std::string& extra_joints, const std::string& l1_inertial =
    "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") {
  return "<robot name=\"r\">\n"                                                         // 1
         "<link name=\"base\"/>\n"                                                      // 2
         "<link name=\"l1\">" + l1_inertial + "</link>\n" +                             // 3
         extra_links +                                                                  //
         "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/>"
         "<origin xyz=\"0 0 0.3\"/><axis xyz=\"1 0 0\"/></joint>\n" +
         extra_joints + "</robot>\n";
}

TEST(UrdfModel, BadFilesAreRefusedWithFileAndLine) {
  std::string nest;  // levels 2 to 100 on line 2 (the robot element is level 1): the <b> of line 3 is the 101st
  for (int k = 0; k < 99; ++k) nest += "<a>";
  const std::vector<Bad> bad = {
      {"XML error", "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n", 3, "XML error"},
      {"missing link", arm("", "<joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/>\n<child link=\"nowhere\"/></joint>\n"), 6,
       "child link 'nowhere' is not a link"},
      {"loop", arm("<link name=\"a\"/>\n<link name=\"b\"/>\n",
                   "<joint name=\"ja\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n"
                   "<joint name=\"jb\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"),
       8, "loop"},
      {"zero inertia", arm("", "", "<inertial><mass value=\"1\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
       3, "inertia tensor is zero"},
      {"not positive definite", arm("", "", "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0.5\" ixz=\"0\" iyz=\"0\"/></inertial>"),
       3, "positive-definite"},
      {"mass 0", arm("", "", "<inertial><mass value=\"0\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
       3, "mass > 0"},
      {"negative mass", arm("", "", "<inertial><mass value=\"-2\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
       3, "mass > 0"},
      {"prismatic on the chain",
       arm("<link name=\"l2\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
           "<link name=\"l3\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n",
           "<joint name=\"slide\" type=\"prismatic\"><parent link=\"l1\"/><child link=\"l2\"/><axis xyz=\"0 0 1\"/>"
           "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
           "<joint name=\"j3\" type=\"continuous\"><parent link=\"l2\"/><child link=\"l3\"/></joint>\n"),
       7, "is prismatic"},
      {"floating on the chain",
       arm("<link name=\"l2\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
           "<link name=\"l3\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n",
           "<joint name=\"free\" type=\"floating\"><parent link=\"l1\"/><child link=\"l2\"/></joint>\n"
           "<joint name=\"j3\" type=\"continuous\"><parent link=\"l2\"/><child link=\"l3\"/></joint>\n"),
       7, "is floating"},
      {"a joint that moves nothing", "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"l1\"/>\n"
       "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"l1\"/></joint>\n</robot>\n",
       4, "moves no mass"},
      // Found by tests/fuzz (regressions/urdf): TinyXML parses a nest of elements recursively and a deep one
      // overflowed the stack. Refused at the line of the 101st level.
      {"nested too deep", "<robot name=\"r\">\n" + nest + "\n<b>\n</robot>\n", 3, "nested at most 100 deep"},
      {"not UTF-8", "<robot name=\"r\">\n<link name=\"caf\xe9\"/>\n</robot>\n", 2, "expected UTF-8 text, found the byte 0xe9"},
  };
  for (const Bad& b : bad) {
    try {
      parse_urdf(b.text, "bad.urdf");
      ADD_FAILURE() << b.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), ErrorKind::bad_file) << b.what;
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(fmt::format("bad.urdf:{}: ", b.line), 0), 0u) << b.what << ": " << msg;
      EXPECT_NE(msg.find(b.says), std::string::npos) << b.what << ": " << msg;
    }
  }
}

TEST(UrdfModel, TheProgramRefusesABadUrdfWithExitCode3AndTheLine) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "urdf_bad_cli";
  std::filesystem::create_directories(dir);
  const std::filesystem::path f = dir / "bad.urdf";
  std::ofstream(f) << arm("", "", "<inertial><mass value=\"0\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>");
  for (const std::vector<std::string>& args : {std::vector<std::string>{"dynamics", "--model", f.string(), "--q", "0"},
                                               std::vector<std::string>{"model", "show", f.string()}}) {
    const Outcome o = run_program(ISMC_BINARY, args, dir);
    EXPECT_EQ(o.code, 3) << o.err;
    EXPECT_NE(o.err.find(f.string() + ":3: link 'l1': expected a mass > 0 kg, found 0"), std::string::npos) << o.err;
    EXPECT_TRUE(o.out.empty());
  }
}

TEST(UrdfModel, ANamedTipAndRootChooseTheChainAndTheRevoluteJointsMustFormOne) {
  const std::string two_branches =
      "<robot name=\"r\">\n<link name=\"base\"/>\n"
      "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
      "<link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
      "<joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint>\n"
      "<joint name=\"jb\" type=\"continuous\"><parent link=\"base\"/><child link=\"b\"/><origin xyz=\"1 0 0\"/></joint>\n</robot>\n";
  try {
    parse_urdf(two_branches, "two.urdf");
    ADD_FAILURE() << "two branches accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not form one chain"), std::string::npos) << e.what();
  }
  UrdfOptions o;
  o.tip = "b";
  const UrdfModel u = parse_urdf(two_branches, "two.urdf", o);
  ASSERT_EQ(u.robot.dof(), 1);
  EXPECT_DOUBLE_EQ(u.robot.links[0].mass, 1.0);
  EXPECT_NEAR(u.robot.base.p.x(), 1.0, 1e-15);  // joint jb's axis
  o.motors_from_limits = true;
  EXPECT_THROW(parse_urdf(two_branches, "two.urdf", o), InputError);  // continuous joints without <limit>
}

TEST(UrdfModel, LimitsMapToTheMotorLineOfEq41WhenAsked) {
  const RobotDescription plain = load_model(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/panda_hand.urdf");
  EXPECT_FALSE(plain.links[0].has_motor());
  EXPECT_DOUBLE_EQ(plain.links[0].qd_limit, 2.175);
  EXPECT_DOUBLE_EQ(plain.links[3].q_max, -0.0698);
  UrdfOptions o;
  o.motors_from_limits = true;
  const RobotDescription motors = load_model(std::string(ISMC_SOURCE_DIR) + "/examples/urdf/panda_hand.urdf", o);
  EXPECT_DOUBLE_EQ(motors.links[0].stall_torque, 87.0);
  EXPECT_DOUBLE_EQ(motors.links[6].stall_torque, 12.0);
  EXPECT_DOUBLE_EQ(motors.links[6].no_load_speed, 2.61);
}

}  // namespace
}  // namespace ismc
