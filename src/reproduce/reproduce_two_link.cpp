// Section 6.1 of the paper: the two-link arm under SMC and ISMC (Figs. 8-10, Table 3).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

constexpr std::size_t kPathStride = 10;                     // Fig. 8 shows every 10th sample
constexpr std::pair<double, double> kZoom = {5.0, 5.1};     // the zoom of Fig. 10 (s)
/// At the scale of Fig. 8 the paths coincide when the largest tool error is below this fraction of the size of
/// the path (the diagonal of its bounding box).
constexpr double kCoincide = 0.01;

/// The arm, its payloads and the simulation of one scenario in words.
std::string plant_text(const Scenario& sc) {
  const double g = max_gravity_torque(sc);
  const std::string plane = std::isnan(g)    ? std::string()
                            : g <= 1e-9      ? " moving in a horizontal plane (no gravity torque on the path)"
                                             : fmt::format(" under gravity (up to {:.3g} N m on the path)", g);
  return fmt::format("the `{}` arm{}, the controller's model carrying {:g} kg of payload and the simulated arm "
                     "{:g} kg ({:.3g} kg that the controller does not know of), {}",
                     sc.model, plane, sc.nominal_payload().mass, sc.robot.payload.mass,
                     sc.robot.payload.mass - sc.nominal_payload().mass, sim_text(sc));
}

