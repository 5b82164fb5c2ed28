// "Where we differ and why": what the paper leaves open, and how much each choice moves the numbers,
// measured in this run. One function per item; the numbers go into one table at the end.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ismc/dynamics/bias.hpp"
#include "ismc/dynamics/mass_matrix.hpp"
#include "ismc/kinematics/forward_kinematics.hpp"
#include "ismc/run/parallel.hpp"
#include "ismc/trajectory/paper_6r.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

/// A joint held at its eq. (4.1) bound over a sample oscillates with growing amplitude above this T b / M_jj.
constexpr double kSampledDampingLimit = 2.0;
/// The error in our links' gravity torque that the inertia item weighs in kg of payload.
constexpr double kInertiaError = 0.1;
/// Samples of the printed tracking path checked for straightness.
constexpr int kPathSamples = 3000;

VecN<double, 6> row_q(const Run& r, const char* prefix, std::size_t row) {
  VecN<double, 6> q;
  for (int j = 0; j < 6; ++j) {
    const std::vector<double>& c = r.col(fmt::format("{}{}", prefix, j + 1));
    q(j) = c[std::min(row, c.size() - 1)];
  }
  return q;
}

/// The 6R arm of the point-to-point example with no payload and with 1 kg, and the table of the section.
struct Differences {
  Model<double, 6> arm;
  Model<double, 6> arm_0kg, arm_1kg;
  Data<double, 6> data_0kg, data_1kg;
  Table q;

  explicit Differences(const Scenario& sc)
      : arm(sc.robot.params<6>()),
        arm_0kg(arm.with_payload(payload(sc, 0.0))),
        arm_1kg(arm.with_payload(payload(sc, 1.0))),
        data_0kg(arm_0kg),
        data_1kg(arm_1kg) {
    q.header = {"item", "quantity", "value", "unit"};
  }
  static Payload<double> payload(const Scenario& sc, double kg) {
    Payload<double> p = sc.robot.payload;
    p.mass = kg;
    return p;
  }
  void add(const std::string& item, const std::string& what, double v, int dec, const std::string& unit) {
    q.rows.push_back({Cell::str(item), Cell::str(what), Cell::num(v, dec), Cell::str(unit)});
  }
  /// Diagonal of M(q) without payload.
  VecN<double, 6> inertia_diagonal(const VecN<double, 6>& at) {
    const auto M = mass_matrix(arm_0kg, data_0kg, at);
    VecN<double, 6> d;
    for (int j = 0; j < 6; ++j) d(j) = M(j, j);
    return d;
  }
};

/// T u_s / (w_nl M_jj) per joint: the sampled damping of a joint held at its eq. (4.1) bound.
VecN<double, 6> sampled_damping(const Scenario& sc, const VecN<double, 6>& m) {
  VecN<double, 6> k;
  for (int j = 0; j < 6; ++j) {
    const auto& l = sc.robot.links[static_cast<std::size_t>(j)];
    k(j) = sc.period_s * (l.stall_torque / l.no_load_speed) / m(j);
  }
  return k;
}

std::string joints_above(const VecN<double, 6>& k, double limit) {
  std::string s;
  for (int j = 0; j < 6; ++j)
    if (k(j) > limit) s += (s.empty() ? "" : ", ") + std::to_string(j + 1);
  return s.empty() ? std::string("none") : s;
}

