// The DLCC search of Section 4 / Fig. 4 (analysis/dlcc.hpp, docs/dlcc.md): criteria evaluated on the
// per-sample record of run_scenario(), a coarse scan and a P-section of the bracket on the host's thread pool.
#include "ismc/analysis/dlcc.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <mutex>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "ismc/control/boundary_layer_smc.hpp"
#include "ismc/control/computed_torque.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/control/params.hpp"
#include "ismc/control/pd_gravity.hpp"
#include "ismc/control/smc.hpp"
#include "ismc/io/errors.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc {

const char* to_string(DlccCriterion c) noexcept { return c == DlccCriterion::ptp ? "ptp" : "tracking"; }

bool parse_criterion(const std::string& text, DlccCriterion& out) noexcept {
  if (text == "ptp") {
    out = DlccCriterion::ptp;
    return true;
  }
  if (text == "tracking") {
    out = DlccCriterion::tracking;
    return true;
  }
  return false;
}

DlccCriterion default_criterion(const Scenario& sc) noexcept {
  const std::string& t = sc.reference.type;
  return t == "ptp" || t == "joint_quintic" ? DlccCriterion::ptp : DlccCriterion::tracking;
}

double default_bound_m(DlccCriterion c) noexcept { return c == DlccCriterion::ptp ? 0.02 : 0.010; }

const char* to_string(DlccConstraint c) noexcept {
  switch (c) {
    case DlccConstraint::none: return "none";
    case DlccConstraint::final_error: return "final_error";
    case DlccConstraint::torque_bound: return "torque_bound";
    case DlccConstraint::path_error: return "path_error";
    case DlccConstraint::off_path: return "off_path";
    case DlccConstraint::run_stopped: return "run_stopped";
  }
  return "unknown";
}

