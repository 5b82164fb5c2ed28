#pragma once
/// @file
/// Sweep specifications (docs/sweeps.md): a scenario file and the axes along which `ismc sweep` varies it, as
/// `--set`-style overrides (docs/scenario-format.md, "Overrides"). Host-side; a bad spec is refused as
/// InputError(ErrorKind::bad_file) with FILE:LINE: FIELD: expected WHAT, found WHAT-CAME.
///
///     scenario: ../examples/iust6r_ptp.yaml    # relative to the spec file
///     seed: 1                                  # of the random draws (default 1)
///     runs: 200                                # draws per grid point (default 1 without random axes)
///     set: [sim.duration=3]                    # fixed overrides of every run (optional)
///     grid:   {controller.lambda: [1, 2, 4], sim.period: {linspace: [0.001, 0.004, 4]}}
///     random: {plant.payload.mass: {uniform: [0, 2]}, controller.f_b: {normal: [10, 1]},
///              plant.perturb.mass_scale: {uniform: [0.7, 1.3], per_joint: true}}
///     traces: false                            # also write every run's trajectory.csv
///     measure: simulate                        # or dlcc: each run is a DLCC search (analysis/dlcc.hpp)
///     dlcc: {criterion: ptp, bound: 0.02, step: 0.1, tolerance: 0.001, max: 20, extra_steps: 3}
///
/// The runs are the grid's points (the product of its axes, the last axis fastest), each repeated `runs` times
/// with fresh random draws: run r is grid point r / runs, draw r % runs. A random value depends only on (seed,
/// run index, key, joint) through a counter-based generator (splitmix64), never on the order in which runs are
/// made, so a sweep gives the same values on any number of threads or ranks, and adding an axis leaves the
/// other axes' draws as they were.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ismc/analysis/dlcc.hpp"

namespace ismc {

/// What each run of a sweep measures.
enum class SweepMeasure {
  simulate,  ///< one closed-loop run: the metrics of summary.json
  dlcc,      ///< a DLCC search on the run's scenario: the capacity and what binds it
};

/// One axis of the grid: the YAML texts of its values, in order (a value may be a list, e.g. per joint).
struct SweepGridAxis {
  std::string key;
  std::vector<std::string> values;
};

enum class SweepDistribution {
  uniform,    ///< [a, b]: uniform on [a, b)
  normal,     ///< [mu, sigma]
  lognormal,  ///< [mu, sigma] of log(x): x = exp(mu + sigma z)
  log_uniform,  ///< [a, b], 0 < a < b: log(x) uniform on [log a, log b)
};

/// "uniform", "normal", "lognormal", "log_uniform".
const char* to_string(SweepDistribution d) noexcept;

/// One random axis: a distribution with two parameters, one value for all joints or one per joint.
struct SweepRandomAxis {
  std::string key;
  SweepDistribution distribution = SweepDistribution::uniform;
  double a = 0.0, b = 1.0;  ///< [low, high] or [mu, sigma]
  bool per_joint = false;   ///< a list of dof independent draws instead of one number
};

struct SweepSpec {
  std::string source;         ///< the spec file (or the name given to parse_sweep_spec)
  std::string scenario_path;  ///< the scenario file, resolved against the spec's folder
  std::uint64_t seed = 1;
  long draws = 1;             ///< `runs`: draws per grid point
  bool runs_given = false;
  std::vector<std::string> fixed;  ///< `set`: "key=value" for every run, before the axes
  std::vector<SweepGridAxis> grid;
  std::vector<SweepRandomAxis> random;
  bool traces = false;
  SweepMeasure measure = SweepMeasure::simulate;
  /// measure dlcc: the search's options (threads 1: the runs of the sweep are what goes in parallel);
  /// without `criterion` (and `bound`) each run's scenario decides (default_criterion, default_bound_m).
  DlccOptions dlcc;
  bool dlcc_criterion_given = false, dlcc_bound_given = false;
  /// The DLCC window's start is the scenario's start (default) unless given; window_end_s and from_path_start
  /// are those of DlccOptions.

  /// Number of grid points (1 without a grid).
  std::size_t grid_points() const noexcept;
  /// Number of runs: grid_points() * draws.
  std::size_t run_count() const noexcept;
  /// The swept keys, grid axes first, then random axes, in the file's order.
  std::vector<std::string> keys() const;
  /// The value texts of run `run` for each of keys() (a per-joint draw as a YAML list of dof numbers).
  std::vector<std::string> values(std::size_t run, int dof) const;
  /// The per-joint random draws as numbers: joint j of axis `axis` of run `run`.
  double draw(std::size_t run, std::size_t axis, int joint) const noexcept;
  /// "key=value" for each swept key of run `run`.
  std::vector<std::string> axis_overrides(std::size_t run, int dof) const;
  /// The overrides of run `run`: fixed first, then axis_overrides().
  std::vector<std::string> overrides(std::size_t run, int dof) const;
  /// Everything that decides the runs, as one text (the scenario path, seed, counts, axes, measure): two specs
  /// with the same text make the same runs.
  std::string canonical() const;
};

/// One random axis from the text of its distribution ("{uniform: [0.7, 1.3], per_joint: true}"), as a spec's
/// `random` member reads it; `source` names the option in a refusal.
SweepRandomAxis parse_random_axis(const std::string& key, const std::string& text, const std::string& source);

/// Reads a spec file; the scenario path is resolved against the spec's folder.
SweepSpec load_sweep_spec(const std::string& path);
/// The same from text; base_dir is where a relative scenario path is looked for.
SweepSpec parse_sweep_spec(const std::string& text, const std::string& source, const std::string& base_dir);

/// A uniform draw in [0, 1) from the counter (seed, run, key, joint, stream): splitmix64 of their mix.
double sweep_uniform(std::uint64_t seed, std::size_t run, const std::string& key, int joint, int stream) noexcept;

}  // namespace ismc
