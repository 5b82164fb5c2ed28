// A numeric CSV read back into columns (io/csv_read.hpp).
#include "ismc/io/csv_read.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <system_error>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/staged_directory.hpp"

namespace ismc::report {

namespace fs = std::filesystem;

const std::vector<double>& CsvData::column(std::string_view name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return columns[j];
  throw InputError(ErrorKind::bad_file, fmt::format("CSV data: no column '{}'", name));
}

bool CsvData::has(std::string_view name) const noexcept {
  for (const std::string& n : names)
    if (n == name) return true;
  return false;
}

CsvData read_numeric_csv(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read the CSV file: not a regular file", path.string()));
  if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > kMaxCsvBytes)
    throw InputError(ErrorKind::bad_file, fmt::format("{}: cannot read the CSV file: expected at most {} bytes, found {}",
                                                      path.string(), kMaxCsvBytes, size));
  const std::string text = read_bytes(path);
  CsvData d;
  std::size_t pos = 0;
  long line = 0;
  const auto next_line = [&](std::string_view& out) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    out = std::string_view(text).substr(pos, end - pos);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    pos = end + 1;
    ++line;
    return true;
  };
  std::string_view l;
  if (!next_line(l)) throw InputError(ErrorKind::bad_file, fmt::format("{}: empty CSV file", path.string()));
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = l.find(',', start);
    d.names.emplace_back(l.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  d.columns.resize(d.names.size());
  std::string cell;
  while (next_line(l)) {
    if (l.empty()) continue;
    std::size_t j = 0, s = 0;
    while (j < d.names.size()) {
      const std::size_t comma = l.find(',', s);
      const std::string_view f = l.substr(s, comma == std::string_view::npos ? std::string_view::npos : comma - s);
      double v = std::nan("");
      if (!f.empty()) {
        cell.assign(f);
        char* end = nullptr;
        v = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || *end != '\0')
          throw InputError(ErrorKind::bad_file, fmt::format("{}:{}: column {} ('{}'): expected a number, found '{}'",
                                                            path.string(), line, j + 1, d.names[j], cell));
      }
      d.columns[j].push_back(v);
      ++j;
      if (comma == std::string_view::npos) break;
      s = comma + 1;
    }
    for (; j < d.names.size(); ++j) d.columns[j].push_back(std::nan(""));
  }
  return d;
}

}  // namespace ismc::report
