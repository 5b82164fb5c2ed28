#pragma once
/// @file
/// The report document of `ismc reproduce` (docs/reproduction.md):
/// - Table: a table whose numeric cells keep their full value; rendered as a Markdown table (numbers rounded
///   as asked), as HTML, and as CSV (numbers as the shortest decimal that reads back to the same double), so
///   the printed table and its CSV carry the same numbers;
/// - Columns: the numeric data behind a figure, as CSV;
/// - Document: headings, paragraphs, lists, tables and figures, rendered once as Markdown and once as a
///   self-contained HTML page whose figures are embedded as base64 data: URIs.
/// Host-side; the only failure is a figure that cannot be read (InputError(output) naming it).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ismc::report {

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

}  // namespace ismc::report
