// Text formatting of the reports (io/text_format.hpp): base64 against the test vectors of RFC 4648 and an
// independent decoder, numbers exactly and rounded, HTML escaping and the inline Markdown subset.
#include "ismc/io/text_format.hpp"

#include <gtest/gtest.h>

#include "output_helpers.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace {

using ismc::test::decode_base64;

TEST(TextFormatBase64, Rfc4648TestVectors) {
  using ismc::report::base64_encode;
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  const std::string all = [] {
    std::string s;
    for (int i = 0; i < 256; ++i) s.push_back(static_cast<char>(i));
    return s;
  }();
  EXPECT_EQ(decode_base64(base64_encode(all)), all);
}

TEST(TextFormatNumbers, ExactNumberReadsBackToTheSameDouble) {
  using ismc::report::exact_number;
  EXPECT_EQ(exact_number(0.1 + 0.2), "0.30000000000000004");  // the classic binary rounding of 0.1 + 0.2
  EXPECT_EQ(exact_number(0.5), "0.5");
  EXPECT_EQ(exact_number(std::nan("")), "nan");
  EXPECT_EQ(exact_number(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double v : {1.0 / 3.0, 6.02214076e23, -2.5e-300, 127.1296}) {
    const std::string s = exact_number(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
}

TEST(TextFormatNumbers, RoundedNumberSwitchesToScientificForSmallValues) {
  using ismc::report::rounded_number;
  EXPECT_EQ(rounded_number(3.14159, 2), "3.14");
  EXPECT_EQ(rounded_number(0.0, 4), "0.0000");
  EXPECT_EQ(rounded_number(2.5e-5, 4), "2.50e-05");  // fixed notation would print 0.0000
  EXPECT_EQ(rounded_number(2e9, 1), "2.00e+09");
  EXPECT_EQ(rounded_number(std::numeric_limits<double>::infinity(), 3), "inf");
}

TEST(TextFormatHtml, EscapesAndRendersTheInlineSubset) {
  using ismc::report::html_escape;
  using ismc::report::inline_markdown_to_html;
  EXPECT_EQ(html_escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  EXPECT_EQ(inline_markdown_to_html("run `ismc <x>` **now**"), "run <code>ismc &lt;x&gt;</code> <strong>now</strong>");
  EXPECT_EQ(inline_markdown_to_html("**open"), "<strong>open</strong>");  // an unclosed bold is closed
  EXPECT_EQ(inline_markdown_to_html("a `b"), "a `b");                     // a lone backquote stays
}

}  // namespace
