// Scenario files: reading and validation (docs/scenario-format.md); the reference is built by
// scenario_reference.cpp.
#include "ismc/io/scenario.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/memory_budget.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/io/urdf_model.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/model/dispatch.hpp"
#include "ismc/trajectory/paper_6r.hpp"
#include "scenario_internal.hpp"

namespace ismc {

long Scenario::expected_samples() const noexcept {
  return static_cast<long>(std::ceil(duration_s / period_s - 1e-9)) + 1;
}

namespace {

/// The largest run `sim` may ask for, in RK4 plant steps (samples times steps per period): about an hour on one
/// core of the machine of docs/PERFORMANCE.md.
constexpr double kMaxPlantSteps = 1e9;
/// The smallest Dormand-Prince relative tolerance: 100 times the double precision epsilon.
constexpr double kMinRtol = 100 * 2.220446049250313e-16;

using yaml::Field;
using scenario_detail::TrajKind;
using scenario_detail::TrajSpec;
using scenario_detail::build_reference;

// ---- overrides and the key registry -----------------------------------------------------------------------

struct Override {
  std::string text;  // the whole "key=value"
  Field field;
  bool used = false;
};

/// State shared by all nodes of one parse: the --set overrides (by dotted key) and, for every mapping visited,
/// the keys it admits (to refuse an override of an unknown key with the list of known ones).
struct Registry {
  std::map<std::string, Override> overrides;
  std::map<std::string, std::vector<std::string>> allowed;
  /// Where each dotted path that was read is given: "file:line", "--set key=value", or where it would go.
  std::map<std::string, std::string> where;
};

std::string join_keys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

/// A possibly absent value of the scenario at a dotted path: the override of that path if one was given,
/// otherwise the file's value. anchor is the nearest present field, where a missing value is reported.
class Node {
 public:
  Node(Registry* reg, std::string path, std::optional<Field> field, Field anchor)
      : reg_(reg), path_(std::move(path)), field_(std::move(field)), anchor_(std::move(anchor)) {}

  bool present() const noexcept { return field_.has_value() && !field_->is_null(); }
  const Field& field() const { return *field_; }
  const std::string& path() const noexcept { return path_; }

  /// The value itself; a missing one is refused ("expected <what>, found none").
  const Field& require(std::string_view what) const {
    if (!present()) missing(what);
    return *field_;
  }

  [[noreturn]] void missing(std::string_view what) const {
    const int line = field_ ? field_->line() : anchor_.line();
    Field(anchor_.node(), std::make_shared<const std::string>(anchor_.source()), path_, line).fail(what, "none");
  }

  Node child(std::string_view key) const {
    const std::string p = child_path(path_, key);
    if (auto it = reg_->overrides.find(p); it != reg_->overrides.end()) {
      it->second.used = true;
      reg_->where[p] = "--set " + it->second.text;
      return Node(reg_, p, it->second.field, it->second.field);
    }
    if (present()) {
      if (!field_->is_map()) field_->fail("a mapping");
      if (std::optional<Field> c = field_->get(key)) return record(Node(reg_, p, *c, *c));
      return record(Node(reg_, p, std::nullopt, *field_));
    }
    return record(Node(reg_, p, std::nullopt, field_ ? *field_ : anchor_));
  }

  /// Declares the keys this mapping admits; refuses a non-mapping, unknown and repeated keys.
  void keys(const std::vector<std::string>& allowed, std::string_view what) const {
    reg_->allowed[path_] = allowed;
    if (!present()) return;
    const Field& f = *field_;
    if (!f.is_map()) f.fail(what);
    std::map<std::string, int> seen;
    for (const auto& kv : f.node()) {
      if (!kv.first.IsScalar()) f.fail("keys that are names", "a key that is not a name");
      const std::string& k = kv.first.Scalar();
      const int line = kv.first.Mark().is_null() ? f.line() : kv.first.Mark().line + 1;
      const Field at(kv.second, std::make_shared<const std::string>(f.source()), child_path(f.path(), k), line);
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        at.fail("one of the keys " + join_keys(allowed), fmt::format("the unknown key '{}'", k));
      if (const auto [pos, inserted] = seen.emplace(k, line); !inserted)
        at.fail("each key once", fmt::format("'{}' again (first on line {})", k, pos->second));
    }
  }

 private:
  /// Notes where n's value is given (its key's line) or, absent, the line of the nearest mapping that is.
  static Node record(Node n) {
    const Field& at = n.field_ ? *n.field_ : n.anchor_;
    n.reg_->where[n.path_] = at.line() > 0 ? fmt::format("{}:{}", at.source(), at.line()) : at.source();
    return n;
  }

