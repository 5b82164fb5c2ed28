// "Where we differ and why": what the paper leaves open, and how much each choice moves the numbers,
// measured in this run.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/trajectory/paper_6r.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

VecN<double, 6> row_q(const Run& r, const char* prefix, std::size_t row) {
  VecN<double, 6> q;
  for (int j = 0; j < 6; ++j) {
    const std::vector<double>& c = r.col(fmt::format("{}{}", prefix, j + 1));
    q(j) = c[std::min(row, c.size() - 1)];
  }
  return q;
}

}  // namespace

void section_differences(Context& ctx, const Results& r) {
  Document& doc = ctx.doc;
  doc.heading(2, "6. Where we differ and why");
  doc.paragraph(
      "Each item names what the paper leaves open or states differently, what this project does instead, and the "
      "size of the effect as measured in this run. The numbers are collected in the table at the end of the "
      "section.");

  const Model<double, 6> arm(r.ptp_file.robot.params<6>());
  Payload<double> one_kg = r.ptp_file.robot.payload;
  one_kg.mass = 1.0;
  const Model<double, 6> arm_1kg = arm.with_payload(one_kg);
  Data<double, 6> data_1kg(arm_1kg);
  Payload<double> none = one_kg;
  none.mass = 0.0;
  const Model<double, 6> arm_0kg = arm.with_payload(none);
  Data<double, 6> data_0kg(arm_0kg);

  Table q;
  q.header = {"item", "quantity", "value", "unit"};
  const auto add = [&](const std::string& item, const std::string& what, double v, int dec, const std::string& unit) {
    q.rows.push_back({Cell::str(item), Cell::str(what), Cell::num(v, dec), Cell::str(unit)});
  };

  // 1. The 6R's inertial parameters.
  double link_mass = 0.0;
  for (const auto& l : r.ptp_file.robot.links) link_mass += l.mass;
  const std::size_t last = r.ptp_ismc.done ? r.ptp_ismc.trace.rows() - 1 : 0;
  const VecN<double, 6> qa = row_q(r.ptp_ismc, "qdes", 0), qb = row_q(r.ptp_ismc, "qdes", last);
  const VecN<double, 6> ga = gravity(arm_0kg, data_0kg, qa);
  const VecN<double, 6> ga1 = gravity(arm_1kg, data_1kg, qa);
  const VecN<double, 6> gb = gravity(arm_0kg, data_0kg, qb);
  const VecN<double, 6> gb1 = gravity(arm_1kg, data_1kg, qb);
  std::vector<std::string> gravity_lines;
  for (const int j : {1, 2}) {
    const double us = r.ptp_file.robot.links[static_cast<std::size_t>(j)].stall_torque;
    const double per_kg_a = std::abs(ga1(j) - ga(j)), per_kg_b = std::abs(gb1(j) - gb(j));
    add("6R inertia", fmt::format("gravity torque of the arm at joint {}, at A", j + 1), std::abs(ga(j)), 2, "N m");
    add("6R inertia", fmt::format("gravity torque of the arm at joint {}, at B", j + 1), std::abs(gb(j)), 2, "N m");
    add("6R inertia", fmt::format("gravity torque per kg of payload at joint {}, at B", j + 1), per_kg_b, 2, "N m/kg");
    gravity_lines.push_back(fmt::format(
        "joint {} (u_s = {} N m): the arm's own gravity torque is {:.1f} N m at A and {:.1f} N m at B; one kg of "
        "payload adds {:.1f} N m at A and {:.1f} N m at B, so a 10 % error in our links' gravity torque at B "
        "weighs as much as {:.2f} kg of payload",
        j + 1, us, std::abs(ga(j)), std::abs(gb(j)), per_kg_a, per_kg_b,
        per_kg_b > 0 ? 0.1 * std::abs(gb(j)) / per_kg_b : std::nan("")));
  }
  add("6R inertia", "mass of the six links (our assumption)", link_mass, 3, "kg");
  {
    std::string g;
    for (const std::string& s : gravity_lines) g += "; " + s;
    doc.paragraph(fmt::format(
        "**The 6R's masses, centres of mass and inertias are not published** (the paper gives the DH parameters of "
        "Table 1 and the motors of Table 4 only). Our `iust6r` model derives them from an aluminium structure and a "
        "gearmotor mass rule (docs/models.md): {:.2f} kg of moving links. The DLCC is the payload that the motors "
        "can carry on top of the arm itself, so it moves with every one of these assumptions{}. Our DLCC numbers "
        "are therefore those of our model of the arm, not a measurement of the paper's.",
        link_mass, g));
  }

  // 1b. The armature.
  {
    const DlccOutcome& with = r.dlcc.at("ptp/ismc");
    const DlccOutcome& without = r.dlcc.at("ptp_no_armature/ismc");
    std::string values;
    for (std::size_t i = 0; i < r.ptp_file.robot.links.size(); ++i)
      values += fmt::format("{}{:.3f}", i == 0 ? "" : ", ", r.ptp_file.robot.links[i].armature);
    for (std::size_t i = 0; i < r.ptp_file.robot.links.size(); ++i)
      add("6R armature", fmt::format("reflected rotor inertia of joint {}", i + 1), r.ptp_file.robot.links[i].armature,
          3, "kg m^2");
    if (without.computed && without.result.bracketed)
      add("6R armature", "PTP DLCC (ISMC) without armature", without.result.dlcc_kg, 3, "kg");
    doc.paragraph(fmt::format(
        "**The gearmotors' reflected rotor inertia (armature) is not published either.** Ours follows from a "
        "motor mechanical time constant of 10 ms, armature = 0.01 s u_s / w_nl: {} kg m^2 for joints 1-6 "
        "(docs/models.md). It is needed: without it the wrist's inertia (4e-5 kg m^2) against the back-EMF "
        "damping u_s / w_nl of eq. (4.1) makes the torque clip, held over a 1 ms sample, unstable, and the tracking "
        "run from x(0) diverges within 25 ms. It also matters for the DLCC, because the ISMC's correction torque is "
        "M^ w(s): the larger M^, the smaller the error that balances the payload's unmodelled gravity. The PTP DLCC "
        "of ISMC is {} with the armature and {} without it (plant and controller model alike).",
        values, dlcc_text(with), dlcc_text(without)));
  }

  // 2. The two-link path.
  {
    const auto& smc = r.tl_smc.result;
    const auto& ismc = r.tl_ismc.result;
    add("two-link path", "max |u1| SMC, ours / paper", smc.max_abs_torque(0) / kPaperSmcMaxU1, 3, "1");
    add("two-link path", "max |u1| ISMC, ours / paper", ismc.max_abs_torque(0) / kPaperIsmcMaxU1, 3, "1");
    add("two-link path", "maximum error SMC, ours / paper", smc.max_ee_error / kPaperSmcMaxErr, 3, "1");
    add("two-link path", "maximum error ISMC, ours / paper", ismc.max_ee_error / kPaperIsmcMaxErr, 3, "1");
    doc.paragraph(fmt::format(
        "**The two-link path is not printed** (Fig. 8 only shows it), nor the start, the duration or the sample "
        "period. Ours is a circle of radius 0.5 m about (1, 0) m, one turn in 10 s with 1 s speed ramps, starting "
        "on the path at rest. Its torques are not the paper's: our peak |u1| is {:.2f} of the paper's for SMC and "
        "{:.2f} for ISMC, our largest error {:.2f} and {:.3f} of the paper's. What does carry over is the "
        "comparison: SMC over ISMC is {:.1f} (ours) against {:.1f} (paper) for |u1| and {:.1f} against {:.1f} for "
        "|u2|.",
        smc.max_abs_torque(0) / kPaperSmcMaxU1, ismc.max_abs_torque(0) / kPaperIsmcMaxU1,
        smc.max_ee_error / kPaperSmcMaxErr, ismc.max_ee_error / kPaperIsmcMaxErr,
        smc.max_abs_torque(0) / ismc.max_abs_torque(0), kPaperSmcMaxU1 / kPaperIsmcMaxU1,
        smc.max_abs_torque(1) / ismc.max_abs_torque(1), kPaperSmcMaxU2 / kPaperIsmcMaxU2));
  }

  // 3. The "circular" path is a straight segment.
  {
    const PolynomialPath<double> path = paper::tracking_path<double>();
    const Vec3<double> p0 = path.evaluate(0.0).p, p1 = path.evaluate(3.0).p;
    const Vec3<double> u = (p1 - p0).normalized();
    double dev = 0.0, length = 0.0;
    Vec3<double> prev = p0;
    for (int i = 0; i <= 3000; ++i) {
      const Vec3<double> p = path.evaluate(3.0 * i / 3000.0).p;
      const Vec3<double> d = p - p0;
      dev = std::max(dev, (d - d.dot(u) * u).norm());
      length += (p - prev).norm();
      prev = p;
    }
    const double a_end = path.end_acceleration().norm();
    add("straight path", "largest distance of the printed path from the chord", dev, 3, "m");
    add("straight path", "length of the printed path", length, 4, "m");
    add("straight path", "distance start to end", (p1 - p0).norm(), 4, "m");
    add("straight path", "|acceleration| of the printed path at t = 3 s", a_end, 4, "m/s^2");
    doc.paragraph(fmt::format(
        "**The tracking path is a straight segment, not a circle.** The text calls it circular, but the three "
        "printed polynomials are one quintic time law s(t) times the direction (-1, 2, 1): every point lies on the "
        "segment from ({:.1f}, {:.1f}, {:.1f}) m to ({:.1f}, {:.1f}, {:.1f}) m (largest distance from the chord over "
        "3001 samples: {:.1e} m; path length {:.4f} m = chord {:.4f} m). The speed returns to zero at t = 3 s, the "
        "acceleration does not ({:.4f} m/s^2), so holding the end point makes the reference acceleration jump there. "
        "We track the polynomials as printed.",
        p0.x(), p0.y(), p0.z(), p1.x(), p1.y(), p1.z(), dev, length, (p1 - p0).norm(), a_end));
  }

  // 4. The initial state off the path.
  {
    const VecN<double, 6> x0 = paper::tracking_initial_q<double>();
    const Vec3<double> fk = forward_kinematics(arm_0kg, data_0kg, x0).p;
    const Vec3<double> start = paper::tracking_path<double>().evaluate(0.0).p;
    const double off = (fk - start).norm();
    add("initial state", "distance of FK(x(0)) from the path's start", off, 4, "m");
    const DlccOutcome& dw = r.dlcc.at("track_whole/ismc");
    const DlccOutcome& dp = r.dlcc.at("track_path_start/ismc");
    const DlccOutcome& don = r.dlcc.at("track_on_path_whole/ismc");
    double t_in = std::nan("");
    if (r.track_ismc.done) {
      const auto& t = r.track_ismc.col("t");
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double e = std::sqrt(std::pow(r.track_ismc.col("ee_x")[i] - r.track_ismc.col("ee_x_des")[i], 2) +
                                   std::pow(r.track_ismc.col("ee_y")[i] - r.track_ismc.col("ee_y_des")[i], 2) +
                                   std::pow(r.track_ismc.col("ee_z")[i] - r.track_ismc.col("ee_z_des")[i], 2));
        if (e <= kTrackBound_m) {
          t_in = t[i];
          break;
        }
      }
    }
    if (std::isfinite(t_in)) add("initial state", "time until the tool is within 10 mm of the path (ISMC, 0 kg)", t_in, 3, "s");
    const auto kg_or_text = [](const DlccOutcome& o, const char* item, const char* what, auto& add_fn) {
      if (o.computed && o.result.bracketed && !o.result.zero_payload_fails) add_fn(item, what, o.result.dlcc_kg, 3, "kg");
    };
    kg_or_text(dw, "initial state", "tracking DLCC, whole run from x(0)", add);
    kg_or_text(dp, "initial state", "tracking DLCC, window from the path start", add);
    kg_or_text(don, "initial state", "tracking DLCC, whole run, started on the path", add);
    std::string run_text;
    if (!r.track_ismc.done) {
      run_text = "was not run";
    } else if (r.track_ismc.result.ok) {
      run_text = std::isfinite(t_in) ? fmt::format("first comes within 10 mm of the path at t = {:.3f} s", t_in)
                                     : std::string("never comes within 10 mm of the path");
    } else {
      run_text = fmt::format("stops at t = {:.3f} s ({}) before the tool comes within 10 mm of the path",
                             r.track_ismc.result.fail_time_s, r.track_ismc.result.status);
    }
    doc.paragraph(fmt::format(
        "**The printed initial state is off the path.** FK of x(0) = (-0.1, -0.44, 0.2, 0.65, -1.1, 0) rad is "
        "({:.3f}, {:.3f}, {:.3f}) m, {:.3f} m from the path's start ({:.1f}, {:.1f}, {:.1f}) m: {:.1f} times the "
        "10 mm bound. The ISMC run from x(0) {}. The whole-run DLCC is {} ({}); with the window opened at the path "
        "start it is {}; started on the path, {}.",
        fk.x(), fk.y(), fk.z(), off, start.x(), start.y(), start.z(), off / kTrackBound_m, run_text, dlcc_text(dw),
        binding_text(dw), dlcc_text(dp), dlcc_text(don)));

    // Why a run from x(0) can stop: the eq. (4.1) bound held over a sample period.
    if (r.track_ismc.done && !r.track_ismc.result.ok) {
      const VecN<double, 6> m = [&] {
        VecN<double, 6> d;
        const auto M = mass_matrix(arm_0kg, data_0kg, x0);
        for (int j = 0; j < 6; ++j) d(j) = M(j, j);
        return d;
      }();
      const double T = r.track_file.period_s;
      Table st;
      st.header = {"joint", "M_jj at x(0) (kg m^2)", "u_s / w_nl (N m s/rad)", "T (u_s / w_nl) / M_jj"};
      std::string unstable;
      for (int j = 0; j < 6; ++j) {
        const auto& l = r.track_file.robot.links[static_cast<std::size_t>(j)];
        const double b = l.stall_torque / l.no_load_speed;
        const double k = T * b / m(j);
        st.rows.push_back({Cell::num(j + 1, 0), Cell::num(m(j), 5), Cell::num(b, 2), Cell::num(k, 3)});
        if (k > 2.0) {
          if (!unstable.empty()) unstable += ", ";
          unstable += std::to_string(j + 1);
        }
      }
      // Which joints the drive clipped in the stopped run, and how the run started on the path fared.
      std::string clipped;
      for (int j = 0; j < 6; ++j) {
        const auto& uc = r.track_ismc.col(fmt::format("ucmd{}", j + 1));
        const auto& ua = r.track_ismc.col(fmt::format("u{}", j + 1));
        int n = 0;
        for (std::size_t i = 0; i < uc.size(); ++i) n += uc[i] != ua[i] ? 1 : 0;
        if (n > 0) {
          if (!clipped.empty()) clipped += ", ";
          clipped += fmt::format("joint {} in {} of {}", j + 1, n, uc.size());
        }
      }
      const auto& op = r.track_on_path.result;
      double op_sat = 0.0;
      for (int j = 0; j < op.saturated_fraction.size(); ++j) op_sat = std::max(op_sat, op.saturated_fraction(j));
      const std::string on_path =
          !r.track_on_path.done ? std::string("was not run")
          : op.ok ? fmt::format("completes, with no joint at a bound in more than {:.1f} % of its samples", 100 * op_sat)
                  : fmt::format("stops too, at t = {:.3f} s ({})", op.fail_time_s, op.status);
      doc.paragraph(fmt::format(
          "**Why the run from x(0) stops.** The ISMC command of Table 6 (f_b = 100 to 150 rad/s^2) far from the "
          "path asks for more than the motors give, so the simulated drive applies the eq. (4.1) bound. The bound "
          "depends on the joint speed, u_max,i = u_s,i - (u_s,i / w_nl,i) qd_i, and the simulator evaluates it at "
          "the sample and holds it over the period T = {:.0f} ms: while a joint sits at its bound, the term "
          "-(u_s / w_nl) qd acts as a damping b = u_s / w_nl applied with a one-period hold, which overshoots and "
          "grows when T b / M_jj > 2 (M_jj: the joint's inertia). At x(0) that holds for joint(s) {} (table below). "
          "In the run the drive clipped the command of {} samples before it stopped. This is a property of our "
          "sampled drive model, not of the paper's arm or law. The run started on the path {}.",
          T * 1e3, unstable.empty() ? std::string("none") : unstable, clipped.empty() ? std::string("no joint in any of the") : clipped,
          on_path));
      ctx.table("Sampled eq. (4.1) damping at x(0): above 2, a joint held at its bound oscillates with growing "
                "amplitude",
                st, "data/table_drive_sampling.csv");
    }
  }

  // 5. The reading of delta.
  {
    const DlccOutcome& d7 = r.dlcc.at("ptp/ismc");
    const DlccOutcome& d6 = r.dlcc.at("ptp_end_of_motion/ismc");
    if (d7.computed && d7.result.bracketed) add("delta", "PTP DLCC, error at t = 7 s", d7.result.dlcc_kg, 3, "kg");
    if (d6.computed && d6.result.bracketed) add("delta", "PTP DLCC, error at t = 6 s", d6.result.dlcc_kg, 3, "kg");
    doc.paragraph(fmt::format(
        "**The reading of delta.** The paper gives \"the allowable bound delta = 0.02\" for \"the error of the end "
        "point in a finite time\", without a unit or the time. We read it as 0.02 m of tool position error "
        "|p(q) - p_B| at the last sample of the run, t = 7 s, one second after the motion ends (the arm must settle "
        "within the bound). Read at the end of the motion, t = 6 s, the DLCC is {} instead of {}. Other readings "
        "(0.02 rad of joint error, or 2 % of the distance A-B = {:.3f} m) would give other capacities; we did not "
        "compute them.",
        dlcc_text(d6), dlcc_text(d7), 0.02 * (paper::ptp_point_b<double>() - paper::ptp_point_a<double>()).norm()));
  }

  // 6. What else is ours.
  doc.paragraph(fmt::format(
      "**Also ours, not the paper's:** the sample period ({:.0f} ms, the torque held between samples) and RK4 with a "
      "{:.0f} ms step; ideal sensors (no 12-bit quantisation, no filter, true joint speeds), no friction (none is "
      "published); the plant carries the payload and the controllers' model does not (the payload is the "
      "uncertainty, as in the paper); the 6R SMC gains of Fig. 13 (not given in the paper); the DLCC search "
      "(scan, bisection, the non-monotonic check) and its window.",
      r.ptp_file.period_s * 1e3, r.ptp_file.substep_s * 1e3));
  ctx.table("The numbers behind the differences (this run)", q, "data/table_differences.csv");
}

}  // namespace ismc::reproduce