void inertia_item(Document& doc, Differences& d, const Results& r) {
  double link_mass = 0.0;
  for (const auto& l : r.ptp_file.robot.links) link_mass += l.mass;
  const std::size_t last = r.ptp_ismc.done ? r.ptp_ismc.trace.rows() - 1 : 0;
  const VecN<double, 6> qa = row_q(r.ptp_ismc, "qdes", 0), qb = row_q(r.ptp_ismc, "qdes", last);
  const VecN<double, 6> ga = gravity(d.arm_0kg, d.data_0kg, qa);
  const VecN<double, 6> ga1 = gravity(d.arm_1kg, d.data_1kg, qa);
  const VecN<double, 6> gb = gravity(d.arm_0kg, d.data_0kg, qb);
  const VecN<double, 6> gb1 = gravity(d.arm_1kg, d.data_1kg, qb);
  std::string g;
  for (const int j : {1, 2}) {
    const double us = r.ptp_file.robot.links[static_cast<std::size_t>(j)].stall_torque;
    const double per_kg_a = std::abs(ga1(j) - ga(j)), per_kg_b = std::abs(gb1(j) - gb(j));
    d.add("6R inertia", fmt::format("gravity torque of the arm at joint {}, at A", j + 1), std::abs(ga(j)), 2, "N m");
    d.add("6R inertia", fmt::format("gravity torque of the arm at joint {}, at B", j + 1), std::abs(gb(j)), 2, "N m");
    d.add("6R inertia", fmt::format("gravity torque per kg of payload at joint {}, at B", j + 1), per_kg_b, 2, "N m/kg");
    g += fmt::format(
        "; joint {} (u_s = {} N m): the arm's own gravity torque is {:.1f} N m at A and {:.1f} N m at B; one kg of "
        "payload adds {:.1f} N m at A and {:.1f} N m at B, so a {:g} % error in our links' gravity torque at B "
        "weighs as much as {:.2f} kg of payload",
        j + 1, us, std::abs(ga(j)), std::abs(gb(j)), per_kg_a, per_kg_b, 100 * kInertiaError,
        per_kg_b > 0 ? kInertiaError * std::abs(gb(j)) / per_kg_b : std::nan(""));
  }
  d.add("6R inertia", "mass of the six links (our assumption)", link_mass, 3, "kg");
  doc.paragraph(fmt::format(
      "**The 6R's masses, centres of mass and inertias are not published** (the paper gives the DH parameters of "
      "Table 1 and the motors of Table 4 only). Our `{}` model {}: {:.2f} kg of moving links. The DLCC is the payload that the motors "
      "can carry on top of the arm itself, so it moves with every one of these assumptions{}. Our DLCC numbers "
      "are therefore those of our model of the arm, not a measurement of the paper's.",
      r.ptp_file.model,
      r.ptp_file.model == "iust6r" ? "derives them from an aluminium structure and a gearmotor mass rule (docs/models.md)"
                                   : "gives its own",
      link_mass, g));
}

/// The armature: where ours comes from, why it is needed (the run without it), what it does to the DLCC.
void armature_item(Document& doc, Differences& d, const Results& r) {
  const DlccOutcome& with = r.dlcc.at("ptp/ismc");
  const DlccOutcome& without = r.dlcc.at("ptp_no_armature/ismc");
  const auto& links = r.ptp_file.robot.links;
  std::string values;
  std::vector<double> tau_ms;
  for (std::size_t i = 0; i < links.size(); ++i) {
    values += fmt::format("{}{:.3f}", i == 0 ? "" : ", ", links[i].armature);
    tau_ms.push_back(std::round(1e6 * links[i].armature * links[i].no_load_speed / links[i].stall_torque) / 1e3);
  }
  for (std::size_t i = 0; i < links.size(); ++i)
    d.add("6R armature", fmt::format("reflected rotor inertia of joint {}", i + 1), links[i].armature, 3, "kg m^2");
  if (without.computed && without.result.bracketed)
    d.add("6R armature", "PTP DLCC (ISMC) without armature", without.result.dlcc_kg, 3, "kg");

  // Without armature: the sampled damping of the joints at the tracking example's x(0), and that run.
  Scenario bare = r.track_file;
  for (LinkParams<double>& l : bare.robot.links) l.armature = 0.0;
  const Model<double, 6> arm(bare.robot.params<6>());
  Data<double, 6> data(arm);
  const auto M = mass_matrix(arm, data, VecN<double, 6>(bare.initial_q));
  VecN<double, 6> m;
  for (int j = 0; j < 6; ++j) m(j) = M(j, j);
  const VecN<double, 6> k = sampled_damping(bare, m);
  Eigen::Index worst = 0;
  k.maxCoeff(&worst);
  const ScenarioResult& run = r.track_no_armature.result;
  const std::string run_text =
      !r.track_no_armature.done ? std::string("was not run")
      : run.ok                  ? std::string("completes")
                                : fmt::format("stops at t = {:.3f} s ({}{})", run.fail_time_s, run.status,
                                              run.controller_status.empty() ? "" : ": " + run.controller_status);
  doc.paragraph(fmt::format(
      "**The gearmotors' reflected rotor inertia (armature) is not published either.** Ours, {} kg m^2 for joints "
      "1-6 (docs/models.md), corresponds to a motor mechanical time constant armature w_nl / u_s of {} ms. Without "
      "it, "
      "at x(0) of the tracking example, joint {}'s own inertia M_jj = {:.2g} kg m^2 against the back-EMF damping "
      "b = u_s / w_nl of eq. (4.1) gives T b / M_jj = {:.3g} at the T = {:g} ms sample (joints above {:g}: {}), "
      "where a torque clip held over a sample is unstable; the tracking run from x(0) without armature (plant and "
      "controller model alike) {}. It also matters for the DLCC, because the ISMC's correction torque is M^ w(s): "
      "the larger M^, the smaller the error that balances the payload's unmodelled gravity. The PTP DLCC of ISMC is "
      "{} with the armature and {} without it (plant and controller model alike).",
      values, values_text(tau_ms), worst + 1, m(worst), k(worst), bare.period_s * 1e3, kSampledDampingLimit,
      joints_above(k, kSampledDampingLimit), run_text, dlcc_text(with), dlcc_text(without)));
}

