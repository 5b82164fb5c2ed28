// Gain design with NLopt (campaign/tune.hpp, docs/tune.md).
#include "ismc/campaign/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.hpp>

#include "ismc/campaign/percentile.hpp"
#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double max_of(const Eigen::VectorXd& v) { return v.size() > 0 ? v.maxCoeff() : 0.0; }
double sum_of(const Eigen::VectorXd& v) { return v.size() > 0 ? v.sum() : 0.0; }

/// A metric of a run, by key.
struct MetricKey {
  const char* key;
  const char* doc;
  double (*value)(const ScenarioResult&);
};

// Minimised objectives (every one a metric of sim/metrics.hpp of the whole run; dlcc is handled apart).
constexpr MetricKey kObjectives[] = {
    {"rms_ee_error", "RMS tool position error over the run (m)", [](const ScenarioResult& r) { return r.rms_ee_error; }},
    {"max_ee_error", "maximum tool position error over the run (m)",
     [](const ScenarioResult& r) { return r.max_ee_error; }},
    {"final_ee_error", "tool position error at the last sample (m)",
     [](const ScenarioResult& r) { return r.final_ee_error; }},
    {"sum_rms_joint_error", "sum over the joints of the RMS joint error (rad)",
     [](const ScenarioResult& r) { return sum_of(r.rms_joint_error); }},
    {"sum_max_joint_error", "sum over the joints of the maximum joint error (rad)",
     [](const ScenarioResult& r) { return sum_of(r.max_joint_error); }},
    {"sum_chattering_index", "sum over the joints of the chattering index (N m/s)",
     [](const ScenarioResult& r) { return sum_of(r.chattering_index); }},
    {"sum_max_abs_torque", "sum over the joints of the peak commanded torque (N m)",
     [](const ScenarioResult& r) { return sum_of(r.max_abs_torque); }},
    {"energy_abs_power", "integral of sum |u_i qd_i| (J)", [](const ScenarioResult& r) { return r.energy_abs_power; }},
    {"energy_torque_sq", "integral of sum u_i^2 (N^2 m^2 s)",
     [](const ScenarioResult& r) { return r.energy_torque_sq; }},
};
constexpr const char* kDlccKey = "dlcc";
constexpr const char* kTorqueBounds = "torque_bounds";

constexpr MetricKey kBudgets[] = {
    {"chattering_index", "each joint's chattering index (N m/s): the largest over the joints",
     [](const ScenarioResult& r) { return max_of(r.chattering_index); }},
    {"saturated_fraction", "each joint's fraction of samples with the command at or beyond an eq. (4.1) bound",
     [](const ScenarioResult& r) { return max_of(r.saturated_fraction); }},
    {"max_ee_error", "maximum tool position error (m)", [](const ScenarioResult& r) { return r.max_ee_error; }},
    {"rms_ee_error", "RMS tool position error (m)", [](const ScenarioResult& r) { return r.rms_ee_error; }},
    {"final_ee_error", "tool position error at the last sample (m)",
     [](const ScenarioResult& r) { return r.final_ee_error; }},
    {"max_abs_torque", "each joint's peak commanded torque (N m): the largest over the joints",
     [](const ScenarioResult& r) { return max_of(r.max_abs_torque); }},
    {kTorqueBounds, "no command at or beyond an eq. (4.1) bound: saturated_fraction = 0 (takes no value)",
     [](const ScenarioResult& r) { return max_of(r.saturated_fraction); }},
};

const MetricKey* find_key(const MetricKey* begin, const MetricKey* end, std::string_view key) {
  for (const MetricKey* k = begin; k != end; ++k)
    if (key == k->key) return k;
  return nullptr;
}
const MetricKey* find_objective(std::string_view key) {
  return find_key(std::begin(kObjectives), std::end(kObjectives), key);
}
const MetricKey* find_budget(std::string_view key) { return find_key(std::begin(kBudgets), std::end(kBudgets), key); }

template <typename Range> std::string key_list(const Range& keys) {
  std::string out;
  for (const auto& k : keys) out += fmt::format("{}{}", out.empty() ? "" : ", ", k.first);
  return out;
}

