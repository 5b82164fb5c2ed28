// Section 8 of `ismc reproduce`, "How sure are these numbers": the report's numbers over what the paper does not
// print. One function per subsection; 8.1 is Table 3 of Section 6.1 over the readings of the two-link case the
// paper leaves open (the path's centre, radius and period, the sample period, ideal or board sensing); 8.2 is the
// 6R PTP and tracking DLCC of ISMC over random draws of the arm's unknown masses, centres and armature.
#include "reproduce_sure.hpp"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>

#include <fmt/format.h>

#include "ismc/campaign/percentile.hpp"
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
    {"ideal", kIdealSensing},
    {"board (ADC + difference + 20 Hz low-pass)", kBoardSensing},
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
  m.max_error_motion = max_tool_error_until(run.trace, m.motion_end_s);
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
    out.max_error_motion = max_tool_error_until(trace, out.motion_end_s);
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
    f.panels.push_back(heat_map_panel(
        fmt::format("{} sensing", kSensings[s].label), "revolution, sample period", extra, csv,
        fmt::format("(($3=={} && $6>0) ? $1 : 1/0):2:(0.5):(0.5):4", s),
        fmt::format("($3=={} ? $1 : 1/0):2:($6>0 ? sprintf('%.0f', $5) : 'x')", s), ",8"));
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
  const double g = max_gravity_torque(r.tl_smc_file);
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

// ---- 8.2: the 6R DLCC over the unknown parameters -----------------------------------------------------------

/// The draws: the seed and count of the random set, and its axes as a sweep spec's `random` member (or
/// `ismc dlcc --monte-carlo --vary KEY=TEXT`) takes them. The ranges are docs/models.md's ("How far these
/// assumptions may be off"): link masses (with their inertias about their centres) and centres of mass x 0.7 to
/// 1.3, one draw per link; the motors' mechanical time constant tau_m from 5 to 20 ms, one draw for all motors
/// (the armature of joint i is tau_m u_s,i / w_nl,i, as the model derives it from one tau_m).
constexpr std::uint64_t kBandSeed = 1;
constexpr long kBandDraws = 40;
struct BandAxis {
  const char* key;
  const char* distribution;
  const char* meaning;
};
constexpr BandAxis kBandAxes[] = {
    {"plant.perturb.mass_scale", "{uniform: [0.7, 1.3], per_joint: true}",
     "each link's mass and its inertia about its centre of mass"},
    {"plant.perturb.com_scale", "{uniform: [0.7, 1.3], per_joint: true}", "each link's centre of mass"},
    {"plant.perturb.armature_tau_m", "{uniform: [0.005, 0.020]}",
     "the motors' mechanical time constant tau_m (s), one for all motors"},
};
/// The searches (analysis/dlcc.hpp), coarser than sections 3 and 4 so that the band fits the report's time:
/// the scan steps and the final bracket's width (kg). Bound, heaviest payload and extra steps are the report's
/// (dlcc_options()); each search runs on one thread, the searches side by side.
constexpr double kBandPtpStep_kg = 0.2, kBandTrackStep_kg = 1.0, kBandTolerance_kg = 0.01;
/// The example files: point to point, and the tracking path started on the path (docs/dlcc.md).
constexpr const char* kBandFiles[2] = {"iust6r_ptp.yaml", "iust6r_track_on_path.yaml"};
constexpr const char* kBandTitles[2] = {"point to point", "tracking"};
constexpr const char* kBandPanelTitles[2] = {"point to point", "tracking, started on the path"};
constexpr double kBandPaper_kg[2] = {kPaperPtpDlccKg, kPaperTrackDlccKg};
/// The band: these percentiles of the draws (linear interpolation between order statistics, as the
/// percentiles of `ismc sweep`'s summary.json).
constexpr double kBandLow = 5.0, kBandMid = 50.0, kBandHigh = 95.0;
constexpr std::size_t kBandBins = 10;

/// The message of a refusal with the file's folder left out (the data do not depend on where the examples are).
std::string without_folder(std::string message, const std::string& file) {
  const std::string name = fs::path(file).filename().string();
  for (std::size_t at = message.find(file); at != std::string::npos; at = message.find(file, at + name.size()))
    message.replace(at, file.size(), name);
  return message;
}

