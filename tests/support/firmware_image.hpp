#pragma once
// The firmware image the QEMU tests boot, and whether a tool is installed. The tests are compiled with
// ISMC_BINARY (the ismc program of this tree) and ISMC_SOURCE_DIR (tests/CMakeLists.txt).
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace ismc::test {

/// Whether `tool` is on PATH.
inline bool have_program(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

/// ismc-mps2.elf from $ISMC_FIRMWARE_DIR, this tree's firmware/ or the Release tree's (`make firmware` builds it
/// beside the Release tree; the sanitizer tree has none of its own); empty if none was built.
inline std::filesystem::path firmware_image() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* d = std::getenv("ISMC_FIRMWARE_DIR")) dirs.emplace_back(d);
  dirs.push_back(fs::path(ISMC_BINARY).parent_path().parent_path() / "firmware");
  dirs.push_back(fs::path(ISMC_SOURCE_DIR) / "build" / "firmware");
  for (const fs::path& d : dirs)
    if (fs::exists(d / "ismc-mps2.elf")) return d / "ismc-mps2.elf";
  return {};
}

}  // namespace ismc::test