  Registry* reg_;
  std::string path_;
  std::optional<Field> field_;
  Field anchor_;
};

void parse_overrides(const std::vector<std::string>& texts, Registry& reg) {
  for (const std::string& text : texts) {
    const std::size_t eq = text.find('=');
    const std::string key = eq == std::string::npos ? text : text.substr(0, eq);
    bool good_key = eq != std::string::npos && !key.empty() && key.front() != '.' && key.back() != '.' &&
                    key.find("..") == std::string::npos;
    for (char c : key) good_key = good_key && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
    if (!good_key)
      throw InputError(ErrorKind::usage, fmt::format("--set {}: expected key=value with a dotted key (for example "
                                                     "plant.payload.mass=0.5), found '{}'",
                                                     text, text));
    const std::string source = "--set " + text;
    const std::string value = text.substr(eq + 1);
    if (value.find_first_not_of(" \t") == std::string::npos)
      throw InputError(ErrorKind::usage, fmt::format("--set {}: expected a value after '=' (null or ~ for an empty "
                                                     "one), found none",
                                                     text));
    const Field parsed = yaml::parse(value, source);
    reg.overrides.insert_or_assign(
        key, Override{text, Field(parsed.node(), std::make_shared<const std::string>(source), key, 0), false});
  }
}

void refuse_unused_overrides(const Registry& reg) {
  for (const auto& [key, ov] : reg.overrides) {
    if (ov.used) continue;
    // The deepest mapping that was read on the way to this key.
    std::string parent = key;
    std::string leaf;
    while (true) {
      const std::size_t dot = parent.rfind('.');
      leaf = dot == std::string::npos ? parent : parent.substr(dot + 1);
      parent = dot == std::string::npos ? std::string() : parent.substr(0, dot);
      if (reg.allowed.count(parent) != 0 || parent.empty()) break;
    }
    const Field at(ov.field.node(), std::make_shared<const std::string>("--set " + ov.text), key, 0);
    const auto it = reg.allowed.find(parent);
    const std::string where = parent.empty() ? std::string("the top level") : parent;
    if (it == reg.allowed.end())
      at.fail("a key of the scenario", fmt::format("the unknown key '{}'", key));
    const std::vector<std::string>& keys = it->second;
    if (std::find(keys.begin(), keys.end(), leaf) == keys.end())
      at.fail(fmt::format("one of the keys {} (of {})", join_keys(keys), where),
              fmt::format("the unknown key '{}'", leaf));
    at.fail(fmt::format("a key of the scenario, but {} takes no keys below it", child_path(parent, leaf)),
            fmt::format("the key '{}'", key));
  }
}

// ---- values ------------------------------------------------------------------------------------------------

std::string range_text(double lo, bool lo_open, double hi, std::string_view unit) {
  std::string u = unit.empty() || unit == "1" ? std::string() : " " + std::string(unit);
  return fmt::format("a number in {}{}, {}]{}", lo_open ? "(" : "[", yaml::format_number(lo), yaml::format_number(hi),
                     u);
}

Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

/// Per-joint values: a list of n numbers, or one number for all joints.
Eigen::VectorXd joints(const Field& f, int n) { return to_eigen(f.numbers_or_scalar(static_cast<std::size_t>(n))); }

Eigen::VectorXd joints_or(const Node& node, int n, double fallback) {
  return node.present() ? joints(node.field(), n) : Eigen::VectorXd::Constant(n, fallback);
}

Vec3<double> point(const Field& f) { return f.vec<3>(); }

double number_or(const Node& node, double fallback) { return node.present() ? node.field().number() : fallback; }
double positive_or(const Node& node, double fallback, std::string_view unit) {
  return node.present() ? node.field().positive(unit) : fallback;
}
double nonnegative_or(const Node& node, double fallback, std::string_view unit) {
  return node.present() ? node.field().nonnegative(unit) : fallback;
}
bool bool_or(const Node& node, bool fallback) { return node.present() ? node.field().boolean() : fallback; }

std::string fmt_vec(const Eigen::VectorXd& v) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::format("{:.6g}", v(i));
  return s + ")";
}

/// Per-joint angles that must lie inside the joint limits.
Eigen::VectorXd joint_angles(const Field& f, const RobotDescription& robot) {
  const int n = robot.dof();
  const Eigen::VectorXd q = joints(f, n);
  for (int i = 0; i < n; ++i) {
    const LinkParams<double>& l = robot.links[static_cast<std::size_t>(i)];
    if (q(i) < l.q_min || q(i) > l.q_max) {
      const Field at = f.is_list() ? f.elements(static_cast<std::size_t>(n), "numbers")[static_cast<std::size_t>(i)] : f;
      at.fail(fmt::format("an angle inside joint {}'s limits [{:.6g}, {:.6g}] rad", i + 1, l.q_min, l.q_max),
              yaml::format_number(q(i)));
    }
  }
  return q;
}

Payload<double> read_payload(const Node& node, const Payload<double>& fallback) {
  node.keys({"mass", "com"}, "a mapping with mass (kg) and com ([x, y, z] m in the last link frame)");
  Payload<double> p = fallback;
  if (const Node m = node.child("mass"); m.present()) p.mass = m.field().nonnegative("kg");
  if (const Node c = node.child("com"); c.present()) p.com = point(c.field());
  return p;
}

// ---- controller -------------------------------------------------------------------------------------------

template <typename P>
void read_controller_params(const Node& ctl, int n, std::vector<ControllerSetting>& out) {
  std::vector<std::string> keys = {"type", "nominal_payload"};
  for (const auto& d : P::table()) keys.emplace_back(d.name);
  ctl.keys(keys, "a mapping of controller settings");
  for (const auto& d : P::table()) {
    const Node c = ctl.child(d.name);
    if (!c.present()) continue;
    const Field& f = c.field();
    // A choice row (control/params.hpp) is named by its options, a number row by a value in its range.
    std::string options;
    for (int i = 0; d.choices != nullptr && d.choices[i] != nullptr; ++i)
      options += fmt::format("{}{}", i == 0 ? "" : " or ", d.choices[i]);
    const auto check = [&d, &options](const Field& e) {
      if (d.choices != nullptr) {
        double v = 0.0;
        if (!e.is_scalar() || !d.find_choice(e.string(), v)) e.fail(options);
        return v;
      }
      const double v = e.number();
      if (!d.admits(v)) e.fail(range_text(d.min, d.min_open, d.max, d.unit), yaml::format_number(v));
      return v;
    };
    const char* what = d.choices != nullptr ? "names" : "numbers";
    std::vector<double> values;
    if (f.is_scalar()) {
      values.assign(static_cast<std::size_t>(n), check(f));
    } else {
      if (!f.is_list()) f.fail(fmt::format("a {} or a list of {} {}", d.choices != nullptr ? options : "number", n, what));
      for (const Field& e : f.elements(static_cast<std::size_t>(n), what)) values.push_back(check(e));
    }
    out.push_back(ControllerSetting{d.name, std::move(values)});
  }
  // Conditions between parameters (Params::check() beyond the ranges: super-twisting's Moreno-Osorio bound on
  // k2, adaptive SMC's mu <= k0 <= k_max), per joint, with the defaults where the file gives none. Refused at
  // the offending parameter's line if the file gives it, else at the controller's.
  for (int j = 0; j < n; ++j) {
    P p;
    for (const ControllerSetting& s : out)
      if (!set_param(p, s.name, 0, s.values[static_cast<std::size_t>(j)]).ok()) return;  // reported above
    const ParamCheck c = p.check();
    if (c.ok()) continue;
    const Node at = ctl.child(c.name != nullptr ? c.name : "type");
    const Field& f = at.present() ? at.field() : ctl.field();
    f.fail(fmt::format("{} of joint {}: {}", c.name, j + 1, range_text(c.min, c.min_open, c.max, c.unit)),
           yaml::format_number(c.value));
  }
}

// ---- trajectory -------------------------------------------------------------------------------------------


void read_diff_ik(const Node& node, double period, TrajSpec& t) {
  node.keys({"clik_gain", "damping", "singular_threshold", "max_damping", "null_space", "null_space_gain",
             "max_position_error", "start_tolerance", "enforce_joint_limits"},
            "a mapping of differential-IK options");
  DiffIkOptions<double>& o = t.dik;
  const auto gain = [period](const Node& n, double fallback) {
    if (!n.present()) return fallback;
    const double k = n.field().nonnegative("1/s");
    if (!(k * period < 2.0))
      n.field().fail(fmt::format("a gain below 2 / sim.period = {:.6g} 1/s (stability of the integration)", 2.0 / period),
                     yaml::format_number(k));
    return k;
  };
  o.clik_gain = gain(node.child("clik_gain"), o.clik_gain);
  o.damping = nonnegative_or(node.child("damping"), o.damping, "m");
  o.singular_threshold = nonnegative_or(node.child("singular_threshold"), o.singular_threshold, "m");
  o.max_damping = nonnegative_or(node.child("max_damping"), o.max_damping, "m");
  if (const Node ns = node.child("null_space"); ns.present())
    o.null_space = ns.field().choice({"none", "toward_start"}) == "none" ? NullSpaceMotion::none
                                                                         : NullSpaceMotion::toward_start;
  o.null_space_gain = gain(node.child("null_space_gain"), o.null_space_gain);
  o.max_position_error = positive_or(node.child("max_position_error"), o.max_position_error, "m");
  o.start_tolerance = nonnegative_or(node.child("start_tolerance"), o.start_tolerance, "m");
  o.enforce_joint_limits = bool_or(node.child("enforce_joint_limits"), o.enforce_joint_limits);
  if (node.present()) t.dik_field = node.field();
}

/// Reads one trajectory section into a TrajSpec: the keys every type shares, then one method per type.
class TrajectoryReader {
 public:
  TrajectoryReader(const Node& node, const RobotDescription& robot, double period, const Field& section,
                   const std::string& type)
      : node_(node), robot_(robot), period_(period), n_(robot.dof()), t_(section),
        what_(fmt::format("a mapping of {} settings", type)) {
    t_.type = type;
  }

