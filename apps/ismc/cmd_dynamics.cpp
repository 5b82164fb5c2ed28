// ismc dynamics: M, c, g, tau = M qdd + c + g, tool pose and Jacobian of a model at one state, as JSON.
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/dynamics/rnea.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/kinematics/jacobian.hpp"
#include "ismc/model/dispatch.hpp"

namespace ismc::app {

namespace {
struct DynamicsArgs {
  std::string model;
  UrdfOptions urdf;
  std::string q, qd, qdd;
  double payload = -1.0;
  bool payload_set = false;
};

void run_dynamics(const DynamicsArgs& a) {
  RobotDescription robot = load_model(a.model, a.urdf);
  if (a.payload_set) {
    if (!(a.payload >= 0.0) || !std::isfinite(a.payload))
      throw InputError(ErrorKind::usage, fmt::format("--payload: expected a finite mass >= 0 kg, found {}", a.payload));
    robot.payload.mass = a.payload;
  }
  const int n = robot.dof();
  const auto vec = [&](const char* opt, const std::string& s) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    if (!s.empty()) {
      const std::vector<double> x = parse_vector(opt, s, n);
      for (int i = 0; i < n; ++i) v(i) = x[static_cast<std::size_t>(i)];
    }
    return v;
  };
  const Eigen::VectorXd q = vec("--q", a.q), qd = vec("--qd", a.qd), qdd = vec("--qdd", a.qdd);
  with_dof(n, [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    const Model<double, N> model(robot.params<N>());
    Data<double, N> data(model);
    const VecN<double, N> qq = q, qqd = qd, qqdd = qdd;
    nlohmann::json out;
    out["model"] = robot.name;
    out["dof"] = n;
    out["M"] = to_json(mass_matrix(model, data, qq));
    out["c"] = to_json_vector(coriolis(model, data, qq, qqd));
    out["g"] = to_json_vector(gravity(model, data, qq));
    out["tau"] = to_json_vector(rnea(model, data, qq, qqd, qqdd));
    out["jacobian"] = to_json(jacobian(model, data, qq));
    out["fk"] = to_json(data.tool_pose.matrix());
    out["jdot_qd"] = to_json_vector(jacobian_dot_times_qdot(model, data, qq, qqd));
    print_json(out);
  });
}
}  // namespace

void register_dynamics(CLI::App& app) {
  auto args = std::make_shared<DynamicsArgs>();
  CLI::App* cmd = app.add_subcommand("dynamics", "M(q), c(q,qd), g(q), tau = M qdd + c + g, tool pose and Jacobian");
  cmd->add_option("--model", args->model, "built-in model name, model file or URDF file")->required();
  add_urdf_options(cmd, args->urdf);
  non_empty(cmd->add_option("--q", args->q, "joint angles q1,..,qn (rad)"))->required();
  non_empty(cmd->add_option("--qd", args->qd, "joint speeds (rad/s), default 0"));
  non_empty(cmd->add_option("--qdd", args->qdd, "joint accelerations (rad/s^2), default 0"));
  cmd->add_option("--payload", args->payload, "payload mass (kg) replacing the model's")
      ->each([args](const std::string&) { args->payload_set = true; });
  cmd->callback([args] { run_dynamics(*args); });
}

}  // namespace ismc::app
