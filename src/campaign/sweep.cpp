// `ismc sweep` (campaign/sweep.hpp, docs/sweeps.md): the runs of a spec on the thread pool and the MPI ranks,
// one record file per finished run, runs.csv and summary.json assembled from the records.
#include "ismc/campaign/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ismc/analysis/dlcc.hpp"
#include "ismc/campaign/percentile.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/scenario.hpp"
#include "ismc/io/staged_directory.hpp"
#include "ismc/io/trajectory_csv.hpp"
#include "ismc/io/yaml_util.hpp"
#include "ismc/run/parallel.hpp"
#include "ismc/run/run.hpp"

namespace ismc {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSweepMark = ".ismc-sweep";

/// The per-joint metrics of summary.json, then the scalar ones, in the order of runs.csv's columns.
constexpr const char* kJointMetrics[] = {"max_abs_torque",   "max_abs_applied", "max_abs_correction",
                                         "chattering_index", "max_joint_error", "rms_joint_error",
                                         "saturated_fraction"};
constexpr const char* kScalarMetrics[] = {"max_ee_error",     "rms_ee_error",     "final_ee_error",
                                          "energy_abs_power", "energy_torque_sq", "simulated_time",
                                          "samples"};

[[noreturn]] void output_error(const fs::path& p, const std::string& what) {
  throw InputError(ErrorKind::output, fmt::format("{}: {}", p.string(), what));
}

std::string record_name(std::size_t run) { return fmt::format("{:07d}.json", run); }

/// FNV-1a over the texts that decide every run: a folder holds the runs of one spec only.
std::string fingerprint(const std::vector<std::string>& texts) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const std::string& t : texts) {
    for (const char c : t) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001B3ull;
    }
    h ^= 0xFF;
    h *= 0x100000001B3ull;
  }
  return fmt::format("{:016x}", h);
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string json_cell(const nlohmann::json& v) {
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number()) return yaml::format_number(v.get<double>());
  if (v.is_string()) return csv_cell(v.get<std::string>());
  return "";
}

/// The names of the swept keys' columns: a key, or key_1 .. key_n for a per-joint draw.
std::vector<std::string> value_names(const SweepSpec& spec, int dof) {
  std::vector<std::string> names;
  for (const SweepGridAxis& g : spec.grid) names.push_back(g.key);
  for (const SweepRandomAxis& r : spec.random) {
    if (!r.per_joint) names.push_back(r.key);
    for (int j = 0; r.per_joint && j < dof; ++j) names.push_back(fmt::format("{}_{}", r.key, j + 1));
  }
  return names;
}

/// The cells of those columns for run `run` (a grid value as written, a draw as its shortest decimal).
void value_cells(const SweepSpec& spec, int dof, std::size_t run, std::vector<std::string>& cells) {
  const std::vector<std::string> v = spec.values(run, dof);
  for (std::size_t i = 0; i < spec.grid.size(); ++i) cells.push_back(csv_cell(v[i]));
  for (std::size_t a = 0; a < spec.random.size(); ++a) {
    if (!spec.random[a].per_joint) cells.push_back(yaml::format_number(spec.draw(run, a, 0)));
    for (int j = 0; spec.random[a].per_joint && j < dof; ++j)
      cells.push_back(yaml::format_number(spec.draw(run, a, j + 1)));
  }
}

/// The columns of a DLCC sweep (measure: dlcc), from each run's record "dlcc".
constexpr const char* kDlccColumns[] = {"dlcc_kg",        "first_fail_kg", "bracketed",    "zero_payload_fails",
                                        "non_monotonic",  "binding",       "binding_joint", "binding_time",
                                        "iterations"};

std::vector<std::string> metric_columns(int dof, SweepMeasure measure) {
  std::vector<std::string> m;
  if (measure == SweepMeasure::dlcc) {
    for (const char* name : kDlccColumns) m.emplace_back(name);
    return m;
  }
  for (const char* name : kJointMetrics)
    for (int j = 0; j < dof; ++j) m.push_back(fmt::format("{}_{}", name, j + 1));
  for (const char* name : kScalarMetrics) m.emplace_back(name);
  m.emplace_back("fail_time");
  m.emplace_back("fail_quantity");
  return m;
}

nlohmann::json read_record(const fs::path& p) {
  try {
    return nlohmann::json::parse(report::read_bytes(p));
  } catch (const nlohmann::json::exception& e) {
    output_error(p, fmt::format("not a run record ({})", e.what()));
  }
}