struct Algorithm {
  const char* name;
  nlopt::algorithm id;
  bool native_constraints;
};
constexpr Algorithm kAlgorithms[] = {
    {"cobyla", nlopt::LN_COBYLA, true},      {"bobyqa", nlopt::LN_BOBYQA, false},
    {"sbplx", nlopt::LN_SBPLX, false},       {"neldermead", nlopt::LN_NELDERMEAD, false},
    {"praxis", nlopt::LN_PRAXIS, false},     {"newuoa", nlopt::LN_NEWUOA_BOUND, false},
    {"isres", nlopt::GN_ISRES, true},        {"crs2", nlopt::GN_CRS2_LM, false},
    {"direct", nlopt::GN_DIRECT_L, false},   {"esch", nlopt::GN_ESCH, false},
};
const Algorithm* find_algorithm(std::string_view name) {
  for (const Algorithm& a : kAlgorithms)
    if (name == a.name) return &a;
  return nullptr;
}

/// One row of the law's parameter table, without its Params type.
struct ParamRow {
  std::string name, unit;
  double min = 0.0, max = 0.0, default_value = 0.0;
  bool min_open = false, choice = false;
};

std::vector<ParamRow> law_params(ControllerType t) {
  return visit_law(t, [](auto law) {
    using P = typename decltype(law)::template params<double, 1>;
    std::vector<ParamRow> rows;
    for (const auto& d : P::table())
      rows.push_back(ParamRow{d.name, d.unit, d.min, d.max, d.default_value, d.min_open, d.choices != nullptr});
    return rows;
  });
}

std::string numeric_names(const std::vector<ParamRow>& rows) {
  std::string out;
  for (const ParamRow& r : rows)
    if (!r.choice) out += fmt::format("{}{}", out.empty() ? "" : ", ", r.name);
  return out;
}

/// The scenario's value of a parameter on a joint (its setting or the table's default).
double scenario_value(const Scenario& sc, const ParamRow& row, int joint) {
  for (const ControllerSetting& s : sc.controller_params)
    if (s.name == row.name) return s.values[static_cast<std::size_t>(joint)];
  return row.default_value;
}

bool admits(const ParamRow& r, double v) { return std::isfinite(v) && (r.min_open ? v > r.min : v >= r.min) && v <= r.max; }

std::string range_text(const ParamRow& r) {
  return fmt::format("{}{}, {}] {}", r.min_open ? "(" : "[", r.min, r.max, r.unit);
}

/// Sets the variables' values into sc.controller_params (a setting per tuned parameter, every joint filled).
void apply_gains(Scenario& sc, const std::vector<TuneVariable>& vars, const std::vector<double>& x) {
  const std::size_t n = static_cast<std::size_t>(sc.dof());
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const TuneVariable& v = vars[i];
    auto it = std::find_if(sc.controller_params.begin(), sc.controller_params.end(),
                           [&](const ControllerSetting& s) { return s.name == v.param; });
    if (it == sc.controller_params.end()) {
      double fallback = 0.0;
      for (const ParamRow& r : law_params(sc.controller))
        if (r.name == v.param) fallback = r.default_value;
      sc.controller_params.push_back(ControllerSetting{v.param, std::vector<double>(n, fallback)});
      it = std::prev(sc.controller_params.end());
    }
    for (int j : v.joints) it->values[static_cast<std::size_t>(j)] = x[i];
  }
}

/// Empty if the law's own conditions between parameters hold on every joint (Params::check()), else which.
std::string check_gains(const Scenario& sc) {
  return visit_law(sc.controller, [&](auto law) -> std::string {
    using P = typename decltype(law)::template params<double, 1>;
    for (int j = 0; j < sc.dof(); ++j) {
      P p;
      for (const ControllerSetting& s : sc.controller_params)
        if (!set_param(p, s.name, 0, s.values[static_cast<std::size_t>(j)]).ok())
          return fmt::format("invalid_params: {} of joint {}", s.name, j + 1);
      const ParamCheck c = p.check();
      if (!c.ok()) return fmt::format("invalid_params: {} of joint {}", c.name != nullptr ? c.name : "?", j + 1);
    }
    return std::string();
  });
}

/// Aggregate of a set's values; `larger_is_better` for the DLCC.
double aggregate(std::vector<double> v, TuneAggregate a, bool larger_is_better) {
  if (v.empty()) return kNaN;
  if (v.size() == 1) return v.front();
  switch (a) {
    case TuneAggregate::worst:
      return larger_is_better ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
    case TuneAggregate::mean: {
      double s = 0.0;
      for (double x : v) s += x;
      return s / static_cast<double>(v.size());
    }
    case TuneAggregate::p90: {
      std::sort(v.begin(), v.end());
      return percentile_of_sorted(v, larger_is_better ? 10.0 : 90.0);
    }
  }
  return kNaN;
}

