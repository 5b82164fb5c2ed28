// Section 6.2 of the paper: the 6R arm, point to point (Figs. 11-13 and the DLCC) and trajectory tracking
// (Figs. 14-17 and the DLCC), and the DLCC of every controller on both cases.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

#include <fmt/format.h>

#include "ismc/sim/actuator.hpp"
#include "ismc/trajectory/paper_6r.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kPathStride = 10;  // the path figures show every 10th sample

/// Eq. (4.1) at the run's joint speeds: {lower, upper} of joint j (0-based) per sample.
std::pair<std::vector<double>, std::vector<double>> motor_bound_curves(const Run& r, int j) {
  const LinkParams<double>& l = r.scenario.robot.links[static_cast<std::size_t>(j)];
  const std::vector<double>& qd = r.col(fmt::format("qd{}", j + 1));
  std::vector<double> lo(qd.size()), hi(qd.size());
  for (std::size_t i = 0; i < qd.size(); ++i) {
    const TorqueBounds<double> b = motor_bounds(l, qd[i]);
    lo[i] = b.lower;
    hi[i] = b.upper;
  }
  return {lo, hi};
}

/// The path figure: a 3D view and x, y, z against time, the desired path and the runs (every 10th sample).
void path_figure(Context& ctx, const std::string& name, const std::string& title, const std::string& caption,
                 const Run& ref, const std::vector<std::pair<const Run*, std::string>>& runs,
                 const std::vector<std::string>& colours) {
  Columns c;
  const std::size_t k = kPathStride;
  c.add("t", every(ref.col("t"), k));
  c.add("x_des", every(ref.col("ee_x_des"), k));
  c.add("y_des", every(ref.col("ee_y_des"), k));
  c.add("z_des", every(ref.col("ee_z_des"), k));
  for (const auto& [run, label] : runs) {
    c.add("x_" + label, every(run->col("ee_x"), k));
    c.add("y_" + label, every(run->col("ee_y"), k));
    c.add("z_" + label, every(run->col("ee_z"), k));
  }
  const std::string csv = "data/" + name + ".csv";
  ctx.csv(csv, c.csv());
  const auto legend = [](std::string label) {
    for (char& ch : label)
      if (ch == '_') ch = ' ';
    return label;
  };
  Figure f;
  f.png = "figures/" + name + ".png";
  f.width = 1200;
  f.height = 560;
  f.cols = 2;
  f.title = title;
  Panel p;
  p.title = "3D view";
  p.three_d = true;
  p.xlabel = "x (m)";
  p.ylabel = "y (m)";
  p.zlabel = "z (m)";
  p.key = "top left";
  p.extra = "set xyplane relative 0.05\nset grid x y z vertical";
  p.series.push_back(line(csv, "2:3:4", "desired", kRefColour, 2.0, 2));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t col = 5 + 3 * i;
    p.series.push_back(line(csv, fmt::format("{}:{}:{}", col, col + 1, col + 2), legend(runs[i].second), colours[i], 1.6));
    Series start = line(csv, fmt::format("{}:{}:($0 == 0 ? ${} : NaN)", col, col + 1, col + 2), "", colours[i], 1.0);
    start.style = "points";  // the run's first point
    p.series.push_back(start);
  }
  Panel q;
  q.title = "coordinates against time (desired dashed)";
  q.xlabel = "t (s)";
  q.ylabel = "tool position (m)";
  q.key = "outside right top";
  const char* axis[3] = {"x", "y", "z"};
  const int dashes[3] = {1, 4, 5};  // x solid, y dash-dot, z dash-dot-dot; colour tells the run
  for (int a = 0; a < 3; ++a) {
    q.series.push_back(line(csv, fmt::format("1:{}", 2 + a), a == 0 ? "desired" : "", kRefColour, 1.6, 2));
    for (std::size_t i = 0; i < runs.size(); ++i)
      q.series.push_back(line(csv, fmt::format("1:{}", 5 + 3 * i + static_cast<std::size_t>(a)),
                              fmt::format("{} {}", axis[a], legend(runs[i].second)), colours[i], 1.4, dashes[a]));
  }
  f.panels = {p, q};
  ctx.figure(f, caption, csv);
}