/// The metric cells of a record, in metric_columns() order (empty cells for a run that was refused).
void metric_cells(const nlohmann::json& rec, int dof, SweepMeasure measure, std::vector<std::string>& cells) {
  if (measure == SweepMeasure::dlcc) {
    const nlohmann::json* d = rec.contains("dlcc") ? &rec["dlcc"] : nullptr;
    for (const char* name : kDlccColumns) cells.push_back(d && d->contains(name) ? json_cell((*d)[name]) : "");
    return;
  }
  const nlohmann::json* s = rec.contains("summary") ? &rec["summary"] : nullptr;
  for (const char* name : kJointMetrics)
    for (int j = 0; j < dof; ++j) {
      const bool has = s && s->contains(name) && (*s)[name].is_array() && static_cast<int>((*s)[name].size()) > j;
      cells.push_back(has ? json_cell((*s)[name][static_cast<std::size_t>(j)]) : std::string());
    }
  for (const char* name : kScalarMetrics) cells.push_back(s && s->contains(name) ? json_cell((*s)[name]) : "");
  cells.push_back(s && s->contains("fail_time") ? json_cell((*s)["fail_time"]) : "");
  cells.push_back(s && s->contains("fail_quantity") ? json_cell((*s)["fail_quantity"]) : "");
}

nlohmann::json statistics(std::vector<double> v) {
  nlohmann::json j;
  j["count"] = v.size();
  if (v.empty()) return j;
  std::sort(v.begin(), v.end());
  double mean = 0.0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (const double x : v) var += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["std"] = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
  j["min"] = v.front();
  for (const int p : {5, 25, 50, 75, 95}) j[fmt::format("p{}", p)] = percentile_of_sorted(v, p);
  j["max"] = v.back();
  return j;
}

/// The DLCC options of a run of a `measure: dlcc` sweep: the spec's, with the criterion and bound of the run's
/// scenario where the spec gives none.
DlccOptions dlcc_options(const SweepSpec& spec, const Scenario& sc) {
  DlccOptions d = spec.dlcc;
  if (!spec.dlcc_criterion_given) d.criterion = default_criterion(sc);
  if (!spec.dlcc_bound_given) d.bound_m = default_bound_m(d.criterion);
  return d;
}

/// A search's record: the columns of kDlccColumns and the criterion it ran.
nlohmann::json dlcc_record(const DlccResult& res) {
  return {{"criterion", to_string(res.criterion)},
          {"bound", res.bound_m},
          {"dlcc_kg", res.dlcc_kg},
          {"first_fail_kg", res.bracketed ? nlohmann::json(res.first_fail_kg) : nlohmann::json()},
          {"bracketed", res.bracketed ? 1 : 0},
          {"zero_payload_fails", res.zero_payload_fails ? 1 : 0},
          {"non_monotonic", res.non_monotonic ? 1 : 0},
          {"binding", to_string(res.binding.constraint)},
          {"binding_joint", res.binding.joint},
          {"binding_time", res.binding.time_s},
          {"iterations", res.iterations}};
}

/// Makes (or reuses) the output folder: refuses a folder it did not write and one of another spec.
void prepare_folder(const fs::path& out, const std::string& print, const SweepSpec& spec, bool fresh) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) output_error(out, "exists and is not a folder");
  const fs::path mark = out / kSweepMark;
  if (fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
    if (!fs::exists(mark, ec))
      output_error(out, "is a folder that holds no sweep (no .ismc-sweep mark); give an empty or new folder");
    const nlohmann::json m = read_record(mark);
    if (m.value("fingerprint", std::string()) != print && !fresh)
      output_error(out, fmt::format("holds the runs of another sweep ({}); give a new folder or --fresh",
                                    m.value("spec", std::string("?"))));
  }
  if (fresh) {
    for (const char* sub : {"runs", "traces"}) fs::remove_all(out / sub, ec);
    for (const char* f : {"runs.csv", "summary.json"}) fs::remove(out / f, ec);
  }
  for (const fs::path& d : {out, out / "runs"}) {
    fs::create_directories(d, ec);
    if (!fs::is_directory(d)) output_error(d, fmt::format("cannot create the folder: {}", ec.message()));
  }
  if (spec.traces) fs::create_directories(out / "traces", ec);
  // Temporary files of a sweep that was killed while writing: never part of a result.
  for (const fs::path& d : {out / "runs", out / "traces"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(d, ec))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) fs::remove(e.path(), ec);
  }
  nlohmann::json m = {{"spec", spec.source}, {"scenario", spec.scenario_path}, {"fingerprint", print},
                      {"runs", spec.run_count()}};
  write_file_atomic((out / kSweepMark).string(), m.dump(2) + "\n");
}

