// URDF files as ismc models (docs/urdf.md). urdfdom parses the robot; TinyXML, which urdfdom reads the file
// with, indexes the elements' lines so that every refusal names file:line. What is written by hand here is what
// no library does for us: finding modified Denavit-Hartenberg rows from joint axes in general position (the
// common normals of consecutive axes) and lumping the links that move together into one rigid body.
#include "ismc/io/urdf_model.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include "ismc/core/errors.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/model/dispatch.hpp"

namespace ismc {

namespace {

using V3 = Vec3<double>;
using M3 = Mat3<double>;
using P3 = Pose<double>;

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw InputError(ErrorKind::bad_file, fmt::format("{}:{}: {}", source, line, what));
}

// ---- the file's elements and their lines ----------------------------------------------------------------------

struct XmlIndex {
  int robot_line = 1;
  std::map<std::string, int> link, joint;                       // element lines by name
  std::map<std::string, int> inertial, joint_axis;              // line of <inertial> (by link), <axis> (by joint)
  std::map<std::string, std::string> parent_of;                 // child link -> joint
  std::map<std::string, double> armature;                       // joint -> G^2 J from a <transmission>
};

std::optional<double> number_attr(const TiXmlElement* e, const char* name) {
  const char* s = e->Attribute(name);
  if (s == nullptr) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s) return std::nullopt;
  while (*end != '\0' && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (*end != '\0') return std::nullopt;
  return v;
}

double required_number(const std::string& src, const TiXmlElement* e, const char* name, const std::string& what) {
  const std::optional<double> v = number_attr(e, name);
  if (!v || !std::isfinite(*v))
    fail(src, e->Row(), fmt::format("{}: expected a finite number for {}, found '{}'", what, name,
                                    e->Attribute(name) ? e->Attribute(name) : "nothing"));
  return *v;
}

/// Reads the element tree once: names and lines, the checks that need a line (and that urdfdom either does not
/// make or reports without one), and the drive data urdfdom does not read (<transmission>).
/// Deepest element nesting read: a URDF nests 4 deep (robot, link, inertial, mass).
constexpr int kMaxXmlDepth = 100;

/// Refuses elements nested deeper than kMaxXmlDepth, at the line of the first that is, before TinyXML reads
/// the text: it parses each element by a recursive call, and a nest of some 10^4 overflows the stack. A
/// scan of the markup that skips comments, CDATA, declarations and quoted attribute values.
void check_xml_depth(const std::string& text, const std::string& src) {
  int line = 1, depth = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const std::size_t e = text.find(end, i);
    const std::size_t stop = e == std::string::npos ? text.size() : e + end.size();
    line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                        text.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
    i = stop;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c != '<') {
      line += c == '\n';
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (text.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      const int at = line;
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < text.size(); ++j) {
        const char d = text[j];
        line += d == '\n';
        if (quote != 0) {
          if (d == quote) quote = 0;
        } else if (d == '"' || d == '\'') {
          quote = d;
        } else if (d == '>') {
          break;
        }
      }
      const bool empty_element = j < text.size() && text[j - 1] == '/';
      if (!empty_element && ++depth > kMaxXmlDepth)
        fail(src, at, fmt::format("expected XML elements nested at most {} deep, found one deeper", kMaxXmlDepth));
      i = j + 1;
    }
  }
}

