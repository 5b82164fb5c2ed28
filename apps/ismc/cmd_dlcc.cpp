// ismc dlcc: the dynamic load carrying capacity of Section 4 / Fig. 4 for a scenario (analysis/dlcc.hpp,
// docs/dlcc.md): JSON on stdout, optionally DIR/dlcc.json and DIR/tried.csv; --compare for several laws.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/analysis/dlcc.hpp"
#include "ismc/campaign/sweep.hpp"
#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/dlcc_json.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/staged_directory.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc::app {

namespace {

struct DlccArgs {
  std::string scenario;
  std::string criterion;
  std::string controller;
  std::optional<double> bound;
  double step = 0.1;
  double tolerance = 0.001;
  double max = 20.0;
  int extra_steps = 3;
  int threads = 0;
  std::string window;
  bool from_path_start = false;
  std::string out;
  std::vector<std::string> sets;
  std::string compare;
  bool table = false;
  long monte_carlo = 0;
  std::vector<std::string> vary;
  long long seed = 1;
};

/// The registry's keywords (control/registry.hpp), "smc, bl_smc, ...".
std::string law_keywords() {
  std::string out;
  for (const LawInfo& l : kLaws) out.append(out.empty() ? "" : ", ").append(l.keyword);
  return out;
}

/// A law of the registry by its keyword.
ControllerType parse_law(const std::string& option, const std::string& text) {
  for (const LawInfo& l : kLaws)
    if (text == l.keyword) return l.type;
  throw InputError(ErrorKind::usage, fmt::format("{}: expected one of {}, found '{}'", option, law_keywords(), text));
}

std::vector<ControllerType> parse_laws(const std::string& text) {
  std::vector<ControllerType> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(parse_law("--compare", text.substr(start, comma == std::string::npos ? comma : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}


std::string csv_header(int n) {
  std::string h =
      "controller,search,mass_kg,pass,phase,status,window_start_s,window_end_s,final_ee_error_m,max_path_error_m,"
      "max_path_error_time_s,first_bound_joint,first_bound_time_s,first_bound,most_saturated_joint,"
      "most_saturated_fraction,constraint,joint,time_s,start_ee_error_m,bound_touched";
  for (int i = 1; i <= n; ++i) h += fmt::format(",max_abs_torque{}", i);
  return h + "\n";
}

void csv_rows(std::string& out, const std::string& law, const char* search, const DlccResult& r) {
  for (const DlccTrial& t : r.tried) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", law, search, t.mass_kg,
                       t.pass ? 1 : 0, t.phase, t.status, t.window_start_s, t.window_end_s, t.final_ee_error_m,
                       t.max_path_error_m, t.max_path_error_time_s, t.first_bound_joint, t.first_bound_time_s,
                       t.first_bound_joint > 0 ? (t.first_bound_upper ? "upper" : "lower") : "",
                       t.most_saturated_joint, t.most_saturated_fraction, to_string(t.constraint), t.joint, t.time_s,
                       t.start_ee_error_m, t.bound_touched ? 1 : 0);
    for (Eigen::Index i = 0; i < t.max_abs_torque.size(); ++i) out += fmt::format(",{}", t.max_abs_torque(i));
    out += '\n';
  }
}

/// A progress line on stderr, only when it is a terminal.
class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), tty_(::isatty(STDERR_FILENO) == 1) {}
  DlccProgressFn fn() {
    if (!tty_) return {};
    return [this](const DlccProgress& p) {
      const std::lock_guard<std::mutex> lock(mutex_);
      const std::string hi = std::isfinite(p.hi_kg) ? fmt::format("{:.4f}", p.hi_kg) : std::string("?");
      std::fprintf(stderr, "\r\033[Kdlcc %s: %s, %d runs, m = %.4f kg %s, bracket [%.4f, %s] kg", label_.c_str(),
                   p.phase, p.runs_done, p.mass_kg, p.pass ? "passes" : "fails", p.lo_kg, hi.c_str());
      std::fflush(stderr);
      dirty_ = true;
    };
  }
  ~Progress() {
    if (dirty_) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
    }
  }

 private:
  std::string label_;
  bool tty_;
  bool dirty_ = false;
  std::mutex mutex_;
};

/// One search.
struct Search {
  DlccResult main;
};

Search search(const Scenario& sc, const DlccOptions& o, const std::string& label) {
  Search s;
  Progress p(label);
  s.main = find_dlcc(sc, o, p.fn());
  return s;
}

