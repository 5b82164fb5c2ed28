// Section 8 of `ismc reproduce`, "How sure are these numbers": the report's numbers over what the paper does not
// print. One function per subsection; 8.1 is Table 3 of Section 6.1 over the readings of the two-link case the
// paper leaves open (the path's centre, radius and period, the sample period, ideal or board sensing).
#include "reproduce_sure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "ismc/dynamics/bias.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc::reproduce {

namespace {

// ---- 8.1: the grid of Table 3 readings ---------------------------------------------------------------------

/// The circle's centre lies on the base's x axis at these distances (m). In the horizontal plane of Table 2's
/// arm (g(q) = 0, docs/models.md) M, c and g do not depend on q1, so turning the path about the base changes
/// nothing: only the centre's distance matters.
constexpr double kCentres_m[] = {0.8, 1.0, 1.2};
constexpr double kRadii_m[] = {0.3, 0.5, 0.7};
/// One revolution at full speed (trajectory.period, s); the speed ramps up and down over kRamp_s at each end
/// and the arm then rests kRest_s, as in the shipped examples.
constexpr double kRevolutions_s[] = {3.0, 5.0, 10.0, 20.0};
constexpr double kRamp_s = 1.0, kRest_s = 1.0;
/// sim.period (s), the three of section 7.
constexpr double kSamples_s[] = {0.001, 0.002, 0.005};

struct Sensing {
  const char* label;
  const char* override_text;
};
/// Ideal sensing, and the paper's board as section 7 models it (its 12-bit ADC and the difference of the angles
/// over the period, low-passed).
constexpr Sensing kSensings[] = {
    {"ideal", "sensors={quantize: false, velocity: true}"},
    {"board (ADC + difference + 20 Hz low-pass)", "sensors={quantize: true, velocity: difference, lowpass_hz: 20}"},
};

template <typename T, std::size_t N> constexpr std::size_t count(const T (&)[N]) { return N; }
constexpr std::size_t kCentresN = count(kCentres_m), kRadiiN = count(kRadii_m), kRevolutionsN = count(kRevolutions_s),
                      kSamplesN = count(kSamples_s), kSensingsN = count(kSensings);

/// Within this fraction of the paper's value a number counts as the paper's (as section 2's reading).
constexpr double kWithin = 0.10;

/// The paper's Table 3 in the order of Table3Reading::ratio, and the names of the six numbers.
constexpr double kPaper[6] = {kPaperSmcMaxU1, kPaperSmcMaxU2, kPaperSmcMaxErr,
                              kPaperIsmcMaxU1, kPaperIsmcMaxU2, kPaperIsmcMaxErr};
constexpr const char* kNumberNames[6] = {"SMC max |u1| (N m)",  "SMC max |u2| (N m)",  "SMC maximum error (m)",
                                         "ISMC max |u1| (N m)", "ISMC max |u2| (N m)", "ISMC maximum error (m)"};

using Clock = std::chrono::steady_clock;

/// Largest tool error (m) of a trace over t <= t_end.
double max_error_until(const Trace& trace, double t_end) {
  const std::span<const double> t = trace.column("t"), x = trace.column("ee_x"), y = trace.column("ee_y"),
                                z = trace.column("ee_z"), xd = trace.column("ee_x_des"), yd = trace.column("ee_y_des"),
                                zd = trace.column("ee_z_des");
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size() && t[i] <= t_end + 1e-9; ++i)
    worst = std::max(worst, std::sqrt((x[i] - xd[i]) * (x[i] - xd[i]) + (y[i] - yd[i]) * (y[i] - yd[i]) +
                                      (z[i] - zd[i]) * (z[i] - zd[i])));
  return worst;
}

/// Largest |g_i(q_d)| over the reference of a two-joint scenario (N m); NaN for another joint count.
double max_gravity_on_path(const Scenario& sc) {
  if (sc.dof() != 2) return std::nan("");
  const Model<double, 2> arm(sc.robot.params<2>());
  Data<double, 2> data(arm);
  double g = 0.0;
  std::visit(
      [&](const auto& table) {
        if constexpr (std::is_same_v<std::decay_t<decltype(table)>, JointTable<double, 2>>)
          for (const auto& row : table.rows()) g = std::max(g, gravity(arm, data, row.ref.q).cwiseAbs().maxCoeff());
      },
      sc.reference.table);
  return g;
}

