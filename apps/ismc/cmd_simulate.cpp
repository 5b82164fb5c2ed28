// ismc simulate: one scenario file through the sampled-data closed loop, written to DIR/trajectory.csv and
// DIR/summary.json; ismc compare: several scenarios side by side (docs/cli.md, docs/scenario-format.md).
#include <algorithm>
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

namespace ismc::app {

namespace {

struct SimulateArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
};

struct CompareArgs {
  std::vector<std::string> scenarios;
  std::vector<std::string> sets;
  bool json = false;
};

[[noreturn]] void stopped(const Scenario& sc, const ScenarioResult& r, const char* where) {
  const std::string what = r.controller_status.empty() ? fmt::format("{} in {}", r.status, r.fail_quantity)
                                                       : fmt::format("{} ({})", r.status, r.controller_status);
  throw InputError(ErrorKind::numerical,
                   fmt::format("{}: the run stopped at t = {} s: {} ({} has the metrics up to there)", sc.name,
                               r.fail_time_s, what, where));
}

void run_simulate(const SimulateArgs& a) {
  // Everything is validated (and the reference built) before the output folder is touched.
  const Scenario sc = load_scenario(a.scenario, a.sets);
  const std::string dir = !a.out.empty() ? a.out : !sc.output_dir.empty() ? sc.output_dir : "out/" + sc.name;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(ErrorKind::output, fmt::format("{}: cannot create the output folder: {}", dir,
                                                    ec ? ec.message() : std::string("not a folder")));
  const std::string csv = sc.trajectory_csv ? (std::filesystem::path(dir) / "trajectory.csv").string() : std::string();
  const std::string summary = (std::filesystem::path(dir) / "summary.json").string();
  Trace trace;
  const ScenarioResult r = run_scenario(sc, csv.empty() ? nullptr : &trace);
  if (!csv.empty()) write_trajectory_csv(csv, trace);
  nlohmann::json j = summary_json(sc, r);
  j["output"] = {{"dir", dir}, {"summary", summary}};
  j["output"]["trajectory_csv"] = csv.empty() ? nlohmann::json(nullptr) : nlohmann::json(csv);
  write_file_atomic(summary, j.dump(2) + "\n");
  print_json(j);
  if (!r.ok) stopped(sc, r, "summary.json");
}

std::string cell(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "-";
  return v.dump();
}

void print_table(const std::vector<nlohmann::json>& sums) {
  struct Row {
    std::string label, unit;
    std::vector<std::string> cells;
  };
  std::vector<Row> rows;
  const auto scalar = [&](const char* key, const char* unit) {
    Row r{key, unit, {}};
    for (const nlohmann::json& s : sums) r.cells.push_back(s.contains(key) ? cell(s[key]) : "-");
    rows.push_back(std::move(r));
  };
  std::size_t n = 0;
  for (const nlohmann::json& s : sums) n = std::max(n, static_cast<std::size_t>(s["dof"].get<int>()));
  const auto per_joint = [&](const char* key, const char* unit) {
    for (std::size_t i = 0; i < n; ++i) {
      Row r{fmt::format("{}[{}]", key, i + 1), unit, {}};
      for (const nlohmann::json& s : sums) r.cells.push_back(i < s[key].size() ? cell(s[key][i]) : "-");
      rows.push_back(std::move(r));
    }
  };
  scalar("scenario", "");
  scalar("status", "");
  scalar("controller", "");
  scalar("model", "");
  scalar("trajectory", "");
  scalar("duration", "s");
  scalar("samples", "");
  scalar("wall_time", "s");
  per_joint("max_abs_torque", "N m");
  per_joint("max_abs_correction", "N m");
  per_joint("chattering_index", "N m/s");
  per_joint("max_joint_error", "rad");
  per_joint("rms_joint_error", "rad");
  per_joint("saturated_fraction", "1");
  scalar("max_ee_error", "m");
  scalar("rms_ee_error", "m");
  scalar("final_ee_error", "m");
  scalar("energy_abs_power", "J");
  scalar("energy_torque_sq", "N^2 m^2 s");

  std::size_t wl = 0, wu = 0;
  std::vector<std::size_t> wc(sums.size(), 0);
  for (const Row& r : rows) {
    wl = std::max(wl, r.label.size());
    wu = std::max(wu, r.unit.size());
    for (std::size_t c = 0; c < r.cells.size(); ++c) wc[c] = std::max(wc[c], r.cells[c].size());
  }
  std::string out;
  for (const Row& r : rows) {
    out += fmt::format("{:<{}}  {:<{}}", r.label, wl, r.unit, wu);
    for (std::size_t c = 0; c < r.cells.size(); ++c) out += fmt::format("  {:>{}}", r.cells[c], wc[c]);
    out += '\n';
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void run_compare(const CompareArgs& a) {
  // All files are validated before the first run.
  std::vector<Scenario> scenarios;
  scenarios.reserve(a.scenarios.size());
  for (const std::string& p : a.scenarios) scenarios.push_back(load_scenario(p, a.sets));
  std::vector<nlohmann::json> sums;
  const Scenario* failed = nullptr;
  ScenarioResult failure;
  for (const Scenario& sc : scenarios) {
    const ScenarioResult r = run_scenario(sc);
    sums.push_back(summary_json(sc, r));
    if (!r.ok && failed == nullptr) {
      failed = &sc;
      failure = r;
    }
  }
  if (a.json) {
    print_json(nlohmann::json(sums));
  } else {
    print_table(sums);
  }
  if (failed != nullptr) stopped(*failed, failure, "its summary");
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "run a scenario file: DIR/trajectory.csv and DIR/summary.json");
  cmd->add_option("scenario", args->scenario, "scenario file (docs/scenario-format.md)")->required();
  non_empty(cmd->add_option("--out", args->out, "output folder (default: output.dir of the file, else out/<scenario name>)"));
  cmd->add_option("--set", args->sets, "override a scenario value before validation, e.g. plant.payload.mass=0.5")
      ->allow_extra_args(false);
  cmd->callback([args] { run_simulate(*args); });
}

void register_compare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "run several scenarios and print their summaries side by side");
  cmd->add_option("scenarios", args->scenarios, "scenario files")->required();
  cmd->add_option("--set", args->sets, "override a value of every scenario, e.g. plant.payload.mass=0.5")
      ->allow_extra_args(false);
  cmd->add_flag("--json", args->json, "print a JSON array of the summaries instead of a table");
  cmd->callback([args] { run_compare(*args); });
}

}  // namespace ismc::app
