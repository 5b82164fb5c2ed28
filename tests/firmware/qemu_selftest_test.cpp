// Boots the mps2 firmware image (build/firmware/ismc-mps2.elf, from `make firmware`) in QEMU's mps2-an385
// Cortex-M3 with semihosting and -icount shift=6,align=off,sleep=off, runs its self-test and checks:
// - it passes (exit code 0): every sample ran with status ok and finite duties in [-1, 1];
// - the counts are exact: a second boot reports the same instruction count for every sample;
// - the float ISMC step computed on the Cortex-M3 (soft-float; sin, cos, exp, tanh from core/fast_math.hpp
//   in integer arithmetic) agrees with the double-precision controller on the host, fed the same input,
//   within float rounding;
// - those elementary functions give on the chip the same bits as on the host (the self-test's fastmath
//   rows);
// - the ADC conversion and the speed estimate on the target agree with the host's.
// Skipped when qemu-system-arm or arm-none-eabi-gcc is missing; fails when the tools are there but the image
// was not built. The image is looked for in $ISMC_FIRMWARE_DIR, then <build dir>/firmware, then
// <source>/build/firmware.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../../firmware/app/config.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/core/fast_math.hpp"
#include "ismc/drive/motor_duty.hpp"
#include "ismc/model/builtin.hpp"
#include "firmware_image.hpp"

namespace ismc::firmware {
namespace {

namespace fs = std::filesystem;

struct QemuRun {
  int exit_code = -1;
  std::vector<std::string> lines;
  std::map<std::string, std::vector<std::string>> rows;  // first one or two words -> the rest
};

QemuRun boot_selftest(const fs::path& elf) {
  const std::string cmd = "timeout 120 qemu-system-arm -M mps2-an385 -nographic -monitor none -serial null "
                          "-semihosting-config enable=on,target=native,arg=ismc-mps2,arg=selftest "
                          "-icount shift=6,align=off,sleep=off -kernel '" +
                          elf.string() + "' 2>&1";
  QemuRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::string all;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) all.append(buf, n);
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::istringstream in(all);
  for (std::string l; std::getline(in, l);) {
    r.lines.push_back(l);
    std::istringstream ls(l);
    std::vector<std::string> w;
    for (std::string x; ls >> x;) w.push_back(x);
    if (w.size() >= 2 && (w[0] == "in" || w[0] == "out"))
      r.rows[w[0] + " " + w[1]] = std::vector<std::string>(w.begin() + 2, w.end());
    else if (!w.empty())
      r.rows[w[0] + (w[0] == "step" && w.size() > 1 ? " " + w[1] : "")] = std::vector<std::string>(w.begin() + 1, w.end());
  }
  return r;
}

float bits(const std::string& hex) { return std::bit_cast<float>(static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16))); }

VecN<float, 6> vec(const QemuRun& r, const std::string& key) {
  VecN<float, 6> v = VecN<float, 6>::Constant(std::nanf(""));
  const auto it = r.rows.find(key);
  if (it == r.rows.end() || it->second.size() != 6) return v;
  for (int i = 0; i < 6; ++i) v(i) = bits(it->second[static_cast<std::size_t>(i)]);
  return v;
}

std::vector<unsigned> counts(const QemuRun& r, const std::string& key) {
  std::vector<unsigned> c;
  const auto it = r.rows.find(key);
  if (it != r.rows.end())
    for (const std::string& s : it->second) c.push_back(static_cast<unsigned>(std::stoul(s)));
  return c;
}

std::string field(const std::vector<std::string>& words, const std::string& name) {
  for (std::size_t i = 0; i + 1 < words.size(); ++i)
    if (words[i] == name) return words[i + 1];
  return {};
}