  TrajSpec read() {
    const std::string& type = t_.type;
    if (type == "joint_quintic") {
      joint_quintic();
    } else if (type == "ptp") {
      ptp();
    } else if (type == "cartesian_polynomial") {
      polynomial();
    } else if (type == "line") {
      line();
    } else {
      circle();
    }
    if (t_.ik_seed.size() == 0) t_.ik_seed = Eigen::VectorXd::Zero(n_);
    return t_;
  }

 private:
  /// The allowed keys: the shared ones, the type's, and the Cartesian start's for a Cartesian path.
  void keys(const std::vector<std::string>& own, bool cartesian) const {
    std::vector<std::string> k = {"type", "initial_q", "initial_qd"};
    k.insert(k.end(), own.begin(), own.end());
    if (cartesian) k.insert(k.end(), {"start_q", "ik_seed", "ik_seed_azimuth", "diff_ik"});
    node_.keys(k, what_);
  }
  double duration(const Node& d, std::optional<double> fallback) const {
    if (!d.present() && fallback) return *fallback;
    return d.require("the motion's duration (s)").positive("s");
  }
  /// The settings of a Cartesian path's joint start: the IK seed, start_q, differential IK.
  void cartesian_start() {
    if (const Node s = node_.child("ik_seed"); s.present()) {
      t_.ik_seed = joint_angles(s.field(), robot_);
      t_.seed_given = true;
    }
    t_.seed_azimuth = bool_or(node_.child("ik_seed_azimuth"), false);
    if (const Node s = node_.child("start_q"); s.present()) {
      t_.start_q = joint_angles(s.field(), robot_);
      t_.start_q_field = s.field();
    }
    read_diff_ik(node_.child("diff_ik"), period_, t_);
  }

  void joint_quintic() {
    t_.kind = TrajKind::joint_quintic;
    keys({"q_start", "q_end", "duration"}, false);
    const Node qs = node_.child("q_start");
    const Node q0 = qs.present() ? qs : node_.child("initial_q");
    t_.q_start =
        joint_angles(q0.present() ? q0.field() : qs.require(fmt::format("a list of {} angles (rad)", n_)), robot_);
    t_.q_end = joint_angles(node_.child("q_end").require(fmt::format("a list of {} angles (rad)", n_)), robot_);
    t_.duration = duration(node_.child("duration"), std::nullopt);
  }

  void ptp() {
    t_.kind = TrajKind::ptp;
    keys({"from", "to", "duration", "interpolation"}, true);
    t_.from = paper::ptp_point_a<double>();
    t_.to = paper::ptp_point_b<double>();
    if (const Node f = node_.child("from"); f.present()) {
      t_.from = point(f.field());
      t_.from_field = f.field();
    }
    if (const Node f = node_.child("to"); f.present()) {
      t_.to = point(f.field());
      t_.to_field = f.field();
    }
    t_.duration = duration(node_.child("duration"), paper::ptp_duration_s<double>);
    if (const Node i = node_.child("interpolation"); i.present())
      t_.ptp_line = i.field().choice({"joint", "line"}) == "line";
    cartesian_start();
    if (t_.start_q && !t_.ptp_line)
      t_.start_q_field->fail("no start_q with interpolation: joint (the start is IK of 'from')", "start_q");
  }

  void polynomial() {
    t_.kind = TrajKind::polynomial;
    keys({"coefficients", "duration", "paper_6r_tracking"}, true);
    t_.paper_tracking = bool_or(node_.child("paper_6r_tracking"), false);
    const Node c = node_.child("coefficients");
    const Node d = node_.child("duration");
    if (t_.paper_tracking) {
      if (c.present()) c.field().fail("no coefficients with paper_6r_tracking: true", "coefficients");
      const PolynomialPath<double> p = paper::tracking_path<double>();
      t_.coefficients = p.coefficients();
      t_.duration = d.present() ? d.field().positive("s") : p.duration();
    } else {
      c.keys({"x", "y", "z"}, "a mapping of x, y, z coefficient lists (ascending powers of t, SI units)");
      const char* axes[3] = {"x", "y", "z"};
      for (std::size_t j = 0; j < 3; ++j) {
        const Node a = c.child(axes[j]);
        const Field& f =
            a.require(fmt::format("a list of 1 to {} coefficients", PolynomialPath<double>::kMaxDegree + 1));
        const std::vector<Field> el =
            f.elements(1, PolynomialPath<double>::kMaxDegree + 1, "coefficients (ascending powers of t)");
        for (std::size_t k = 0; k < el.size(); ++k) t_.coefficients[j][k] = el[k].number();
      }
      t_.duration = duration(d, std::nullopt);
    }
    cartesian_start();
  }