double extent(const std::vector<Vec3<double>>& path) {
  if (path.empty()) return 0.0;
  Vec3<double> lo = path.front(), hi = path.front();
  for (const Vec3<double>& p : path) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

/// Table 3's maximum tool error is taken over a stated span, the reference's motion [0, motion end] (the
/// path's revolution with its ramps), not up to the run's last sample: a growing error read there depends on how
/// long the run goes on holding the end point.
struct SpanErrors {
  double smc_end_s = 0.0, ismc_end_s = 0.0;  ///< end of each run's span (s)
  double smc = 0.0, ismc = 0.0;              ///< max tool error over it (m)
  std::string text() const {
    return smc_end_s == ismc_end_s ? fmt::format("t = 0 to {:g} s (the path's motion)", smc_end_s)
                                   : fmt::format("t = 0 to {:g} s (SMC) and {:g} s (ISMC) (the paths' motions)",
                                                 smc_end_s, ismc_end_s);
  }
};

SpanErrors span_errors(const Run& smc, const Run& ismc) {
  SpanErrors e;
  e.smc_end_s = motion_end_s(smc.scenario);
  e.ismc_end_s = motion_end_s(ismc.scenario);
  e.smc = max_tool_error_until(smc, e.smc_end_s);
  e.ismc = max_tool_error_until(ismc, e.ismc_end_s);
  return e;
}

void intro(Document& doc, const Run& smc, const Run& ismc) {
  const Scenario& a = smc.scenario;
  const Scenario& b = ismc.scenario;
  const std::string plant_a = plant_text(a), plant_b = plant_text(b);
  const std::string path_a = path_text(a), path_b = path_text(b);
  doc.paragraph(fmt::format(
      "Scenarios `{}` and `{}`: {}. {}: {}, {}; {}: {}, {}. The paper's arm is that of its Table 2, with the "
      "{:g} kg payload of Table 2 in the controller's model and {:g} kg more on the arm as the disturbance. The path "
      "is our choice, as the paper does not print it: {}. {} run: {}; {} run: {}.",
      fs::path(a.source).filename().string(), fs::path(b.source).filename().string(),
      plant_a == plant_b ? plant_a : fmt::format("{} (SMC); {} (ISMC)", plant_a, plant_b),
      controller_name(a.controller), gains_text(a), paper_gains_note(a, PaperGains::two_link_smc),
      controller_name(b.controller), gains_text(b), paper_gains_note(b, PaperGains::two_link_ismc),
      kPaperTwoLinkPayloadKg, kPaperTwoLinkDisturbanceKg,
      path_a == path_b ? path_a : fmt::format("{} (SMC); {} (ISMC)", path_a, path_b), controller_name(a.controller),
      run_state(smc), controller_name(b.controller), run_state(ismc)));
}

void figure8(Context& ctx, const Run& smc, const Run& ismc, const SpanErrors& se) {
  Columns c;
  const std::size_t k = kPathStride;
  c.add("t", every(ismc.col("t"), k));
  c.add("x_des", every(ismc.col("ee_x_des"), k));
  c.add("y_des", every(ismc.col("ee_y_des"), k));
  c.add("x_smc", every(smc.col("ee_x"), k));
  c.add("y_smc", every(smc.col("ee_y"), k));
  c.add("x_ismc", every(ismc.col("ee_x"), k));
  c.add("y_ismc", every(ismc.col("ee_y"), k));
  const std::string csv = "data/fig08_two_link_tracking.csv";
  ctx.csv(csv, c.csv());
  Figure f;
  f.png = "figures/fig08_two_link_tracking.png";
  f.width = 760;
  f.height = 720;
  Panel p;
  p.title = "Fig. 8: end-effector tracking, two-link arm";
  p.xlabel = "x (m)";
  p.ylabel = "y (m)";
  p.equal_axes = true;
  p.key = "center center";
  p.series.push_back(line(csv, "2:3", "desired path", kRefColour, 1.2, 2));
  p.series.push_back(line(csv, "4:5", controller_name(smc.scenario.controller), kSmcColour, 2.0));
  p.series.push_back(line(csv, "6:7", controller_name(ismc.scenario.controller), kIsmcColour, 1.4, 1));
  f.panels.push_back(p);
  const double size = extent(desired_path(ismc.scenario));
  const double worst = std::max(se.smc, se.ismc);
  ctx.figure(f,
             fmt::format("Fig. 8 (paper) / ours: the tool's path in the plane of the arm under SMC and ISMC, and the "
                         "desired path (every {}th sample). {} (the largest tool error over {}, {:.1f} mm, is {:.2g} % "
                         "of the path's {:.2f} m extent); Fig. 9 shows the errors.",
                         k, worst < kCoincide * size ? "At this scale the three coincide" : "The runs leave the path visibly",
                         se.text(), worst * 1e3, 100 * worst / size, size),
             csv);
}

void figure9(Context& ctx, const Run& smc, const Run& ismc, const SpanErrors& se) {
  Columns c;
  c.add("t", ismc.col("t"));
  c.add("error_smc_mm", tool_error(smc, 1e3));
  c.add("error_ismc_mm", tool_error(ismc, 1e3));
  const std::string csv = "data/fig09_two_link_error.csv";
  ctx.csv(csv, c.csv());
  Figure f;
  f.png = "figures/fig09_two_link_error.png";
  Panel p;
  p.title = "Fig. 9: path tracking error, two-link arm";
  p.xlabel = "t (s)";
  p.ylabel = "|p - p_d| (mm)";
  p.log_y = true;
  p.key = "bottom right";
  p.series.push_back(line(csv, "1:2", controller_name(smc.scenario.controller), kSmcColour, 1.2));
  p.series.push_back(line(csv, "1:3", controller_name(ismc.scenario.controller), kIsmcColour, 1.8));
  f.panels.push_back(p);
  ctx.figure(f,
             fmt::format("Fig. 9 (paper) / ours: distance of the tool from the desired point (log scale). Over {} "
                         "ours peak at {:.2f} mm (SMC) and {:.3f} mm (ISMC) (over the whole run, to {:g} s: {:.2f} and "
                         "{:.3f} mm); the paper's maxima: {:g} mm (SMC), {:g} mm (ISMC).",
                         se.text(), se.smc * 1e3, se.ismc * 1e3, run_end_s(ismc.scenario),
                         smc.result.max_ee_error * 1e3, ismc.result.max_ee_error * 1e3, kPaperSmcMaxErr * 1e3,
                         kPaperIsmcMaxErr * 1e3),
             csv);
}

void figure10(Context& ctx, const Run& smc, const Run& ismc) {
  Columns c;
  c.add("t", ismc.col("t"));
  c.add("corr1_smc", smc.col("corr1"));
  c.add("corr1_ismc", ismc.col("corr1"));
  c.add("corr2_smc", smc.col("corr2"));
  c.add("corr2_ismc", ismc.col("corr2"));
  const std::string csv = "data/fig10_two_link_correction.csv";
  ctx.csv(csv, c.csv());
  for (int j = 1; j <= 2; ++j) {
    Figure f;
    f.png = fmt::format("figures/fig10{}_two_link_correction_joint{}.png", j == 1 ? 'a' : 'b', j);
    f.height = 760;
    f.rows = 2;
    f.title = fmt::format("Fig. 10{}: correction input of joint {}, two-link arm", j == 1 ? 'a' : 'b', j);
    const std::string cs = fmt::format("1:{}", 2 * j), ci = fmt::format("1:{}", 2 * j + 1);
    Panel whole;
    whole.title = "whole run";
    whole.xlabel = "t (s)";
    whole.ylabel = fmt::format("u_{{corr,{}}} (N m)", j);
    whole.series.push_back(line(csv, cs, controller_name(smc.scenario.controller), kSmcColour, 0.8));
    whole.series.push_back(line(csv, ci, controller_name(ismc.scenario.controller), kIsmcColour, 2.0));
    Panel zoom = whole;
    zoom.title = fmt::format("zoom: t = {:.2f} ... {:.2f} s (each sample is {:g} ms)", kZoom.first, kZoom.second,
                             ismc.scenario.period_s * 1e3);
    zoom.xrange = kZoom;
    zoom.series[0].style = "linespoints";
    f.panels = {whole, zoom};
    ctx.figure(f,
               fmt::format("Fig. 10{} (paper) / ours: the correction (switching) torque of joint {}, M^ (-K sgn s) "
                           "for SMC and M^ (-w(s)) for ISMC; below, {:g} s of it.",
                           j == 1 ? 'a' : 'b', j, kZoom.second - kZoom.first),
               csv);
  }
}

void table3(Context& ctx, const Run& smc, const Run& ismc, const SpanErrors& se) {
  Table t;
  t.header = {"method", "max |u1| (N m)", "paper", "max |u2| (N m)", "paper",
              fmt::format("maximum error over {} (m)", se.text()), "paper"};
  t.rows.push_back({Cell::str(controller_name(smc.scenario.controller)), Cell::num(smc.result.max_abs_torque(0), 4), Cell::num(kPaperSmcMaxU1, 4),
                    Cell::num(smc.result.max_abs_torque(1), 4), Cell::num(kPaperSmcMaxU2, 4),
                    Cell::num(se.smc, 4), Cell::num(kPaperSmcMaxErr, 4)});
  t.rows.push_back({Cell::str(controller_name(ismc.scenario.controller)), Cell::num(ismc.result.max_abs_torque(0), 4), Cell::num(kPaperIsmcMaxU1, 4),
                    Cell::num(ismc.result.max_abs_torque(1), 4), Cell::num(kPaperIsmcMaxU2, 4),
                    Cell::num(se.ismc, 4), Cell::num(kPaperIsmcMaxErr, 4)});
  ctx.table(fmt::format("Table 3: maximum joint torques over the whole run and maximum tool error over {}, ours beside "
                        "the paper's",
                        se.text()),
            t,
            "data/table3_two_link.csv");
}

void table3_ratios(Context& ctx, const Run& smc, const Run& ismc, const SpanErrors& se) {
  const auto ratio = [](double a, double b) { return b != 0.0 ? a / b : std::nan(""); };
  Table t;
  t.header = {"quantity", "ours", "paper"};
  t.rows.push_back({Cell::str("max |u1|, SMC / ISMC"),
                    Cell::num(ratio(smc.result.max_abs_torque(0), ismc.result.max_abs_torque(0)), 2),
                    Cell::num(kPaperSmcMaxU1 / kPaperIsmcMaxU1, 2)});
  t.rows.push_back({Cell::str("max |u2|, SMC / ISMC"),
                    Cell::num(ratio(smc.result.max_abs_torque(1), ismc.result.max_abs_torque(1)), 2),
                    Cell::num(kPaperSmcMaxU2 / kPaperIsmcMaxU2, 2)});
  t.rows.push_back({Cell::str(fmt::format("maximum error over {}, SMC / ISMC", se.text())),
                    Cell::num(ratio(se.smc, se.ismc), 2),
                    Cell::num(kPaperSmcMaxErr / kPaperIsmcMaxErr, 2)});
  for (int j = 0; j < 2; ++j) {
    t.rows.push_back({Cell::str(fmt::format("chattering index of u{}, {} (N m/s)", j + 1, controller_name(smc.scenario.controller))),
                      Cell::num(smc.result.chattering_index(j), 2), Cell::str("not given")});
    t.rows.push_back({Cell::str(fmt::format("chattering index of u{}, {} (N m/s)", j + 1, controller_name(ismc.scenario.controller))),
                      Cell::num(ismc.result.chattering_index(j), 4), Cell::str("not given")});
  }
  t.rows.push_back({Cell::str(fmt::format("RMS tool error, {} (m)", controller_name(smc.scenario.controller))), Cell::num(smc.result.rms_ee_error, 6), Cell::str("not given")});
  t.rows.push_back({Cell::str(fmt::format("RMS tool error, {} (m)", controller_name(ismc.scenario.controller))), Cell::num(ismc.result.rms_ee_error, 6), Cell::str("not given")});
  ctx.table("Table 3, continued: SMC over ISMC, and the chattering index (total variation of the command per "
            "second)",
            t, "data/table3_ratios.csv");
}

/// Within this fraction of the paper's value an absolute number counts as the paper's.
constexpr double kClose = 0.10;

void reading(Document& doc, const Run& smc, const Run& ismc, const SpanErrors& se) {
  const ScenarioResult& a = smc.result;
  const ScenarioResult& b = ismc.result;
  const bool holds = a.max_abs_torque(0) > b.max_abs_torque(0) && a.max_abs_torque(1) > b.max_abs_torque(1) &&
                     se.smc > se.ismc;
  // Ours over the paper's for the six numbers of Table 3.
  const double ratios[6] = {a.max_abs_torque(0) / kPaperSmcMaxU1,  a.max_abs_torque(1) / kPaperSmcMaxU2,
                            se.smc / kPaperSmcMaxErr,              b.max_abs_torque(0) / kPaperIsmcMaxU1,
                            b.max_abs_torque(1) / kPaperIsmcMaxU2, se.ismc / kPaperIsmcMaxErr};
  const auto [lo, hi] = std::minmax_element(std::begin(ratios), std::end(ratios));
  const bool close = *lo >= 1.0 - kClose && *hi <= 1.0 + kClose;
  doc.paragraph(fmt::format(
      "Reading: the paper's conclusion (ISMC needs less torque and tracks more precisely than SMC) {} in our runs: "
      "SMC over ISMC is {:.1f} and {:.1f} for the peak torques of joints 1 and 2 (paper: {:.1f} and {:.1f}) and "
      "{:.1f} for the largest tool error over {} (paper: {:.1f}). The absolute values {} Table 3 (ours over the paper's "
      "from {:.3g} to {:.3g}); the path, which the paper does not print, is ours (see \"Where we differ\").",
      holds ? "holds" : "does not hold", a.max_abs_torque(0) / b.max_abs_torque(0),
      a.max_abs_torque(1) / b.max_abs_torque(1), kPaperSmcMaxU1 / kPaperIsmcMaxU1, kPaperSmcMaxU2 / kPaperIsmcMaxU2,
      se.smc / se.ismc, se.text(), kPaperSmcMaxErr / kPaperIsmcMaxErr,
      close ? fmt::format("are within {:g} % of", 100 * kClose) : std::string("differ from"), *lo, *hi));
}

}  // namespace

void section_two_link(Context& ctx, const Results& r) {
  ctx.doc.heading(2, "2. Section 6.1: the two-link arm, SMC against ISMC (Figs. 8-10, Table 3)");
  intro(ctx.doc, r.tl_smc, r.tl_ismc);
  const SpanErrors se = span_errors(r.tl_smc, r.tl_ismc);
  figure8(ctx, r.tl_smc, r.tl_ismc, se);
  figure9(ctx, r.tl_smc, r.tl_ismc, se);
  figure10(ctx, r.tl_smc, r.tl_ismc);
  table3(ctx, r.tl_smc, r.tl_ismc, se);
  table3_ratios(ctx, r.tl_smc, r.tl_ismc, se);
  reading(ctx.doc, r.tl_smc, r.tl_ismc, se);
}

}  // namespace ismc::reproduce
