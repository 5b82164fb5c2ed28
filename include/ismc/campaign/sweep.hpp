#pragma once
/// @file
/// `ismc sweep` (docs/sweeps.md): every run of a sweep spec (io/sweep_spec.hpp) through run_scenario() on the
/// host's thread pool (run/parallel.hpp) and, when launched by mpirun or srun, over several MPI ranks (each
/// rank takes the runs r with r % ranks == rank, its threads share them out).
///
/// The output folder DIR holds
/// - `runs.csv`: one row per run in the order of the run index: `run`, one column per swept key (a per-joint
///   draw as key_1 .. key_n), `status`, then the scalar metrics of summary.json (docs/scenario-format.md) by
///   their names, per-joint ones as name_1 .. name_n, then `fail_time` and `fail_quantity`. Numbers are the
///   shortest decimal that reads back to the same double, so a row's values given back to `ismc simulate` as
///   `--set key=value` give the same run. Wall times are not in it: the file is the same on any number of
///   threads or ranks, byte for byte;
/// - `summary.json`: the run count, statuses, wall time and throughput, and for every numeric column its count,
///   mean, standard deviation, minimum, 5/25/50/75/95 % percentiles and maximum over the runs that finished ok;
/// - `runs/NNNNNNN.json`: each finished run's record (its values and summary), written whole (temporary file
///   and rename) as soon as the run ends. A sweep started again on the same folder with the same spec keeps them
///   and makes only the missing runs: an interrupted sweep resumes where it stopped, and runs.csv is assembled
///   from the records either way;
/// - `traces/run-NNNNNNN.csv` with `traces: true`: each run's trajectory.csv;
/// - `.ismc-sweep`: the mark naming the spec the folder belongs to (a folder of another spec is refused).
/// runs.csv and summary.json are written at the end, whole or not at all.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ismc/io/sweep_spec.hpp"

namespace ismc {

/// The processes of an MPI job (rank 0 of 1 without MPI). Host-side; MPI is an optional build dependency.
class MpiSession {
 public:
  /// Initialises MPI only when the process was started by an MPI launcher (mpirun, mpiexec, srun), so a
  /// plain `ismc sweep` never touches MPI.
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  bool active() const noexcept { return active_; }
  /// Waits for every rank (no-op without MPI).
  void barrier() const;
  /// Ends every rank of the job with that exit code (after an error on one rank, so that the others do not
  /// wait at a barrier for it); without MPI it ends this process.
  [[noreturn]] void abort(int code) const noexcept;
  /// The largest of every rank's value (for a common verdict; the value itself without MPI).
  int max_over_ranks(int value) const;
  /// True if this build can run over MPI.
  static bool available() noexcept;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

struct SweepOptions {
  std::string out;          ///< the output folder
  int threads = 0;          ///< per rank; 0 = all cores (one per rank under MPI)
  bool fresh = false;       ///< drop the finished runs of an earlier sweep of this spec in `out`
  bool progress = false;    ///< a progress bar on stderr
  std::vector<std::string> sets;  ///< extra overrides for every run (after the spec's `set`)
};

struct SweepReport {
  std::size_t runs = 0;      ///< runs in the sweep
  std::size_t made = 0;      ///< runs made by this process now
  std::size_t resumed = 0;   ///< runs found finished in the folder
  std::size_t ok = 0;        ///< runs whose status is ok
  double wall_time_s = 0.0;  ///< of this sweep command
  int threads = 1, ranks = 1;
  std::string runs_csv, summary_json;  ///< written by rank 0
  std::string first_refusal;           ///< the message of the first run refused by the scenario reader
};

/// The runs.csv text of a folder's run records (every run of the spec must have one). Throws
/// InputError(output) naming a missing or unreadable record.
std::string assemble_runs_csv(const SweepSpec& spec, int dof, const std::string& out_dir);

/// Runs (or resumes) a sweep. Throws InputError(bad_file) for a spec or scenario that does not load (checked
/// with run 0's values before the folder is touched), InputError(output) for a folder that cannot be used, and
/// Interrupted (run/parallel.hpp) after SIGINT/SIGTERM once the running runs have been recorded.
SweepReport run_sweep(const SweepSpec& spec, const SweepOptions& options, const MpiSession& mpi);

}  // namespace ismc
