// Inputs that once hung, swelled or half-ran the program (tests/fuzz, docs/reliability.md), run as a user runs
// them: each is refused at once (under `timeout`, so that a regression fails instead of hanging), with the exit
// code of its kind (docs/cli.md: usage 2, bad file 3) and a message naming where, and writes nothing.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "program.hpp"

namespace {

namespace fs = std::filesystem;
using ismc::test::Outcome;
using ismc::test::slurp;

class ReaderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ismc_reader_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// The program under `timeout 60`: a hang ends as exit code 124.
  Outcome ismc(std::vector<std::string> args) const {
    args.insert(args.begin(), {"60", ISMC_BINARY});
    return ismc::test::run_program("timeout", args, dir_);
  }
  fs::path write(const char* name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  static std::string example() { return std::string(ISMC_SOURCE_DIR) + "/examples/two_link_table3_ismc.yaml"; }

  fs::path dir_;
};

TEST_F(ReaderCli, ALeadingCommaThatYamlCpp07LoopsOnIsRefusedAtItsLine) {
  const Outcome model = ismc({"model", "show", write("comma.yaml", "\n,\n").string()});
  EXPECT_EQ(model.code, 3);
  EXPECT_NE(model.err.find("comma.yaml:2: document: expected valid YAML or JSON, found ',' where a document or a "
                           "value was expected at column 1"),
            std::string::npos)
      << model.err;
  const fs::path out = dir_ / "out";
  const Outcome sim = ismc({"simulate", write("flow.yaml", "[a] ,\n").string(), "--out", out.string()});
  EXPECT_EQ(sim.code, 3);
  EXPECT_NE(sim.err.find("flow.yaml:1: document: expected valid YAML or JSON, found ','"), std::string::npos) << sim.err;
  const Outcome set = ismc({"simulate", example(), "--out", out.string(), "--set", "sim.period=,"});
  EXPECT_EQ(set.code, 3);
  EXPECT_NE(set.err.find("--set sim.period=,:1: document: expected valid YAML or JSON, found ','"), std::string::npos)
      << set.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReaderCli, ADeviceIsNotARegularFile) {
  const Outcome model = ismc({"model", "show", "/dev/zero"});
  EXPECT_EQ(model.code, 3);
  EXPECT_NE(model.err.find("/dev/zero: cannot read the model file: not a regular file"), std::string::npos) << model.err;
  const fs::path out = dir_ / "out";
  const Outcome sim = ismc({"simulate", "/dev/urandom", "--out", out.string()});
  EXPECT_EQ(sim.code, 3);
  EXPECT_NE(sim.err.find("/dev/urandom: cannot read the scenario: not a regular file"), std::string::npos) << sim.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReaderCli, AByteThatIsNotUtf8IsRefusedBeforeTheRunAndNothingIsWritten) {
  std::string text = slurp(example());
  const std::size_t at = text.find("description:");
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  text.replace(at, 12, "description: caf\xe9");
  const fs::path out = dir_ / "out";
  const Outcome r = ismc({"simulate", write("latin1.yaml", text).string(), "--out", out.string()});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("latin1.yaml:" + std::to_string(line) +
                       ": document: expected UTF-8 text, found the byte 0xe9 at column 17"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReaderCli, AnEmptyValueIsAUsageError) {
  const fs::path out = dir_ / "out";
  const Outcome set = ismc({"simulate", example(), "--out", out.string(), "--set", "sim.period="});
  EXPECT_EQ(set.code, 2);
  EXPECT_NE(set.err.find("--set sim.period=: expected a value after '='"), std::string::npos) << set.err;
  EXPECT_FALSE(fs::exists(out));
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"dynamics", "--model", "two_link", "--q", ""},
           {"dynamics", "--model", "two_link", "--q", "0,0", "--qd", ""},
           {"ik", "--model", "two_link", "--xyz", "0.5,0.2,0", "--seed", ""},
           {"simulate", example(), "--out", ""}}) {
    const Outcome r = ismc(args);
    EXPECT_EQ(r.code, 2) << args[0] << " " << args[args.size() - 2] << ": " << r.err;
    EXPECT_NE(r.err.find(args[args.size() - 2]), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