std::string check_dlcc_options(const DlccOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (o.criterion != DlccCriterion::ptp && o.criterion != DlccCriterion::tracking)
    return "criterion: expected ptp or tracking";
  if (!positive(o.bound_m)) return fmt::format("bound: expected an error bound > 0 m, found {}", o.bound_m);
  if (!positive(o.step_kg)) return fmt::format("step: expected a scan step > 0 kg, found {}", o.step_kg);
  if (!positive(o.tolerance_kg))
    return fmt::format("tolerance: expected a tolerance > 0 kg, found {}", o.tolerance_kg);
  if (!(std::isfinite(o.max_kg) && o.max_kg >= 0.0))
    return fmt::format("max: expected a finite payload >= 0 kg, found {}", o.max_kg);
  if (o.max_kg / o.step_kg > 1e5)
    return fmt::format("step: expected at most 100000 scan steps up to max = {} kg, found a step of {} kg", o.max_kg,
                       o.step_kg);
  if (o.extra_steps < 0 || o.extra_steps > 1000)
    return fmt::format("extra steps: expected 0 to 1000, found {}", o.extra_steps);
  if (!(std::isfinite(o.window_start_s) && o.window_start_s >= 0.0))
    return fmt::format("window: expected a start >= 0 s, found {}", o.window_start_s);
  if (!(o.window_end_s > o.window_start_s))
    return fmt::format("window: expected an end after the start {} s, found {}", o.window_start_s, o.window_end_s);
  if (o.threads < 0 || o.threads > 1024) return fmt::format("threads: expected 0 to 1024, found {}", o.threads);
  return {};
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The 1-based joint named by a failing quantity such as "q3" or "u1"; 0 if it names none.
int joint_of(const std::string& quantity) {
  std::size_t i = quantity.size();
  while (i > 0 && quantity[i - 1] >= '0' && quantity[i - 1] <= '9') --i;
  if (i == quantity.size() || quantity.size() - i > 3) return 0;
  return std::stoi(quantity.substr(i));
}

/// Window of the criteria for a scenario: [start, min(end, time of the last sample of a complete run)].
void window_of(const Scenario& sc, const DlccOptions& o, double& start, double& end) {
  const double run_end = static_cast<double>(sc.expected_samples() - 1) * sc.period_s;
  start = o.window_start_s;
  end = std::min(o.window_end_s, run_end);
}

/// Applies the criterion to a finished run (its per-sample record, Scenario::record_criteria).
DlccTrial judge(const Scenario& sc, const ScenarioResult& r, double mass, const DlccOptions& o) {
  DlccTrial t;
  t.mass_kg = mass;
  t.status = r.status;
  t.run_end_s = r.duration_s;
  t.max_abs_torque = r.max_abs_torque;
  const int n = sc.dof();
  const double T = sc.period_s;
  const long recorded = static_cast<long>(r.ee_error_trace.size());
  if (r.bound_trace.size() != static_cast<std::size_t>(recorded) * static_cast<std::size_t>(n))
    throw std::logic_error("dlcc: the run did not record the criteria (Scenario::record_criteria)");
  double ws = 0.0, we = 0.0;
  window_of(sc, o, ws, we);
  // Sample k is at t = k T (sim/simulator.hpp).
  long k0 = static_cast<long>(std::ceil(ws / T - 1e-9));
  const long k_end = static_cast<long>(std::floor(we / T + 1e-9));  // last sample of the window
  const long k1 = std::min(k_end, recorded - 1);                       // last one the run reached
  t.window_start_s = static_cast<double>(k0) * T;
  t.window_end_s = static_cast<double>(k_end) * T;
  const auto bound_at = [&](long k, int j) { return r.bound_trace[static_cast<std::size_t>(k * n + j)]; };

  const bool tracking = o.criterion == DlccCriterion::tracking;
  if (tracking && o.from_path_start) {
    long k = k0;
    double closest = kInf;
    while (k <= k1 && !(r.ee_error_trace[static_cast<std::size_t>(k)] <= o.bound_m)) {
      closest = std::min(closest, r.ee_error_trace[static_cast<std::size_t>(k)]);
      ++k;
    }
    if (k > k1) {
      t.window_start_s = std::numeric_limits<double>::quiet_NaN();  // never opened
      if (r.ok) {
        t.constraint = DlccConstraint::off_path;
        t.time_s = t.window_end_s;
        t.value = closest;
        t.limit = o.bound_m;
      } else {
        t.constraint = DlccConstraint::run_stopped;
        t.time_s = r.fail_time_s;
        t.joint = joint_of(r.fail_quantity);
        t.value = std::numeric_limits<double>::quiet_NaN();
        t.limit = std::numeric_limits<double>::quiet_NaN();
      }
      return t;
    }
    k0 = k;
    t.window_start_s = static_cast<double>(k0) * T;
  }

  // Statistics of the window (over the samples the run reached).
  std::vector<long> at_bound(static_cast<std::size_t>(n), 0), at_upper(static_cast<std::size_t>(n), 0);
  long first_path_k = -1, first_bound_k = -1;
  int first_bound_j = -1;
  for (long k = k0; k <= k1; ++k) {
    const double raw = r.ee_error_trace[static_cast<std::size_t>(k)];
    const double e = std::isfinite(raw) ? raw : kInf;
    if (e > t.max_path_error_m) {
      t.max_path_error_m = e;
      t.max_path_error_time_s = static_cast<double>(k) * T;
    }
    if (first_path_k < 0 && !(e <= o.bound_m)) first_path_k = k;
    for (int j = 0; j < n; ++j) {
      const signed char b = bound_at(k, j);
      if (b == 0) continue;
      ++at_bound[static_cast<std::size_t>(j)];
      if (b > 0) ++at_upper[static_cast<std::size_t>(j)];
      if (first_bound_k < 0) {
        first_bound_k = k;
        first_bound_j = j;
      }
    }
  }
  if (first_bound_k >= 0) {
    t.first_bound_joint = first_bound_j + 1;
    t.first_bound_time_s = static_cast<double>(first_bound_k) * T;
    t.first_bound_upper = bound_at(first_bound_k, first_bound_j) > 0;
  }
  const long window_samples = std::max(1L, k1 - k0 + 1);
  for (int j = 0; j < n; ++j) {
    const long c = at_bound[static_cast<std::size_t>(j)];
    if (c > 0 && (t.most_saturated_joint == 0 || c > at_bound[static_cast<std::size_t>(t.most_saturated_joint - 1)])) {
      t.most_saturated_joint = j + 1;
      t.most_saturated_fraction = static_cast<double>(c) / static_cast<double>(window_samples);
      t.most_saturated_upper = 2 * at_upper[static_cast<std::size_t>(j)] > c;
    }
  }
  if (k1 >= 0 && k1 >= k0) t.final_ee_error_m = r.ee_error_trace[static_cast<std::size_t>(k1)];

  if (tracking) {
    // The earlier violation binds; at the same sample the torque bound is named (it is the cause).
    const bool torque = first_bound_k >= 0 && (first_path_k < 0 || first_bound_k <= first_path_k);
    if (torque) {
      t.constraint = DlccConstraint::torque_bound;
      t.joint = t.first_bound_joint;
      t.time_s = t.first_bound_time_s;
      t.bound = t.first_bound_upper ? "upper" : "lower";
      // The record keeps the side, not the torque: the command and the bound are in `ismc simulate`'s trace.
      t.value = std::numeric_limits<double>::quiet_NaN();
      t.limit = std::numeric_limits<double>::quiet_NaN();
      return t;
    }
    if (first_path_k >= 0) {
      t.constraint = DlccConstraint::path_error;
      t.time_s = static_cast<double>(first_path_k) * T;
      t.value = r.ee_error_trace[static_cast<std::size_t>(first_path_k)];
      t.limit = o.bound_m;
      return t;
    }
    if (!r.ok && recorded - 1 < k_end) {
      t.constraint = DlccConstraint::run_stopped;
      t.time_s = r.fail_time_s;
      t.joint = joint_of(r.fail_quantity);
      t.value = std::numeric_limits<double>::quiet_NaN();
      t.limit = std::numeric_limits<double>::quiet_NaN();
      return t;
    }
    t.pass = true;
    return t;
  }

  // ptp: the tool error at the end of the window.
  if (recorded - 1 < k_end) {
    t.constraint = DlccConstraint::run_stopped;
    t.time_s = r.fail_time_s;
    t.joint = joint_of(r.fail_quantity);
    t.value = std::numeric_limits<double>::quiet_NaN();
    t.limit = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  t.final_ee_error_m = r.ee_error_trace[static_cast<std::size_t>(k_end)];
  if (t.final_ee_error_m <= o.bound_m) {
    t.pass = true;
    return t;
  }
  t.constraint = DlccConstraint::final_error;
  t.time_s = t.window_end_s;
  t.value = t.final_ee_error_m;
  t.limit = o.bound_m;
  t.joint = t.most_saturated_joint;
  if (t.joint > 0) t.bound = t.most_saturated_upper ? "upper" : "lower";
  return t;
}

/// One run on a scenario the caller owns (a worker's copy): only the plant's payload mass changes.
DlccTrial evaluate_owned(Scenario& sc, double mass, const DlccOptions& o) {
  sc.robot.payload.mass = mass;
  sc.record_criteria = true;
  const ScenarioResult r = run_scenario(sc);
  return judge(sc, r, mass, o);
}

/// Runs the evaluations of a search on the host's pool (run/parallel.hpp). Worker w calls evaluate(w, mass)
/// only from its own thread; the only shared state is the result slots (one writer each), the stop index and
/// the progress.
class Pool {
 public:
  Pool(const DlccEvaluator& evaluate, int threads, const DlccProgressFn& progress)
      : evaluate_(evaluate), threads_(threads), progress_(progress) {}

  /// Evaluates masses[i] for i = 0, 1, ... in order of index; once masses[f] fails, indices beyond
  /// f + extra are not started. Returns the slots (empty for indices never started).
  std::vector<std::optional<DlccTrial>> run(const std::vector<double>& masses, const char* phase,
                                            std::size_t extra_after_failure) {
    std::vector<std::optional<DlccTrial>> slots(masses.size());
    std::atomic<std::size_t> stop{masses.size()};
    run_parallel(masses.size(), threads_, [&](std::size_t i, int worker) {
      if (i >= stop.load()) return;
      DlccTrial t = evaluate_(worker, masses[i]);
      t.mass_kg = masses[i];
      t.phase = phase;
      if (!t.pass) {
        const std::size_t s = i + extra_after_failure + 1;
        std::size_t cur = stop.load();
        while (s < cur && !stop.compare_exchange_weak(cur, s)) {
        }
      }
      report(t);
      slots[i] = std::move(t);
    });
    return slots;
  }

  int runs() const noexcept { return runs_; }
  void set_bracket(double lo, double hi) {
    const std::lock_guard<std::mutex> lock(progress_mutex_);
    lo_ = lo;
    hi_ = hi;
  }

 private:
  void report(const DlccTrial& t) {
    const std::lock_guard<std::mutex> lock(progress_mutex_);
    ++runs_;
    if (t.pass && t.mass_kg < hi_) lo_ = std::max(lo_, t.mass_kg);
    if (!t.pass) hi_ = std::min(hi_, t.mass_kg);
    if (progress_) {
      DlccProgress p;
      p.runs_done = runs_;
      p.phase = t.phase.c_str();
      p.mass_kg = t.mass_kg;
      p.pass = t.pass;
      p.lo_kg = lo_;
      p.hi_kg = hi_;
      progress_(p);
    }
  }

  const DlccEvaluator& evaluate_;
  int threads_;
  const DlccProgressFn& progress_;
  std::mutex progress_mutex_;
  int runs_ = 0;
  double lo_ = 0.0, hi_ = kInf;
};

int thread_count(const DlccOptions& o) { return resolve_threads(o.threads); }

}  // namespace

DlccTrial evaluate_payload(const Scenario& scenario, double mass_kg, const DlccOptions& options) {
  Scenario sc = scenario;
  return evaluate_owned(sc, mass_kg, options);
}

DlccResult search_dlcc(const DlccOptions& o, const DlccEvaluator& evaluate, const DlccProgressFn& progress) {
  if (const std::string bad = check_dlcc_options(o); !bad.empty()) throw InputError(ErrorKind::usage, bad);
  DlccResult res;
  res.criterion = o.criterion;
  res.bound_m = o.bound_m;
  res.from_path_start = o.from_path_start;
  res.window_start_s = o.window_start_s;
  res.window_end_s = o.window_end_s;
  res.threads = thread_count(o);
  const auto start = std::chrono::steady_clock::now();
  Pool pool(evaluate, res.threads, progress);

  // Coarse scan: 0, step, 2 step, ... up to max (max itself as the last point when it is not on the grid).
  std::vector<double> scan;
  const long steps = static_cast<long>(std::floor(o.max_kg / o.step_kg + 1e-9));
  for (long k = 0; k <= steps; ++k) scan.push_back(static_cast<double>(k) * o.step_kg);
  if (scan.back() < o.max_kg - 1e-12) scan.push_back(o.max_kg);
  const std::vector<std::optional<DlccTrial>> slots =
      pool.run(scan, "scan", static_cast<std::size_t>(o.extra_steps));
  std::size_t first_fail = scan.size();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!slots[i]) continue;
    res.tried.push_back(*slots[i]);
    if (!slots[i]->pass && first_fail == scan.size()) first_fail = i;
  }
  for (std::size_t i = first_fail + 1; i < slots.size(); ++i)
    if (slots[i] && slots[i]->pass) res.passes_above_failure_kg.push_back(slots[i]->mass_kg);

  if (first_fail == scan.size()) {
    // Every payload up to max passed: the capacity is at least max.
    res.bracketed = false;
    res.dlcc_kg = scan.back();
    res.first_fail_kg = kInf;
    res.binding.mass_kg = scan.back();
  } else if (first_fail == 0) {
    res.bracketed = true;
    res.zero_payload_fails = true;
    res.dlcc_kg = 0.0;
    res.first_fail_kg = 0.0;
    res.binding = *slots[0];
  } else {
    res.bracketed = true;
    double lo = scan[first_fail - 1], hi = scan[first_fail];
    DlccTrial hi_trial = *slots[first_fail];
    // P-section: P interior points per round, one per thread; P = 1 is bisection.
    const std::size_t P = static_cast<std::size_t>(std::max(1, res.threads));
    while (hi - lo > o.tolerance_kg) {
      pool.set_bracket(lo, hi);
      std::vector<double> pts;
      for (std::size_t j = 1; j <= P; ++j)
        pts.push_back(lo + (hi - lo) * static_cast<double>(j) / static_cast<double>(P + 1));
      const std::vector<std::optional<DlccTrial>> r = pool.run(pts, "refine", pts.size());
      ++res.refine_rounds;
      std::size_t f = pts.size();
      for (std::size_t j = 0; j < r.size(); ++j) {
        res.tried.push_back(*r[j]);
        if (!r[j]->pass && f == pts.size()) f = j;
      }
      for (std::size_t j = f + 1; j < r.size(); ++j)
        if (r[j]->pass) res.passes_above_failure_kg.push_back(r[j]->mass_kg);
      if (f < pts.size()) {
        hi = pts[f];
        hi_trial = *r[f];
        if (f > 0) lo = pts[f - 1];
      } else {
        lo = pts.back();
      }
    }
    res.dlcc_kg = lo;
    res.first_fail_kg = hi;
    res.binding = hi_trial;
  }
  res.non_monotonic = !res.passes_above_failure_kg.empty();
  std::sort(res.passes_above_failure_kg.begin(), res.passes_above_failure_kg.end());
  std::stable_sort(res.tried.begin(), res.tried.end(),
                   [](const DlccTrial& a, const DlccTrial& b) { return a.mass_kg < b.mass_kg; });
  res.iterations = pool.runs();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