/// Joint angles (deg) or speeds (rad/s) of one run against the reference, one curve per joint.
void joints_figure(Context& ctx, const std::string& name, const std::string& title, const std::string& caption,
                   const Run& run, bool speeds) {
  Columns c;
  c.add("t", run.col("t"));
  for (int j = 1; j <= 6; ++j) {
    if (speeds) {
      c.add(fmt::format("qd{}", j), run.col(fmt::format("qd{}", j)));
      c.add(fmt::format("qd_des{}", j), run.col(fmt::format("qddes{}", j)));
    } else {
      c.add(fmt::format("q{}_deg", j), scaled(run.col(fmt::format("q{}", j)), kDeg));
      c.add(fmt::format("q_des{}_deg", j), scaled(run.col(fmt::format("qdes{}", j)), kDeg));
    }
  }
  const std::string csv = "data/" + name + ".csv";
  ctx.csv(csv, c.csv());
  Figure f;
  f.png = "figures/" + name + ".png";
  f.height = 640;
  Panel p;
  p.title = title;
  p.xlabel = "t (s)";
  p.ylabel = speeds ? "joint speed (rad/s)" : "joint angle (deg)";
  p.key = "outside right top";
  for (int j = 0; j < 6; ++j) {
    p.series.push_back(line(csv, fmt::format("1:{}", 2 + 2 * j), speeds ? fmt::format("qd_{}", j + 1) : fmt::format("q_{}", j + 1),
                            kJointColours[j], 1.8));
    p.series.push_back(line(csv, fmt::format("1:{}", 3 + 2 * j), j == 0 ? "reference (dashed)" : "", kJointColours[j], 1.0, 2));
  }
  f.panels.push_back(p);
  ctx.figure(f, caption, csv);
}

/// Six panels of commanded torques with the eq. (4.1) bounds of `bounds_of` drawn.
void torque_figure(Context& ctx, const std::string& name, const std::string& title, const std::string& caption,
                   const std::vector<std::pair<const Run*, std::string>>& runs, const std::vector<std::string>& colours,
                   const Run& bounds_of) {
  Columns c;
  c.add("t", bounds_of.col("t"));
  for (int j = 1; j <= 6; ++j) {
    for (const auto& [run, label] : runs) c.add(fmt::format("u{}_{}", j, label), run->col(fmt::format("ucmd{}", j)));
    auto [lo, hi] = motor_bound_curves(bounds_of, j - 1);
    c.add(fmt::format("u{}_min", j), std::move(lo));
    c.add(fmt::format("u{}_max", j), std::move(hi));
  }
  const std::string csv = "data/" + name + ".csv";
  ctx.csv(csv, c.csv());
  Figure f;
  f.png = "figures/" + name + ".png";
  f.width = 1100;
  f.height = 1000;
  f.rows = 3;
  f.cols = 2;
  f.title = title;
  const std::size_t per = runs.size() + 2;
  for (int j = 0; j < 6; ++j) {
    Panel p;
    p.title = fmt::format("joint {} (u_s = {} N m)", j + 1,
                          bounds_of.scenario.robot.links[static_cast<std::size_t>(j)].stall_torque);
    p.xlabel = "t (s)";
    p.ylabel = fmt::format("u_{} (N m)", j + 1);
    p.key = j == 0 ? "top right" : "off";
    const std::size_t base = 2 + per * static_cast<std::size_t>(j);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      std::string label = runs[i].second;
      for (char& ch : label)
        if (ch == '_') ch = ' ';
      p.series.push_back(line(csv, fmt::format("1:{}", base + i), label, colours[i], i == 0 ? 1.0 : 1.6));
    }
    p.series.push_back(line(csv, fmt::format("1:{}", base + runs.size()), "eq. (4.1) bounds", kBoundColour, 1.4, 2));
    p.series.push_back(line(csv, fmt::format("1:{}", base + runs.size() + 1), "", kBoundColour, 1.4, 2));
    f.panels.push_back(p);
  }
  ctx.figure(f, caption, csv);
}

/// The payloads a search tried (data/dlcc_<case>_<controller>.csv).
std::string trials_csv(Context& ctx, const std::string& key, const DlccOutcome& o) {
  std::string name = key;
  for (char& ch : name)
    if (ch == '/') ch = '_';
  const std::string rel = "data/dlcc_" + name + ".csv";
  Table t;
  t.header = {"mass_kg", "pass", "final_error_m", "max_path_error_m", "window_start_s", "window_end_s",
              "first_bound_joint", "first_bound_time_s", "constraint", "joint", "time_s", "bound", "phase", "status"};
  if (o.computed)
    for (const DlccTrial& tr : o.result.tried)
      t.rows.push_back({Cell::num(tr.mass_kg, 4), Cell::num(tr.pass ? 1 : 0, 0), Cell::num(tr.final_ee_error_m, 6),
                        Cell::num(tr.max_path_error_m, 6), Cell::num(tr.window_start_s, 3), Cell::num(tr.window_end_s, 3),
                        Cell::num(tr.first_bound_joint, 0), Cell::num(tr.first_bound_time_s, 3),
                        Cell::str(to_string(tr.constraint)), Cell::num(tr.joint, 0), Cell::num(tr.time_s, 3),
                        Cell::str(tr.bound), Cell::str(tr.phase), Cell::str(tr.status)});
  ctx.csv(rel, t.csv());
  return rel;
}

