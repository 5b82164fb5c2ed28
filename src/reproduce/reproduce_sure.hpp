#pragma once
// Section 8 of `ismc reproduce`, "How sure are these numbers" (reproduce_sure.cpp): what the report's numbers
// become over what the paper does not print. Each subsection has its own results here, computed in
// compute_sure() (in parallel, before the report is written) and written by its own function of
// section_sure(). Private to the reproduce sources.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "ismc/io/sweep_spec.hpp"
#include "reproduce_internal.hpp"

namespace ismc::reproduce {

/// 8.1: one reading of the two-link Table 3 case (the values the paper does not print), its SMC and ISMC runs
/// and their distance to the paper's Table 3.
struct Table3Reading {
  std::size_t centre = 0, radius = 0, period = 0, sample = 0, sensing = 0;  ///< indices into the grid's axes
  std::vector<std::string> overrides;  ///< applied to both example files ("key=value", as `ismc simulate --set`)
  /// SMC then ISMC: available (the reader took the overrides), the run's status, its peak torques and its
  /// largest tool error over the motion (from t = 0 to the end of the reference's motion) and over the run.
  struct LawRun {
    bool available = false;
    std::string error;  ///< the reader's message when not available
    bool ok = false;
    std::string status;
    double max_u1 = 0.0, max_u2 = 0.0, max_error_motion = 0.0, max_error_run = 0.0, motion_end_s = 0.0;
  };
  std::array<LawRun, 2> runs;
  /// Ours over the paper's, in Table 3's order: SMC max |u1|, max |u2|, max error; ISMC the same.
  std::array<double, 6> ratio{};
  double distance = 0.0;  ///< max_k |ratio_k - 1|; NaN unless both runs are complete
  bool complete() const noexcept { return runs[0].ok && runs[1].ok; }
};

/// 8.1: the grid of readings and its runs.
struct Table3Sweep {
  std::vector<Table3Reading> readings;
  /// The shipped examples as section 2 ran them, on the same measures.
  std::array<double, 6> example_ratio{};
  double example_distance = 0.0;
  double seconds = 0.0;  ///< wall time of the grid's runs
};

/// 8.2: one criterion of the 6R DLCC band: its example file, its search, the nominal model's capacity under the
/// same search and one capacity per draw of the plant's unknowns.
struct DlccBandCase {
  std::string key;    ///< "ptp" or "tracking": the data files' names
  std::string file;   ///< the example scenario it searches (full path)
  std::string error;  ///< why the file could not be read ("" when it was)
  DlccOptions options;
  DlccOutcome nominal;             ///< the file as it is (no plant.perturb), the same search
  std::vector<DlccOutcome> draws;  ///< draw k: the file read with DlccBand::overrides[k]
};

/// 8.2: the 6R PTP and tracking DLCC of ISMC over random draws of the plant's unknowns (plant.perturb), the
/// draws those of a sweep spec (io/sweep_spec.hpp), so that `ismc sweep` / `ismc dlcc --monte-carlo` with the
/// same seed and axes draw the same plants.
struct DlccBand {
  SweepSpec spec;                               ///< seed, draw count and random axes (no scenario of its own)
  int dof = 0;
  std::vector<std::vector<std::string>> overrides;  ///< per draw: "key=value" of each axis
  std::array<DlccBandCase, 2> cases;            ///< ptp, tracking
  double seconds = 0.0;                         ///< wall time of the searches
};

/// Everything section 8 computes.
struct SureResults {
  Table3Sweep table3;
  DlccBand band;
};

/// Runs section 8's grids on `threads` workers (r holds the example files and section 2's runs).
void compute_sure(SureResults& s, const Results& r, int threads, bool progress);
/// Writes section 8.
void section_sure(Context& ctx, const Results& r, const SureResults& s);

}  // namespace ismc::reproduce