/// What a tracking search that fails without payload says about the start (the reading is reported as it
/// is, not replaced by another criterion).
std::string zero_payload_note(const DlccResult& r) {
  const DlccTrial& b = r.binding;
  std::string why = to_string(b.constraint);
  if (b.joint > 0) why += fmt::format(" joint {}", b.joint);
  if (!b.bound.empty() && b.constraint == DlccConstraint::torque_bound) why += " " + b.bound;
  if (b.constraint != DlccConstraint::off_path) why += fmt::format(" at t = {:.3f} s", b.time_s);
  return fmt::format(
      "without payload the tracking criterion already fails ({}); the tool starts {:.3f} m from the path{}. The "
      "eq. (4.1) torque bounds are judged from t = 0, so no payload passes from this start; a start on the path "
      "(no trajectory.initial_q: the arm starts at the reference's first sample) measures the capacity on the path",
      why, b.start_ee_error_m,
      b.start_ee_error_m > r.bound_m ? fmt::format(", outside the {:g} mm bound", r.bound_m * 1e3) : std::string());
}

nlohmann::json search_json(const Search& s, const DlccOptions& o) {
  nlohmann::json j = dlcc_result_json(s.main, o);
  j["note"] = s.main.criterion == DlccCriterion::tracking && s.main.zero_payload_fails
                  ? nlohmann::json(zero_payload_note(s.main))
                  : nlohmann::json(nullptr);
  return j;
}

void warn(const std::string& law, const DlccResult& r) {
  if (r.non_monotonic) {
    std::string m;
    for (double x : r.passes_above_failure_kg) m += fmt::format("{}{:.4g}", m.empty() ? "" : ", ", x);
    std::fprintf(stderr,
                 "ismc dlcc: %s: non-monotonic response: payloads above the first failure (%.4g kg) pass again "
                 "(%s kg); dlcc_kg is the capacity below the first failure\n",
                 law.c_str(), r.first_fail_kg, m.c_str());
  }
  if (!r.bracketed)
    std::fprintf(stderr, "ismc dlcc: %s: every payload up to --max %.4g kg passes; the capacity is at least that\n",
                 law.c_str(), r.dlcc_kg);
}

std::string binding_text(const DlccResult& r) {
  if (!r.bracketed) return "none up to max";
  const DlccTrial& b = r.binding;
  std::string s = to_string(b.constraint);
  if (b.joint > 0) s += fmt::format(" joint {}", b.joint);
  if (!b.bound.empty() && b.constraint != DlccConstraint::run_stopped) s += " " + b.bound;
  return s + fmt::format(" at t = {:.3f} s", b.time_s);
}

std::string compare_table(const std::vector<std::string>& laws, const std::vector<Search>& rows) {
  std::string out = fmt::format("{:<8} {:>10} {:>10}  {:<44} {:>5}  {}\n", "law", "dlcc [kg]", "fail [kg]",
                                "binding", "runs", "runs at a motor bound");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DlccResult& r = rows[i].main;
    const std::string fail = r.bracketed ? fmt::format("{:.4f}", r.first_fail_kg) : std::string("-");
    const std::string on = fmt::format("{} of {}", r.runs_at_bound, r.iterations);
    out += fmt::format("{:<8} {:>10.4f} {:>10}  {:<44} {:>5}  {}{}\n", laws[i], r.dlcc_kg, fail, binding_text(r),
                       r.iterations, on, r.non_monotonic ? "  NON-MONOTONIC" : "");
  }
  return out;
}

void write_outputs(const std::string& dir, const nlohmann::json& j, const std::string& csv) {
  // Staged and renamed into place whole (io/staged_directory.hpp).
  report::StagedDirectory staged(dir, "dlcc", {"tried.csv", "dlcc.json"});
  write_file_atomic((staged.path() / "tried.csv").string(), csv);
  write_file_atomic((staged.path() / "dlcc.json").string(), j.dump(2) + "\n");
  staged.commit();
}

/// The capacity's statistics of a finished Monte Carlo set (rank 0).
void print_monte_carlo(const DlccArgs& a, const SweepReport& rep) {
  const nlohmann::json sum = nlohmann::json::parse(report::read_bytes(rep.summary_json));
  nlohmann::json j;
  j["scenario"] = a.scenario;
  j["monte_carlo"] = a.monte_carlo;
  j["seed"] = a.seed;
  j["vary"] = a.vary;
  j["ok"] = rep.ok;
  j["dlcc_kg"] = sum["metrics"].contains("dlcc_kg") ? sum["metrics"]["dlcc_kg"] : nlohmann::json(nullptr);
  j["status_counts"] = sum["status_counts"];
  j["runs_csv"] = rep.runs_csv;
  j["summary"] = rep.summary_json;
  j["wall_time"] = rep.wall_time_s;
  print_json(j);
  if (rep.ok == 0 && !rep.first_refusal.empty())
    throw InputError(ErrorKind::bad_file, fmt::format("every draw was refused; the first: {}", rep.first_refusal));
}

