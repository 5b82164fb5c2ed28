#pragma once
/// @file
/// Building blocks of the reports that `ismc reproduce` writes (docs/reproduction.md):
/// - Table: a table whose numeric cells keep their full value; rendered as a Markdown table (numbers rounded
///   as asked), as HTML, and as CSV (numbers as the shortest decimal that reads back to the same double), so
///   the printed table and its CSV carry the same numbers;
/// - Document: headings, paragraphs, lists, tables and figures, rendered once as Markdown and once as a
///   self-contained HTML page whose figures are embedded as base64 data: URIs;
/// - gnuplot: finding the program, a small figure description turned into a gnuplot script (pngcairo or,
///   where that terminal is missing, the libgd png terminal), and running it;
/// - StagedDirectory: the output folder built beside its target (TARGET.tmp-XXXXXX) and renamed over the
///   target only when complete, so a failed or interrupted run leaves no half-written report.
/// Everything here is host-side I/O; failures are InputError(ErrorKind::output) naming the path or program.

#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ismc::report {

// ---- numbers ----------------------------------------------------------------------------------------------

/// The shortest decimal text that reads back to the same double ("nan", "inf", "-inf" for the others).
std::string exact_number(double v);

/// v with `decimals` digits after the point ("%.*f"); for |v| < 10^-decimals (but not 0) and for huge values
/// it switches to scientific notation with `decimals` digits so that small errors do not print as 0.0000.
std::string rounded_number(double v, int decimals);

// ---- base64 and escaping ---------------------------------------------------------------------------------

/// RFC 4648 base64 (standard alphabet, '=' padding, no line breaks).
std::string base64_encode(std::string_view bytes);

/// Escapes &, <, >, " for HTML text and attributes.
std::string html_escape(std::string_view text);

/// The inline Markdown subset the report uses (`code` and **bold**), as escaped HTML.
std::string inline_markdown_to_html(std::string_view text);

// ---- tables ------------------------------------------------------------------------------------------------

/// One cell: text, or a number shown rounded to `decimals` digits and kept exactly for the CSV.
struct Cell {
  std::string text;
  double value = 0.0;
  bool is_number = false;
  int decimals = 4;

  static Cell str(std::string s) { return Cell{std::move(s), 0.0, false, 0}; }
  static Cell num(double v, int decimals) { return Cell{{}, v, true, decimals}; }
  /// What the Markdown and HTML tables show.
  std::string shown() const;
  /// What the CSV holds: the exact number, or the text.
  std::string exact() const;
};

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;

  /// GitHub-flavoured Markdown ("| a | b |" rows, numbers right-aligned). '|' in a text cell is escaped.
  std::string markdown() const;
  /// An HTML <table> with a header row.
  std::string html() const;
  /// RFC 4180 CSV: the header, then one line per row (fields with ',', '"' or a line break are quoted).
  std::string csv() const;
};

/// Numeric columns for the data behind a figure: CSV text with a header row, numbers with 10 significant
/// digits (columns shorter than the longest are left empty in the rows they lack).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> data;

  void add(std::string name, std::vector<double> column) {
    names.push_back(std::move(name));
    data.push_back(std::move(column));
  }
  std::string csv() const;
};

/// A CSV file read back: the header and the columns, numbers parsed with strtod (empty cells as NaN).
struct CsvData {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  /// The column of that name; throws InputError(bad_file) if there is none.
  const std::vector<double>& column(std::string_view name) const;
  bool has(std::string_view name) const noexcept;
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
};

/// Reads a numeric CSV with a header row (the format of trajectory.csv and Columns::csv()).
/// Throws InputError(bad_file) naming the file and line of the first cell that is not a number.
CsvData read_numeric_csv(const std::filesystem::path& path);

// ---- documents --------------------------------------------------------------------------------------------

/// A report: a sequence of blocks rendered to Markdown or to HTML. Paragraph and list texts may use the
/// inline subset of inline_markdown_to_html(). Paths of figures and data files are relative to the
/// report's folder.
class Document {
 public:
  void heading(int level, std::string text);
  /// Returns the paragraph's index, for set_paragraph() (a number known only at the end, e.g. the run time).
  std::size_t paragraph(std::string text);
  void set_paragraph(std::size_t index, std::string text);
  void bullets(std::vector<std::string> items);
  /// A table with its caption above it and a line naming the CSV that holds its exact numbers.
  void table(std::string caption, Table t, std::string csv_path);
  /// A figure: the image, its caption and the CSV it was drawn from.
  void figure(std::string png_path, std::string caption, std::string csv_path);
  void preformatted(std::string text);

  std::string markdown() const;
  /// A self-contained HTML page; the figures are read from root / png_path and embedded as
  /// data:image/png;base64 URIs. Throws InputError(output) if a figure cannot be read.
  std::string html(const std::filesystem::path& root, std::string_view title) const;

 private:
  enum class Kind { heading, paragraph, bullets, table, figure, preformatted };
  struct Block {
    Kind kind = Kind::paragraph;
    int level = 0;
    std::string text, path, csv;
    std::vector<std::string> items;
    Table table;
  };
  std::vector<Block> blocks_;
};

// ---- gnuplot ----------------------------------------------------------------------------------------------

/// The first executable `name` on PATH, if any.
std::optional<std::filesystem::path> find_program(std::string_view name);