/// Relative violation of a budget (<= 0: met).
double violation(double value, double limit) { return limit > 0.0 ? (value - limit) / limit : value - limit; }

}  // namespace

const char* to_string(TuneAggregate a) noexcept {
  switch (a) {
    case TuneAggregate::worst: return "worst";
    case TuneAggregate::p90: return "p90";
    case TuneAggregate::mean: return "mean";
  }
  return "?";
}

bool parse_aggregate(std::string_view text, TuneAggregate& out) noexcept {
  for (TuneAggregate a : {TuneAggregate::worst, TuneAggregate::p90, TuneAggregate::mean})
    if (text == to_string(a)) {
      out = a;
      return true;
    }
  return false;
}

std::vector<std::pair<std::string, std::string>> tune_objective_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const MetricKey& k : kObjectives) out.emplace_back(k.key, k.doc);
  out.emplace_back(kDlccKey, "maximised: the DLCC search of analysis/dlcc.hpp with the scenario's criterion (kg)");
  return out;
}

std::vector<std::pair<std::string, std::string>> tune_budget_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const MetricKey& k : kBudgets) out.emplace_back(k.key, k.doc);
  return out;
}

std::vector<std::string> tune_algorithms() {
  std::vector<std::string> out;
  for (const Algorithm& a : kAlgorithms) out.emplace_back(a.name);
  return out;
}

TuneBudget parse_budget(const std::string& text) {
  const std::size_t eq = text.find('=');
  TuneBudget b;
  b.key = text.substr(0, eq);
  if (find_budget(b.key) == nullptr)
    throw InputError(ErrorKind::usage, fmt::format("--budget {}: expected a key among {}, found '{}'", text,
                                                   key_list(tune_budget_keys()), b.key));
  if (b.key == kTorqueBounds) {
    if (eq != std::string::npos && text.substr(eq + 1) != "0")
      throw InputError(ErrorKind::usage,
                       fmt::format("--budget {}: expected torque_bounds without a value (or =0), found '{}'", text,
                                   text.substr(eq + 1)));
    b.limit = 0.0;
    return b;
  }
  if (eq == std::string::npos)
    throw InputError(ErrorKind::usage, fmt::format("--budget {}: expected {}=VALUE, found no value", text, b.key));
  const std::string v = text.substr(eq + 1);
  char* end = nullptr;
  b.limit = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(b.limit) || b.limit < 0.0)
    throw InputError(ErrorKind::usage,
                     fmt::format("--budget {}: expected a finite number >= 0 after '=', found '{}'", text, v));
  return b;
}

std::pair<std::string, std::pair<double, double>> parse_range(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
  const auto bad = [&] {
    return InputError(ErrorKind::usage, fmt::format("--range {}: expected PARAM=LOW:HIGH with finite LOW < HIGH, "
                                                    "found '{}'",
                                                    text, text));
  };
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos) throw bad();
  const auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) throw bad();
    return v;
  };
  const double lo = number(text.substr(eq + 1, colon - eq - 1));
  const double hi = number(text.substr(colon + 1));
  if (!(lo < hi)) throw bad();
  return {text.substr(0, eq), {lo, hi}};
}

