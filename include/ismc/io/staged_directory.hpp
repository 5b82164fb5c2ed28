#pragma once
/// @file
/// The output folder of a command (`ismc reproduce`, `simulate`, `dlcc`, `tune`, `pil`), built beside its target
/// (TARGET.tmp-XXXXXX) and renamed over the target only when complete, so a failed or interrupted run leaves the
/// folder as it was (a signal removes the staging folder: run/interrupt.hpp) and a finished one leaves only its
/// own files; and the two file helpers the report is written and read with. Host-side; failures are
/// InputError(ErrorKind::output) naming the path.

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "ismc/run/interrupt.hpp"

namespace ismc::report {

/// Name of the file that marks a folder as written by an ismc command (an existing target folder is replaced
/// only if it is empty, carries this mark, or holds nothing but files the command writes).
inline constexpr const char* kReportMark = ".ismc-report";

/// The output folder, built as TARGET.tmp-XXXXXX beside TARGET and renamed over it by commit(). The
/// constructor refuses (InputError(output)) a target that exists and is not a folder, or is a non-empty
/// folder that holds neither the mark nor only names from `own_files` (what the command writes, for folders of
/// versions that wrote no mark): it never deletes what it did not write. `option` names the target in
/// messages. Without commit() the destructor removes the staging folder; so does a signal (run/interrupt.hpp).
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path target, std::string command = "reproduce",
                           std::vector<std::string> own_files = {}, std::string option = "--out");
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The staging folder to write into.
  const std::filesystem::path& path() const noexcept { return staging_; }
  const std::filesystem::path& target() const noexcept { return target_; }
  /// Writes the mark, moves an old target aside, renames the staging folder to the target, then removes the
  /// old one. On failure the old target is put back and InputError(output) is thrown.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  std::string command_;
  RemoveOnStop stop_guard_;
  bool committed_ = false;
};

/// Writes text to a file (creating its folder); throws InputError(output) naming the path on failure.
void write_text(const std::filesystem::path& path, std::string_view text);

/// The bytes of a file; throws InputError(output) naming the path if it cannot be read.
std::string read_bytes(const std::filesystem::path& path);

}  // namespace ismc::report
