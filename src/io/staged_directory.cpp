// The report's output folder, built beside the target and then renamed over it, and the file helpers
// (io/staged_directory.hpp).
#include "ismc/io/staged_directory.hpp"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "ismc/core/errors.hpp"

namespace ismc::report {

namespace fs = std::filesystem;

namespace {

fs::path normalised_target(fs::path target, const std::string& option) {
  if (target.empty()) throw InputError(ErrorKind::usage, fmt::format("{}: expected a folder name, found an empty text", option));
  std::error_code ec;
  fs::path abs = fs::absolute(target, ec);
  if (ec) throw InputError(ErrorKind::output, fmt::format("{} {}: {}", option, target.string(), ec.message()));
  abs = abs.lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();  // "out/" -> "out"
  if (abs == abs.root_path()) throw InputError(ErrorKind::output, fmt::format("{}: refusing to write over /", option));
  return abs;
}

/// Whether every entry of the folder is a regular file named in `own` (an earlier run of the command).
bool only_own_files(const fs::path& dir, const std::vector<std::string>& own) {
  if (own.empty()) return false;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    bool known = false;
    for (const std::string& o : own) known = known || o == name;
    if (!known || !it->is_regular_file(ec)) return false;
  }
  return !ec;
}

/// mkdtemp on "<prefix>XXXXXX"; throws InputError(output) on failure.
fs::path make_temp_dir(const std::string& prefix) {
  std::string tmpl = prefix + "XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr)
    throw InputError(ErrorKind::output, fmt::format("cannot create {}: {}", tmpl, std::strerror(errno)));
  return fs::path(tmpl);
}

}  // namespace

StagedDirectory::StagedDirectory(fs::path target, std::string command, std::vector<std::string> own_files,
                                 std::string option)
    : target_(normalised_target(std::move(target), option)), command_(std::move(command)) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw InputError(ErrorKind::output, fmt::format("{} {}: exists and is not a folder", option, target_.string()));
    const bool empty = fs::is_empty(target_, ec);
    if (!empty && !fs::exists(target_ / kReportMark, ec) && !only_own_files(target_, own_files))
      throw InputError(ErrorKind::output,
                       fmt::format("{} {}: a folder that is not empty and was not written by ismc "
                                   "(no {} in it); refusing to replace it",
                                   option, target_.string(), kReportMark));
  }
  fs::create_directories(target_.parent_path(), ec);
  if (ec)
    throw InputError(ErrorKind::output,
                     fmt::format("cannot create {}: {}", target_.parent_path().string(), ec.message()));
  // Made and registered under the stop lock: a signal never finds it unregistered.
  const std::unique_lock<std::recursive_mutex> lock = stop_lock();
  staging_ = make_temp_dir(target_.string() + ".tmp-");
  stop_guard_.reset(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  write_text(staging_ / kReportMark, fmt::format("written by `ismc {}`; the folder is replaced by its next run\n", command_));
  // A signal from here on waits until the new folder is in place (or the old one is back).
  const std::unique_lock<std::recursive_mutex> lock = stop_lock();
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    // rename(2) replaces an empty folder: move the old report onto a fresh empty one, then remove it.
    old = make_temp_dir(target_.string() + ".old-");
    fs::rename(target_, old, ec);
    if (ec) {
      fs::remove(old);
      throw InputError(ErrorKind::output,
                       fmt::format("cannot move the old {} aside: {}", target_.string(), ec.message()));
    }
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code ec2;
    if (!old.empty()) fs::rename(old, target_, ec2);
    throw InputError(ErrorKind::output, fmt::format("cannot rename {} to {}: {}", staging_.string(),
                                                    target_.string(), ec.message()));
  }
  committed_ = true;
  stop_guard_.release();
  if (!old.empty()) fs::remove_all(old, ec);
}

void write_text(const fs::path& path, std::string_view text) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (f) f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
  if (!f) throw InputError(ErrorKind::output, fmt::format("cannot write {}", path.string()));
}

std::string read_bytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(ErrorKind::output, fmt::format("cannot read {}", path.string()));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError(ErrorKind::output, fmt::format("cannot read {}", path.string()));
  return ss.str();
}

}  // namespace ismc::report