/// The gnuplot to use: $ISMC_GNUPLOT if set, else `gnuplot` on PATH. Throws InputError(output) saying that
/// gnuplot (Debian package gnuplot-nox) is needed when there is none.
std::filesystem::path require_gnuplot();

/// "pngcairo" if that gnuplot has the cairo PNG terminal, else "png" (libgd). Runs `gnuplot -e 'set terminal'`
/// once.
std::string png_terminal(const std::filesystem::path& gnuplot);

/// One curve of a panel: a column expression of a CSV file (gnuplot `using`), its legend and its style.
struct Series {
  std::string csv;        ///< data file, relative to the report's folder
  std::string columns;    ///< gnuplot "using" text, e.g. "1:2" or "1:($3*1000)"
  std::string title;      ///< legend entry ("" = none)
  std::string colour;     ///< "#rrggbb"
  double width = 1.5;     ///< line width
  int dash = 1;           ///< gnuplot dash type: 1 solid, 2 dashed, 3 dotted, ...
  std::string style = "lines";  ///< "lines", "points", "linespoints"
};

/// A horizontal reference line (a limit), drawn across the panel.
struct HLine {
  double y = 0.0;
  std::string title;
  std::string colour = "#7f7f7f";
  int dash = 2;
};

struct Panel {
  std::string title;
  std::string xlabel, ylabel, zlabel;  ///< with units, e.g. "t (s)"
  std::vector<Series> series;
  std::vector<HLine> hlines;
  bool three_d = false;                ///< splot (series columns are x:y:z)
  bool log_y = false;
  bool equal_axes = false;             ///< same scale on x and y (paths in a plane)
  std::optional<std::pair<double, double>> xrange, yrange;
  std::string key = "top right";       ///< gnuplot key position, "off" for none
  std::string extra;                   ///< further gnuplot commands for this panel
};

struct Figure {
  std::string png;                     ///< output file, relative to the report's folder
  int width = 960, height = 600;       ///< pixels
  int rows = 1, cols = 1;              ///< panel grid (multiplot when more than one)
  std::string title;                   ///< over the whole figure (multiplot only)
  std::vector<Panel> panels;
};

/// The gnuplot script that draws the figure (data files and the output relative to the report's folder).
std::string gnuplot_script(const Figure& fig, std::string_view terminal);

/// Runs gnuplot on a script file with the working directory `workdir`. Throws InputError(output) with
/// gnuplot's messages if it fails or if the PNG it should write is missing or empty.
void run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                 const std::filesystem::path& workdir, const std::filesystem::path& expected_png);

// ---- output folder -----------------------------------------------------------------------------------------

/// Name of the file that marks a folder as a report written by ismc (an existing target folder is replaced
/// only if it is empty or carries this mark).
inline constexpr const char* kReportMark = ".ismc-report";

/// The output folder, built as TARGET.tmp-XXXXXX beside TARGET and renamed over it by commit(). The
/// constructor refuses (InputError(output)) a target that exists and is not a folder, or is a non-empty
/// folder without the report mark: it never deletes what it did not write. Without commit() the
/// destructor removes the staging folder.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path target);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The staging folder to write into.
  const std::filesystem::path& path() const noexcept { return staging_; }
  const std::filesystem::path& target() const noexcept { return target_; }
  /// Writes the mark, moves an old target aside, renames the staging folder to the target, then removes the
  /// old one. On failure the old target is put back and InputError(output) is thrown.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

/// Writes text to a file (creating its folder); throws InputError(output) naming the path on failure.
void write_text(const std::filesystem::path& path, std::string_view text);

/// The bytes of a file; throws InputError(output) naming the path if it cannot be read.
std::string read_bytes(const std::filesystem::path& path);

// ---- parallel tasks and interruption ------------------------------------------------------------------------

/// Runs the tasks on `threads` worker threads (0: hardware concurrency), each task once, and waits for all.
/// The first exception a task throws is rethrown after every thread has finished; later tasks are skipped
/// once a task has failed or interrupted() is set. progress(done, total, label) is called after each task
/// (under a lock) when given.
struct Task {
  std::string label;
  std::function<void()> run;
};
void run_tasks(std::vector<Task>& tasks, int threads,
               const std::function<void(int done, int total, const std::string& label)>& progress = {});

/// Set by the SIGINT/SIGTERM handler of install_interrupt_handler(); checked between tasks.
bool interrupted() noexcept;
/// Installs handlers for SIGINT and SIGTERM that only set the flag (async-signal-safe).
void install_interrupt_handler() noexcept;
/// Thrown between tasks once interrupted() is set.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};
/// Throws Interrupted if interrupted() is set.
void check_interrupted();

}  // namespace ismc::report

namespace ismc {

/// `ismc reproduce` (src/reproduce/, docs/reproduction.md): the paper's results rebuilt as a report.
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

/// Builds the report: simulations and DLCC searches in parallel, figures by gnuplot, then report.md and
/// report.html, all in a staging folder renamed over options.out at the end. Throws InputError (output:
/// no gnuplot or a file that cannot be written; bad_file: an example scenario that does not load) and
/// report::Interrupted.
ReproduceSummary reproduce_paper(const ReproduceOptions& options);

}  // namespace ismc
