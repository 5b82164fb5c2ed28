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
    // Every result is checked before anything is printed: an input that is finite but too large (a speed of
    // 1e200 rad/s, a payload of 1e308 kg) overflows to inf or NaN, which JSON cannot hold.
    const char* overflowed = nullptr;
    const auto finite = [&](const char* name, const auto& m) -> const auto& {
      if (overflowed == nullptr && !m.allFinite()) overflowed = name;
      return m;
    };
    nlohmann::json out;
    out["model"] = robot.name;
    out["dof"] = n;
    out["M"] = to_json(finite("M", mass_matrix(model, data, qq)));
    out["c"] = to_json_vector(finite("c", coriolis(model, data, qq, qqd)));
    out["g"] = to_json_vector(finite("g", gravity(model, data, qq)));
    out["tau"] = to_json_vector(finite("tau", rnea(model, data, qq, qqd, qqdd)));
    out["jacobian"] = to_json(finite("jacobian", jacobian(model, data, qq)));
    out["fk"] = to_json(finite("fk", data.tool_pose.matrix()));
    out["jdot_qd"] = to_json_vector(finite("jdot_qd", jacobian_dot_times_qdot(model, data, qq, qqd)));
    if (overflowed != nullptr)
      throw InputError(ErrorKind::numerical,
                       fmt::format("{}: {} is not finite (it overflowed the range of double): --q, --qd, --qdd, the "
                                   "payload and the model's values must be small enough for M qdd + c + g",
                                   robot.name, overflowed));
    print_json(out);
  });
}
}  // namespace

void register_dynamics(CLI::App& app) {
  auto args = std::make_shared<DynamicsArgs>();
  CLI::App* cmd = app.add_subcommand("dynamics", "M(q), c(q,qd), g(q), tau = M qdd + c + g, tool pose and Jacobian");
  cmd->add_option("--model", args->model, "built-in model name, model file or URDF file")->required();
  add_urdf_options(cmd, args->urdf);
  cmd->add_option("--q", args->q, "joint angles q1,..,qn (rad)")->required()->check(non_empty("n comma-separated angles"));
  cmd->add_option("--qd", args->qd, "joint speeds (rad/s), default 0")->check(non_empty("n comma-separated speeds"));
  cmd->add_option("--qdd", args->qdd, "joint accelerations (rad/s^2), default 0")
      ->check(non_empty("n comma-separated accelerations"));
  cmd->add_option("--payload", args->payload, "payload mass (kg) replacing the model's")
      ->each([args](const std::string&) { args->payload_set = true; });
  cmd->callback([args] { run_dynamics(*args); });
}

}  // namespace ismc::app
