// Model files (docs/model-format.md): every validation rule refuses with file, line and field; every
// built-in round-trips through YAML and JSON to the same doubles; degrees, modified DH, base and tool.
#include "ismc/io/model_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/model/data.hpp"

namespace ismc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A valid two-joint model; the line numbers in the tests below refer to this layout.
const std::string kValid =
    "name: test_arm\n"                                                   // 1
    "convention: standard_dh\n"                                          // 2
    "gravity: [0, 0, -9.81]\n"                                           // 3
    "links:\n"                                                           // 4
    "  - a: 0.5\n"                                                       // 5
    "    d: 0.1\n"                                                       // 6
    "    alpha: 1.5707963267948966\n"                                    // 7
    "    theta_offset: 0.25\n"                                           // 8
    "    mass: 2\n"                                                      // 9
    "    com: [-0.25, 0, 0.01]\n"                                        // 10
    "    inertia: [[0.01, 0.001, 0], [0.001, 0.05, 0], [0, 0, 0.05]]\n"  // 11
    "    q_limits: [-3, 3]\n"                                            // 12
    "    qd_limit: 2\n"                                                  // 13
    "    motor: {stall_torque: 50, no_load_speed: 3}\n"                  // 14
    "    armature: 0.001\n"                                              // 15
    "    viscous: 0.01\n"                                                // 16
    "    coulomb: 0.1\n"                                                 // 17
    "  - a: 0.4\n"                                                       // 18
    "    d: 0\n"                                                         // 19
    "    alpha: 0\n"                                                     // 20
    "    mass: 1\n"                                                      // 21
    "    com: [-0.2, 0, 0]\n"                                            // 22
    "    inertia: [[0.005, 0, 0], [0, 0.02, 0], [0, 0, 0.02]]\n"         // 23
    "payload: {mass: 0.5, com: [0.05, 0, 0]}\n"                          // 24
    "base: {xyz: [0, 0, 0.3], rpy: [0, 0, 0.5]}\n"                       // 25
    "tool: {xyz: [0.1, 0, 0]}\n";                                        // 26

/// kValid with `from` (which must occur exactly once) replaced by `to`.
std::string with(const std::string& from, const std::string& to, const std::string& text = kValid) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text lacks: " << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "test text has more than one: " << from;
  if (at == std::string::npos) return text;
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

/// Asserts that the text is refused with "bad.yaml:LINE: FIELD: expected ..." and returns the message.
std::string refused(const std::string& text, int line, const std::string& field) {
  try {
    (void)parse_model(text, "bad.yaml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_file);
    const std::string msg = e.what();
    const std::string head = "bad.yaml:" + std::to_string(line) + ": " + field + ": expected ";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << "message: " << msg << "\nwanted prefix: " << head;
    EXPECT_NE(msg.find(", found "), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "accepted, but expected a refusal at line " << line << " for " << field;
  return {};
}

void expect_same(const LinkParams<double>& a, const LinkParams<double>& b) {
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.d, b.d);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.theta_offset, b.theta_offset);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.com, b.com);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.q_min, b.q_min);
  EXPECT_EQ(a.q_max, b.q_max);
  EXPECT_EQ(a.qd_limit, b.qd_limit);
  EXPECT_EQ(a.stall_torque, b.stall_torque);
  EXPECT_EQ(a.no_load_speed, b.no_load_speed);
  EXPECT_EQ(a.armature, b.armature);
  EXPECT_EQ(a.viscous, b.viscous);
  EXPECT_EQ(a.coulomb, b.coulomb);
}

/// Bit-for-bit equality of every number (EXPECT_EQ on doubles is exact).
void expect_same(const RobotDescription& a, const RobotDescription& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.convention, b.convention);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.base.R, b.base.R);
  EXPECT_EQ(a.base.p, b.base.p);
  EXPECT_EQ(a.tool.R, b.tool.R);
  EXPECT_EQ(a.tool.p, b.tool.p);
  EXPECT_EQ(a.payload.mass, b.payload.mass);
  EXPECT_EQ(a.payload.com, b.payload.com);
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    SCOPED_TRACE("link " + std::to_string(i));
    expect_same(a.links[i], b.links[i]);
  }
}

