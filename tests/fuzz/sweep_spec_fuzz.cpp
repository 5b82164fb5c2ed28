// The sweep spec reader (io/sweep_spec.hpp) on any bytes. A refusal is InputError(bad_file) naming the
// source; for an accepted spec, the run count is grid points x draws (when that product fits), the overrides of its first runs are KEY=VALUE texts whose value is one YAML
// document the scenario reader parses (the spec never makes a --set the scenario would refuse as text).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "ismc/core/errors.hpp"
#include "ismc/io/sweep_spec.hpp"
#include "ismc/io/yaml_util.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ismc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SweepSpec spec;
  try {
    spec = parse_sweep_spec(text, "fuzz.yaml", ISMC_SOURCE_DIR "/examples");
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(e.kind() == ErrorKind::bad_file, "kind %d: %s", e.exit_code(), e.what());
    ISMC_FUZZ_CHECK(fuzz::starts_with(e.what(), "fuzz.yaml"), "%s", e.what());
    return 0;
  }
  (void)spec.canonical();
  const std::size_t runs = spec.run_count();
  std::size_t product = 0;
  if (!__builtin_mul_overflow(spec.grid_points(), static_cast<std::size_t>(spec.draws), &product))
    ISMC_FUZZ_CHECK(runs == product, "runs %zu, grid points x draws %zu", runs, product);
  for (std::size_t run = 0; run < std::min<std::size_t>(runs, 3); ++run)
    for (const std::string& o : spec.overrides(run, 6)) {
      const std::size_t eq = o.find('=');
      ISMC_FUZZ_CHECK(eq != std::string::npos && eq > 0 && eq + 1 < o.size(), "override '%s'", o.c_str());
      try {
        (void)yaml::parse(o.substr(eq + 1), "--set " + o);
      } catch (const InputError& e) {
        ISMC_FUZZ_CHECK(false, "override '%s' does not parse: %s", o.c_str(), e.what());
      }
    }
  return 0;
}
