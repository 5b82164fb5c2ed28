#pragma once
/// @file
/// `ismc reproduce` (src/reproduce/, docs/reproduction.md): the paper's results rebuilt from the example
/// scenarios as a report (report.md, report.html, figures and the CSV behind every table and figure).

#include <filesystem>

namespace ismc {

struct ReproduceOptions {
  std::filesystem::path out = "out";  ///< the report's folder (replaced if it holds an earlier report)
  std::filesystem::path examples;     ///< folder of the example scenarios; empty: found automatically
  int threads = 0;                    ///< worker threads; 0: hardware concurrency
  bool progress = false;              ///< a progress line on stderr
};

struct ReproduceSummary {
  std::filesystem::path folder, markdown, html;
  int figures = 0, csv_files = 0;
  double seconds = 0.0;  ///< the whole run, until the report was written
};

/// Builds the report: simulations and DLCC searches in parallel (run/parallel.hpp), figures by gnuplot, then
/// report.md and report.html, all in a staging folder renamed over options.out at the end. Throws InputError
/// (output: no gnuplot or a file that cannot be written; bad_file: an example scenario that does not load;
/// usage: no example folder) and Interrupted (run/parallel.hpp) after SIGINT/SIGTERM.
ReproduceSummary reproduce_paper(const ReproduceOptions& options);

}  // namespace ismc
