#pragma once
/// @file
/// The output folder of `ismc reproduce`, built beside its target (TARGET.tmp-XXXXXX) and renamed over the
/// target only when complete, so a failed or interrupted run leaves no half-written report; and the two file
/// helpers the report is written and read with. Host-side; failures are InputError(ErrorKind::output) naming
/// the path.

#include <filesystem>
#include <string>
#include <string_view>

namespace ismc::report {

/// Name of the file that marks a folder as a report written by ismc (an existing target folder is replaced
/// only if it is empty or carries this mark).
inline constexpr const char* kReportMark = ".ismc-report";

/// The output folder, built as TARGET.tmp-XXXXXX beside TARGET and renamed over it by commit(). The
/// constructor refuses (InputError(output)) a target that exists and is not a folder, or is a non-empty
/// folder without the report mark: it never deletes what it did not write. Without commit() the
/// destructor removes the staging folder.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path target);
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
  bool committed_ = false;
};

/// Writes text to a file (creating its folder); throws InputError(output) naming the path on failure.
void write_text(const std::filesystem::path& path, std::string_view text);

/// The bytes of a file; throws InputError(output) naming the path if it cannot be read.
std::string read_bytes(const std::filesystem::path& path);

}  // namespace ismc::report