/// The six ratios and the distance of a pair of runs (NaN distance unless both are complete).
void score(const Table3Reading::LawRun& smc, const Table3Reading::LawRun& ismc, std::array<double, 6>& ratio,
           double& distance) {
  const double ours[6] = {smc.max_u1, smc.max_u2, smc.max_error_motion, ismc.max_u1, ismc.max_u2, ismc.max_error_motion};
  distance = 0.0;
  for (int k = 0; k < 6; ++k) {
    ratio[static_cast<std::size_t>(k)] = ours[k] / kPaper[k];
    distance = std::max(distance, std::abs(ratio[static_cast<std::size_t>(k)] - 1.0));
  }
  if (!(smc.ok && ismc.ok)) distance = std::nan("");
}

/// A run of section 2 (r.tl_smc, r.tl_ismc) on the measures of the grid.
Table3Reading::LawRun measured(const Run& run) {
  Table3Reading::LawRun m;
  m.available = run.done;
  m.ok = run.done && run.result.ok;
  m.status = run.done ? run.result.status : "not run";
  if (!run.done) return m;
  m.max_u1 = run.result.max_abs_torque(0);
  m.max_u2 = run.result.max_abs_torque(1);
  m.max_error_run = run.result.max_ee_error;
  m.motion_end_s = motion_end_s(run.scenario);
  m.max_error_motion = max_error_until(run.trace, m.motion_end_s);
  return m;
}

/// Reads the example file with the reading's overrides and runs it (never throws: a refusal of the reader
/// leaves available false with its message).
void run_reading_law(Table3Reading::LawRun& out, const std::string& file, const std::vector<std::string>& overrides,
                     Trace& trace) {
  try {
    const Scenario sc = load_scenario(file, overrides);
    out.available = true;
    const ScenarioResult res = run_scenario(sc, &trace);
    out.ok = res.ok;
    out.status = res.status;
    out.max_u1 = res.max_abs_torque(0);
    out.max_u2 = res.max_abs_torque(1);
    out.max_error_run = res.max_ee_error;
    out.motion_end_s = motion_end_s(sc);
    out.max_error_motion = max_error_until(trace, out.motion_end_s);
  } catch (const std::exception& e) {
    out.available = false;
    out.ok = false;
    out.status = "not available";
    // The message names the file by its path; the data keep its name only (they do not depend on the folder).
    out.error = e.what();
    const std::string name = fs::path(file).filename().string();
    for (std::size_t at = out.error.find(file); at != std::string::npos; at = out.error.find(file, at + name.size()))
      out.error.replace(at, file.size(), name);
  }
}

std::vector<Table3Reading> plan_table3() {
  std::vector<Table3Reading> g;
  for (std::size_t s = 0; s < kSensingsN; ++s)
    for (std::size_t c = 0; c < kCentresN; ++c)
      for (std::size_t rad = 0; rad < kRadiiN; ++rad)
        for (std::size_t p = 0; p < kRevolutionsN; ++p)
          for (std::size_t T = 0; T < kSamplesN; ++T) {
            Table3Reading x;
            x.centre = c;
            x.radius = rad;
            x.period = p;
            x.sample = T;
            x.sensing = s;
            const double stop = kRevolutions_s[p] + kRamp_s;  // omega (stop - ramp) = 2 pi: one revolution
            x.overrides = {fmt::format("trajectory.centre=[{}, 0, 0]", kCentres_m[c]),
                           fmt::format("trajectory.radius={}", kRadii_m[rad]),
                           fmt::format("trajectory.period={}", kRevolutions_s[p]),
                           fmt::format("trajectory.ramp={}", kRamp_s),
                           fmt::format("trajectory.stop={}", stop),
                           fmt::format("sim.duration={}", stop + kRest_s),
                           fmt::format("sim.period={}", kSamples_s[T]),
                           kSensings[s].override_text};
            g.push_back(std::move(x));
          }
  return g;
}

