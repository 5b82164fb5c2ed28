#pragma once
/// @file
/// Dynamic load carrying capacity (DLCC), Section 4 and Fig. 4 of the paper (docs/dlcc.md): the largest
/// payload the arm carries under a controller while the actuator limits of eq. (4.1),
///     u_max,i = u_s,i - (u_s,i / w_nl,i) qd_i,   u_min,i = -u_s,i - (u_s,i / w_nl,i) qd_i,
/// act on the plant, with
/// - point to point (Fig. 4a, criterion ptp): the tool position error |p(q) - p_des| at the end of the window
///   (by default the last sample of the run) at most the bound delta (metres; the paper's delta = 0.02 is
///   read as 0.02 m of tool position error);
/// - trajectory tracking (Fig. 4b, criterion tracking): every commanded torque strictly inside its eq. (4.1)
///   bounds at the actual joint speed over the WHOLE motion, from t = 0 to the window's end, and the path error
///   |p(q) - p_des| at most the bound (the paper: 10 mm) over the path window. The path window opens at a time
///   fixed before the search, the same for every payload: the window's start (default t = 0, the path start,
///   for an arm that starts on the path) or, with from_path_start, the first sample at which the zero-payload
///   run's tool is within the bound. It never opens after the reference's motion ends
///   (reference_motion_end_s()).
/// The payload is the plant's (Scenario::robot.payload.mass, a point mass at the model's payload offset); the
/// controller keeps the scenario's nominal payload, so the payload is the uncertainty the controller has to
/// reject. Each payload is one closed-loop run of run_scenario() whose trace the criterion reads; runs are
/// independent and go to the host's thread pool (run/parallel.hpp; each worker owns its copy of the scenario
/// and its trace storage, and run_scenario builds its own model, controller and data).
///
/// Search (Fig. 4 raises the load step by step): a coarse scan m = 0, step, 2 step, ... up to max_kg that goes
/// on extra_steps beyond the first failure to see whether a heavier payload passes again (a non-monotonic
/// response, reported with the masses instead of being hidden), then a P-section of the bracket
/// [last pass, first failure] with P = the number of threads (P = 1 is bisection) until it is at most the
/// tolerance wide. The capacity is the lower end of the final bracket: every payload tried below it passed.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ismc/run/run.hpp"
#include "ismc/run/scenario.hpp"

