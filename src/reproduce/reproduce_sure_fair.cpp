// Section 8.3 of `ismc reproduce`, "Every law with tuned gains": the per-law tables of sections 5 and 7 run each
// law with the gains it starts from, so they compare defaults as much as laws. Here every law of the registry
// runs the two-link Table 3 case on ideal and on the board's sensing with its gains tuned by the tune library
// (campaign/tune.hpp, docs/tune.md) under one chattering budget, beside its starting gains, with the tracking
// DLCC of Section 4 for both gain sets.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "ismc/io/yaml_util.hpp"
#include "ismc/run/parallel.hpp"
#include "reproduce_fair.hpp"

namespace ismc::reproduce {

namespace {

using Clock = std::chrono::steady_clock;

// ---- the section's choices ---------------------------------------------------------------------------------

/// The one budget of every law: each joint's chattering index (total variation of the command per second,
/// sim/metrics.hpp) at most this, and no command at or beyond an eq. (4.1) bound (tune's torque_bounds).
constexpr double kChatteringBudget_Nm_s = 2000.0;
/// The objective, minimised: the RMS tool position error over the run (m).
constexpr const char* kObjective = "rms_ee_error";
/// Closed-loop evaluations per tuning, the start included (NLopt COBYLA may stop earlier on its step tolerance).
constexpr int kMaxEvals = 100;
/// The search's seed (COBYLA is deterministic; the seed is given for the record).
constexpr unsigned long kSeed = 1;

/// Ideal sensing, and the paper's board as section 7 models it (its "ADC + difference + 20 Hz low-pass": the
/// 12-bit ADC and the difference of the angles over the period, low-passed), the two sensings of 8.1.
struct Sensing {
  const char* label;
  const char* override_text;
};
constexpr Sensing kSensings[] = {
    {"ideal", kIdealSensing},
    {"board", kBoardSensing},
};
constexpr std::size_t kSensingsN = sizeof kSensings / sizeof kSensings[0];

/// The tracking DLCC of both gain sets: Section 4's criterion as section 5 runs it on the 6R (the path bound
/// kTrackBound_m from t = 0, the arm starting on the path; eq. (4.1) torque bounds from t = 0), with a coarser
/// scan reaching farther (the two-link arm carries tens of kilograms) so that the 28 searches stay within the
/// section's time.
DlccOptions fair_dlcc_options() {
  DlccOptions o = dlcc_options(DlccCriterion::tracking, false);
  o.step_kg = 2.0;
  o.tolerance_kg = 0.05;
  o.max_kg = 100.0;  // ISMC with the file's gains carries about 39 kg on ideal sensing
  return o;
}

// ---- the runs ------------------------------------------------------------------------------------------------

/// The numeric parameters of the law that the tuning moves: every numeric row of its table whose starting value
/// is positive. A term a zero switches off (SMC's eta, super-twisting's delta, ...) stays off: tuning it on would
/// change the law, not its gains.
std::vector<std::string> tuned_params(const Scenario& sc, std::vector<std::string>* off) {
  TuneOptions all;
  std::vector<std::string> names;
  for (const TuneVariable& v : tune_variables(sc, all)) {
    if (v.start > 0.0)
      names.push_back(v.param);
    else if (off != nullptr)
      off->push_back(v.param);
  }
  return names;
}

TuneOptions fair_tune_options(const Scenario& sc) {
  TuneOptions o;
  o.objective = kObjective;
  o.budgets = {TuneBudget{"chattering_index", kChatteringBudget_Nm_s}, TuneBudget{"torque_bounds", 0.0}};
  o.params = tuned_params(sc, nullptr);
  o.max_evals = kMaxEvals;
  o.seed = kSeed;
  o.algorithm = "cobyla";
  o.threads = 1;  // the tunings run side by side
  return o;
}

/// Builds the row's scenario: the ISMC file read with the sensing's override, the law set by with_controller().
/// Never throws: a refusal leaves available false with the message (the file named by its name only).
void plan_row(FairRow& row, const Results& r) {
  const std::string file = r.tl_ismc_file.source;
  try {
    const Scenario sc = load_scenario(file, {kSensings[row.sensing].override_text});
    row.start = with_controller(sc, kLaws[row.law].type, &row.kept);
    row.options = fair_tune_options(row.start);
    row.available = true;
  } catch (const std::exception& e) {
    row.available = false;
    row.error = e.what();
    const std::string name = fs::path(file).filename().string();
    for (std::size_t at = row.error.find(file); at != std::string::npos; at = row.error.find(file, at + name.size()))
      row.error.replace(at, file.size(), name);
  }
  row.dlcc_default.controller = row.dlcc_tuned.controller = kLaws[row.law].type;
  row.dlcc_default.options = row.dlcc_tuned.options = fair_dlcc_options();
}

void run_tune(FairRow& row) {
  if (!row.available) return;
  try {
    row.tune = tune(row.start, {}, row.options);
    row.tuned = !row.tune.history.empty();
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    row.tuned = false;
    row.error = e.what();
  }
}

Scenario tuned_scenario(const FairRow& row) {
  return with_gains(row.start, row.tune.variables, row.best_eval().x);
}

}  // namespace

void compute_fair(FairResults& f, const Results& r, int threads, bool progress) {
  const auto t0 = Clock::now();
  f.rows.clear();
  for (std::size_t l = 0; l < kLawCount; ++l)
    for (std::size_t s = 0; s < kSensingsN; ++s) {
      FairRow row;
      row.law = l;
      row.sensing = s;
      plan_row(row, r);
      f.rows.push_back(std::move(row));
    }
  const auto show = [&](const char* what) {
    return [what](std::size_t done, std::size_t total, std::size_t) {
      std::fprintf(stderr, "\rreproduce: %3zu/%zu %-60.60s", done, total, what);
      std::fflush(stderr);
    };
  };
  // Every tuning and every default-gain search side by side, each on one thread; then the tuned gains' searches.
  run_parallel(
      2 * f.rows.size(), threads,
      [&](std::size_t k, int) {
        FairRow& row = f.rows[k / 2];
        if (k % 2 == 0)
          run_tune(row);
        else if (row.available)
          compute_dlcc(row.dlcc_default, row.start);
      },
      progress ? ParallelProgress(show("every law with tuned gains")) : ParallelProgress());
  run_parallel(
      f.rows.size(), threads,
      [&](std::size_t k, int) {
        FairRow& row = f.rows[k];
        if (row.has_best()) compute_dlcc(row.dlcc_tuned, tuned_scenario(row));
      },
      progress ? ParallelProgress(show("every law with tuned gains: DLCC")) : ParallelProgress());
  if (progress) std::fprintf(stderr, "\r%-80s\r", "");
  f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

namespace {

// ---- the text, the table and the data ------------------------------------------------------------------------

const char* label(const FairRow& row) { return kLaws[row.law].label; }

double max_chattering(const ScenarioResult& r) { return r.chattering_index.size() ? r.chattering_index.maxCoeff() : 0.0; }
double max_saturated(const ScenarioResult& r) { return r.saturated_fraction.size() ? r.saturated_fraction.maxCoeff() : 0.0; }

/// "lambda 6.749, f_b 29.24" (4 significant digits), or exact ("lambda=6.7491...; f_b=...") for the data.
std::string gains_of(const FairRow& row, const std::vector<double>& x, bool exact) {
  std::string s;
  for (std::size_t i = 0; i < row.tune.variables.size(); ++i) {
    const std::string v = exact ? yaml::format_number(x[i]) : fmt::format("{:.4g}", x[i]);
    s += fmt::format("{}{}{}{}", i ? (exact ? "; " : ", ") : "", row.tune.variables[i].name, exact ? "=" : " ", v);
  }
  return s;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// The `ismc simulate examples/two_link_table3_ismc.yaml --set ...` overrides that give the tuned row's run:
/// the sensing and the tuned gains. For a law other than the file's the type is set too, and the file's
/// parameters the law does not take are not in the scenario the reader builds; the data give them for the
/// file's law only (empty otherwise).
std::string resimulate_overrides(const FairRow& row, const Results& r) {
  if (!row.has_best() || kLaws[row.law].type != r.tl_ismc_file.controller) return "";
  std::vector<std::string> o = {kSensings[row.sensing].override_text};
  for (const std::string& g : gain_overrides(row.start, row.tune.variables, row.best_eval().x)) o.push_back(g);
  return joined(o, "; ");
}

bool eval_ok(const TuneEval& e) { return e.status == "ok"; }

Cell mm(const TuneEval& e, double v) { return eval_ok(e) ? Cell::num(v * 1e3, 3) : Cell::str(e.status); }
Cell chatter(const TuneEval& e) { return eval_ok(e) ? Cell::num(max_chattering(e.nominal), 1) : Cell::str(""); }
Cell kg_cell(const DlccOutcome& o, bool ran) {
  if (!ran) return Cell::str("");
  if (!o.computed) return Cell::str("not computed");
  if (!o.result.bracketed) return Cell::str(fmt::format("> {:.1f}", o.options.max_kg));
  if (o.result.zero_payload_fails) return Cell::str("none: fails at 0 kg");
  return Cell::num(o.result.dlcc_kg, 2);
}
std::string yes_no(bool b) { return b ? "yes" : "no"; }
std::string capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

/// The table of the report (data/sure_fair_table.csv).
void fair_table(Context& ctx, const FairResults& f) {
  Table t;
  t.header = {"law",
              "sensing",
              "default: max error (mm)",
              "default: RMS error (mm)",
              "default: max chattering (N m/s)",
              "default: meets the budget",
              "tuned gains",
              "tuned: max error (mm)",
              "tuned: RMS error (mm)",
              "tuned: max chattering (N m/s)",
              "tuned: meets the budget",
              "evaluations",
              "tracking DLCC, default (kg)",
              "tracking DLCC, tuned (kg)"};
  for (const FairRow& row : f.rows) {
    std::vector<Cell> cells = {Cell::str(label(row)), Cell::str(kSensings[row.sensing].label)};
    if (!row.tuned) {
      cells.push_back(Cell::str(row.available ? "tuning failed" : "not available"));
      while (cells.size() < t.header.size()) cells.push_back(Cell::str(""));
      t.rows.push_back(std::move(cells));
      continue;
    }
    const TuneEval& d = row.start_eval();
    cells.push_back(mm(d, d.nominal.max_ee_error));
    cells.push_back(mm(d, d.nominal.rms_ee_error));
    cells.push_back(chatter(d));
    cells.push_back(Cell::str(yes_no(d.feasible)));
    if (row.has_best()) {
      const TuneEval& b = row.best_eval();
      cells.push_back(Cell::str(gains_of(row, b.x, false)));
      cells.push_back(mm(b, b.nominal.max_ee_error));
      cells.push_back(mm(b, b.nominal.rms_ee_error));
      cells.push_back(chatter(b));
      cells.push_back(Cell::str("yes"));
    } else {
      cells.push_back(Cell::str("none meets the budget"));
      for (int i = 0; i < 3; ++i) cells.push_back(Cell::str(""));
      cells.push_back(Cell::str("no"));
    }
    cells.push_back(Cell::num(static_cast<double>(row.tune.history.size()), 0));
    cells.push_back(kg_cell(row.dlcc_default, true));
    cells.push_back(kg_cell(row.dlcc_tuned, row.has_best()));
    t.rows.push_back(std::move(cells));
  }
  ctx.table(fmt::format("Every law with tuned gains, two-link Table 3 case: the starting (default) gains and the gains "
                        "tuned to the smallest RMS tool error with every joint's chattering index at most {:g} N m/s "
                        "and no command at an eq. (4.1) bound (at most {} evaluations); maximum and RMS tool error "
                        "and the largest chattering index over the joints, over the whole run; the tracking DLCC of "
                        "both gain sets",
                        kChatteringBudget_Nm_s, kMaxEvals),
            t, "data/sure_fair_table.csv");
}

/// Every row with exact numbers, the gains, the searches' details and the overrides (data/sure_fair_laws.csv).
void fair_csv(Context& ctx, const Results& r, const FairResults& f) {
  Table t;
  t.header = {"law", "controller_type", "sensing", "sensing_override", "kept_from_file", "tuned_params",
              "default_gains", "default_status", "default_max_error_m", "default_rms_error_m",
              "default_max_chattering_Nm_per_s", "default_max_saturated_fraction", "default_meets_budget",
              "tuned_gains", "best_eval", "tuned_max_error_m", "tuned_rms_error_m", "tuned_max_chattering_Nm_per_s",
              "tuned_max_saturated_fraction", "tuned_meets_budget", "evaluations", "nlopt_result",
              "dlcc_default_kg", "dlcc_default_binding", "dlcc_default_runs", "dlcc_tuned_kg", "dlcc_tuned_binding",
              "dlcc_tuned_runs", "resimulate_overrides", "note"};
  const auto num_or = [](bool ok, double v) { return ok ? Cell::num(v, 6) : Cell::str(""); };
  const auto dlcc_cells = [](std::vector<Cell>& c, const DlccOutcome& o, bool ran) {
    const bool n = ran && o.computed && o.result.bracketed && !o.result.zero_payload_fails;
    c.push_back(n ? Cell::num(o.result.dlcc_kg, 6) : Cell::str(ran ? dlcc_text(o) : ""));
    c.push_back(Cell::str(ran ? binding_text(o) : ""));
    c.push_back(ran && o.computed ? Cell::num(o.result.iterations, 0) : Cell::str(""));
  };
  for (const FairRow& row : f.rows) {
    std::vector<Cell> c = {Cell::str(label(row)), Cell::str(kLaws[row.law].keyword),
                           Cell::str(kSensings[row.sensing].label), Cell::str(kSensings[row.sensing].override_text),
                           Cell::str(joined(row.kept, "; ")), Cell::str(joined(row.options.params, "; "))};
    const bool tuned = row.tuned;
    const TuneEval* d = tuned ? &row.start_eval() : nullptr;
    const TuneEval* b = row.has_best() ? &row.best_eval() : nullptr;
    const bool dok = d != nullptr && eval_ok(*d), bok = b != nullptr;
    c.push_back(Cell::str(d ? gains_of(row, d->x, true) : ""));
    c.push_back(Cell::str(d ? d->status : ""));
    c.push_back(num_or(dok, dok ? d->nominal.max_ee_error : 0.0));
    c.push_back(num_or(dok, dok ? d->nominal.rms_ee_error : 0.0));
    c.push_back(num_or(dok, dok ? max_chattering(d->nominal) : 0.0));
    c.push_back(num_or(dok, dok ? max_saturated(d->nominal) : 0.0));
    c.push_back(Cell::str(d ? yes_no(d->feasible) : ""));
    c.push_back(Cell::str(b ? gains_of(row, b->x, true) : ""));
    c.push_back(b ? Cell::num(b->eval, 0) : Cell::str(""));
    c.push_back(num_or(bok, bok ? b->nominal.max_ee_error : 0.0));
    c.push_back(num_or(bok, bok ? b->nominal.rms_ee_error : 0.0));
    c.push_back(num_or(bok, bok ? max_chattering(b->nominal) : 0.0));
    c.push_back(num_or(bok, bok ? max_saturated(b->nominal) : 0.0));
    c.push_back(Cell::str(tuned ? yes_no(bok) : ""));
    c.push_back(tuned ? Cell::num(static_cast<double>(row.tune.history.size()), 0) : Cell::str(""));
    c.push_back(Cell::str(tuned ? row.tune.nlopt_result : ""));
    dlcc_cells(c, row.dlcc_default, row.available);
    dlcc_cells(c, row.dlcc_tuned, bok);
    c.push_back(Cell::str(resimulate_overrides(row, r)));
    c.push_back(Cell::str(row.error));
    t.rows.push_back(std::move(c));
  }
  ctx.csv("data/sure_fair_laws.csv", t.csv());
}

/// "SMC (0.123 mm), ISMC (0.456 mm) and PD (...)".
std::string ranking_text(const std::vector<const FairRow*>& rows) {
  std::string s;
  for (std::size_t i = 0; i < rows.size(); ++i)
    s += fmt::format("{}{} ({:.3g} mm)", i == 0 ? "" : i + 1 == rows.size() ? " and " : ", ", label(*rows[i]),
                     rows[i]->best_eval().nominal.rms_ee_error * 1e3);
  return s;
}

std::string list_text(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? " and " : ", ") + v[i];
  return s;
}

/// The evaluation of a tuning that came nearest to the budget: the smallest chattering among the completed runs
/// with no command at a bound, else among all completed runs.
const TuneEval* nearest(const FairRow& row) {
  const TuneEval* best = nullptr;
  bool best_bounded = false;
  for (const TuneEval& e : row.tune.history) {
    if (!eval_ok(e)) continue;
    const bool bounded = max_saturated(e.nominal) == 0.0;
    if (best == nullptr || (bounded && !best_bounded) ||
        (bounded == best_bounded && max_chattering(e.nominal) < max_chattering(best->nominal))) {
      best = &e;
      best_bounded = bounded;
    }
  }
  return best;
}

/// The verdict of one sensing: the ranking under the budget, the laws that cannot meet it, the defaults.
std::string sensing_verdict(const FairResults& f, std::size_t s) {
  std::vector<const FairRow*> met;
  std::vector<std::string> failed, defaults_met;
  int rows = 0;
  for (const FairRow& row : f.rows) {
    if (row.sensing != s) continue;
    ++rows;
    if (!row.tuned) {
      failed.push_back(fmt::format("{} (not tuned: {})", label(row), row.error));
      continue;
    }
    if (row.start_eval().feasible) defaults_met.push_back(label(row));
    if (row.has_best()) {
      met.push_back(&row);
      continue;
    }
    const TuneEval* n = nearest(row);
    failed.push_back(n == nullptr ? fmt::format("{} (no run of its {} evaluations completed)", label(row),
                                                row.tune.history.size())
                                  : fmt::format("{} (its {} evaluations came no nearer than a chattering index of "
                                                "{:.0f} N m/s{})",
                                                label(row), row.tune.history.size(), max_chattering(n->nominal),
                                                max_saturated(n->nominal) > 0.0 ? " with a command at a bound"
                                                                                 : ""));
  }
  std::stable_sort(met.begin(), met.end(), [](const FairRow* a, const FairRow* b) {
    return a->best_eval().nominal.rms_ee_error < b->best_eval().nominal.rms_ee_error;
  });
  std::string text = fmt::format("**{} sensing.** ", capitalised(kSensings[s].label));
  if (met.empty()) {
    text += "No law meets the budget. ";
  } else {
    const FairRow& top = *met.front();
    const TuneEval& b = top.best_eval();
    text += fmt::format(
        "Under the budget the best law is {}: RMS tool error {:.3g} mm, maximum {:.3g} mm, chattering index at most "
        "{:.0f} N m/s, with {} (evaluation {} of {}). ",
        label(top), b.nominal.rms_ee_error * 1e3, b.nominal.max_ee_error * 1e3, max_chattering(b.nominal),
        gains_of(top, b.x, false), b.eval, top.tune.history.size());
    if (met.size() > 1) text += fmt::format("The laws that meet it, best first (RMS error): {}. ", ranking_text(met));
  }
  if (!failed.empty())
    text += fmt::format("{} of the {} laws cannot meet the budget from {} starting gains within {} evaluations: {}. ",
                        failed.size(), rows, failed.size() == 1 ? "its" : "their", kMaxEvals, list_text(failed));
  text += defaults_met.empty()
              ? std::string("With their default gains no law meets it.")
              : fmt::format("With their default gains {} {} it.", list_text(defaults_met),
                            defaults_met.size() == 1 ? "meets" : "meet");
  return text;
}

/// A search's capacity for ranking: the DLCC, +inf when every payload up to the scan's end passed, NaN when
/// there is none (not computed, or the arm fails without payload).
double capacity(const DlccOutcome& o) {
  if (!o.computed || o.result.zero_payload_fails) return std::nan("");
  return o.result.bracketed ? o.result.dlcc_kg : std::numeric_limits<double>::infinity();
}

/// The tracking DLCC on each sensing, default and tuned: the laws with the largest capacity, and how tuning
/// moved each law's.
std::string dlcc_verdict(const FairResults& f) {
  std::string text;
  for (std::size_t s = 0; s < kSensingsN; ++s) {
    for (const bool tuned : {false, true}) {
      double top = -1.0, max_kg = 0.0;
      std::vector<std::string> leaders;
      int with = 0, searched = 0;
      for (const FairRow& row : f.rows) {
        if (row.sensing != s || !row.available || (tuned && !row.has_best())) continue;
        const DlccOutcome& o = tuned ? row.dlcc_tuned : row.dlcc_default;
        ++searched;
        max_kg = o.options.max_kg;
        const double c = capacity(o);
        if (std::isnan(c)) continue;
        ++with;
        if (c > top) {
          top = c;
          leaders.clear();
        }
        if (c == top) leaders.push_back(label(row));
      }
      text += fmt::format("{}{} sensing, {} gains: ", text.empty() ? "" : "; ", kSensings[s].label,
                          tuned ? "tuned" : "default");
      if (leaders.empty())
        text += fmt::format("none of the {} laws has a capacity", searched);
      else if (std::isinf(top))
        text += fmt::format("{} {} every payload up to {:g} kg ({} of {} laws have a capacity)", list_text(leaders),
                            leaders.size() == 1 ? "carries" : "carry", max_kg, with, searched);
      else
        text += fmt::format("{} {} the most, {} ({} of {} laws have a capacity)", list_text(leaders),
                            leaders.size() == 1 ? "carries" : "carry", fmt_kg(top), with, searched);
    }
  }
  // Where tuning for the RMS error lowered the capacity.
  std::vector<std::string> lower;
  int compared = 0;
  for (const FairRow& row : f.rows) {
    if (!row.has_best()) continue;
    const double a = capacity(row.dlcc_default), b = capacity(row.dlcc_tuned);
    if (std::isnan(a)) continue;
    ++compared;
    if (std::isnan(b) || b < a)
      lower.push_back(fmt::format("{} on {} sensing, {} to {}", label(row), kSensings[row.sensing].label,
                                  dlcc_text(row.dlcc_default), dlcc_text(row.dlcc_tuned)));
  }
  text += ". ";
  if (compared > 0)
    text += lower.empty()
                ? fmt::format("Tuning lowered none of the {} capacities the default gains had.", compared)
                : fmt::format("Of the {} rows with a capacity at their default gains and tuned gains that meet the "
                              "budget, tuning lowered {}: {}; the objective is the error with the case's 0.6 kg, not "
                              "the capacity.",
                              compared, lower.size(), joined(lower, "; "));
  return text;
}

}  // namespace

void section_fair(Context& ctx, const Results& r, const FairResults& f) {
  Document& doc = ctx.doc;
  doc.heading(3, "8.3 Every law with tuned gains");
  // What stays off: the parameters of each law that start at zero.
  std::vector<std::string> off;
  std::string laws;
  for (std::size_t l = 0; l < kLawCount; ++l) {
    laws += fmt::format("{}{}", l == 0 ? "" : l + 1 == kLawCount ? " and " : ", ", kLaws[l].label);
    for (const FairRow& row : f.rows)
      if (row.law == l && row.available) {
        std::vector<std::string> zero;
        (void)tuned_params(row.start, &zero);
        for (const std::string& z : zero) off.push_back(fmt::format("{}'s {}", kLaws[l].label, z));
        break;
      }
  }
  // What with_controller() kept from the file, law by law (ideal sensing's rows; the sensing does not change it).
  std::vector<std::pair<std::string, std::vector<std::string>>> kept;  // parameters kept -> laws
  for (const FairRow& row : f.rows) {
    if (row.sensing != 0 || !row.available || kLaws[row.law].type == r.tl_ismc_file.controller) continue;
    const std::string k = row.kept.empty() ? std::string("nothing") : list_text(row.kept);
    auto it = std::find_if(kept.begin(), kept.end(), [&](const auto& e) { return e.first == k; });
    if (it == kept.end()) kept.push_back({k, {label(row)}});
    else it->second.push_back(label(row));
  }
  std::string kept_text;
  for (const auto& [k, laws_kept] : kept)
    kept_text += fmt::format("{}{} for {}", kept_text.empty() ? "" : "; ", k, list_text(laws_kept));
  const DlccOptions d = fair_dlcc_options();
  std::string sensing;
  for (std::size_t s = 0; s < kSensingsN; ++s)
    sensing += fmt::format("{}{} sensing (`{}`)", s ? " and on " : "on ", kSensings[s].label, kSensings[s].override_text);
  int evals = 0;
  for (const FairRow& row : f.rows) evals += static_cast<int>(row.tune.history.size());
  doc.paragraph(fmt::format(
      "Sections 5 and 7 compare the laws with the gains they start from: the files' gains where a law shares them, "
      "its parameter table's defaults otherwise. A law whose defaults suit the case looks better than one whose "
      "defaults do not, so those tables say as much about defaults as about laws. Here each of the {} laws of the "
      "registry ({}) runs the two-link Table 3 case (`{}`, the law set by `with_controller()`, which keeps the "
      "parameters it shares with the file's {}: {}) {}, the board's being section 7's ADC + difference + 20 Hz low-pass. From the "
      "starting gains, `ismc tune`'s library (NLopt COBYLA, docs/tune.md) minimises the RMS tool error over the "
      "run under one budget for every law: each joint's chattering index at most {:g} N m/s and no command at an "
      "eq. (4.1) bound (`--budget chattering_index={:g} --budget torque_bounds`), at most {} closed-loop evaluations "
      "per tuning. It moves every numeric parameter of the law's table whose starting value is positive, one value "
      "shared by both joints; a term switched off by a zero stays off ({}). The {} tunings and the {} DLCC searches "
      "ran side by side, one thread each, {} evaluations in all, in {:.1f} s on {} worker threads.",
      kLawCount, laws, fs::path(r.tl_ismc_file.source).filename().string(),
      law_label(r.tl_ismc_file.controller), kept_text.empty() ? std::string("none") : kept_text, sensing,
      kChatteringBudget_Nm_s, kChatteringBudget_Nm_s, kMaxEvals, off.empty() ? "none here" : list_text(off),
      f.rows.size(), 2 * f.rows.size(), evals, f.seconds, r.threads));
  fair_table(ctx, f);
  fair_csv(ctx, r, f);
  for (std::size_t s = 0; s < kSensingsN; ++s) doc.paragraph(sensing_verdict(f, s));
  doc.paragraph(fmt::format(
      "The tracking DLCC (Section 4's criterion as section 5 applies it: the tool within {:g} mm of the path from "
      "t = 0 and no command beyond its eq. (4.1) bound, the arm starting on the path; scan step {:g} kg up to {:g} "
      "kg, tolerance {:g} g): {} The default gains' columns are evaluation 0 of each tuning; every row's exact "
      "numbers, both gain sets, COBYLA's stopping reason, each search's binding constraint and, for the file's own "
      "law, the `ismc simulate {} --set ...` overrides that give the tuned run are in `data/sure_fair_laws.csv`.",
      d.bound_m * 1e3, d.step_kg, d.max_kg, d.tolerance_kg * 1e3, dlcc_verdict(f),
      fs::path(r.tl_ismc_file.source).filename().string()));
}

}  // namespace ismc::reproduce
