// ismc ik: joint angles that put the tool at a position (and orientation), by damped least squares.
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/kinematics/inverse_kinematics.hpp"
#include "ismc/model/dispatch.hpp"

namespace ismc::app {

namespace {
struct IkArgs {
  std::string model, xyz, rpy, seed;
  UrdfOptions urdf;
};

void run_ik(const IkArgs& a) {
  const RobotDescription robot = load_model(a.model, a.urdf);
  const int n = robot.dof();
  const std::vector<double> p = parse_vector("--xyz", a.xyz, 3);
  std::vector<double> rpy;
  if (!a.rpy.empty()) rpy = parse_vector("--rpy", a.rpy, 3);
  std::vector<double> seed(static_cast<std::size_t>(n), 0.0);
  if (!a.seed.empty()) seed = parse_vector("--seed", a.seed, n);
  const int rc = with_dof(n, [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    const Model<double, N> model(robot.params<N>());
    Data<double, N> data(model);
    VecN<double, N> q0;
    for (int i = 0; i < N; ++i) {
      const auto& l = model.link(i);
      q0(i) = seed[static_cast<std::size_t>(i)];
      if (q0(i) < l.q_min || q0(i) > l.q_max)
        throw InputError(ErrorKind::usage, fmt::format("--seed: joint {} = {} is outside its limits [{}, {}]", i + 1,
                                                       q0(i), l.q_min, l.q_max));
    }
    Mat3<double> Rd;
    if (!rpy.empty()) Rd = rot_rpy<double>(rpy[0], rpy[1], rpy[2]);
    const IkResult<double, N> r =
        inverse_kinematics(model, data, Vec3<double>(p[0], p[1], p[2]), rpy.empty() ? nullptr : &Rd, q0);
    nlohmann::json out;
    out["status"] = r.status == Status::ok ? "converged" : to_string(r.status);
    out["q"] = to_json_vector(r.q);
    out["residual"] = r.position_residual;
    out["orientation_residual"] = r.orientation_residual;
    out["iterations"] = r.iterations;
    out["task"] = rpy.empty() ? "position" : "pose";
    print_json(out);
    return r.status == Status::ok ? 0 : static_cast<int>(ErrorKind::unreachable);
  });
  if (rc != 0)
    throw InputError(ErrorKind::unreachable,
                     fmt::format("ik: target ({}, {}, {}) m not reached within the joint limits", p[0], p[1], p[2]));
}
}  // namespace

void register_ik(CLI::App& app) {
  auto args = std::make_shared<IkArgs>();
  CLI::App* cmd = app.add_subcommand("ik", "inverse kinematics by damped least squares, inside the joint limits");
  cmd->add_option("--model", args->model, "built-in model name, model file or URDF file")->required();
  add_urdf_options(cmd, args->urdf);
  non_empty(cmd->add_option("--xyz", args->xyz, "tool position x,y,z (m) in the world frame"))->required();
  non_empty(cmd->add_option("--rpy", args->rpy, "tool orientation roll,pitch,yaw (rad, fixed axes x-y-z); position only if absent"));
  non_empty(cmd->add_option("--seed", args->seed, "starting joint angles (rad), default 0"));
  cmd->callback([args] { run_ik(*args); });
}

}  // namespace ismc::app