XmlIndex index_and_check(const TiXmlDocument& doc, const std::string& src) {
  XmlIndex ix;
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot")
    fail(src, robot ? robot->Row() : 1, fmt::format("expected a <robot> element, found <{}>", robot ? robot->Value() : ""));
  ix.robot_line = robot->Row();
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr || *name == '\0') fail(src, l->Row(), "a <link> without a name");
    if (ix.link.count(name)) fail(src, l->Row(), fmt::format("a second link named '{}' (the first is on line {})", name, ix.link[name]));
    ix.link[name] = l->Row();
    const TiXmlElement* in = l->FirstChildElement("inertial");
    if (in == nullptr) continue;
    ix.inertial[name] = in->Row();
    const std::string what = fmt::format("link '{}'", name);
    const TiXmlElement* m = in->FirstChildElement("mass");
    if (m == nullptr) fail(src, in->Row(), what + ": an <inertial> without <mass>");
    const double mass = required_number(src, m, "value", what + " mass");
    if (!(mass > 0.0)) fail(src, m->Row(), fmt::format("{}: expected a mass > 0 kg, found {}", what, mass));
    const TiXmlElement* I = in->FirstChildElement("inertia");
    if (I == nullptr) fail(src, in->Row(), what + ": an <inertial> without <inertia>");
    M3 J;
    const double ixx = required_number(src, I, "ixx", what), iyy = required_number(src, I, "iyy", what),
                 izz = required_number(src, I, "izz", what), ixy = required_number(src, I, "ixy", what),
                 ixz = required_number(src, I, "ixz", what), iyz = required_number(src, I, "iyz", what);
    J << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    const V3 e = Eigen::SelfAdjointEigenSolver<M3>(J, Eigen::EigenvaluesOnly).eigenvalues();
    const double scale = J.cwiseAbs().maxCoeff();
    if (scale == 0.0) fail(src, I->Row(), fmt::format("{}: the inertia tensor is zero (a body with mass has inertia)", what));
    // Positive definite, or semi-definite with one zero moment: a thin rod's moment about its own axis (the
    // two-link arm of Table 2 has such links). A negative moment, or two zero moments, is no body.
    const double tol = 1e-12 * scale;
    if (!(e(0) >= -tol) || !(e(1) > tol))
      fail(src, I->Row(), fmt::format("{}: expected a positive-definite inertia tensor (or a thin rod's, with one zero "
                                      "moment), found principal moments {}, {}, {} kg m^2",
                                      what, e(0), e(1), e(2)));
  }
  std::map<std::string, std::pair<std::string, std::string>> ends;  // joint -> (parent, child)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (name == nullptr || *name == '\0') fail(src, j->Row(), "a <joint> without a name");
    if (ix.joint.count(name)) fail(src, j->Row(), fmt::format("a second joint named '{}' (the first is on line {})", name, ix.joint[name]));
    ix.joint[name] = j->Row();
    const std::string what = fmt::format("joint '{}'", name);
    std::string ends_of[2];
    const char* tags[2] = {"parent", "child"};
    for (int k = 0; k < 2; ++k) {
      const TiXmlElement* e = j->FirstChildElement(tags[k]);
      const char* link = e ? e->Attribute("link") : nullptr;
      if (link == nullptr) fail(src, e ? e->Row() : j->Row(), fmt::format("{}: expected <{} link=\"...\"/>", what, tags[k]));
      if (!ix.link.count(link)) fail(src, e->Row(), fmt::format("{}: {} link '{}' is not a link of the robot", what, tags[k], link));
      ends_of[k] = link;
    }
    if (auto it = ix.parent_of.find(ends_of[1]); it != ix.parent_of.end())
      fail(src, j->Row(), fmt::format("{}: link '{}' already has a parent (joint '{}'); a URDF robot is a tree", what,
                                      ends_of[1], it->second));
    ix.parent_of[ends_of[1]] = name;
    ends[name] = {ends_of[0], ends_of[1]};
    if (const TiXmlElement* a = j->FirstChildElement("axis")) {
      ix.joint_axis[name] = a->Row();
      const char* xyz = a->Attribute("xyz");
      double v[3] = {0, 0, 0};
      if (xyz == nullptr || std::sscanf(xyz, "%lf %lf %lf", &v[0], &v[1], &v[2]) != 3)
        fail(src, a->Row(), fmt::format("{}: expected <axis xyz=\"x y z\"/>, found '{}'", what, xyz ? xyz : ""));
      if (!(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 1e-12))
        fail(src, a->Row(), fmt::format("{}: the axis has length 0", what));
    }
  }
  // A loop: following parents from some link comes back to it.
  for (const auto& [link, line] : ix.link) {
    std::set<std::string> seen{link};
    std::string at = link;
    for (auto it = ix.parent_of.find(at); it != ix.parent_of.end(); it = ix.parent_of.find(at)) {
      at = ends[it->second].first;
      if (!seen.insert(at).second)
        fail(src, ix.joint[it->second], fmt::format("joint '{}' closes a loop through link '{}'; a URDF robot is a tree",
                                                     it->second, at));
    }
  }
  // Drive data: <transmission><joint name/><actuator><drake:rotor_inertia value/><drake:gear_ratio value/>.
  for (const TiXmlElement* t = robot->FirstChildElement("transmission"); t; t = t->NextSiblingElement("transmission")) {
    const TiXmlElement* j = t->FirstChildElement("joint");
    const TiXmlElement* a = t->FirstChildElement("actuator");
    if (j == nullptr || a == nullptr || j->Attribute("name") == nullptr) continue;
    const TiXmlElement* ri = a->FirstChildElement("drake:rotor_inertia");
    if (ri == nullptr) continue;
    const std::string what = fmt::format("transmission of joint '{}'", j->Attribute("name"));
    const double J = required_number(src, ri, "value", what + " rotor_inertia");
    double G = 1.0;
    if (const TiXmlElement* g = a->FirstChildElement("drake:gear_ratio")) G = required_number(src, g, "value", what + " gear_ratio");
    if (J < 0.0) fail(src, ri->Row(), fmt::format("{}: expected a rotor inertia >= 0 kg m^2, found {}", what, J));
    ix.armature[j->Attribute("name")] = G * G * J;
  }
  return ix;
}

