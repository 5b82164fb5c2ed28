// The DLCC search of Section 4 / Fig. 4 (analysis/dlcc.hpp, docs/dlcc.md): criteria evaluated on the
// per-sample trace of run_scenario(), a coarse scan and a P-section of the bracket on the host's thread pool.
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
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "ismc/control/params.hpp"
#include "ismc/control/registry.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/run/parallel.hpp"
#include "ismc/run/run.hpp"
#include "ismc/sim/actuator.hpp"

namespace ismc {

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

/// The per-sample criteria of a run, from its trace: the tool error |p(q) - p_des| (m) and, per joint, +1 if
/// the command was at or above the eq. (4.1) upper bound at the plant's speed, -1 at or below the lower one, 0
/// inside (the test of Metrics::saturated_fraction).
struct Criteria {
  std::vector<double> ee_error;
  std::vector<signed char> bound;  ///< row-major [sample][joint]
};

void criteria_of(const Scenario& sc, const Trace& tr, Criteria& c) {
  const int n = sc.dof();
  const std::size_t rows = tr.rows();
  c.ee_error.resize(rows);
  c.bound.resize(rows * static_cast<std::size_t>(n));
  const auto col = [&](const std::string& name) { return tr.column(name); };
  const std::span<const double> ex = col("ee_x"), ey = col("ee_y"), ez = col("ee_z"), dx = col("ee_x_des"),
                                dy = col("ee_y_des"), dz = col("ee_z_des");
  for (std::size_t k = 0; k < rows; ++k)
    c.ee_error[k] = (Vec3<double>(ex[k], ey[k], ez[k]) - Vec3<double>(dx[k], dy[k], dz[k])).norm();
  for (int i = 0; i < n; ++i) {
    const std::span<const double> qd = col(fmt::format("qd{}", i + 1)), u = col(fmt::format("ucmd{}", i + 1));
    const LinkParams<double>& link = sc.robot.links[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < rows; ++k) {
      const TorqueBounds<double> b = motor_bounds(link, qd[k]);
      c.bound[k * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)] =
          u[k] >= b.upper ? 1 : (u[k] <= b.lower ? -1 : 0);
    }
  }
}

/// The samples a trial is judged over: k0 .. k1 (the last one the run reached), k_end the window's last.
struct WindowSamples {
  long k0 = 0, k1 = -1, k_end = -1, recorded = 0;
};

/// The trial stops at the run's failure (the run ended before the criterion could be judged).
DlccTrial& stopped(DlccTrial& t, const ScenarioResult& r) {
  t.constraint = DlccConstraint::run_stopped;
  t.time_s = r.fail_time_s;
  t.joint = joint_of(r.fail_quantity);
  t.value = std::numeric_limits<double>::quiet_NaN();
  t.limit = std::numeric_limits<double>::quiet_NaN();
  return t;
}

/// The first sample in [k0, k_last] at which the tool is within the bound of the path; -1 if none. closest
/// receives the smallest error over the samples looked at.
long path_entry(const Criteria& crit, double bound_m, long k0, long k_last, double& closest) {
  closest = kInf;
  for (long k = k0; k <= k_last; ++k) {
    const double e = crit.ee_error[static_cast<std::size_t>(k)];
    if (e <= bound_m) return k;
    if (std::isfinite(e)) closest = std::min(closest, e);
  }
  return -1;
}

/// First violations, for the tracking verdict: the path error inside the path window, a command at a bound
/// from t = 0.
struct WindowEvents {
  long first_path_k = -1, first_bound_k = -1;
};

/// Statistics of a run over the samples it reached: inside the path window (k0 .. k1) the largest path error
/// and the first sample beyond the bound; from t = 0 to the window's end (0 .. k1) the first and the most
/// frequent eq. (4.1) bound touch; the final error.
WindowEvents window_statistics(const Criteria& crit, int n, const DlccOptions& o, double T, const WindowSamples& w,
                               DlccTrial& t) {
  const auto bound_at = [&](long k, int j) { return crit.bound[static_cast<std::size_t>(k * n + j)]; };
  WindowEvents ev;
  for (long k = w.k0; k <= w.k1; ++k) {
    const double raw = crit.ee_error[static_cast<std::size_t>(k)];
    const double e = std::isfinite(raw) ? raw : kInf;
    if (e > t.max_path_error_m) {
      t.max_path_error_m = e;
      t.max_path_error_time_s = static_cast<double>(k) * T;
    }
    if (ev.first_path_k < 0 && !(e <= o.bound_m)) ev.first_path_k = k;
  }
  std::vector<long> at_bound(static_cast<std::size_t>(n), 0), at_upper(static_cast<std::size_t>(n), 0);
  int first_bound_j = -1;
  for (long k = 0; k <= w.k1; ++k) {
    for (int j = 0; j < n; ++j) {
      const signed char b = bound_at(k, j);
      if (b == 0) continue;
      ++at_bound[static_cast<std::size_t>(j)];
      if (b > 0) ++at_upper[static_cast<std::size_t>(j)];
      if (ev.first_bound_k < 0) {
        ev.first_bound_k = k;
        first_bound_j = j;
      }
    }
  }
  if (ev.first_bound_k >= 0) {
    t.bound_touched = true;
    t.first_bound_joint = first_bound_j + 1;
    t.first_bound_time_s = static_cast<double>(ev.first_bound_k) * T;
    t.first_bound_upper = bound_at(ev.first_bound_k, first_bound_j) > 0;
  }
  const long samples = std::max(1L, w.k1 + 1);
  for (int j = 0; j < n; ++j) {
    const long c = at_bound[static_cast<std::size_t>(j)];
    if (c > 0 && (t.most_saturated_joint == 0 || c > at_bound[static_cast<std::size_t>(t.most_saturated_joint - 1)])) {
      t.most_saturated_joint = j + 1;
      t.most_saturated_fraction = static_cast<double>(c) / static_cast<double>(samples);
      t.most_saturated_upper = 2 * at_upper[static_cast<std::size_t>(j)] > c;
    }
  }
  if (w.k1 >= 0 && w.k1 >= w.k0) t.final_ee_error_m = crit.ee_error[static_cast<std::size_t>(w.k1)];
  if (!crit.ee_error.empty()) t.start_ee_error_m = crit.ee_error.front();
  return ev;
}