/// --monte-carlo N --vary KEY=DIST: the DLCC of N draws of the scenario, as a sweep with measure dlcc
/// (campaign/sweep.hpp) into --out; prints the percentiles of the capacity.
void run_monte_carlo(const DlccArgs& a, const DlccOptions& o, const std::optional<DlccCriterion>& criterion) {
  if (a.monte_carlo < 1 || a.monte_carlo > 10'000'000)
    throw InputError(ErrorKind::usage, fmt::format("--monte-carlo: expected 1 to 10000000 draws, found {}", a.monte_carlo));
  if (a.vary.empty()) throw InputError(ErrorKind::usage, "--monte-carlo: expected at least one --vary KEY=DISTRIBUTION");
  if (a.out.empty()) throw InputError(ErrorKind::usage, "--monte-carlo: expected --out DIR (the set's runs, resumable)");
  if (!a.controller.empty() || !a.compare.empty())
    throw InputError(ErrorKind::usage, "--monte-carlo: --controller and --compare are not taken; set the law in the scenario");
  if (a.seed < 0) throw InputError(ErrorKind::usage, fmt::format("--seed: expected 0 or more, found {}", a.seed));
  SweepSpec spec;
  spec.source = a.scenario;
  spec.scenario_path = a.scenario;
  spec.seed = static_cast<std::uint64_t>(a.seed);
  spec.draws = a.monte_carlo;
  spec.runs_given = true;
  spec.measure = SweepMeasure::dlcc;
  spec.dlcc = o;
  spec.dlcc.threads = 1;
  if (criterion) {
    spec.dlcc.criterion = *criterion;
    spec.dlcc_criterion_given = true;
  }
  spec.dlcc_bound_given = a.bound.has_value();
  for (const std::string& v : a.vary) {
    const std::size_t eq = v.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(ErrorKind::usage, fmt::format("--vary: expected KEY={{uniform: [a, b]}} or the like, found '{}'", v));
    const std::string key = v.substr(0, eq);
    for (const SweepRandomAxis& r : spec.random)
      if (r.key == key) throw InputError(ErrorKind::usage, fmt::format("--vary: '{}' is given twice", key));
    spec.random.push_back(parse_random_axis(key, v.substr(eq + 1), "--vary " + key));
  }
  SweepOptions so;
  so.out = a.out;
  so.threads = a.threads;
  so.sets = a.sets;
  install_interrupt_handler();
  with_mpi_job([&](const MpiSession& mpi) {
    so.progress = mpi.rank() == 0 && ::isatty(STDERR_FILENO) == 1;
    SweepReport rep;
    try {
      rep = run_sweep(spec, so, mpi);
    } catch (const Interrupted&) {
      end_interrupted(fmt::format("dlcc --monte-carlo interrupted; the finished draws are kept in {}/runs: run the "
                                  "same command again to resume", a.out));
    }
    if (mpi.rank() == 0) print_monte_carlo(a, rep);
  });
}


