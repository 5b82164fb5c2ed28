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
#include <thread>
#include <vector>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "ismc/io/errors.hpp"

namespace ismc {

namespace {

/// A file written under a temporary name in the target's folder and renamed over the target by commit();
/// destroyed without commit() it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {
    std::string tmpl = path_ + ".tmp-XXXXXX";
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0) fail("cannot create a temporary file beside it");
    tmp_ = tmpl;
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
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file over it");
    tmp_.clear();
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    const int err = errno;
    throw InputError(ErrorKind::output, fmt::format("{}: cannot write: {}{}{}", path_, what, err != 0 ? ": " : "",
                                                    err != 0 ? std::strerror(err) : ""));
  }

  std::string path_;
  std::string tmp_;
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

/// The longest row of N joints: 8 N + 7 numbers of at most 24 characters ("-2.2250738585072014e-308") and a
/// separator each.
template <int N> constexpr std::size_t kMaxRowChars = (8 * N + 7) * 25 + 1;

/// Writes one row at p (room for kMaxRowChars<N>) and returns the end. Each double in its shortest round-trip
/// form (fmt's Dragonbox), the format compiled at build time and written straight into the character array:
/// this is the cost that matters when a run writes trajectory.csv (docs/PERFORMANCE.md).
template <int N> char* format_row(char* p, const SimTraceRow<N>& r) {
  p = fmt::format_to(p, FMT_COMPILE("{}"), r.t);
  const auto vec = [&p](const auto& v) {
    for (int i = 0; i < v.size(); ++i) p = fmt::format_to(p, FMT_COMPILE(",{}"), v(i));
  };
  vec(r.q);
  vec(r.qd);
  vec(r.q_des);
  vec(r.qd_des);  // column qddes: the desired joint speed (qd of the reference)
  vec(r.u_cmd);
  vec(r.u);
  vec(r.corr);
  vec(r.s);
  vec(r.ee);
  vec(r.ee_des);
  *p++ = '\n';
  return p;
}

template <int N> void append_row(fmt::memory_buffer& buf, const SimTraceRow<N>& r) {
  const std::size_t at = buf.size();
  buf.resize(at + kMaxRowChars<N>);
  char* end = format_row<N>(buf.data() + at, r);
  buf.resize(static_cast<std::size_t>(end - buf.data()));
}

nlohmann::json array(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

std::vector<std::string> trajectory_csv_columns(int n) {
  std::vector<std::string> c;
  c.reserve(static_cast<std::size_t>(8 * n + 7));
  c.emplace_back("t");
  for (const char* prefix : {"q", "qd", "qdes", "qddes", "ucmd", "u", "corr", "s"})
    for (int i = 1; i <= n; ++i) c.push_back(fmt::format("{}{}", prefix, i));
  for (const char* e : {"ee_x", "ee_y", "ee_z", "ee_x_des", "ee_y_des", "ee_z_des"}) c.emplace_back(e);
  return c;
}

template <int N> void format_trajectory_csv(std::string& out, const std::vector<SimTraceRow<N>>& rows) {
  fmt::memory_buffer buf;
  append_header(buf, N);
  buf.reserve(buf.size() + rows.size() * kMaxRowChars<N> / 2);
  for (const SimTraceRow<N>& r : rows) append_row<N>(buf, r);
  out.append(buf.data(), buf.size());
}

template <int N> void write_trajectory_csv(const std::string& path, const std::vector<SimTraceRow<N>>& rows) {
  AtomicFile file(path);
  fmt::memory_buffer header;
  append_header(header, N);
  // Formatting the numbers is most of the cost, so the rows are cut in two: a second thread formats the later
  // half into memory while this one formats the first half and writes it in chunks of 256 KiB (one reused
  // buffer: it stays in the cache, and each write hands the kernel a large block); then the second half is
  // written. The file is the same, byte for byte, as one thread would make (tests/io/trajectory_csv_test.cpp).
  // Short runs stay on one thread.
  constexpr std::size_t kSplitRows = 1000;
  const std::size_t half = rows.size() >= kSplitRows ? rows.size() / 2 : rows.size();
  fmt::memory_buffer later;
  std::thread helper;
  if (half < rows.size()) {
    helper = std::thread([&rows, &later, half] {
      later.reserve((rows.size() - half) * kMaxRowChars<N>);
      for (std::size_t k = half; k < rows.size(); ++k) append_row<N>(later, rows[k]);
    });
  }
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{helper};
  constexpr std::size_t kChunk = std::size_t{1} << 18;
  std::vector<char> chunk(kChunk + kMaxRowChars<N>);
  char* const begin = chunk.data();
  char* p = std::copy(header.data(), header.data() + header.size(), begin);
  for (std::size_t k = 0; k < half; ++k) {
    p = format_row<N>(p, rows[k]);
    if (static_cast<std::size_t>(p - begin) >= kChunk) {
      file.write(begin, static_cast<std::size_t>(p - begin));
      p = begin;
    }
  }
  file.write(begin, static_cast<std::size_t>(p - begin));
  if (helper.joinable()) helper.join();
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
  j["payload"] = {{"plant", sc.robot.payload.mass}, {"nominal", sc.nominal_payload.mass}};
  j["trajectory"] = sc.reference.type;
  j["duration"] = sc.duration_s;
  j["simulated_time"] = r.duration_s;
  j["period"] = sc.period_s;
  j["substep"] = sc.substep_s;
  j["integrator"] = to_string(sc.integrator);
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

#define ISMC_TRAJECTORY_CSV_INSTANTIATE(N)                                                              \
  template void format_trajectory_csv<N>(std::string&, const std::vector<SimTraceRow<N>>&);           \
  template void write_trajectory_csv<N>(const std::string&, const std::vector<SimTraceRow<N>>&);
ISMC_TRAJECTORY_CSV_INSTANTIATE(1)
ISMC_TRAJECTORY_CSV_INSTANTIATE(2)
ISMC_TRAJECTORY_CSV_INSTANTIATE(3)
ISMC_TRAJECTORY_CSV_INSTANTIATE(4)
ISMC_TRAJECTORY_CSV_INSTANTIATE(5)
ISMC_TRAJECTORY_CSV_INSTANTIATE(6)
ISMC_TRAJECTORY_CSV_INSTANTIATE(7)
#undef ISMC_TRAJECTORY_CSV_INSTANTIATE

}  // namespace ismc
