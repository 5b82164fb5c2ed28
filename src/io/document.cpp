// The report document: tables, figure data and the Markdown/HTML rendering (io/document.hpp).
#include "ismc/io/document.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "ismc/io/staged_directory.hpp"
#include "ismc/io/text_format.hpp"

namespace ismc::report {

namespace fs = std::filesystem;

// ---- tables ------------------------------------------------------------------------------------------------

std::string Cell::shown() const { return is_number ? rounded_number(value, decimals) : text; }
std::string Cell::exact() const { return is_number ? exact_number(value) : text; }

namespace {

std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// A column is right-aligned when every cell in it is a number.
std::vector<bool> numeric_columns(const Table& t) {
  std::vector<bool> num(t.header.size(), !t.rows.empty());
  for (const auto& r : t.rows)
    for (std::size_t j = 0; j < num.size(); ++j)
      if (j >= r.size() || !r[j].is_number) num[j] = false;
  return num;
}

}  // namespace

std::string Table::markdown() const {
  const std::vector<bool> num = numeric_columns(*this);
  std::string out = "|";
  for (const std::string& h : header) {
    out += ' ';
    out += md_cell(h);
    out += " |";
  }
  out += "\n|";
  for (std::size_t j = 0; j < header.size(); ++j) out += num[j] ? "---:|" : "---|";
  out += "\n";
  for (const auto& r : rows) {
    out += "|";
    for (std::size_t j = 0; j < header.size(); ++j) {
      out += ' ';
      out += md_cell(j < r.size() ? r[j].shown() : std::string());
      out += " |";
    }
    out += "\n";
  }
  return out;
}

std::string Table::html() const {
  const std::vector<bool> num = numeric_columns(*this);
  std::string out = "<table>\n<thead><tr>";
  for (const std::string& h : header) out += "<th>" + inline_markdown_to_html(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (std::size_t j = 0; j < header.size(); ++j) {
      const std::string s = j < r.size() ? r[j].shown() : "";
      out += num[j] ? "<td class=\"num\">" : "<td>";
      out += inline_markdown_to_html(s) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::string Table::csv() const {
  std::string out;
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (j) out += ',';
    out += csv_field(header[j]);
  }
  out += "\n";
  for (const auto& r : rows) {
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (j) out += ',';
      out += csv_field(j < r.size() ? r[j].exact() : std::string());
    }
    out += "\n";
  }
  return out;
}

std::string Columns::csv() const {
  std::string out;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (j) out += ',';
    out += csv_field(names[j]);
  }
  out += "\n";
  std::size_t n = 0;
  for (const auto& c : data) n = std::max(n, c.size());
  out.reserve(out.size() + n * data.size() * 14);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < data.size(); ++j) {
      if (j) out += ',';
      if (i < data[j].size()) out += fmt::format("{:.10g}", data[j][i]);
    }
    out += '\n';
  }
  return out;
}

// ---- documents --------------------------------------------------------------------------------------------

void Document::heading(int level, std::string text) {
  Block b;
  b.kind = Kind::heading;
  b.level = level < 1 ? 1 : (level > 6 ? 6 : level);
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

std::size_t Document::paragraph(std::string text) {
  Block b;
  b.kind = Kind::paragraph;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
  return blocks_.size() - 1;
}

void Document::set_paragraph(std::size_t index, std::string text) {
  if (index < blocks_.size() && blocks_[index].kind == Kind::paragraph) blocks_[index].text = std::move(text);
}

void Document::bullets(std::vector<std::string> items) {
  Block b;
  b.kind = Kind::bullets;
  b.items = std::move(items);
  blocks_.push_back(std::move(b));
}

void Document::table(std::string caption, Table t, std::string csv_path) {
  Block b;
  b.kind = Kind::table;
  b.text = std::move(caption);
  b.table = std::move(t);
  b.csv = std::move(csv_path);
  blocks_.push_back(std::move(b));
}

void Document::figure(std::string png_path, std::string caption, std::string csv_path) {
  Block b;
  b.kind = Kind::figure;
  b.path = std::move(png_path);
  b.text = std::move(caption);
  b.csv = std::move(csv_path);
  blocks_.push_back(std::move(b));
}

void Document::preformatted(std::string text) {
  Block b;
  b.kind = Kind::preformatted;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

std::string Document::markdown() const {
  std::string out;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading: out += std::string(static_cast<std::size_t>(b.level), '#') + " " + b.text + "\n\n"; break;
      case Kind::paragraph: out += b.text + "\n\n"; break;
      case Kind::bullets:
        for (const std::string& i : b.items) out += "- " + i + "\n";
        out += "\n";
        break;
      case Kind::table:
        out += "**" + b.text + "**\n\n" + b.table.markdown() + "\nTable data: `" + b.csv + "`\n\n";
        break;
      case Kind::figure:
        out += "![" + b.text + "](" + b.path + ")\n\n*" + b.text + "* Data: `" + b.csv + "`\n\n";
        break;
      case Kind::preformatted: out += "```\n" + b.text + (b.text.ends_with('\n') ? "" : "\n") + "```\n\n"; break;
    }
  }
  return out;
}

std::string Document::html(const fs::path& root, std::string_view title) const {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
         "</title>\n<style>\n"
         "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1040px;margin:2em auto;padding:0 1em;"
         "line-height:1.45;color:#222}\n"
         "h1,h2,h3{line-height:1.2}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\n"
         "table{border-collapse:collapse;margin:.5em 0 .3em}th,td{border:1px solid #bbb;padding:.25em .6em}"
         "th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
         "figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}"
         "figcaption{font-size:.92em;color:#333;margin-top:.3em}\n"
         "p.data{font-size:.85em;color:#666;margin-top:0}code{background:#f4f4f4;padding:0 .2em}"
         "pre{background:#f6f6f6;padding:.6em;overflow-x:auto}\n"
         "</style>\n</head>\n<body>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading: {
        const std::string h = std::to_string(b.level);
        out += "<h" + h + ">" + inline_markdown_to_html(b.text) + "</h" + h + ">\n";
        break;
      }
      case Kind::paragraph: out += "<p>" + inline_markdown_to_html(b.text) + "</p>\n"; break;
      case Kind::bullets:
        out += "<ul>\n";
        for (const std::string& i : b.items) out += "<li>" + inline_markdown_to_html(i) + "</li>\n";
        out += "</ul>\n";
        break;
      case Kind::table:
        out += "<figure class=\"table\">\n<figcaption><strong>" + inline_markdown_to_html(b.text) +
               "</strong></figcaption>\n" + b.table.html() + "<p class=\"data\">Table data: <code>" +
               html_escape(b.csv) + "</code></p>\n</figure>\n";
        break;
      case Kind::figure:
        out += "<figure>\n<img alt=\"" + html_escape(b.text) + "\" src=\"data:image/png;base64," +
               base64_encode(read_bytes(root / b.path)) + "\">\n<figcaption>" + inline_markdown_to_html(b.text) +
               "</figcaption>\n<p class=\"data\">File: <code>" + html_escape(b.path) + "</code>, data: <code>" +
               html_escape(b.csv) + "</code></p>\n</figure>\n";
        break;
      case Kind::preformatted: out += "<pre>" + html_escape(b.text) + "</pre>\n"; break;
    }
  }
  return out + "</body>\n</html>\n";
}

}  // namespace ismc::report
