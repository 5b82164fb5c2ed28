// ismc sweep: every run of a sweep spec (grids, lists and random draws of --set keys) on all cores and MPI
// ranks, into DIR/runs.csv and DIR/summary.json; resumable (docs/sweeps.md).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/campaign/sweep.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc::app {

namespace {

struct SweepArgs {
  std::string spec;
  std::string out;
  int threads = 0;
  bool fresh = false;
  bool quiet = false;
  std::vector<std::string> sets;
};

void sweep(const SweepArgs& a, const MpiSession& mpi) {
  if (a.threads < 0 || a.threads > 1024)
    throw InputError(ErrorKind::usage, fmt::format("--threads: expected 0 to 1024, found {}", a.threads));
  const SweepSpec spec = load_sweep_spec(a.spec);
  SweepOptions o;
  o.out = a.out;
  o.threads = a.threads;
  o.fresh = a.fresh;
  o.sets = a.sets;
  o.progress = !a.quiet && mpi.rank() == 0 && ::isatty(STDERR_FILENO) == 1;
  install_interrupt_handler();
  SweepReport r;
  try {
    r = run_sweep(spec, o, mpi);
  } catch (const Interrupted&) {
    end_interrupted(fmt::format("sweep interrupted; the finished runs are kept in {}/runs: run the same command "
                                "again to resume", a.out));
  }
  if (mpi.rank() != 0) return;
  print_json({{"runs", r.runs},
              {"ok", r.ok},
              {"made", r.made},
              {"resumed", r.resumed},
              {"threads", r.threads},
              {"ranks", r.ranks},
              {"wall_time", r.wall_time_s},
              {"runs_csv", r.runs_csv},
              {"summary", r.summary_json}});
  if (r.runs > 0 && r.ok == 0 && !r.first_refusal.empty())
    throw InputError(ErrorKind::bad_file, fmt::format("every run of the sweep was refused; the first: {}",
                                                      r.first_refusal));
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "run every point of a sweep spec (grid, random draws) into DIR/runs.csv and DIR/summary.json");
  cmd->add_option("spec", args->spec, "sweep spec file (docs/sweeps.md)")->required();
  non_empty(cmd->add_option("--out", args->out, "output folder (resumed if it holds an unfinished sweep of the same spec)"))
      ->required();
  cmd->add_option("--threads", args->threads, "worker threads per process (default: all cores; 1 per MPI rank)");
  cmd->add_option("--set", args->sets, "override a scenario value of every run, e.g. sim.duration=3")
      ->allow_extra_args(false);
  cmd->add_flag("--fresh", args->fresh, "drop the finished runs of an earlier sweep in the folder and start over");
  cmd->add_flag("--quiet", args->quiet, "no progress bar");
  cmd->callback([args] { with_mpi_job([&](const MpiSession& mpi) { sweep(*args, mpi); }); });
}

}  // namespace ismc::app