  void line() {
    t_.kind = TrajKind::line;
    keys({"from", "to", "duration"}, true);
    const Node f = node_.child("from"), g = node_.child("to");
    t_.from = point(f.require("a point [x, y, z] (m)"));
    t_.to = point(g.require("a point [x, y, z] (m)"));
    t_.from_field = f.field();
    t_.to_field = g.field();
    t_.duration = duration(node_.child("duration"), std::nullopt);
    cartesian_start();
  }

  void circle() {
    t_.kind = TrajKind::circle;
    keys({"centre", "radius", "normal", "start_angle", "period", "ramp", "stop"}, true);
    CircleParams<double>& c = t_.circle;
    c.centre = point(node_.child("centre").require("the centre [x, y, z] (m)"));
    c.radius = node_.child("radius").require("the radius (m)").positive("m");
    if (const Node nn = node_.child("normal"); nn.present()) {
      c.normal = point(nn.field());
      if (!(c.normal.norm() > 0.0)) nn.field().fail("a non-zero normal vector", "[0, 0, 0]");
    }
    c.start_angle = number_or(node_.child("start_angle"), 0.0);
    c.period_s = node_.child("period").require("the period of one revolution (s)").positive("s");
    c.ramp_s = nonnegative_or(node_.child("ramp"), 0.0, "s");
    if (const Node st = node_.child("stop"); st.present()) {
      c.stop_s = st.field().positive("s");
      if (!(c.stop_s >= 2.0 * c.ramp_s))
        st.field().fail(fmt::format("a stop time >= 2 ramp = {:.6g} s", 2.0 * c.ramp_s), yaml::format_number(c.stop_s));
      t_.duration = c.stop_s;
    }
    cartesian_start();
  }

  const Node& node_;
  const RobotDescription& robot_;
  double period_;
  int n_;
  TrajSpec t_;
  std::string what_;
};

TrajSpec read_trajectory(const Node& node, const RobotDescription& robot, double period) {
  const Field& section = node.require("a mapping with the trajectory's type and its settings");
  const std::string type = node.child("type")
                               .require("one of joint_quintic, ptp, cartesian_polynomial, line, circle")
                               .choice({"joint_quintic", "ptp", "cartesian_polynomial", "line", "circle"});
  return TrajectoryReader(node, robot, period, section, type).read();
}

// ---- the document -----------------------------------------------------------------------------------------

std::string stem_of(const std::string& source) {
  const std::filesystem::path p(source);
  std::string s = p.stem().string();
  return s.empty() ? std::string("scenario") : s;
}

/// plant.urdf: which chain of a URDF model file becomes the model (io/urdf_model.hpp).
UrdfOptions read_urdf_options(const Node& node) {
  UrdfOptions o;
  node.keys({"root", "tip", "motors_from_limits"}, "a mapping with root, tip and motors_from_limits");
  if (const Node r = node.child("root"); r.present()) o.root = r.field().string();
  if (const Node t = node.child("tip"); t.present()) o.tip = t.field().string();
  o.motors_from_limits = bool_or(node.child("motors_from_limits"), false);
  return o;
}

RobotDescription read_plant_model(const Node& node, const Node& urdf, const std::string& base_dir,
                                  std::string& model_name) {
  const Field& f = node.require("a built-in model name, a model file, a URDF file or a model mapping");
  if (f.is_map()) {
    if (urdf.present()) urdf.field().fail("no plant.urdf: it applies to a URDF model (a .urdf file)", "plant.urdf");
    model_name = "<embedded>";
    return read_model(f, "embedded");
  }
  const std::string s = f.string();
  model_name = s;
  if (std::optional<RobotDescription> m = builtin_model(s)) {
    if (urdf.present()) urdf.field().fail("no plant.urdf: it applies to a URDF model (a .urdf file)", "plant.urdf");
    return *m;
  }
  std::filesystem::path p(s);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    std::string names;
    for (const std::string& nm : builtin_model_names()) names += (names.empty() ? "" : ", ") + nm;
    f.fail(fmt::format("a built-in model ({}) or a model file", names),
           fmt::format("'{}', which is neither (no file {})", s, p.string()));
  }
  if (is_urdf_path(p.string())) return load_urdf(p.string(), read_urdf_options(urdf)).robot;
  if (urdf.present()) urdf.field().fail("no plant.urdf: it applies to a URDF model (a .urdf file)", "plant.urdf");
  return load_model_file(p.string());
}

