#pragma once
// Helpers shared by the subcommands: parsing vectors from the command line, printing JSON.
#include <csignal>
#include <functional>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ismc/campaign/sweep.hpp"
#include "ismc/io/number_list.hpp"
#include "ismc/io/urdf_model.hpp"

namespace ismc::app {

/// Parses "v1,v2,...,vn" into exactly n finite doubles (io/number_list.hpp; any count for n < 0); throws
/// InputError(usage) naming the option, also for an empty text (`--q ''`).
inline std::vector<double> parse_vector(const std::string& option, const std::string& text, int expected_count) {
  return parse_number_list(option, text, expected_count);
}

/// A CLI11 check that refuses an empty (or all-blank) value (`--q ''`, `--out ''`) as a usage error instead of
/// taking it for the option's absence, naming the option and `what` it expects.
CLI::Validator non_empty(const std::string& what);

/// Row-major nested JSON arrays of a matrix; a vector becomes a flat array.
nlohmann::json to_json(const Eigen::MatrixXd& m);
nlohmann::json to_json_vector(const Eigen::VectorXd& v);

/// --criterion: nullopt for an empty text, else ptp or tracking; refuses anything else (InputError(usage)).
std::optional<DlccCriterion> criterion_option(const std::string& text);

/// After Interrupted (run/interrupt.hpp): prints message on stderr, then ends the process as signal `sig` would
/// have (the shell sees 128 + sig; 0: the signal that arrived, else SIGINT). The commands' outputs are whole or
/// absent by then.
[[noreturn]] void end_interrupted(const std::string& message, int sig = 0);

/// Runs body with the MPI job of this process (campaign/sweep.hpp: rank 0 of 1 without a launcher). Under MPI
/// with several ranks an error on one rank ends the whole job with its exit code, so that the other ranks do
/// not wait for it at a barrier.
void with_mpi_job(const std::function<void(const MpiSession&)>& body);

/// Prints JSON to stdout with a trailing newline (full double precision).
void print_json(const nlohmann::json& j);

/// --urdf-root, --urdf-tip and --urdf-motors (io/urdf_model.hpp) on a command that takes a model; they apply when
/// the model is a URDF file.
void add_urdf_options(CLI::App* cmd, UrdfOptions& options);

}  // namespace ismc::app
