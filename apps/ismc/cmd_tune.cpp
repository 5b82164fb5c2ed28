// ismc tune: gain design with NLopt (campaign/tune.hpp, docs/tune.md): DIR/tuned.yaml (the scenario with the
// tuned gains), DIR/history.csv (one row per evaluation) and DIR/result.json; a JSON summary on stdout.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/campaign/tune.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/scenario_rewrite.hpp"
#include "ismc/io/sweep_spec.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/io/yaml_util.hpp"

namespace ismc::app {

namespace {

struct TuneArgs {
  std::string scenario;
  std::string objective;
  std::vector<std::string> budgets;
  std::string out;
  std::string params;
  std::string joints;
  bool per_joint = false;
  std::vector<std::string> ranges;
  int max_evals = 100;
  unsigned long seed = 1;
  std::string algorithm = "cobyla";
  std::string aggregate = "worst";
  int threads = 0;
  std::vector<std::string> sets;
  std::string over;
  std::string criterion;
  std::optional<double> bound;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<int> parse_joints(const std::string& text) {
  std::vector<int> out;
  if (text.empty() || text == "all") return out;
  for (const std::string& s : split(text)) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || v < 1 || v > 64)
      throw InputError(ErrorKind::usage,
                       fmt::format("--joints: expected all or a comma-separated list of joint numbers (1-based), "
                                   "found '{}'",
                                   text));
    out.push_back(static_cast<int>(v));
  }
  return out;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// Whether two runs gave the same status and metrics, bit for bit (the wall time aside).
bool same_run(const ScenarioResult& a, const ScenarioResult& b) {
  const auto eq = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    if (x.size() != y.size()) return false;
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!(x(i) == y(i)) && !(std::isnan(x(i)) && std::isnan(y(i)))) return false;
    return true;
  };
  return a.ok == b.ok && a.status == b.status && a.samples == b.samples && eq(a.max_abs_torque, b.max_abs_torque) &&
         eq(a.max_abs_applied, b.max_abs_applied) && eq(a.max_abs_correction, b.max_abs_correction) &&
         eq(a.chattering_index, b.chattering_index) && eq(a.max_joint_error, b.max_joint_error) &&
         eq(a.rms_joint_error, b.rms_joint_error) && eq(a.saturated_fraction, b.saturated_fraction) &&
         a.max_ee_error == b.max_ee_error && a.rms_ee_error == b.rms_ee_error && a.final_ee_error == b.final_ee_error &&
         a.energy_abs_power == b.energy_abs_power && a.energy_torque_sq == b.energy_torque_sq;
}

/// The metrics of a run that `ismc simulate` reports, without the wall time (so that result.json compares).
nlohmann::json metrics_json(const Scenario& sc, const ScenarioResult& r) {
  nlohmann::json j = summary_json(sc, r);
  for (const char* k : {"wall_time", "real_time_factor", "scenario", "source", "description"}) j.erase(k);
  return j;
}

/// A progress line on stderr, only when it is a terminal.
TuneProgressFn progress_fn(bool& dirty) {
  if (::isatty(STDERR_FILENO) != 1) return {};
  return [&dirty](const TuneProgress& p) {
    const std::string best = p.have_feasible ? fmt::format("{:.6g}", p.best_objective) : std::string("none feasible");
    std::fprintf(stderr, "\r\033[Ktune: %d/%d evaluations, best %s", p.evals, p.max_evals, best.c_str());
    std::fflush(stderr);
    dirty = true;
  };
}