/// Tracking (Fig. 4b): the earlier violation binds; at the same sample the torque bound is named (the cause).
DlccTrial& judge_tracking(const ScenarioResult& r, const Criteria& crit, const DlccOptions& o, double T,
                          const WindowSamples& w, const WindowEvents& ev, DlccTrial& t) {
  const bool torque = ev.first_bound_k >= 0 && (ev.first_path_k < 0 || ev.first_bound_k <= ev.first_path_k);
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
  if (ev.first_path_k >= 0) {
    t.constraint = DlccConstraint::path_error;
    t.time_s = static_cast<double>(ev.first_path_k) * T;
    t.value = crit.ee_error[static_cast<std::size_t>(ev.first_path_k)];
    t.limit = o.bound_m;
    return t;
  }
  if (!r.ok && w.recorded - 1 < w.k_end) return stopped(t, r);
  t.pass = true;
  return t;
}

/// Point to point (Fig. 4a): the tool error at the end of the window.
DlccTrial& judge_ptp(const ScenarioResult& r, const Criteria& crit, const DlccOptions& o, const WindowSamples& w,
                     DlccTrial& t) {
  if (w.recorded - 1 < w.k_end) return stopped(t, r);
  t.final_ee_error_m = crit.ee_error[static_cast<std::size_t>(w.k_end)];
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

/// Applies the criterion to a finished run (its per-sample criteria), the path window opening at
/// o.window_start_s as given.
DlccTrial judge(const Scenario& sc, const ScenarioResult& r, const Criteria& crit, double mass, const DlccOptions& o) {
  DlccTrial t;
  t.mass_kg = mass;
  t.status = r.status;
  t.run_end_s = r.duration_s;
  t.max_abs_torque = r.max_abs_torque;
  const double T = sc.period_s;
  double ws = 0.0, we = 0.0;
  window_of(sc, o, ws, we);
  // Sample k is at t = k T (sim/closed_loop.hpp).
  WindowSamples w;
  w.recorded = static_cast<long>(crit.ee_error.size());
  w.k0 = static_cast<long>(std::ceil(ws / T - 1e-9));
  w.k_end = static_cast<long>(std::floor(we / T + 1e-9));  // last sample of the window
  w.k1 = std::min(w.k_end, w.recorded - 1);                 // last one the run reached
  t.window_start_s = static_cast<double>(w.k0) * T;
  t.window_end_s = static_cast<double>(w.k_end) * T;
  const WindowEvents ev = window_statistics(crit, sc.dof(), o, T, w, t);
  return o.criterion == DlccCriterion::tracking ? judge_tracking(r, crit, o, T, w, ev, t) : judge_ptp(r, crit, o, w, t);
}

/// What one worker of a search owns: its copy of the scenario (only the plant's payload mass changes), the
/// trace and the criteria of its runs (storage reused from run to run).
struct Worker {
  Scenario scenario;
  Trace trace;
  Criteria criteria;
};

DlccTrial evaluate_owned(Worker& w, double mass, const DlccOptions& o) {
  w.scenario.robot.payload.mass = mass;
  const ScenarioResult r = run_scenario(w.scenario, &w.trace);
  criteria_of(w.scenario, w.trace, w.criteria);
  return judge(w.scenario, r, w.criteria, mass, o);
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
  Worker w{scenario, {}, {}};
  return evaluate_owned(w, mass_kg, options);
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
      // No double strictly inside the bracket is left to try (only reachable with a tolerance near the spacing
      // of doubles; check_dlcc_options keeps it above): the bracket is as narrow as it can be.
      if (!(pts.front() > lo && pts.back() < hi)) break;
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
  res.runs_at_bound = static_cast<int>(
      std::count_if(res.tried.begin(), res.tried.end(), [](const DlccTrial& t) { return t.bound_touched; }));
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

double reference_motion_end_s(const Scenario& sc) {
  double end = 0.0;
  std::visit(
      [&](const auto& table) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(table)>, std::monostate>) {
          const auto& rows = table.rows();
          for (std::size_t k = rows.size(); k-- > 1;)
            if (rows[k].p_desired != rows[k - 1].p_desired) {
              end = rows[k].t;
              return;
            }
        }
      },
      sc.reference.table);
  return end;
}

