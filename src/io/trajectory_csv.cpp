// trajectory.csv and summary.json (io/trajectory_csv.hpp).
#include "ismc/io/trajectory_csv.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <vector>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "ismc/core/errors.hpp"
#include "ismc/run/parallel.hpp"

namespace ismc {

namespace {

/// A file written under a temporary name in the target's folder and renamed over the target by commit();
/// destroyed without commit() it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {
    std::string tmpl = path_ + ".tmp-XXXXXX";
    // Made and registered under the stop lock: a signal removes it (run/interrupt.hpp).
    const std::unique_lock<std::recursive_mutex> lock = stop_lock();
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0) fail("cannot create a temporary file beside it");
    tmp_ = tmpl;
    stop_guard_.reset(tmp_);
    // mkstemp creates the file for its owner only; give it the permissions an ordinary new file gets.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    (void)::fchmod(fd, static_cast<mode_t>(0666 & ~mask));
    file_ = ::fdopen(fd, "wb");
    if (file_ == nullptr) {
      const int err = errno;
      ::close(fd);
      std::remove(tmp_.c_str());
      errno = err;
      fail("cannot open the temporary file");
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (!tmp_.empty()) std::remove(tmp_.c_str());
  }

  void write(const char* data, std::size_t size) {
    if (size > 0 && std::fwrite(data, 1, size, file_) != size) fail("write error");
  }

  void commit() {
    const bool flushed = std::fflush(file_) == 0;
    const int err = errno;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) {
      errno = flushed ? errno : err;
      fail("write error");
    }
    {
      const std::unique_lock<std::recursive_mutex> lock = stop_lock();
      if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file over it");
      tmp_.clear();
      stop_guard_.release();
    }
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    const int err = errno;
    throw InputError(ErrorKind::output, fmt::format("{}: cannot write: {}{}{}", path_, what, err != 0 ? ": " : "",
                                                    err != 0 ? std::strerror(err) : ""));
  }

  std::string path_;
  std::string tmp_;
  RemoveOnStop stop_guard_;
  std::FILE* file_ = nullptr;
};

void append_header(fmt::memory_buffer& buf, int n) {
  const std::vector<std::string> cols = trajectory_csv_columns(n);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i > 0) buf.push_back(',');
    buf.append(cols[i]);
  }
  buf.push_back('\n');
}

/// The longest row of a trace: its columns (8 n + 7 numbers) of at most 24 characters
/// ("-2.2250738585072014e-308") and a separator each.
std::size_t max_row_chars(const Trace& trace) { return trace.columns() * 25 + 1; }

/// Writes row k of the trace at p (room for max_row_chars()) and returns the end. Each double in its shortest
/// round-trip form (fmt's Dragonbox), the format compiled at build time and written straight into the
/// character array: this is the cost that matters when a run writes trajectory.csv (docs/PERFORMANCE.md).
char* format_row(char* p, const Trace& trace, std::size_t k) {
  p = fmt::format_to(p, FMT_COMPILE("{}"), trace.column(0)[k]);
  for (std::size_t c = 1; c < trace.columns(); ++c) p = fmt::format_to(p, FMT_COMPILE(",{}"), trace.column(c)[k]);
  *p++ = '\n';
  return p;
}

void append_row(fmt::memory_buffer& buf, const Trace& trace, std::size_t k) {
  const std::size_t at = buf.size();
  buf.resize(at + max_row_chars(trace));
  char* end = format_row(buf.data() + at, trace, k);
  buf.resize(static_cast<std::size_t>(end - buf.data()));
}

