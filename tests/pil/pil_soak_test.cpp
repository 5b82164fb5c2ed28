// A short PIL soak in QEMU (docs/pil.md, "Soak"): the tracking case with its sample frames corrupted, dropped,
// duplicated, reordered and delayed at 3 % each and one silence longer than the firmware's link timeout; every
// fault is caught where the link's rules say (pil_soak_checks.hpp) and the run completes.
// Skipped only when qemu-system-arm is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/pil/pil.hpp"
#include "pil_soak_checks.hpp"
#include "firmware_image.hpp"

namespace ismc {
namespace {

namespace fs = std::filesystem;

TEST(PilSoak, QemuCatchesEveryInjectedFaultAndRecoversFromSilence) {
  if (!ismc::test::have_program("qemu-system-arm")) GTEST_SKIP() << "no qemu-system-arm";
  const fs::path elf = ismc::test::firmware_image();
  ASSERT_FALSE(elf.empty()) << "qemu-system-arm is installed but no ismc-mps2.elf was built (make firmware)";
  const Scenario sc =
      load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml", {"sim.duration=0.4"});
  PilOptions o;
  o.target = PilTarget::qemu;
  o.elf = elf.string();
  // The link timeout is in emulated ms, the silence in wall-clock s: emulated time runs at least as fast as
  // the wall clock while the firmware waits (docs/pil.md), so a silence of 3 s exceeds 1000 ms.
  o.link_timeout_ms = 1000;
  o.faults.corrupt = o.faults.drop = o.faults.duplicate = o.faults.reorder = o.faults.delay = 0.03;
  o.faults.delay_s = 0.02;
  o.faults.miss_timeout_s = 0.15;
  o.faults.silence_every = 250;
  o.faults.silence_s = 3.0;
  o.faults.seed = 14;
  const PilResult r = run_pil(sc, o);
  EXPECT_TRUE(r.result.ok) << r.result.status << " " << r.fault;
  testing_support::print_soak("QEMU soak", r.link_faults, r.firmware.counters);
  testing_support::expect_soak_invariants(r.link_faults, r.firmware.counters, sc.expected_samples());
}

TEST(PilSoak, TheTwinHasNoLinkToInjectInto) {
  const Scenario sc =
      load_scenario(std::string(ISMC_SOURCE_DIR) + "/examples/iust6r_track.yaml", {"sim.duration=0.01"});
  PilOptions o;
  o.target = PilTarget::twin;
  o.faults.drop = 0.1;
  try {
    (void)run_pil(sc, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
  }
}

}  // namespace
}  // namespace ismc