/// The default rules of the robust speed estimators (docs/scenario-format.md, "Speed estimators").
struct EstimatorRule {
  /// The acceleration bound of joint i when sensors.accel_max is not given: the reference's largest
  /// |qdd_d,i| times kAccelMargin (the closed loop's own tracking acceleration comes on top of the
  /// reference's), at least kAccelFloor (a joint the reference holds still still moves under disturbance).
  static constexpr double kAccelMargin = 2.0;
  static constexpr double kAccelFloor = 1.0;  // rad/s^2
  Eigen::VectorXd accel_bound(const Eigen::VectorXd& qdd_max) const {
    return (kAccelMargin * qdd_max).cwiseMax(kAccelFloor);
  }
  /// The largest acceleration joint i can physically have, as a floor of Levant's a_max: with a gearmotor of eq. (4.1)
  /// and a reflected rotor inertia, u_s / armature (= w_nl / tau_m: the motor at stall torque driving its
  /// own rotor alone; the link's inertia only lowers it). Without motor data the drive bounds nothing, and
  /// the floor comes from the converter: eps / T^2 with eps its half quantum, the L at which the sampling
  /// and the noise terms of Livne and Levant's bound are equal (rho = T = (eps / L)^(1/2)); a smaller L
  /// than this buys accuracy only if the closed loop keeps its accelerations below it, which a stiff law
  /// fed by the converter's steps does not.
  double drive_bound(const LinkParams<double>& link, double quantum, double T) const {
    if (link.has_motor() && link.armature > 0.0) return link.stall_torque / link.armature;
    return 0.5 * quantum / (T * T);
  }
  /// Order 1: L bounds |q''|, so L = a_max.
  Eigen::VectorXd levant_L1(const Eigen::VectorXd& a_max) const { return a_max; }
  /// Order 2: L bounds the jerk: the reference's largest jerk times the margin, at least a_max times
  /// kJerkRate (1/s).
  static constexpr double kJerkRate = 10.0;
  Eigen::VectorXd levant_L2(const Eigen::VectorXd& a_max, const Eigen::VectorXd& jerk_max) const {
    return (kAccelMargin * jerk_max).cwiseMax(kJerkRate * a_max);
  }
  /// Kalata's gains for a white piecewise-constant acceleration of deviation a_max and the converter's
  /// rounding noise, sigma_v = quantum / sqrt(12): Lambda = a_max T^2 / sigma_v.
  drive::AlphaBetaGains alpha_beta(double a_max, double quantum, double T) const {
    return drive::kalata_gains(a_max * T * T / (quantum / std::sqrt(12.0)));
  }
};

/// Per-joint values (a number or a list of n), each checked by `ok` against `expected`.
template <typename Ok>
Eigen::VectorXd checked_joints(const Field& f, int n, std::string_view expected, Ok&& ok) {
  const auto check = [&](const Field& e) {
    const double v = e.number();
    if (!ok(v)) e.fail(expected, yaml::format_number(v));
    return v;
  };
  Eigen::VectorXd out(n);
  if (f.is_scalar()) {
    out.setConstant(check(f));
  } else {
    if (!f.is_list()) f.fail(fmt::format("a number or a list of {} numbers", n));
    const std::vector<Field> el = f.elements(static_cast<std::size_t>(n), "numbers");
    for (int i = 0; i < n; ++i) out(i) = check(el[static_cast<std::size_t>(i)]);
  }
  return out;
}

/// sensors.levant: {order, L, lambda, discretization}; L and the lambdas keep their defaults when not given
/// (L then comes from the default rule, resolve_estimators); the discretisation is explicit unless given.
void read_levant(const Node& node, int n, ScenarioSensors& s) {
  node.keys({"order", "L", "lambda", "discretization"},
            "a mapping of Levant differentiator settings (order, L, lambda, discretization)");
  if (const Node o = node.child("order"); o.present()) {
    const long long k = o.field().integer();
    if (k != 1 && k != 2) o.field().fail("1 (speed) or 2 (speed and acceleration)", std::to_string(k));
    s.levant_order = static_cast<int>(k);
  }
  if (const Node d = node.child("discretization"); d.present()) {
    const Field& f = d.field();
    const std::string t = f.is_scalar() ? f.string() : std::string();
    if (t == "explicit") {
      s.levant_discretization = drive::LevantDiscretization::explicit_euler;
    } else if (t == "implicit") {
      if (s.levant_order != 1)
        f.fail("explicit (the implicit discretisation is of order 1 only)", "implicit with order 2");
      s.levant_discretization = drive::LevantDiscretization::implicit_euler;
    } else {
      f.fail("explicit (Livne and Levant's) or implicit (backward Euler, order 1)");
    }
  }
  if (const Node l = node.child("L"); l.present()) {
    s.levant_L = checked_joints(l.field(), n,
                                s.levant_order == 1 ? "a Lipschitz constant > 0 rad/s^2 (a bound on |q''|)"
                                                    : "a Lipschitz constant > 0 rad/s^3 (a bound on |q'''|)",
                                [](double v) { return v > 0.0 && std::isfinite(v); });
    s.levant_L_given = true;
  }
  if (const Node l = node.child("lambda"); l.present()) {
    const Field& f = l.field();
    const std::size_t m = static_cast<std::size_t>(s.levant_order) + 1;
    const std::string what = s.levant_order == 1 ? "numbers [lambda_1, lambda_0] (Levant's: [1.5, 1.1])"
                                                 : "numbers [lambda_2, lambda_1, lambda_0] (Levant's: [2, 1.5, 1.1])";
    if (!f.is_list()) f.fail(fmt::format("a list of {} {}", m, what));
    const std::vector<Field> el = f.elements(m, what);
    for (std::size_t j = 0; j < m; ++j) {
      const double v = el[j].number();
      if (!(v > 0.0) || !std::isfinite(v)) el[j].fail("a number > 0", yaml::format_number(v));
      s.levant_lambda[m - 1 - j] = v;  // the file lists them from the highest, as Levant writes them
    }
  }
}

/// sensors.alpha_beta: {alpha, beta}, both or neither (then Kalata's gains from sensors.accel_max and the
/// converter's quantum, resolve_estimators).
void read_alpha_beta(const Node& node, int n, ScenarioSensors& s) {
  node.keys({"alpha", "beta"}, "a mapping with the alpha-beta gains alpha and beta");
  const Node a = node.child("alpha"), b = node.child("beta");
  if (a.present() != b.present())
    (a.present() ? b : a).missing("alpha and beta together (or neither: Kalata's gains from sensors.accel_max)");
  if (!a.present()) return;
  s.alpha = checked_joints(a.field(), n, "a number in (0, 2)", [](double v) { return v > 0.0 && v < 2.0; });
  const Field& f = b.field();
  s.beta = checked_joints(f, n, "a number > 0", [](double v) { return v > 0.0 && std::isfinite(v); });
  for (int i = 0; i < n; ++i)
    if (!(s.beta(i) < 4.0 - 2.0 * s.alpha(i)))
      f.fail(fmt::format("a beta below 4 - 2 alpha = {:.6g} for joint {} (the filter's stability triangle)",
                         4.0 - 2.0 * s.alpha(i), i + 1),
             yaml::format_number(s.beta(i)));
  s.alpha_beta_given = true;
}

