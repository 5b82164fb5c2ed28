// Facts the report's prose reads from the scenarios it ran: the laws' parameters (as given or their
// defaults), the paper's gains to compare them with, the reference's motion (end points, end time, shape),
// the simulation settings, the sensors and the friction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "ismc/control/boundary_layer_smc.hpp"
#include "ismc/control/computed_torque.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/control/params.hpp"
#include "ismc/control/pd_gravity.hpp"
#include "ismc/control/smc.hpp"
#include "ismc/dynamics/bias.hpp"
#include "ismc/trajectory/paper_6r.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

/// Calls f with a default Params object of law t (one joint: the tables do not depend on the size).
template <typename F> decltype(auto) with_params_of(ControllerType t, F&& f) {
  return visit_law(t, [&](auto law) { return f(typename decltype(law)::template params<double, 1>{}); });
}

/// The joint table of the scenario's reference, or null for a scenario without one.
template <typename F> void with_rows(const Scenario& sc, F&& f) {
  std::visit(
      [&](const auto& table) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(table)>, std::monostate>) f(table.rows());
      },
      sc.reference.table);
}

/// Joint speeds up to this count as rest (rad/s): a reference from differential IK starts at about 1e-13.
constexpr double kRestSpeed = 1e-9;

/// Components below a nanometre print as 0 (a circle's centre computed from its extremes).
double tidy(double x) { return std::abs(x) < 1e-9 ? 0.0 : x; }

}  // namespace

// ---- parameters --------------------------------------------------------------------------------------------

std::vector<ControllerSetting> paper_gains(PaperGains which) {
  switch (which) {
    case PaperGains::two_link_smc: return {{"k", {10}}, {"lambda", {2}}};
    case PaperGains::two_link_ismc:
      return {{"lambda", {2}}, {"f_b", {250}}, {"alpha", {50}}, {"beta", {500}}, {"gamma", {10}}, {"eps", {0.5}}};
    case PaperGains::table5:
      return {{"lambda", {10}}, {"f_b", {10, 10, 10, 10, 50, 50}}, {"alpha", {2}},
              {"beta", {10}},   {"gamma", {0.01}},                 {"eps", {0.5}}};
    case PaperGains::table6:
      return {{"lambda", {10}}, {"f_b", {100, 100, 100, 100, 150, 150}}, {"alpha", {2}},
              {"beta", {10}},   {"gamma", {0.01}},                     {"eps", {0.5}}};
  }
  return {};
}

const char* paper_gains_source(PaperGains which) {
  switch (which) {
    case PaperGains::two_link_smc:
    case PaperGains::two_link_ismc: return "Section 6.1";
    case PaperGains::table5: return "Table 5";
    case PaperGains::table6: return "Table 6";
  }
  return "?";
}

std::vector<double> param_values(const Scenario& sc, const std::string& name) {
  for (const ControllerSetting& s : sc.controller_params)
    if (s.name == name) return s.values;
  return with_params_of(sc.controller, [&](auto p) -> std::vector<double> {
    const auto* d = find_param<decltype(p)>(name);
    if (d == nullptr) return {};
    return std::vector<double>(static_cast<std::size_t>(sc.dof()), d->default_value);
  });
}

std::string values_text(const std::vector<double>& v) {
  if (v.empty()) return "none";
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) return fmt::format("{}", v.front());
  std::string s = "(";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i == 0 ? "" : ", ", v[i]);
  return s + ")";
}

std::string gains_text(const Scenario& sc) {
  std::string s;
  for (const ControllerSetting& p : sc.controller_params) {
    // A choice (the discretisation) by the name of its option when every joint has the same one.
    const char* option = with_params_of(sc.controller, [&](auto params) -> const char* {
      const auto* d = find_param<decltype(params)>(p.name);
      if (d == nullptr || p.values.empty()) return nullptr;
      for (double v : p.values)
        if (v != p.values.front()) return nullptr;
      return d->choice_name(p.values.front());
    });
    s += fmt::format("{}{} = {}", s.empty() ? "" : ", ", p.name, option != nullptr ? option : values_text(p.values));
  }
  return s.empty() ? "its defaults" : s;
}

std::string defaults_text(ControllerType t, const std::vector<std::string>& except) {
  return with_params_of(t, [&](auto p) {
    std::string s;
    for (const auto& d : param_table<decltype(p)>) {
      if (std::find(except.begin(), except.end(), d.name) != except.end()) continue;
      const std::string unit = std::string(d.unit) == "1" ? "" : std::string(" ") + d.unit;
      if (const char* option = d.choice_name(d.default_value))
        s += fmt::format("{}{} = {}", s.empty() ? "" : ", ", d.name, option);
      else
        s += fmt::format("{}{} = {}{}", s.empty() ? "" : ", ", d.name, d.default_value, unit);
    }
    return s.empty() ? std::string("none") : s;
  });
}

