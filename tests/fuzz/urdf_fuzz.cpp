// The URDF reader (io/urdf_model.hpp) on any bytes. A refusal is InputError(bad_file) naming the source; an
// accepted robot is a model the model format writes and reads back, whose name and notes go into JSON.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ismc/core/errors.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/io/urdf_model.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ismc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  UrdfModel m;
  try {
    m = parse_urdf(text, "fuzz.urdf");
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(e.kind() == ErrorKind::bad_file, "kind %d: %s", e.exit_code(), e.what());
    ISMC_FUZZ_CHECK(fuzz::starts_with(e.what(), "fuzz.urdf"), "%s", e.what());
    return 0;
  }
  const std::string yaml = model_to_yaml(m.robot);
  try {
    ISMC_FUZZ_CHECK(model_to_yaml(parse_model(yaml, "written.yaml")) == yaml, "YAML:\n%s", yaml.c_str());
  } catch (const InputError& e) {
    ISMC_FUZZ_CHECK(false, "the model of an accepted URDF was refused: %s\n%s", e.what(), yaml.c_str());
  }
  (void)nlohmann::json{{"model", m.robot.name}, {"notes", m.notes}}.dump();
  return 0;
}
