// The DLCC search's options (analysis/dlcc.hpp): criteria by name, defaults, the check of an option set. Apart
// from the search so that the readers of files that name them (io/sweep_spec.cpp) need nothing of a run.
#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "ismc/analysis/dlcc.hpp"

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

namespace {
constexpr double kMinRelativeTolerance = 1e-12;
}  // namespace

std::string check_dlcc_options(const DlccOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (o.criterion != DlccCriterion::ptp && o.criterion != DlccCriterion::tracking)
    return "criterion: expected ptp or tracking";
  if (!positive(o.bound_m)) return fmt::format("bound: expected an error bound > 0 m, found {}", o.bound_m);
  if (!positive(o.step_kg)) return fmt::format("step: expected a scan step > 0 kg, found {}", o.step_kg);
  if (!positive(o.tolerance_kg))
    return fmt::format("tolerance: expected a tolerance > 0 kg, found {}", o.tolerance_kg);
  // The bracket [lo, hi] cannot shrink below the spacing of doubles near max: a tolerance under 1e-12 of the
  // scan's range (about 4500 ulp) could never be met.
  if (std::isfinite(o.max_kg) && o.tolerance_kg < kMinRelativeTolerance * std::max(1.0, o.max_kg))
    return fmt::format("tolerance: expected a tolerance >= {:g} kg ({:g} of max = {} kg: a bracket cannot shrink "
                       "below the spacing of doubles), found {}",
                       kMinRelativeTolerance * std::max(1.0, o.max_kg), kMinRelativeTolerance, o.max_kg,
                       o.tolerance_kg);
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

}  // namespace ismc