bool has_paper_gains(const Scenario& sc, PaperGains which) {
  const ControllerType law = which == PaperGains::two_link_smc ? ControllerType::smc : ControllerType::ismc;
  if (sc.controller != law) return false;
  for (const ControllerSetting& g : paper_gains(which)) {
    const std::vector<double> v = param_values(sc, g.name);
    if (v.empty()) return false;
    for (std::size_t j = 0; j < v.size(); ++j)
      if (v[j] != g.values[g.values.size() == 1 ? 0 : std::min(j, g.values.size() - 1)]) return false;
  }
  return true;
}

std::string paper_gains_note(const Scenario& sc, PaperGains which) {
  if (has_paper_gains(sc, which)) return fmt::format("the paper's gains of {}", paper_gains_source(which));
  std::string g;
  for (const ControllerSetting& s : paper_gains(which))
    g += fmt::format("{}{} = {}", g.empty() ? "" : ", ", s.name, values_text(s.values));
  return fmt::format("not the paper's gains of {}, which are {} {}", paper_gains_source(which),
                     controller_name(which == PaperGains::two_link_smc ? ControllerType::smc : ControllerType::ismc), g);
}

std::string point_text(const Vec3<double>& p, int digits) {
  return fmt::format("({:.{}g}, {:.{}g}, {:.{}g})", tidy(p.x()), digits, tidy(p.y()), digits, tidy(p.z()), digits);
}

std::string joints_text(const Eigen::VectorXd& q) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < q.size(); ++i) s += fmt::format("{}{}", i == 0 ? "" : ", ", q(i));
  return s + ")";
}

// ---- the reference -----------------------------------------------------------------------------------------

std::vector<Vec3<double>> desired_path(const Scenario& sc) {
  std::vector<Vec3<double>> p;
  with_rows(sc, [&](const auto& rows) {
    p.reserve(rows.size());
    for (const auto& row : rows) p.push_back(row.p_desired);
  });
  return p;
}

double motion_end_s(const Scenario& sc) {
  double end = 0.0;
  with_rows(sc, [&](const auto& rows) {
    for (std::size_t k = rows.size(); k-- > 1;)
      if (rows[k].p_desired != rows[k - 1].p_desired) {
        end = rows[k].t;
        return;
      }
  });
  return end;
}

double deviation_from_paper_path(const Scenario& sc) {
  const PolynomialPath<double> paper = paper::tracking_path<double>();
  double worst = 0.0;
  bool any = false;
  with_rows(sc, [&](const auto& rows) {
    for (const auto& row : rows) {
      worst = std::max(worst, (row.p_desired - paper.sample(row.t).p).norm());
      any = true;
    }
  });
  return any ? worst : std::numeric_limits<double>::infinity();
}

double run_end_s(const Scenario& sc) { return static_cast<double>(sc.expected_samples() - 1) * sc.period_s; }

bool starts_at_rest(const Scenario& sc) {
  return sc.initial_qd.size() == 0 || sc.initial_qd.cwiseAbs().maxCoeff() <= kRestSpeed;
}

bool starts_at_rest_on_reference(const Scenario& sc) {
  bool on = false;
  with_rows(sc, [&](const auto& rows) {
    on = !rows.empty() && sc.initial_q.size() == sc.reference.q_start.size() &&
         (sc.initial_q - sc.reference.q_start).norm() <= 1e-12 && rows.front().ref.qd.cwiseAbs().maxCoeff() <= kRestSpeed;
  });
  return on && starts_at_rest(sc);
}

CircleFit fit_circle(const std::vector<Vec3<double>>& path) {
  CircleFit c;
  if (path.size() < 3) return c;
  Vec3<double> lo = path.front(), hi = path.front();
  for (const Vec3<double>& p : path) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  c.centre = 0.5 * (lo + hi);
  double rmin = std::numeric_limits<double>::infinity(), rmax = 0.0, sum = 0.0;
  Vec3<double> normal = Vec3<double>::Zero();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double r = (path[i] - c.centre).norm();
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
    sum += r;
    if (i > 0) normal += (path[i - 1] - c.centre).cross(path[i] - c.centre);
  }
  c.radius = sum / static_cast<double>(path.size());
  c.radial_spread = rmax - rmin;
  if (normal.norm() > 0) normal.normalize();
  double angle = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3<double> a = path[i - 1] - c.centre, b = path[i] - c.centre;
    angle += std::atan2(a.cross(b).dot(normal), a.dot(b));
  }
  c.turns = angle / (2.0 * std::numbers::pi);
  return c;
}