void read_sensors(const Node& node, int n, ScenarioSensors& s) {
  node.keys({"quantize", "adc_bits", "range", "velocity", "levant", "alpha_beta", "accel_max", "lowpass_hz",
             "delay_samples"},
            "a mapping of sensor settings");
  s.quantize = bool_or(node.child("quantize"), false);
  if (const Node b = node.child("adc_bits"); b.present()) {
    const long long bits = b.field().integer();
    if (bits < 1 || bits > 24) b.field().fail("an integer from 1 to 24", std::to_string(bits));
    s.adc_bits = static_cast<int>(bits);
  }
  constexpr double pi = 3.14159265358979323846;
  s.range_min = Eigen::VectorXd::Constant(n, -pi);
  s.range_max = Eigen::VectorXd::Constant(n, pi);
  if (const Node r = node.child("range"); r.present()) {
    const Field& f = r.field();
    const auto pair = [](const Field& e) {
      const std::vector<double> v = e.numbers(2);
      if (!(v[1] > v[0])) e.fail("[low, high] with high > low (rad)", fmt::format("[{}, {}]", v[0], v[1]));
      return v;
    };
    if (f.is_list() && f.node().size() > 0 && f.node()[0].IsSequence()) {
      const std::vector<Field> el = f.elements(static_cast<std::size_t>(n), "[low, high] pairs (rad)");
      for (int i = 0; i < n; ++i) {
        const std::vector<double> v = pair(el[static_cast<std::size_t>(i)]);
        s.range_min(i) = v[0];
        s.range_max(i) = v[1];
      }
    } else {
      const std::vector<double> v = pair(f);
      s.range_min.setConstant(v[0]);
      s.range_max.setConstant(v[1]);
    }
  }
  if (const Node v = node.child("velocity"); v.present()) {
    const Field& f = v.field();
    const std::string t = f.is_scalar() ? f.string() : std::string();
    if (t == "difference") {
      s.velocity = drive::SpeedMode::difference;
    } else if (t == "true" || t == "True" || t == "TRUE") {
      s.velocity = drive::SpeedMode::measured;
    } else if (t == "levant") {
      s.velocity = drive::SpeedMode::levant;
    } else if (t == "alpha_beta") {
      s.velocity = drive::SpeedMode::alpha_beta;
    } else {
      f.fail("true (the true joint speed), difference (angle difference over the period), levant (Levant's "
             "robust exact differentiator of the angles) or alpha_beta (the alpha-beta filter of the angles)");
    }
  }
  const auto only_with = [&](const Node& sub, drive::SpeedMode m) {
    if (sub.present() && s.velocity != m)
      sub.field().fail(fmt::format("{} settings only with velocity: {}", sub.path(), drive::to_string(m)),
                       fmt::format("velocity: {}", drive::to_string(s.velocity)));
  };
  const Node lev = node.child("levant"), ab = node.child("alpha_beta");
  only_with(lev, drive::SpeedMode::levant);
  only_with(ab, drive::SpeedMode::alpha_beta);
  read_levant(lev, n, s);
  read_alpha_beta(ab, n, s);
  if (const Node a = node.child("accel_max"); a.present()) {
    s.accel_max = checked_joints(a.field(), n, "an acceleration bound > 0 rad/s^2",
                                 [](double v) { return v > 0.0 && std::isfinite(v); });
    s.accel_max_given = true;
  }
  s.lowpass_hz = nonnegative_or(node.child("lowpass_hz"), 0.0, "Hz");
  if (const Node d = node.child("delay_samples"); d.present()) {
    const long long k = d.field().integer();
    if (k != 0 && k != 1) d.field().fail("0 or 1", std::to_string(k));
    s.delay_samples = static_cast<int>(k);
  }
}

/// The default rules of the robust speed estimators (docs/scenario-format.md, "Speed estimators"), once the
/// reference is built: the acceleration bound a_max (sensors.accel_max, or from the reference), Levant's L
/// and Kalata's alpha-beta gains where the file did not give them.
void resolve_estimators(Scenario& sc) {
  ScenarioSensors& s = sc.sensors;
  if (s.velocity != drive::SpeedMode::levant && s.velocity != drive::SpeedMode::alpha_beta) return;
  const int n = sc.dof();
  const double T = sc.period_s;
  Eigen::VectorXd qdd_max = Eigen::VectorXd::Zero(n), jerk_max = Eigen::VectorXd::Zero(n);
  std::visit(
      [&](const auto& table) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(table)>, std::monostate>) {
          for (std::size_t k = 0; k < table.size(); ++k) {
            const auto a = table.sample(k).qdd;
            for (int i = 0; i < n; ++i) qdd_max(i) = std::max(qdd_max(i), std::abs(a(i)));
            if (k > 0) {
              const auto b = table.sample(k - 1).qdd;
              for (int i = 0; i < n; ++i) jerk_max(i) = std::max(jerk_max(i), std::abs(a(i) - b(i)) / T);
            }
          }
        }
      },
      sc.reference.table);
  const EstimatorRule rule;
  const auto quantum = [&](int i) { return (s.range_max(i) - s.range_min(i)) / (std::ldexp(1.0, s.adc_bits) - 1.0); };
  // Levant's L must bound the closed loop's |q''| (its accuracy rests on it), so without a given accel_max it
  // is floored by the drive's bound; the alpha-beta filter's sigma_a is a noise level, not a bound, and keeps
  // the reference's a_max.
  Eigen::VectorXd levant_a = s.accel_max_given ? s.accel_max : rule.accel_bound(qdd_max);
  if (!s.accel_max_given) {
    s.accel_max = levant_a;
    for (int i = 0; i < n; ++i)
      levant_a(i) = std::max(levant_a(i), rule.drive_bound(sc.nominal_robot.links[static_cast<std::size_t>(i)], quantum(i), T));
  }
  if (!s.levant_L_given)
    s.levant_L = s.levant_order == 1 ? rule.levant_L1(levant_a) : rule.levant_L2(levant_a, jerk_max);
  if (!s.alpha_beta_given) {
    s.alpha.resize(n);
    s.beta.resize(n);
    for (int i = 0; i < n; ++i) {
      const drive::AlphaBetaGains g = rule.alpha_beta(s.accel_max(i), quantum(i), T);
      s.alpha(i) = g.alpha;
      s.beta(i) = g.beta;
    }
  }
}

