// The staged output folder (io/staged_directory.hpp): only its own earlier reports are replaced, nothing is
// left beside the target, and the file helpers write and read bytes unchanged.
#include "ismc/io/staged_directory.hpp"

#include <gtest/gtest.h>

#include "output_helpers.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ismc/core/errors.hpp"

namespace {

using ismc::test::leftovers;

namespace fs = std::filesystem;

TEST(StagedDirectory, ReplacesOnlyItsOwnReportsAndCleansUp) {
  const fs::path base = fs::temp_directory_path() / ("ismc_staged_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path target = base / "out";
  {
    ismc::report::StagedDirectory s(target);  // never committed: nothing stays
    std::ofstream(s.path() / "x.txt") << "x";
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(leftovers(target).empty());
  {
    ismc::report::StagedDirectory s(target);
    std::ofstream(s.path() / "first.txt") << "1";
    s.commit();
  }
  EXPECT_TRUE(fs::exists(target / "first.txt"));
  {
    ismc::report::StagedDirectory s(target);  // an earlier report: replaced
    std::ofstream(s.path() / "second.txt") << "2";
    s.commit();
  }
  EXPECT_FALSE(fs::exists(target / "first.txt"));
  EXPECT_TRUE(fs::exists(target / "second.txt"));
  EXPECT_TRUE(leftovers(target).empty());
  fs::remove(target / ismc::report::kReportMark);  // now a folder of someone else's
  EXPECT_THROW(ismc::report::StagedDirectory{target}, ismc::InputError);
  EXPECT_TRUE(fs::exists(target / "second.txt"));
  fs::remove_all(base);
}

TEST(StagedDirectory, WriteTextAndReadBytesKeepEveryByte) {
  const fs::path base = fs::temp_directory_path() / ("ismc_files_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes.push_back(static_cast<char>(i));
  const fs::path f = base / "sub" / "dir" / "file.bin";  // the folders are created
  ismc::report::write_text(f, bytes);
  EXPECT_EQ(ismc::report::read_bytes(f), bytes);
  EXPECT_THROW((void)ismc::report::read_bytes(base / "missing"), ismc::InputError);
  try {
    ismc::report::write_text(f / "below_a_file.txt", "x");  // a file cannot hold a folder
    ADD_FAILURE() << "expected InputError";
  } catch (const ismc::InputError& e) {
    EXPECT_EQ(e.kind(), ismc::ErrorKind::output);
    EXPECT_NE(std::string(e.what()).find("below_a_file.txt"), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

}  // namespace
