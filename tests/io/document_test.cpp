// The report document (io/document.hpp): a table's Markdown shows rounded numbers and its CSV keeps them
// exactly, figure data as CSV, and a document rendered as Markdown and as HTML with its figure embedded.
#include "ismc/io/document.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ismc/core/errors.hpp"

namespace {

namespace fs = std::filesystem;

TEST(DocumentTable, MarkdownShowsRoundedNumbersAndCsvKeepsThemExactly) {
  using ismc::report::Cell;
  ismc::report::Table t;
  t.header = {"name", "value"};
  t.rows.push_back({Cell::str("a|b"), Cell::num(0.1 + 0.2, 4)});
  t.rows.push_back({Cell::str("with, comma"), Cell::num(2.5e-5, 4)});
  EXPECT_EQ(t.markdown(), "| name | value |\n|---|---:|\n| a\\|b | 0.3000 |\n| with, comma | 2.50e-05 |\n");
  EXPECT_EQ(t.csv(), "name,value\na|b,0.30000000000000004\n\"with, comma\",2.5e-05\n");
}

TEST(DocumentTable, HtmlRightAlignsNumericColumns) {
  using ismc::report::Cell;
  ismc::report::Table t;
  t.header = {"law", "**peak**"};
  t.rows.push_back({Cell::str("<SMC>"), Cell::num(1.5, 1)});
  EXPECT_EQ(t.html(),
            "<table>\n<thead><tr><th>law</th><th><strong>peak</strong></th></tr></thead>\n<tbody>\n"
            "<tr><td>&lt;SMC&gt;</td><td class=\"num\">1.5</td></tr>\n</tbody>\n</table>\n");
}

TEST(DocumentColumns, TenSignificantDigitsAndEmptyCellsForShortColumns) {
  ismc::report::Columns c;
  c.add("t", {0.0, 0.001, 0.002});
  c.add("x, m", {1.0 / 3.0});
  EXPECT_EQ(c.csv(), "t,\"x, m\"\n0,0.3333333333\n0.001,\n0.002,\n");
}

TEST(Document, MarkdownAndHtmlCarryTheSameBlocks) {
  const fs::path root = fs::temp_directory_path() / ("ismc_document_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "figures");
  { std::ofstream(root / "figures" / "f.png", std::ios::binary) << "foo"; }
  ismc::report::Document d;
  d.heading(2, "Title");
  const std::size_t p = d.paragraph("placeholder");
  d.bullets({"one", "`two`"});
  d.figure("figures/f.png", "A figure", "data/f.csv");
  d.set_paragraph(p, "Text with **bold**.");
  d.preformatted("x < y");
  EXPECT_EQ(d.markdown(),
            "## Title\n\nText with **bold**.\n\n- one\n- `two`\n\n![A figure](figures/f.png)\n\n*A figure* Data: "
            "`data/f.csv`\n\n```\nx < y\n```\n\n");
  const std::string html = d.html(root, "T & U");
  EXPECT_NE(html.find("<title>T &amp; U</title>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Title</h2>\n<p>Text with <strong>bold</strong>.</p>"), std::string::npos);
  EXPECT_NE(html.find("<li><code>two</code></li>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,Zm9v\""), std::string::npos);  // "foo" in base64
  EXPECT_NE(html.find("<pre>x &lt; y</pre>"), std::string::npos);
  fs::remove(root / "figures" / "f.png");
  EXPECT_THROW((void)d.html(root, "T"), ismc::InputError);  // a figure that is gone is an output error
  fs::remove_all(root);
}

}  // namespace
