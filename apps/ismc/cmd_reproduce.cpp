// ismc reproduce: the paper's results rebuilt as a report (DIR/report.md, DIR/report.html, figures, data).
// See docs/reproduction.md.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/reproduce/reproduce.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc::app {

namespace {

struct ReproduceArgs {
  std::string out = "out";
  std::string examples;
  int threads = 0;
};

void run_reproduce(const ReproduceArgs& a) {
  if (a.threads < 0) throw InputError(ErrorKind::usage, fmt::format("--threads: expected 0 or more, found {}", a.threads));
  ReproduceOptions o;
  o.out = a.out;
  o.examples = a.examples;
  o.threads = a.threads;
  o.progress = ::isatty(STDERR_FILENO) == 1;
  install_interrupt_handler();
  try {
    const ReproduceSummary s = reproduce_paper(o);
    std::printf("wrote %s and %s (%d figures, %d data files) in %.1f s\n", s.markdown.c_str(), s.html.c_str(),
                s.figures, s.csv_files, s.seconds);
  } catch (const Interrupted&) {
    // The staging folder is gone by now (its destructor ran).
    end_interrupted("reproduce interrupted; no report written");
  }
}

}  // namespace

void register_reproduce(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "rebuild the paper's results as a report: DIR/report.md, DIR/report.html, figures and data");
  non_empty(cmd->add_option("--out", args->out, "report folder (default out/; an earlier report there is replaced)"));
  cmd->add_option("--examples", args->examples,
                  "folder of the example scenarios (default: the source tree's examples/, found automatically)");
  cmd->add_option("--threads", args->threads, "worker threads (default 0: one per hardware thread)");
  cmd->callback([args] { run_reproduce(*args); });
}

}  // namespace ismc::app