// ---- urdfdom -----------------------------------------------------------------------------------------------

/// Keeps urdfdom's messages (it reports through console_bridge) for the error text instead of stderr.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& text, const std::string& src, int robot_line) {
  static std::mutex mutex;  // console_bridge's handler is global
  std::lock_guard<std::mutex> lock(mutex);
  Capture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr m;
  try {
    m = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    capture.first_error = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!m)
    fail(src, robot_line, fmt::format("not a valid URDF robot: {}", capture.first_error.empty() ? "urdfdom refused it" : capture.first_error));
  return m;
}

P3 to_pose(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return P3{q.normalized().toRotationMatrix(), V3(p.position.x, p.position.y, p.position.z)};
}

const char* type_name(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

bool turns(const urdf::Joint& j) { return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS; }

/// A rigid body in world coordinates: mass, centre, inertia about the centre.
struct Body {
  double m = 0.0;
  V3 c = V3::Zero();
  M3 I = M3::Zero();
  void add(double m2, const V3& c2, const M3& I2) {
    if (m2 <= 0.0) return;
    const double mt = m + m2;
    const V3 ct = (m * c + m2 * c2) / mt;
    const V3 d1 = c - ct, d2 = c2 - ct;
    I = I - m * skew<double>(d1) * skew<double>(d1) + I2 - m2 * skew<double>(d2) * skew<double>(d2);
    m = mt;
    c = ct;
  }
};

/// Any unit vector normal to z.
V3 any_normal(const V3& z) {
  const V3 t = std::abs(z.x()) < 0.9 ? V3::UnitX() : V3::UnitY();
  return (t - t.dot(z) * z).normalized();
}

double angle_about(const V3& from, const V3& to, const V3& axis) { return std::atan2(from.cross(to).dot(axis), from.dot(to)); }

/// Rounds a value within 1e-15 of a multiple of 0 to 0 (DH rows read better without -1e-17).
double tidy(double v) { return std::abs(v) < 1e-15 ? 0.0 : v; }

}  // namespace

bool is_urdf_path(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".urdf";
}