void run_tune(const TuneArgs& a) {
  // Everything the command line says is checked before the scenario is read and anything runs.
  TuneOptions o;
  o.objective = a.objective;
  for (const std::string& b : a.budgets) o.budgets.push_back(parse_budget(b));
  for (std::size_t i = 0; i < o.budgets.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (o.budgets[k].key == o.budgets[i].key)
        throw InputError(ErrorKind::usage, fmt::format("--budget: expected each key once, found '{}' again", o.budgets[i].key));
  if (!a.params.empty()) o.params = split(a.params);
  o.joints = parse_joints(a.joints);
  o.per_joint = a.per_joint;
  for (const std::string& r : a.ranges) o.ranges.push_back(parse_range(r));
  o.max_evals = a.max_evals;
  o.seed = a.seed;
  o.algorithm = a.algorithm;
  if (!parse_aggregate(a.aggregate, o.aggregate))
    throw InputError(ErrorKind::usage, fmt::format("--aggregate: expected worst, p90 or mean, found '{}'", a.aggregate));
  o.threads = a.threads;
  const std::optional<DlccCriterion> criterion = criterion_option(a.criterion);
  if (a.bound && !(*a.bound > 0.0 && std::isfinite(*a.bound)))
    throw InputError(ErrorKind::usage, fmt::format("--bound: expected a finite number > 0 (m), found {}", *a.bound));

  const Scenario sc = load_scenario(a.scenario, a.sets);
  o.dlcc.criterion = criterion ? *criterion : default_criterion(sc);
  o.dlcc.bound_m = a.bound ? *a.bound : default_bound_m(o.dlcc.criterion);
  if (const std::string bad = check_tune_options(sc, o); !bad.empty()) throw InputError(ErrorKind::usage, "--" + bad);
  const std::vector<TuneVariable> vars = tune_variables(sc, o);  // refuses unknown parameters and joints

  // The Monte Carlo set: the scenario with each run's overrides of the sweep spec (io/sweep_spec.hpp).
  std::vector<Scenario> set;
  if (!a.over.empty()) {
    const SweepSpec spec = load_sweep_spec(a.over);
    std::error_code eq_ec;
    if (!std::filesystem::equivalent(spec.scenario_path, a.scenario, eq_ec))
      throw InputError(ErrorKind::usage,
                       fmt::format("--over {}: expected a spec of the tuned scenario {}, found one of {}", a.over,
                                   a.scenario, spec.scenario_path));
    for (const std::string& key : spec.keys())
      for (const TuneVariable& v : vars)
        if (key == "controller." + v.param)
          throw InputError(ErrorKind::usage,
                           fmt::format("--over {}: expected no axis on a tuned parameter, found {}", a.over, key));
    set.reserve(spec.run_count());
    for (std::size_t run = 0; run < spec.run_count(); ++run) {
      std::vector<std::string> ov = a.sets;
      for (const std::string& x : spec.overrides(run, sc.dof())) ov.push_back(x);
      set.push_back(load_scenario(a.scenario, ov));
    }
  }

  const std::string dir = a.out;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(ErrorKind::output, fmt::format("{}: cannot create the output folder: {}", dir,
                                                    ec ? ec.message() : std::string("not a folder")));
  const std::filesystem::path d(dir);

  TuneResult r;
  {
    bool dirty = false;
    r = tune(sc, set, o, progress_fn(dirty));
    if (dirty) std::fputs("\r\033[K", stderr);
  }

  nlohmann::json j;
  j["scenario"] = sc.name;
  j["source"] = sc.source;
  j["controller"] = to_string(sc.controller);
  j["objective"] = {{"key", r.objective}, {"sense", r.maximise ? "maximise" : "minimise"}};
  if (r.maximise)
    j["objective"]["dlcc"] = {{"criterion", to_string(o.dlcc.criterion)}, {"bound", o.dlcc.bound_m}};
  j["algorithm"] = r.algorithm;
  j["constraints"] = r.budgets.empty() ? "none" : r.native_constraints ? "native" : "penalty";
  j["seed"] = o.seed;
  j["max_evals"] = o.max_evals;
  j["evals"] = r.history.size();
  j["nlopt_result"] = r.nlopt_result;
  j["set"] = set.empty() ? nlohmann::json(nullptr)
                         : nlohmann::json{{"spec", a.over}, {"runs", set.size()}, {"aggregate", to_string(o.aggregate)}};
  const TuneEval& start = r.history.front();
  // The metrics of the scenario itself (with a set, the evaluations' runs are the set's).
  const ScenarioResult start_run = set.empty() ? start.nominal : run_scenario(with_gains(sc, r.variables, start.x));
  const TuneEval* best = r.best >= 0 ? &r.history[static_cast<std::size_t>(r.best)] : nullptr;
  nlohmann::json vj = nlohmann::json::array();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const TuneVariable& v = r.variables[i];
    std::vector<int> joints;
    for (int k : v.joints) joints.push_back(k + 1);
    vj.push_back({{"name", v.name}, {"param", v.param}, {"joints", joints}, {"unit", v.unit}, {"lower", v.lower},
                  {"upper", v.upper}, {"log_space", v.log_space}, {"start", start.x[i]},
                  {"best", best ? nlohmann::json(best->x[i]) : nlohmann::json(nullptr)}});
  }
  j["variables"] = std::move(vj);
  nlohmann::json bj = nlohmann::json::array();
  for (std::size_t b = 0; b < r.budgets.size(); ++b)
    bj.push_back({{"key", r.budgets[b].key}, {"limit", r.budgets[b].limit}, {"start", num(start.constraints[b])},
                  {"best", best ? num(best->constraints[b]) : nlohmann::json(nullptr)}});
  j["budgets"] = std::move(bj);
  j["start"] = {{"eval", 0}, {"objective", num(start.objective)}, {"feasible", start.feasible},
                {"status", start.status}, {"metrics", start_run.samples > 0 ? metrics_json(sc, start_run)
                                                                               : nlohmann::json(nullptr)}};
  const std::string history = tune_history_csv(r);
  const std::string history_path = (d / "history.csv").string();
  const std::string result_path = (d / "result.json").string();
  const std::string tuned_path = (d / "tuned.yaml").string();
  j["wall_time"] = r.wall_time_s;

  if (best == nullptr) {
    j["best"] = nullptr;
    j["output"] = {{"dir", dir}, {"history", history_path}, {"result", result_path}, {"tuned", nullptr}};
    write_file_atomic(history_path, history);
    write_file_atomic(result_path, j.dump(2) + "\n");
    print_json(j);
    throw InputError(ErrorKind::unreachable,
                     fmt::format("{}: no feasible gains in {} evaluations (the budgets are not met; {} has them all)",
                                 sc.name, r.history.size(), history_path));
  }

  // The tuned scenario: the file with the command line's overrides and the tuned gains, re-read and re-run: it
  // must give the best evaluation's numbers exactly before anything is written.
  std::vector<std::string> overrides = a.sets;
  overrides.push_back("name=" + yaml::format_string(sc.name + "_tuned"));
  for (const std::string& g : gain_overrides(sc, r.variables, best->x)) overrides.push_back(g);
  std::string comment = fmt::format(
      "{} with gains tuned by `ismc tune` (docs/tune.md): objective {} ({}), {} evaluations of {}, seed {}", sc.source,
      r.objective, r.maximise ? "maximised" : "minimised", r.history.size(), r.algorithm, o.seed);
  for (const TuneBudget& b : r.budgets) comment += fmt::format("\nbudget {} <= {}", b.key, b.limit);
  const std::string tuned_text = rewrite_scenario_yaml(a.scenario, overrides, dir, comment);
  const Scenario tuned = parse_scenario(tuned_text, tuned_path, dir);
  const ScenarioResult rerun = run_scenario(tuned);
  if (!same_run(rerun, set.empty() ? best->nominal : run_scenario(with_gains(sc, r.variables, best->x))))
    throw std::logic_error(fmt::format("{}: the tuned scenario does not re-simulate to the best evaluation's metrics",
                                       tuned_path));
  j["best"] = {{"eval", best->eval}, {"objective", num(best->objective)}, {"feasible", true}, {"status", best->status},
               {"metrics", metrics_json(tuned, rerun)}};
  j["reproduced"] = true;
  j["output"] = {{"dir", dir}, {"history", history_path}, {"result", result_path}, {"tuned", tuned_path}};
  write_file_atomic(history_path, history);
  write_file_atomic(result_path, j.dump(2) + "\n");
  write_file_atomic(tuned_path, tuned_text);
  print_json(j);
}

}  // namespace

