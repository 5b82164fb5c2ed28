// ismc pil: a scenario in processor-in-the-loop against the firmware (QEMU, a serial board, or the host twin of
// the firmware's pipeline); DIR/trajectory.csv and DIR/summary.json as `ismc simulate` writes them, plus the
// firmware's counters and cost per step (docs/pil.md).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/staged_directory.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/pil/pil.hpp"
#include "ismc/run/parallel.hpp"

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
  std::string link_faults;
};

/// --link-faults "corrupt=0.01,drop=0.01,duplicate=0.01,reorder=0.01,delay=0.01,delay_s=0.02,silence_every=2000,
/// silence_s=1,miss_timeout_s=0.25,seed=14" (docs/pil.md, "Soak").
LinkFaults parse_link_faults(const std::string& text) {
  LinkFaults f;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? std::string() : item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool number = !value.empty() && end != nullptr && *end == '\0' && std::isfinite(v);
    const auto bad = [&](const char* expected) {
      throw InputError(ErrorKind::usage, fmt::format("--link-faults: {}: expected {}, found '{}'", key, expected, value));
    };
    double* rate = key == "corrupt" ? &f.corrupt : key == "drop" ? &f.drop : key == "duplicate" ? &f.duplicate
                 : key == "reorder" ? &f.reorder : key == "delay" ? &f.delay : nullptr;
    if (rate != nullptr) {
      if (!number || v < 0 || v > 1) bad("a probability in [0, 1]");
      *rate = v;
    } else if (key == "delay_s" || key == "silence_s" || key == "miss_timeout_s") {
      if (!number || v < 0 || v > 600 || (key == "miss_timeout_s" && v <= 0)) bad("seconds in (0, 600]");
      (key == "delay_s" ? f.delay_s : key == "silence_s" ? f.silence_s : f.miss_timeout_s) = v;
    } else if (key == "silence_every" || key == "seed") {
      if (!number || v < 0 || v != std::floor(v) || v > 9e15) bad("a whole number >= 0");
      if (key == "seed") f.seed = static_cast<std::uint64_t>(v);
      else f.silence_every = static_cast<long>(v);
    } else {
      throw InputError(ErrorKind::usage,
                       fmt::format("--link-faults: expected keys corrupt, drop, duplicate, reorder, delay, delay_s, "
                                   "silence_every, silence_s, miss_timeout_s, seed; found '{}'", item));
    }
  }
  if (f.corrupt + f.drop + f.duplicate + f.reorder + f.delay > 1)
    throw InputError(ErrorKind::usage, "--link-faults: the rates add up to more than 1");
  if (f.delay > 0 && !(f.delay_s < f.miss_timeout_s))
    throw InputError(ErrorKind::usage, "--link-faults: delay_s must be below miss_timeout_s (a delayed frame is answered)");
  return f;
}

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
  if (!a.link_faults.empty()) o.faults = parse_link_faults(a.link_faults);
  const std::string dir = !a.out.empty() ? a.out : "out/" + sc.name + "_pil";
  // Staged beside the target and renamed into place whole (io/staged_directory.hpp).
  report::StagedDirectory staged(dir, "pil", {"trajectory.csv", "summary.json"});
  const std::string csv = sc.trajectory_csv ? (std::filesystem::path(dir) / "trajectory.csv").string() : std::string();
  const std::string summary = (std::filesystem::path(dir) / "summary.json").string();
  Trace trace;
  // SIGINT, SIGTERM, SIGHUP: the run stops within 0.1 s with Interrupted (caught in main), the emulator stopped
  // and reaped and its folder removed (pil_link.cpp), the staging folder removed on the way out, and the
  // program ends as the signal would (docs/pil.md).
  const PilResult r = run_pil(sc, o, csv.empty() ? nullptr : &trace);
  check_interrupted();
  if (!csv.empty()) write_trajectory_csv((staged.path() / "trajectory.csv").string(), trace);
  nlohmann::json j = pil_summary_json(sc, r);
  j["output"] = {{"dir", dir}, {"summary", summary}};
  j["output"]["trajectory_csv"] = csv.empty() ? nlohmann::json(nullptr) : nlohmann::json(csv);
  write_file_atomic((staged.path() / "summary.json").string(), j.dump(2) + "\n");
  staged.commit();
  print_json(j);
  // A signal while the outputs were being written: they are whole (renamed into place); end as the signal would.
  if (interrupted()) end_interrupted("interrupted after the outputs were written");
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
  cmd->add_option("--link-faults", a->link_faults,
                  "a soak: faults injected into the sample frames, e.g. corrupt=0.01,drop=0.01,duplicate=0.01,"
                  "reorder=0.01,delay=0.01,silence_every=2000,silence_s=1,seed=14 (docs/pil.md)");
  cmd->add_option("--out", a->out, "output folder (default out/<scenario name>_pil)")->check(non_empty("a folder name"));
  cmd->add_option("--set", a->sets, "override a scenario value before validation, e.g. sim.duration=3")
      ->allow_extra_args(false);
  cmd->callback([a] { run(*a); });
}

}  // namespace ismc::app
