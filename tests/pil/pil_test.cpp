// Processor-in-the-loop (pil/pil.hpp): the 6R tracking scenario of Section 6.2.2 with ISMC, 3 s, the firmware
// in QEMU's Cortex-M3 against the host twin of its sample pipeline (the same controller in float): joint
// angles within 1e-3 rad and commanded torques within 1 % of their peak at every sample; the firmware's
// counters and cost per step in the summary. Then the faults of the safety list over the emulated link:
// corrupt frames, a silent host, an ADC reading out of range, a NaN gain; each ends with zero duty and the
// matching fault code, and nothing else is acted upon.
// Skipped only when qemu-system-arm is not installed; with it installed a missing image is a failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/link/messages.hpp"
#include "ismc/pil/pil.hpp"
#include "ismc/analysis/dlcc.hpp"
#include "ismc/control/registry.hpp"
#include "ismc/run/run.hpp"
#include "ismc/drive/adc.hpp"
#include "ismc/model/iust6r_table.hpp"
#include "firmware_image.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;

class Pil : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!ismc::test::have_program("qemu-system-arm")) GTEST_SKIP() << "no qemu-system-arm";
    elf_ = ismc::test::firmware_image();
    ASSERT_FALSE(elf_.empty()) << "qemu-system-arm is installed but no ismc-mps2.elf was built (make firmware)";
    dir_ = fs::temp_directory_path() / ("ismc_pil_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  PilOptions qemu_options() const {
    PilOptions o;
    o.target = PilTarget::qemu;
    o.elf = elf_.string();
    return o;
  }
  static Scenario track(double duration) {
    return load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml",
                         {"sim.duration=" + std::to_string(duration)});
  }
  fs::path elf_, dir_;
};

/// The target's run agrees with the twin's at every sample: angles within 1 mrad, commands within 1 % of the
/// twin's peak per joint (two compilers of the same float code: the target's libgcc soft float and the host's
/// hardware float may round differently).
void expect_target_matches_twin(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.rows(), b.rows());
  for (int i = 1; i <= 6; ++i) {
    std::string q = "q", u = "ucmd";  // appended (GCC 12 warns falsely on "q" + to_string in a loop)
    q += std::to_string(i);
    u += std::to_string(i);
    const std::span<const double> aq = a.column(q), bq = b.column(q), au = a.column(u), bu = b.column(u);
    double peak = 0, dq = 0, du = 0;
    for (std::size_t k = 0; k < a.rows(); ++k) {
      peak = std::max(peak, std::abs(bu[k]));
      dq = std::max(dq, std::abs(aq[k] - bq[k]));
      du = std::max(du, std::abs(au[k] - bu[k]));
    }
    EXPECT_LE(dq, 1e-3) << "joint " << i;
    EXPECT_LE(du, 0.01 * peak) << "joint " << i << ", peak " << peak;
  }
}

TEST_F(Pil, TrackingOnTheCortexM3MatchesTheHostTwinAtEverySample) {
  const Scenario sc = track(3.0);
  Trace a, b;
  const PilResult fw = run_pil(sc, qemu_options(), &a);
  PilOptions t;
  t.target = PilTarget::twin;
  const PilResult tw = run_pil(sc, t, &b);
  ASSERT_EQ(fw.result.status, "ok") << fw.fault;
  ASSERT_EQ(tw.result.status, "ok") << tw.fault;
  ASSERT_EQ(a.rows(), 3001u);
  ASSERT_EQ(b.rows(), a.rows());
  expect_target_matches_twin(a, b);
  // The firmware's side: every frame arrived, nothing dropped, no fault, a cost for every step.
  const nlohmann::json s = pil_summary_json(sc, fw);
  const nlohmann::json& f = s.at("firmware");
  EXPECT_EQ(f.at("board"), "mps2-an385");
  EXPECT_EQ(f.at("cost_unit"), "instructions");
  EXPECT_EQ(f.at("frames_dropped").get<long>(), 0);
  EXPECT_EQ(f.at("fault_count").get<long>(), 0);
  EXPECT_EQ(f.at("samples").get<long>(), 3001);
  EXPECT_GE(f.at("frames_received").get<long>(), 3001);
  const double mean = f.at("instructions_per_step").at("mean").get<double>();
  const long max = f.at("instructions_per_step").at("max").get<long>();
  EXPECT_GT(mean, 1000.0);
  EXPECT_GE(static_cast<double>(max), mean);
}