/// plant.perturb: per-link factors and the motors' time constant that make the simulated arm differ from the
/// controller's model (a number is the same for every joint, as for the controller's keys).
PlantPerturbation read_perturbation(const Node& node, const RobotDescription& model) {
  node.keys({"mass_scale", "com_scale", "armature_tau_m"},
            "a mapping of plant perturbations (mass_scale, com_scale, armature_tau_m)");
  PlantPerturbation p;
  const int n = model.dof();
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (const Node m = node.child("mass_scale"); m.present())
    p.mass_scale = checked_joints(m.field(), n, "a mass factor > 0", positive);
  if (const Node c = node.child("com_scale"); c.present())
    p.com_scale = checked_joints(c.field(), n, "a finite centre-of-mass factor", [](double v) { return std::isfinite(v); });
  if (const Node t = node.child("armature_tau_m"); t.present()) {
    p.armature_tau_m = checked_joints(t.field(), n, "a motor time constant > 0 s", positive);
    for (int i = 0; i < n; ++i)
      if (!model.links[static_cast<std::size_t>(i)].has_motor())
        t.field().fail("a model whose every joint has a motor (u_s and w_nl of eq. (4.1)) to take its armature from",
                       fmt::format("joint {} without a motor", i + 1));
  }
  if (const std::string e = check_perturbation(model, p); !e.empty()) {
    // Not reached through the ranges above (they keep a physical link physical); named at the first key given.
    for (const char* k : {"mass_scale", "com_scale", "armature_tau_m"})
      if (const Node c = node.child(k); c.present()) c.field().fail("a physical plant", e);
  }
  return p;
}

void read_plant(const Node& top, const std::string& base_dir, Scenario& sc) {
  const Node plant = top.child("plant");
  plant.keys({"model", "urdf", "engine", "payload", "friction", "actuator_limits", "perturb"},
             "a mapping of plant settings");
  plant.require("a mapping with the plant's model");
  sc.robot = read_plant_model(plant.child("model"), plant.child("urdf"), base_dir, sc.model);
  const int n = sc.robot.dof();
  if (n < kMinDof || n > kMaxDof)
    plant.child("model").field().fail(fmt::format("a model of {} to {} joints", kMinDof, kMaxDof),
                                      fmt::format("{} joints", n));
  sc.robot.payload = read_payload(plant.child("payload"), sc.robot.payload);
  sc.friction = bool_or(plant.child("friction"), true);
  sc.actuator_limits = bool_or(plant.child("actuator_limits"), true);
  if (const Node e = plant.child("engine"); e.present())
    sc.engine = e.field().choice({"ismc", "mujoco"}) == "ismc" ? PlantEngine::ismc : PlantEngine::mujoco;
  // The controller's model is the model as given; the plant carries the perturbation (its payload is set by
  // read_controller).
  sc.nominal_robot = sc.robot;
  const PlantPerturbation p = read_perturbation(plant.child("perturb"), sc.robot);
  if (p.any()) sc.set_perturbation(p);
}

void read_controller(const Node& top, Scenario& sc) {
  const int n = sc.robot.dof();
  const Node ctl = top.child("controller");
  ctl.require("a mapping with the controller's type and parameters");
  static constexpr auto keywords = [] {
    std::array<std::string_view, kLawCount> k{};
    for (std::size_t i = 0; i < kLawCount; ++i) k[i] = kLaws[i].keyword;
    return k;
  }();
  (void)find_law(ctl.child("type").require(fmt::format("one of {}", fmt::join(keywords, ", "))).choice(keywords),
                 sc.controller);
  visit_law(sc.controller, [&](auto law) {
    read_controller_params<typename decltype(law)::template params<double, 1>>(ctl, n, sc.controller_params);
  });
  Payload<double> none;
  none.com = sc.robot.payload.com;
  sc.nominal_robot.payload = read_payload(ctl.child("nominal_payload"), none);
}

/// The sim section (before the trajectory: the reference is sampled at its period); the duration if given.
std::optional<double> read_sim(const Node& top, Scenario& sc) {
  const int n = sc.robot.dof();
  const Node sim = top.child("sim");
  sim.keys({"period", "substep", "duration", "integrator", "rtol", "atol", "stiction_speed", "disturbance"},
           "a mapping of simulation settings");
  sc.period_s = positive_or(sim.child("period"), 1e-3, "s");
  sc.substep_s = sc.period_s;
  if (const Node s = sim.child("substep"); s.present()) {
    sc.substep_s = s.field().positive("s");
    if (sc.substep_s > sc.period_s * (1 + 1e-12))
      s.field().fail(fmt::format("a step no longer than sim.period = {} s", yaml::format_number(sc.period_s)),
                     yaml::format_number(sc.substep_s));
  }
  const Node dur = sim.child("duration");
  std::optional<double> duration;
  if (dur.present()) duration = dur.field().nonnegative("s");
  if (const Node i = sim.child("integrator"); i.present()) {
    sc.integrator = i.field().choice({"rk4", "dopri5"}) == "rk4" ? Integrator::rk4 : Integrator::dopri5;
    if (sc.engine == PlantEngine::mujoco && sc.integrator != Integrator::rk4)
      i.field().fail("rk4 (plant.engine: mujoco integrates by MuJoCo's RK4 at sim.substep only)", "dopri5");
  }
  sc.rtol = positive_or(sim.child("rtol"), sc.rtol, "");
  sc.atol = positive_or(sim.child("atol"), sc.atol, "");
  // Below about 100 ulp the error estimate is rounding noise: the step shrinks without end.
  if (const Node r = sim.child("rtol"); r.present() && sc.rtol < kMinRtol)
    r.field().fail(fmt::format("a relative tolerance >= {:g} (what double precision resolves)", kMinRtol),
                   yaml::format_number(sc.rtol));
  sc.stiction_speed = positive_or(sim.child("stiction_speed"), sc.stiction_speed, "rad/s");
  {
    const Node d = sim.child("disturbance");
    d.keys({"constant", "amplitude", "frequency"}, "a mapping of disturbance torques (constant + amplitude sin(2 pi f t))");
    sc.disturbance.constant = joints_or(d.child("constant"), n, 0.0);
    sc.disturbance.amplitude = joints_or(d.child("amplitude"), n, 0.0);
    sc.disturbance.frequency_hz = joints_or(d.child("frequency"), n, 0.0);
    if (const Node f = d.child("frequency"); f.present() && (sc.disturbance.frequency_hz.array() < 0.0).any())
      f.field().fail("frequencies >= 0 Hz", fmt_vec(sc.disturbance.frequency_hz));
  }
  return duration;
}

