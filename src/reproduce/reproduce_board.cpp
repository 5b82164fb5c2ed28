// Section 7, "On the board's sensing": every law as the paper's board runs it (ADC counts, a speed estimate)
// at three sample periods, on the two-link Table 3 case and the 6R tracking case. Each variant is a scenario
// read with overrides ("key=value", the syntax of `ismc simulate --set`), so a law or a speed estimator this
// build does not know yet is a cell marked with the reader's message, not a failed report.
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include <fmt/format.h>

#include "reproduce_internal.hpp"

namespace ismc::reproduce {

namespace {

/// A law of the grid: its scenario keyword, the discretisation it runs with ("" = none is set: the law may
/// have no such choice) and, on the two-link case, whether it starts from the SMC file (the laws of the SMC
/// family) or from the ISMC file. The 6R case has one file (ISMC); every other law is derived from it.
struct BoardLaw {
  const char* keyword;
  const char* discretization;
  bool from_smc;
};
constexpr BoardLaw kBoardLaws[] = {
    {"smc", "explicit", true},    {"smc", "implicit", true},    {"bl_smc", "explicit", true},
    {"bl_smc", "implicit", true}, {"ismc", "explicit", false},  {"ismc", "implicit", false},
    {"super_twisting", "", true}, {"adaptive_smc", "", true},
};
constexpr std::size_t kLawsN = sizeof kBoardLaws / sizeof kBoardLaws[0];
constexpr std::size_t kSmcLaw = 0, kIsmcExplicit = 4, kIsmcImplicit = 5;

/// A sensing chain: a label and the override that sets it (the scenario's `sensors` mapping).
struct BoardSensing {
  const char* label;
  const char* short_label;  ///< for the heat map's axis
  const char* override_text;
};
constexpr BoardSensing kSensings[] = {
    {"ideal", "ideal", kIdealSensing},
    {"ADC + difference + 20 Hz low-pass", "ADC+diff+20Hz", kBoardSensing},
    {"ADC + Levant", "ADC+Levant", "sensors={quantize: true, velocity: levant}"},
    {"ADC + alpha-beta", "ADC+alpha-beta", "sensors={quantize: true, velocity: alpha_beta}"},
};
constexpr std::size_t kSensingsN = sizeof kSensings / sizeof kSensings[0];
constexpr std::size_t kIdeal = 0, kBoardDifference = 1;

constexpr double kPeriods[] = {0.001, 0.002, 0.005};
constexpr std::size_t kPeriodsN = sizeof kPeriods / sizeof kPeriods[0];

constexpr const char* kUnavailable = "not available in this build";

std::size_t index_of(std::size_t law, std::size_t sensing, std::size_t period) {
  return (law * kSensingsN + sensing) * kPeriodsN + period;
}

const BoardCell& at(const BoardCase& c, std::size_t law, std::size_t sensing, std::size_t period) {
  return c.cells.at(index_of(law, sensing, period));
}

/// "SMC explicit", "ISMC implicit", "super_twisting" (the registry's label when this build has the law).
std::string law_text(std::size_t law) {
  const BoardLaw& l = kBoardLaws[law];
  ControllerType t{};
  std::string s = find_law(l.keyword, t) ? std::string(law_label(t)) : std::string(l.keyword);
  if (l.discretization[0] != '\0') s += std::string(" ") + l.discretization;
  return s;
}

/// "explicit", "implicit" or "none" (the law has no such choice), read from the run's scenario.
std::string discretization_of(const Scenario& sc) {
  const std::vector<double> v = param_values(sc, "discretization");
  if (v.empty()) return "none";
  const bool implicit = std::all_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  const bool explicit_ = std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
  return implicit ? "implicit" : explicit_ ? "explicit" : values_text(v);
}

double period_ms(std::size_t p) { return kPeriods[p] * 1e3; }

bool completed(const BoardCell& c) { return c.available && c.done && c.result.ok; }
double peak_u1(const BoardCell& c) { return c.result.max_abs_torque(0); }
double peak_u(const BoardCell& c) { return c.result.max_abs_torque.maxCoeff(); }
double chatter_u1(const BoardCell& c) { return c.result.chattering_index(0); }

/// The paper's ordering on one cell pair: the law below SMC in peak torque (largest over the joints) and in
/// the RMS tool error on the path (BoardCell::on_path_rms_error: the maximum there is at least the bound that
/// opens the window, for every law that reaches the path), both runs complete.
bool below_smc(const BoardCell& law, const BoardCell& smc) {
  return completed(law) && completed(smc) && peak_u(law) < peak_u(smc) && law.on_path_rms_error < smc.on_path_rms_error;
}

std::string flag(const BoardCell& law, const BoardCell& smc) {
  if (!law.available || !smc.available) return kUnavailable;
  return below_smc(law, smc) ? "holds" : "fails";
}

std::string status_text(const BoardCell& c) {
  if (!c.available) return kUnavailable;
  if (c.result.ok) return "completed";
  return fmt::format("stopped at t = {:.3f} s ({}{})", c.result.fail_time_s, c.result.status,
                     c.result.fail_quantity.empty() ? "" : ", " + c.result.fail_quantity);
}

/// The number, blank for a cell not run, "never on the path" for an on-path error of a run that never came
/// within the bound (NaN).
Cell num_or_blank(const BoardCell& c, double v, int decimals) {
  if (!c.available) return Cell::str("");
  return std::isnan(v) ? Cell::str("never on the path") : Cell::num(v, decimals);
}

/// The whole grid of a case, one row per cell, exact numbers (data/board_sensing_<case>.csv).
void grid_csv(Context& ctx, const BoardCase& bc, const std::string& rel) {
  Table t;
  t.header = {"case",         "law",          "controller_type",       "discretization",          "sensing",
              "sensing_override", "period_ms", "available",           "status",                  "fail_time_s",
              "peak_u1_Nm",   "peak_u_max_Nm", "chattering_u1_Nm_per_s", "chattering_max_Nm_per_s", "max_error_m",
              "rms_error_m",  "on_path_from_s", "on_path_max_error_m", "on_path_rms_error_m", "gains", "note"};
  for (const BoardCell& c : bc.cells) {
    const bool a = c.available;
    t.rows.push_back({Cell::str(bc.key), Cell::str(law_text(c.law)), Cell::str(c.law_keyword),
                      Cell::str(a ? discretization_of(c.scenario) : kBoardLaws[c.law].discretization),
                      Cell::str(kSensings[c.sensing].label), Cell::str(kSensings[c.sensing].override_text),
                      Cell::num(period_ms(c.period), 0), Cell::str(a ? "yes" : "no"),
                      Cell::str(a ? c.result.status : kUnavailable),
                      a && !c.result.ok ? Cell::num(c.result.fail_time_s, 4) : Cell::str(""),
                      num_or_blank(c, a ? peak_u1(c) : 0.0, 4), num_or_blank(c, a ? peak_u(c) : 0.0, 4),
                      num_or_blank(c, a ? chatter_u1(c) : 0.0, 4),
                      num_or_blank(c, a ? c.result.chattering_index.maxCoeff() : 0.0, 4),
                      num_or_blank(c, c.result.max_ee_error, 6), num_or_blank(c, c.result.rms_ee_error, 6),
                      num_or_blank(c, c.on_path_from_s, 4), num_or_blank(c, c.on_path_max_error, 6),
                      num_or_blank(c, c.on_path_rms_error, 6),
                      Cell::str(a ? gains_text(c.scenario) : ""), Cell::str(a ? "" : c.error)});
  }
  ctx.csv(rel, t.csv());
}

/// Laws x sensing, the three periods side by side (the report's table of a case).
void grid_table(Context& ctx, const BoardCase& bc) {
  Table t;
  t.header = {"law", "sensing"};
  for (std::size_t p = 0; p < kPeriodsN; ++p) {
    t.header.push_back(fmt::format("max abs u1 (N m), {:g} ms", period_ms(p)));
    t.header.push_back(fmt::format("chattering u1 (N m/s), {:g} ms", period_ms(p)));
    t.header.push_back(fmt::format("max error on path (mm), {:g} ms", period_ms(p)));
  }
  t.header.push_back("runs");
  for (std::size_t l = 0; l < kLawsN; ++l)
    for (std::size_t s = 0; s < kSensingsN; ++s) {
      std::vector<Cell> row = {Cell::str(law_text(l)), Cell::str(kSensings[s].label)};
      std::string runs;
      for (std::size_t p = 0; p < kPeriodsN; ++p) {
        const BoardCell& c = at(bc, l, s, p);
        row.push_back(num_or_blank(c, c.available ? peak_u1(c) : 0.0, 2));
        row.push_back(num_or_blank(c, c.available ? chatter_u1(c) : 0.0, 1));
        row.push_back(num_or_blank(c, c.on_path_max_error * 1e3, 3));
        if (c.available && !c.result.ok)
          runs += fmt::format("{}{:g} ms: {}", runs.empty() ? "" : "; ", period_ms(p), status_text(c));
      }
      const bool any = at(bc, l, s, 0).available || at(bc, l, s, 1).available || at(bc, l, s, 2).available;
      row.push_back(Cell::str(!any ? kUnavailable : runs.empty() ? "completed" : runs));
      t.rows.push_back(std::move(row));
    }
  ctx.table(fmt::format("On the board's sensing, {}: peak torque of joint 1, chattering index of u1 (whole run) and "
                        "largest tool error on the path (from the first sample within {:g} mm of it) of every law, "
                        "sensing and period (the whole grid, with the peak over all joints, the whole-run and RMS "
                        "errors and the gains of each run: `data/board_sensing_{}.csv`)",
                        bc.title, kTrackBound_m * 1e3, bc.key),
            t, fmt::format("data/board_sensing_{}_table.csv", bc.key));
}

/// log10 of the chattering of u1, laws x sensing, one panel per period.
void heat_map(Context& ctx, const BoardCase& bc, const std::vector<double>& crit) {
  Columns cols;
  std::vector<double> law_i, sensing_i, period_i, value, available, done;
  double lo = INFINITY, hi = -INFINITY;
  for (const BoardCell& c : bc.cells) {
    law_i.push_back(static_cast<double>(c.law));
    sensing_i.push_back(static_cast<double>(c.sensing));
    period_i.push_back(static_cast<double>(c.period));
    const double v = c.available ? std::log10(std::max(chatter_u1(c), 1e-3)) : 0.0;
    if (c.available) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    value.push_back(v);
    available.push_back(c.available ? 1.0 : 0.0);
    done.push_back(completed(c) ? 1.0 : 0.0);
  }
  if (!(lo <= hi)) lo = 0.0, hi = 1.0;
  lo = std::floor(lo);
  hi = std::max(std::ceil(hi), lo + 1.0);
  cols.add("law_index", law_i);
  cols.add("sensing_index", sensing_i);
  cols.add("period_index", period_i);
  cols.add("log10_chattering_u1", value);
  cols.add("available", available);
  cols.add("completed", done);
  const std::string csv = fmt::format("data/board_sensing_{}_heatmap.csv", bc.key);
  ctx.csv(csv, cols.csv());

  std::string xtics = "set xtics (", ytics = "set ytics (";
  for (std::size_t s = 0; s < kSensingsN; ++s) xtics += fmt::format("{}'{}' {}", s ? ", " : "", kSensings[s].short_label, s);
  for (std::size_t l = 0; l < kLawsN; ++l) {
    std::string name = law_text(l);
    std::replace(name.begin(), name.end(), '_', ' ');  // '_' is a subscript in gnuplot's enhanced text
    ytics += fmt::format("{}'{}' {}", l ? ", " : "", name, l);
  }
  const std::string extra = fmt::format(
      "unset grid\nunset mxtics\nunset mytics\n{}) rotate by -25 font ',9'\n{}) font ',9'\nset xrange [-0.5:{}]\n"
      "set yrange [{}:-0.5]\nset cbrange [{}:{}]\nset cblabel 'log10 chattering of u1 (N m/s)'\n"
      "set palette defined (0 '#2166ac', 0.5 '#f7f7f7', 1 '#b2182b')\nset format y '%g'",
      xtics, ytics, kSensingsN - 0.5, kLawsN - 0.5, lo, hi);
  Figure f;
  f.png = fmt::format("figures/board_sensing_{}.png", bc.key);
  f.width = 1500;
  f.height = 560;
  f.cols = static_cast<int>(kPeriodsN);
  f.title = fmt::format("Chattering of u1 on the board's sensing, {}", bc.title);
  for (std::size_t p = 0; p < kPeriodsN; ++p) {
    f.panels.push_back(heat_map_panel(
        fmt::format("T = {:g} ms, T (f_b/eps + gamma) = {:.2f}", period_ms(p), crit[p]), "sensing", extra, csv,
        fmt::format("(($3=={} && $5>0) ? $2 : 1/0):1:(0.5):(0.5):4", p),
        fmt::format("($3=={} ? $2 : 1/0):1:($5>0 ? sprintf('%.1f%s', $4, $6>0 ? '' : ' x') : 'n/a')", p), ",9"));
  }
  ctx.figure(f,
             fmt::format("Ours: log10 of the chattering index of u1 (total variation of the command per second, "
                         "N m/s) of every law (rows) and sensing (columns), one panel per sample period, {}; "
                         "\"x\" marks a run that stopped before its end, \"n/a\" a law or estimator {}. Above each "
                         "panel, T (f_b/eps + gamma) of the ISMC scenario's gains (largest over the joints): the "
                         "explicit ISMC loop overshoots its surface every sample above 2.",
                         bc.title, kUnavailable),
             csv);
}

/// The largest f_b/eps + gamma over the joints of an ISMC scenario (1/s); NaN if the law is not ISMC.
double ismc_slope(const Scenario& sc) {
  const std::vector<double> fb = param_values(sc, "f_b"), eps = param_values(sc, "eps"),
                            gamma = param_values(sc, "gamma");
  if (sc.controller != ControllerType::ismc || fb.size() != eps.size() || fb.size() != gamma.size() || fb.empty())
    return std::nan("");
  double m = 0.0;
  for (std::size_t j = 0; j < fb.size(); ++j) m = std::max(m, fb[j] / eps[j] + gamma[j]);
  return m;
}

std::string mm(double m) { return fmt::format("{:.3g} mm", m * 1e3); }
std::string nm(double v) { return fmt::format("{:.3g} N m", v); }
std::string nms(double v) { return fmt::format("{:.3g} N m/s", v); }

/// "peak |u1| 2.01 N m, chattering of u1 0.93 N m/s, largest error 0.025 mm" or why there is no number.
std::string cell_text(const BoardCell& c) {
  if (!c.available) return kUnavailable;
  std::string s = fmt::format("peak |u1| {}, chattering of u1 {}, largest error on the path {} (RMS {})",
                              nm(peak_u1(c)), nms(chatter_u1(c)), mm(c.on_path_max_error), mm(c.on_path_rms_error));
  if (c.on_path_from_s > 0.0) s += fmt::format(" (from t = {:.3f} s; whole run {})", c.on_path_from_s, mm(c.result.max_ee_error));
  if (!c.result.ok) s += fmt::format(" (stopped at t = {:.3f} s, {})", c.result.fail_time_s, c.result.status);
  return s;
}

void intro(Document& doc, const Results& r) {
  std::size_t total = 0, ran = 0;
  for (const BoardCase& bc : r.board)
    for (const BoardCell& c : bc.cells) {
      ++total;
      ran += c.available ? 1 : 0;
    }
  std::string sensing;
  for (std::size_t s = 0; s < kSensingsN; ++s) {
    const BoardCell* c = nullptr;
    for (const BoardCell& x : r.board.front().cells)
      if (x.sensing == s && x.available && c == nullptr) c = &x;
    sensing += fmt::format("{}{} (`{}`: {})", s ? "; " : "", kSensings[s].label, kSensings[s].override_text,
                           c != nullptr ? sensors_text(c->scenario) : std::string(kUnavailable));
  }
  std::string periods;
  for (std::size_t p = 0; p < kPeriodsN; ++p) periods += fmt::format("{}{:g} ms", p ? ", " : "", period_ms(p));
  doc.paragraph(fmt::format(
      "The paper's claim is about its board (the paper's Section 5.2: an LPC1768 reads the joints' potentiometers "
      "through its 12-bit ADC and differences the angles for speed): there ISMC removes the chattering of SMC. "
      "Table 3 (section 2) is computed with ideal sensors and stays as it is. Here every law runs the way the "
      "board senses, through the simulator's board-sensing chain (the sample pipeline the firmware runs): "
      "sensing {}; sample periods T = {} (`sim.period`), everything else of each scenario unchanged. Each "
      "variant is the scenario file read with these overrides (the syntax of `ismc simulate FILE --set "
      "KEY=VALUE`); a law or a speed estimator this build's reader refuses is marked \"{}\" with the reader's "
      "message (in the CSV's note column). {} runs, {} of them available in this build, took {:.1f} s on {} "
      "worker threads.",
      sensing, periods, kUnavailable, total, ran, r.board_s, r.threads));
}

void gains_bullets(Document& doc, const BoardCase& bc) {
  std::vector<std::string> items;
  for (std::size_t l = 0; l < kLawsN; ++l) {
    const BoardCell& c = at(bc, l, kIdeal, 0);
    if (!c.available) {
      items.push_back(fmt::format("{}: {} ({})", law_text(l), kUnavailable, c.error));
      continue;
    }
    const std::string from = fs::path(c.file).filename().string();
    std::string kept;
    for (const std::string& k : c.kept) kept += (kept.empty() ? "" : ", ") + k;
    const std::string how =
        !c.law_changed ? fmt::format("the law of `{}`", from)
                       : fmt::format("from `{}`, keeping {} of its {} and taking the law's defaults for the rest",
                                     from, kept.empty() ? std::string("no parameter") : kept, c.file_law_label);
    items.push_back(fmt::format("{}: {}; ran with {}", law_text(l), how, gains_text(c.scenario)));
  }
  doc.paragraph(fmt::format("Gains on {} (the same at every sensing and period; the overrides add the "
                            "discretisation):",
                            bc.title));
  doc.bullets(std::move(items));
}

/// SMC, ISMC explicit and ISMC implicit against SMC, per case, sensing and period.
void ordering_table(Context& ctx, const Results& r) {
  Table t;
  t.header = {"case",
              "sensing",
              "period (ms)",
              "SMC peak abs u (N m)",
              "SMC RMS error on path (mm)",
              "ISMC explicit peak abs u (N m)",
              "ISMC explicit RMS error on path (mm)",
              "ISMC explicit below SMC",
              "ISMC implicit peak abs u (N m)",
              "ISMC implicit RMS error on path (mm)",
              "ISMC implicit below SMC"};
  for (const BoardCase& bc : r.board)
    for (std::size_t s = 0; s < kSensingsN; ++s)
      for (std::size_t p = 0; p < kPeriodsN; ++p) {
        const BoardCell& smc = at(bc, kSmcLaw, s, p);
        const BoardCell& ex = at(bc, kIsmcExplicit, s, p);
        const BoardCell& im = at(bc, kIsmcImplicit, s, p);
        const auto pk = [](const BoardCell& c) { return num_or_blank(c, c.available ? peak_u(c) : 0.0, 2); };
        const auto er = [](const BoardCell& c) { return num_or_blank(c, c.on_path_rms_error * 1e3, 3); };
        t.rows.push_back({Cell::str(bc.key), Cell::str(kSensings[s].label), Cell::num(period_ms(p), 0), pk(smc),
                          er(smc), pk(ex), er(ex), Cell::str(flag(ex, smc)), pk(im), er(im),
                          Cell::str(flag(im, smc))});
      }
  ctx.table(fmt::format("The paper's ordering on the board's sensing: ISMC below SMC in peak torque (largest over the "
                        "joints, whole run) and in the RMS tool error on the path (from the first sample within "
                        "{:g} mm of it, each run from its own entry), both runs complete (\"holds\"), else \"fails\"",
                        kTrackBound_m * 1e3),
            t, "data/board_sensing_ordering.csv");
}

std::string list_text(const std::vector<std::string>& v) {
  if (v.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? " and " : ", ") + v[i];
  return s;
}

void reading(Document& doc, const Results& r, const std::vector<std::vector<double>>& crit,
             const std::vector<double>& slope) {
  // 1. The board against the ideal sensors, at the scenarios' own period.
  std::vector<std::string> board;
  for (const BoardCase& bc : r.board) {
    const BoardCell& smc_i = at(bc, kSmcLaw, kIdeal, 0);
    const BoardCell& smc_b = at(bc, kSmcLaw, kBoardDifference, 0);
    const BoardCell& ex_i = at(bc, kIsmcExplicit, kIdeal, 0);
    const BoardCell& ex_b = at(bc, kIsmcExplicit, kBoardDifference, 0);
    const BoardCell& im_b = at(bc, kIsmcImplicit, kBoardDifference, 0);
    board.push_back(fmt::format(
        "{}, T = {:g} ms, from ideal sensing to {}: ISMC explicit from {} to {}; SMC from {} to {}; ISMC implicit on "
        "the board: {}. The paper's ordering (ISMC below SMC) {} with ideal sensors and {} on the board "
        "(explicit ISMC; implicit: {}).",
        bc.title, period_ms(0), kSensings[kBoardDifference].label, cell_text(ex_i), cell_text(ex_b), cell_text(smc_i),
        cell_text(smc_b), cell_text(im_b), flag(ex_i, smc_i), flag(ex_b, smc_b), flag(im_b, smc_b)));
  }
  doc.paragraph("What changes on the board (Table 3 of section 2 is the ideal-sensor row of this grid's two-link "
                "case at 1 ms):");
  doc.bullets(board);

  // 2. Which laws keep ISMC's advantage over SMC on the board's sensing.
  std::vector<std::string> keep;
  for (const BoardCase& bc : r.board)
    for (std::size_t s = 0; s < kSensingsN; ++s) {
      std::string per;
      bool any = false;
      for (std::size_t p = 0; p < kPeriodsN; ++p) {
        const BoardCell& smc = at(bc, kSmcLaw, s, p);
        std::vector<std::string> laws;
        bool avail = smc.available;
        for (std::size_t l = 0; l < kLawsN; ++l) {
          if (l == kSmcLaw) continue;
          if (below_smc(at(bc, l, s, p), smc)) laws.push_back(law_text(l));
        }
        if (!avail) continue;
        any = true;
        per += fmt::format("{}{:g} ms: {}", per.empty() ? "" : "; ", period_ms(p), list_text(laws));
      }
      keep.push_back(fmt::format("{}, {}: {}", bc.title, kSensings[s].label,
                                 any ? per : std::string(kUnavailable)));
    }
  doc.paragraph("The laws below SMC (explicit) in both peak torque (largest over the joints) and RMS tool error on "
                "the path, runs complete, i.e. the laws that keep the advantage the paper claims for ISMC:");
  doc.bullets(keep);

  // 3. Where the explicit law becomes unstable.
  std::vector<std::string> stab;
  for (std::size_t k = 0; k < r.board.size(); ++k) {
    const BoardCase& bc = r.board[k];
    std::string per, measured;
    for (std::size_t p = 0; p < kPeriodsN; ++p) {
      per += fmt::format("{}{:.2f} at {:g} ms ({})", p ? ", " : "", crit[k][p], period_ms(p),
                         crit[k][p] > 2.0 ? "above 2" : "below 2");
      const BoardCell& ex = at(bc, kIsmcExplicit, kIdeal, p);
      const BoardCell& im = at(bc, kIsmcImplicit, kIdeal, p);
      const BoardCell& exb = at(bc, kIsmcExplicit, kBoardDifference, p);
      const BoardCell& imb = at(bc, kIsmcImplicit, kBoardDifference, p);
      const auto ch = [](const BoardCell& c) { return c.available ? nms(chatter_u1(c)) : std::string(kUnavailable); };
      measured += fmt::format("{}{:g} ms: {} explicit, {} implicit (ideal), {} and {} ({})", p ? "; " : "",
                              period_ms(p), ch(ex), ch(im), ch(exb), ch(imb), kSensings[kBoardDifference].label);
    }
    stab.push_back(fmt::format(
        "{}: the ISMC scenario's largest f_b/eps + gamma is {:.4g} 1/s, so the explicit law overshoots its surface "
        "every sample for T above {:.3g} ms; T (f_b/eps + gamma) is {}. Measured chattering of u1, {}.",
        bc.title, slope[k], 2e3 / slope[k], per, measured));
  }
  doc.paragraph("Where the explicit ISMC becomes unstable in sampling (T (f_b/eps + gamma) against 2, "
                "docs/controllers.md \"Implicit discretisation\"), computed from the scenarios' gains, and what the "
                "runs show:");
  doc.bullets(stab);
}

/// The cell's on-path error from its trace (see BoardCell).
void on_path_error(BoardCell& c, const Trace& trace) {
  const std::span<const double> t = trace.column("t"), x = trace.column("ee_x"), y = trace.column("ee_y"),
                                z = trace.column("ee_z"), xd = trace.column("ee_x_des"),
                                yd = trace.column("ee_y_des"), zd = trace.column("ee_z_des");
  double worst = 0.0, sq = 0.0;
  std::size_t n = 0;
  bool on = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double e = std::sqrt((x[i] - xd[i]) * (x[i] - xd[i]) + (y[i] - yd[i]) * (y[i] - yd[i]) +
                               (z[i] - zd[i]) * (z[i] - zd[i]));
    if (!on && e <= kTrackBound_m) {
      on = true;
      c.on_path_from_s = t[i];
    }
    if (!on) continue;
    worst = std::max(worst, e);
    sq += e * e;
    ++n;
  }
  c.on_path_max_error = on ? worst : std::nan("");
  c.on_path_rms_error = on ? std::sqrt(sq / static_cast<double>(n)) : std::nan("");
  if (!on) c.on_path_from_s = std::nan("");
}

}  // namespace

