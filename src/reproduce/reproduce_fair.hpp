#pragma once
// Section 8.3 of `ismc reproduce`, "Every law with tuned gains" (reproduce_sure_fair.cpp): each law of the
// registry on the two-link Table 3 case, on ideal and on the board's sensing, with its gains tuned by the tune
// library (campaign/tune.hpp) under one chattering budget, beside the same law's starting (default) gains.
// Private to the reproduce sources.

#include <cstddef>
#include <string>
#include <vector>

#include "ismc/campaign/tune.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

/// One law on one sensing: its start, its tuning and the tracking DLCC of both gain sets.
struct FairRow {
  std::size_t law = 0;      ///< index into kLaws
  std::size_t sensing = 0;  ///< index into the section's sensings
  bool available = false;   ///< the scenario was built (the reader took the sensing override)
  std::string error;        ///< why not, or why the tuning failed
  Scenario start;           ///< the case with this law (with_controller()) and this sensing: the default gains
  std::vector<std::string> kept;  ///< parameters kept from the file's law
  TuneOptions options;            ///< what was tuned, the objective, the budgets, the evaluation cap
  TuneResult tune;
  bool tuned = false;             ///< the tuning ran (tune.history holds at least the start)
  DlccOutcome dlcc_default, dlcc_tuned;
  /// The start's run (evaluation 0) and the best feasible evaluation (none: best < 0).
  const TuneEval& start_eval() const { return tune.history.front(); }
  bool has_best() const noexcept { return tuned && tune.best >= 0; }
  const TuneEval& best_eval() const { return tune.history[static_cast<std::size_t>(tune.best)]; }
};

/// Everything section 8.3 computes.
struct FairResults {
  std::vector<FairRow> rows;  ///< law-major: kLaws order, then the sensings
  double seconds = 0.0;       ///< wall time of the tunings and searches
};

/// Plans and runs the 8.3 tunings, then the DLCC searches, on `threads` workers (each job serial).
void compute_fair(FairResults& f, const Results& r, int threads, bool progress);
/// Writes section 8.3 (after 8.1 and 8.2, inside section 8).
void section_fair(Context& ctx, const Results& r, const FairResults& f);

}  // namespace ismc::reproduce