std::vector<TuneVariable> tune_variables(const Scenario& sc, const TuneOptions& o) {
  const std::vector<ParamRow> rows = law_params(sc.controller);
  const std::string law = to_string(sc.controller);
  std::vector<std::string> names = o.params;
  if (names.empty())
    for (const ParamRow& r : rows)
      if (!r.choice) names.push_back(r.name);
  std::vector<int> joints;
  if (o.joints.empty()) {
    for (int j = 0; j < sc.dof(); ++j) joints.push_back(j);
  } else {
    for (int j : o.joints) {
      if (j < 1 || j > sc.dof())
        throw InputError(ErrorKind::usage, fmt::format("--joints: expected joints 1 to {} of {}, found {}", sc.dof(),
                                                       sc.name, j));
      if (std::find(joints.begin(), joints.end(), j - 1) != joints.end())
        throw InputError(ErrorKind::usage, fmt::format("--joints: expected each joint once, found {} again", j));
      joints.push_back(j - 1);
    }
  }
  for (const auto& [key, range] : o.ranges)
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw InputError(ErrorKind::usage,
                       fmt::format("--range {}: expected a tuned parameter ({}), found '{}'", key,
                                   fmt::join(names, ", "), key));

  std::vector<TuneVariable> vars;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), name) != names.begin() + static_cast<long>(i))
      throw InputError(ErrorKind::usage, fmt::format("--params: expected each parameter once, found '{}' again", name));
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const ParamRow& r) { return r.name == name; });
    if (row == rows.end() || row->choice)
      throw InputError(ErrorKind::usage,
                       fmt::format("--params: expected numeric parameters of the law {} ({}), found '{}'{}", law,
                                   numeric_names(rows), name, row == rows.end() ? "" : " (a choice, not a number)"));
    double lo = row->min, hi = row->max;
    bool ranged = false;
    for (const auto& [key, range] : o.ranges)
      if (key == name) {
        if (!admits(*row, range.first) || !admits(*row, range.second))
          throw InputError(ErrorKind::usage,
                           fmt::format("--range {}={}:{}: expected a range inside the table's {}", name, range.first,
                                       range.second, range_text(*row)));
        lo = range.first;
        hi = range.second;
        ranged = true;
      }
    const auto make = [&](std::vector<int> js, std::string column) {
      TuneVariable v;
      v.name = std::move(column);
      v.param = name;
      v.joints = std::move(js);
      v.unit = row->unit;
      // The start: the scenario's value (the geometric mean of the joints' when shared and all positive, else
      // their mean).
      double s = 0.0, logs = 0.0;
      bool positive = true;
      for (int j : v.joints) {
        const double x = scenario_value(sc, *row, j);
        s += x;
        positive = positive && x > 0.0;
        logs += positive ? std::log(x) : 0.0;
      }
      const double count = static_cast<double>(v.joints.size());
      double start = positive ? std::exp(logs / count) : s / count;
      const double first = scenario_value(sc, *row, v.joints.front());
      bool equal = true;
      for (int j : v.joints) equal = equal && scenario_value(sc, *row, j) == first;
      if (equal) start = first;  // exactly the file's value
      double l = lo;
      if (!ranged && l <= 0.0 && start > 0.0) l = std::max(start * 1e-3, l);  // a log bound cannot be 0
      if (l <= 0.0 && row->min_open && !ranged) l = std::nextafter(0.0, 1.0);
      v.lower = l;
      v.upper = hi;
      v.start = std::clamp(start, v.lower, v.upper);
      v.log_space = v.lower > 0.0 && v.upper / v.lower >= 100.0;
      vars.push_back(std::move(v));
    };
    if (o.per_joint) {
      for (int j : joints) make({j}, fmt::format("{}_{}", name, j + 1));
    } else {
      make(joints, name);
    }
  }
  return vars;
}

std::string check_tune_options(const Scenario& sc, const TuneOptions& o) {
  const bool dlcc = o.objective == kDlccKey;
  if (!dlcc && find_objective(o.objective) == nullptr)
    return fmt::format("objective: expected one of {}, found '{}'", key_list(tune_objective_keys()), o.objective);
  for (const TuneBudget& b : o.budgets)
    if (find_budget(b.key) == nullptr || !(b.limit >= 0.0) || !std::isfinite(b.limit))
      return fmt::format("budget: expected a key among {} with a finite limit >= 0, found '{}={}'",
                         key_list(tune_budget_keys()), b.key, b.limit);
  if (o.max_evals < 2) return fmt::format("max-evals: expected at least 2 (the start and one step), found {}", o.max_evals);
  if (find_algorithm(o.algorithm) == nullptr)
    return fmt::format("algorithm: expected one of {}, found '{}'", fmt::join(tune_algorithms(), ", "), o.algorithm);
  if (!(o.xtol_abs >= 0.0)) return fmt::format("xtol: expected a number >= 0, found {}", o.xtol_abs);
  if (dlcc) {
    if (std::string bad = check_dlcc_options(o.dlcc); !bad.empty()) return bad;
    const double run_end = static_cast<double>(sc.expected_samples() - 1) * sc.period_s;
    if (!(o.dlcc.window_start_s < run_end))
      return fmt::format("dlcc window: expected a start before the end of the run ({} s), found {} s", run_end,
                         o.dlcc.window_start_s);
  }
  return std::string();
}

