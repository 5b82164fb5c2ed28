#pragma once
/// @file
/// Gain design (`ismc tune`, docs/tune.md): a derivative-free NLopt search over a law's tunable parameters
/// (the controller's parameter table, control/params.hpp, gives each one's range) that minimises a metric of
/// the closed-loop run (sim/metrics.hpp) or maximises the DLCC of Section 4 (analysis/dlcc.hpp), under budgets
/// on other metrics: each joint's chattering index, the fraction of samples whose command is at or beyond an
/// eq. (4.1) bound, the tool errors. Optionally over a set of perturbed scenarios (a Monte Carlo set), whose
/// runs go to the host's thread pool (run/parallel.hpp), aggregated as the worst, the 90th percentile or the
/// mean of the set.
///
/// - Variables: one per (parameter, joint) with per_joint, else one per parameter shared by the tuned joints.
///   Bounds: the table's range, or --range a:b inside it; a table range that starts at 0 starts the search box
///   three decades below the starting value instead (a log bound cannot be 0). A variable whose box is
///   positive and spans at least two decades is searched in log10 space, others linearly.
/// - Constraints: COBYLA and ISRES take them natively (c_i(x) <= 0 with c_i the violation relative to the
///   budget); every other algorithm minimises the exterior penalty f + w sum max(0, c_i), w = 1000 max(|f_0|,
///   1e-12) with f_0 the start's objective. A run that stops (non-finite state, controller error) is
///   infeasible: its objective is 10 times the largest |objective| seen so far (1 if none) and every relative
///   violation 1.
/// - Determinism: evaluations are made in NLopt's order, each a pure function of its variables; the set's runs
///   are aggregated in their index order whatever the thread count; NLopt's random algorithms are seeded with
///   nlopt::srand(seed). The same inputs and seed give the same history, bit for bit.
/// Host-only: the scenario is run through run/run.hpp; nothing here reads or writes files.

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ismc/analysis/dlcc.hpp"
#include "ismc/run/run.hpp"
#include "ismc/run/scenario.hpp"