class QemuSelftest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!ismc::test::have_program("qemu-system-arm") || !ismc::test::have_program("arm-none-eabi-gcc")) return;
    image_ = ismc::test::firmware_image();
    if (!image_.empty()) run_ = new QemuRun(boot_selftest(image_));
  }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
  }
  void SetUp() override {
    if (!ismc::test::have_program("qemu-system-arm") || !ismc::test::have_program("arm-none-eabi-gcc")) GTEST_SKIP() << "no qemu-system-arm / arm-none-eabi-gcc";
    ASSERT_FALSE(image_.empty()) << "ismc-mps2.elf not found: run `make firmware` (or set ISMC_FIRMWARE_DIR)";
    ASSERT_NE(run_, nullptr);
  }
  static inline fs::path image_;
  static inline QemuRun* run_ = nullptr;
};

TEST_F(QemuSelftest, Passes) {
  std::string text;
  for (const std::string& l : run_->lines) text += l + "\n";
  EXPECT_EQ(run_->exit_code, 0) << text;
  ASSERT_FALSE(run_->lines.empty());
  EXPECT_EQ(run_->rows.count("PASS"), 1u) << text;
  // The cost report, for the log of this test (the budget is checked by the PIL acceptance run).
  const auto& s = run_->rows["summary"];
  const auto& b = run_->rows["breakdown"];
  ASSERT_FALSE(s.empty());
  ASSERT_FALSE(b.empty());
  RecordProperty("instructions_per_step_max", field(s, "total_max"));
  RecordProperty("instructions_per_step_mean", field(s, "total_mean"));
  std::printf("ISMC step on the Cortex-M3 (instructions): %s\n", text.c_str());
  EXPECT_GT(std::stoul(field(s, "total_max")), 0u);
  EXPECT_GE(std::stoul(field(s, "total_max")), std::stoul(field(s, "total_mean")));
  // The whole ISMC step (sensor processing, control, output) within its budget of 50,000 Cortex-M3
  // instructions (docs/PERFORMANCE.md; the counts are exact under -icount, so this cannot flicker).
  EXPECT_LT(std::stoul(field(s, "total_max")), 50000u);
}

TEST_F(QemuSelftest, InstructionCountsAreExactlyRepeatable) {
  const QemuRun again = boot_selftest(image_);
  ASSERT_EQ(again.exit_code, 0);
  int steps = 0;
  for (const auto& [key, words] : run_->rows) {
    if (key.rfind("step ", 0) != 0) continue;
    ++steps;
    const auto it = again.rows.find(key);
    ASSERT_NE(it, again.rows.end()) << key;
    EXPECT_EQ(it->second, words) << key;
  }
  EXPECT_EQ(steps, 20);
}

TEST_F(QemuSelftest, TargetAdcAndSpeedMatchTheHost) {
  const std::vector<unsigned> c = counts(*run_, "in counts"), cp = counts(*run_, "in counts_prev");
  ASSERT_EQ(c.size(), 6u);
  ASSERT_EQ(cp.size(), 6u);
  const Model<float, 6> model(model_params());
  const drive::AdcCalibration<float, 6> cal = default_calibration(model);
  const VecN<float, 6> q = vec(*run_, "in q"), qd = vec(*run_, "in qd");
  const float dt = bits(run_->rows["in dt"].at(0));
  EXPECT_EQ(dt, 1.0f / 1000.0f);
  for (int i = 0; i < 6; ++i) {
    const auto ci = static_cast<std::uint16_t>(c[static_cast<std::size_t>(i)]);
    const auto pi = static_cast<std::uint16_t>(cp[static_cast<std::size_t>(i)]);
    // Soft-float rounds like the host's IEEE-754 arithmetic: the same angle to the bit.
    EXPECT_EQ(q(i), cal.joint[i].angle(ci)) << i;
    // The board's difference speed is the count difference times gain / T (pipeline::Sensing::from_counts):
    // against that speed in double, exact for the counts.
    const double v = (static_cast<double>(ci) - static_cast<double>(pi)) *
                     static_cast<double>(cal.joint[i].gain_rad_per_count) / 1e-3;
    EXPECT_NEAR(qd(i), v, 1e-5 * (1.0 + std::abs(v))) << i;
  }
}

