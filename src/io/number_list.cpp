// A list of numbers from the command line (io/number_list.hpp).
#include "ismc/io/number_list.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"

namespace ismc {

std::vector<double> parse_number_list(std::string_view option, std::string_view text, int expected_count) {
  if (text.find_first_not_of(' ') == std::string_view::npos)
    throw InputError(ErrorKind::usage, fmt::format("{}: expected comma-separated numbers, found an empty value", option));
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    std::string_view s = item;
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
    if (s.empty() || ec == std::errc::invalid_argument || end != s.data() + s.size())
      throw InputError(ErrorKind::usage, fmt::format("{}: expected a number at position {}, found '{}'", option,
                                                     out.size() + 1, item));
    if (ec == std::errc::result_out_of_range)
      throw InputError(ErrorKind::usage, fmt::format("{}: expected a number within the range of a double at position "
                                                     "{}, found '{}'",
                                                     option, out.size() + 1, item));
    if (!std::isfinite(v))
      throw InputError(ErrorKind::usage, fmt::format("{}: expected a finite number at position {}, found '{}'",
                                                     option, out.size() + 1, item));
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (expected_count >= 0 && static_cast<int>(out.size()) != expected_count)
    throw InputError(ErrorKind::usage, fmt::format("{}: expected {} comma-separated values, found {}", option,
                                                   expected_count, out.size()));
  return out;
}

}  // namespace ismc