/// Metric against payload for the searches of one case, all controllers, with the bound drawn.
void dlcc_scan_figure(Context& ctx, const Results& r, const std::string& case_key, const std::string& name,
                      const std::string& title, const std::string& ylabel, int metric_col, double bound_mm,
                      const std::string& caption) {
  Figure f;
  f.png = "figures/" + name + ".png";
  Panel p;
  p.title = title;
  p.xlabel = "payload (kg)";
  p.ylabel = ylabel;
  p.log_y = true;
  p.key = "bottom right";
  // One colour per law of section 5, in registry order (repeating if there are more laws than colours).
  const char* colours[5] = {kSmcColour, kJointColours[2], kIsmcColour, kJointColours[4], kJointColours[5]};
  std::string first_csv;
  for (std::size_t i = 0; i < std::size(kDlccSectionLaws); ++i) {
    const std::string key = case_key + "/" + to_string(kDlccSectionLaws[i]);
    const DlccOutcome& o = r.dlcc.at(key);
    const std::string csv = trials_csv(ctx, key, o);
    if (first_csv.empty()) first_csv = csv;
    if (!o.computed || o.result.tried.empty()) continue;
    Series s = line(csv, fmt::format("1:(${}*1000)", metric_col), controller_name(kDlccSectionLaws[i]), colours[i % 5], 1.4);
    s.style = "linespoints";
    p.series.push_back(s);
  }
  p.hlines.push_back({bound_mm, fmt::format("bound {} mm", bound_mm), kRefColour, 2});
  f.panels.push_back(p);
  ctx.figure(f, caption, first_csv.substr(0, first_csv.rfind('_')) + "_<controller>.csv");
}

Cell kg_cell(const DlccOutcome& o) {
  if (!o.computed) return Cell::str("not computed");
  if (!o.result.bracketed) return Cell::str(fmt::format("> {:.1f}", o.options.max_kg));
  if (o.result.zero_payload_fails) return Cell::str("none: fails at 0 kg");
  return Cell::num(o.result.dlcc_kg, 3);
}

/// The parameters another law keeps from the scenario's (with_controller of analysis/dlcc.hpp).
std::vector<std::string> kept_names(const Scenario& from, ControllerType to) {
  std::vector<std::string> kept;
  (void)with_controller(from, to, &kept);
  return kept;
}

std::string kept_text(const Scenario& from, ControllerType to) {
  std::string s;
  for (const std::string& k : kept_names(from, to)) s += (s.empty() ? "" : ", ") + k;
  return s.empty() ? "none" : s;
}

/// "0.02 m at t = 7 s": the PTP criterion of a search on the scenario, in words.
std::string ptp_reading(const Scenario& sc, const DlccOptions& o) {
  return fmt::format("delta = {} m at t = {} s", o.bound_m, std::min(o.window_end_s, run_end_s(sc)));
}

/// "without payload" or "with 0.5 kg of payload": what the scenario's arm carries.
std::string payload_text(const Scenario& sc) {
  return sc.robot.payload.mass == 0.0 ? std::string("without payload")
                                      : fmt::format("with {:g} kg of payload", sc.robot.payload.mass);
}

/// How the motors limit the torque, in words.
std::string limits_text(const Scenario& sc) {
  if (!sc.actuator_limits) return "no motor limits on the torque";
  return fmt::format("the motors of the `{}` model{} clip the torque by eq. (4.1)", sc.model,
                     sc.model == "iust6r" ? " (Table 4 of the paper)" : "");
}

/// The end points and timing of the point-to-point reference, beside the paper's.
std::string ptp_motion_text(const Scenario& sc) {
  const std::vector<Vec3<double>> path = desired_path(sc);
  const double end = motion_end_s(sc);
  const Vec3<double> a = path.empty() ? Vec3<double>::Zero() : path.front();
  const Vec3<double> b = path.empty() ? Vec3<double>::Zero() : path[std::min(path.size() - 1, static_cast<std::size_t>(
                                                                               std::llround(end / sc.period_s)))];
  const Vec3<double> pa = paper::ptp_point_a<double>(), pb = paper::ptp_point_b<double>();
  const bool papers = (a - pa).norm() < 1e-6 && (b - pb).norm() < 1e-6 && end == paper::ptp_duration_s<double>;
  return fmt::format("A{} m to B{} m in {:g} s by a {}, then {:g} s at rest ({}); the arm starts {}", point_text(a),
                     point_text(b), end, sc.reference.method, run_end_s(sc) - end,
                     papers ? std::string("the paper's A, B and duration")
                            : fmt::format("the paper's: A{} m to B{} m in {:g} s", point_text(pa), point_text(pb),
                                          paper::ptp_duration_s<double>),
                     starts_at_rest_on_reference(sc) ? "at rest at A" : "off the reference's first sample");
}

}  // namespace