void register_tune(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* cmd = app.add_subcommand("tune", "gain design with NLopt: DIR/tuned.yaml, DIR/history.csv (docs/tune.md)");
  cmd->add_option("scenario", a->scenario, "scenario file (docs/scenario-format.md)")->required();
  std::string objectives;
  for (const auto& [k, doc] : tune_objective_keys()) objectives += (objectives.empty() ? "" : ", ") + k;
  std::string budgets;
  for (const auto& [k, doc] : tune_budget_keys()) budgets += (budgets.empty() ? "" : ", ") + k;
  std::string algorithms;
  for (const std::string& n : tune_algorithms()) algorithms += (algorithms.empty() ? "" : ", ") + n;
  cmd->add_option("--objective", a->objective, "minimised metric or dlcc (maximised): " + objectives)->required();
  cmd->add_option("--budget", a->budgets, "KEY=VALUE constraint, repeatable: " + budgets)->allow_extra_args(false);
  non_empty(cmd->add_option("--out", a->out, "output folder: tuned.yaml, history.csv, result.json"))->required();
  cmd->add_option("--params", a->params, "comma-separated parameters of the law (default: every numeric one)");
  cmd->add_option("--joints", a->joints, "all or 1-based joints whose parameters are tuned (default all)");
  cmd->add_flag("--per-joint", a->per_joint, "one variable per joint instead of one shared by the tuned joints");
  cmd->add_option("--range", a->ranges, "PARAM=LOW:HIGH search box inside the parameter's table range (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--max-evals", a->max_evals, "closed-loop evaluations, the start included")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of NLopt's random algorithms (nlopt::srand)")->capture_default_str();
  cmd->add_option("--algorithm", a->algorithm, "NLopt algorithm: " + algorithms)->capture_default_str();
  cmd->add_option("--over", a->over, "sweep spec (docs/sweeps.md) of SCENARIO: its runs are the set each evaluation "
                                     "runs (objective and budgets aggregated over them)");
  cmd->add_option("--aggregate", a->aggregate, "over a set: worst, p90 or mean")->capture_default_str();
  cmd->add_option("--threads", a->threads, "worker threads (0: one per hardware thread)")->capture_default_str();
  cmd->add_option("--criterion", a->criterion, "objective dlcc: ptp or tracking (default: the scenario's)");
  cmd->add_option("--bound", a->bound, "objective dlcc: error bound in metres (default: the criterion's)");
  cmd->add_option("--set", a->sets, "override a scenario value before validation, e.g. sim.duration=3 (repeatable)")
      ->allow_extra_args(false);
  cmd->callback([a] { run_tune(*a); });
}

}  // namespace ismc::app