void run_dlcc(const DlccArgs& a) {
  // Everything the command line says is checked before the scenario is read and anything runs.
  DlccOptions o;
  const std::optional<DlccCriterion> criterion = criterion_option(a.criterion);
  std::optional<ControllerType> law;
  if (!a.controller.empty()) law = parse_law("--controller", a.controller);
  std::vector<ControllerType> laws;
  if (!a.compare.empty()) laws = parse_laws(a.compare);
  if (a.bound) o.bound_m = *a.bound;
  o.step_kg = a.step;
  o.tolerance_kg = a.tolerance;
  o.max_kg = a.max;
  o.extra_steps = a.extra_steps;
  o.threads = a.threads;
  o.from_path_start = a.from_path_start;
  if (!a.window.empty()) {
    const std::vector<double> w = parse_vector("--window", a.window, 2);
    o.window_start_s = w[0];
    o.window_end_s = w[1];
  }
  if (const std::string bad = check_dlcc_options(o); !bad.empty()) throw InputError(ErrorKind::usage, "--" + bad);

  if (a.monte_carlo > 0 || !a.vary.empty()) {
    run_monte_carlo(a, o, criterion);
    return;
  }

  Scenario sc = load_scenario(a.scenario, a.sets);
  o.criterion = criterion ? *criterion : default_criterion(sc);
  if (!a.bound) o.bound_m = default_bound_m(o.criterion);
  if (law) sc = with_controller(sc, *law);
  const double run_end = static_cast<double>(sc.expected_samples() - 1) * sc.period_s;
  if (!(run_end > 0.0))
    throw InputError(ErrorKind::bad_file,
                     fmt::format("{}: sim.duration = {} s: the DLCC criteria need a run of at least one period "
                                 "(sim.period = {} s)",
                                 sc.source, sc.duration_s, sc.period_s));
  if (!(o.window_start_s < run_end))
    throw InputError(ErrorKind::usage, fmt::format("--window: expected a start before the end of the run ({} s), found {} s",
                                                   run_end, o.window_start_s));

  nlohmann::json j;
  std::string csv = csv_header(sc.dof());
  if (laws.empty()) {
    const std::string name = to_string(sc.controller);
    const Search s = search(sc, o, name);
    j["scenario"] = sc.name;
    j["source"] = sc.source;
    j["controller"] = name;
    j["payload"] = {{"plant", "varied"}, {"nominal", sc.nominal_payload().mass}};
    j.update(search_json(s, o));
    csv_rows(csv, name, "main", s.main);
    warn(name, s.main);
  } else {
    std::vector<std::string> names;
    std::vector<Search> rows;
    nlohmann::json list = nlohmann::json::array();
    for (ControllerType t : laws) {
      std::vector<std::string> kept;
      const Scenario s = with_controller(sc, t, &kept);
      const std::string name = to_string(t);
      rows.push_back(search(s, o, name));
      names.push_back(name);
      nlohmann::json row = search_json(rows.back(), o);
      row["controller"] = name;
      row["params_from_scenario"] = kept;
      list.push_back(std::move(row));
      csv_rows(csv, name, "main", rows.back().main);
      warn(name, rows.back().main);
    }
    j["scenario"] = sc.name;
    j["source"] = sc.source;
    j["scenario_controller"] = to_string(sc.controller);
    j["criterion"] = to_string(o.criterion);
    j["bound"] = o.bound_m;
    j["window"] = {o.window_start_s, std::min(o.window_end_s, run_end)};  // as asked; each row has its own
    j["from_path_start"] = o.from_path_start;
    j["compare"] = std::move(list);
    const std::string table = compare_table(names, rows);
    if (a.table) {
      std::fwrite(table.data(), 1, table.size(), stdout);
    } else {
      std::fwrite(table.data(), 1, table.size(), stderr);
    }
  }
  if (!a.out.empty()) write_outputs(a.out, j, csv);
  if (laws.empty() || !a.table) print_json(j);
}

}  // namespace

void register_dlcc(CLI::App& app) {
  auto a = std::make_shared<DlccArgs>();
  CLI::App* cmd = app.add_subcommand("dlcc", "dynamic load carrying capacity of a scenario (Section 4, Fig. 4)");
  cmd->add_option("scenario", a->scenario, "scenario file (docs/scenario-format.md)")->required();
  cmd->add_option("--criterion", a->criterion,
                  "ptp (final tool error, Fig. 4a) or tracking (torque bounds and path error, Fig. 4b); default: ptp "
                  "for a joint/ptp trajectory, tracking for a Cartesian path");
  cmd->add_option("--controller", a->controller, "a law (" + law_keywords() + ") instead of the scenario's");
  cmd->add_option("--bound", a->bound, "error bound in metres (default 0.02 for ptp, 0.010 for tracking)");
  cmd->add_option("--step", a->step, "coarse scan step (kg)")->capture_default_str();
  cmd->add_option("--tolerance", a->tolerance, "width of the final bracket (kg)")->capture_default_str();
  cmd->add_option("--max", a->max, "heaviest payload scanned (kg)")->capture_default_str();
  cmd->add_option("--extra-steps", a->extra_steps, "scan steps beyond the first failure (non-monotonic check)")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "worker threads (0: one per hardware thread)")->capture_default_str();
  cmd->add_option("--window", a->window, "START,END in seconds: the span over which the criterion is evaluated")
      ->check(non_empty("START,END"));
  cmd->add_flag("--from-path-start", a->from_path_start,
                "tracking: open the path-error window at the zero-payload run's first sample within the bound of the "
                "path (fixed before the search, the same for every payload; torque bounds still count from t = 0)");
  cmd->add_option("--out", a->out, "write DIR/dlcc.json and DIR/tried.csv")->check(non_empty("a folder name"));
  cmd->add_option("--set", a->sets, "override a scenario value before validation, e.g. sim.duration=3 (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--compare", a->compare, "comma-separated laws, e.g. smc,bl_smc,ismc,ctc,pd: one DLCC each");
  cmd->add_flag("--table", a->table, "with --compare: print the table on stdout instead of the JSON");
  cmd->add_option("--monte-carlo", a->monte_carlo,
                  "the DLCC of N random draws of the scenario (--vary), into --out DIR as a sweep (docs/sweeps.md)");
  cmd->add_option("--vary", a->vary,
                  "with --monte-carlo: KEY={uniform: [a, b]} (normal, lognormal, log_uniform; per_joint: true), "
                  "repeatable")
      ->allow_extra_args(false);
  cmd->add_option("--seed", a->seed, "with --monte-carlo: the seed of the draws")->capture_default_str();
  cmd->callback([a] { run_dlcc(*a); });
}

}  // namespace ismc::app