SweepSpec band_spec() {
  SweepSpec spec;
  spec.source = "report section 8.2";
  spec.seed = kBandSeed;
  spec.draws = kBandDraws;
  spec.runs_given = true;
  spec.measure = SweepMeasure::dlcc;
  for (const BandAxis& a : kBandAxes) spec.random.push_back(parse_random_axis(a.key, a.distribution, spec.source));
  return spec;
}

DlccOptions band_options(std::size_t c) {
  DlccOptions o = dlcc_options(c == 0 ? DlccCriterion::ptp : DlccCriterion::tracking, false);
  o.step_kg = c == 0 ? kBandPtpStep_kg : kBandTrackStep_kg;
  o.tolerance_kg = kBandTolerance_kg;
  o.threads = 1;
  return o;
}

/// The search of one draw (or of the file as it is, with no overrides); never throws.
void band_search(DlccOutcome& out, const DlccBandCase& c, const std::vector<std::string>& overrides) {
  out.options = c.options;
  if (!c.error.empty()) {
    out.computed = false;
    out.error = c.error;
    return;
  }
  try {
    compute_dlcc(out, load_scenario(c.file, overrides));
    if (!out.computed) out.error = without_folder(out.error, c.file);
  } catch (const std::exception& e) {
    out.computed = false;
    out.error = without_folder(e.what(), c.file);
  }
}