void two_link_path_item(Document& doc, Differences& d, const Results& r) {
  const auto& smc = r.tl_smc.result;
  const auto& ismc = r.tl_ismc.result;
  d.add("two-link path", "max |u1| SMC, ours / paper", smc.max_abs_torque(0) / kPaperSmcMaxU1, 3, "1");
  d.add("two-link path", "max |u1| ISMC, ours / paper", ismc.max_abs_torque(0) / kPaperIsmcMaxU1, 3, "1");
  // Table 3's span: the reference's motion (section 2).
  const double smc_err = max_tool_error_until(r.tl_smc, motion_end_s(r.tl_smc.scenario));
  const double ismc_err = max_tool_error_until(r.tl_ismc, motion_end_s(r.tl_ismc.scenario));
  d.add("two-link path", "maximum error SMC (over the path's motion), ours / paper", smc_err / kPaperSmcMaxErr, 3, "1");
  d.add("two-link path", "maximum error ISMC (over the path's motion), ours / paper", ismc_err / kPaperIsmcMaxErr, 3,
        "1");
  const double u1 = smc.max_abs_torque(0) / ismc.max_abs_torque(0), u2 = smc.max_abs_torque(1) / ismc.max_abs_torque(1);
  const double p1 = kPaperSmcMaxU1 / kPaperIsmcMaxU1, p2 = kPaperSmcMaxU2 / kPaperIsmcMaxU2;
  const bool carries = (u1 > 1.0) == (p1 > 1.0) && (u2 > 1.0) == (p2 > 1.0);
  const Scenario& sc = r.tl_ismc.scenario;
  doc.paragraph(fmt::format(
      "**The two-link path is not printed** (Fig. 8 only shows it), nor the start, the duration or the sample "
      "period. Ours is {}, starting {}. Its torques are not the paper's: our peak |u1| is {:.2f} of the paper's for "
      "SMC and {:.2f} for ISMC, our largest error over the path's motion {:.2f} and {:.3f} of the paper's. {}: SMC over ISMC is {:.1f} "
      "(ours) against {:.1f} (paper) for |u1| and {:.1f} against {:.1f} for |u2|.",
      path_text(sc), starts_at_rest_on_reference(sc) ? "on the path at rest" : "off the path's first sample",
      smc.max_abs_torque(0) / kPaperSmcMaxU1, ismc.max_abs_torque(0) / kPaperIsmcMaxU1,
      smc_err / kPaperSmcMaxErr, ismc_err / kPaperIsmcMaxErr,
      carries ? "What does carry over is the comparison" : "Not even the comparison carries over", u1, p1, u2, p2));
}