std::string path_text(const Scenario& sc) {
  const std::vector<Vec3<double>> path = desired_path(sc);
  if (path.size() < 2) return "no path";
  const double end = motion_end_s(sc);
  // From rest to rest: the desired point's first and last steps are small against its fastest.
  const auto last = std::min(path.size() - 1, static_cast<std::size_t>(std::llround(end / sc.period_s)));
  double fastest = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) fastest = std::max(fastest, (path[i] - path[i - 1]).norm());
  const bool rest_to_rest = last > 0 && (path[1] - path[0]).norm() <= 1e-3 * fastest &&
                            (path[last] - path[last - 1]).norm() <= 1e-3 * fastest;
  const std::string rest = rest_to_rest ? " from rest to rest" : "";
  const CircleFit c = fit_circle(path);
  if (c.radius > 0.0 && c.radial_spread <= 1e-6 * std::max(1.0, c.radius)) {
    const std::string turns =
        std::abs(c.turns - 1.0) < 1e-6 ? std::string("one turn") : fmt::format("{:.3g} turns", c.turns);
    return fmt::format("a circle of radius {:.4g} m about {} m, {} in {:g} s{}", c.radius, point_text(c.centre),
                       turns, end, rest);
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return fmt::format("a path of {:.4g} m from {} m to {} m in {:g} s{}", length, point_text(path.front()),
                     point_text(path[last]), end, rest);
}

// ---- simulation, sensors, friction -------------------------------------------------------------------------

std::string integrator_text(const Scenario& sc) {
  return sc.integrator == Integrator::rk4 ? fmt::format("RK4 with a {:g} ms step", sc.substep_s * 1e3)
                                          : fmt::format("Dormand-Prince (rtol {:g}, atol {:g})", sc.rtol, sc.atol);
}

std::string sim_text(const Scenario& sc) {
  return fmt::format("{:g} s at a {:g} ms control period, {}", sc.duration_s, sc.period_s * 1e3, integrator_text(sc));
}

std::string sensors_text(const Scenario& sc) {
  const ScenarioSensors& s = sc.sensors;
  if (!s.quantize && s.velocity == drive::SpeedMode::measured && s.lowpass_hz == 0.0 && s.delay_samples == 0)
    return fmt::format("ideal sensors (no quantisation by the board's {}-bit ADC, no filter, no delay, true joint "
                       "speeds)",
                       s.adc_bits);
  std::vector<std::string> parts;
  if (s.quantize) parts.push_back(fmt::format("{}-bit ADC quantisation", s.adc_bits));
  if (s.velocity == drive::SpeedMode::difference) parts.push_back("joint speeds by difference");
  if (s.velocity == drive::SpeedMode::levant)
    parts.push_back(fmt::format("joint speeds by Levant's differentiator of order {}", s.levant_order));
  if (s.velocity == drive::SpeedMode::alpha_beta) parts.push_back("joint speeds by an alpha-beta filter");
  if (s.lowpass_hz > 0.0) parts.push_back(fmt::format("a {:g} Hz low-pass filter", s.lowpass_hz));
  if (s.delay_samples > 0) parts.push_back(fmt::format("{} sample(s) of delay", s.delay_samples));
  std::string t;
  for (const std::string& p : parts) t += (t.empty() ? "" : ", ") + p;
  return "sensors with " + t;
}

std::string friction_text(const Scenario& sc) {
  if (!sc.friction) return "no friction (switched off in the scenario)";
  std::vector<double> viscous, coulomb;
  for (const LinkParams<double>& l : sc.robot.links) {
    viscous.push_back(l.viscous);
    coulomb.push_back(l.coulomb);
  }
  const auto zero = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
  };
  if (zero(viscous) && zero(coulomb)) return "no friction (the model has none; none is published)";
  return fmt::format("the model's friction (viscous {} N m s/rad, Coulomb {} N m)", values_text(viscous),
                     values_text(coulomb));
}

// Largest gravity torque on the reference's path (N m); NaN for an arm that is not planar two-link.
double max_gravity_torque(const Scenario& sc) {
  if (sc.dof() != 2) return std::nan("");
  const Model<double, 2> arm(sc.robot.params<2>());
  Data<double, 2> data(arm);
  double g = 0.0;
  std::visit(
      [&](const auto& table) {
        if constexpr (std::is_same_v<std::decay_t<decltype(table)>, JointTable<double, 2>>)
          for (const auto& row : table.rows()) g = std::max(g, gravity(arm, data, row.ref.q).cwiseAbs().maxCoeff());
      },
      sc.reference.table);
  return g;
}

}  // namespace ismc::reproduce