/// The runs that have a record in the folder.
std::vector<char> finished_runs(const fs::path& out, std::size_t count) {
  std::vector<char> done(count, 0);
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(out / "runs", ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() != 12 || n.substr(7) != ".json") continue;
    std::size_t r = 0;
    bool digits = true;
    for (std::size_t i = 0; i < 7; ++i) {
      digits = digits && n[i] >= '0' && n[i] <= '9';
      r = r * 10 + static_cast<std::size_t>(n[i] - '0');
    }
    if (digits && r < count) done[r] = 1;
  }
  return done;
}

}  // namespace

namespace {

/// runs.csv in memory, read once from the run records: the header and each run's cells (run, the swept
/// values, status, the metrics).
struct RunsTable {
  std::vector<std::string> head;
  std::size_t values = 0;  ///< the number of swept-value columns (after `run`); status follows them
  std::vector<std::vector<std::string>> rows;
  std::string first_refusal;  ///< the message of the first run the reader refused

  std::string csv() const {
    std::string out;
    const auto line = [&out](const std::vector<std::string>& cells) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (i > 0) out += ',';
        out += cells[i];
      }
      out += '\n';
    };
    line(head);
    for (const std::vector<std::string>& row : rows) line(row);
    return out;
  }
};

RunsTable read_runs(const SweepSpec& spec, int dof, const fs::path& out) {
  RunsTable t;
  t.head = {"run"};
  for (std::string& v : value_names(spec, dof)) t.head.push_back(std::move(v));
  t.values = t.head.size() - 1;
  t.head.emplace_back("status");
  for (std::string& m : metric_columns(dof, spec.measure)) t.head.push_back(std::move(m));
  t.rows.reserve(spec.run_count());
  for (std::size_t r = 0; r < spec.run_count(); ++r) {
    const fs::path p = out / "runs" / record_name(r);
    if (!fs::exists(p)) output_error(p, fmt::format("run {} has no record (the sweep is not complete)", r));
    const nlohmann::json rec = read_record(p);
    const std::string status = rec.value("status", std::string("?"));
    if (status == "refused" && t.first_refusal.empty()) t.first_refusal = rec.value("message", std::string());
    std::vector<std::string>& cells = t.rows.emplace_back();
    cells.push_back(fmt::format("{}", r));
    value_cells(spec, dof, r, cells);
    cells.push_back(csv_cell(status));
    metric_cells(rec, dof, spec.measure, cells);
  }
  return t;
}

}  // namespace

std::string assemble_runs_csv(const SweepSpec& spec, int dof, const std::string& out_dir) {
  return read_runs(spec, dof, out_dir).csv();
}

