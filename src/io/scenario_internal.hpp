#pragma once
// Internal to the scenario reader (src/io/scenario*.cpp); not installed, not part of the API. The reference
// (every joint count) is built in its own translation unit, scenario_reference.cpp.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "ismc/io/scenario.hpp"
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

template <int N> VecN<double, N> fixed(const Eigen::VectorXd& v) {
  VecN<double, N> out;
  for (int i = 0; i < N; ++i) out(i) = v(i);
  return out;
}

/// Builds the joint reference of t for the arm at the given sample period and duration into out; refuses
/// (InputError(bad_file) at the trajectory's fields) a target out of reach or a path that leaves the workspace.
/// initial_q is the plant's start if the file gives one (the default IK seed).
void build_reference(const TrajSpec& t, const RobotDescription& robot, const std::optional<Eigen::VectorXd>& initial_q,
                     double period, double duration, ScenarioReference& out);

}  // namespace ismc::scenario_detail
