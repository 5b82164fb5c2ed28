// The joint reference of a scenario: joint quintics, point-to-point motion through IK, Cartesian paths
// through differential IK (docs/scenario-format.md, "trajectory"), refused when they cannot be followed.
#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "ismc/kinematics/inverse_kinematics.hpp"
#include "ismc/model/dispatch.hpp"
#include "ismc/trajectory/cartesian_path.hpp"
#include "ismc/trajectory/joint_quintic.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

namespace {

std::string fmt_point(const Vec3<double>& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", p.x(), p.y(), p.z()); }

template <int N> Eigen::VectorXd dynamic(const VecN<double, N>& v) {
  return Eigen::VectorXd(v);
}

template <int N>
VecN<double, N> seed_for(const TrajSpec& t, const std::optional<Eigen::VectorXd>& initial_q, const Vec3<double>& target) {
  // ik_seed if given, else the plant's initial angles if given, else zeros.
  VecN<double, N> s = fixed<N>(t.ik_seed);
  if (initial_q && !t.seed_given) s = fixed<N>(*initial_q);
  if (t.seed_azimuth) s(0) = std::atan2(target.y(), target.x());
  return s;
}

/// Refuses a table that ended early with a message naming the cause.
template <int N>
void check_table(const JointTable<double, N>& table, const TrajSpec& t, const DiffIkOptions<double>& opt,
                 const RobotDescription& robot, const Vec3<double>& first_point) {
  const TableReport<double>& r = table.report();
  if (r.status == Status::ok) return;
  const std::string what = "a path the arm can follow inside its workspace";
  switch (r.failure) {
    case TableFailure::start_ik:
      t.section.fail(what, fmt::format("its first point {} out of reach (position-only IK residual {:.3g} m)",
                                       fmt_point(first_point), r.start_ik_residual));
    case TableFailure::start_off_path: {
      const Field& f = t.start_q_field ? *t.start_q_field : t.section;
      f.fail(fmt::format("a configuration whose tool is on the path's first point {} within {:.3g} m",
                         fmt_point(first_point), opt.start_tolerance),
             fmt::format("the tool {:.6g} m away from it", r.max_position_error));
    }
    case TableFailure::tracking_error:
      t.section.fail(what, fmt::format("the differential-IK reference {:.3g} m off the path at t = {:.6g} s (more "
                                       "than diff_ik.max_position_error = {:.3g} m: the path leaves the workspace "
                                       "or passes a singularity)",
                                       r.max_position_error, r.fail_time_s, opt.max_position_error));
    case TableFailure::joint_limit: {
      const LinkParams<double>& l = robot.links[static_cast<std::size_t>(r.fail_joint)];
      t.section.fail(what, fmt::format("joint {} leaving its limits [{:.6g}, {:.6g}] rad at t = {:.6g} s",
                                       r.fail_joint + 1, l.q_min, l.q_max, r.fail_time_s));
    }
    case TableFailure::singular:
      t.section.fail(what, fmt::format("a singular Jacobian at t = {:.6g} s (add diff_ik.damping)", r.fail_time_s));
    case TableFailure::invalid_options: {
      // The reader checks each setting alone; what is left is a pair that only fails together.
      const double kh = opt.clik_gain * opt.period_s, k0h = opt.null_space_gain * opt.period_s;
      if (!(kh < 2.0))
        t.section.fail("diff_ik.clik_gain x sim.period below 2 (the stability limit of the table's closed-loop IK "
                       "at its sampling; a smaller diff_ik.clik_gain or a shorter sim.period)",
                       fmt::format("clik_gain = {:g} 1/s x period = {:g} s = {:g}", opt.clik_gain, opt.period_s, kh));
      if (!(k0h < 2.0))
        t.section.fail("diff_ik.null_space_gain x sim.period below 2 (a smaller diff_ik.null_space_gain or a shorter "
                       "sim.period)",
                       fmt::format("null_space_gain = {:g} 1/s x period = {:g} s = {:g}", opt.null_space_gain,
                                   opt.period_s, k0h));
      t.section.fail("valid path and differential-IK settings", "settings the path builder refuses");
    }
    case TableFailure::invalid_path:
      t.section.fail("a valid path", fmt::format("a path with status {}", to_string(r.status)));
    case TableFailure::non_finite:
    case TableFailure::none:
      break;
  }
  t.section.fail(what, fmt::format("a non-finite reference at t = {:.6g} s", r.fail_time_s));
}

template <int N>
void build_reference_n(const TrajSpec& t, const RobotDescription& robot, const std::optional<Eigen::VectorXd>& initial_q,
                     double period, double duration, ScenarioReference& out) {
  const Model<double, N> model(robot.params<N>());
  Data<double, N> data(model);
  out.type = t.type;
  DiffIkOptions<double> opt = t.dik;
  opt.period_s = period;
  opt.duration_s = duration;
  const auto ik_point = [&](const Vec3<double>& p, const std::optional<Field>& where, const char* label) {
    const IkResult<double, N> ik =
        inverse_kinematics(model, data, p, static_cast<const Mat3<double>*>(nullptr), seed_for<N>(t, initial_q, p));
    if (ik.status != Status::ok) {
      const Field& f = where ? *where : t.section;
      f.fail(fmt::format("a point the arm can reach ({} of the motion)", label),
             fmt::format("{} out of reach (position-only IK residual {:.3g} m)", fmt_point(p), ik.position_residual));
    }
    out.start_ik_residual = std::max(out.start_ik_residual, ik.position_residual);
    return ik.q;
  };
  JointTable<double, N> table;
  Vec3<double> first = Vec3<double>::Zero();
  const auto cartesian = [&](const AnyCartesianPath<double>& path) {
    first = path.sample(0.0).p;
    if (t.start_q) {
      out.method = "differential IK (damped least squares) from trajectory.start_q";
      return differential_ik_table(model, path, fixed<N>(*t.start_q), opt);
    }
    out.method = "differential IK (damped least squares) from position-only IK of the first point";
    return differential_ik_table_from_ik(model, path, seed_for<N>(t, initial_q, first), opt);
  };
  switch (t.kind) {
    case TrajKind::joint_quintic: {
      out.method = "joint-space rest-to-rest quintic";
      table = tabulate(model, JointQuintic<double, N>(fixed<N>(t.q_start), fixed<N>(t.q_end), t.duration), period,
                       duration);
      break;
    }
    case TrajKind::ptp: {
      if (t.ptp_line) {
        table = cartesian(LinePath<double>(t.from, t.to, t.duration));
        out.method = "straight line with quintic timing, " + out.method;
      } else {
        const VecN<double, N> qa = ik_point(t.from, t.from_field, "the start");
        const VecN<double, N> qb = ik_point(t.to, t.to_field, "the end");
        out.method = "joint-space rest-to-rest quintic between position-only IK solutions of the end points";
        table = tabulate(model, JointQuintic<double, N>(qa, qb, t.duration), period, duration);
      }
      break;
    }
    case TrajKind::polynomial:
      table = cartesian(PolynomialPath<double>(t.coefficients, t.duration));
      break;
    case TrajKind::line:
      table = cartesian(LinePath<double>(t.from, t.to, t.duration));
      break;
    case TrajKind::circle:
      table = cartesian(CirclePath<double>(t.circle));
      break;
  }
  check_table(table, t, opt, robot, first);
  out.max_position_error = table.report().max_position_error;
  const bool cart = t.kind == TrajKind::polynomial || t.kind == TrajKind::line || t.kind == TrajKind::circle ||
                    (t.kind == TrajKind::ptp && t.ptp_line);
  out.min_singular_value = cart ? table.report().min_singular_value : 0.0;
  if (cart) out.start_ik_residual = table.report().start_ik_residual;
  out.q_start = dynamic<N>(table.sample(0).q);
  out.table = std::move(table);
}

}  // namespace

void build_reference(const TrajSpec& t, const RobotDescription& robot, const std::optional<Eigen::VectorXd>& initial_q,
                     double period, double duration, ScenarioReference& out) {
  with_dof(robot.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    build_reference_n<N>(t, robot, initial_q, period, duration, out);
  });
}

}  // namespace ismc::scenario_detail
