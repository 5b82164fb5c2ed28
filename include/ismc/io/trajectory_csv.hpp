#pragma once
/// @file
/// The output files of `ismc simulate` (docs/scenario-format.md, "Output"):
/// - trajectory.csv: a header row naming the columns
///     t, q1..qn, qd1..qdn, qdes1..qdesn, qddes1..qddesn, ucmd1..ucmdn, u1..un, corr1..corrn, s1..sn,
///     ee_x, ee_y, ee_z, ee_x_des, ee_y_des, ee_z_des
///   and one row per control sample (run/trace.hpp): q and qd the plant's true angles and speeds, qdes and qddes
///   the reference angles and speeds (q_des, qd_des), ucmd the controller's command, u the torque applied to
///   the plant after the eq. (4.1) clip, corr the correction part of the command (control/controller.hpp),
///   s the sliding variable, ee the tool position of the plant and ee_des the path's. SI units. Every number
///   is the shortest decimal that reads back to the same double (so a reader recomputes exactly what the
///   simulator saw);
/// - summary.json: the run's status and metrics (sim/metrics.hpp) and what was run.
/// Both are written into a temporary file beside the target and renamed over it, so that a failed write
/// leaves no half file; a failure is InputError(ErrorKind::output) naming the path.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ismc/run/run.hpp"
#include "ismc/run/trace.hpp"

namespace ismc {

/// The column names of trajectory.csv for n joints, in file order.
std::vector<std::string> trajectory_csv_columns(int n);

/// Appends the CSV text (header and rows) of a run's trace to out.
void format_trajectory_csv(std::string& out, const Trace& trace);

/// Writes the CSV of a run's trace to path (temporary file, then rename).
void write_trajectory_csv(const std::string& path, const Trace& trace);


/// Writes text to path through a temporary file in the same folder and a rename.
void write_file_atomic(const std::string& path, std::string_view text);

/// The content of summary.json: status (and on failure fail_time, fail_quantity), the metrics with per-joint
/// values as arrays, and what was run (scenario, controller, model, duration, samples, wall time, ...).
nlohmann::json summary_json(const Scenario& scenario, const ScenarioResult& result);

}  // namespace ismc