void compute_band(DlccBand& b, const Results& r, int threads, bool progress) {
  const auto t0 = Clock::now();
  b.spec = band_spec();
  b.dof = r.ptp_file.dof();
  b.overrides.clear();
  for (std::size_t k = 0; k < b.spec.run_count(); ++k) b.overrides.push_back(b.spec.overrides(k, b.dof));
  for (std::size_t c = 0; c < 2; ++c) {
    DlccBandCase& bc = b.cases[c];
    bc.key = c == 0 ? "ptp" : "tracking";
    bc.file = (r.examples / kBandFiles[c]).string();
    bc.options = band_options(c);
    bc.error.clear();
    try {
      const Scenario sc = load_scenario(bc.file);
      if (sc.dof() != b.dof)
        bc.error = fmt::format("{} has {} joints, the draws {}", kBandFiles[c], sc.dof(), b.dof);
    } catch (const std::exception& e) {
      bc.error = without_folder(e.what(), bc.file);
    }
    bc.draws.assign(b.overrides.size(), DlccOutcome{});
  }
  // Job j: case j % 2, item j / 2 (item 0 the file as it is, item k + 1 draw k).
  const std::size_t items = b.overrides.size() + 1;
  const std::vector<std::string> none;
  const auto show = [&](std::size_t done, std::size_t total, std::size_t) {
    std::fprintf(stderr, "\rreproduce: %3zu/%zu %-60.60s", done, total, "6R DLCC over the unknown parameters");
    std::fflush(stderr);
  };
  run_parallel(
      2 * items, threads,
      [&](std::size_t j, int) {
        DlccBandCase& bc = b.cases[j % 2];
        const std::size_t item = j / 2;
        if (item == 0)
          band_search(bc.nominal, bc, none);
        else
          band_search(bc.draws[item - 1], bc, b.overrides[item - 1]);
      },
      progress ? ParallelProgress(show) : ParallelProgress());
  if (progress) std::fprintf(stderr, "\r%-80s\r", "");
  b.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- 8.2: the text, the tables, the figure and the data ------------------------------------------------------

struct BandStats {
  std::vector<double> sorted;  ///< the capacities of the draws whose search was computed, ascending
  double low = 0.0, mid = 0.0, high = 0.0;
  std::size_t unbracketed = 0;  ///< draws in which every payload up to the scan's end passed
  std::size_t zero = 0;         ///< draws in which the arm fails without payload
  std::size_t at_bound = 0;     ///< draws whose first failing run had a command at an eq. (4.1) bound
  std::size_t any_at_bound = 0; ///< draws whose search had a command at an eq. (4.1) bound in some run
  std::size_t failed = 0;       ///< draws whose search could not be made
  std::string first_error;
  bool empty() const noexcept { return sorted.empty(); }
};

BandStats band_stats(const DlccBandCase& c) {
  BandStats s;
  for (const DlccOutcome& o : c.draws) {
    if (!o.computed) {
      if (s.failed++ == 0) s.first_error = o.error;
      continue;
    }
    s.sorted.push_back(o.result.dlcc_kg);
    s.unbracketed += o.result.bracketed ? 0 : 1;
    s.zero += o.result.zero_payload_fails ? 1 : 0;
    s.at_bound += o.result.bracketed && o.result.binding.bound_touched ? 1 : 0;
    s.any_at_bound += o.result.runs_at_bound > 0 ? 1 : 0;
  }
  std::sort(s.sorted.begin(), s.sorted.end());
  if (!s.empty()) {
    s.low = percentile_of_sorted(s.sorted, kBandLow);
    s.mid = percentile_of_sorted(s.sorted, kBandMid);
    s.high = percentile_of_sorted(s.sorted, kBandHigh);
  }
  return s;
}

/// The column name of joint j (0-based) of axis a, as runs.csv of `ismc sweep` names it.
std::vector<std::string> band_value_columns(const DlccBand& b) {
  std::vector<std::string> cols;
  for (const SweepRandomAxis& a : b.spec.random) {
    if (!a.per_joint) {
      cols.push_back(a.key);
      continue;
    }
    for (int j = 0; j < b.dof; ++j) cols.push_back(fmt::format("{}_{}", a.key, j + 1));
  }
  return cols;
}

/// The drawn values of draw k in the order of band_value_columns() (the numbers its overrides carry).
std::vector<double> band_values(const DlccBand& b, std::size_t k) {
  std::vector<double> v;
  for (std::size_t a = 0; a < b.spec.random.size(); ++a) {
    if (!b.spec.random[a].per_joint) {
      v.push_back(b.spec.draw(k, a, 0));
      continue;
    }
    for (int j = 0; j < b.dof; ++j) v.push_back(b.spec.draw(k, a, j + 1));
  }
  return v;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// Every draw of one criterion, one row (data/sure_dlcc_band_<key>.csv).
void band_draws_csv(Context& ctx, const DlccBand& b, const DlccBandCase& c, const std::string& rel) {
  Table t;
  t.header = {"draw"};
  for (const std::string& col : band_value_columns(b)) t.header.push_back(col);
  for (const char* h : {"status", "dlcc_kg", "first_fail_kg", "bracketed", "zero_payload_fails", "non_monotonic",
                        "binding", "binding_joint", "binding_bound", "binding_time", "binding_bound_touched",
                        "iterations", "runs_at_bound", "overrides"})
    t.header.push_back(h);
  for (std::size_t k = 0; k < c.draws.size(); ++k) {
    const DlccOutcome& o = c.draws[k];
    std::vector<Cell> row = {Cell::num(static_cast<double>(k), 0)};
    for (double v : band_values(b, k)) row.push_back(Cell::num(v, 4));
    const auto num = [&](double v, int d) { return o.computed ? Cell::num(v, d) : Cell::str(""); };
    const DlccResult& res = o.result;
    row.push_back(Cell::str(o.computed ? "ok" : o.error));
    row.push_back(num(res.dlcc_kg, 3));
    row.push_back(o.computed && res.bracketed ? Cell::num(res.first_fail_kg, 3) : Cell::str(""));
    row.push_back(num(res.bracketed ? 1 : 0, 0));
    row.push_back(num(res.zero_payload_fails ? 1 : 0, 0));
    row.push_back(num(res.non_monotonic ? 1 : 0, 0));
    row.push_back(Cell::str(o.computed ? to_string(res.binding.constraint) : ""));
    row.push_back(num(res.binding.joint, 0));
    row.push_back(Cell::str(o.computed ? res.binding.bound : ""));
    row.push_back(num(res.binding.time_s, 3));
    row.push_back(num(res.bracketed && res.binding.bound_touched ? 1 : 0, 0));
    row.push_back(num(res.iterations, 0));
    row.push_back(num(res.runs_at_bound, 0));
    row.push_back(Cell::str(joined(b.overrides[k], "; ")));
    t.rows.push_back(std::move(row));
  }
  ctx.csv(rel, t.csv());
}

/// "--vary 'KEY=TEXT' ..." of the draws.
std::string vary_args() {
  std::string s;
  for (const BandAxis& a : kBandAxes) s += fmt::format(" --vary \"{}={}\"", a.key, a.distribution);
  return s;
}

/// The search's options as `ismc dlcc` takes them.
std::string search_args(const DlccOptions& o) {
  return fmt::format("--criterion {} --bound {:g} --step {:g} --tolerance {:g} --max {:g} --extra-steps {} --threads 1",
                     to_string(o.criterion), o.bound_m, o.step_kg, o.tolerance_kg, o.max_kg, o.extra_steps);
}

/// "2 % more" or "13.7 times as much" (a > b > 0).
std::string how_much_more(double a, double b) {
  const double k = a / b;
  return k < 2.0 ? fmt::format("{:.0f} % more", 100.0 * (k - 1.0)) : fmt::format("{:.1f} times as much", k);
}

/// Where a value lies against the draws: "below the 5-95 % band (...)" and the like, computed.
std::string band_position(double v, const BandStats& s) {
  std::size_t at_or_below = 0;
  for (double d : s.sorted) at_or_below += d <= v ? 1 : 0;
  const std::size_t n = s.sorted.size();
  const std::string band = fmt::format("the {:g}-{:g} % band ({} to {})", kBandLow, kBandHigh, fmt_kg(s.low), fmt_kg(s.high));
  if (v < s.low) {
    if (at_or_below == 0)
      return fmt::format("lies below {}, below every draw: the lightest draw carries {}, {}", band,
                         fmt_kg(s.sorted.front()), how_much_more(s.sorted.front(), v));
    return fmt::format("lies below {}: {} of the {} draws carry no more", band, at_or_below, n);
  }
  if (v > s.high) {
    if (at_or_below == n)
      return fmt::format("lies above {}, above every draw: the heaviest draw carries {}, {:.0f} % of it", band,
                         fmt_kg(s.sorted.back()), 100.0 * s.sorted.back() / v);
    return fmt::format("lies above {}: {} of the {} draws carry more", band, n - at_or_below, n);
  }
  return fmt::format("lies inside {}, {} of the {} draws carrying no more ({:.0f} %)", band, at_or_below, n,
                     100.0 * static_cast<double>(at_or_below) / static_cast<double>(n));
}

bool inside_band(double v, const BandStats& s) { return !s.empty() && v >= s.low && v <= s.high; }

/// "final error", "torque bound, joint 3 (lower)", "path error".
std::string binding_kind(const DlccResult& res) {
  std::string s = to_string(res.binding.constraint);
  for (char& ch : s)
    if (ch == '_') ch = ' ';
  if (res.binding.joint > 0) s += fmt::format(", joint {}", res.binding.joint);
  if (!res.binding.bound.empty() && res.binding.constraint == DlccConstraint::torque_bound)
    s += " (" + res.binding.bound + " bound)";
  return s;
}

void band_tables(Context& ctx, const DlccBand& b, const std::array<BandStats, 2>& stats) {
  Table t;
  t.header = {"criterion", "scenario", "draws searched", fmt::format("{:g} % (kg)", kBandLow),
              fmt::format("{:g} % (kg)", kBandMid), fmt::format("{:g} % (kg)", kBandHigh), "min (kg)", "max (kg)",
              "nominal model, same search (kg)", "paper (kg)",
              fmt::format("paper's value in the {:g}-{:g} % band", kBandLow, kBandHigh),
              "draws whose first failing run touched an eq. (4.1) bound"};
  for (std::size_t c = 0; c < 2; ++c) {
    const DlccBandCase& bc = b.cases[c];
    const BandStats& s = stats[c];
    const auto kg = [&](double v) { return s.empty() ? Cell::str("") : Cell::num(v, 3); };
    t.rows.push_back({Cell::str(kBandTitles[c]), Cell::str(kBandFiles[c]), Cell::num(static_cast<double>(s.sorted.size()), 0),
                      kg(s.low), kg(s.mid), kg(s.high), kg(s.empty() ? 0.0 : s.sorted.front()),
                      kg(s.empty() ? 0.0 : s.sorted.back()),
                      bc.nominal.computed ? Cell::num(bc.nominal.result.dlcc_kg, 3) : Cell::str("not computed"),
                      Cell::num(kBandPaper_kg[c], 3),
                      Cell::str(s.empty() ? "" : inside_band(kBandPaper_kg[c], s) ? "yes" : "no"),
                      Cell::num(static_cast<double>(s.at_bound), 0)});
  }
  ctx.table(fmt::format("The 6R DLCC of ISMC over {} draws of the plant's unknown parameters: percentiles, extremes, "
                        "the nominal model under the same search and the paper's value (paper's numbers labelled as "
                        "such)",
                        b.overrides.size()),
            t, "data/sure_dlcc_band_percentiles.csv");

  Table k;
  k.header = {"criterion", "binding constraint", "draws"};
  for (std::size_t c = 0; c < 2; ++c) {
    std::vector<std::pair<std::string, int>> counts;  // in order of first appearance
    for (const DlccOutcome& o : b.cases[c].draws) {
      if (!o.computed) continue;
      const std::string kind = o.result.bracketed ? binding_kind(o.result) : "none up to the scan's end";
      auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& p) { return p.first == kind; });
      if (it == counts.end())
        counts.emplace_back(kind, 1);
      else
        ++it->second;
    }
    std::stable_sort(counts.begin(), counts.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
    for (const auto& [kind, n] : counts)
      k.rows.push_back({Cell::str(kBandTitles[c]), Cell::str(kind), Cell::num(n, 0)});
  }
  ctx.table("What binds the capacity of each draw: the constraint that fails at the search's first failing payload",
            k, "data/sure_dlcc_band_binding.csv");
}

void band_figure(Context& ctx, const DlccBand& b, const std::array<BandStats, 2>& stats) {
  Columns cols;
  struct Layout {
    double lo = 0.0, width = 0.0, ymax = 1.0, xmin = 0.0, xmax = 1.0;
  };
  std::array<Layout, 2> lay;
  for (std::size_t c = 0; c < 2; ++c) {
    const BandStats& s = stats[c];
    const DlccBandCase& bc = b.cases[c];
    const std::string key = bc.key;
    std::vector<double> centre, width, count;
    Layout& L = lay[c];
    if (!s.empty()) {
      L.lo = s.sorted.front();
      L.width = (s.sorted.back() - s.sorted.front()) / static_cast<double>(kBandBins);
      if (!(L.width > 0.0)) L.width = bc.options.tolerance_kg;
      std::vector<double> n(kBandBins, 0.0);
      for (double v : s.sorted)
        n[std::min(kBandBins - 1, static_cast<std::size_t>(std::floor((v - L.lo) / L.width)))] += 1.0;
      for (std::size_t i = 0; i < kBandBins; ++i) {
        centre.push_back(L.lo + (static_cast<double>(i) + 0.5) * L.width);
        width.push_back(L.width);
        count.push_back(n[i]);
        L.ymax = std::max(L.ymax, n[i]);
      }
    }
    L.ymax += 1.0;
    const double nominal = bc.nominal.computed ? bc.nominal.result.dlcc_kg : std::nan("");
    L.xmin = std::min({s.empty() ? kBandPaper_kg[c] : s.sorted.front(), kBandPaper_kg[c],
                       std::isnan(nominal) ? kBandPaper_kg[c] : nominal});
    L.xmax = std::max({s.empty() ? kBandPaper_kg[c] : s.sorted.back() + L.width, kBandPaper_kg[c],
                       std::isnan(nominal) ? kBandPaper_kg[c] : nominal});
    const double pad = 0.05 * std::max(L.xmax - L.xmin, 0.1);
    L.xmin = std::max(0.0, L.xmin - pad);
    L.xmax += pad;
    cols.add(key + "_bin_centre_kg", centre);
    cols.add(key + "_bin_width_kg", width);
    cols.add(key + "_draws", count);
    cols.add(key + "_nominal_kg", {nominal, nominal});
    cols.add(key + "_paper_kg", {kBandPaper_kg[c], kBandPaper_kg[c]});
    cols.add(key + "_low_kg", {s.low, s.low});
    cols.add(key + "_high_kg", {s.high, s.high});
    cols.add(key + "_marker_y", {0.0, L.ymax});
  }
  const std::string csv = "data/sure_dlcc_band_histogram.csv";
  ctx.csv(csv, cols.csv());
  Figure f;
  f.png = "figures/sure_dlcc_band.png";
  f.width = 1400;
  f.height = 560;
  f.cols = 2;
  f.title = fmt::format("6R DLCC of ISMC over {} draws of the unknown masses, centres and armature", b.overrides.size());
  for (std::size_t c = 0; c < 2; ++c) {
    const int base = static_cast<int>(8 * c);  // 8 columns per criterion, 1-based below
    const auto at = [&](int k) { return base + k; };
    Panel p;
    p.title = kBandPanelTitles[c];
    p.xlabel = "DLCC (kg)";
    p.ylabel = "draws";
    p.key = "top left";
    p.xrange = std::make_pair(lay[c].xmin, lay[c].xmax);
    p.yrange = std::make_pair(0.0, lay[c].ymax + 0.5);
    p.extra = "set style fill solid 0.45 border\nset format x '%g'";
    Series hist;
    hist.csv = csv;
    hist.columns = fmt::format("{}:{}:{}", at(1), at(3), at(2));
    hist.style = "boxes";
    hist.colour = kIsmcColour;
    hist.width = 1.0;
    hist.title = "draws";
    const DlccBandCase& bc = b.cases[c];
    Series nominal = line(csv, fmt::format("{}:{}", at(4), at(8)),
                          bc.nominal.computed ? "nominal model: " + fmt_kg(bc.nominal.result.dlcc_kg) : "nominal model",
                          kExtraColour, 2.5);
    Series paper = line(csv, fmt::format("{}:{}", at(5), at(8)), "the paper's value: " + fmt_kg(kBandPaper_kg[c]),
                        kRefColour, 2.0, 2);
    Series low = line(csv, fmt::format("{}:{}", at(6), at(8)), fmt::format("{:g} % and {:g} % of the draws", kBandLow, kBandHigh),
                      kBoundColour, 1.5, 3);
    Series high = line(csv, fmt::format("{}:{}", at(7), at(8)), "", kBoundColour, 1.5, 3);
    p.series = {hist, nominal, paper};
    if (!stats[c].empty()) {
      p.series.push_back(low);
      p.series.push_back(high);
    }
    f.panels.push_back(p);
  }
  ctx.figure(f,
             fmt::format("Ours: the DLCC of each draw of the 6R plant (histogram, {} bins over the draws' range), the "
                         "nominal model's under the same search (orange), the {:g} % and {:g} % points of the draws "
                         "(grey, dotted) and the paper's value (black, dashed), point to point (left) and tracking "
                         "started on the path (right).",
                         kBandBins, kBandLow, kBandHigh),
             csv);
}

void dlcc_band(Context& ctx, const Results& r, const DlccBand& b) {
  Document& doc = ctx.doc;
  doc.heading(3, "8.2 The 6R DLCC over the unknown parameters");
  std::string axes;
  for (std::size_t a = 0; a < b.spec.random.size(); ++a) {
    const SweepRandomAxis& ax = b.spec.random[a];
    axes += fmt::format("{}{} (`{}`) {} on [{:g}, {:g}]{}", a == 0 ? "" : a + 1 == b.spec.random.size() ? " and " : "; ",
                        kBandAxes[a].meaning, ax.key, to_string(ax.distribution), ax.a, ax.b,
                        ax.per_joint ? ", one draw per link" : "");
  }
  std::array<BandStats, 2> stats = {band_stats(b.cases[0]), band_stats(b.cases[1])};
  const DlccOptions& po = b.cases[0].options;
  const DlccOptions& to = b.cases[1].options;
  doc.paragraph(fmt::format(
      "The 6R arm's link masses, centres of mass and armature are derived, not published (docs/models.md), and "
      "every DLCC above moves with them. Here the simulated plant differs from the controller's model by {} draws "
      "(`plant.perturb`, seed {}): {}. The controller keeps the nominal model. For each draw the ISMC capacity is "
      "searched twice, point to point on `{}` (final error within {:g} m, scan step {:g} kg) and tracking on `{}` "
      "(eq. (4.1) torque bounds from t = 0 and the path error within {:g} mm from t = 0, the arm started on the "
      "path, scan step {:g} kg), both to a final bracket of {:g} kg (sections 3 and 4 use {:g} kg; heaviest "
      "payload {:g} kg, {} extra scan steps). Each search runs on one thread and the {} searches (the draws and "
      "the nominal model under the same search) run side by side; they took {:.1f} s on {} worker threads. "
      "The band is the {:g} to {:g} % points of the draws (linear interpolation between order statistics, as in "
      "`ismc sweep`'s summary.json).",
      b.overrides.size(), b.spec.seed, axes, kBandFiles[0], po.bound_m, po.step_kg, kBandFiles[1], to.bound_m * 1e3,
      to.step_kg, kBandTolerance_kg, dlcc_options(DlccCriterion::ptp, false).tolerance_kg, po.max_kg, po.extra_steps,
      2 * (b.overrides.size() + 1), b.seconds, r.threads, kBandLow, kBandHigh));
  doc.paragraph(fmt::format(
      "The draws are those of a sweep with the same seed and axes: `ismc dlcc examples/{} --monte-carlo {} --seed {}{} "
      "{} --out DIR` draws the same plants in the same order and its `runs.csv` has the same capacities (the "
      "report's tests check one draw against it), and `ismc dlcc examples/FILE --set KEY=VALUE ... ARGS` with one "
      "draw's `overrides` (the last column of the draws' CSVs) repeats that draw, ARGS being `{}` for `{}` and `{}` "
      "for `{}`.",
      kBandFiles[0], b.overrides.size(), b.spec.seed, vary_args(), search_args(po), search_args(po), kBandFiles[0],
      search_args(to), kBandFiles[1]));

  band_tables(ctx, b, stats);
  band_figure(ctx, b, stats);
  for (std::size_t c = 0; c < 2; ++c)
    band_draws_csv(ctx, b, b.cases[c], fmt::format("data/sure_dlcc_band_{}.csv", b.cases[c].key));

  std::string reading;
  for (std::size_t c = 0; c < 2; ++c) {
    const DlccBandCase& bc = b.cases[c];
    const BandStats& s = stats[c];
    const std::string name = c == 0 ? "point-to-point" : "tracking";
    if (s.empty()) {
      reading += fmt::format("No {} search could be made ({}). ", name,
                             !bc.error.empty() ? bc.error : s.first_error.empty() ? "no draws" : s.first_error);
      continue;
    }
    const DlccOutcome& sec = r.dlcc.at(c == 0 ? "ptp/ismc" : "track_on_path/ismc");
    std::string nominal = bc.nominal.computed
                              ? fmt::format("The nominal model's {} (section {}'s search: {}) {}.", fmt_kg(bc.nominal.result.dlcc_kg),
                                            c == 0 ? 3 : 4, dlcc_text(sec), band_position(bc.nominal.result.dlcc_kg, s))
                              : fmt::format("The nominal model's search was not made ({}).", bc.nominal.error);
    std::string notes;
    notes += s.at_bound > 0
                 ? fmt::format(" In {} of the draws a command reached an eq. (4.1) bound in the first failing run", s.at_bound)
                 : std::string(" In no draw did a command reach an eq. (4.1) bound in the first failing run");
    notes += s.any_at_bound == 0
                 ? std::string(", nor in any other run of the searches.")
                 : fmt::format("; in {} draws some run of the search did (`runs_at_bound` in the CSV).", s.any_at_bound);
    if (s.unbracketed > 0)
      notes += fmt::format(" In {} draws every payload up to {:g} kg passed (their value is a lower bound).", s.unbracketed,
                           bc.options.max_kg);
    if (s.zero > 0) notes += fmt::format(" In {} draws the arm fails without payload (0 kg).", s.zero);
    if (s.failed > 0)
      notes += fmt::format(" {} draws could not be searched (the CSV's status; the first: \"{}\").", s.failed, s.first_error);
    reading += fmt::format(
        "{}{}: over the {} draws the capacity runs from {} to {}, median {}; the paper's {:.0f} g {}. {}{} ",
        char(std::toupper(static_cast<unsigned char>(name[0]))), name.substr(1), s.sorted.size(), fmt_kg(s.sorted.front()),
        fmt_kg(s.sorted.back()), fmt_kg(s.mid), kBandPaper_kg[c] * 1e3, band_position(kBandPaper_kg[c], s), nominal, notes);
  }
  reading.pop_back();
  doc.paragraph(reading);
}

}  // namespace

void compute_sure(SureResults& s, const Results& r, int threads, bool progress) {
  compute_table3(s.table3, r, threads, progress);
  compute_band(s.band, r, threads, progress);
}

void section_sure(Context& ctx, const Results& r, const SureResults& s) {
  ctx.doc.heading(2, "8. How sure are these numbers");
  ctx.doc.paragraph(
      "The numbers above rest on values the paper does not print and we had to choose. This section runs the "
      "report's cases over those values and says how far the conclusions move.");
  table3_readings(ctx, r, s.table3);
  dlcc_band(ctx, r, s.band);
}

}  // namespace ismc::reproduce