namespace {

void ptp_intro(Document& doc, const Results& r) {
  const Scenario& sc = r.ptp_file;
  const Scenario& smc = r.ptp_smc.scenario;
  const std::vector<std::string> kept = kept_names(sc, ControllerType::smc);
  const bool k_kept = std::find(kept.begin(), kept.end(), "k") != kept.end();
  doc.paragraph(fmt::format(
      "Scenario `{}`: {}; {} with {} ({}); {}. The paper gives no gains for its SMC of Fig. 13; ours keeps the "
      "parameters the two laws share ({}) and {} k = {} rad/s^2, so its switching gain is K = max(k, f_b). {} run: "
      "{}; SMC run: {}.",
      fs::path(sc.source).filename().string(), ptp_motion_text(sc), controller_name(sc.controller), gains_text(sc),
      paper_gains_note(sc, PaperGains::table5), limits_text(sc), kept_text(sc, ControllerType::smc),
      k_kept ? "the scenario's" : "SMC's default floor", values_text(param_values(smc, "k")),
      controller_name(sc.controller), run_state(r.ptp_ismc), run_state(r.ptp_smc)));
}

void ptp_torque_table(Context& ctx, const Results& r) {
  const Run& ismc = r.ptp_ismc;
  const Run& smc = r.ptp_smc;
  Table t;
  t.header = {"joint", "u_s (N m)", "max |u| SMC (N m)", "max |u| ISMC (N m)", "chattering SMC (N m/s)",
              "chattering ISMC (N m/s)"};
  for (int j = 0; j < 6; ++j)
    t.rows.push_back({Cell::num(j + 1, 0), Cell::num(r.ptp_file.robot.links[static_cast<std::size_t>(j)].stall_torque, 1),
                      Cell::num(smc.result.max_abs_torque(j), 3), Cell::num(ismc.result.max_abs_torque(j), 3),
                      Cell::num(smc.result.chattering_index(j), 1), Cell::num(ismc.result.chattering_index(j), 4)});
  ctx.table(fmt::format("6R point to point {}: peak commanded torque and chattering index per joint",
                        payload_text(r.ptp_file)),
            t, "data/table_6r_ptp_torques.csv");
}

void ptp_dlcc(Context& ctx, const Results& r) {
  const Run& ismc = r.ptp_ismc;
  const Run& smc = r.ptp_smc;
  const DlccOutcome& d = r.dlcc.at("ptp/ismc");
  const DlccOutcome& d6 = r.dlcc.at("ptp_end_of_motion/ismc");
  const std::string at_end = ptp_reading(r.ptp_file, d.options);
  Table t;
  t.header = {"quantity", "ours", "paper"};
  const std::string load = payload_text(r.ptp_file);
  t.rows.push_back({Cell::str(fmt::format("final tool error {}, ISMC (m)", load)),
                    Cell::num(ismc.result.final_ee_error, 4), Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("final tool error {}, SMC (m)", load)), Cell::num(smc.result.final_ee_error, 4),
                    Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("DLCC, ISMC, {} (kg)", at_end)), kg_cell(d), Cell::num(kPaperPtpDlccKg, 3)});
  t.rows.push_back({Cell::str(fmt::format("DLCC, ISMC, {}, the end of the motion (kg)",
                                          ptp_reading(r.ptp_file, d6.options))),
                    kg_cell(d6), Cell::num(kPaperPtpDlccKg, 3)});
  t.rows.push_back({Cell::str(fmt::format("binding constraint at the DLCC (t = {} s reading)",
                                          std::min(d.options.window_end_s, run_end_s(r.ptp_file)))),
                    Cell::str(binding_text(d)), Cell::str("final-point error")});
  t.rows.push_back({Cell::str("closed-loop runs of the search"),
                    d.computed ? Cell::num(d.result.iterations, 0) : Cell::str("not computed"), Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("a command at an eq. (4.1) motor bound in a run of the search ({} s reading)",
                                          std::min(d.options.window_end_s, run_end_s(r.ptp_file)))),
                    Cell::str(bound_touch_text(d)), Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("a command at an eq. (4.1) motor bound in a run of the search (end of the "
                                          "motion reading)")),
                    Cell::str(bound_touch_text(d6)), Cell::str("not given")});
  ctx.table(fmt::format("6R point to point: the DLCC with delta = {} m of tool position error (the paper: about {:g} g)",
                        d.options.bound_m, kPaperPtpDlccKg * 1e3),
            t, "data/table_6r_ptp_dlcc.csv");
  if (!d.computed) {
    ctx.doc.paragraph("The DLCC search did not run to a result: " + d.error + ". No capacity is printed.");
    return;
  }
  const int parts = std::max(1, d.result.threads) + 1;
  const bool motor_limited = d.result.runs_at_bound > 0;
  ctx.doc.paragraph(fmt::format(
      "The search raises the payload in steps of {:.1f} kg, {} the bracketing step to {:.0f} g, and re-runs "
      "{:.0f} steps beyond the first failure to detect a non-monotonic response ({}). Our ISMC capacity is {} "
      "against the paper's {:g} g; \"Where we differ\" lists what the paper leaves open (first of all the 6R's "
      "inertial parameters, which it does not publish). {}",
      d.options.step_kg, parts == 2 ? std::string("bisects") : fmt::format("cuts into {} parts per round", parts),
      d.options.tolerance_kg * 1e3, static_cast<double>(d.options.extra_steps),
      d.result.non_monotonic ? "**found**: some payload above a failure passed" : "none found", dlcc_text(d),
      kPaperPtpDlccKg * 1e3,
      motor_limited
          ? fmt::format("A command reached an eq. (4.1) motor bound in {} of the {} runs of the search, so the "
                        "motors take part in what limits this capacity.",
                        d.result.runs_at_bound, d.result.tried.size())
          : fmt::format("**No command reached an eq. (4.1) motor bound in any of the {} runs of the search**: this "
                        "capacity is not motor-limited, as the paper's test (\"until the torques of motors touch the "
                        "bounds\") would have it, but set by the controller's final error against delta alone.",
                        d.result.tried.size())));
}

}  // namespace