SweepReport run_sweep(const SweepSpec& spec, const SweepOptions& o, const MpiSession& mpi) {
  const auto start = std::chrono::steady_clock::now();
  const std::string text = yaml::read_text_file(spec.scenario_path, "the sweep's scenario");
  const fs::path folder = fs::path(spec.scenario_path).parent_path();
  const std::string base = folder.empty() ? std::string(".") : folder.string();  // as load_scenario() takes it
  std::vector<std::string> common = spec.fixed;
  common.insert(common.end(), o.sets.begin(), o.sets.end());
  const std::size_t count = spec.run_count();

  // What every run shares must load before the folder is touched; a run whose own values are refused is
  // recorded as refused (and a sweep in which every run is refused is an error, see cmd_sweep).
  const int dof = parse_scenario(text, spec.scenario_path, base, common).dof();
  std::vector<std::string> print_texts{text, spec.canonical()};
  for (const std::string& s : o.sets) print_texts.push_back(s);
  const std::string print = fingerprint(print_texts);
  const fs::path out(o.out);

  if (mpi.rank() == 0) prepare_folder(out, print, spec, o.fresh);
  mpi.barrier();

  const std::vector<char> done = finished_runs(out, count);
  std::vector<std::size_t> todo;
  std::size_t resumed = 0;
  for (std::size_t r = 0; r < count; ++r) {
    if (done[r]) {
      ++resumed;
      continue;
    }
    if (static_cast<int>(r % static_cast<std::size_t>(mpi.size())) == mpi.rank()) todo.push_back(r);
  }

  const int threads = o.threads > 0 ? o.threads : (mpi.active() ? 1 : resolve_threads(0));
  std::vector<Trace> traces(static_cast<std::size_t>(std::max(1, threads)));
  const auto t0 = std::chrono::steady_clock::now();
  std::mutex print_lock;
  const auto body = [&](std::size_t i, int worker) {
    const std::size_t run = todo[i];
    const std::vector<std::string> axes = spec.axis_overrides(run, dof);
    std::vector<std::string> ov = common;
    ov.insert(ov.end(), axes.begin(), axes.end());
    nlohmann::json rec = {{"run", run}, {"overrides", axes}};
    try {
      const Scenario sc = parse_scenario(text, spec.scenario_path, base, ov);
      if (spec.measure == SweepMeasure::dlcc) {
        rec["status"] = "ok";
        rec["dlcc"] = dlcc_record(find_dlcc(sc, dlcc_options(spec, sc)));
      } else {
        Trace& tr = traces[static_cast<std::size_t>(worker)];
        const ScenarioResult r = run_scenario(sc, spec.traces ? &tr : nullptr);
        if (spec.traces) write_trajectory_csv((out / "traces" / fmt::format("run-{:07d}.csv", run)).string(), tr);
        rec["status"] = r.status;
        rec["summary"] = summary_json(sc, r);
      }
    } catch (const InputError& e) {
      if (e.kind() != ErrorKind::bad_file && e.kind() != ErrorKind::usage) throw;
      rec["status"] = "refused";
      rec["message"] = e.what();
    }
    write_file_atomic((out / "runs" / record_name(run)).string(), rec.dump(1) + "\n");
  };

  const ParallelProgress progress = [&](std::size_t finished, std::size_t total, std::size_t) {
    if (!o.progress) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = el > 0.0 ? static_cast<double>(finished) / el : 0.0;
    const int width = 30;
    const int filled = total ? static_cast<int>(width * finished / total) : width;
    const std::lock_guard<std::mutex> lock(print_lock);
    std::fprintf(stderr, "\r[%s%s] %zu/%zu runs  %.1f runs/s  ETA %.0f s ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), finished, total, rate,
                 rate > 0.0 ? static_cast<double>(total - finished) / rate : 0.0);
    if (finished == total) std::fputc('\n', stderr);
  };
  run_parallel(todo.size(), threads, body, progress);

  // Every rank has written its records; rank 0 assembles.
  mpi.barrier();
  SweepReport rep;
  rep.runs = count;
  rep.made = todo.size();
  rep.resumed = resumed;
  rep.threads = threads;
  rep.ranks = mpi.size();
  const double run_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (mpi.rank() != 0) {
    rep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rep;
  }
  const RunsTable table = read_runs(spec, dof, out);
  rep.first_refusal = table.first_refusal;

  // summary.json: statuses and the statistics of every numeric column over the runs that finished ok.
  nlohmann::json sum;
  sum["spec"] = spec.source;
  sum["scenario"] = spec.scenario_path;
  sum["seed"] = spec.seed;
  sum["runs"] = count;
  sum["measure"] = spec.measure == SweepMeasure::dlcc ? "dlcc" : "simulate";
  sum["grid_points"] = spec.grid_points();
  sum["draws_per_point"] = spec.draws;
  sum["keys"] = spec.keys();
  const std::size_t status_col = 1 + table.values;
  std::vector<std::vector<double>> numbers(table.head.size());  // by column; run and status stay empty
  std::map<std::string, std::size_t> statuses;
  std::size_t ok = 0;
  for (const std::vector<std::string>& row : table.rows) {
    ++statuses[row[status_col]];
    if (row[status_col] != "ok") continue;
    ++ok;
    for (std::size_t c = 1; c < row.size(); ++c) {
      if (c == status_col) continue;
      const char* b = row[c].c_str();
      char* e = nullptr;
      const double v = std::strtod(b, &e);
      if (e != b && *e == '\0') numbers[c].push_back(v);
    }
  }
  sum["status_counts"] = statuses;
  if (!rep.first_refusal.empty()) sum["first_refusal"] = rep.first_refusal;
  sum["ok"] = ok;
  nlohmann::json params, metrics;
  for (std::size_t c = 1; c < table.head.size(); ++c) {
    if (numbers[c].empty()) continue;
    (c < status_col ? params : metrics)[table.head[c]] = statistics(numbers[c]);
  }
  sum["parameters"] = params;
  sum["metrics"] = metrics;
  sum["threads"] = threads;
  sum["ranks"] = mpi.size();
  sum["made"] = todo.size();
  sum["resumed"] = resumed;
  sum["run_wall_time"] = run_time;
  sum["runs_per_second"] = run_time > 0.0 ? static_cast<double>(todo.size()) / run_time : 0.0;
  sum["units"] = {{"wall_time", "s"}, {"run_wall_time", "s"}, {"runs_per_second", "1/s"}};

  rep.runs_csv = (out / "runs.csv").string();
  rep.summary_json = (out / "summary.json").string();
  write_file_atomic(rep.runs_csv, table.csv());
  rep.ok = ok;
  rep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum["wall_time"] = rep.wall_time_s;
  write_file_atomic(rep.summary_json, sum.dump(2) + "\n");
  return rep;
}

}  // namespace ismc
