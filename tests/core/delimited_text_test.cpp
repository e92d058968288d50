#include "probecal/core/delimited_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace probecal::text {
namespace {

using Fields = std::vector<std::string>;

TEST(SplitLines, MixedTerminatorsNumbersAndOffsets) {
  const std::string bytes = "ab\ncd\r\nef\rgh";
  const std::vector<Line> lines = SplitLines(bytes);
  ASSERT_EQ(lines.size(), 4u);
  const char* texts[] = {"ab", "cd", "ef", "gh"};
  const std::int64_t offsets[] = {0, 3, 7, 10};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].text, texts[i]);
    EXPECT_EQ(lines[i].number, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(lines[i].offset, offsets[i]);
    EXPECT_EQ(bytes.substr(static_cast<std::size_t>(lines[i].offset), 2), texts[i]);
  }
}

TEST(SplitLines, EmptyLinesKeptTrailingTerminatorDropped) {
  const std::vector<Line> lf = SplitLines("a\n\nb\n");
  ASSERT_EQ(lf.size(), 3u);
  EXPECT_EQ(lf[1].text, "");
  EXPECT_EQ(lf[1].offset, 2);
  EXPECT_EQ(lf[2].text, "b");
  EXPECT_EQ(lf[2].number, 3);

  const std::vector<Line> crlf = SplitLines("a\r\n\r\nb");
  ASSERT_EQ(crlf.size(), 3u);
  EXPECT_EQ(crlf[1].text, "");
  EXPECT_EQ(crlf[1].offset, 3);
  EXPECT_EQ(crlf[2].offset, 5);

  const std::vector<Line> cr = SplitLines("a\r\rb\r");
  ASSERT_EQ(cr.size(), 3u);
  EXPECT_EQ(cr[1].text, "");
  EXPECT_EQ(cr[2].text, "b");
  EXPECT_EQ(SplitLines("x\n").size(), 1u);
  EXPECT_EQ(SplitLines("x\r\n").size(), 1u);
  EXPECT_EQ(SplitLines("x\r").size(), 1u);
  EXPECT_TRUE(SplitLines("").empty());
}

TEST(SplitFields, TrimmingWithCommaAndTab) {
  EXPECT_EQ(SplitFields(" a , b\t,c ", ','), (Fields{"a", "b", "c"}));
  EXPECT_EQ(SplitFields("a,,b,", ','), (Fields{"a", "", "b", ""}));
  EXPECT_EQ(SplitFields("", ','), (Fields{""}));
  EXPECT_EQ(SplitFields("one", ';'), (Fields{"one"}));
  EXPECT_EQ(SplitFields("1;2,5;3", ';'), (Fields{"1", "2,5", "3"}));
  EXPECT_EQ(SplitFields("a\t b \tc", '\t'), (Fields{"a", "b", "c"}));
  EXPECT_EQ(SplitFields("a\t\tc", '\t'), (Fields{"a", "", "c"}));
  EXPECT_EQ(SplitFields("a, b\tc", '\t'), (Fields{"a, b", "c"}));
  EXPECT_EQ(Trim("  a b\t "), "a b");
  EXPECT_EQ(Trim("\t\t"), "");
  EXPECT_EQ(Trim(""), "");
  EXPECT_EQ(Trim("x"), "x");
}