void section_ptp(Context& ctx, const Results& r) {
  const Run& ismc = r.ptp_ismc;
  const Run& smc = r.ptp_smc;
  ctx.doc.heading(2, fmt::format("3. Section 6.2.1: the 6R arm, point to point from A to B (Figs. 11-13; the "
                                 "paper's DLCC: {:g} g)",
                                 kPaperPtpDlccKg * 1e3));
  ptp_intro(ctx.doc, r);
  path_figure(ctx, "fig11_6r_ptp_path", "Fig. 11: end-effector path, 6R point to point A -> B",
              fmt::format("Fig. 11 (paper) / ours: the tool's path from A to B under ISMC and SMC with the desired "
                          "one (the tool point of the joint reference; every {}th sample).",
                          kPathStride),
              ismc, {{&ismc, "ISMC"}, {&smc, "SMC"}}, {kIsmcColour, kSmcColour});
  joints_figure(ctx, "fig12_6r_ptp_angles", "Fig. 12: joint angles, 6R point to point, ISMC",
                "Fig. 12 (paper) / ours: the six joint angles under ISMC (solid) and their reference (dashed).", ismc,
                false);
  torque_figure(ctx, "fig13_6r_ptp_torques", "Fig. 13: actuator torques, SMC against ISMC, 6R point to point",
                "Fig. 13 (paper) / ours: commanded torque of each joint under SMC and ISMC, with the eq. (4.1) "
                "bounds of the model's motors at the ISMC run's joint speeds.",
                {{&smc, "SMC"}, {&ismc, "ISMC"}}, {kSmcColour, kIsmcColour}, ismc);
  ptp_torque_table(ctx, r);
  ptp_dlcc(ctx, r);
  if (r.ptp_at_dlcc.done) {
    joints_figure(ctx, "fig12b_6r_ptp_angles_at_dlcc",
                  fmt::format("Joint angles at the ISMC DLCC payload ({})", fmt_kg(r.ptp_at_dlcc.scenario.robot.payload.mass)),
                  fmt::format("Ours (no counterpart in the paper): joint angles under ISMC carrying the DLCC payload "
                              "{}; final tool error {:.4f} m.",
                              fmt_kg(r.ptp_at_dlcc.scenario.robot.payload.mass), r.ptp_at_dlcc.result.final_ee_error),
                  r.ptp_at_dlcc, false);
  }
  const DlccOptions& o = r.dlcc.at("ptp/ismc").options;
  dlcc_scan_figure(ctx, r, "ptp", "fig_dlcc_ptp_scan", "DLCC search, 6R point to point: final tool error against payload",
                   "final tool error (mm)", 3, o.bound_m * 1e3,
                   fmt::format("Ours: the tool error at t = {} s of every payload the DLCC searches tried, each "
                               "controller, with the bound delta = {:g} mm.",
                               std::min(o.window_end_s, run_end_s(r.ptp_file)), o.bound_m * 1e3));
}