Scenario with_gains(const Scenario& sc, const std::vector<TuneVariable>& vars, const std::vector<double>& x) {
  Scenario out = sc;
  apply_gains(out, vars, x);
  return out;
}

std::vector<std::string> gain_overrides(const Scenario& sc, const std::vector<TuneVariable>& vars,
                                        const std::vector<double>& x) {
  const Scenario tuned = with_gains(sc, vars, x);
  std::vector<std::string> out;
  std::vector<std::string> done;
  for (const TuneVariable& v : vars) {
    if (std::find(done.begin(), done.end(), v.param) != done.end()) continue;
    done.push_back(v.param);
    for (const ControllerSetting& s : tuned.controller_params)
      if (s.name == v.param) {
        std::string list;
        for (double d : s.values) list += fmt::format("{}{}", list.empty() ? "" : ", ", yaml::format_number(d));
        out.push_back(fmt::format("controller.{}=[{}]", v.param, list));
      }
  }
  return out;
}

TuneResult tune(const Scenario& sc, const std::vector<Scenario>& set, const TuneOptions& o,
                const TuneProgressFn& progress) {
  if (const std::string bad = check_tune_options(sc, o); !bad.empty()) throw InputError(ErrorKind::usage, "--" + bad);
  for (std::size_t k = 0; k < set.size(); ++k)
    if (set[k].controller != sc.controller || set[k].dof() != sc.dof())
      throw InputError(ErrorKind::usage, fmt::format("set run {}: expected the law {} on {} joints, found {} on {}", k,
                                                     to_string(sc.controller), sc.dof(),
                                                     to_string(set[k].controller), set[k].dof()));
  const auto t0 = std::chrono::steady_clock::now();
  const Algorithm& alg = *find_algorithm(o.algorithm);
  const bool dlcc = o.objective == kDlccKey;
  const MetricKey* objective = dlcc ? nullptr : find_objective(o.objective);
  std::vector<const MetricKey*> budgets;
  for (const TuneBudget& b : o.budgets) budgets.push_back(find_budget(b.key));

  TuneResult res;
  res.variables = tune_variables(sc, o);
  res.budgets = o.budgets;
  res.objective = o.objective;
  res.maximise = dlcc;
  res.algorithm = alg.name;
  res.native_constraints = alg.native_constraints && !o.budgets.empty();
  res.set_size = set.empty() ? 1 : static_cast<int>(set.size());
  const std::size_t nv = res.variables.size();
  const std::size_t nb = o.budgets.size();

  // The scenarios of an evaluation, updated in place (evaluations are serial; the runs of one are parallel).
  std::vector<Scenario> runs = set.empty() ? std::vector<Scenario>{sc} : set;
  std::vector<ScenarioResult> results(runs.size());
  std::vector<double> dlcc_kg(runs.size(), 0.0);
  const int threads = resolve_threads(o.threads);

  std::vector<double> lb(nv), ub(nv), y(nv), step(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const TuneVariable& v = res.variables[i];
    lb[i] = v.log_space ? std::log10(v.lower) : v.lower;
    ub[i] = v.log_space ? std::log10(v.upper) : v.upper;
    y[i] = std::clamp(v.log_space ? std::log10(v.start) : v.start, lb[i], ub[i]);
    const double width = ub[i] - lb[i];
    step[i] = v.log_space ? std::min(0.5, width / 4.0)
                          : std::min(width / 4.0, std::max(std::abs(v.start) / 2.0, width / 100.0));
  }
  const std::vector<double> y_start = y;
  // NLopt's point to the parameters' values; the start's coordinates map to the start's values exactly (10^log10
  // of a number need not give it back).
  const auto to_x = [&](const double* yy) {
    std::vector<double> x(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const TuneVariable& v = res.variables[i];
      if (yy[i] == y_start[i]) {
        x[i] = v.start;
        continue;
      }
      const double lo = v.log_space ? std::log10(v.lower) : v.lower;
      const double hi = v.log_space ? std::log10(v.upper) : v.upper;
      const double yi = std::clamp(yy[i], lo, hi);
      x[i] = std::clamp(v.log_space ? std::pow(10.0, yi) : yi, v.lower, v.upper);
    }
    return x;
  };
  double largest_objective = 0.0;  // of the finite ones: the failed runs' stand-in is 10 times it
  bool have_finite = false;

  const auto evaluate = [&](const std::vector<double>& x) -> const TuneEval& {
    TuneEval e;
    e.eval = static_cast<int>(res.history.size());
    e.x = x;
    e.constraints.assign(nb, kNaN);
    for (Scenario& s : runs) apply_gains(s, res.variables, x);
    e.status = check_gains(runs.front());
    if (e.status.empty()) {
      run_parallel(runs.size(), threads,
                   [&](std::size_t k, int) { results[k] = run_scenario(runs[k]); });
      e.status = "ok";
      for (std::size_t k = 0; k < runs.size(); ++k)
        if (!results[k].ok) {
          e.status = set.empty() ? results[k].status : fmt::format("set run {}: {}", k, results[k].status);
          break;
        }
      e.nominal = results.front();
    }
    if (e.status == "ok") {
      std::vector<double> values(runs.size());
      if (dlcc) {
        for (std::size_t k = 0; k < runs.size(); ++k) {
          DlccOptions d = o.dlcc;
          d.threads = o.threads;
          dlcc_kg[k] = find_dlcc(runs[k], d).dlcc_kg;
        }
        values = dlcc_kg;
      } else {
        for (std::size_t k = 0; k < runs.size(); ++k) values[k] = objective->value(results[k]);
      }
      e.objective = aggregate(values, o.aggregate, dlcc);
      e.feasible = std::isfinite(e.objective);
      for (std::size_t b = 0; b < nb; ++b) {
        for (std::size_t k = 0; k < runs.size(); ++k) values[k] = budgets[b]->value(results[k]);
        e.constraints[b] = aggregate(values, o.aggregate, false);
        e.feasible = e.feasible && e.constraints[b] <= o.budgets[b].limit;
      }
      if (std::isfinite(e.objective)) {
        largest_objective = std::max(largest_objective, std::abs(e.objective));
        have_finite = true;
      }
    } else {
      e.objective = kNaN;
      e.feasible = false;
    }
    res.history.push_back(std::move(e));
    const TuneEval& last = res.history.back();
    if (last.feasible) {
      const bool better = res.best < 0 || (dlcc ? last.objective > res.history[static_cast<std::size_t>(res.best)].objective
                                                : last.objective < res.history[static_cast<std::size_t>(res.best)].objective);
      if (better) res.best = last.eval;
    }
    if (progress) {
      TuneProgress p;
      p.evals = static_cast<int>(res.history.size());
      p.max_evals = o.max_evals;
      p.have_feasible = res.best >= 0;
      p.best_objective = res.best >= 0 ? res.history[static_cast<std::size_t>(res.best)].objective : kNaN;
      progress(p);
    }
    return last;
  };

  // The start (the scenario's gains) first: the reference of the report and the penalty's scale.
  std::vector<double> start(nv);
  for (std::size_t i = 0; i < nv; ++i) start[i] = res.variables[i].start;
  evaluate(start);
  const double f0 = res.history.front().objective;
  const double penalty_weight = 1000.0 * std::max(std::isfinite(f0) ? std::abs(f0) : 1.0, 1e-12);

  // What NLopt sees of an evaluation: the objective (negated for the DLCC) and the relative violations.
  const auto minimised = [&](const TuneEval& e) {
    if (!std::isfinite(e.objective)) return 10.0 * (have_finite ? std::max(largest_objective, 1e-300) : 1.0);
    return dlcc ? -e.objective : e.objective;
  };
  const auto violations = [&](const TuneEval& e, std::size_t b) {
    return std::isfinite(e.constraints[b]) ? violation(e.constraints[b], o.budgets[b].limit) : 1.0;
  };

  bool stopped_at_max = false;
  std::exception_ptr error;
  nlopt::opt opt(alg.id, static_cast<unsigned>(nv));
  // Find (or make) the evaluation of y; stops NLopt once max_evals evaluations are made.
  const auto lookup = [&](const double* y) -> const TuneEval* {
    const std::vector<double> x = to_x(y);
    for (const TuneEval& e : res.history)
      if (e.x == x) return &e;
    if (static_cast<int>(res.history.size()) >= o.max_evals) {
      stopped_at_max = true;
      opt.force_stop();
      return nullptr;
    }
    try {
      check_interrupted();
      return &evaluate(x);
    } catch (...) {
      error = std::current_exception();
      opt.force_stop();
      return nullptr;
    }
  };
  struct Context {
    std::function<const TuneEval*(const double*)> lookup;
    std::function<double(const TuneEval&)> minimised;
    std::function<double(const TuneEval&, std::size_t)> violations;
    bool native;
    double weight;
    std::size_t nb;
  } ctx{lookup, minimised, violations, res.native_constraints, penalty_weight, nb};

  nlopt::srand(o.seed);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_maxeval(100 * o.max_evals);  // the evaluations themselves are counted by lookup
  if (o.xtol_abs > 0.0) opt.set_xtol_abs(o.xtol_abs);
  if (alg.id != nlopt::GN_DIRECT_L && alg.id != nlopt::GN_CRS2_LM && alg.id != nlopt::GN_ISRES &&
      alg.id != nlopt::GN_ESCH)
    opt.set_initial_step(step);

  opt.set_min_objective(
      [](unsigned n, const double* yy, double*, void* data) -> double {
        (void)n;
        const Context& c = *static_cast<const Context*>(data);
        const TuneEval* e = c.lookup(yy);
        if (e == nullptr) return HUGE_VAL;
        double f = c.minimised(*e);
        if (!c.native)
          for (std::size_t b = 0; b < c.nb; ++b) f += c.weight * std::max(0.0, c.violations(*e, b));
        return f;
      },
      &ctx);
  if (res.native_constraints) {
    const std::vector<double> tol(nb, 0.0);
    opt.add_inequality_mconstraint(
        [](unsigned m, double* out, unsigned, const double* yy, double*, void* data) {
          const Context& c = *static_cast<const Context*>(data);
          const TuneEval* e = c.lookup(yy);
          for (unsigned b = 0; b < m; ++b) out[b] = e == nullptr ? HUGE_VAL : c.violations(*e, b);
        },
        &ctx, tol);
  }

  double fmin = 0.0;
  try {
    const nlopt::result r = opt.optimize(y, fmin);
    switch (r) {
      case nlopt::SUCCESS: res.nlopt_result = "SUCCESS"; break;
      case nlopt::STOPVAL_REACHED: res.nlopt_result = "STOPVAL_REACHED"; break;
      case nlopt::FTOL_REACHED: res.nlopt_result = "FTOL_REACHED"; break;
      case nlopt::XTOL_REACHED: res.nlopt_result = "XTOL_REACHED"; break;
      case nlopt::MAXEVAL_REACHED: res.nlopt_result = "MAXEVAL_REACHED"; break;
      case nlopt::MAXTIME_REACHED: res.nlopt_result = "MAXTIME_REACHED"; break;
      default: res.nlopt_result = fmt::format("result {}", static_cast<int>(r)); break;
    }
  } catch (const nlopt::forced_stop&) {
    res.nlopt_result = stopped_at_max ? "MAXEVAL_REACHED" : "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    res.nlopt_result = "ROUNDOFF_LIMITED";
  } catch (const std::invalid_argument& e) {
    if (error) std::rethrow_exception(error);
    throw std::logic_error(fmt::format("tune: NLopt refused the problem: {}", e.what()));
  } catch (const std::runtime_error& e) {
    if (!error) res.nlopt_result = fmt::format("FAILURE ({})", e.what());
  }
  if (error) std::rethrow_exception(error);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string tune_history_csv(const TuneResult& r) {
  std::string out = "eval";
  for (const TuneVariable& v : r.variables) out.append(1, ',').append(v.name);
  out += ",objective";
  for (const TuneBudget& b : r.budgets) out.append(1, ',').append(b.key);
  out += ",feasible,status\n";
  const auto num = [](double v) { return std::isfinite(v) ? yaml::format_number(v) : std::string("nan"); };
  for (const TuneEval& e : r.history) {
    out += fmt::format("{}", e.eval);
    // (appended piecewise: GCC 12 warns falsely on "," + std::string here)
    for (double x : e.x) out.append(1, ',').append(num(x));
    out.append(1, ',').append(num(e.objective));
    for (double c : e.constraints) out.append(1, ',').append(num(c));
    std::string status = e.status;
    std::replace(status.begin(), status.end(), ',', ';');
    out += fmt::format(",{},{}\n", e.feasible ? 1 : 0, status);
  }
  return out;
}

}  // namespace ismc
