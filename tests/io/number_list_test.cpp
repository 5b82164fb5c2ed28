// Number lists of the command line (io/number_list.hpp): the values strtod reads, and a usage error naming
// the option for everything that is not one finite number per comma-separated item.
#include "ismc/io/number_list.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ismc/core/errors.hpp"

namespace ismc {
namespace {

std::string refusal(const std::string& text, int count = -1) {
  try {
    (void)parse_number_list("--q", text, count);
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted '" << text << "'";
  return {};
}

TEST(NumberList, ReadsWhatStrtodReadsWithSpacesAndASign) {
  const std::vector<double> v = parse_number_list("--q", "0.3, -0.5 ,+1e-3,1.7976931348623157e308,-0", 5);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], 0.3);
  EXPECT_EQ(v[1], -0.5);
  EXPECT_EQ(v[2], 1e-3);
  EXPECT_EQ(v[3], std::numeric_limits<double>::max());
  EXPECT_TRUE(v[4] == 0.0 && std::signbit(v[4]));
  EXPECT_EQ(parse_number_list("--window", "4", -1), std::vector<double>{4.0});
}

TEST(NumberList, RefusesWhatIsNotOneFiniteNumberPerItem) {
  // `ismc dynamics --q ''` was taken as zeros.
  EXPECT_EQ(refusal(""), "--q: expected comma-separated numbers, found an empty value");
  EXPECT_EQ(refusal("   "), "--q: expected comma-separated numbers, found an empty value");
  EXPECT_EQ(refusal("1,,2"), "--q: expected a number at position 2, found ''");
  EXPECT_EQ(refusal("1,"), "--q: expected a number at position 2, found ''");
  EXPECT_EQ(refusal("1,x"), "--q: expected a number at position 2, found 'x'");
  EXPECT_EQ(refusal("1,2 3"), "--q: expected a number at position 2, found '2 3'");
  EXPECT_EQ(refusal("0x10"), "--q: expected a number at position 1, found '0x10'");
  EXPECT_EQ(refusal("++1"), "--q: expected a number at position 1, found '++1'");
  EXPECT_EQ(refusal(std::string("1\0" "2", 3)).rfind("--q: expected a number at position 1", 0), 0u);  // fuzz
  EXPECT_EQ(refusal("1e999"), "--q: expected a number within the range of a double at position 1, found '1e999'");
  EXPECT_EQ(refusal("inf"), "--q: expected a finite number at position 1, found 'inf'");
  EXPECT_EQ(refusal("0,nan"), "--q: expected a finite number at position 2, found 'nan'");
  EXPECT_EQ(refusal("1,2", 3), "--q: expected 3 comma-separated values, found 2");
}

}  // namespace
}  // namespace ismc