namespace {

void tracking_intro(Document& doc, const Results& r, double start_error, double t_in) {
  const Scenario& sc = r.track_file;
  const double end = motion_end_s(sc);
  const double off_paper = deviation_from_paper_path(sc);
  const VecN<double, 6> x0 = paper::tracking_initial_q<double>();
  const bool printed_x0 = sc.initial_q.size() == 6 && (sc.initial_q - Eigen::VectorXd(x0)).norm() == 0.0;
  const double bound_mm = kTrackBound_m * 1e3;
  doc.paragraph(fmt::format(
      "Scenario `{}`: {} for {:g} s, held for {:g} s more, the joint reference by {}, {} with {} ({}), and the "
      "initial state x(0) = {} rad{} ({}), whose tool point is {:.3f} m from the path's start. Run from x(0): "
      "{}{}. Run started on the path (same scenario, the arm at the reference's first sample): {}.",
      fs::path(sc.source).filename().string(),
      off_paper <= 1e-9 ? std::string("the printed polynomials x_e(t), y_e(t), z_e(t)")
                        : fmt::format("a path of its own (up to {:.3g} m from the printed polynomials)", off_paper),
      end, run_end_s(sc) - end, sc.reference.method, controller_name(sc.controller), gains_text(sc),
      paper_gains_note(sc, PaperGains::table6), joints_text(sc.initial_q), starts_at_rest(sc) ? " at rest" : "",
      printed_x0 ? std::string("the paper's printed x(0)")
                 : fmt::format("the paper's printed x(0): {} rad", joints_text(Eigen::VectorXd(x0))),
      start_error, run_state(r.track_ismc),
      std::isfinite(t_in) ? fmt::format("; the tool first comes within {:g} mm of the path at t = {:.3f} s", bound_mm, t_in)
                          : fmt::format("; the tool never comes within {:g} mm of the path", bound_mm),
      run_state(r.track_on_path)));
}

void tracking_figures(Context& ctx, const Results& r) {
  const Run& ismc = r.track_ismc;
  const Run& on_path = r.track_on_path;
  const Run* at = r.track_at_dlcc.done ? &r.track_at_dlcc : nullptr;
  const std::string load = payload_text(r.track_file);
  const std::string unloaded = fmt::format("ISMC_on_path_{:g}_kg", r.track_file.robot.payload.mass);
  std::vector<std::pair<const Run*, std::string>> runs = {{&ismc, "ISMC_from_x(0)"}, {&on_path, "ISMC_started_on_path"}};
  path_figure(ctx, "fig14_6r_track_path", "Fig. 14: end-effector path, 6R tracking",
              "Fig. 14 (paper) / ours: the printed path and the tool under ISMC, from the printed x(0) and from a "
              "start on the path (first points marked).",
              ismc, runs, {kIsmcColour, kExtraColour});
  joints_figure(ctx, "fig15_6r_track_angles", "Fig. 15: joint angles, 6R tracking, ISMC from x(0)",
                "Fig. 15 (paper) / ours: the joint angles under ISMC from the printed x(0) (solid) and the joint "
                "reference (dashed).",
                ismc, false);
  joints_figure(ctx, "fig16_6r_track_velocities", "Fig. 16: joint speeds, 6R tracking, ISMC from x(0)",
                "Fig. 16 (paper) / ours: the joint speeds under ISMC from x(0) (solid) and the reference speeds "
                "(dashed).",
                ismc, true);
  if (at != nullptr) {
    torque_figure(ctx, "fig17_6r_track_torques",
                  fmt::format("Fig. 17: control inputs, 6R tracking, ISMC started on the path (eq. (4.1) bounds at "
                              "the {} run)",
                              fmt_kg(at->scenario.robot.payload.mass)),
                  fmt::format("Fig. 17 (paper) / ours: commanded torques under ISMC started on the path {} and "
                              "carrying its tracking DLCC payload {} (the capacity compared with the paper), with the "
                              "eq. (4.1) bounds at the joint speeds of the loaded run, from t = 0 as the criterion "
                              "judges them.",
                              load, fmt_kg(at->scenario.robot.payload.mass)),
                  {{&on_path, unloaded}, {at, "ISMC_at_DLCC"}}, {kIsmcColour, kExtraColour}, *at);
  } else {
    torque_figure(ctx, "fig17_6r_track_torques", "Fig. 17: control inputs, 6R tracking, ISMC started on the path",
                  fmt::format("Fig. 17 (paper) / ours: commanded torques under ISMC started on the path {}, with the "
                              "eq. (4.1) bounds at the run's joint speeds (no DLCC payload run: the tracking DLCC on "
                              "the path has no capacity above 0 kg or was not computed).",
                              load),
                  {{&on_path, unloaded}}, {kIsmcColour}, on_path);
  }
}

/// "from 0.412 s (the zero-payload run's entry)" or "never opens": the path window of a search from x(0).
std::string entry_text(const DlccOutcome& o) {
  if (!o.computed) return "not computed";
  if (!std::isfinite(o.result.window_start_s))
    return fmt::format("never opens (the zero-payload tool is not within the bound before the motion ends at {:g} s)",
                       o.result.motion_end_s);
  return fmt::format("from t = {:.3f} s (the zero-payload run's first sample within the bound)",
                     o.result.window_start_s);
}

void tracking_dlcc_table(Context& ctx, const Results& r) {
  const DlccOutcome& don = r.dlcc.at("track_on_path/ismc");
  const DlccOutcome& dx = r.dlcc.at("track_x0/ismc");
  const double mm = don.options.bound_m * 1e3;
  const std::string paper_binding =
      fmt::format("torque bound, motor {} ({} bound)", kPaperTrackBindingJoint, kPaperTrackBindingBound);
  Table t;
  t.header = {"quantity", "ours", "paper"};
  t.rows.push_back({Cell::str(fmt::format("DLCC, ISMC, {:g} mm, the arm started on the path: torque bounds and path "
                                          "error from t = 0 (kg) - **compared with the paper**",
                                          mm)),
                    kg_cell(don), Cell::num(kPaperTrackDlccKg, 3)});
  t.rows.push_back({Cell::str("binding constraint (started on the path)"), Cell::str(binding_text(don)),
                    Cell::str(paper_binding)});
  t.rows.push_back({Cell::str("a command at an eq. (4.1) motor bound in a run of the search (started on the path)"),
                    Cell::str(bound_touch_text(don)), Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("DLCC, ISMC, {:g} mm, from the scenario's x(0): torque bounds from t = 0, "
                                          "path error {} (kg)",
                                          dx.options.bound_m * 1e3, entry_text(dx))),
                    kg_cell(dx), Cell::num(kPaperTrackDlccKg, 3)});
  t.rows.push_back({Cell::str("binding constraint (from x(0))"), Cell::str(binding_text(dx)), Cell::str(paper_binding)});
  ctx.table(fmt::format("6R tracking: the DLCC with a {:g} mm path-error bound and the eq. (4.1) torque bounds (the "
                        "paper: {:g} g, motor {} at its {} bound)",
                        mm, kPaperTrackDlccKg * 1e3, kPaperTrackBindingJoint, kPaperTrackBindingBound),
            t, "data/table_6r_track_dlcc.csv");
}