namespace ismc {

enum class DlccCriterion {
  ptp,       ///< Fig. 4a: final tool error within the bound
  tracking,  ///< Fig. 4b: commanded torques inside eq. (4.1) from t = 0, path error within the bound over the window
};

/// "ptp" or "tracking".
const char* to_string(DlccCriterion c) noexcept;

/// Parses "ptp" or "tracking"; false for anything else.
bool parse_criterion(const std::string& text, DlccCriterion& out) noexcept;

/// The criterion a scenario's trajectory calls for: ptp for a joint-space or point-to-point trajectory
/// (joint_quintic, ptp), tracking for a Cartesian path (cartesian_polynomial, line, circle).
DlccCriterion default_criterion(const Scenario& scenario) noexcept;

/// The paper's bound for a criterion: 0.02 m (delta of Section 6.2.1) for ptp, 0.010 m for tracking (6.2.2).
double default_bound_m(DlccCriterion c) noexcept;

/// Why a payload failed (or, for the capacity, what binds it).
enum class DlccConstraint {
  none,          ///< passed (or nothing bound: no failure up to max_kg)
  final_error,   ///< ptp: the tool error at the end of the window exceeds the bound
  torque_bound,  ///< tracking: a commanded torque reached an eq. (4.1) bound (from t = 0 to the window's end)
  path_error,    ///< tracking: the path error exceeded the bound inside the path window
  off_path,      ///< tracking from the path start: the zero-payload run's tool never came within the bound of
                 ///< the path before the reference's motion ended, so no path window can open
  run_stopped,   ///< the simulation stopped (non-finite state, controller error, singular M)
};

/// "none", "final_error", "torque_bound", "path_error", "off_path", "run_stopped".
const char* to_string(DlccConstraint c) noexcept;

/// Search settings. check_dlcc_options() refuses what cannot run.
struct DlccOptions {
  DlccCriterion criterion = DlccCriterion::ptp;
  double bound_m = 0.02;        ///< error bound (m), > 0
  double step_kg = 0.1;         ///< coarse scan step (kg), > 0
  double tolerance_kg = 0.001;  ///< width of the final bracket (kg), > 0
  double max_kg = 20.0;         ///< heaviest payload scanned (kg), >= 0
  int extra_steps = 3;          ///< scan steps run beyond the first failure (non-monotonic check), >= 0
  /// Window [window_start_s, window_end_s] (s); the end is clipped to the run's duration. ptp: the error is read
  /// at its end. tracking: the path error is judged from its start (which must not be after the reference's
  /// motion ends), the eq. (4.1) torque bounds from t = 0; both up to its end.
  double window_start_s = 0.0;
  double window_end_s = std::numeric_limits<double>::infinity();
  /// Tracking: open the path window at the first sample (at or after window_start_s) at which the tool of the
  /// zero-payload run is within bound_m of the path. That time is found by one run before the search and is
  /// the same for every payload tried; if the zero-payload tool does not get there before the reference's
  /// motion ends, the search ends with dlcc 0 and the constraint off_path. Ptp ignores it.
  bool from_path_start = false;
  int threads = 0;  ///< worker threads; 0 = std::thread::hardware_concurrency()
};

/// Empty if the options can run, else what is wrong (names the option, the expected and the given value).
std::string check_dlcc_options(const DlccOptions& o);

/// One payload, one run.
struct DlccTrial {
  double mass_kg = 0.0;
  bool pass = false;
  std::string phase;    ///< "scan" or "refine"
  std::string status;   ///< the run's status ("ok", "non_finite_state", ...)
  double run_end_s = 0.0;       ///< time of the run's last sample (s)
  double window_start_s = 0.0;  ///< where the path window opened (the same for every payload of a search)
  double window_end_s = 0.0;
  double start_ee_error_m = 0.0;       ///< tool error at t = 0 (m): how far from the path the arm starts
  double final_ee_error_m = 0.0;       ///< tool error at the window's last sample (m)
  double max_path_error_m = 0.0;       ///< max tool error inside the window (m)
  double max_path_error_time_s = 0.0;  ///< when (s)
  /// The eq. (4.1) bound statistics cover the samples from t = 0 to the window's end (the whole motion).
  bool bound_touched = false;          ///< some command reached an eq. (4.1) bound
  int first_bound_joint = 0;           ///< 1-based joint whose command first reached a bound; 0: none
  double first_bound_time_s = 0.0;
  bool first_bound_upper = false;
  int most_saturated_joint = 0;        ///< 1-based joint with the most samples at a bound; 0: none
  double most_saturated_fraction = 0.0;  ///< its fraction of the samples from t = 0 to the window's end
  bool most_saturated_upper = false;   ///< at its upper bound more often than at its lower one
  Eigen::VectorXd max_abs_torque;      ///< max |u_cmd| over the run, per joint (N m)
  // Why it failed (constraint none when it passed).
  DlccConstraint constraint = DlccConstraint::none;
  int joint = 0;           ///< 1-based joint of the failure (0 when no joint is involved)
  double time_s = 0.0;     ///< when the failing criterion was first violated (ptp: the window's end)
  std::string bound;       ///< "upper", "lower" or "" (torque bounds; ptp: the most saturated joint's side)
  double value = 0.0;      ///< the failing error (m); NaN for a torque bound (the record keeps only the side)
  double limit = 0.0;      ///< the bound it was held against (m); NaN for a torque bound
};

/// The capacity and how it was found.
struct DlccResult {
  DlccCriterion criterion = DlccCriterion::ptp;
  double bound_m = 0.0;
  double window_start_s = 0.0;  ///< the path window's start (s): as asked, or the zero-payload entry time
  double window_end_s = 0.0;    ///< the window's end, clipped to the run (s)
  bool from_path_start = false;
  double motion_end_s = 0.0;    ///< reference_motion_end_s() of the scenario (s); 0 from search_dlcc alone
  double dlcc_kg = 0.0;         ///< the capacity: the largest passing payload of the final bracket
  double first_fail_kg = 0.0;   ///< the smallest failing payload of the final bracket (= dlcc + <= tolerance)
  bool bracketed = false;       ///< a failure was found (false: every payload up to max_kg passed)
  bool zero_payload_fails = false;  ///< the arm fails without payload: dlcc 0, the binding is that run's
  bool non_monotonic = false;   ///< some payload above a failure passed again
  std::vector<double> passes_above_failure_kg;  ///< those payloads (kg)
  DlccTrial binding;            ///< the run at first_fail_kg (its constraint, joint, time, bound)
  int iterations = 0;           ///< closed-loop runs made (with from_path_start: + the zero-payload entry run)
  int runs_at_bound = 0;        ///< runs of the search in which some command reached an eq. (4.1) bound
  int refine_rounds = 0;        ///< rounds of the P-section
  int threads = 1;
  double wall_time_s = 0.0;
  std::vector<DlccTrial> tried;  ///< every payload tried, in increasing mass
};

/// Progress of a search, reported after each run (from a worker thread, one call at a time).
struct DlccProgress {
  int runs_done = 0;
  const char* phase = "";  ///< "scan" or "refine"
  double mass_kg = 0.0;    ///< payload of the run just finished
  bool pass = false;
  double lo_kg = 0.0, hi_kg = 0.0;  ///< bracket so far (hi = +inf before the first failure)
};
using DlccProgressFn = std::function<void(const DlccProgress&)>;

/// When the reference's motion ends (s): the time of the last sample at which the desired tool point still
/// changes (the path then holds its end point; a path that moves to the end of the run gives the run's end).
double reference_motion_end_s(const Scenario& scenario);

/// Runs one payload (plant payload mass set to mass_kg) and applies the criterion, the path window opening at
/// options.window_start_s as given (from_path_start is resolved by find_dlcc(), before its search). Throws what
/// run_scenario throws (std::logic_error for a scenario that was not validated).
DlccTrial evaluate_payload(const Scenario& scenario, double mass_kg, const DlccOptions& options);

/// The DLCC search on a scenario: search_dlcc() with evaluate_payload() as the evaluation, one scenario copy per
/// worker; with from_path_start, one zero-payload run first fixes the path window's start. Throws
/// InputError(usage) if check_dlcc_options() refuses the options, the window starts after the run ends, or (tracking)
/// the window starts after the reference's motion ends.
DlccResult find_dlcc(const Scenario& scenario, const DlccOptions& options, const DlccProgressFn& progress = {});

/// The evaluation of one payload by worker `worker` (0 .. threads - 1): pass or fail and why. Worker w is only
/// ever called from one thread at a time, different workers concurrently.
using DlccEvaluator = std::function<DlccTrial(int worker, double mass_kg)>;

/// The search itself (scan, non-monotonic check, P-section), for any evaluation. Of the options it uses step,
/// tolerance, max, extra_steps and threads; criterion, bound and window are copied into the result as given.
DlccResult search_dlcc(const DlccOptions& options, const DlccEvaluator& evaluate, const DlccProgressFn& progress = {});

/// The scenario with another controller law: the parameters of the scenario that the new law has too, with
/// the same name, the same unit and a value inside its range, are kept (lambda for every law; f_b between
/// ismc, smc and bl_smc); every other parameter takes the new law's default. The nominal payload is kept.
/// kept receives the names of the parameters kept (may be null).
Scenario with_controller(const Scenario& scenario, ControllerType type, std::vector<std::string>* kept = nullptr);

}  // namespace ismc