DlccResult find_dlcc(const Scenario& scenario, const DlccOptions& o, const DlccProgressFn& progress) {
  if (const std::string bad = check_dlcc_options(o); !bad.empty()) throw InputError(ErrorKind::usage, bad);
  double ws = 0.0, we = 0.0;
  window_of(scenario, o, ws, we);
  if (!(we > ws))
    throw InputError(ErrorKind::usage,
                     fmt::format("window: expected a start before the end of the run ({} s), found {} s", we, ws));
  // One scenario copy per worker: run_scenario builds its own model, controller and data from it.
  std::vector<Scenario> copies(static_cast<std::size_t>(thread_count(o)), scenario);
  const DlccEvaluator evaluate = [&](int worker, double mass) {
    return evaluate_owned(copies[static_cast<std::size_t>(worker)], mass, o);
  };
  DlccResult res = search_dlcc(o, evaluate, progress);
  res.window_start_s = ws;
  res.window_end_s = we;
  return res;
}

// ---- another controller on the same scenario ---------------------------------------------------------------

namespace {

template <typename F> decltype(auto) with_params_type(ControllerType t, F&& f) {
  switch (t) {
    case ControllerType::pd: return f(PdGravityParams<double, 1>{});
    case ControllerType::ctc: return f(ComputedTorqueParams<double, 1>{});
    case ControllerType::smc: return f(SmcParams<double, 1>{});
    case ControllerType::bl_smc: return f(BoundaryLayerSmcParams<double, 1>{});
    case ControllerType::ismc: break;
  }
  return f(IsmcParams<double, 1>{});
}

/// Unit of a parameter of a law, or null if the law has no parameter of that name.
const char* unit_of(ControllerType t, const std::string& name) {
  return with_params_type(t, [&](auto p) -> const char* {
    const auto* d = find_param<decltype(p)>(name);
    return d == nullptr ? nullptr : d->unit;
  });
}

bool admits_all(ControllerType t, const ControllerSetting& s) {
  return with_params_type(t, [&](auto p) {
    const auto* d = find_param<decltype(p)>(s.name);
    if (d == nullptr) return false;
    for (double v : s.values)
      if (!d->admits(v)) return false;
    return true;
  });
}

}  // namespace

Scenario with_controller(const Scenario& scenario, ControllerType type, std::vector<std::string>* kept) {
  Scenario sc = scenario;
  sc.controller = type;
  sc.controller_params.clear();
  for (const ControllerSetting& s : scenario.controller_params) {
    const char* from = unit_of(scenario.controller, s.name);
    const char* to = unit_of(type, s.name);
    if (from == nullptr || to == nullptr || std::strcmp(from, to) != 0 || !admits_all(type, s)) continue;
    sc.controller_params.push_back(s);
    if (kept != nullptr) kept->push_back(s.name);
  }
  return sc;
}

}  // namespace ismc