void compute_table3(Table3Sweep& sw, const Results& r, int threads, bool progress) {
  const auto t0 = Clock::now();
  sw.readings = plan_table3();
  const std::string files[2] = {r.tl_smc_file.source, r.tl_ismc_file.source};
  std::vector<Trace> traces(static_cast<std::size_t>(std::max(1, threads)));  // one per worker, reused
  const auto show = [&](std::size_t done, std::size_t total, std::size_t) {
    std::fprintf(stderr, "\rreproduce: %3zu/%zu %-60.60s", done, total, "Table 3 over the unknown readings");
    std::fflush(stderr);
  };
  run_parallel(
      2 * sw.readings.size(), threads,
      [&](std::size_t k, int worker) {
        Table3Reading& x = sw.readings[k / 2];
        run_reading_law(x.runs[k % 2], files[k % 2], x.overrides, traces[static_cast<std::size_t>(worker)]);
      },
      progress ? ParallelProgress(show) : ParallelProgress());
  if (progress) std::fprintf(stderr, "\r%-80s\r", "");
  for (Table3Reading& x : sw.readings) score(x.runs[0], x.runs[1], x.ratio, x.distance);
  score(measured(r.tl_smc), measured(r.tl_ismc), sw.example_ratio, sw.example_distance);
  sw.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- 8.1: the text, the table, the figure and the data -------------------------------------------------------

std::string list_of(const double* v, std::size_t n, double scale, const char* unit) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s += fmt::format("{}{:g}", i == 0 ? "" : i + 1 == n ? " and " : ", ", v[i] * scale);
  return s + " " + unit;
}

std::string pct(double v) { return fmt::format("{:.0f} %", 100.0 * v); }

/// "centre 1 m, radius 0.5 m, revolution 10 s, T = 1 ms, ideal sensing".
std::string reading_text(const Table3Reading& x) {
  return fmt::format("centre {:g} m, radius {:g} m, revolution {:g} s, T = {:g} ms, {} sensing", kCentres_m[x.centre],
                     kRadii_m[x.radius], kRevolutions_s[x.period], kSamples_s[x.sample] * 1e3,
                     kSensings[x.sensing].label);
}

std::string ratios_text(const std::array<double, 6>& ratio) {
  std::string s;
  for (std::size_t k = 0; k < 6; ++k) s += fmt::format("{}{} {:.3g}", k ? ", " : "", kNumberNames[k], ratio[k]);
  return s;
}

std::string overrides_text(const Table3Reading& x) {
  std::string s;
  for (const std::string& o : x.overrides) s += (s.empty() ? "" : "; ") + o;
  return s;
}

/// Every reading, one row (data/sure_table3_readings.csv).
void readings_csv(Context& ctx, const Table3Sweep& sw, const std::string& rel) {
  Table t;
  t.header = {"reading",          "centre_m",          "radius_m",           "revolution_s",     "sample_ms",
              "sensing",          "overrides",         "smc_status",         "ismc_status",      "motion_end_s",
              "smc_max_u1_Nm",    "smc_max_u2_Nm",     "smc_max_error_m",    "ismc_max_u1_Nm",   "ismc_max_u2_Nm",
              "ismc_max_error_m", "smc_max_error_run_m", "ismc_max_error_run_m", "ratio_smc_u1", "ratio_smc_u2",
              "ratio_smc_error",  "ratio_ismc_u1",     "ratio_ismc_u2",      "ratio_ismc_error", "distance",
              "all_within_10_percent", "note"};
  for (std::size_t i = 0; i < sw.readings.size(); ++i) {
    const Table3Reading& x = sw.readings[i];
    const Table3Reading::LawRun& a = x.runs[0];
    const Table3Reading::LawRun& b = x.runs[1];
    const bool both = a.available && b.available;
    const auto num = [&](double v) { return both ? Cell::num(v, 6) : Cell::str(""); };
    std::vector<Cell> row = {Cell::num(static_cast<double>(i), 0), Cell::num(kCentres_m[x.centre], 2),
                             Cell::num(kRadii_m[x.radius], 2), Cell::num(kRevolutions_s[x.period], 1),
                             Cell::num(kSamples_s[x.sample] * 1e3, 1), Cell::str(kSensings[x.sensing].label),
                             Cell::str(overrides_text(x)), Cell::str(a.status), Cell::str(b.status),
                             num(a.motion_end_s), num(a.max_u1), num(a.max_u2), num(a.max_error_motion), num(b.max_u1),
                             num(b.max_u2), num(b.max_error_motion), num(a.max_error_run), num(b.max_error_run)};
    for (double v : x.ratio) row.push_back(num(v));
    row.push_back(x.complete() ? Cell::num(x.distance, 6) : Cell::str(""));
    row.push_back(Cell::str(x.complete() && x.distance <= kWithin ? "yes" : "no"));
    row.push_back(Cell::str(!a.error.empty() ? a.error : b.error));
    t.rows.push_back(std::move(row));
  }
  ctx.csv(rel, t.csv());
}

