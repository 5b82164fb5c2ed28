// The command line's number lists (io/number_list.hpp: --q, --seed, --window). A refusal is InputError(usage)
// naming the option; an accepted list has one finite value per comma-separated item, each the value strtod
// reads from that item (an independent parser), and its shortest text reads back to the same doubles.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/number_list.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ismc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<double> v;
  try {
    v = parse_number_list("--q", text, -1);
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(e.kind() == ErrorKind::usage, "kind %d: %s", e.exit_code(), e.what());
    ISMC_FUZZ_CHECK(fuzz::starts_with(e.what(), "--q: "), "%s", e.what());
    return 0;
  }
  std::size_t items = 1, start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) items += text[i] == ',';
  ISMC_FUZZ_CHECK(v.size() == items, "%zu values from %zu items", v.size(), items);
  std::string back;
  for (std::size_t k = 0; k < v.size(); ++k) {
    ISMC_FUZZ_CHECK(std::isfinite(v[k]), "value %zu", k);
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma + 1;
    ISMC_FUZZ_CHECK(item.find('\0') == std::string::npos, "item '%s' holds a NUL byte", item.c_str());
    char* end = nullptr;
    const double ref = std::strtod(item.c_str(), &end);
    ISMC_FUZZ_CHECK(ref == v[k], "item '%s': strtod %.17g, parse_number_list %.17g", item.c_str(), ref, v[k]);
    back += fmt::format("{}{}", k == 0 ? "" : ",", v[k]);
  }
  const std::vector<double> again = parse_number_list("--q", back, static_cast<int>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k)
    ISMC_FUZZ_CHECK(std::signbit(again[k]) == std::signbit(v[k]) && again[k] == v[k], "'%s' value %zu", back.c_str(), k);
  return 0;
}