// The board's torque against the double-precision host controller (the same law and sensing pipeline in double
// on the same counts, pil_run.cpp): within 0.1 % of each motor's stall torque u_s (Table 4) at every sample of the
// tracking and the point-to-point scenarios of Section 6.2 (1.5 s each: the start, where the ISMC correction is
// largest, and the converged motion), and the ISMC step within its 15,000 instructions.
TEST_F(Pil, TorqueOnTheCortexM3IsWithinATenthOfAPercentOfStallOfTheDoubleController) {
  for (const char* file : {"iust6r_track.yaml", "iust6r_ptp.yaml"}) {
    const Scenario sc = load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/" + file, {"sim.duration=1.5"});
    const PilResult r = run_pil(sc, qemu_options());
    ASSERT_EQ(r.result.status, "ok") << file << " " << r.fault;
    const nlohmann::json s = pil_summary_json(sc, r);
    const nlohmann::json& t = s.at("firmware").at("torque_vs_double");
    EXPECT_EQ(t.at("samples").get<long>(), 1501) << file;
    const double fraction = t.at("max_fraction_of_stall").get<double>();
    std::printf("%s: torque vs double %.3g of stall (max %.3g N m)\n", file, fraction, t.at("max_abs_nm").get<double>());
    EXPECT_LE(fraction, 1e-3) << file;
    EXPECT_GT(fraction, 0.0) << file;  // float and double do differ: the comparison ran
    EXPECT_LE(s.at("firmware").at("instructions_per_step").at("max").get<long>(), 15000) << file;
  }
}

// The speed estimator travels over the link (set_sensing): the firmware in QEMU and the host twin run the
// same Levant differentiator (order 1 and 2, the float inverse cube root has the same bits on both) and
// alpha-beta filter, so the trajectories agree to the last bit and the speed the firmware reports is the
// twin's; a longer sensing phase than the difference's shows that the estimator really ran on the target.
TEST_F(Pil, TheScenariosSpeedEstimatorRunsOnTheTargetAsOnTheTwin) {
  double difference_sensing = 0;
  for (const char* sensors : {"sensors={quantize: true, velocity: difference}", "sensors={quantize: true, velocity: levant}",
                              "sensors={quantize: true, velocity: levant, levant: {order: 2}}",
                              "sensors={quantize: true, velocity: alpha_beta, lowpass_hz: 20}"}) {
    SCOPED_TRACE(sensors);
    const Scenario sc =
        load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml", {"sim.duration=0.3", sensors});
    Trace a, b;
    const PilResult fw = run_pil(sc, qemu_options(), &a);
    PilOptions t;
    t.target = PilTarget::twin;
    const PilResult tw = run_pil(sc, t, &b);
    ASSERT_EQ(fw.result.status, "ok") << fw.fault;
    ASSERT_EQ(tw.result.status, "ok") << tw.fault;
    ASSERT_EQ(a.rows(), b.rows());
    for (int i = 1; i <= 6; ++i)
      for (const std::string c : {"q", "qd", "ucmd"}) {
        const std::span<const double> x = a.column(c + std::to_string(i)), y = b.column(c + std::to_string(i));
        for (std::size_t k = 0; k < a.rows(); ++k) ASSERT_EQ(x[k], y[k]) << c << i << " sample " << k;
      }
    EXPECT_EQ(fw.firmware.counters.refused, 0u);
    if (difference_sensing == 0)
      difference_sensing = fw.firmware.sensor_mean;
    else
      EXPECT_GT(fw.firmware.sensor_mean, difference_sensing);
  }
}

/// A started PIL session with the scenario's configuration, for the fault tests.
struct Session {
  std::unique_ptr<PilLink> link;
  link::PilSample sample;  // a valid sample near the middle of every joint's range

  explicit Session(const PilOptions& o, std::uint16_t link_timeout_ms) {
    link = PilLink::open(o);
    (void)link->hello();
    EXPECT_EQ(link->command(link::Rearm{}).result, link::Result::ok);
    link::Start s;
    s.mode = link::RunMode::pil;
    s.rate_hz = 1000;
    s.link_timeout_ms = link_timeout_ms;
    EXPECT_EQ(link->command(s).result, link::Result::ok);
    for (int i = 0; i < 6; ++i) {
      sample.counts[i] = 2048;
      sample.q_des[i] = 0.01f;
    }
  }
  /// Runs two good samples; returns the last answer (running, non-zero duty).
  link::PilDuties warm_up() {
    (void)link->sample(sample);
    return link->sample(sample);
  }
};

