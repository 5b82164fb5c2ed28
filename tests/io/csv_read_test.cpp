// Numeric CSV read back (io/csv_read.hpp): the columns of a written Columns::csv() come back, empty cells
// and short rows are NaN, CRLF line ends are accepted, and a cell that is not a number names file and line.
#include "ismc/io/csv_read.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "ismc/io/document.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/io/staged_directory.hpp"

namespace {

namespace fs = std::filesystem;

class CsvRead : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ismc_csv_read_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    ismc::report::write_text(dir_ / name, text);
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(CsvRead, ReadsBackTheColumnsItWasWrittenFrom) {
  ismc::report::Columns c;
  c.add("t", {0.0, 0.5, 1.0});
  c.add("q1", {-1.25, 2.0, 3.0e-7});
  const ismc::report::CsvData d = ismc::report::read_numeric_csv(write("a.csv", c.csv()));
  ASSERT_EQ(d.names, (std::vector<std::string>{"t", "q1"}));
  EXPECT_EQ(d.rows(), 3u);
  EXPECT_EQ(d.column("t"), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(d.column("q1"), (std::vector<double>{-1.25, 2.0, 3.0e-7}));
  EXPECT_TRUE(d.has("q1"));
  EXPECT_FALSE(d.has("q2"));
  EXPECT_THROW((void)d.column("q2"), ismc::InputError);
}

TEST_F(CsvRead, EmptyCellsAndShortRowsAreNanAndCrlfIsAccepted) {
  const ismc::report::CsvData d = ismc::report::read_numeric_csv(write("b.csv", "a,b,c\r\n1,,3\r\n\r\n4\r\n"));
  ASSERT_EQ(d.rows(), 2u);
  EXPECT_EQ(d.column("a"), (std::vector<double>{1.0, 4.0}));
  EXPECT_TRUE(std::isnan(d.column("b")[0]));
  EXPECT_EQ(d.column("c")[0], 3.0);
  EXPECT_TRUE(std::isnan(d.column("b")[1]));
  EXPECT_TRUE(std::isnan(d.column("c")[1]));
}

TEST_F(CsvRead, ANonNumberNamesTheFileLineAndColumn) {
  const fs::path p = write("c.csv", "t,x\n0,1\n1,abc\n");
  try {
    (void)ismc::report::read_numeric_csv(p);
    ADD_FAILURE() << "expected InputError";
  } catch (const ismc::InputError& e) {
    EXPECT_EQ(e.kind(), ismc::ErrorKind::bad_file);
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string() + ":3:"), std::string::npos) << m;
    EXPECT_NE(m.find("'x'"), std::string::npos) << m;
    EXPECT_NE(m.find("'abc'"), std::string::npos) << m;
  }
  EXPECT_THROW((void)ismc::report::read_numeric_csv(write("empty.csv", "")), ismc::InputError);
  EXPECT_THROW((void)ismc::report::read_numeric_csv(dir_ / "missing.csv"), ismc::InputError);
}

}  // namespace
