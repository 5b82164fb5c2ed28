// The model reader (io/model_file.hpp) on any bytes, YAML or JSON. A refusal is InputError(bad_file) naming
// the source; an accepted model is written as YAML and as JSON, and each text reads back to a model that
// writes the same text again (the writer and the reader agree), and its name goes into JSON (UTF-8).
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "ismc/io/model_file.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ismc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  RobotDescription robot;
  try {
    robot = parse_model(text, "fuzz.yaml");
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(e.kind() == ErrorKind::bad_file, "kind %d: %s", e.exit_code(), e.what());
    ISMC_FUZZ_CHECK(fuzz::starts_with(e.what(), "fuzz.yaml"), "%s", e.what());
    return 0;
  }
  const std::string yaml = model_to_yaml(robot);
  const std::string json = model_to_json(robot);
  try {
    ISMC_FUZZ_CHECK(model_to_yaml(parse_model(yaml, "written.yaml")) == yaml, "YAML:\n%s", yaml.c_str());
    ISMC_FUZZ_CHECK(model_to_json(parse_model(json, "written.json")) == json, "JSON:\n%s", json.c_str());
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(false, "a written model was refused: %s", e.what());
  }
  (void)nlohmann::json{{"model", robot.name}}.dump();  // throws (an uncaught exception) on bytes not UTF-8
  return 0;
}