UrdfModel parse_urdf(const std::string& text, const std::string& src, const UrdfOptions& opt) {
  yaml::check_text(text, src);  // names and notes end up in JSON, which holds only UTF-8; no control bytes
  check_xml_depth(text, src);
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) fail(src, std::max(doc.ErrorRow(), 1), fmt::format("XML error: {}", doc.ErrorDesc()));
  const XmlIndex ix = index_and_check(doc, src);
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(text, src, ix.robot_line);
  const auto joint_line = [&](const std::string& j) { auto it = ix.joint.find(j); return it == ix.joint.end() ? ix.robot_line : it->second; };
  const auto link_line = [&](const std::string& l) { auto it = ix.link.find(l); return it == ix.link.end() ? ix.robot_line : it->second; };

  UrdfModel result;
  std::vector<std::string>& notes = result.notes;
  const auto link_of = [&](const std::string& name, const char* role) -> urdf::LinkConstSharedPtr {
    urdf::LinkConstSharedPtr l = model->getLink(name);
    if (!l) fail(src, ix.robot_line, fmt::format("the chain's {}: no link named '{}' in the robot", role, name));
    return l;
  };
  const auto depth = [](urdf::LinkConstSharedPtr l) { int d = 0; for (; l->getParent(); l = l->getParent()) ++d; return d; };

  // The chain: root link, tip link, and the joints between them.
  urdf::LinkConstSharedPtr root = opt.root.empty() ? model->getRoot() : link_of(opt.root, "root");
  urdf::LinkConstSharedPtr tip;
  if (!opt.tip.empty()) {
    tip = link_of(opt.tip, "tip");
  } else {
    // The deepest turning joint's child; every turning joint below the root must lie above it.
    std::vector<urdf::JointConstSharedPtr> turning;
    std::function<void(const urdf::LinkConstSharedPtr&)> collect = [&](const urdf::LinkConstSharedPtr& l) {
      for (const auto& j : l->child_joints) {
        if (turns(*j)) turning.push_back(j);
        collect(model->getLink(j->child_link_name));
      }
    };
    collect(root);
    if (turning.empty()) fail(src, link_line(root->name), fmt::format("no revolute or continuous joint below link '{}'", root->name));
    const auto deepest = *std::max_element(turning.begin(), turning.end(), [&](const auto& a, const auto& b) {
      return depth(model->getLink(a->child_link_name)) < depth(model->getLink(b->child_link_name));
    });
    std::set<std::string> above;
    for (urdf::LinkConstSharedPtr l = model->getLink(deepest->child_link_name); l && l != root; l = l->getParent())
      if (l->parent_joint) above.insert(l->parent_joint->name);
    for (const auto& j : turning)
      if (!above.count(j->name))
        fail(src, joint_line(j->name),
             fmt::format("joint '{}' is not on the chain through joint '{}': the revolute joints do not form one chain; "
                         "name the chain's root and tip links (--urdf-root, --urdf-tip, or plant.urdf)",
                         j->name, deepest->name));
    tip = model->getLink(deepest->child_link_name);
    // Walk down fixed joints while there is exactly one.
    for (;;) {
      urdf::JointConstSharedPtr next;
      int fixed = 0;
      for (const auto& j : tip->child_joints)
        if (j->type == urdf::Joint::FIXED) { ++fixed; next = j; }
      if (fixed != 1) break;
      tip = model->getLink(next->child_link_name);
    }
  }
  std::vector<urdf::JointConstSharedPtr> path;  // root -> tip
  {
    urdf::LinkConstSharedPtr l = tip;
    for (; l && l != root; l = l->getParent()) path.push_back(l->parent_joint);
    if (!l) fail(src, link_line(tip->name), fmt::format("link '{}' (the chain's tip) is not below link '{}' (its root)", tip->name, root->name));
    std::reverse(path.begin(), path.end());
  }
  std::vector<urdf::JointConstSharedPtr> chain;
  for (const auto& j : path) {
    if (turns(*j)) {
      chain.push_back(j);
    } else if (j->type != urdf::Joint::FIXED) {
      fail(src, joint_line(j->name), fmt::format("joint '{}' on the chain from '{}' to '{}' is {}: ismc models chains of "
                                                  "revolute and continuous joints (fixed joints are folded)",
                                                  j->name, root->name, tip->name, type_name(j->type)));
    }
  }
  const int n = static_cast<int>(chain.size());
  if (n < kMinDof || n > kMaxDof)
    fail(src, link_line(tip->name), fmt::format("the chain from '{}' to '{}' has {} revolute joints; ismc models {} to {}",
                                                root->name, tip->name, n, kMinDof, kMaxDof));
  std::map<std::string, int> chain_index;
  for (int k = 0; k < n; ++k) chain_index[chain[static_cast<std::size_t>(k)]->name] = k;

  // World poses at q = 0 and the body each link moves with (-1: fixed to the root).
  std::map<std::string, P3> world;
  std::vector<Body> bodies(static_cast<std::size_t>(n));
  std::function<void(const urdf::LinkConstSharedPtr&, const P3&, int, const std::string&)> walk =
      [&](const urdf::LinkConstSharedPtr& l, const P3& T, int body, const std::string& via) {
        world[l->name] = T;
        if (l->inertial) {
          const urdf::Inertial& in = *l->inertial;
          const P3 Ti = T * to_pose(in.origin);
          M3 I;
          I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          if (body < 0) {
            if (l != root) notes.push_back(fmt::format("link '{}' ({} kg) does not move with any joint of the chain: left out", l->name, in.mass));
          } else {
            bodies[static_cast<std::size_t>(body)].add(in.mass, Ti.p, Ti.R * I * Ti.R.transpose());
            if (!via.empty())
              notes.push_back(fmt::format("link '{}' ({} kg) lumped into the body of joint '{}' ({})", l->name, in.mass,
                                          chain[static_cast<std::size_t>(body)]->name, via));
          }
        }
        for (const auto& j : l->child_joints) {
          const urdf::LinkConstSharedPtr c = model->getLink(j->child_link_name);
          const P3 Tc = T * to_pose(j->parent_to_joint_origin_transform);
          auto it = chain_index.find(j->name);
          if (it != chain_index.end()) {
            walk(c, Tc, it->second, "");
            continue;
          }
          std::string how = via.empty() ? "" : via + ", ";
          if (j->type == urdf::Joint::FIXED) {
            how += fmt::format("fixed joint '{}'", j->name);
          } else {
            how += fmt::format("{} joint '{}' locked at 0", type_name(j->type), j->name);
            notes.push_back(fmt::format("joint '{}' ({}) is off the chain: locked at its zero position", j->name, type_name(j->type)));
          }
          walk(c, Tc, body, how);
        }
      };
  walk(root, P3::identity(), -1, "");
  // Ancestors of the root (when a root is named) do not move either; nothing of them enters the model.

  // Joint axes at q = 0, in the root frame.
  std::vector<V3> o(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const urdf::Joint& j = *chain[static_cast<std::size_t>(k)];
    const P3 Tj = world.at(j.parent_link_name) * to_pose(j.parent_to_joint_origin_transform);
    const V3 axis(j.axis.x, j.axis.y, j.axis.z);  // not of length 0 (index_and_check); (1, 0, 0) when not given
    o[static_cast<std::size_t>(k)] = Tj.p;
    z[static_cast<std::size_t>(k)] = (Tj.R * axis).normalized();
  }

  // Modified DH frames (Craig): frame k on axis k, x_k along the common normal to axis k+1, origin out_k at its
  // foot; the normal from axis k-1 lands on axis k at in_k (the joint frame's origin).
  std::vector<V3> x(static_cast<std::size_t>(n)), in(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  std::vector<double> a(static_cast<std::size_t>(n), 0.0), alpha(static_cast<std::size_t>(n), 0.0);
  const auto at = [](std::vector<V3>& v, int k) -> V3& { return v[static_cast<std::size_t>(k)]; };
  const double eps = 1e-12;
  for (int k = 0; k + 1 < n; ++k) {
    const V3 &zk = at(z, k), &zn = at(z, k + 1), &ok = at(o, k), &on = at(o, k + 1);
    const V3 c = zk.cross(zn);
    V3 foot_k, foot_n;
    if (c.norm() > 1e-9) {
      const V3 w0 = ok - on;
      const double b = zk.dot(zn), d = zk.dot(w0), e = zn.dot(w0), den = 1.0 - b * b;
      foot_k = ok + ((b * e - d) / den) * zk;
      foot_n = on + ((e - b * d) / den) * zn;
      const V3 v = foot_n - foot_k;
      if (v.norm() > eps) {
        at(x, k) = v.normalized();
        a[static_cast<std::size_t>(k)] = v.norm();
      } else {
        at(x, k) = c.normalized();
      }
    } else {
      foot_k = k == 0 ? ok : at(in, k);
      V3 v = on - foot_k;
      v -= v.dot(zk) * zk;
      if (v.norm() > eps) {
        at(x, k) = v.normalized();
        a[static_cast<std::size_t>(k)] = v.norm();
      } else {
        at(x, k) = k == 0 ? any_normal(zk) : at(x, k - 1);
      }
      foot_n = foot_k + v;
    }
    at(out, k) = foot_k;
    at(in, k + 1) = foot_n;
    alpha[static_cast<std::size_t>(k)] = angle_about(zk, zn, at(x, k));
  }
  if (n == 1) {
    at(out, 0) = at(o, 0);
    at(x, 0) = any_normal(at(z, 0));
  } else {
    at(out, n - 1) = at(in, n - 1);
    at(x, n - 1) = at(x, n - 2);
  }
  at(in, 0) = at(out, 0);
  std::vector<P3> frame(static_cast<std::size_t>(n));  // DH link frame k at q = 0
  for (int k = 0; k < n; ++k) {
    // x_k is made exactly normal to z_k: between axes that are nearly but not quite parallel the common normal
    // is ill-conditioned, and x_k came out up to 4e-8 off normal (found by the urdf fuzz target), which left a
    // tool rotation the model format refuses (orthonormal within 1e-9).
    at(x, k) = (at(x, k) - at(x, k).dot(at(z, k)) * at(z, k)).normalized();
    M3 R;
    R.col(0) = at(x, k);
    R.col(2) = at(z, k);
    R.col(1) = at(z, k).cross(at(x, k));
    frame[static_cast<std::size_t>(k)] = P3{R, at(out, k)};
  }

  RobotDescription& r = result.robot;
  r.name = model->getName().empty() ? std::string("urdf") : model->getName();
  r.convention = DhConvention::modified;
  r.gravity = V3(0.0, 0.0, -9.81);
  r.base = frame[0];
  r.tool = frame[static_cast<std::size_t>(n - 1)].inverse() * world.at(tip->name);
  for (int k = 0; k < n; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const urdf::Joint& j = *chain[K];
    LinkParams<double> l;
    if (k > 0) {
      l.a = tidy(a[K - 1]);
      l.alpha = tidy(alpha[K - 1]);
      l.d = tidy((at(out, k) - at(in, k)).dot(at(z, k)));
      l.theta_offset = tidy(angle_about(at(x, k - 1), at(x, k), at(z, k)));
    }
    const P3& F = frame[K];
    const Body& b = bodies[K];
    l.mass = b.m;
    l.com = b.m > 0.0 ? V3(F.R.transpose() * (b.c - F.p)) : V3::Zero();
    l.inertia = F.R.transpose() * b.I * F.R;
    l.inertia = 0.5 * (l.inertia + l.inertia.transpose());
    if (j.type == urdf::Joint::REVOLUTE && j.limits) {
      if (!(j.limits->lower <= j.limits->upper))
        fail(src, joint_line(j.name), fmt::format("joint '{}': limit lower {} > upper {}", j.name, j.limits->lower, j.limits->upper));
      l.q_min = j.limits->lower;
      l.q_max = j.limits->upper;
    }
    if (j.limits && j.limits->velocity > 0.0) l.qd_limit = j.limits->velocity;
    if (opt.motors_from_limits) {
      if (!j.limits || !(j.limits->effort > 0.0) || !(j.limits->velocity > 0.0))
        fail(src, joint_line(j.name), fmt::format("joint '{}': the motor line of eq. (4.1) is read from <limit effort velocity>, "
                                                  "expected both > 0, found effort {} and velocity {}",
                                                  j.name, j.limits ? j.limits->effort : 0.0, j.limits ? j.limits->velocity : 0.0));
      l.stall_torque = j.limits->effort;
      l.no_load_speed = j.limits->velocity;
    }
    if (j.dynamics) {
      if (!(j.dynamics->damping >= 0.0) || !(j.dynamics->friction >= 0.0))
        fail(src, joint_line(j.name), fmt::format("joint '{}': expected damping and friction >= 0, found {} and {}", j.name,
                                                  j.dynamics->damping, j.dynamics->friction));
      l.viscous = j.dynamics->damping;
      l.coulomb = j.dynamics->friction;
    }
    if (auto it = ix.armature.find(j.name); it != ix.armature.end()) l.armature = it->second;
    LinkFault fault = check_link(l);
    if (fault == LinkFault::inertia_triangle) {
      // Kept as given, as published data sets have them (the Puma 560's link 3); the rest is checked.
      notes.push_back(fmt::format("the body moved by joint '{}' has principal moments that violate I1 + I2 >= I3: kept as given", j.name));
      LinkParams<double> rest = l;
      rest.inertia = M3::Zero();
      fault = check_link(rest);
    }
    if (const LinkFault f = fault; f != LinkFault::none)
      fail(src, joint_line(j.name), fmt::format("the body moved by joint '{}' has {}", j.name, to_string(f)));
    r.links.push_back(l);
  }
  // Every joint must move some inertia about its axis, or M(q) is singular.
  with_dof(n, [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    const Model<double, N> m(r.params<N>());
    Data<double, N> d(m);
    const VecN<double, N> q0 = VecN<double, N>::Zero();
    const MatN<double, N>& M = mass_matrix(m, d, q0);
    const double scale = std::max(M.diagonal().maxCoeff(), 1e-300);
    for (int k = 0; k < N; ++k)
      if (!(M(k, k) > 1e-12 * scale))
        fail(src, joint_line(chain[static_cast<std::size_t>(k)]->name),
             fmt::format("joint '{}' moves no mass or inertia about its axis (M is singular)", chain[static_cast<std::size_t>(k)]->name));
  });
  return result;
}