bool all_zero(const float (&d)[link::kJoints]) {
  for (float v : d)
    if (v != 0.0f) return false;
  return true;
}

TEST_F(Pil, CorruptAndOutOfOrderFramesAreCountedAndNeverActedUpon) {
  // Under QEMU -icount sleep=off emulated time runs 2 to 5 times faster than the wall clock while the firmware
  // waits (docs/pil.md): 3000 emulated ms leave the first part of the test about a second of real time.
  Session s(qemu_options(), 3000);
  const link::PilDuties good = s.warm_up();
  ASSERT_EQ(good.state, static_cast<std::uint8_t>(link::SafetyState::running));
  ASSERT_FALSE(all_zero(good.duty));
  // A sample frame with one payload byte flipped (its CRC no longer matches), and a repeated sequence number.
  std::uint8_t wire[link::kMaxWireFrame];
  link::PilSample bad = s.sample;
  bad.counts[0] = 100;  // would be a large error if it were acted upon
  std::size_t n = link::encode_message(bad, s.link->next_seq(), wire, sizeof wire);
  wire[n / 2] ^= 0x40;
  if (wire[n / 2] == 0) wire[n / 2] = 0x41;  // keep the COBS framing: no new delimiter
  s.link->write_bytes(wire, n);
  s.link->skip_seq(1);
  n = link::encode_message(bad, static_cast<std::uint16_t>(s.link->next_seq() - 2), wire, sizeof wire);
  s.link->write_bytes(wire, n);
  s.link->drain(0.1);
  EXPECT_TRUE(s.link->unclaimed_duties().empty()) << "the firmware answered a corrupt or repeated frame";
  // The link still works and the controller saw neither frame: the next answer continues the good samples.
  const link::PilDuties after = s.link->sample(s.sample);
  EXPECT_EQ(after.state, static_cast<std::uint8_t>(link::SafetyState::running));
  EXPECT_EQ(after.sample, good.sample + 1);
  const link::Counters c = s.link->counters();
  EXPECT_GE(c.crc_errors + c.length_errors, 1u);
  EXPECT_EQ(c.seq_dropped, 1u);
  EXPECT_TRUE(s.link->fault_reports().empty())
      << "fault " << static_cast<int>(s.link->fault_reports().front().fault) << " joint "
      << static_cast<int>(s.link->fault_reports().front().joint);
  // Only corrupt frames from now on: the link times out, the outputs go to zero with fault link_timeout.
  // How long that takes in real time depends on how fast emulated time runs while the firmware waits
  // (docs/pil.md), so frames are sent every 50 ms until the report comes, for at most 30 s.
  for (int k = 0; k < 600 && s.link->fault_reports().empty(); ++k) {
    n = link::encode_message(bad, s.link->next_seq(), wire, sizeof wire);
    wire[n - 3] ^= 0x01;
    if (wire[n - 3] == 0) wire[n - 3] = 0x02;
    s.link->write_bytes(wire, n);
    s.link->skip_seq(1);
    s.link->drain(0.05);
    EXPECT_TRUE(s.link->unclaimed_duties().empty()) << "the firmware answered a corrupt frame";
  }
  ASSERT_FALSE(s.link->fault_reports().empty());
  EXPECT_EQ(s.link->fault_reports().front().fault, static_cast<std::uint8_t>(link::Fault::link_timeout));
  const link::PilDuties z = s.link->sample(s.sample);
  EXPECT_EQ(z.state, static_cast<std::uint8_t>(link::SafetyState::disarmed));
  EXPECT_EQ(z.fault, static_cast<std::uint8_t>(link::Fault::link_timeout));
  EXPECT_TRUE(all_zero(z.duty));
}