/// Each of the six numbers: the paper's, ours at the examples' reading, the range over the grid, and how many
/// readings bring it within kWithin.
void numbers_table(Context& ctx, const Table3Sweep& sw, const std::array<double, 6>& example_value) {
  Table t;
  t.header = {"number", "paper", "ours, the examples' reading", "smallest over the grid", "largest over the grid",
              fmt::format("readings within {:g} %", 100 * kWithin)};
  std::size_t complete = 0;
  for (const Table3Reading& x : sw.readings) complete += x.complete() ? 1 : 0;
  for (std::size_t k = 0; k < 6; ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int within = 0;
    for (const Table3Reading& x : sw.readings) {
      if (!x.complete()) continue;
      const double v = x.ratio[k] * kPaper[k];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      within += std::abs(x.ratio[k] - 1.0) <= kWithin ? 1 : 0;
    }
    const int d = k % 3 == 2 ? 6 : 4;
    t.rows.push_back({Cell::str(kNumberNames[k]), Cell::num(kPaper[k], 4), Cell::num(example_value[k], d),
                      complete ? Cell::num(lo, d) : Cell::str(""), complete ? Cell::num(hi, d) : Cell::str(""),
                      Cell::num(within, 0)});
  }
  ctx.table(fmt::format("Table 3 over the unknown readings: each of the paper's six numbers, ours at the shipped "
                        "examples' reading and over the {} complete readings of the grid, and how many readings bring "
                        "it within {:g} % of the paper's (maximum error over the motion)",
                        complete, 100 * kWithin),
            t, "data/sure_table3_numbers.csv");
}