/// Which tracking DLCC is compared with the paper's, and why; the binding motor against the paper's.
void tracking_reading(Document& doc, const Results& r, double start_error) {
  const DlccOutcome& don = r.dlcc.at("track_on_path/ismc");
  const DlccOutcome& dx = r.dlcc.at("track_x0/ismc");
  const double mm = don.options.bound_m * 1e3;
  std::string x0;
  if (dx.computed && dx.result.bracketed && dx.result.zero_payload_fails) {
    const DlccTrial& b = dx.result.binding;
    x0 = fmt::format(
        "From the scenario's x(0) the tool starts {:.3f} m from the path ({:.1f} times the bound) and the search "
        "ends at 0 kg: {}. That is what the printed x(0) gives under a criterion that judges the motors over the "
        "whole motion; it is reported as it is, not replaced by a window that opens later for heavier payloads.",
        start_error, start_error / dx.options.bound_m,
        b.constraint == DlccConstraint::torque_bound
            ? fmt::format("without payload the first command beyond an eq. (4.1) bound is joint {}'s ({} bound) at "
                          "t = {:.3f} s",
                          b.joint, b.bound, b.time_s)
            : binding_text(dx));
  } else {
    x0 = fmt::format("From the scenario's x(0) (tool {:.3f} m from the path) the capacity is {} ({}).", start_error,
                     dlcc_text(dx), binding_text(dx));
  }
  doc.paragraph(fmt::format(
      "Which result is compared with the paper's {:g} g: the arm started on the path (the reference's first sample), "
      "with every command held against its eq. (4.1) bound and the path error against {:g} mm from t = 0 to the end "
      "of the run: {} ({}). Both windows are fixed before the search and are the same for every payload tried. {} "
      "This choice was made before any number was computed and is not changed by them.",
      kPaperTrackDlccKg * 1e3, mm, dlcc_text(don), binding_text(don), x0));
  if (don.computed && don.result.bracketed) {
    const DlccTrial& b = don.result.binding;
    const bool papers = b.constraint == DlccConstraint::torque_bound && b.joint == kPaperTrackBindingJoint &&
                        b.bound == kPaperTrackBindingBound;
    doc.paragraph(fmt::format("Binding motor: the paper finds motor {} at its {} bound; our search on the path ends on "
                              "{} ({}).",
                              kPaperTrackBindingJoint, kPaperTrackBindingBound, binding_text(don),
                              papers ? std::string("the same motor and bound")
                                     : fmt::format("not the paper's motor {} at its {} bound", kPaperTrackBindingJoint,
                                                   kPaperTrackBindingBound)));
  }
}

}  // namespace

void section_tracking(Context& ctx, const Results& r) {
  ctx.doc.heading(2, fmt::format("4. Section 6.2.2: the 6R arm, trajectory tracking (Figs. 14-17; the paper's DLCC: "
                                 "{:g} g)",
                                 kPaperTrackDlccKg * 1e3));
  const std::vector<double> e = r.track_ismc.done ? tool_error(r.track_ismc) : std::vector<double>{};
  const double start_error = e.empty() ? std::nan("") : e.front();
  tracking_intro(ctx.doc, r, start_error, first_time_within(r.track_ismc, kTrackBound_m));
  tracking_figures(ctx, r);
  tracking_dlcc_table(ctx, r);
  tracking_reading(ctx.doc, r, start_error);
  const DlccOptions& o = r.dlcc.at("track_on_path/ismc").options;
  dlcc_scan_figure(ctx, r, "track_on_path", "fig_dlcc_track_scan",
                   "DLCC search, 6R tracking started on the path: largest path error against payload",
                   "max path error (mm)", 4, o.bound_m * 1e3,
                   fmt::format("Ours: the largest path error from t = 0 of every payload the DLCC searches on the "
                               "path tried, each controller, with the {:g} mm bound; a payload also fails when a "
                               "command reaches an eq. (4.1) bound at any time (see the CSVs).",
                               o.bound_m * 1e3));
}