TEST_F(Pil, ASilentHostTripsTheLinkTimeoutAndZeroesTheOutputs) {
  Session s(qemu_options(), 300);
  ASSERT_FALSE(all_zero(s.warm_up().duty));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  s.link->drain(0.2);
  ASSERT_EQ(s.link->fault_reports().size(), 1u);
  EXPECT_EQ(s.link->fault_reports()[0].fault, static_cast<std::uint8_t>(link::Fault::link_timeout));
  const link::PilDuties z = s.link->sample(s.sample);
  EXPECT_EQ(z.state, static_cast<std::uint8_t>(link::SafetyState::disarmed));
  EXPECT_TRUE(all_zero(z.duty));
  // It stays there until an explicit rearm and start.
  EXPECT_TRUE(all_zero(s.link->sample(s.sample).duty));
}

TEST_F(Pil, AnAdcReadingOutOfRangeTripsNamingTheJointAndTheCount) {
  Session s(qemu_options(), 5000);
  ASSERT_FALSE(all_zero(s.warm_up().duty));
  link::PilSample bad = s.sample;
  bad.counts[2] = 4095;  // beyond joint 3's limit of 135 degrees plus the margin
  const link::PilDuties z = s.link->sample(bad);
  EXPECT_EQ(z.state, static_cast<std::uint8_t>(link::SafetyState::disarmed));
  EXPECT_EQ(z.fault, static_cast<std::uint8_t>(link::Fault::adc_range));
  EXPECT_TRUE(all_zero(z.duty));
  s.link->drain(0.1);
  ASSERT_EQ(s.link->fault_reports().size(), 1u);
  EXPECT_EQ(s.link->fault_reports()[0].fault, static_cast<std::uint8_t>(link::Fault::adc_range));
  EXPECT_EQ(s.link->fault_reports()[0].joint, 2);
  EXPECT_EQ(s.link->fault_reports()[0].count, 4095);
  EXPECT_TRUE(all_zero(s.link->sample(s.sample).duty));  // good readings again: still zero until rearm
}

TEST_F(Pil, ANanGainIsRefusedTripsAndIsNotApplied) {
  Session s(qemu_options(), 5000);
  const link::PilDuties before = s.warm_up();
  ASSERT_FALSE(all_zero(before.duty));
  link::SetParam nan_gain;
  nan_gain.set_name("f_b");
  nan_gain.joint_mask = 0x3F;
  for (float& v : nan_gain.value) v = 500.0f;
  nan_gain.value[4] = std::numeric_limits<float>::quiet_NaN();
  const link::Ack a = s.link->command(nan_gain);
  EXPECT_EQ(a.result, link::Result::invalid_value);
  EXPECT_EQ(a.joint, 4);
  const link::PilDuties z = s.link->sample(s.sample);
  EXPECT_EQ(z.fault, static_cast<std::uint8_t>(link::Fault::parameter_refused));
  EXPECT_TRUE(all_zero(z.duty));
  ASSERT_FALSE(s.link->fault_reports().empty());
  EXPECT_EQ(s.link->fault_reports()[0].fault, static_cast<std::uint8_t>(link::Fault::parameter_refused));
  // Nothing of the refused message was applied, not even the finite values: after rearm and start the same
  // two samples give the same duties, bit for bit, as before it.
  EXPECT_EQ(s.link->command(link::Rearm{}).result, link::Result::ok);
  link::Start st;
  st.mode = link::RunMode::pil;
  st.rate_hz = 1000;
  st.link_timeout_ms = 5000;
  EXPECT_EQ(s.link->command(st).result, link::Result::ok);
  const link::PilDuties again = s.warm_up();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(again.duty[i], before.duty[i]) << "joint " << i + 1;
}

TEST_F(Pil, EveryLawAndDiscretisationRunsOnTheCortexM3AsOnTheTwin) {
  // One image carries every law of the registry (firmware/app/firmware.hpp): the host selects the scenario's
  // (select_law) and sets its gains. For each law and each discretisation it has, the image's run agrees with
  // the twin's at every sample within the tolerances of the tracking test.
  for (const LawInfo& law : kLaws) {
    for (const char* d : {"explicit", "implicit"}) {
      Scenario sc = with_controller(track(0.05), law.type);
      const bool has = visit_law(law.type, [](auto e) {
        return find_param<typename decltype(e)::template params<double, 6>>("discretization") != nullptr;
      });
      if (!has && std::string_view(d) == "implicit") continue;
      if (has) sc.controller_params.push_back({"discretization", std::vector<double>(6, std::string_view(d) == "implicit")});
      SCOPED_TRACE(std::string(law.keyword) + " " + d);
      Trace a, b;
      const PilResult fw = run_pil(sc, qemu_options(), &a);
      ASSERT_EQ(fw.result.status, "ok") << fw.fault;
      PilOptions t;
      t.target = PilTarget::twin;
      const PilResult tw = run_pil(sc, t, &b);
      ASSERT_EQ(tw.result.status, "ok") << tw.fault;
      ASSERT_EQ(a.rows(), b.rows());
      ASSERT_EQ(static_cast<long>(a.rows()), sc.expected_samples());
      expect_target_matches_twin(a, b);
    }
  }
}

