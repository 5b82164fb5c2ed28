// Section 6.1 of the paper: the two-link arm under SMC and ISMC (Figs. 8-10, Table 3).
#include <cmath>

#include <fmt/format.h>

#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

std::vector<double> path_error(const Run& r, double scale) {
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

std::string run_state(const Run& r) {
  if (r.result.ok) return "completed";
  return fmt::format("stopped at t = {:.3f} s ({}{}{})", r.result.fail_time_s, r.result.status,
                     r.result.fail_quantity.empty() ? "" : ", " + r.result.fail_quantity,
                     r.result.controller_status.empty() ? "" : ", controller: " + r.result.controller_status);
}

}  // namespace

void section_two_link(Context& ctx, const Results& r) {
  Document& doc = ctx.doc;
  const Run& smc = r.tl_smc;
  const Run& ismc = r.tl_ismc;
  doc.heading(2, "2. Section 6.1: the two-link arm, SMC against ISMC (Figs. 8-10, Table 3)");
  doc.paragraph(fmt::format(
      "Scenarios `two_link_table3_smc.yaml` and `two_link_table3_ismc.yaml`: the arm of Table 2 in a horizontal "
      "plane, the paper's gains (SMC: K = 10, lambda = 2; ISMC: f_b = 250, alpha = 50, beta = 500, gamma = 10, "
      "eps = 0.5, lambda = 2), the controllers' model carrying Table 2's 0.5 kg payload and the simulated arm "
      "{:.1f} kg (the paper's 0.1 kg disturbance), {:.0f} s at a {:.0f} ms control period with RK4. The path is "
      "our choice, as the paper does not print it: a circle of radius 0.5 m about (1, 0) m, one turn in 10 s. "
      "SMC run: {}; ISMC run: {}.",
      smc.scenario.robot.payload.mass, smc.scenario.duration_s, smc.scenario.period_s * 1e3, run_state(smc),
      run_state(ismc)));

  // Fig. 8: the tool in the plane.
  {
    Columns c;
    const std::size_t k = 10;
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
    p.series.push_back(line(csv, "4:5", "SMC", kSmcColour, 2.0));
    p.series.push_back(line(csv, "6:7", "ISMC", kIsmcColour, 1.4, 1));
    f.panels.push_back(p);
    ctx.figure(f,
               "Fig. 8 (paper) / ours: the tool's path in the plane of the arm under SMC and ISMC, and the desired "
               "circle (every 10th sample). At this scale the three coincide; Fig. 9 shows the errors.",
               csv);
  }
  // Fig. 9: path error.
  {
    Columns c;
    c.add("t", ismc.col("t"));
    c.add("error_smc_mm", path_error(smc, 1e3));
    c.add("error_ismc_mm", path_error(ismc, 1e3));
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
    p.series.push_back(line(csv, "1:2", "SMC", kSmcColour, 1.2));
    p.series.push_back(line(csv, "1:3", "ISMC", kIsmcColour, 1.8));
    f.panels.push_back(p);
    ctx.figure(f,
               "Fig. 9 (paper) / ours: distance of the tool from the desired point (log scale). The paper's maxima: "
               "5.4 mm (SMC), 2.3 mm (ISMC).",
               csv);
  }
  // Fig. 10: correction inputs of joints 1 and 2.
  {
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
      whole.series.push_back(line(csv, cs, "SMC", kSmcColour, 0.8));
      whole.series.push_back(line(csv, ci, "ISMC", kIsmcColour, 2.0));
      Panel zoom = whole;
      zoom.title = "zoom: t = 5.00 ... 5.10 s (each sample is 1 ms)";
      zoom.xrange = std::make_pair(5.0, 5.1);
      zoom.series[0].style = "linespoints";
      f.panels = {whole, zoom};
      ctx.figure(f,
                 fmt::format("Fig. 10{} (paper) / ours: the correction (switching) torque of joint {}, M^ (-K sgn s) "
                             "for SMC and M^ (-w(s)) for ISMC; below, 0.1 s of it.",
                             j == 1 ? 'a' : 'b', j),
                 csv);
    }
  }
  // Table 3.
  {
    Table t;
    t.header = {"method", "max |u1| (N m)", "paper", "max |u2| (N m)", "paper", "maximum error (m)", "paper"};
    t.rows.push_back({Cell::str("SMC"), Cell::num(smc.result.max_abs_torque(0), 4), Cell::num(kPaperSmcMaxU1, 4),
                      Cell::num(smc.result.max_abs_torque(1), 4), Cell::num(kPaperSmcMaxU2, 4),
                      Cell::num(smc.result.max_ee_error, 4), Cell::num(kPaperSmcMaxErr, 4)});
    t.rows.push_back({Cell::str("ISMC"), Cell::num(ismc.result.max_abs_torque(0), 4), Cell::num(kPaperIsmcMaxU1, 4),
                      Cell::num(ismc.result.max_abs_torque(1), 4), Cell::num(kPaperIsmcMaxU2, 4),
                      Cell::num(ismc.result.max_ee_error, 4), Cell::num(kPaperIsmcMaxErr, 4)});
    ctx.table("Table 3: maximum joint torques and maximum tool error, ours beside the paper's", t,
              "data/table3_two_link.csv");
  }
  // Ratios and chattering.
  {
    const auto ratio = [](double a, double b) { return b != 0.0 ? a / b : std::nan(""); };
    Table t;
    t.header = {"quantity", "ours", "paper"};
    t.rows.push_back({Cell::str("max |u1|, SMC / ISMC"),
                      Cell::num(ratio(smc.result.max_abs_torque(0), ismc.result.max_abs_torque(0)), 2),
                      Cell::num(kPaperSmcMaxU1 / kPaperIsmcMaxU1, 2)});
    t.rows.push_back({Cell::str("max |u2|, SMC / ISMC"),
                      Cell::num(ratio(smc.result.max_abs_torque(1), ismc.result.max_abs_torque(1)), 2),
                      Cell::num(kPaperSmcMaxU2 / kPaperIsmcMaxU2, 2)});
    t.rows.push_back({Cell::str("maximum error, SMC / ISMC"),
                      Cell::num(ratio(smc.result.max_ee_error, ismc.result.max_ee_error), 2),
                      Cell::num(kPaperSmcMaxErr / kPaperIsmcMaxErr, 2)});
    for (int j = 0; j < 2; ++j) {
      t.rows.push_back({Cell::str(fmt::format("chattering index of u{}, SMC (N m/s)", j + 1)),
                        Cell::num(smc.result.chattering_index(j), 2), Cell::str("not given")});
      t.rows.push_back({Cell::str(fmt::format("chattering index of u{}, ISMC (N m/s)", j + 1)),
                        Cell::num(ismc.result.chattering_index(j), 4), Cell::str("not given")});
    }
    t.rows.push_back({Cell::str("RMS tool error, SMC (m)"), Cell::num(smc.result.rms_ee_error, 6), Cell::str("not given")});
    t.rows.push_back({Cell::str("RMS tool error, ISMC (m)"), Cell::num(ismc.result.rms_ee_error, 6), Cell::str("not given")});
    ctx.table("Table 3, continued: SMC over ISMC, and the chattering index (total variation of the command per "
              "second)",
              t, "data/table3_ratios.csv");
  }
  const bool holds = smc.result.max_abs_torque(0) > ismc.result.max_abs_torque(0) &&
                     smc.result.max_abs_torque(1) > ismc.result.max_abs_torque(1) &&
                     smc.result.max_ee_error > ismc.result.max_ee_error;
  doc.paragraph(fmt::format(
      "Reading: the paper's conclusion (ISMC needs less torque and tracks more precisely than SMC) {} in our runs: "
      "SMC over ISMC is {:.1f} and {:.1f} for the peak torques of joints 1 and 2 (paper: {:.1f} and {:.1f}) and "
      "{:.1f} for the largest tool error (paper: {:.1f}). The absolute values differ from Table 3; the path, which "
      "the paper does not print, is ours (see \"Where we differ\").",
      holds ? "holds" : "does not hold",
      smc.result.max_abs_torque(0) / ismc.result.max_abs_torque(0),
      smc.result.max_abs_torque(1) / ismc.result.max_abs_torque(1), kPaperSmcMaxU1 / kPaperIsmcMaxU1,
      kPaperSmcMaxU2 / kPaperIsmcMaxU2, smc.result.max_ee_error / ismc.result.max_ee_error,
      kPaperSmcMaxErr / kPaperIsmcMaxErr));
}

}  // namespace ismc::reproduce