/// The distance over the grid: one panel per sensing, revolution and sample period across, centre and radius down.
void distance_figure(Context& ctx, const Table3Sweep& sw) {
  std::vector<double> xs, ys, sens, logd, shown, done;
  double hi = 1.0;  // log10 of the largest distance, at least 10 (1000 %)
  for (const Table3Reading& x : sw.readings) {
    xs.push_back(static_cast<double>(x.period * kSamplesN + x.sample));
    ys.push_back(static_cast<double>(x.centre * kRadiiN + x.radius));
    sens.push_back(static_cast<double>(x.sensing));
    const bool c = x.complete();
    const double v = c ? std::log10(std::max(x.distance, 1e-3)) : 0.0;
    if (c) hi = std::max(hi, v);
    logd.push_back(v);
    shown.push_back(c ? 100.0 * x.distance : 0.0);
    done.push_back(c ? 1.0 : 0.0);
  }
  // Green up to kWithin (the colour scale starts there), yellow at 100 %, red above.
  const double lo = std::log10(kWithin);
  hi = std::ceil(hi);
  Columns cols;
  cols.add("x_index", xs);
  cols.add("y_index", ys);
  cols.add("sensing_index", sens);
  cols.add("log10_distance", logd);
  cols.add("distance_percent", shown);
  cols.add("complete", done);
  const std::string csv = "data/sure_table3_distance_map.csv";
  ctx.csv(csv, cols.csv());

  std::string xtics = "set xtics (", ytics = "set ytics (";
  for (std::size_t p = 0; p < kRevolutionsN; ++p)
    for (std::size_t T = 0; T < kSamplesN; ++T)
      xtics += fmt::format("{}'{:g} s, {:g} ms' {}", p + T ? ", " : "", kRevolutions_s[p], kSamples_s[T] * 1e3,
                           p * kSamplesN + T);
  for (std::size_t c = 0; c < kCentresN; ++c)
    for (std::size_t rad = 0; rad < kRadiiN; ++rad)
      ytics += fmt::format("{}'c {:g}, r {:g}' {}", c + rad ? ", " : "", kCentres_m[c], kRadii_m[rad], c * kRadiiN + rad);
  const std::string extra = fmt::format(
      "unset grid\nunset mxtics\nunset mytics\n{}) rotate by -35 font ',8'\n{}) font ',9'\nset xrange [-0.5:{}]\n"
      "set yrange [{}:-0.5]\nset cbrange [{}:{}]\nset cblabel 'log10 distance to Table 3'\n"
      "set palette defined (0 '#1a9850', {} '#fee08b', 1 '#d73027')\nset format y '%g'",
      xtics, ytics, kRevolutionsN * kSamplesN - 0.5, kCentresN * kRadiiN - 0.5, lo, hi, (0.0 - lo) / (hi - lo));
  Figure f;
  f.png = "figures/sure_table3_distance.png";
  f.width = 1500;
  f.height = 640;
  f.cols = static_cast<int>(kSensingsN);
  f.title = "Distance of our Table 3 to the paper's over the unknown readings";
  for (std::size_t s = 0; s < kSensingsN; ++s) {
    Panel panel;
    panel.title = fmt::format("{} sensing", kSensings[s].label);
    panel.xlabel = "revolution, sample period";
    panel.key = "off";
    panel.extra = extra;
    Series boxes;
    boxes.csv = csv;
    boxes.columns = fmt::format("(($3=={} && $6>0) ? $1 : 1/0):2:(0.5):(0.5):4", s);
    boxes.style = "boxxyerror fs solid 1.0 noborder";
    boxes.palette = true;
    Series labels;
    labels.csv = csv;
    labels.columns = fmt::format("($3=={} ? $1 : 1/0):2:($6>0 ? sprintf('%.0f', $5) : 'x')", s);
    labels.style = "labels font ',8'";
    labels.colour = "#000000";
    panel.series = {boxes, labels};
    f.panels.push_back(panel);
  }
  ctx.figure(f,
             fmt::format("Ours: the distance to the paper's Table 3, max over its six numbers of |ours / paper - 1|, "
                         "in percent (colour: its log10, green at or below {:g} %, yellow at 100 %), for every reading: the circle's "
                         "centre c and radius r (m) down, its revolution (s) and the sample period across, one panel "
                         "per sensing; \"x\" marks a reading the reader refused or whose SMC or ISMC run did not complete.",
                         100 * kWithin),
             csv);
}