nlohmann::json array(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

std::vector<std::string> trajectory_csv_columns(int n) { return Trace::column_names(n); }

void format_trajectory_csv(std::string& out, const Trace& trace) {
  fmt::memory_buffer buf;
  append_header(buf, trace.dof());
  buf.reserve(buf.size() + trace.rows() * max_row_chars(trace) / 2);
  for (std::size_t k = 0; k < trace.rows(); ++k) append_row(buf, trace, k);
  out.append(buf.data(), buf.size());
}

void write_trajectory_csv(const std::string& path, const Trace& trace) {
  AtomicFile file(path);
  fmt::memory_buffer header;
  append_header(header, trace.dof());
  // Formatting the numbers is most of the cost, so the rows are cut in two: one job formats the later half into
  // memory while the other formats the first half and writes it in chunks of 256 KiB (one reused buffer: it
  // stays in the cache, and each write hands the kernel a large block); then the second half is written. The
  // file is the same, byte for byte, as one thread would make (tests/io/trajectory_csv_test.cpp). Short runs
  // stay on one job.
  constexpr std::size_t kSplitRows = 1000;
  const std::size_t rows = trace.rows(), row_chars = max_row_chars(trace);
  const std::size_t half = rows >= kSplitRows ? rows / 2 : rows;
  fmt::memory_buffer later;
  // Job 0 formats and writes the first half, job 1 formats the later half (both on the host's pool).
  run_parallel(half < rows ? 2 : 1, 2, [&](std::size_t job, int) {
    if (job == 1) {
      later.reserve((rows - half) * row_chars);
      for (std::size_t k = half; k < rows; ++k) append_row(later, trace, k);
      return;
    }
    constexpr std::size_t kChunk = std::size_t{1} << 18;
    std::vector<char> chunk(kChunk + row_chars);
    char* const begin = chunk.data();
    char* p = std::copy(header.data(), header.data() + header.size(), begin);
    for (std::size_t k = 0; k < half; ++k) {
      p = format_row(p, trace, k);
      if (static_cast<std::size_t>(p - begin) >= kChunk) {
        file.write(begin, static_cast<std::size_t>(p - begin));
        p = begin;
      }
    }
    file.write(begin, static_cast<std::size_t>(p - begin));
  });
  file.write(later.data(), later.size());
  file.commit();
}

void write_file_atomic(const std::string& path, std::string_view text) {
  AtomicFile file(path);
  file.write(text.data(), text.size());
  file.commit();
}

nlohmann::json summary_json(const Scenario& sc, const ScenarioResult& r) {
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["source"] = sc.source;
  if (!sc.description.empty()) j["description"] = sc.description;
  j["status"] = r.status;
  if (!r.ok) {
    j["fail_time"] = r.fail_time_s;
    j["fail_quantity"] = r.fail_quantity;
    if (!r.controller_status.empty()) j["controller_status"] = r.controller_status;
  }
  j["controller"] = to_string(sc.controller);
  j["model"] = sc.model;
  j["dof"] = sc.dof();
  j["payload"] = {{"plant", sc.robot.payload.mass}, {"nominal", sc.nominal_payload().mass}};
  if (sc.perturb.any()) {
    // plant.perturb, as given, and the armature it gives the plant (the controller keeps the model's).
    nlohmann::json p = nlohmann::json::object();
    if (sc.perturb.mass_scale.size() != 0) p["mass_scale"] = array(sc.perturb.mass_scale);
    if (sc.perturb.com_scale.size() != 0) p["com_scale"] = array(sc.perturb.com_scale);
    if (sc.perturb.armature_tau_m.size() != 0) {
      p["armature_tau_m"] = array(sc.perturb.armature_tau_m);
      Eigen::VectorXd a(sc.dof());
      for (int i = 0; i < sc.dof(); ++i) a(i) = sc.robot.links[static_cast<std::size_t>(i)].armature;
      p["plant_armature"] = array(a);
    }
    j["plant_perturbation"] = p;
  }
  j["trajectory"] = sc.reference.type;
  j["duration"] = sc.duration_s;
  j["simulated_time"] = r.duration_s;
  j["period"] = sc.period_s;
  j["substep"] = sc.substep_s;
  j["integrator"] = to_string(sc.integrator);
  j["plant_engine"] = to_string(sc.engine);
  j["samples"] = r.samples;
  j["wall_time"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0.0 ? r.duration_s / r.wall_time_s : 0.0;

  j["max_abs_torque"] = array(r.max_abs_torque);
  j["max_abs_applied"] = array(r.max_abs_applied);
  j["max_abs_correction"] = array(r.max_abs_correction);
  j["chattering_index"] = array(r.chattering_index);
  j["max_joint_error"] = array(r.max_joint_error);
  j["rms_joint_error"] = array(r.rms_joint_error);
  j["saturated_fraction"] = array(r.saturated_fraction);
  j["max_ee_error"] = r.max_ee_error;
  j["rms_ee_error"] = r.rms_ee_error;
  j["final_ee_error"] = r.final_ee_error;
  j["energy_abs_power"] = r.energy_abs_power;
  j["energy_torque_sq"] = r.energy_torque_sq;

  j["reference"] = {{"type", sc.reference.type},
                    {"method", sc.reference.method},
                    {"max_position_error", sc.reference.max_position_error},
                    {"min_singular_value", sc.reference.min_singular_value},
                    {"start_ik_residual", sc.reference.start_ik_residual}};
  j["units"] = {{"max_abs_torque", "N m"},        {"max_abs_applied", "N m"},     {"max_abs_correction", "N m"},
                {"chattering_index", "N m/s"},    {"max_joint_error", "rad"},     {"rms_joint_error", "rad"},
                {"saturated_fraction", "1"},      {"max_ee_error", "m"},          {"rms_ee_error", "m"},
                {"final_ee_error", "m"},          {"energy_abs_power", "J"},      {"energy_torque_sq", "N^2 m^2 s"},
                {"duration", "s"},                {"wall_time", "s"}};
  return j;
}

}  // namespace ismc