namespace {

/// What each other law keeps of the scenario's parameters and takes from its defaults.
std::string other_laws_text(const Scenario& sc) {
  std::string s;
  for (const ControllerType c : kDlccSectionLaws) {
    if (c == sc.controller) continue;
    const std::vector<std::string> kept = kept_names(sc, c);
    s += fmt::format("{}{} keeps {} and takes its defaults for the rest ({})", s.empty() ? "" : "; ",
                     controller_name(c), kept_text(sc, c), defaults_text(c, kept));
  }
  return s;
}

}  // namespace

void section_dlcc_table(Context& ctx, const Results& r) {
  Document& doc = ctx.doc;
  const DlccOptions ptp = r.dlcc.at("ptp/ismc").options, track = r.dlcc.at("track_on_path/ismc").options;
  doc.heading(2, "5. DLCC of every controller on both 6R cases");
  std::string laws = other_laws_text(r.ptp_file);
  if (other_laws_text(r.track_file) != laws)
    laws = "point to point: " + laws + ". Tracking: " + other_laws_text(r.track_file);
  doc.paragraph(fmt::format(
      "The paper gives the DLCC of ISMC only. The same searches for the other laws run each on the same scenario, "
      "with the parameters it shares with the scenario's {} kept (`with_controller()` of `analysis/dlcc.hpp`): {}. "
      "Scan step {:.1f} kg up to {:.0f} kg, tolerance {:.0f} g.",
      controller_name(r.ptp_file.controller), laws, ptp.step_kg, ptp.max_kg, 1000.0 * ptp.tolerance_kg));
  Table t;
  t.header = {"controller", "PTP DLCC (kg)", "PTP binding", "PTP: a command at a motor bound",
              "tracking DLCC, on the path (kg)", "tracking binding", "tracking DLCC, from x(0) (kg)", "paper (kg)"};
  Table n;
  n.header = {"controller", "case", "runs", "non-monotonic", "passes above a failure (kg)"};
  const std::string paper = fmt::format("{:g} (PTP), {:g} (tracking)", kPaperPtpDlccKg * 1e3, kPaperTrackDlccKg * 1e3);
  for (const ControllerType c : kDlccSectionLaws) {
    const std::string k = to_string(c);
    const DlccOutcome& p = r.dlcc.at("ptp/" + k);
    const DlccOutcome& s = r.dlcc.at("track_on_path/" + k);
    const DlccOutcome& w = r.dlcc.at("track_x0/" + k);
    t.rows.push_back({Cell::str(controller_name(c)), kg_cell(p), Cell::str(binding_text(p)),
                      Cell::str(bound_touch_text(p)), kg_cell(s), Cell::str(binding_text(s)), kg_cell(w),
                      Cell::str(c == ControllerType::ismc ? paper : "not given")});
    for (const auto& [name, o] : {std::pair<const char*, const DlccOutcome*>{"PTP", &p}, {"tracking, on the path", &s},
                                  {"tracking, from x(0)", &w}}) {
      std::string above;
      if (o->computed)
        for (const double m : o->result.passes_above_failure_kg) {
          if (!above.empty()) above += ' ';
          above += fmt::format("{:.3f}", m);
        }
      n.rows.push_back({Cell::str(controller_name(c)), Cell::str(name),
                        o->computed ? Cell::num(o->result.iterations, 0) : Cell::str("not computed"),
                        Cell::str(o->computed ? (o->result.non_monotonic ? "yes" : "no") : "not computed"),
                        Cell::str(above.empty() ? "none" : above)});
    }
  }
  ctx.table(fmt::format("DLCC of each controller: PTP with {}, tracking with a {:g} mm path bound and the eq. (4.1) "
                        "torque bounds judged from t = 0",
                        ptp_reading(r.ptp_file, ptp), track.bound_m * 1e3),
            t, "data/table_dlcc_controllers.csv");
  ctx.table("The searches: closed-loop runs and whether a payload above a failure passed again", n,
            "data/table_dlcc_searches.csv");
  std::string files;
  for (const auto& [key, o] : r.dlcc) {
    if (key.rfind("ptp/", 0) != 0 && key.rfind("track_on_path/", 0) != 0) (void)trials_csv(ctx, key, o);
    std::string name = key;
    for (char& ch : name)
      if (ch == '/') ch = '_';
    if (!files.empty()) files += ", ";
    files += "`data/dlcc_";
    files += name;
    files += ".csv`";
  }
  doc.paragraph("Every payload each search tried (mass, pass, the metrics, the failing constraint): " + files + ".");
}

}  // namespace ismc::reproduce
