#include "cli_util.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/run/interrupt.hpp"

namespace ismc::app {

std::optional<DlccCriterion> criterion_option(const std::string& text) {
  if (text.empty()) return std::nullopt;
  DlccCriterion c;
  if (!parse_criterion(text, c))
    throw InputError(ErrorKind::usage, fmt::format("--criterion: expected ptp or tracking, found '{}'", text));
  return c;
}

CLI::Validator non_empty(const std::string& what) {
  return CLI::Validator(
      [what](std::string& value) {
        return value.find_first_not_of(' ') == std::string::npos
                   ? fmt::format("expected {}, found an empty text", what)
                   : std::string();
      },
      "", "NON_EMPTY");
}

void end_interrupted(const std::string& message, int sig) {
  std::fprintf(stderr, "\nismc: %s\n", message.c_str());
  std::fflush(stderr);
  if (sig == 0) sig = interrupt_signal() != 0 ? interrupt_signal() : SIGINT;
  ::signal(sig, SIG_DFL);
  ::raise(sig);
  throw InputError(ErrorKind::output, "interrupted");
}

void with_mpi_job(const std::function<void(const MpiSession&)>& body) {
  const MpiSession mpi;
  if (!mpi.active() || mpi.size() == 1) {
    body(mpi);
    return;
  }
  try {
    body(mpi);
  } catch (const InputError& e) {
    std::fprintf(stderr, "ismc: rank %d: %s\n", mpi.rank(), e.what());
    std::fflush(stderr);
    mpi.abort(e.exit_code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismc: rank %d: internal error: %s\n", mpi.rank(), e.what());
    std::fflush(stderr);
    mpi.abort(1);
  }
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json to_json_vector(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

void print_json(const nlohmann::json& j) {
  const std::string s = j.dump(2);
  std::fwrite(s.data(), 1, s.size(), stdout);
  std::fputc('\n', stdout);
}

void add_urdf_options(CLI::App* cmd, UrdfOptions& options) {
  cmd->add_option("--urdf-root", options.root, "URDF: the link the chain starts from (default: the URDF root)");
  cmd->add_option("--urdf-tip", options.tip, "URDF: the link whose frame is the tool (default: the end of the unique chain)");
  cmd->add_flag("--urdf-motors", options.motors_from_limits,
                "URDF: read each joint's <limit effort velocity> as the motor line of eq. (4.1)");
}

}  // namespace ismc::app