void plan_board(Results& r) {
  struct CaseFiles {
    const char* key;
    const char* title;
    const Scenario* smc;
    const Scenario* ismc;
  };
  const CaseFiles cases[] = {{"two_link", "the two-link Table 3 case", &r.tl_smc_file, &r.tl_ismc_file},
                             {"iust6r_track", "the 6R tracking case", &r.track_file, &r.track_file}};
  r.board.clear();
  for (const CaseFiles& cf : cases) {
    BoardCase bc;
    bc.key = cf.key;
    bc.title = cf.title;
    bc.ismc_slope = ismc_slope(*cf.ismc);
    for (std::size_t l = 0; l < kLawsN; ++l)
      for (std::size_t s = 0; s < kSensingsN; ++s)
        for (std::size_t p = 0; p < kPeriodsN; ++p) {
          BoardCell c;
          c.law = l;
          c.sensing = s;
          c.period = p;
          c.file = kBoardLaws[l].from_smc ? cf.smc->source : cf.ismc->source;
          c.law_keyword = kBoardLaws[l].keyword;
          c.overrides = {kSensings[s].override_text, fmt::format("sim.period={}", kPeriods[p])};
          if (kBoardLaws[l].discretization[0] != '\0')
            c.overrides.push_back(std::string("controller.discretization=") + kBoardLaws[l].discretization);
          bc.cells.push_back(std::move(c));
        }
    r.board.push_back(std::move(bc));
  }
}

