#pragma once
/// @file
/// A numeric CSV file read back into columns: the format of trajectory.csv (io/trajectory_csv.hpp) and of
/// report::Columns::csv() (io/document.hpp). Host-side; failures are InputError naming the file and line.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ismc::report {

/// A CSV file read back: the header and the columns, numbers parsed with strtod (empty cells as NaN).
struct CsvData {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  /// The column of that name; throws InputError(bad_file) if there is none.
  const std::vector<double>& column(std::string_view name) const;
  bool has(std::string_view name) const noexcept;
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
};

/// Largest CSV file read back: 1 GiB (10^6 samples of 40 columns of 20 characters are 0.8 GB).
inline constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 30;

/// Reads a numeric CSV with a header row (the format of trajectory.csv and Columns::csv()).
/// Throws InputError(bad_file) naming the file and line of the first cell that is not a number, for a path
/// that is not a regular file (a device, a FIFO) and for a file over kMaxCsvBytes, and InputError(output) if
/// the file cannot be read.
CsvData read_numeric_csv(const std::filesystem::path& path);

}  // namespace ismc::report
