// The scenario reader (io/scenario.hpp) with --set overrides. The input is a scenario file whose first lines
// may be comments "#set KEY=VALUE": each is also given as an override (ismc simulate --set KEY=VALUE), so one
// input feeds both borders. Relative paths are looked for in examples/. A refusal is InputError(bad_file),
// or InputError(usage) for an override; an accepted scenario's texts go into JSON (UTF-8).
// The reader samples the reference over sim.duration (12 s in the two-link examples: 11 s here under the
// sanitizers at -O1), so a last override holds every run to 0.25 s; how long a run may be is a limit of its
// own, not this reader's.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ismc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  for (std::size_t pos = 0; text.compare(pos, 5, "#set ") == 0;) {
    const std::size_t end = text.find('\n', pos);
    overrides.push_back(text.substr(pos + 5, end == std::string::npos ? std::string::npos : end - pos - 5));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  overrides.push_back("sim.duration=0.25");
  try {
    const Scenario sc = parse_scenario(text, "fuzz.yaml", ISMC_SOURCE_DIR "/examples", overrides);
    (void)nlohmann::json{{"name", sc.name}, {"description", sc.description}, {"model", sc.model},
                         {"output", sc.output_dir}}
        .dump();
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(e.kind() == ErrorKind::bad_file || e.kind() == ErrorKind::usage, "kind %d: %s", e.exit_code(),
                    e.what());
  }
  return 0;
}