UrdfModel load_urdf(const std::string& path, const UrdfOptions& options) {
  return parse_urdf(yaml::read_text_file(path, "the URDF file"), path, options);
}

// ---- writing -------------------------------------------------------------------------------------------------

namespace {

std::string num(double v) { return fmt::format("{}", v == 0.0 ? 0.0 : v); }

std::string rpy_of(const M3& R) {
  double roll, pitch, yaw;
  const double cp = std::sqrt(R(2, 1) * R(2, 1) + R(2, 2) * R(2, 2));
  pitch = std::atan2(-R(2, 0), cp);
  if (cp > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return num(roll) + " " + num(pitch) + " " + num(yaw);
}

std::string origin(const P3& T) {
  return fmt::format("<origin xyz=\"{} {} {}\" rpy=\"{}\"/>", num(T.p.x()), num(T.p.y()), num(T.p.z()), rpy_of(T.R));
}

}  // namespace

std::string model_to_urdf(const RobotDescription& robot) {
  return with_dof(robot.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    const Model<double, N> m(robot.params<N>());
    std::string o = "<?xml version=\"1.0\"?>\n";
    o += "<!-- ismc model as URDF (docs/urdf.md). Gravity is not part of URDF: ismc reads it as -9.81 m/s^2 along z";
    o += fmt::format(" (this model's: {} {} {}). Armature is in the <transmission> elements. -->\n",
                     num(robot.gravity.x()), num(robot.gravity.y()), num(robot.gravity.z()));
    o += fmt::format("<robot name=\"{}\" xmlns:drake=\"http://drake.mit.edu\">\n", robot.name.empty() ? "ismc" : robot.name);
    o += "  <link name=\"world\"/>\n";
    // A body without mass carries no <inertial> (URDF's masses are > 0). The first joint's turns about a fixed
    // axis only, so its rotational inertia about that axis is the same as armature and is written as such.
    std::array<double, N> armature{};
    for (int i = 0; i < N; ++i) armature[static_cast<std::size_t>(i)] = m.link(i).armature;
    for (int i = 0; i < N; ++i) {
      const BodyInertia<double>& b = m.body(i);
      if (b.mass <= 0.0 && b.inertia_com.cwiseAbs().maxCoeff() > 0.0) {
        if (i != 0)
          throw InputError(ErrorKind::bad_file, fmt::format("{}: link {} has inertia but no mass, which URDF cannot hold",
                                                            robot.name, i + 1));
        armature[0] += b.inertia_com(2, 2);
      }
      const M3& I = b.inertia_com;
      o += fmt::format("  <link name=\"link{}\">\n", i + 1);
      if (b.mass > 0.0)
        o += fmt::format("    <inertial><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><mass value=\"{}\"/>"
                         "<inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>\n",
                         num(b.com.x()), num(b.com.y()), num(b.com.z()), num(b.mass), num(I(0, 0)), num(I(0, 1)),
                         num(I(0, 2)), num(I(1, 1)), num(I(1, 2)), num(I(2, 2)));
      o += "  </link>\n";
    }
    o += "  <link name=\"tool\"/>\n";
    for (int i = 0; i < N; ++i) {
      const LinkParams<double>& l = m.link(i);
      const bool limited = std::isfinite(l.q_min) && std::isfinite(l.q_max);
      const P3 T = m.fixed(i) * P3{rot_z<double>(l.theta_offset), V3::Zero()};
      o += fmt::format("  <joint name=\"joint{}\" type=\"{}\">\n", i + 1, limited ? "revolute" : "continuous");
      o += fmt::format("    <parent link=\"{}\"/><child link=\"link{}\"/>\n", i == 0 ? std::string("world") : fmt::format("link{}", i), i + 1);
      o += "    " + origin(T) + "<axis xyz=\"0 0 1\"/>\n";
      const double effort = l.has_motor() ? l.stall_torque : 0.0;
      const double velocity = l.has_motor() ? l.no_load_speed : (std::isfinite(l.qd_limit) ? l.qd_limit : 0.0);
      if (limited || effort > 0.0 || velocity > 0.0) {
        o += fmt::format("    <limit effort=\"{}\" velocity=\"{}\"", num(effort), num(velocity));
        if (limited) o += fmt::format(" lower=\"{}\" upper=\"{}\"", num(l.q_min), num(l.q_max));
        o += "/>\n";
      }
      if (l.viscous > 0.0 || l.coulomb > 0.0) o += fmt::format("    <dynamics damping=\"{}\" friction=\"{}\"/>\n", num(l.viscous), num(l.coulomb));
      o += "  </joint>\n";
    }
    o += fmt::format("  <joint name=\"tool_joint\" type=\"fixed\"><parent link=\"link{}\"/><child link=\"tool\"/>{}</joint>\n", N,
                     origin(m.tool_in_joint()));
    for (int i = 0; i < N; ++i)
      if (armature[static_cast<std::size_t>(i)] > 0.0)
        o += fmt::format("  <transmission name=\"drive{0}\"><type>transmission_interface/SimpleTransmission</type>"
                         "<joint name=\"joint{0}\"/><actuator name=\"motor{0}\"><drake:rotor_inertia value=\"{1}\"/>"
                         "<drake:gear_ratio value=\"1\"/></actuator></transmission>\n",
                         i + 1, num(armature[static_cast<std::size_t>(i)]));
    o += "</robot>\n";
    return o;
  });
}

}  // namespace ismc
