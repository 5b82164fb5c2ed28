// ismc pil: a scenario in processor-in-the-loop against the firmware (QEMU, a serial board, or the host twin of
// the firmware's pipeline); DIR/trajectory.csv and DIR/summary.json as `ismc simulate` writes them, plus the
// firmware's counters and cost per step (docs/pil.md).
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/pil/pil.hpp"

namespace ismc::app {

namespace {

struct PilArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool qemu = false;
  bool twin = false;
  std::string serial;
  int baud = 115200;
  std::string elf;
  double timeout = 5.0;
  int link_timeout_ms = 30000;
};

void run(const PilArgs& a) {
  const int targets = (a.qemu ? 1 : 0) + (a.twin ? 1 : 0) + (a.serial.empty() ? 0 : 1);
  if (targets != 1) throw InputError(ErrorKind::usage, "ismc pil: give exactly one of --qemu, --serial DEVICE, --twin");
  if (!(a.timeout > 0)) throw InputError(ErrorKind::usage, fmt::format("--timeout: expected > 0 s, found {}", a.timeout));
  if (a.link_timeout_ms < 1 || a.link_timeout_ms > 65535)
    throw InputError(ErrorKind::usage, fmt::format("--link-timeout: expected 1 to 65535 ms, found {}", a.link_timeout_ms));
  const Scenario sc = load_scenario(a.scenario, a.sets);
  check_pil_scenario(sc);
  PilOptions o;
  o.target = a.qemu ? PilTarget::qemu : a.twin ? PilTarget::twin : PilTarget::serial;
  o.serial = a.serial;
  o.baud = a.baud;
  o.elf = a.elf;
  o.exchange_timeout_s = a.timeout;
  o.link_timeout_ms = static_cast<std::uint16_t>(a.link_timeout_ms);
  const std::string dir = !a.out.empty() ? a.out : "out/" + sc.name + "_pil";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(ErrorKind::output, fmt::format("{}: cannot create the output folder: {}", dir,
                                                    ec ? ec.message() : std::string("not a folder")));
  const std::string csv = sc.trajectory_csv ? (std::filesystem::path(dir) / "trajectory.csv").string() : std::string();
  const std::string summary = (std::filesystem::path(dir) / "summary.json").string();
  Trace trace;
  const PilResult r = run_pil(sc, o, csv.empty() ? nullptr : &trace);
  if (!csv.empty()) write_trajectory_csv(csv, trace);
  nlohmann::json j = pil_summary_json(sc, r);
  j["output"] = {{"dir", dir}, {"summary", summary}};
  j["output"]["trajectory_csv"] = csv.empty() ? nlohmann::json(nullptr) : nlohmann::json(csv);
  write_file_atomic(summary, j.dump(2) + "\n");
  print_json(j);
  if (r.result.status == "firmware_fault")
    throw InputError(ErrorKind::firmware, fmt::format("{}: the firmware stopped the run at t = {} s with fault {} "
                                                      "(summary.json has the metrics up to there)",
                                                      sc.name, r.result.fail_time_s, r.fault));
  if (!r.result.ok)
    throw InputError(ErrorKind::numerical, fmt::format("{}: the run stopped at t = {} s: {} in {}", sc.name,
                                                       r.result.fail_time_s, r.result.status, r.result.fail_quantity));
}

}  // namespace

void register_pil(CLI::App& app) {
  auto a = std::make_shared<PilArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pil", "processor-in-the-loop: the plant on the host, the controller on the firmware, sample by sample");
  cmd->add_option("scenario", a->scenario, "scenario file (docs/scenario-format.md); plant iust6r, controller ismc")
      ->required();
  cmd->add_flag("--qemu", a->qemu, "run the mps2-an385 image in qemu-system-arm -icount (instruction counts exact)");
  cmd->add_option("--serial", a->serial, "a real board on this serial device, e.g. /dev/ttyUSB0");
  cmd->add_flag("--twin", a->twin, "the firmware's sample pipeline run on the host (the reference of a PIL run)");
  cmd->add_option("--baud", a->baud, "serial rate of the board's UART0")->capture_default_str();
  cmd->add_option("--elf", a->elf, "firmware image for --qemu (default: build/firmware/ismc-mps2.elf beside the program)");
  cmd->add_option("--timeout", a->timeout, "seconds to wait for each answer of the target")->capture_default_str();
  cmd->add_option("--link-timeout", a->link_timeout_ms, "the firmware's link timeout while running (ms)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output folder (default out/<scenario name>_pil)");
  cmd->add_option("--set", a->sets, "override a scenario value before validation, e.g. sim.duration=3")
      ->allow_extra_args(false);
  cmd->callback([a] { run(*a); });
}

}  // namespace ismc::app