void straight_path_item(Document& doc, Differences& d, const Results& r) {
  const PolynomialPath<double> path = paper::tracking_path<double>();
  const double T = paper::tracking_path_duration_s<double>;
  const Vec3<double> p0 = path.evaluate(0.0).p, p1 = path.evaluate(T).p;
  const Vec3<double> u = (p1 - p0).normalized();
  double dev = 0.0, length = 0.0;
  Vec3<double> prev = p0;
  for (int i = 0; i <= kPathSamples; ++i) {
    const Vec3<double> p = path.evaluate(T * i / kPathSamples).p;
    const Vec3<double> dp = p - p0;
    dev = std::max(dev, (dp - dp.dot(u) * u).norm());
    length += (p - prev).norm();
    prev = p;
  }
  const double a_end = path.end_acceleration().norm(), v_end = path.end_velocity().norm();
  d.add("straight path", "largest distance of the printed path from the chord", dev, 3, "m");
  d.add("straight path", "length of the printed path", length, 4, "m");
  d.add("straight path", "distance start to end", (p1 - p0).norm(), 4, "m");
  d.add("straight path", fmt::format("|acceleration| of the printed path at t = {:g} s", T), a_end, 4, "m/s^2");
  const bool straight = dev < 1e-9;
  const double off = deviation_from_paper_path(r.track_file);
  doc.paragraph(fmt::format(
      "**The tracking path is {}.** The text calls it circular, but the three printed polynomials {} the segment "
      "from {} m to {} m, p1 - p0 = {} m (largest distance from the chord over {} samples: {:.1e} m; path length "
      "{:.4f} m, chord {:.4f} m). At t = {:g} s the speed is {:.1e} m/s and the acceleration {:.4f} m/s^2{}. {}",
      straight ? "a straight segment, not a circle" : "not a straight segment", straight ? "all lie on" : "leave",
      point_text(p0, 3), point_text(p1, 3), point_text(p1 - p0, 3), kPathSamples + 1, dev, length, (p1 - p0).norm(), T,
      v_end, a_end,
      v_end < 1e-12 && a_end > 0 ? ", so holding the end point makes the reference acceleration jump there" : "",
      off <= 1e-9 ? std::string("We track the polynomials as printed.")
                  : fmt::format("Our tracking example follows another path (up to {:.3g} m from them).", off)));
}

/// The printed x(0) against the path, and what the runs and searches from it give.
void initial_state_item(Context& ctx, Differences& d, const Results& r) {
  const VecN<double, 6> x0 = paper::tracking_initial_q<double>();
  const Vec3<double> fk = forward_kinematics(d.arm_0kg, d.data_0kg, x0).p;
  const Vec3<double> start = paper::tracking_path<double>().evaluate(0.0).p;
  const double off = (fk - start).norm();
  const double mm = kTrackBound_m * 1e3;
  d.add("initial state", "distance of FK(x(0)) from the path's start", off, 4, "m");
  const DlccOutcome& dx = r.dlcc.at("track_x0/ismc");
  const DlccOutcome& don = r.dlcc.at("track_on_path/ismc");
  const double t_in = first_time_within(r.track_ismc, kTrackBound_m);
  if (std::isfinite(t_in))
    d.add("initial state",
          fmt::format("time until the tool is within {:g} mm of the path (ISMC, {:g} kg)", mm,
                      r.track_file.robot.payload.mass),
          t_in, 3, "s");
  for (const auto& [o, what] : {std::pair<const DlccOutcome*, const char*>{&dx, "tracking DLCC from x(0)"},
                                {&don, "tracking DLCC, started on the path"}})
    if (o->computed && o->result.bracketed && !o->result.zero_payload_fails)
      d.add("initial state", what, o->result.dlcc_kg, 3, "kg");
  const ScenarioResult& run = r.track_ismc.result;
  const std::string run_text =
      !r.track_ismc.done ? std::string("was not run")
      : run.ok           ? (std::isfinite(t_in) ? fmt::format("first comes within {:g} mm of the path at t = {:.3f} s", mm, t_in)
                                                : fmt::format("never comes within {:g} mm of the path", mm))
                         : fmt::format("stops at t = {:.3f} s ({}) before the tool comes within {:g} mm of the path",
                                       run.fail_time_s, run.status, mm);
  const bool printed = r.track_file.initial_q.size() == 6 && (r.track_file.initial_q - Eigen::VectorXd(x0)).norm() == 0.0;
  ctx.doc.paragraph(fmt::format(
      "**The printed initial state is off the path.** FK of x(0) = {} rad is {} m, {:.3f} m from the path's start "
      "{} m: {:.1f} times the {:g} mm bound. The ISMC run from {} {}. The tracking DLCC from there (the eq. (4.1) "
      "bounds judged from t = 0) is {} ({}); started on the path, {} ({}).",
      joints_text(Eigen::VectorXd(x0)), fmt::format("({:.3f}, {:.3f}, {:.3f})", fk.x(), fk.y(), fk.z()), off, point_text(start, 3), off / kTrackBound_m, mm,
      printed ? std::string("x(0)") : fmt::format("the example's x(0) = {} rad", joints_text(r.track_file.initial_q)),
      run_text, dlcc_text(dx), binding_text(dx), dlcc_text(don), binding_text(don)));
}