// ---- reading a valid file ---------------------------------------------------------------------------------

TEST(ModelFile, ReadsEveryFieldOfTheValidExample) {
  const RobotDescription r = parse_model(kValid, "valid.yaml");
  EXPECT_EQ(r.name, "test_arm");
  EXPECT_EQ(r.convention, DhConvention::standard);
  EXPECT_EQ(r.gravity, Vec3<double>(0, 0, -9.81));
  ASSERT_EQ(r.dof(), 2);
  const LinkParams<double>& l = r.links[0];
  EXPECT_EQ(l.a, 0.5);
  EXPECT_EQ(l.d, 0.1);
  EXPECT_EQ(l.alpha, 1.5707963267948966);
  EXPECT_EQ(l.theta_offset, 0.25);
  EXPECT_EQ(l.mass, 2.0);
  EXPECT_EQ(l.com, Vec3<double>(-0.25, 0, 0.01));
  EXPECT_EQ(l.inertia(0, 1), 0.001);
  EXPECT_EQ(l.inertia(1, 0), 0.001);
  EXPECT_EQ(l.inertia(1, 1), 0.05);
  EXPECT_EQ(l.q_min, -3.0);
  EXPECT_EQ(l.q_max, 3.0);
  EXPECT_EQ(l.qd_limit, 2.0);
  EXPECT_EQ(l.stall_torque, 50.0);
  EXPECT_EQ(l.no_load_speed, 3.0);
  EXPECT_EQ(l.armature, 0.001);
  EXPECT_EQ(l.viscous, 0.01);
  EXPECT_EQ(l.coulomb, 0.1);
  EXPECT_EQ(r.payload.mass, 0.5);
  EXPECT_EQ(r.payload.com, Vec3<double>(0.05, 0, 0));
  EXPECT_EQ(r.base.p, Vec3<double>(0, 0, 0.3));
  EXPECT_EQ(r.base.R, rot_rpy<double>(0, 0, 0.5));
  EXPECT_EQ(r.tool.p, Vec3<double>(0.1, 0, 0));
  EXPECT_EQ(r.tool.R, Mat3<double>::Identity());
}

TEST(ModelFile, AbsentOptionalFieldsTakeTheDocumentedDefaults) {
  const RobotDescription r = parse_model("links:\n  - {a: 1, d: 0, alpha: 0, mass: 1}\n", "/some/dir/minimal.yaml");
  EXPECT_EQ(r.name, "minimal");  // the file's stem
  EXPECT_EQ(r.convention, DhConvention::standard);
  EXPECT_EQ(r.gravity, Vec3<double>(0, 0, -9.81));
  EXPECT_EQ(r.payload.mass, 0.0);
  EXPECT_EQ(r.base.R, Mat3<double>::Identity());
  EXPECT_EQ(r.base.p, Vec3<double>::Zero());
  EXPECT_EQ(r.tool.R, Mat3<double>::Identity());
  const LinkParams<double>& l = r.links[0];
  EXPECT_EQ(l.theta_offset, 0.0);
  EXPECT_EQ(l.com, Vec3<double>::Zero());
  EXPECT_EQ(l.inertia, Mat3<double>::Zero());
  EXPECT_EQ(l.q_min, -kInf);
  EXPECT_EQ(l.q_max, kInf);
  EXPECT_EQ(l.qd_limit, kInf);
  EXPECT_FALSE(l.has_motor());  // no eq. (4.1) limit
  EXPECT_EQ(l.armature, 0.0);
  EXPECT_EQ(l.viscous, 0.0);
  EXPECT_EQ(l.coulomb, 0.0);
}

