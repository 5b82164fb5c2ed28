// A scenario file re-written with overrides (io/scenario_rewrite.hpp): the re-written text, read without
// overrides, runs exactly as the original with them.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ismc/core/errors.hpp"
#include "ismc/io/model_file.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/scenario_rewrite.hpp"
#include "ismc/model/builtin.hpp"
#include "ismc/run/run.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;

const std::string kExample = std::string(ISMC_SOURCE_DIR) + "/examples/two_link_table3_ismc.yaml";
const std::string kBoard = "sensors={quantize: true, velocity: difference, lowpass_hz: 20}";
const std::string kShort = "sim.duration=2";

std::string slurp_example() {
  std::ifstream in(kExample);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ScenarioRewrite, OverridesReadBackToTheScenarioTheyMake) {
  const std::vector<std::string> sets = {kShort, kBoard, "controller.lambda=[3.0000000000000004, 0.1]"};
  const fs::path dir = fs::temp_directory_path() / ("ismc_rewrite_" + std::to_string(::getpid()));
  const std::string text = rewrite_scenario_yaml(kExample, sets, dir.string(), "a comment\nover two lines");
  EXPECT_EQ(text.rfind("# a comment\n# over two lines\n", 0), 0u);
  const Scenario a = load_scenario(kExample, sets);
  const Scenario b = parse_scenario(text, "rewritten", dir.string());
  const ScenarioResult ra = run_scenario(a), rb = run_scenario(b);
  EXPECT_EQ(ra.max_ee_error, rb.max_ee_error);
  EXPECT_EQ(ra.rms_ee_error, rb.rms_ee_error);
  EXPECT_EQ(ra.chattering_index, rb.chattering_index);
  EXPECT_EQ(b.sensors.lowpass_hz, 20.0);
  EXPECT_THROW(rewrite_scenario_yaml(kExample, {"name.x=1"}, dir.string()), InputError);
}

// As the scenario reader: an override with nothing after '=' is a usage error, not a null.
TEST(ScenarioRewrite, AnOverrideWithoutAValueIsAUsageError) {
  const fs::path dir = fs::temp_directory_path() / ("ismc_rewrite_empty_" + std::to_string(::getpid()));
  try {
    (void)rewrite_scenario_yaml(kExample, {"sim.period= "}, dir.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_EQ(std::string(e.what()),
              "--set sim.period= : expected a value after '=' (null or ~ for an empty one), found none");
  }
}

TEST(ScenarioRewrite, ARelativeModelFileIsNamedFromTheNewFolder) {
  const fs::path root = fs::temp_directory_path() / ("ismc_rewrite_model_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "a" / "models");
  fs::create_directories(root / "b" / "deeper");
  std::ofstream(root / "a" / "models" / "arm.yaml") << model_to_yaml(*builtin_model("two_link"));
  std::string text = slurp_example();
  text.replace(text.find("model: two_link"), 15, "model: models/arm.yaml");
  std::ofstream(root / "a" / "s.yaml") << text;
  const std::string out = rewrite_scenario_yaml((root / "a" / "s.yaml").string(), {kShort}, (root / "b" / "deeper").string());
  EXPECT_NE(out.find("model: ../../a/models/arm.yaml"), std::string::npos) << out;
  const Scenario a = load_scenario((root / "a" / "s.yaml").string(), {kShort});
  const Scenario b = parse_scenario(out, "rewritten", (root / "b" / "deeper").string());
  EXPECT_EQ(run_scenario(a).rms_ee_error, run_scenario(b).rms_ee_error);
  fs::remove_all(root);
}

}  // namespace
}  // namespace ismc