/// Why a run from x(0) can stop: the eq. (4.1) bound held over a sample period (only when it stopped).
void drive_sampling_item(Context& ctx, Differences& d, const Results& r) {
  if (!r.track_ismc.done || r.track_ismc.result.ok) return;
  const VecN<double, 6> m = d.inertia_diagonal(VecN<double, 6>(r.track_file.initial_q));
  const VecN<double, 6> k = sampled_damping(r.track_file, m);
  Table st;
  st.header = {"joint", "M_jj at x(0) (kg m^2)", "u_s / w_nl (N m s/rad)", "T (u_s / w_nl) / M_jj"};
  for (int j = 0; j < 6; ++j) {
    const auto& l = r.track_file.robot.links[static_cast<std::size_t>(j)];
    st.rows.push_back({Cell::num(j + 1, 0), Cell::num(m(j), 5), Cell::num(l.stall_torque / l.no_load_speed, 2),
                       Cell::num(k(j), 3)});
  }
  // Which joints the drive clipped in the stopped run, and how the run started on the path fared.
  std::string clipped;
  for (int j = 0; j < 6; ++j) {
    const auto& uc = r.track_ismc.col(fmt::format("ucmd{}", j + 1));
    const auto& ua = r.track_ismc.col(fmt::format("u{}", j + 1));
    int n = 0;
    for (std::size_t i = 0; i < uc.size(); ++i) n += uc[i] != ua[i] ? 1 : 0;
    if (n > 0) clipped += fmt::format("{}joint {} in {} of {}", clipped.empty() ? "" : ", ", j + 1, n, uc.size());
  }
  const auto& op = r.track_on_path.result;
  double op_sat = 0.0;
  for (int j = 0; j < op.saturated_fraction.size(); ++j) op_sat = std::max(op_sat, op.saturated_fraction(j));
  const std::string on_path =
      !r.track_on_path.done ? std::string("was not run")
      : op.ok ? fmt::format("completes, with no joint at a bound in more than {:.1f} % of its samples", 100 * op_sat)
              : fmt::format("stops too, at t = {:.3f} s ({})", op.fail_time_s, op.status);
  const std::vector<double> f_b = param_values(r.track_file, "f_b");
  const std::string command =
      f_b.empty() ? fmt::format("The {} command", controller_name(r.track_file.controller))
                  : fmt::format("The {} command (f_b = {:g} to {:g} rad/s^2)", controller_name(r.track_file.controller),
                                *std::min_element(f_b.begin(), f_b.end()), *std::max_element(f_b.begin(), f_b.end()));
  ctx.doc.paragraph(fmt::format(
      "**Why the run from x(0) stops.** {} far from the path asks for more than the motors give (the drive clipped "
      "{}), so the simulated drive applies the eq. (4.1) bound. The bound depends on the joint speed, u_max,i = "
      "u_s,i - (u_s,i / w_nl,i) qd_i, and the simulator evaluates it at the sample and holds it over the period "
      "T = {:g} ms: while a joint sits at its bound, the term -(u_s / w_nl) qd acts as a damping b = u_s / w_nl "
      "applied with a one-period hold, which overshoots and grows when T b / M_jj > {:g} (M_jj: the joint's "
      "inertia). At x(0) that holds for joint(s) {} (table below). This is a property of our sampled drive model, "
      "not of the paper's arm or law. The run started on the path {}.",
      command, clipped.empty() ? std::string("no joint in any sample") : clipped, r.track_file.period_s * 1e3,
      kSampledDampingLimit, joints_above(k, kSampledDampingLimit), on_path));
  ctx.table(fmt::format("Sampled eq. (4.1) damping at x(0): above {:g}, a joint held at its bound oscillates with "
                        "growing amplitude",
                        kSampledDampingLimit),
            st, "data/table_drive_sampling.csv");
}