TEST_F(QemuSelftest, ElementaryFunctionsGiveTheSameBitsOnTheTargetAndTheHost) {
  int rows = 0;
  for (int k = 0;; ++k) {
    std::string key("fastmath");
    key.append(std::to_string(k));  // append, not operator+ (a false -Wrestrict in GCC 12 at -O3)
    const auto it = run_->rows.find(key);
    if (it == run_->rows.end()) break;
    ++rows;
    ASSERT_EQ(it->second.size(), 5u) << k;
    const float x = bits(it->second[0]);
    const math::SinCos<float> sc = math::sincos(x);
    const float host[4] = {sc.sin, sc.cos, math::exp(x), math::tanh(x)};
    const char* names[4] = {"sin", "cos", "exp", "tanh"};
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(std::bit_cast<std::uint32_t>(bits(it->second[static_cast<std::size_t>(j) + 1])),
                std::bit_cast<std::uint32_t>(host[j]))
          << names[j] << "(" << x << ")";
  }
  EXPECT_GE(rows, 11);
  // One call each costs about a hundred instructions (newlib's soft-float sinf + cosf, expf, tanhf: 2,200,
  // 850-1,200, 1,800-2,000); the figures are in docs/PERFORMANCE.md.
  const auto& e = run_->rows["elementary"];
  ASSERT_FALSE(e.empty());
  for (const char* f : {"sincos", "exp", "tanh"}) {
    const std::string v = field(e, f);
    ASSERT_FALSE(v.empty()) << f;
    std::string name("instructions_");
    name.append(f);
    RecordProperty(name, v);
    EXPECT_GT(std::stoul(v), 0u) << f;
  }
}

TEST_F(QemuSelftest, FloatStepOnTheTargetMatchesTheDoubleController) {
  // The double controller on the host's built-in model (double) and the firmware's gains.
  const Model<double, 6> md = builtin_model("iust6r")->model<double, 6>();
  const Controller::Params pf = default_params();
  Ismc<double, 6>::Params pd;
  for (std::size_t k = 0; k < param_count<Controller::Params>(); ++k)
    pd.*(param_table<Ismc<double, 6>::Params>[k].member) =
        (pf.*(param_table<Controller::Params>[k].member)).template cast<double>();
  Ismc<double, 6> cd(md, pd);
  ControlInput<double, 6> in;
  in.q = vec(*run_, "in q").cast<double>();
  in.qd = vec(*run_, "in qd").cast<double>();
  in.q_des = vec(*run_, "in q_des").cast<double>();
  in.qd_des = vec(*run_, "in qd_des").cast<double>();
  in.qdd_des = vec(*run_, "in qdd_des").cast<double>();
  in.dt = 1e-3;
  ASSERT_TRUE(in.q.allFinite() && in.qd.allFinite() && in.q_des.allFinite());
  ControlOutput<double, 6> out;
  ASSERT_EQ(cd.update(in, out), Status::ok);
  const VecN<float, 6> tau_f = vec(*run_, "out tau");
  // Float rounding through one Newton-Euler pass and the law: a few hundred operations of magnitude at most
  // |tau| + |M a| (see tests/control/float_test.cpp), so 2e-4 of the largest torque is ample and still ten
  // times below any modelling or coding difference worth finding.
  const double scale = 1.0 + out.tau.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(tau_f(i), out.tau(i), 2e-4 * scale) << "joint " << i + 1;
  // And the duty the target applied is eq. (4.1) of that torque at the measured speed.
  const drive::MotorLine<double, 6> line = drive::MotorLine<double, 6>::from_model(md);
  VecN<double, 6> duty;
  drive::torque_to_duty(line, out.tau, in.qd, duty);
  const VecN<float, 6> duty_f = vec(*run_, "out duty");
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(duty_f(i), duty(i), 1e-4) << "joint " << i + 1;
}

}  // namespace
}  // namespace ismc::firmware