namespace ismc {

/// How an objective or a budget value is aggregated over a Monte Carlo set.
enum class TuneAggregate {
  worst,  ///< the largest value of a minimised metric / budget (the smallest DLCC)
  p90,    ///< the 90th percentile of a minimised metric / budget (the 10th of the DLCC), linear interpolation
  mean,   ///< the mean over the set
};
const char* to_string(TuneAggregate a) noexcept;
bool parse_aggregate(std::string_view text, TuneAggregate& out) noexcept;

/// One budget: the value of `key` (aggregated over the set) at most `limit`.
struct TuneBudget {
  std::string key;  ///< one of tune_budget_keys()
  double limit = 0.0;
};

/// Settings of a tuning. check_tune_options() refuses what cannot run.
struct TuneOptions {
  std::string objective = "rms_ee_error";  ///< one of tune_objective_keys()
  std::vector<TuneBudget> budgets;
  std::vector<std::string> params;  ///< parameters of the law to tune; empty: every numeric row of its table
  std::vector<int> joints;          ///< 1-based joints whose parameters are tuned; empty: all
  bool per_joint = false;           ///< one variable per (parameter, joint) instead of one shared by the joints
  std::vector<std::pair<std::string, std::pair<double, double>>> ranges;  ///< search box of a parameter
  int max_evals = 100;              ///< closed-loop evaluations, the start included (>= 2)
  unsigned long seed = 1;           ///< nlopt::srand
  std::string algorithm = "cobyla";  ///< one of tune_algorithms()
  TuneAggregate aggregate = TuneAggregate::worst;
  int threads = 0;                  ///< worker threads for the set's runs and the DLCC search (0: all)
  DlccOptions dlcc;                 ///< objective dlcc: the search's settings (criterion and bound resolved)
  double xtol_abs = 1e-4;           ///< NLopt stops when a step moves every variable less (log10 or units)
};

/// The objective keys with a line each: minimised metrics, and dlcc (maximised).
std::vector<std::pair<std::string, std::string>> tune_objective_keys();
/// The budget keys with a line each.
std::vector<std::pair<std::string, std::string>> tune_budget_keys();
/// The algorithm names (cobyla, bobyqa, sbplx, neldermead, praxis, newuoa, isres, crs2, direct, esch).
std::vector<std::string> tune_algorithms();

/// Parses "key=value" of --budget (value a finite number >= 0; torque_bounds takes no value, or 0).
/// Throws InputError(usage) naming the option.
TuneBudget parse_budget(const std::string& text);
/// Parses "key=a:b" of --range. Throws InputError(usage).
std::pair<std::string, std::pair<double, double>> parse_range(const std::string& text);

/// One variable of the search.
struct TuneVariable {
  std::string name;         ///< column name: the parameter ("lambda"), with the joint when per joint ("lambda_2")
  std::string param;        ///< the parameter of the law's table
  std::vector<int> joints;  ///< 0-based joints it sets
  std::string unit;
  double lower = 0.0, upper = 0.0;  ///< search box (parameter units)
  double start = 0.0;               ///< the scenario's value (clipped into the box)
  bool log_space = false;           ///< searched as log10(value)
};

/// The variables of a tuning of scenario `sc` (its law). Throws InputError(usage) for an unknown or choice
/// parameter (naming the law's numeric parameters), a joint out of range, a range outside the table's.
std::vector<TuneVariable> tune_variables(const Scenario& sc, const TuneOptions& options);

/// Empty if the options can run on `sc`, else what is wrong (names the option, expected and found).
std::string check_tune_options(const Scenario& sc, const TuneOptions& options);

/// The scenario with the variables set to x (parameter units).
Scenario with_gains(const Scenario& sc, const std::vector<TuneVariable>& vars, const std::vector<double>& x);
/// The same as --set overrides "controller.NAME=[v1, ..., vn]" (exact decimal text), one per tuned parameter.
std::vector<std::string> gain_overrides(const Scenario& sc, const std::vector<TuneVariable>& vars,
                                        const std::vector<double>& x);

/// One evaluation.
struct TuneEval {
  int eval = 0;                     ///< 0-based, in evaluation order (0 is the start)
  std::vector<double> x;            ///< variables (parameter units)
  double objective = 0.0;           ///< the objective's value (aggregated; NaN if a run stopped)
  std::vector<double> constraints;  ///< each budget's value (aggregated), in the order of the budgets
  bool feasible = false;            ///< every budget met and every run completed
  std::string status;               ///< "ok", or the first stopped run's status ("set run 3: non_finite_state")
  ScenarioResult nominal;           ///< the metrics of the scenario itself (the set's first run with a set)
};

struct TuneProgress {
  int evals = 0;
  int max_evals = 0;
  double best_objective = 0.0;  ///< of the best feasible evaluation so far (NaN if none)
  bool have_feasible = false;
};
using TuneProgressFn = std::function<void(const TuneProgress&)>;

struct TuneResult {
  std::vector<TuneVariable> variables;
  std::vector<TuneBudget> budgets;
  std::string objective;
  bool maximise = false;
  std::string algorithm;
  std::string nlopt_result;  ///< NLopt's return code as text ("MAXEVAL_REACHED", "XTOL_REACHED", ...)
  bool native_constraints = false;  ///< COBYLA/ISRES: constraints given to NLopt; else the penalty
  int set_size = 0;                 ///< runs per evaluation (1 without a set)
  std::vector<TuneEval> history;
  int best = -1;                    ///< index of the best feasible evaluation, -1 if none
  double wall_time_s = 0.0;
};

/// The tuning of scenario `sc`, or of each evaluation over `set` (the perturbed scenarios, same law and joint
/// count) when it is not empty. Throws InputError(usage) if check_tune_options() refuses, or if a set member
/// does not match; Interrupted (run/parallel.hpp) on SIGINT between runs.
TuneResult tune(const Scenario& sc, const std::vector<Scenario>& set, const TuneOptions& options,
                const TuneProgressFn& progress = {});

/// history.csv: eval, the variables by name, objective, each budget by key, feasible, status; numbers as the
/// shortest decimal that reads back to the same double.
std::string tune_history_csv(const TuneResult& r);

}  // namespace ismc