// The twin runs the scenario's law, with the scenario's gains, on the firmware's model through the board's
// pipeline: for every law of the registry the run completes, and its first command equals that law's update
// on the first decoded sample (the angles of the first ADC counts, speed 0), computed here directly.
TEST(PilTwin, RunsEveryLawOfTheRegistryWithTheScenariosGains) {
  for (const LawInfo& law : kLaws) {
    SCOPED_TRACE(law.keyword);
    const Scenario sc = with_controller(
        load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml",
                      {"sim.duration=0.2", "sensors={quantize: true, velocity: difference, lowpass_hz: 20}"}),
        law.type);
    PilOptions t;
    t.target = PilTarget::twin;
    Trace twin;
    const PilResult tw = run_pil(sc, t, &twin);
    ASSERT_EQ(tw.result.status, "ok") << tw.fault;
    ASSERT_EQ(static_cast<long>(twin.rows()), sc.expected_samples());
    visit_law(law.type, [&](auto e) {
      using C = typename decltype(e)::template controller<float, 6>;
      typename C::Params pf;
      for (const ControllerSetting& cs : sc.controller_params)
        for (int j = 0; j < 6; ++j)
          ASSERT_TRUE(set_param(pf, cs.name, j, static_cast<double>(static_cast<float>(cs.values[static_cast<std::size_t>(j)]))).ok());
      const Model<double, 6> plant(sc.robot.params<6>());
      const drive::AdcCalibration<float, 6> cal = drive::default_calibration<float, 6>(
          plant, VecN<float, 6>(sc.sensors.range_min.head<6>().cast<float>()),
          VecN<float, 6>(sc.sensors.range_max.head<6>().cast<float>()), sc.sensors.adc_bits);
      const Model<float, 6> fw(iust6r::params<float>());
      C c(fw, pf);
      ControlInput<float, 6> in;
      const auto& ref = std::get<JointTable<double, 6>>(sc.reference.table);
      for (int i = 0; i < 6; ++i) {
        drive::JointCalibration<double> cd;
        cd.offset_rad = cal.joint[i].offset_rad;
        cd.gain_rad_per_count = cal.joint[i].gain_rad_per_count;
        const std::uint16_t count = drive::angle_to_count(cd, sc.initial_q(i), std::uint16_t((1u << sc.sensors.adc_bits) - 1u));
        in.q(i) = cal.joint[i].angle(count);
        in.q_des(i) = static_cast<float>(ref.sample(0).q(i));
        in.qd_des(i) = static_cast<float>(ref.sample(0).qd(i));
        in.qdd_des(i) = static_cast<float>(ref.sample(0).qdd(i));
      }
      in.dt = static_cast<float>(sc.period_s);
      ControlOutput<float, 6> out;
      ASSERT_EQ(c.update(in, out), Status::ok);
      for (int i = 0; i < 6; ++i)
        EXPECT_EQ(twin.column("ucmd" + std::to_string(i + 1))[0], static_cast<double>(out.tau(i))) << "joint " << i + 1;
    });
  }
}

TEST(PilScenario, RefusesWhatTheFirmwareCannotRun) {
  const std::string dir = std::string(ISMC_SOURCE_DIR) + "/examples/";
  EXPECT_THROW(check_pil_scenario(load_scenario(dir + "two_link_table3_ismc.yaml")), InputError);
  EXPECT_THROW(check_pil_scenario(load_scenario(dir + "iust6r_track.yaml", {"controller.nominal_payload.mass=0.2"})),
               InputError);
  EXPECT_THROW(check_pil_scenario(load_scenario(dir + "iust6r_track.yaml", {"sim.period=0.0007", "sim.substep=0.0007"})), InputError);
  EXPECT_NO_THROW(check_pil_scenario(load_scenario(dir + "iust6r_track.yaml", {"plant.payload.mass=0.5"})));
}

}  // namespace
}  // namespace ismc