DlccResult find_dlcc(const Scenario& scenario, const DlccOptions& o, const DlccProgressFn& progress) {
  if (const std::string bad = check_dlcc_options(o); !bad.empty()) throw InputError(ErrorKind::usage, bad);
  double ws = 0.0, we = 0.0;
  window_of(scenario, o, ws, we);
  if (!(we > ws))
    throw InputError(ErrorKind::usage,
                     fmt::format("window: expected a start before the end of the run ({} s), found {} s", we, ws));
  const bool tracking = o.criterion == DlccCriterion::tracking;
  const double motion_end = reference_motion_end_s(scenario);
  const double T = scenario.period_s;
  if (tracking && ws > motion_end + 1e-9)
    throw InputError(ErrorKind::usage,
                     fmt::format("window: the tracking criterion's path window must open at or before the end of the "
                                 "reference's motion ({} s), found a start at {} s",
                                 motion_end, ws));
  DlccOptions fixed = o;
  int entry_runs = 0;
  if (tracking && o.from_path_start) {
    // The path window's opening, fixed once before the search: the zero-payload run's first sample within the
    // bound of the path, at or after the start asked for, and not after the reference's motion ends.
    Worker w0{scenario, {}, {}};
    w0.scenario.robot.payload.mass = 0.0;
    const ScenarioResult r0 = run_scenario(w0.scenario, &w0.trace);
    criteria_of(w0.scenario, w0.trace, w0.criteria);
    entry_runs = 1;
    const long k0 = static_cast<long>(std::ceil(ws / T - 1e-9));
    const long k_motion = static_cast<long>(std::floor(motion_end / T + 1e-9));
    const long k_end = static_cast<long>(std::floor(we / T + 1e-9));
    // Before the window's last sample, so that the window keeps at least two samples.
    const long k_last = std::min({k_motion, k_end - 1, static_cast<long>(w0.criteria.ee_error.size()) - 1});
    double closest = kInf;
    const long k = path_entry(w0.criteria, o.bound_m, k0, k_last, closest);
    if (k < 0) {
      // No window can open: the search ends at 0 kg with that run as its binding.
      DlccTrial t = judge(w0.scenario, r0, w0.criteria, 0.0, o);
      t.phase = "entry";
      t.pass = false;
      t.window_start_s = std::numeric_limits<double>::quiet_NaN();
      t.bound.clear();
      t.joint = 0;
      if (!r0.ok && static_cast<long>(w0.criteria.ee_error.size()) - 1 < k_motion) {
        stopped(t, r0);
      } else {
        t.constraint = DlccConstraint::off_path;
        t.time_s = motion_end;
        t.value = closest;
        t.limit = o.bound_m;
      }
      DlccResult res;
      res.criterion = o.criterion;
      res.bound_m = o.bound_m;
      res.window_start_s = std::numeric_limits<double>::quiet_NaN();
      res.window_end_s = we;
      res.from_path_start = true;
      res.motion_end_s = motion_end;
      res.bracketed = true;
      res.zero_payload_fails = true;
      res.binding = t;
      res.iterations = 1;
      res.runs_at_bound = t.bound_touched ? 1 : 0;
      res.threads = thread_count(o);
      res.tried.push_back(std::move(t));
      return res;
    }
    fixed.window_start_s = static_cast<double>(k) * T;
  }
  // One scenario copy per worker: run_scenario builds its own model, controller and data from it.
  std::vector<Worker> copies(static_cast<std::size_t>(thread_count(o)), Worker{scenario, {}, {}});
  const DlccEvaluator evaluate = [&](int worker, double mass) {
    return evaluate_owned(copies[static_cast<std::size_t>(worker)], mass, fixed);
  };
  DlccResult res = search_dlcc(fixed, evaluate, progress);
  res.window_start_s = tracking ? fixed.window_start_s : ws;
  res.window_end_s = we;
  res.from_path_start = o.from_path_start;
  res.motion_end_s = motion_end;
  res.iterations += entry_runs;
  return res;
}

// ---- another controller on the same scenario ---------------------------------------------------------------

namespace {

/// Calls f(Params{}) with the parameter struct of law t.
template <typename F> decltype(auto) with_params_type(ControllerType t, F&& f) {
  return visit_law(t, [&](auto law) { return f(typename decltype(law)::template params<double, 1>{}); });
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