void table3_readings(Context& ctx, const Results& r, const Table3Sweep& sw) {
  Document& doc = ctx.doc;
  doc.heading(3, "8.1 Table 3 over the unknown readings");
  std::string sensing;
  for (std::size_t s = 0; s < kSensingsN; ++s)
    sensing += fmt::format("{}{} sensing (`{}`)", s ? " or " : "", kSensings[s].label, kSensings[s].override_text);
  const double example_end = motion_end_s(r.tl_smc_file);
  const double g = max_gravity_on_path(r.tl_smc_file);
  const std::string direction =
      g <= 1e-9 ? std::string("no gravity torque acts on the examples' path, the arm moving in a horizontal plane, "
                              "so M, c and g do not depend on q1 and only the centre's distance matters, not its "
                              "direction")
                : fmt::format("the centre's direction is not swept, although gravity (up to {:.3g} N m on the "
                              "examples' path) makes it matter",
                              g);
  doc.paragraph(fmt::format(
      "Table 3 (section 2) depends on readings the paper does not print: the path of Fig. 8, the sample period "
      "and the sensing. Here both examples (`{}`, `{}`) run over a grid of them: the circle's centre on the base's "
      "x axis at {} from the base ({}), radius {}, one revolution at full speed in {} with {:g} s ramps of the "
      "angular speed at each end and {:g} s at rest after it, sample period {}, and {}. That is {} readings "
      "and {} runs, which took {:.1f} s on {} worker threads. Each reading is the example file read with its "
      "overrides (`ismc simulate FILE --set KEY=VALUE`, listed per reading in the CSV). The maximum error is taken "
      "over the motion, from t = 0 to the end of the reference's motion ({:g} s in the examples; the whole-run "
      "maximum is in the CSV too). The distance of a reading to the paper is the largest of |ours / paper - 1| "
      "over Table 3's six numbers.",
      fs::path(r.tl_smc_file.source).filename().string(), fs::path(r.tl_ismc_file.source).filename().string(),
      list_of(kCentres_m, kCentresN, 1.0, "m"), direction, list_of(kRadii_m, kRadiiN, 1.0, "m"),
      list_of(kRevolutions_s, kRevolutionsN, 1.0, "s"), kRamp_s, kRest_s, list_of(kSamples_s, kSamplesN, 1e3, "ms"),
      sensing, sw.readings.size(), 2 * sw.readings.size(), sw.seconds, r.threads, example_end));

  std::array<double, 6> example_value{};
  for (std::size_t k = 0; k < 6; ++k) example_value[k] = sw.example_ratio[k] * kPaper[k];
  numbers_table(ctx, sw, example_value);
  distance_figure(ctx, sw);
  readings_csv(ctx, sw, "data/sure_table3_readings.csv");

  // The reading: which readings, if any, bring all six within kWithin; the closest one; the examples' own.
  std::vector<const Table3Reading*> within;
  const Table3Reading* best = nullptr;
  std::size_t complete = 0, stopped = 0, unavailable = 0;
  const Table3Reading* refused = nullptr;
  for (const Table3Reading& x : sw.readings) {
    if (!x.runs[0].available || !x.runs[1].available) {
      ++unavailable;
      if (refused == nullptr) refused = &x;
    } else if (!x.complete()) {
      ++stopped;
    }
    if (!x.complete()) continue;
    ++complete;
    if (x.distance <= kWithin) within.push_back(&x);
    if (best == nullptr || x.distance < best->distance) best = &x;
  }
  std::string verdict;
  if (within.empty()) {
    verdict = fmt::format("No reading of the grid brings all six of the paper's numbers within {:g} %.", 100 * kWithin);
  } else {
    std::string list;
    for (std::size_t i = 0; i < within.size() && i < 10; ++i)
      list += fmt::format("{}{} ({})", i ? "; " : "", reading_text(*within[i]), pct(within[i]->distance));
    verdict = fmt::format("{} of the {} complete readings bring all six of the paper's numbers within {:g} %: {}{}.",
                          within.size(), complete, 100 * kWithin, list, within.size() > 10 ? "; ..." : "");
  }
  const std::string closest =
      best == nullptr ? std::string("No reading completed both runs.")
                      : fmt::format("The closest reading is {} (reading {} of the CSV), {} from the paper at its "
                                    "farthest number; ours over the paper's there: {}.",
                                    reading_text(*best), static_cast<std::size_t>(best - sw.readings.data()),
                                    pct(best->distance), ratios_text(best->ratio));
  doc.paragraph(fmt::format(
      "{} {} The shipped examples' reading (section 2) is {} from the paper (ours over the paper's: {}). {} of the {} "
      "readings completed both runs{}{}.",
      verdict, closest, std::isnan(sw.example_distance) ? std::string("not comparable") : pct(sw.example_distance),
      ratios_text(sw.example_ratio), complete, sw.readings.size(),
      stopped ? fmt::format("; in {} a run stopped", stopped) : std::string(),
      refused != nullptr
          ? fmt::format("; {} the reader refused (the CSV's note says why; the first, {}: \"{}\")", unavailable,
                        reading_text(*refused), refused->runs[0].available ? refused->runs[1].error : refused->runs[0].error)
          : std::string()));
}

}  // namespace

void compute_sure(SureResults& s, const Results& r, int threads, bool progress) {
  compute_table3(s.table3, r, threads, progress);
}

void section_sure(Context& ctx, const Results& r, const SureResults& s) {
  ctx.doc.heading(2, "8. How sure are these numbers");
  ctx.doc.paragraph(
      "The numbers above rest on values the paper does not print and we had to choose. This section runs the "
      "report's cases over those values and says how far the conclusions move.");
  table3_readings(ctx, r, s.table3);
}

}  // namespace ismc::reproduce