void read_output(const Node& top, Scenario& sc) {
  const Node out = top.child("output");
  out.keys({"dir", "trajectory_csv"}, "a mapping of output settings");
  if (const Node d = out.child("dir"); d.present()) {
    sc.output_dir = d.field().string();
    if (sc.output_dir.empty()) d.field().fail("a folder name");
  }
  sc.trajectory_csv = bool_or(out.child("trajectory_csv"), true);
}

/// The plant's state at t = 0: initial_q / initial_qd if given, else the reference's start.
void initial_state(const std::optional<Eigen::VectorXd>& initial_q, bool qd_given, Scenario& sc) {
  const int n = sc.robot.dof();
  if (initial_q) {
    sc.initial_q = *initial_q;
    if (!qd_given) sc.initial_qd = Eigen::VectorXd::Zero(n);
    return;
  }
  sc.initial_q = sc.reference.q_start;
  if (qd_given) return;
  std::visit(
      [&](const auto& table) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(table)>, std::monostate>)
          sc.initial_qd = Eigen::VectorXd(table.sample(0).qd);
      },
      sc.reference.table);
}

Scenario parse_root(const Field& root, const std::string& source, const std::string& base_dir,
                    const std::vector<std::string>& overrides) {
  Registry reg;
  parse_overrides(overrides, reg);
  const Node top(&reg, "", root, root);
  top.keys({"name", "description", "plant", "controller", "trajectory", "sensors", "sim", "output"},
           "a mapping of scenario sections (plant, controller, trajectory, sensors, sim, output)");
  Scenario sc;
  sc.source = source;
  sc.name = stem_of(source);
  if (const Node nm = top.child("name"); nm.present()) {
    sc.name = nm.field().string();
    bool ok = !sc.name.empty() && sc.name != "." && sc.name != "..";
    for (char c : sc.name) ok = ok && c != '/' && c != '\\' && static_cast<unsigned char>(c) >= 0x20;
    if (!ok) nm.field().fail("a name usable as a folder name (no '/')");
  }
  if (const Node d = top.child("description"); d.present()) sc.description = d.field().string();

  read_plant(top, base_dir, sc);
  const int n = sc.robot.dof();
  read_controller(top, sc);
  const std::optional<double> duration = read_sim(top, sc);
  const Node dur = top.child("sim").child("duration");

  // trajectory
  const Node traj = top.child("trajectory");
  const TrajSpec spec = read_trajectory(traj, sc.robot, sc.period_s);
  std::optional<Eigen::VectorXd> initial_q;
  const Node iq = traj.child("initial_q");
  if (iq.present()) initial_q = joint_angles(iq.field(), sc.robot);
  const Node iqd = traj.child("initial_qd");
  if (iqd.present()) sc.initial_qd = joints(iqd.field(), n);

  if (duration) {
    sc.duration_s = *duration;
  } else if (spec.duration > 0.0) {
    sc.duration_s = spec.duration;
  } else {
    dur.missing("the simulated time (s); the trajectory has no end of its own");
  }
  if (sc.duration_s / sc.period_s > 5e7)
    (dur.present() ? dur.field() : spec.section).fail(fmt::format("at most 5e7 periods ({} s)", yaml::format_number(5e7 * sc.period_s)),
                         yaml::format_number(sc.duration_s));
  // Bounded work: a run of more than kMaxPlantSteps RK4 steps is refused before it starts (docs/scenario-format.md).
  if (sc.integrator == Integrator::rk4) {
    const double steps = static_cast<double>(sc.expected_samples()) * std::ceil(sc.period_s / sc.substep_s - 1e-9);
    if (steps > kMaxPlantSteps) {
      const Node sub = top.child("sim").child("substep");
      (sub.present() ? sub.field() : dur.present() ? dur.field() : spec.section)
          .fail(fmt::format("a run of at most {:.0e} plant steps (it would take {:.3g}: {} samples of {} RK4 steps; "
                            "a longer sim.substep or a shorter sim.duration)",
                            kMaxPlantSteps, steps, sc.expected_samples(),
                            std::ceil(sc.period_s / sc.substep_s - 1e-9)),
                sub.present() ? yaml::format_number(sc.substep_s) : yaml::format_number(sc.duration_s));
    }
  }

  // sensors
  read_sensors(top.child("sensors"), n, sc.sensors);

  read_output(top, sc);

  refuse_unused_overrides(reg);

  // Bounded memory, before the reference is built: its table ((3 n + 7) doubles a sample) and, with
  // output.trajectory_csv, the trace and its CSV (io/trajectory_csv.hpp) must fit in half of this machine's memory.
  {
    const long samples = sc.expected_samples();
    const double table = reference_table_bytes(n, samples);
    const double trace = sc.trajectory_csv ? trajectory_memory_bytes(n, samples) : 0.0;
    const double half = 0.5 * physical_memory_bytes();
    if (half > 0.0 && table + trace > half)
      (dur.present() ? dur.field() : spec.section)
          .fail(fmt::format("a run that fits in half of this machine's {:.1f} GiB of memory ({} samples need "
                            "{:.1f} GiB: {:.1f} for the reference table{}; {}a shorter sim.duration or a longer "
                            "sim.period)",
                            2.0 * half / 1073741824.0, samples, (table + trace) / 1073741824.0, table / 1073741824.0,
                            sc.trajectory_csv ? fmt::format(", {:.1f} for trajectory.csv", trace / 1073741824.0)
                                              : std::string(),
                            sc.trajectory_csv ? "output.trajectory_csv: false, " : ""),
                yaml::format_number(sc.duration_s));
  }

  // The reference last: everything it depends on is valid by now.
  build_reference(spec, sc.robot, initial_q, sc.period_s, sc.duration_s, sc.reference);
  initial_state(initial_q, iqd.present(), sc);
  resolve_estimators(sc);
  sc.key_where = std::move(reg.where);
  return sc;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source, const std::string& base_dir,
                        const std::vector<std::string>& overrides) {
  return parse_root(yaml::parse(text, source), source, base_dir, overrides);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = yaml::read_text_file(path, "the scenario");
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return parse_scenario(text, path, base, overrides);
}

}  // namespace ismc