TEST(SplitFields, QuotedFields) {
  EXPECT_EQ(SplitFields(R"(a,"b,c",d)", ','), (Fields{"a", "b,c", "d"}));
  EXPECT_EQ(SplitFields(R"("say ""hi""",x)", ','), (Fields{R"(say "hi")", "x"}));
  EXPECT_EQ(SplitFields(R"(" padded ",x)", ','), (Fields{" padded ", "x"}));
  EXPECT_EQ(SplitFields(R"(a, "b,c")", ','), (Fields{"a", "b,c"}));
  EXPECT_EQ(SplitFields(R"("",x)", ','), (Fields{"", "x"}));
  EXPECT_EQ(SplitFields("\"a\tb\"\tc", '\t'), (Fields{"a\tb", "c"}));
  // A quote inside an unquoted field is an ordinary character.
  EXPECT_EQ(SplitFields(R"(5" tube,x)", ','), (Fields{R"(5" tube)", "x"}));
}

TEST(SplitFields, SpaceAfterClosingQuoteIsTrimmed) {
  // Regression: whitespace after a closing quote used to be kept (found by the core tests).
  EXPECT_EQ(SplitFields(R"(a,"b" ,c)", ','), (Fields{"a", "b", "c"}));
  EXPECT_EQ(SplitFields("\"b\" \t;c", ';'), (Fields{"b", "c"}));
  EXPECT_EQ(SplitFields("\" x \"  ,y", ','), (Fields{" x ", "y"}));
}

TEST(ParseDouble, StrictNumbers) {
  EXPECT_EQ(ParseDouble("1.5"), 1.5);
  EXPECT_EQ(ParseDouble("+2"), 2.0);
  EXPECT_EQ(ParseDouble("-3e2"), -300.0);
  EXPECT_EQ(ParseDouble(" 4.25 "), 4.25);
  EXPECT_EQ(ParseDouble(".5"), 0.5);
  EXPECT_EQ(ParseDouble("1E-3"), 1e-3);
  for (const char* bad : {"1.5x", "", " ", "x1", "1,5", "1.5 2", "++2", "0x10", "1e", "."}) {
    EXPECT_FALSE(ParseDouble(bad).has_value()) << "'" << bad << "'";
  }
  auto nan = ParseDouble("nan");
  ASSERT_TRUE(nan.has_value());
  EXPECT_TRUE(std::isnan(*nan));
  auto inf = ParseDouble("inf");
  ASSERT_TRUE(inf.has_value());
  EXPECT_TRUE(std::isinf(*inf) && *inf > 0);
  auto ninf = ParseDouble("-inf");
  ASSERT_TRUE(ninf.has_value());
  EXPECT_TRUE(std::isinf(*ninf) && *ninf < 0);
}

TEST(ParseDouble, RejectsPlusFollowedByMinus) {
  // Regression: "+-2" used to parse as -2 (the '+' was stripped and std::from_chars takes '-').
  EXPECT_FALSE(ParseDouble("+-2").has_value());
  EXPECT_FALSE(ParseDouble("+").has_value());
  EXPECT_EQ(ParseDouble("+inf"), std::numeric_limits<double>::infinity());
}

TEST(ParseColumnHeader, NameAndUnit) {
  const auto check = [](const char* field, const char* name, const char* unit) {
    const ColumnHeader h = ParseColumnHeader(field);
    EXPECT_EQ(h.name, name) << field;
    EXPECT_EQ(h.unit, unit) << field;
  };
  check("P1[Torr]", "P1", "Torr");
  check("Ps[Abs,Torr]", "Ps", "Abs,Torr");
  check("T (C)", "T", "C");
  check("T [C]", "T", "C");
  check("time", "time", "");
  check("  P2 [ Pa ] ", "P2", "Pa");
  check("Alpha(deg)", "Alpha", "deg");
  check("a[b]c", "a[b]c", "");  // the unit must close the field
  check("", "", "");
}

TEST(GuessDelimiter, MostFrequentWithCommaOnTie) {
  EXPECT_EQ(GuessDelimiter("a,b,c"), ',');
  EXPECT_EQ(GuessDelimiter("a\tb\tc"), '\t');
  EXPECT_EQ(GuessDelimiter("a;b;c"), ';');
  EXPECT_EQ(GuessDelimiter("a;b;c,d"), ';');
  EXPECT_EQ(GuessDelimiter("a\tb,c"), ',');  // tie
  EXPECT_EQ(GuessDelimiter("a;b,c"), ',');   // tie
  EXPECT_EQ(GuessDelimiter("abc"), ',');
  EXPECT_EQ(GuessDelimiter("P1[Abs,Torr]\tP2[Torr]\tP3[Torr]"), '\t');
}

}  // namespace
}  // namespace probecal::text