void delta_item(Document& doc, Differences& d, const Results& r) {
  const DlccOutcome& d7 = r.dlcc.at("ptp/ismc");
  const DlccOutcome& d6 = r.dlcc.at("ptp_end_of_motion/ismc");
  const double t_run = std::min(d7.options.window_end_s, run_end_s(r.ptp_file));
  const double t_motion = std::min(d6.options.window_end_s, run_end_s(r.ptp_file));
  if (d7.computed && d7.result.bracketed)
    d.add("delta", fmt::format("PTP DLCC, error at t = {:g} s", t_run), d7.result.dlcc_kg, 3, "kg");
  if (d6.computed && d6.result.bracketed)
    d.add("delta", fmt::format("PTP DLCC, error at t = {:g} s", t_motion), d6.result.dlcc_kg, 3, "kg");
  const double after = t_run - motion_end_s(r.ptp_file);
  doc.paragraph(fmt::format(
      "**The reading of delta.** The paper gives \"the allowable bound delta = 0.02\" for \"the error of the end "
      "point in a finite time\", without a unit or the time. We read it as {:g} m of tool position error "
      "|p(q) - p_B| at the last sample of the run, t = {:g} s, {} (the arm must settle within the bound). Read at "
      "the end of the motion, t = {:g} s, the DLCC is {} instead of {}. Other readings of the paper's 0.02 (0.02 "
      "rad of joint error, or 2 % of the paper's distance A-B = {:.3f} m) would give other capacities; we did not "
      "compute them.",
      d7.options.bound_m, t_run,
      after > 0 ? fmt::format("{:g} s after the motion ends", after) : std::string("when the motion ends"), t_motion,
      dlcc_text(d6), dlcc_text(d7), 0.02 * (paper::ptp_point_b<double>() - paper::ptp_point_a<double>()).norm()));
}

void also_ours_item(Document& doc, const Results& r) {
  const Scenario& sc = r.ptp_file;
  doc.paragraph(fmt::format(
      "**Also ours, not the paper's:** the sample period ({:g} ms, the torque held between samples) and {}; {}; "
      "{}; the plant carries the payload and the controllers' model {} (the payload is the "
      "uncertainty, as in the paper); the 6R SMC gains of Fig. 13 (not given in the paper); the DLCC search (scan, "
      "{}, the non-monotonic check) and its window.",
      sc.period_s * 1e3, integrator_text(sc), sensors_text(sc), friction_text(sc),
      sc.nominal_payload().mass == 0.0 ? std::string("does not")
                                     : fmt::format("carries {:g} kg of it", sc.nominal_payload().mass),
      resolve_threads(r.dlcc.at("ptp/ismc").options.threads) == 1 ? std::string("bisection")
                                                                  : std::string("P-section of the bracket")));
}

}  // namespace

void section_differences(Context& ctx, const Results& r) {
  Document& doc = ctx.doc;
  doc.heading(2, "6. Where we differ and why");
  doc.paragraph(
      "Each item names what the paper leaves open or states differently, what this project does instead, and the "
      "size of the effect as measured in this run. The numbers are collected in the table at the end of the "
      "section.");
  Differences d(r.ptp_file);
  inertia_item(doc, d, r);
  armature_item(doc, d, r);
  two_link_path_item(doc, d, r);
  straight_path_item(doc, d, r);
  initial_state_item(ctx, d, r);
  drive_sampling_item(ctx, d, r);
  delta_item(doc, d, r);
  also_ours_item(doc, r);
  ctx.table("The numbers behind the differences (this run)", d.q, "data/table_differences.csv");
}

}  // namespace ismc::reproduce