void run_board_cell(BoardCell& c, Trace& trace) {
  try {
    Scenario sc = load_scenario(c.file, c.overrides);
    ControllerType t{};
    if (!find_law(c.law_keyword, t)) {
      // The reader's own word on the keyword: the file with only its law changed.
      (void)load_scenario(c.file, {"controller.type=" + c.law_keyword});
      throw std::runtime_error("controller.type: " + c.law_keyword + " is not a law of this build");
    }
    // Another law than the file's keeps the parameters it shares with it, as section 5 does.
    if (t != sc.controller) {
      c.law_changed = true;
      c.file_law_label = law_label(sc.controller);
      sc = with_controller(sc, t, &c.kept);
    }
    c.scenario = std::move(sc);
    c.available = true;
    c.result = run_scenario(c.scenario, &trace);
    on_path_error(c, trace);
  } catch (const std::exception& e) {
    c.available = false;
    c.error = e.what();
  }
  c.done = true;
}

void section_board(Context& ctx, const Results& r) {
  Document& doc = ctx.doc;
  doc.heading(2, "7. On the board's sensing: every law with ADC counts and estimated speeds");
  if (r.board.empty()) return;
  intro(doc, r);
  std::vector<std::vector<double>> crit;
  std::vector<double> slope;
  for (const BoardCase& bc : r.board) {
    slope.push_back(bc.ismc_slope);
    std::vector<double> c;
    for (std::size_t p = 0; p < kPeriodsN; ++p) c.push_back(kPeriods[p] * slope.back());
    crit.push_back(c);
  }
  for (std::size_t k = 0; k < r.board.size(); ++k) {
    const BoardCase& bc = r.board[k];
    doc.heading(3, fmt::format("7.{} {}", k + 1, bc.title));
    gains_bullets(doc, bc);
    grid_csv(ctx, bc, fmt::format("data/board_sensing_{}.csv", bc.key));
    grid_table(ctx, bc);
    heat_map(ctx, bc, crit[k]);
  }
  doc.heading(3, fmt::format("7.{} The paper's ordering, and where it holds", r.board.size() + 1));
  ordering_table(ctx, r);
  reading(doc, r, crit, slope);
}

}  // namespace ismc::reproduce
