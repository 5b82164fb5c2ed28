// The plant's perturbation (run/scenario.hpp, docs/scenario-format.md "plant.perturb"): the simulated arm's
// links from the controller's model.
#include "ismc/run/scenario.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace ismc {

namespace {

/// The first problem of one per-link vector: its length, then its values against ok ("" if none).
template <typename Ok>
std::string check_vector(const Eigen::VectorXd& v, int n, const char* key, const char* expected, Ok&& ok) {
  if (v.size() == 0) return {};
  if (v.size() != n) return fmt::format("plant.perturb.{}: expected {} values (one per joint), found {}", key, n, v.size());
  for (int i = 0; i < n; ++i)
    if (!ok(v(i))) return fmt::format("plant.perturb.{}: expected {} for joint {}, found {}", key, expected, i + 1, v(i));
  return {};
}

/// The links with p applied, without any check.
std::vector<LinkParams<double>> apply(const std::vector<LinkParams<double>>& links, const PlantPerturbation& p) {
  std::vector<LinkParams<double>> out = links;
  for (std::size_t i = 0; i < out.size(); ++i) {
    LinkParams<double>& l = out[i];
    const auto k = static_cast<Eigen::Index>(i);
    if (p.mass_scale.size() != 0) {
      // A body of the same shape and a density times s: its mass and every moment about its centre scale alike.
      l.mass *= p.mass_scale(k);
      l.inertia *= p.mass_scale(k);
    }
    if (p.com_scale.size() != 0) l.com *= p.com_scale(k);
    // tau_m = armature / k with k = u_s / w_nl the back-EMF damping of eq. (4.1) at the joint (docs/models.md).
    if (p.armature_tau_m.size() != 0) l.armature = p.armature_tau_m(k) * l.stall_torque / l.no_load_speed;
  }
  return out;
}

}  // namespace

std::string check_perturbation(const RobotDescription& model, const PlantPerturbation& p) {
  const int n = model.dof();
  std::string e = check_vector(p.mass_scale, n, "mass_scale", "a factor > 0",
                               [](double v) { return std::isfinite(v) && v > 0.0; });
  if (e.empty()) e = check_vector(p.com_scale, n, "com_scale", "a finite factor", [](double v) { return std::isfinite(v); });
  if (e.empty())
    e = check_vector(p.armature_tau_m, n, "armature_tau_m", "a time constant > 0 s",
                     [](double v) { return std::isfinite(v) && v > 0.0; });
  if (!e.empty()) return e;
  if (p.armature_tau_m.size() != 0)
    for (int i = 0; i < n; ++i)
      if (!model.links[static_cast<std::size_t>(i)].has_motor())
        return fmt::format("plant.perturb.armature_tau_m: joint {} of the model has no motor (u_s and w_nl of "
                           "eq. (4.1)), so tau_m gives it no armature",
                           i + 1);
  const std::vector<LinkParams<double>> links = apply(model.links, p);
  // Only a fault the perturbation brings in: a model may keep a published link that fails a check (the
  // puma560's link 3, docs/models.md).
  for (std::size_t i = 0; i < links.size(); ++i)
    if (const LinkFault f = check_link(links[i]); f != LinkFault::none && f != check_link(model.links[i]))
      return fmt::format("plant.perturb: the perturbed link {} has {}", i + 1, to_string(f));
  return {};
}

RobotDescription perturbed(const RobotDescription& model, const PlantPerturbation& p) {
  if (const std::string e = check_perturbation(model, p); !e.empty()) throw std::invalid_argument(e);
  RobotDescription out = model;
  out.links = apply(model.links, p);
  return out;
}

void Scenario::set_perturbation(const PlantPerturbation& p) {
  const Payload<double> plant_payload = robot.payload;
  robot = perturbed(nominal_robot, p);
  robot.payload = plant_payload;
  perturb = p;
}

}  // namespace ismc
