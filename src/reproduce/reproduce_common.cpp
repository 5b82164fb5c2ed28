// Small helpers of `ismc reproduce` shared by the sections: the DLCC settings and their texts, a run's state
// and tool error, column helpers and the names of the laws.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include <fmt/format.h>

#include "reproduce_internal.hpp"

namespace ismc::reproduce {

void compute_dlcc(DlccOutcome& out, const Scenario& scenario) {
  try {
    out.result = find_dlcc(scenario, out.options);
    out.computed = true;
  } catch (const std::exception& e) {
    out.computed = false;
    out.error = e.what();
  }
}

const char* controller_name(ControllerType t) noexcept { return law_label(t); }

const char* verdict(bool agrees) noexcept { return agrees ? "Agrees." : "Does not agree."; }

std::string fmt_kg(double kg) { return fmt::format("{:.3f} kg", kg); }

DlccOptions dlcc_options(DlccCriterion c, bool from_path_start) {
  DlccOptions o;
  o.criterion = c;
  o.bound_m = c == DlccCriterion::ptp ? kPtpDelta_m : kTrackBound_m;
  o.step_kg = 0.1;
  o.tolerance_kg = 0.001;
  o.max_kg = 20.0;  // above the static limit of joint 2 at full reach (9.4 kg, docs/models.md) with margin
  o.extra_steps = 3;
  o.from_path_start = from_path_start;
  o.threads = 1;  // the searches themselves run side by side
  return o;
}

std::string dlcc_text(const DlccOutcome& o) {
  if (!o.computed) return "not computed (" + o.error + ")";
  const DlccResult& r = o.result;
  if (!r.bracketed) return fmt::format("above {:.3f} kg (every payload up to the scan's end passed)", o.options.max_kg);
  if (r.zero_payload_fails) return "none (the arm fails the criterion without payload)";
  return fmt_kg(r.dlcc_kg);
}

std::string binding_text(const DlccOutcome& o) {
  if (!o.computed || !o.result.bracketed) return "none";
  const DlccTrial& b = o.result.binding;
  std::string s = to_string(b.constraint);
  for (char& c : s)
    if (c == '_') c = ' ';
  if (b.joint > 0) s += fmt::format(", joint {}", b.joint);
  if (!b.bound.empty()) s += " (" + b.bound + " bound)";
  s += fmt::format(" at t = {:.3f} s", b.time_s);
  if (std::isfinite(b.value) && std::isfinite(b.limit) && b.limit > 0)
    s += fmt::format(", {:.4f} m > {:.4f} m", b.value, b.limit);
  return s;
}

std::string bound_touch_text(const DlccOutcome& o) {
  if (!o.computed) return "not computed";
  const DlccResult& r = o.result;
  const int runs = static_cast<int>(r.tried.size());
  if (r.runs_at_bound == 0) return fmt::format("no (0 of {} runs)", runs);
  double lightest = std::numeric_limits<double>::infinity();
  for (const DlccTrial& t : r.tried)
    if (t.bound_touched) lightest = std::min(lightest, t.mass_kg);
  return fmt::format("yes ({} of {} runs, the lightest {})", r.runs_at_bound, runs, fmt_kg(lightest));
}

bool has_capacity(const DlccOutcome& o) noexcept {
  return o.computed && o.result.bracketed && !o.result.zero_payload_fails && o.result.dlcc_kg > 0.0;
}

std::vector<double> every(const std::vector<double>& v, std::size_t stride) {
  std::vector<double> out;
  if (stride == 0) stride = 1;
  for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v);
  for (double& x : out) x *= k;
  return out;
}

std::vector<double> tool_error(const Run& r, double scale) {
  const auto& x = r.col("ee_x");
  const auto& y = r.col("ee_y");
  const auto& z = r.col("ee_z");
  const auto& xd = r.col("ee_x_des");
  const auto& yd = r.col("ee_y_des");
  const auto& zd = r.col("ee_z_des");
  std::vector<double> e(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    e[i] = scale * std::sqrt((x[i] - xd[i]) * (x[i] - xd[i]) + (y[i] - yd[i]) * (y[i] - yd[i]) +
                             (z[i] - zd[i]) * (z[i] - zd[i]));
  return e;
}

double max_tool_error_until(const Trace& trace, double t_end_s) {
  const std::span<const double> t = trace.column("t"), x = trace.column("ee_x"), y = trace.column("ee_y"),
                                z = trace.column("ee_z"), xd = trace.column("ee_x_des"), yd = trace.column("ee_y_des"),
                                zd = trace.column("ee_z_des");
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size() && t[i] <= t_end_s + 1e-9; ++i)
    worst = std::max(worst, std::sqrt((x[i] - xd[i]) * (x[i] - xd[i]) + (y[i] - yd[i]) * (y[i] - yd[i]) +
                                      (z[i] - zd[i]) * (z[i] - zd[i])));
  return worst;
}

double max_tool_error_until(const Run& r, double t_end_s) {
  return r.done ? max_tool_error_until(r.trace, t_end_s) : std::nan("");
}

double first_time_within(const Run& r, double bound) {
  if (!r.done) return std::nan("");
  const std::vector<double> e = tool_error(r);
  const std::vector<double>& t = r.col("t");
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e[i] <= bound) return t[i];
  return std::nan("");
}

std::string run_state(const Run& r) {
  if (!r.done) return "not run";
  if (r.result.ok) return fmt::format("completed ({:g} s)", r.result.duration_s);
  return fmt::format("**stopped** at t = {:.3f} s ({}{}{})", r.result.fail_time_s, r.result.status,
                     r.result.fail_quantity.empty() ? "" : ", " + r.result.fail_quantity,
                     r.result.controller_status.empty() ? "" : ", controller: " + r.result.controller_status);
}

Series line(std::string csv, std::string cols, std::string title, std::string colour, double width, int dash) {
  Series s;
  s.csv = std::move(csv);
  s.columns = std::move(cols);
  s.title = std::move(title);
  s.colour = std::move(colour);
  s.width = width;
  s.dash = dash;
  return s;
}

Panel heat_map_panel(std::string title, std::string xlabel, std::string extra, const std::string& csv,
                     std::string boxes_columns, std::string label_columns, const char* label_font) {
  Panel panel;
  panel.title = std::move(title);
  panel.xlabel = std::move(xlabel);
  panel.key = "off";
  panel.extra = std::move(extra);
  Series boxes;
  boxes.csv = csv;
  boxes.columns = std::move(boxes_columns);
  boxes.style = "boxxyerror fs solid 1.0 noborder";
  boxes.palette = true;
  Series labels;
  labels.csv = csv;
  labels.columns = std::move(label_columns);
  labels.style = fmt::format("labels font '{}'", label_font);
  labels.colour = "#000000";
  panel.series = {boxes, labels};
  return panel;
}

}  // namespace ismc::reproduce