TEST(ModelFile, DegreesEqualRadians) {
  const RobotDescription deg = parse_model(
      with("    alpha: 1.5707963267948966\n    theta_offset: 0.25\n", "    alpha_deg: 90\n    theta_offset_deg: -45\n"),
      "deg.yaml");
  EXPECT_NEAR(deg.links[0].alpha, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(deg.links[0].theta_offset, -std::numbers::pi / 4, 1e-15);
  const RobotDescription rpy = parse_model(with("rpy: [0, 0, 0.5]", "rpy_deg: [30, -20, 90]"), "deg.yaml");
  const Mat3<double> R = rot_rpy<double>(std::numbers::pi / 6, -std::numbers::pi / 9, std::numbers::pi / 2);
  EXPECT_LT((rpy.base.R - R).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ModelFile, ModifiedDhParsesAndGivesCraigsPlanarArm) {
  // Craig's planar 2R arm in modified DH: row 1 (a0 = 0), row 2 (a1 = L1); the tool sits L2 along x2.
  const double L1 = 0.7, L2 = 0.4;
  const std::string text =
      "convention: modified_dh\n"
      "links:\n"
      "  - {a: 0, d: 0, alpha: 0, mass: 1, com: [0.3, 0, 0], inertia: [[0.01, 0, 0], [0, 0.02, 0], [0, 0, 0.02]]}\n"
      "  - {a: 0.7, d: 0, alpha: 0, mass: 1, com: [0.2, 0, 0], inertia: [[0.01, 0, 0], [0, 0.02, 0], [0, 0, 0.02]]}\n"
      "tool: {xyz: [0.4, 0, 0]}\n";
  const RobotDescription r = parse_model(text, "craig.yaml");
  EXPECT_EQ(r.convention, DhConvention::modified);
  const Model<double, 2> model(r.params<2>());
  Data<double, 2> data(model);
  const double q1 = 0.3, q2 = -1.1;
  const Pose<double>& T = forward_kinematics(model, data, VecN<double, 2>(q1, q2));
  EXPECT_NEAR(T.p.x(), L1 * std::cos(q1) + L2 * std::cos(q1 + q2), 1e-14);
  EXPECT_NEAR(T.p.y(), L1 * std::sin(q1) + L2 * std::sin(q1 + q2), 1e-14);
  EXPECT_NEAR(T.p.z(), 0.0, 1e-14);
}

TEST(ModelFile, JsonIsReadAndItsErrorsHaveLines) {
  const std::string json =
      "{\n"
      "  \"name\": \"j\",\n"
      "  \"links\": [\n"
      "    {\"a\": 1.0, \"d\": 0.0, \"alpha\": 0.0, \"mass\": 1.5,\n"
      "     \"q_limits\": [null, 2.5]}\n"
      "  ]\n"
      "}\n";
  const RobotDescription r = parse_model(json, "j.json");
  EXPECT_EQ(r.name, "j");
  EXPECT_EQ(r.links[0].mass, 1.5);
  EXPECT_EQ(r.links[0].q_min, -kInf);  // null: no lower limit
  EXPECT_EQ(r.links[0].q_max, 2.5);
  try {
    (void)parse_model(with("\"mass\": 1.5", "\"mass\": \"heavy\"", json), "j.json");
    ADD_FAILURE() << "accepted a string mass";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("j.json:4: links[0].mass: expected a number, found the string", 0), 0u)
        << e.what();
  }
}

// ---- one test per validation rule -------------------------------------------------------------------------

TEST(ModelFileRefuses, YamlSyntaxErrorsWithTheirLine) {
  refused(with("    com: [-0.2, 0, 0]\n", "    com: [-0.2, 0, 0\n"), 23, "document");
  refused(with("    d: 0.1\n", "    d: 0.1\n   bad indent: 1\n"), 7, "document");
  refused(kValid + "---\nname: second\n", 28, "document");  // one document only
}

// yaml-cpp 0.7 never consumes a ',' where a document or a value would start: its LoadAll handed out the same
// empty document forever (the program never returned, ~250 MB/s). Refused at its line and column.
TEST(ModelFileRefuses, ACommaWhereADocumentOrValueWouldStartAtItsLine) {
  EXPECT_NE(refused(",", 1, "document").find("found ',' where a document or a value was expected at column 1"),
            std::string::npos);
  EXPECT_NE(refused("# c\n  ,\n", 2, "document").find("at column 3"), std::string::npos);
  refused("[a] ,\n", 1, "document");
  refused("\"x\" ,\n", 1, "document");
  refused(kValid + "---\n,\n", 28, "document");  // a second document: refused as one, before the comma
  refused("--- ,\n", 1, "document");
}

TEST(ModelFileRefuses, TextThatIsNotUtf8AtItsLineAndColumn) {
  const std::string latin1 = refused(with("name: test_arm", "name: caf\xe9"), 1, "document");
  EXPECT_NE(latin1.find("expected UTF-8 text, found the byte 0xe9 at column 10"), std::string::npos) << latin1;
  refused(with("name: test_arm", "name: a\xc0\xaf"), 1, "document");          // an overlong '/'
  refused(with("name: test_arm", "name: \xed\xa0\x80"), 1, "document");       // a surrogate
  refused(with("name: test_arm", "name: \xf4\x90\x80\x80"), 1, "document");  // above U+10FFFF
  refused(with("name: test_arm", "name: ab\xe2\x82"), 1, "document");          // cut off
  // Nor an escape: yaml-cpp refuses a surrogate or a code point above U+10FFFF, and writes \N (U+0085) and \_
  // (U+00A0) as the single bytes 0x85 and 0xa0, which are refused at the string; \x85 and \xa0 are UTF-8.
  EXPECT_NE(refused(with("name: test_arm", "name: \"\\ud800\""), 1, "document").find("invalid unicode: 55296"),
            std::string::npos);
  EXPECT_NE(refused(with("name: test_arm", "name: \"\\U00110000\""), 1, "document").find("invalid unicode"),
            std::string::npos);
  for (const char* esc : {"\\N", "\\_"}) {
    const std::string m = refused(with("name: test_arm", std::string("name: \"arm") + esc + "\""), 1, "document");
    EXPECT_NE(m.find("a string that is not UTF-8 after its escapes"), std::string::npos) << m;
    EXPECT_NE(m.find("at column 7"), std::string::npos) << m;
  }
  EXPECT_EQ(parse_model(with("name: test_arm", "name: \"arm\\x85\\xa0\""), "ok.yaml").name, "arm\xc2\x85\xc2\xa0");
  EXPECT_EQ(parse_model(with("name: test_arm", "name: \"bras \xc3\xa0 \xe2\x82\xac \xf0\x9f\xa4\x96\""), "ok.yaml").name,
            "bras \xc3\xa0 \xe2\x82\xac \xf0\x9f\xa4\x96");
}

// A control byte (C0 but tab, line feed and carriage return; DEL) is refused at its line and column: YAML 1.2
// forbids them, and yaml-cpp 0.7 read a NUL as the start of an escape ("8<NUL>N" gave the bytes 0x38 0x85, found
// by the sweep_spec fuzz target).
TEST(ModelFileRefuses, AControlByteAtItsLineAndColumn) {
  const std::string nul = refused(with("name: test_arm", std::string("name: 8\0N", 9)), 1, "document");
  EXPECT_NE(nul.find("expected text, found the control character 0x00 at column 8"), std::string::npos) << nul;
  for (const char* c : {"\x01", "\x1b", "\x7f", "\x0b", "\x0c"}) {
    const std::string m = refused(with("name: test_arm", std::string("name: a") + c + "b"), 1, "document");
    EXPECT_NE(m.find("control character"), std::string::npos) << m;
  }
  // Tab, line feed and carriage return are text; a CR LF file reads as its LF twin.
  EXPECT_EQ(parse_model(with("name: test_arm", "name: \"a\tb\""), "ok.yaml").name, "a\tb");
  std::string crlf;
  for (char ch : with("name: test_arm", "name: crlf")) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  EXPECT_EQ(parse_model(crlf, "ok.yaml").name, "crlf");
}

// 10^6 links took 31 s and 4.3 GB before the count was refused: the nodes are counted before any is built.
TEST(ModelFileRefuses, AMillionLinksBeforeAnyIsBuilt) {
  std::string text = "name: big\nlinks:\n";
  for (int i = 0; i < 1000000; ++i) text += "- {}\n";
  // Node 100001 (the root, name, big, links, the list, then one per link) is the map of link 99996, on line 99998.
  const std::string msg = refused(text, static_cast<int>(yaml::kMaxNodes) - 2, "document");
  EXPECT_NE(msg.find("more than 100000 nodes"), std::string::npos) << msg;
  std::string seven = "name: seven\nlinks:\n";
  for (int i = 0; i < 8; ++i) seven += "- {a: 1, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1]}\n";
  EXPECT_NE(refused(seven, 2, "links").find("a list of 1 to 7 links"), std::string::npos);
}

TEST(ModelFileRefuses, WhatIsNotARegularFileAndAFileOverTheLimit) {
  for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    try {
      (void)load_model_file(dev);
      ADD_FAILURE() << dev << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), ErrorKind::bad_file);
      EXPECT_EQ(std::string(e.what()), std::string(dev) + ": cannot read the model file: not a regular file");
    }
  }
  const std::filesystem::path big =
      std::filesystem::temp_directory_path() / ("ismc_big_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(big) << "name: x\n";
  std::filesystem::resize_file(big, yaml::kMaxFileBytes + 1);  // sparse: no disk is used
  try {
    (void)load_model_file(big.string());
    ADD_FAILURE() << "accepted a file over the limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_file);
    EXPECT_NE(std::string(e.what()).find(": cannot read the model file: expected at most 16777216 bytes, found 16777217"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(big);
}

TEST(ModelFileRefuses, UnknownKeysAtEveryLevel) {
  EXPECT_NE(refused(with("convention:", "conventoin:"), 2, "conventoin").find("'conventoin'"), std::string::npos);
  refused(with("    qd_limit: 2\n", "    qd_limt: 2\n"), 13, "links[0].qd_limt");
  refused(with("no_load_speed: 3}", "no_load_speed: 3, gear: 2}"), 14, "links[0].motor.gear");
  refused(with("payload: {mass: 0.5,", "payload: {mas: 0.5,"), 24, "payload.mas");
  refused(with("tool: {xyz: [0.1, 0, 0]}", "tool: {xyz: [0.1, 0, 0], quat: [1, 0, 0, 0]}"), 26, "tool.quat");
}

TEST(ModelFileRefuses, RepeatedKeys) {
  EXPECT_NE(refused(with("    coulomb: 0.1\n", "    coulomb: 0.1\n    mass: 3\n"), 18, "links[0].mass").find("line 9"),
            std::string::npos);
}

TEST(ModelFileRefuses, MissingRequiredFields) {
  refused(with("    d: 0\n", ""), 18, "links[1].d");
  refused(with("    alpha: 0\n", ""), 18, "links[1].alpha");
  refused(with("    mass: 1\n", ""), 18, "links[1].mass");
  refused("name: x\n", 1, "links");
}

TEST(ModelFileRefuses, WrongTypes) {
  refused(with("    mass: 2\n", "    mass: two\n"), 9, "links[0].mass");
  refused(with("    mass: 2\n", "    mass: \"2\"\n"), 9, "links[0].mass");  // quoted: a string, not a number
  refused(with("    mass: 2\n", "    mass: [2]\n"), 9, "links[0].mass");
  refused(with("    com: [-0.2, 0, 0]\n", "    com: {x: -0.2}\n"), 22, "links[1].com");
  refused(with("name: test_arm", "name: [a, b]"), 1, "name");
  refused(with("convention: standard_dh", "convention: craig"), 2, "convention");
  refused("name: x\nlinks: 3\n", 2, "links");
  refused("- 1\n- 2\n", 1, "document");
  refused(with("tool: {xyz: [0.1, 0, 0]}", "tool: [0.1, 0, 0]"), 26, "tool");
  refused(with("  - a: 0.4\n", "  - 7\n  - a: 0.4\n"), 18, "links[1]");
}

TEST(ModelFileRefuses, WrongVectorLengths) {
  refused(with("gravity: [0, 0, -9.81]", "gravity: [0, -9.81]"), 3, "gravity");
  refused(with("    com: [-0.25, 0, 0.01]\n", "    com: [-0.25, 0, 0.01, 0]\n"), 10, "links[0].com");
  refused(with("[0, 0, 0.05]]\n    q_limits", "[0, 0]]\n    q_limits"), 11, "links[0].inertia[2]");
  refused(with("[0, 0, 0.02]]\n", "[0, 0, 0.02], [0, 0, 0]]\n"), 23, "links[1].inertia");
  refused(with("q_limits: [-3, 3]", "q_limits: [-3, 0, 3]"), 12, "links[0].q_limits");
  refused(with("rpy: [0, 0, 0.5]", "rpy: [0, 0.5]"), 25, "base.rpy");
}

TEST(ModelFileRefuses, NonFiniteNumbers) {
  EXPECT_NE(refused(with("    d: 0.1\n", "    d: .nan\n"), 6, "links[0].d").find("finite"), std::string::npos);
  refused(with("    armature: 0.001\n", "    armature: .inf\n"), 15, "links[0].armature");
  refused(with("gravity: [0, 0, -9.81]", "gravity: [0, 0, -.inf]"), 3, "gravity[2]");
  refused(with("qd_limit: 2", "qd_limit: .inf"), 13, "links[0].qd_limit");
  refused(with("    mass: 1\n", "    mass: 1e999\n"), 21, "links[1].mass");
}

TEST(ModelFileRefuses, NegativeMass) {
  EXPECT_NE(refused(with("    mass: 1\n", "    mass: -1\n"), 21, "links[1].mass").find("found -1"), std::string::npos);
  refused(with("payload: {mass: 0.5", "payload: {mass: -0.5"), 24, "payload.mass");
}

TEST(ModelFileRefuses, InertiaNotSymmetric) {
  refused(with("[[0.01, 0.001, 0], [0.001, 0.05, 0]", "[[0.01, 0.001, 0], [0.002, 0.05, 0]"), 11, "links[0].inertia");
}

TEST(ModelFileRefuses, InertiaNotPositiveSemiDefinite) {
  // Symmetric, but the off-diagonal term exceeds sqrt(Ixx Iyy): eigenvalue 0.03 - sqrt(0.02^2 + 0.1^2) < 0.
  refused(with("[[0.01, 0.001, 0], [0.001, 0.05, 0]", "[[0.01, 0.1, 0], [0.1, 0.05, 0]"), 11, "links[0].inertia");
  refused(with("[[0.005, 0, 0]", "[[-0.005, 0, 0]"), 23, "links[1].inertia");
}

TEST(ModelFileRefuses, TriangleInequality) {
  // 0.005 + 0.02 < 0.05: no rigid body has these principal moments.
  const std::string bad = with("[0, 0, 0.02]]\n", "[0, 0, 0.05]]\n");
  EXPECT_NE(refused(bad, 23, "links[1].inertia").find("triangle"), std::string::npos);
  // The documented per-link waiver accepts it, and still checks the link's other numbers.
  const std::string waived = with("    mass: 1\n", "    mass: 1\n    inertia_triangle_check: false\n", bad);
  EXPECT_EQ(parse_model(waived, "waived.yaml").links[1].inertia(2, 2), 0.05);
  refused(with("    mass: 1\n", "    mass: -1\n", waived), 21, "links[1].mass");
}

TEST(ModelFileRefuses, UnorderedPositionLimits) {
  EXPECT_NE(refused(with("q_limits: [-3, 3]", "q_limits: [3, -3]"), 12, "links[0].q_limits").find("[3, -3]"),
            std::string::npos);
}

TEST(ModelFileRefuses, NonPositiveSpeedLimit) {
  refused(with("qd_limit: 2", "qd_limit: 0"), 13, "links[0].qd_limit");
  refused(with("qd_limit: 2", "qd_limit: -1.5"), 13, "links[0].qd_limit");
}

TEST(ModelFileRefuses, NonPositiveMotorValues) {
  refused(with("stall_torque: 50", "stall_torque: 0"), 14, "links[0].motor.stall_torque");
  refused(with("no_load_speed: 3", "no_load_speed: -3"), 14, "links[0].motor.no_load_speed");
  refused(with("motor: {stall_torque: 50, no_load_speed: 3}", "motor: {stall_torque: 50}"), 14,
          "links[0].motor.no_load_speed");
}

TEST(ModelFileRefuses, NegativeDriveTerms) {
  refused(with("armature: 0.001", "armature: -0.001"), 15, "links[0].armature");
  refused(with("viscous: 0.01", "viscous: -0.01"), 16, "links[0].viscous");
  refused(with("coulomb: 0.1", "coulomb: -0.1"), 17, "links[0].coulomb");
}

TEST(ModelFileRefuses, NoLinks) {
  EXPECT_NE(refused("name: x\nlinks: []\n", 2, "links").find("a list of 1 to 7 links"), std::string::npos);
  refused("", 1, "document");  // an empty file
}

TEST(ModelFileRefuses, MoreThanSevenLinks) {
  std::string text = "links:\n";
  for (int i = 0; i < 8; ++i) text += "  - {a: 1, d: 0, alpha: 0, mass: 1}\n";
  EXPECT_NE(refused(text, 1, "links").find("a list of 8 elements"), std::string::npos);
  text = "links:\n";
  for (int i = 0; i < 7; ++i) text += "  - {a: 1, d: 0, alpha: 0, mass: 1}\n";
  EXPECT_EQ(parse_model(text, "seven.yaml").dof(), 7);
}

TEST(ModelFileRefuses, AngleInRadiansAndDegreesTogether) {
  refused(with("    alpha: 0\n", "    alpha: 0\n    alpha_deg: 0\n"), 21, "links[1].alpha_deg");
  refused(with("    theta_offset: 0.25\n", "    theta_offset_deg: 10\n    theta_offset: 0.25\n"), 9,
          "links[0].theta_offset");
  refused(with("tool: {xyz: [0.1, 0, 0]}", "tool: {rpy: [0, 0, 1],\n  rpy_deg: [0, 0, 1]}"), 27, "tool.rpy_deg");
}

TEST(ModelFileRefuses, RotationThatIsNotOrthonormal) {
  refused(with("tool: {xyz: [0.1, 0, 0]}", "tool: {rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}"), 26,
          "tool.rotation");
  refused(with("tool: {xyz: [0.1, 0, 0]}", "tool: {rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}"), 26,
          "tool.rotation");  // a reflection
}

TEST(ModelFileRefuses, MissingFileNamingIt) {
  const std::string path = "/nonexistent-dir/arm.yaml";
  try {
    (void)load_model(path);
    ADD_FAILURE() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_file);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  try {
    (void)load_model_file(path);
    ADD_FAILURE() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_file);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---- files, built-ins and the round trip ------------------------------------------------------------------

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("ismc-model-test-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

TEST(ModelFile, LoadModelPrefersBuiltinsThenReadsFiles) {
  const TempDir dir;
  const std::string p = dir.write("arm.yaml", kValid);
  expect_same(load_model(p), parse_model(kValid, p));
  expect_same(load_model("puma560"), *builtin_model("puma560"));
  const std::string broken = dir.write("broken.yaml", with("    mass: 2\n", "    mass: -2\n"));
  try {
    (void)load_model(broken);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(broken + ":9: links[0].mass: expected", 0), 0u) << e.what();
  }
}

TEST(ModelFileRoundTrip, EveryBuiltinThroughYamlAndJsonExactly) {
  for (const std::string& name : builtin_model_names()) {
    SCOPED_TRACE(name);
    const RobotDescription b = *builtin_model(name);
    const std::string y = model_to_yaml(b);
    const RobotDescription from_yaml = parse_model(y, name + ".yaml");
    expect_same(from_yaml, b);
    EXPECT_EQ(model_to_yaml(from_yaml), y);

    const std::string j = model_to_json(b);
    const nlohmann::json parsed = nlohmann::json::parse(j);  // strict JSON, not only YAML
    EXPECT_EQ(parsed.at("name"), name);
    const RobotDescription from_json = parse_model(j, name + ".json");
    expect_same(from_json, b);
    EXPECT_EQ(model_to_json(from_json), j);
    EXPECT_EQ(model_to_yaml(from_json), y);
  }
}

TEST(ModelFileRoundTrip, BaseToolPayloadAndOpenLimitsExactly) {
  RobotDescription r = parse_model(with("q_limits: [-3, 3]", "q_limits: [~, 3]"), "r.yaml");
  r.links[1].q_min = 1.0 / 3.0;  // a finite min with an open max
  r.links[1].q_max = kInf;
  r.tool.R = rot_rpy<double>(0.1, -0.2, 0.3);
  r.gravity = Vec3<double>(0.1, 1e-300, -9.80665);
  r.name = "arm with \"quotes\": and spaces";
  for (const std::string& text : {model_to_yaml(r), model_to_json(r)}) {
    const RobotDescription back = parse_model(text, "r.txt");
    expect_same(back, r);
    EXPECT_EQ(back.links[0].q_min, -kInf);
  }
  EXPECT_EQ(model_to_yaml(parse_model(model_to_yaml(r), "r.yaml")), model_to_yaml(r));
  EXPECT_EQ(model_to_json(parse_model(model_to_json(r), "r.json")), model_to_json(r));
  // Infinite limits are omitted, not written as .inf.
  RobotDescription open = r;
  open.links[0].q_min = -kInf;
  open.links[0].q_max = kInf;
  open.links[0].qd_limit = kInf;
  open.links[0].stall_torque = kInf;
  open.links[0].no_load_speed = kInf;
  const std::string y = model_to_yaml(open);
  EXPECT_EQ(y.find("inf"), std::string::npos) << y;
  EXPECT_EQ(y.find("motor"), std::string::npos) << y;
  expect_same(parse_model(y, "open.yaml"), open);
}

TEST(YamlUtil, PerElementVectorsOfFixedLength) {
  const yaml::Field root = yaml::parse("k: [1, 2, 3]\ns: 0.5\nbad: [1, 2]\n", "u.yaml");
  root.expect_keys({"k", "s", "bad"});
  EXPECT_EQ(root.required("k").numbers_or_scalar(3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(root.required("s").numbers_or_scalar(3), (std::vector<double>{0.5, 0.5, 0.5}));
  try {
    (void)root.required("bad").numbers_or_scalar(3);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "u.yaml:3: bad: expected a list of 3 numbers, found a list of 2 elements");
  }
}

}  // namespace
}  // namespace ismc
